//! `preview synth`: from a [`Design`] to its [`SynthesisResult`] (DESIGN §5).
//!
//! `"method": "brute-force"` assembles the augmented plant P of DESIGN §1 and runs the
//! generalised regulator of [`crate::regulator`] on it (thesis §4.2.1, §4.3.1, §6.2.1,
//! §6.3.1). `"method": "efficient"` runs the H2 synthesis of chapter 4 ([`crate::h2`]:
//! plant-sized Riccati equations, the low-order controller K̄ of (4.42) and the cost
//! analysis of §4.5) and the H∞ synthesis of chapters 6–7 ([`crate::hinf`]: the recursive
//! reduction of Algorithm 6.1, Algorithm 6.2 with the low-order K̄ of (6.79), γ_low of
//! Lemma 7.5 and the optimal-γ search that steps around point-set failures, §7.3).

use super::{
    Controller, Design, H2Summary, HinfSummary, Information, Method, Norm, PointSetLevel, SignalBlock, SynthesisResult,
};
use crate::error::Result;
use crate::h2;
use crate::hinf::{self, PointSetFailure};
use crate::lti::StateSpace;
use crate::preview::{AugmentedDims, PreviewProblem};
use crate::regulator::{
    FullInformationGain, GAMMA_RELATIVE_TOLERANCE, GeneralizedPlant, h2_full_information, h2_output_feedback,
    hinf_full_information, hinf_output_feedback, optimal_hinf_full_information, optimal_hinf_output_feedback,
};

/// Synthesises the controller a design asks for. `clock` returns the time in seconds
/// from any fixed origin (e.g. `std::time::Instant` natively, `performance.now()/1000`
/// in a browser); the result's `seconds` is the time the synthesis took by it.
pub fn synthesize(design: &Design, clock: &dyn Fn() -> f64) -> Result<SynthesisResult> {
    let start = clock();
    let problem = design.to_problem()?;
    // The method-specific routes leave `seconds` at 0; it is set here, once, for all.
    let mut result = match design.method {
        Method::Efficient => match design.norm {
            Norm::H2 => efficient_h2(design, &problem),
            Norm::Hinf => efficient_hinf(design, &problem),
        },
        Method::BruteForce => brute_force(design, &problem),
    }?;
    result.seconds = clock() - start;
    result.check_finite()?;
    Ok(result)
}

/// The regulator's plant for `problem` (full-information variant when asked).
fn regulator_plant(problem: &PreviewProblem) -> Result<(GeneralizedPlant, AugmentedDims)> {
    let p = problem.augmented()?;
    Ok((p.generalized_plant()?, p.dims))
}

/// The block sizes of the augmented plant of `problem` (DESIGN §1), without forming it.
fn preview_dims(problem: &PreviewProblem) -> AugmentedDims {
    let ch = problem.channels;
    AugmentedDims {
        ng: problem.g.order(),
        np: problem.preview * ch.r,
        nr: problem.wr.order(),
        eta_r: ch.r,
        w: ch.w,
        u: ch.u,
        z: ch.z,
        y: ch.y,
    }
}

/// The input blocks of a full-information gain: `[x_g; x_p; x_r; η_r; w]`.
fn full_information_inputs(d: &AugmentedDims) -> Vec<SignalBlock> {
    vec![
        SignalBlock::new("x_g", d.ng),
        SignalBlock::new("x_p", d.np),
        SignalBlock::new("x_r", d.nr),
        SignalBlock::new("eta_r", d.eta_r),
        SignalBlock::new("w", d.w),
    ]
}

/// The input blocks of the full-order output-feedback controller: `[y; r(k)]`.
fn output_feedback_inputs(d: &AugmentedDims) -> Vec<SignalBlock> {
    vec![SignalBlock::new("y", d.y), SignalBlock::new("r(k)", d.eta_r)]
}

/// The input blocks of the low-order controller K̄ of (4.42): `[y; r(k−N); …; r(k)]`.
fn low_order_inputs(problem: &PreviewProblem) -> Vec<SignalBlock> {
    let ch = problem.channels;
    vec![SignalBlock::new("y", ch.y), SignalBlock::new("r(k-N);...;r(k)", (problem.preview + 1) * ch.r)]
}

/// The efficient H2 synthesis of chapter 4 with the §4.5 analysis.
fn efficient_h2(design: &Design, problem: &PreviewProblem) -> Result<SynthesisResult> {
    let information = match design.information {
        Information::Full => h2::Information::Full,
        Information::Output => h2::Information::Output,
    };
    let d = h2::synthesize(problem, information)?;
    let controller = match &d.output_feedback {
        None => {
            Controller::full_information(&d.full_information.gain(), full_information_inputs(&preview_dims(problem)))
        }
        Some(of) => Controller::output_feedback(&of.controller.state_space(), low_order_inputs(problem)),
    };
    Ok(SynthesisResult {
        closed_loop_norm: d.norm,
        h2: Some(H2Summary {
            zero_preview: d.analysis.zero_preview_norm(),
            infinite_preview: Some(d.analysis.infinite_preview_norm()),
            gamma_imp_percent: Some(d.gamma_imp_percent()),
        }),
        hinf: None,
        controller,
        seconds: 0.0,
        notes: Vec::new(),
    })
}

/// What an efficient H∞ synthesis returned, in the form the result needs.
struct HinfOutcome {
    gamma: f64,
    controller: Controller,
    gamma_low: f64,
    stepped_around: Vec<PointSetFailure>,
    /// γ_opt ∈ [lower, gamma] (optimal designs only).
    lower: Option<f64>,
}

/// The efficient H∞ synthesis (chapters 6–7): at the design's γ, the central controller
/// of Algorithm 6.1 (full information, (6.5)) or Algorithm 6.2 (output information, the
/// low-order K̄ of (6.79)), or [`crate::error::Error::GammaTooLow`] naming the optimum;
/// with `"gamma": null`, the optimum bracketed from γ_low (Lemma 7.5) to a relative
/// [`hinf::GAMMA_RELATIVE_TOLERANCE`].
fn efficient_hinf(design: &Design, problem: &PreviewProblem) -> Result<SynthesisResult> {
    let fi_controller = |g: &FullInformationGain| {
        Controller::full_information(&g.matrix(), full_information_inputs(&preview_dims(problem)))
    };
    let of_controller = |k: &StateSpace| Controller::output_feedback(k, low_order_inputs(problem));
    let gamma_low = || -> Result<f64> { Ok(hinf::gamma_low(&hinf::PreviewData::new(problem)?)?.gamma) };
    let outcome = match (design.gamma, design.information) {
        (Some(g), Information::Full) => {
            let d = hinf::hinf_full_information(problem, g)?;
            HinfOutcome {
                gamma: d.gamma,
                controller: fi_controller(&d.gain),
                gamma_low: gamma_low()?,
                stepped_around: d.stepped_around,
                lower: None,
            }
        }
        (Some(g), Information::Output) => {
            let d = hinf::hinf_output_feedback(problem, g)?;
            HinfOutcome {
                gamma: d.gamma,
                controller: of_controller(&d.controller),
                gamma_low: gamma_low()?,
                stepped_around: d.stepped_around,
                lower: None,
            }
        }
        (None, Information::Full) => {
            let o = hinf::optimal_hinf_full_information(problem)?;
            HinfOutcome {
                gamma: o.design.gamma,
                controller: fi_controller(&o.design.gain),
                gamma_low: o.gamma_low.gamma,
                stepped_around: o.stepped_around,
                lower: Some(o.lower),
            }
        }
        (None, Information::Output) => {
            let o = hinf::optimal_hinf_output_feedback(problem)?;
            HinfOutcome {
                gamma: o.design.gamma,
                controller: of_controller(&o.design.controller),
                gamma_low: o.gamma_low.gamma,
                stepped_around: o.stepped_around,
                lower: Some(o.lower),
            }
        }
    };
    Ok(hinf_result(design, outcome))
}

/// The result of an efficient H∞ synthesis, with notes on the search and on every level
/// stepped around (§7.3).
fn hinf_result(design: &Design, o: HinfOutcome) -> SynthesisResult {
    let mut notes = Vec::new();
    if let Some(lower) = o.lower {
        notes.push(format!(
            "gamma is the smallest level found feasible by bisection up from gamma_low (thesis Lemma 7.5), to a relative {:e}: the optimum lies in [{lower}, {}]; the controller achieves gamma",
            hinf::GAMMA_RELATIVE_TOLERANCE,
            o.gamma
        ));
    }
    if let Some(asked) = design.gamma.filter(|&g| g != o.gamma) {
        notes.push(format!(
            "gamma = {asked} is a point-set failure of the reduction (thesis §7.3); the controller is the central one at the level {} beside it",
            o.gamma
        ));
    }
    if !o.stepped_around.is_empty() {
        notes.push(format!(
            "{} level(s) of gamma gave no verdict because a reduction step or the reduced Riccati equation was singular there (thesis §7.3); they were stepped around and are listed in hinf.point_set_failures",
            o.stepped_around.len()
        ));
    }
    SynthesisResult {
        closed_loop_norm: o.gamma,
        h2: None,
        hinf: Some(HinfSummary {
            gamma: o.gamma,
            gamma_low: Some(o.gamma_low),
            point_set_failures: o
                .stepped_around
                .into_iter()
                .map(|f| PointSetLevel { gamma: f.gamma, detail: f.detail })
                .collect(),
        }),
        controller: o.controller,
        seconds: 0.0,
        notes,
    }
}

fn brute_force(design: &Design, problem: &PreviewProblem) -> Result<SynthesisResult> {
    let (p, dims) = regulator_plant(problem)?;
    match design.norm {
        Norm::H2 => brute_force_h2(design, &p, &dims),
        Norm::Hinf => brute_force_hinf(design, &p, &dims),
    }
}

/// The optimal H2 norm and controller for `p` with the design's information.
fn h2_solve(p: &GeneralizedPlant, dims: &AugmentedDims, information: Information) -> Result<(f64, Controller)> {
    Ok(match information {
        Information::Full => {
            let fi = h2_full_information(p)?;
            (fi.norm, Controller::full_information(&fi.gain.matrix(), full_information_inputs(dims)))
        }
        Information::Output => {
            let of = h2_output_feedback(p)?;
            (of.norm, Controller::output_feedback(&of.controller, output_feedback_inputs(dims)))
        }
    })
}

/// H2 at N and, by a second brute-force solve, at N = 0.
fn brute_force_h2(design: &Design, p: &GeneralizedPlant, dims: &AugmentedDims) -> Result<SynthesisResult> {
    let (norm, controller) = h2_solve(p, dims, design.information)?;
    let zero_preview = if design.preview == 0 {
        norm
    } else {
        let (p0, dims0) = regulator_plant(&design.to_problem_with_preview(0)?)?;
        h2_solve(&p0, &dims0, design.information)?.0
    };
    Ok(SynthesisResult {
        closed_loop_norm: norm,
        h2: Some(H2Summary { zero_preview, infinite_preview: None, gamma_imp_percent: None }),
        hinf: None,
        controller,
        seconds: 0.0,
        notes: vec![
            "h2.infinite_preview and h2.gamma_imp_percent are null: they come from the low-order analysis of thesis §4.5 (eqs. 4.48, 4.49), which \"method\": \"brute-force\" does not run".to_string(),
        ],
    })
}

/// H∞ at the design's γ, or at the optimum found by bisection.
fn brute_force_hinf(design: &Design, p: &GeneralizedPlant, dims: &AugmentedDims) -> Result<SynthesisResult> {
    let (gamma, controller) = match (design.gamma, design.information) {
        (Some(g), Information::Full) => {
            let fi = hinf_full_information(p, g)?.map_err(|why| why.into_error(g))?;
            (g, Controller::full_information(&fi.gain.matrix(), full_information_inputs(dims)))
        }
        (Some(g), Information::Output) => {
            let of = hinf_output_feedback(p, g)?.map_err(|why| why.into_error(g))?;
            (g, Controller::output_feedback(&of.controller, output_feedback_inputs(dims)))
        }
        (None, Information::Full) => {
            let opt = optimal_hinf_full_information(p)?;
            (opt.gamma, Controller::full_information(&opt.design.gain.matrix(), full_information_inputs(dims)))
        }
        (None, Information::Output) => {
            let opt = optimal_hinf_output_feedback(p)?;
            (opt.gamma, Controller::output_feedback(&opt.design.controller, output_feedback_inputs(dims)))
        }
    };
    let mut notes = vec![
        "hinf.gamma_low is null: γ_low of thesis Lemma 7.5 comes from the efficient analysis, which \"method\": \"brute-force\" does not run".to_string(),
    ];
    if design.gamma.is_none() {
        notes.push(format!(
            "gamma is the optimal level found by bisection, to a relative {GAMMA_RELATIVE_TOLERANCE:e}; the controller achieves it"
        ));
    }
    Ok(SynthesisResult {
        closed_loop_norm: gamma,
        h2: None,
        hinf: Some(HinfSummary { gamma, gamma_low: None, point_set_failures: Vec::new() }),
        controller,
        seconds: 0.0,
        notes,
    })
}
