//! The one synthesis pipeline: from a [`Design`] to its [`Synthesis`], the runnable
//! low-order controller K̄ (with its shift register, [`PreviewController`]), the norms,
//! the H∞ levels and the H2 analysis. The command line's JSON ([`super::synthesise`]),
//! the page's view ([`crate::view`]) and the rig's runs are projections of it.
//!
//! Every norm and information structure gives K̄ in the same form, with inputs
//! `[y; r(k−N); …; r(k)]` and output u:
//!
//! - H2 output feedback: K̄ of Lemma 4.9 (4.42).
//! - H∞ output feedback: the central low-order controller of (6.79)–(6.83).
//! - Full information (H2 of Corollary 4.3, H∞ of Algorithm 6.1): the gain on
//!   `[x_g; x_p; x_r; η_r; w]` run on a copy of the weighted plant and of Wr
//!   ([`PreviewController::full_information`]), exact when w = 0.
//! - Noisy preview (`setup.preview_noise` > 0, [`super::noisy`]): no efficient synthesis
//!   is known; the brute-force full-order H2 controller on `[y; r(k) + σ·n(k)]`, with
//!   zero columns on the window it does not read.

use super::units::IoScaling;
use super::{Design, Norm};
use crate::error::{Error, Result};
use crate::h2::{OuterWeight, PlantSolution, PreviewAnalysis, PreviewController};
use crate::hinf::{self, PointSetFailure};
use crate::linalg::balance::scale_columns;
use crate::linalg::{Matrix, hstack, sub, zeros};
use crate::lti::StateSpace;
use crate::preview::Information;
use crate::preview::PreviewProblem;
use crate::riccati::SolutionReport;

/// The plant-sized H2 solutions of a problem ([`PlantSolution`]) in the working units of
/// its controls and measurements, with those units: what an H2 design at any N is built
/// from.
#[derive(Debug, Clone)]
pub struct H2Plant {
    pub solution: PlantSolution,
    pub units: IoScaling,
}

impl H2Plant {
    /// Solves the plant-sized equations of `problem` (its N is not used) in its working
    /// units.
    pub fn solve(problem: &PreviewProblem, information: Information) -> Result<Self> {
        let units = IoScaling::of(problem);
        Ok(H2Plant { solution: PlantSolution::solve(&units.apply(problem), information)?, units })
    }
}

/// A synthesised design.
#[derive(Debug, Clone)]
pub struct Synthesis {
    /// K̄ with inputs `[y; r(k−N); …; r(k)]` and output u.
    pub controller: PreviewController,
    /// Full information: the gain F on `[x_g; x_p; x_r; η_r; w]` that K̄ runs.
    pub full_information_gain: Option<Matrix>,
    /// h2: the optimal ‖T[η_r; w]→z‖₂; hinf: the level γ the controller achieves.
    pub closed_loop_norm: f64,
    /// hinf only.
    pub hinf: Option<HinfLevels>,
    /// h2 only: the cost analysis of §4.5 (norm at N = 0, N → ∞, γ%,imp).
    pub analysis: Option<PreviewAnalysis>,
    /// The plant-sized Riccati equations the controller was built from: diagnostics and
    /// condition estimates.
    pub riccati: Vec<SolutionReport>,
}

/// The H∞ levels of a design.
#[derive(Debug, Clone, PartialEq)]
pub struct HinfLevels {
    /// The level of the controller.
    pub gamma: f64,
    /// γ_low of Lemma 7.5.
    pub gamma_low: f64,
    /// The optimum, when it was searched: γ_opt ∈ [lower, gamma_opt].
    pub optimum: Option<Optimum>,
    /// Levels stepped around (point-set failures, §7.3) on the way to `gamma`.
    pub stepped_around: Vec<PointSetFailure>,
}

impl HinfLevels {
    /// Every level times `factor` (a power of two: exact).
    fn times(self, factor: f64) -> Self {
        HinfLevels {
            gamma: self.gamma * factor,
            gamma_low: self.gamma_low * factor,
            optimum: self.optimum.map(|o| Optimum { gamma_opt: o.gamma_opt * factor, lower: o.lower * factor }),
            stepped_around: self
                .stepped_around
                .into_iter()
                .map(|f| PointSetFailure { gamma: f.gamma * factor, ..f })
                .collect(),
        }
    }
}

/// The optimal H∞ level found by the search of §7.3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Optimum {
    pub gamma_opt: f64,
    pub lower: f64,
}

/// Whether an H∞ design at a given γ also searches the optimum (the page's γ slider
/// shows it; the command line does not need it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Levels {
    AsAsked,
    WithOptimum,
}

impl Synthesis {
    /// Synthesises `design` at its own N with the efficient algorithms (chapters 4–7).
    pub fn of(design: &Design, levels: Levels) -> Result<Self> {
        Self::of_problem(design, &design.to_problem()?, levels)
    }

    /// As [`Synthesis::of`] for the design's `problem` (at any N), solved in the working
    /// units of its controls and measurements ([`IoScaling`]).
    pub fn of_problem(design: &Design, problem: &PreviewProblem, levels: Levels) -> Result<Self> {
        if design.noisy_preview() {
            return Self::noisy(problem, design.preview_noise);
        }
        match design.norm {
            Norm::H2 => Self::h2(&H2Plant::solve(problem, design.information)?, problem.preview),
            Norm::Hinf => Self::hinf_in_one_exogenous_unit(design, problem, levels),
        }
    }

    /// The efficient H∞ synthesis of the design's `problem` with every exogenous input
    /// in the unit of η_r ([`PreviewProblem::in_one_exogenous_unit`]), where levels divide
    /// by it exactly, and with u and y in their working units ([`IoScaling`]); brought
    /// back to the design's units, a refusal's levels with it.
    fn hinf_in_one_exogenous_unit(design: &Design, problem: &PreviewProblem, levels: Levels) -> Result<Self> {
        let unit = problem.eta_unit;
        let common = problem.in_one_exogenous_unit(super::range::LARGEST)?;
        let units = IoScaling::of(&common);
        let gamma = design.gamma.map(|g| g / unit);
        let s = Self::hinf(design.information, gamma, &units.apply(&common), levels).map_err(|e| match e {
            Error::GammaTooLow { gamma, achievable, detail } => {
                Error::GammaTooLow { gamma: gamma * unit, achievable: achievable.map(|a| a * unit), detail }
            }
            other => other,
        })?;
        Ok(s.in_units_of_the_user(&units).per_exogenous_unit(unit, problem))
    }

    /// The H2 design at preview length `n` from the plant-sized solutions (O(N)). An
    /// error when its costs leave the doubles: the norm without preview is the largest
    /// of them (preview only removes cost, eq. 4.48).
    pub fn h2(plant: &H2Plant, n: usize) -> Result<Self> {
        costs_in_range(&plant.solution.analysis)?;
        Ok(Self::h2_in_working_units(&plant.solution, n)?.in_units_of_the_user(&plant.units))
    }

    /// The controller and full-information gain of a synthesis in the working units
    /// `units` brought to the user's.
    fn in_units_of_the_user(self, units: &IoScaling) -> Self {
        Synthesis {
            controller: units.restore_preview_controller(&self.controller),
            full_information_gain: self.full_information_gain.as_ref().map(|g| units.restore_gain(g)),
            ..self
        }
    }

    /// An H∞ synthesis of the problem with every exogenous input counted in `unit`
    /// ([`PreviewProblem::in_one_exogenous_unit`]) as one of the design's: its levels
    /// times the unit, and a full-information gain's columns on η_r and w times it (K̄
    /// acts on y and r, which are the design's). Unchanged when the unit is 1.
    fn per_exogenous_unit(self, unit: f64, problem: &PreviewProblem) -> Self {
        if unit == 1.0 {
            return self;
        }
        let ch = problem.channels;
        let first = problem.augmented_order();
        let exogenous = first..first + ch.r + ch.w;
        Synthesis {
            full_information_gain: self.full_information_gain.map(|g| columns_times(g, exogenous, unit)),
            closed_loop_norm: self.closed_loop_norm * unit,
            hinf: self.hinf.map(|h| h.times(unit)),
            ..self
        }
    }

    /// [`Synthesis::h2`] before the controller is brought to the user's units.
    fn h2_in_working_units(plant: &PlantSolution, n: usize) -> Result<Self> {
        let d = plant.design(n)?;
        let (controller, gain) = match d.output_feedback {
            Some(of) => (of.controller, None),
            None => {
                let gain = d.full_information.gain();
                let k = PreviewController::full_information(&gain, n, &plant.parts, &plant.wr, plant.domain())?;
                (k, Some(on_the_designs_eta(gain, plant, n)))
            }
        };
        Ok(Synthesis {
            controller,
            full_information_gain: gain,
            closed_loop_norm: d.norm,
            hinf: None,
            analysis: Some(d.analysis),
            riccati: std::iter::once(&plant.control.report)
                .chain(plant.estimator.as_ref().and_then(|e| e.report.as_ref()))
                .cloned()
                .collect(),
        })
    }

    /// Noisy preview ([`super::noisy`]): the brute-force full-order controller on
    /// `[y; r(k) + σ·n(k)]` in the runnable form, its columns on r(k−N) … r(k−1) zero (it
    /// reads no window: its own state estimates the delay line), so the loop runs it as
    /// any other K̄ with the measured r(k) as its newest sample.
    fn noisy(problem: &PreviewProblem, sigma: f64) -> Result<Self> {
        let solved = super::noisy::solve(problem, sigma)?;
        let k = &solved.controller;
        let (q, lr, n) = (problem.channels.y, problem.channels.r, problem.preview);
        let on_window = |mat: &Matrix| {
            let rows = mat.nrows();
            hstack(&[&sub(mat, 0, 0, rows, q), &zeros(rows, n * lr), &sub(mat, 0, q, rows, lr)])
        };
        let windowed = StateSpace { b: on_window(&k.b), d: on_window(&k.d), ..k.clone() };
        Ok(Synthesis {
            controller: PreviewController::from_state_space(&windowed, q, lr, n)?,
            full_information_gain: None,
            closed_loop_norm: solved.norm,
            hinf: None,
            analysis: None,
            riccati: solved.riccati,
        })
    }

    /// The efficient H∞ synthesis (chapters 6–7): at the design's γ, the central
    /// controller of Algorithm 6.1 or 6.2, or [`crate::error::Error::GammaTooLow`]
    /// naming the optimum; with `"gamma": null`, the optimum bracketed from γ_low.
    fn hinf(information: Information, gamma: Option<f64>, problem: &PreviewProblem, levels: Levels) -> Result<Self> {
        let p = problem.partitions();
        let domain = problem.g.domain;
        let (q, lr, n) = (problem.channels.y, problem.channels.r, problem.preview);
        let with_optimum = levels == Levels::WithOptimum;
        let gamma_low = || -> Result<f64> { Ok(hinf::gamma_low(&hinf::PreviewData::new(problem)?)?.gamma) };
        // The optimum first (when asked for), so that a level below it is refused with it.
        let (controller, gain, gamma, stepped_around, optimum, low, riccati) = match information {
            Information::Full => {
                let (chosen, opt) = match gamma {
                    None => {
                        let o = hinf::optimal_hinf_full_information(problem)?;
                        (o.design.clone(), Some(o))
                    }
                    Some(g) => {
                        let o = with_optimum.then(|| hinf::optimal_hinf_full_information(problem)).transpose()?;
                        (hinf::hinf_full_information(problem, g)?, o)
                    }
                };
                let low = opt.as_ref().map_or_else(gamma_low, |o| Ok(o.gamma_low.gamma))?;
                let optimum = opt.map(|o| Optimum { gamma_opt: o.design.gamma, lower: o.lower });
                let gain = chosen.gain.matrix();
                let k = PreviewController::full_information(&gain, n, &p, &OuterWeight::new(problem)?, domain)?;
                (k, Some(gain), chosen.gamma, chosen.stepped_around, optimum, low, chosen.riccati)
            }
            Information::Output => {
                let (chosen, opt) = match gamma {
                    None => {
                        let o = hinf::optimal_hinf_output_feedback(problem)?;
                        (o.design.clone(), Some(o))
                    }
                    Some(g) => {
                        let o = with_optimum.then(|| hinf::optimal_hinf_output_feedback(problem)).transpose()?;
                        (hinf::hinf_output_feedback(problem, g)?, o)
                    }
                };
                let low = opt.as_ref().map_or_else(gamma_low, |o| Ok(o.gamma_low.gamma))?;
                let optimum = opt.map(|o| Optimum { gamma_opt: o.design.gamma, lower: o.lower });
                let k = PreviewController::from_state_space(&chosen.controller, q, lr, n)?;
                (k, None, chosen.gamma, chosen.stepped_around, optimum, low, chosen.riccati)
            }
        };
        Ok(Synthesis {
            controller,
            full_information_gain: gain,
            closed_loop_norm: gamma,
            hinf: Some(HinfLevels { gamma, gamma_low: low, optimum, stepped_around }),
            analysis: None,
            riccati,
        })
    }

    /// The preview length N of K̄.
    pub fn preview(&self) -> usize {
        self.controller.preview
    }
}

/// An error when the H2 norm without preview, the largest of the design's costs, is not
/// finite; it names `weights.Wr` when an extreme Wr's size is what makes it so.
fn costs_in_range(analysis: &PreviewAnalysis) -> Result<()> {
    if analysis.zero_preview_norm().is_finite() {
        return Ok(());
    }
    Err(match analysis.eta_unit {
        1.0 => Error::numerical(
            "the H2 synthesis",
            "its closed-loop norm came out infinite or NaN: an intermediate product overflowed or a near-singular matrix was inverted; rescale the plant and weights so that their entries and the achievable norm are closer to 1",
        ),
        unit => Error::input(
            "weights.Wr",
            format!(
                "its largest entry is about 2^{} in size, and the closed-loop H2 norm, which grows with it, would exceed the largest double (1.8e308)",
                unit.log2()
            ),
            "express r, or the regulated outputs z, in smaller units",
        ),
    })
}

/// A full-information gain on `[x_g; x_p; x_r; η_r; w]` of `plant` at preview `n`, with
/// η_r in the problem's unit, as one on the design's η_r: its η_r columns times the unit
/// ([`crate::preview::PreviewProblem::eta_unit`]; the same gain when it is 1).
fn on_the_designs_eta(gain: Matrix, plant: &PlantSolution, n: usize) -> Matrix {
    let lr = plant.wr.dr.nrows();
    let first = plant.parts.ag.nrows() + n * lr + plant.wr.order();
    columns_times(gain, first..first + lr, plant.analysis.eta_unit)
}

/// `m` with its columns `columns` times `factor` (M·D, D diagonal).
fn columns_times(m: Matrix, columns: std::ops::Range<usize>, factor: f64) -> Matrix {
    let d: Vec<f64> = (0..m.ncols()).map(|j| if columns.contains(&j) { factor } else { 1.0 }).collect();
    scale_columns(&m, &d)
}
