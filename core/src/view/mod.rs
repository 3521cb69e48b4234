//! Everything the page shows for one design, as plain data computed natively or in the
//! page's Web Worker: the numbers, the controller's poles and zeros, step responses for
//! several N, the Bode magnitudes of T(r→e) and T(r→u), the γ%,imp curve over N
//! ([`View`], [`Session::compute`]), and the closed-loop simulations Play runs
//! ([`simulation`], [`rig`]). The page's charts draw from this data alone.
//!
//! Everything is a projection of the design's [`Synthesis`] and costs O(N) per edit:
//! the step responses and the simulator run K̄ with its shift register
//! ([`closed_loop`], [`step`]), the frequency response sums the FIR taps by Horner's
//! rule ([`frequency`]), and nothing forms a matrix of order ng + N·lr (apart from the
//! zeros of short preview paths, [`pole_zero`]). A [`Session`] keeps what an edit does
//! not change: the plant-sized H2 solutions (independent of N), the syntheses at the
//! other step lengths and the gauge's search, so moving N or γ redoes only what depends
//! on them.

pub mod closed_loop;
pub mod figures;
pub mod frequency;
pub mod noisy;
pub mod pole_zero;
pub mod preview_gains;
pub mod reference;
pub mod requirements;
pub mod rig;
mod series;
pub mod simulation;
pub mod step;
pub mod trace;
pub mod walk;

pub use series::Series;

use crate::design::{Design, H2Plant, Levels, Norm, Synthesis};
use crate::error::{Error, Result};
use crate::h2::PreviewAnalysis;
use crate::linalg::c64;
use crate::lti::log_frequency_grid;
use crate::preview::Information;
use crate::setups::SetupKind;
use closed_loop::OutputSignal;
use serde::{Deserialize, Serialize};
use std::rc::Rc;

/// The share of the possible H2 improvement the gauge marks (thesis §4.5, §8: 99 %).
pub const GAUGE_TARGET_PERCENT: f64 = 99.0;
/// The longest preview searched for the gauge's target.
const MAX_GAUGE_PREVIEW: usize = 100_000;
/// Points of the Bode plot, from 10⁻⁴ of the Nyquist frequency to it.
const BODE_POINTS: usize = 240;
/// Series longer than this are thinned for the page.
const MAX_POINTS: usize = 2000;
/// Syntheses a [`Session`] keeps (the step chart's lengths and recent N and γ).
const KEPT_SYNTHESES: usize = 24;

/// A complex number as the page sees it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Complex {
    pub re: f64,
    pub im: f64,
}

impl From<c64> for Complex {
    fn from(c: c64) -> Self {
        Complex { re: c.re, im: c.im }
    }
}

/// The unit step response of the loop for one preview length.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct StepResponse {
    pub preview: usize,
    /// The closed-loop norm of the design at this N.
    pub closed_loop_norm: f64,
    /// Time in seconds; 0 is when the plant's reference r(k − N) steps (the controller
    /// sees the step N samples earlier).
    pub t: Series,
    pub reference: Series,
    pub output: Series,
    pub control: Series,
    /// Rise, overshoot, settling, steady-state error, peak |u|, anticipation.
    pub figures: figures::StepFigures,
}

/// Bode magnitudes (absolute, not dB) of the loop from the previewed r₁.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct BodeView {
    /// rad/s.
    pub omega: Series,
    /// |T(r→e)|: to the first regulated output before weighting (e for tracking).
    pub error: Series,
    /// |T(r→u)|: to the first control.
    pub control: Series,
}

/// γ%,imp (eq. 4.49) against N.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct GammaImpCurve {
    pub preview: Series,
    pub percent: Series,
}

/// Everything the page shows for a design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct View {
    /// "h2" or "hinf".
    pub norm: String,
    /// "full" or "output".
    pub information: String,
    pub preview: usize,
    /// Ts in seconds.
    pub sample_time: f64,
    /// h2: ‖T[η_r; w]→z‖₂; hinf: the level γ the controller achieves.
    pub closed_loop_norm: f64,
    /// hinf: the level of the controller, the optimum γ_opt and the bound γ_low.
    pub gamma: Option<f64>,
    pub gamma_opt: Option<f64>,
    pub gamma_low: Option<f64>,
    /// Robust preview tracking (§1.4.3, Fig. 1.9): 1/γ, the size ‖[ΔM ΔN]‖∞ of the
    /// coprime-factor perturbations the loop is guaranteed to tolerate. The step
    /// responses' norms give it at their N too.
    pub robustness_margin: Option<f64>,
    /// The H2 analysis of §4.5 (for hinf designs, of the H2 full-information problem).
    pub gamma_imp_percent: Option<f64>,
    /// The smallest N with γ%,imp ≥ 99 %.
    pub preview_for99: Option<usize>,
    pub zero_preview_norm: Option<f64>,
    pub infinite_preview_norm: Option<f64>,
    /// The order of the runnable controller K̄ (its IIR part; the window adds N·lr taps).
    pub controller_order: usize,
    /// The time the design's synthesis took, ms.
    pub synthesis_ms: f64,
    /// Poles of K̄ (with the N·lr poles of its window at the origin) and the zeros of its
    /// preview path r(k) → u.
    pub poles: Vec<Complex>,
    pub zeros: Vec<Complex>,
    /// Whether `zeros` was computed (only for square r → u paths up to order 150).
    pub zeros_computed: bool,
    /// The name of the plotted output signal ("zg" or "z₁").
    pub output_label: String,
    pub steps: Vec<StepResponse>,
    pub bode: BodeView,
    pub gamma_imp_curve: GammaImpCurve,
    /// The design's gains on the reference j samples ahead (none for noisy preview,
    /// whose controller has no window).
    pub preview_gains: preview_gains::PreviewGains,
    /// Noisy preview only (`setup.preview_noise` > 0): the full-order design (its
    /// benefit of preview against σ is [`noisy::benefit`], computed apart).
    pub noisy_preview: Option<noisy::NoisyPreview>,
    /// Remarks to show with the numbers.
    pub notes: Vec<String>,
}

/// The default preview lengths of the step chart: 0, N/4, N/2 and N.
pub fn default_steps(n: usize) -> Vec<usize> {
    let mut v = vec![0, n / 4, n / 2, n];
    v.dedup();
    v
}

/// Computes the view of `design` with step responses for the preview lengths `steps`,
/// from scratch. `clock_ms` reads a clock in milliseconds.
pub fn compute(design: &Design, steps: &[usize], clock_ms: &dyn Fn() -> f64) -> Result<View> {
    Session::default().compute(design, steps, clock_ms)
}

/// A synthesis of one plant: N, the bits of γ, whether the H∞ optimum was searched.
type SynthesisKey = (usize, Option<u64>, bool);

/// What a [`Session`] keeps for one plant (the design without N, γ and the step list).
#[derive(Debug, Clone)]
struct PlantCache {
    key: String,
    /// H2 designs: the plant-sized solutions of the design's information structure;
    /// H∞ designs: those of the H2 full-information problem (for γ%,imp), if it has one;
    /// none for noisy preview.
    h2: Option<Rc<H2Plant>>,
    /// The gauge's N for 99 % (searched once per plant).
    preview_for99: Option<Option<usize>>,
    /// γ%,imp for N = 0, 1, … as far as asked so far (each length's is a prefix).
    curve: Vec<f64>,
    /// Syntheses by their [`SynthesisKey`], newest last.
    syntheses: Vec<(SynthesisKey, Rc<Synthesis>)>,
}

/// The view computations of one page (or test) session, keeping what an edit does not
/// change (module documentation). A design with another plant, weights, norm or
/// information structure starts afresh.
#[derive(Debug, Clone, Default)]
pub struct Session {
    plant: Option<PlantCache>,
}

impl Session {
    /// The view of `design` with step responses for the preview lengths `steps`.
    pub fn compute(&mut self, design: &Design, steps: &[usize], clock_ms: &dyn Fn() -> f64) -> Result<View> {
        let start = clock_ms();
        let main = self.synthesis(design, design.preview, Levels::WithOptimum)?;
        let synthesis_ms = clock_ms() - start;
        let output = OutputSignal::of(design);
        let mut notes = Vec::new();
        let noisy = design.noisy_preview();
        let (poles, zeros, zeros_computed) = if noisy {
            (pole_zero::iir_poles(&main.controller)?, Vec::new(), false)
        } else {
            pole_zero::pole_zero(&main.controller)?
        };
        let noisy_preview = noisy::noisy_preview(design, &main, &mut notes);
        if !zeros_computed && !noisy {
            notes.push(format!(
                "zeros of the preview path are not shown: they are found for a square r → u path up to order {} (nk + N·lr), where they take a few milliseconds; their cost grows as the order squared",
                pole_zero::MAX_ZERO_ORDER
            ));
        }
        if design.information == Information::Full {
            notes.push(
                "full information: K̄ runs the gain on a copy of the weighted plant and of Wr, exact for w = 0".into(),
            );
        }
        if output == OutputSignal::TrackedFromIncrements {
            notes.push(
                "servo setup: the step responses show the tracked output zg and the control u for a unit step of the reference, read from the loop, whose previewed input is the reference's increment; the Bode magnitudes are from that increment".into(),
            );
        }
        if design.norm == Norm::Hinf {
            notes
                .push("γ%,imp and the H2 norms are those of the H2 full-information design of the same problem".into());
            notes.push(
                "γ and γopt here are decided by the O(N) existence tests alone; `preview synth` also checks them independently (the closed loop's own norm and the brute force, up to augmented order 40)"
                    .into(),
            );
        }
        let analysis = self.analysis(design, &main);
        let preview_for99 = self.preview_for99(analysis.as_ref());
        let curve_max = (2 * design.preview).max(preview_for99.map_or(0, |n| n + n / 4)).clamp(50, MAX_GAUGE_PREVIEW);
        let curve = analysis.as_ref().map(|a| self.gamma_imp_curve(a, curve_max)).unwrap_or_default();
        let step_views = self.step_responses(design, &main, steps, output, &mut notes)?;
        let levels = main.hinf.as_ref();
        Ok(View {
            norm: if design.norm == Norm::H2 { "h2" } else { "hinf" }.into(),
            information: if design.information == Information::Full { "full" } else { "output" }.into(),
            preview: design.preview,
            sample_time: design.ts,
            closed_loop_norm: main.closed_loop_norm,
            gamma: levels.map(|h| h.gamma),
            robustness_margin: levels
                .filter(|_| design.setup_kind() == Some(SetupKind::RobustTracking))
                .map(|h| 1.0 / h.gamma),
            gamma_opt: levels.and_then(|h| h.optimum.map(|o| o.gamma_opt)),
            gamma_low: levels.map(|h| h.gamma_low),
            gamma_imp_percent: analysis.as_ref().map(|a| a.gamma_imp_percent(design.preview)),
            preview_for99,
            zero_preview_norm: analysis.as_ref().map(|a| a.zero_preview_norm()),
            infinite_preview_norm: analysis.as_ref().map(|a| a.infinite_preview_norm()),
            controller_order: main.controller.order(),
            synthesis_ms,
            poles,
            zeros,
            zeros_computed,
            output_label: output.label().into(),
            steps: step_views,
            bode: bode(design, &main)?,
            gamma_imp_curve: thin_curve(&curve),
            preview_gains: if noisy { Default::default() } else { preview_gains::preview_gains(&main.controller) },
            noisy_preview,
            notes,
        })
    }

    /// The cache of `design`'s plant, made afresh when the plant changed.
    fn plant(&mut self, design: &Design) -> Result<&mut PlantCache> {
        let key = plant_key(design)?;
        if self.plant.as_ref().is_none_or(|p| p.key != key) {
            let problem = design.to_problem_with_preview(0)?;
            let h2 = match design.norm {
                // Noisy preview is brute force at every N: nothing plant-sized to keep.
                _ if design.noisy_preview() => None,
                Norm::H2 => Some(Rc::new(H2Plant::solve(&problem, design.information)?)),
                Norm::Hinf => H2Plant::solve(&problem, Information::Full).ok().map(Rc::new),
            };
            self.plant = Some(PlantCache { key, h2, preview_for99: None, curve: Vec::new(), syntheses: Vec::new() });
        }
        // Set just above.
        self.plant.as_mut().ok_or_else(|| Error::numerical("the view session", "lost its plant"))
    }

    /// The design at preview length `n` (and the design's γ): H2 from the plant-sized
    /// solutions in O(N), H∞ synthesised; kept for the next edits either way.
    pub fn synthesis(&mut self, design: &Design, n: usize, levels: Levels) -> Result<Rc<Synthesis>> {
        let cache = self.plant(design)?;
        let optimum = levels == Levels::WithOptimum && design.norm == Norm::Hinf;
        let key = (n, design.gamma.map(f64::to_bits), optimum);
        if let Some((_, s)) = cache.syntheses.iter().find(|(k, _)| *k == key) {
            return Ok(s.clone());
        }
        let s = Rc::new(match (&cache.h2, design.norm) {
            (Some(plant), Norm::H2) => Synthesis::h2(plant, n)?,
            _ => Synthesis::of_problem(design, &design.to_problem_with_preview(n)?, levels)?,
        });
        if cache.syntheses.len() == KEPT_SYNTHESES {
            cache.syntheses.remove(0);
        }
        cache.syntheses.push((key, s.clone()));
        Ok(s)
    }

    /// The §4.5 analysis shown with the design (of the H2 full-information problem for
    /// an H∞ design).
    fn analysis(&self, design: &Design, main: &Synthesis) -> Option<PreviewAnalysis> {
        match design.norm {
            Norm::H2 => main.analysis.clone(),
            Norm::Hinf => self.plant.as_ref().and_then(|p| p.h2.as_ref()).map(|p| p.solution.analysis.clone()),
        }
    }

    /// The smallest N with γ%,imp ≥ 99 %, searched once per plant.
    fn preview_for99(&mut self, analysis: Option<&PreviewAnalysis>) -> Option<usize> {
        let cache = self.plant.as_mut()?;
        *cache
            .preview_for99
            .get_or_insert_with(|| analysis.and_then(|a| a.smallest_preview(GAUGE_TARGET_PERCENT, MAX_GAUGE_PREVIEW)))
    }

    /// γ%,imp for N = 0 … `n_max`, extended only when a longer curve is asked for.
    fn gamma_imp_curve(&mut self, analysis: &PreviewAnalysis, n_max: usize) -> Vec<f64> {
        let Some(cache) = self.plant.as_mut() else { return analysis.gamma_imp_curve(n_max) };
        if cache.curve.len() <= n_max {
            cache.curve = analysis.gamma_imp_curve(n_max);
        }
        cache.curve[..=n_max].to_vec()
    }

    /// The unit step responses for each preview length in `steps` (the design's own N
    /// uses `main`; the others are the design at their N, kept in the session), on a
    /// common time axis; a response that leaves the range of doubles is shown up to
    /// there, with a note.
    fn step_responses(
        &mut self,
        design: &Design,
        main: &Rc<Synthesis>,
        steps: &[usize],
        output: OutputSignal,
        notes: &mut Vec<String>,
    ) -> Result<Vec<StepResponse>> {
        let controllers = steps
            .iter()
            .map(|&n| if n == design.preview { Ok(main.clone()) } else { self.synthesis_for_step(design, n) })
            .collect::<Result<Vec<_>>>()?;
        let refs: Vec<&Synthesis> = controllers.iter().map(|k| &**k).collect();
        let runs = step::step_runs(design, &refs, output)?;
        for r in runs.iter().filter(|r| r.diverged) {
            notes.push(format!(
                "the step response at N = {} grows beyond the range of doubles after t = {} s and is shown up to there: the simulated loop is unstable in floating point (an unstable plant amplifies the rounding errors of the copy of the plant a full-information K̄ runs on, or the design leaves a mode uncontrolled)",
                r.preview,
                crate::error::short(r.t.last().copied().unwrap_or(0.0))
            ));
        }
        Ok(runs
            .into_iter()
            .map(|r| StepResponse {
                preview: r.preview,
                closed_loop_norm: r.closed_loop_norm,
                t: thin(&r.t),
                reference: thin(&r.reference),
                output: thin(&r.output),
                control: thin(&r.control),
                figures: r.figures(),
            })
            .collect())
    }

    /// The design at another preview length for the step chart: at the design's H∞ level
    /// when that level is achievable there, at that N's optimum otherwise (a shorter
    /// preview needs a larger γ); each response carries the level it was drawn at.
    fn synthesis_for_step(&mut self, design: &Design, n: usize) -> Result<Rc<Synthesis>> {
        match self.synthesis(design, n, Levels::AsAsked) {
            Err(Error::GammaTooLow { .. }) if design.gamma.is_some() => {
                self.synthesis(&Design { gamma: None, ..design.clone() }, n, Levels::AsAsked)
            }
            other => other,
        }
    }
}

/// What identifies a design's plant for the [`Session`]: the design without N and γ.
fn plant_key(design: &Design) -> Result<String> {
    let plant = Design { preview: 0, gamma: None, ..design.clone() };
    serde_json::to_string(&plant).map_err(|e| Error::numerical("the view session's design key", e.to_string()))
}

/// Every `stride`-th entry so that at most [`MAX_POINTS`] remain (the last one kept).
fn thin(v: &[f64]) -> Series {
    let stride = v.len().div_ceil(MAX_POINTS).max(1);
    let mut out: Vec<f64> = v.iter().step_by(stride).copied().collect();
    if stride > 1 && (v.len() - 1) % stride != 0 {
        out.extend(v.last());
    }
    Series(out)
}

fn thin_curve(curve: &[f64]) -> GammaImpCurve {
    let n: Vec<f64> = (0..curve.len()).map(|i| i as f64).collect();
    GammaImpCurve { preview: thin(&n), percent: thin(curve) }
}

/// |T(r→e)| and |T(r→u)| from 10⁻⁴ of the Nyquist frequency to it.
fn bode(design: &Design, k: &Synthesis) -> Result<BodeView> {
    let nyquist = std::f64::consts::PI / design.ts;
    let omega = log_frequency_grid(1e-4 * nyquist, nyquist, BODE_POINTS)?;
    let response = frequency::frequency_response(design, &k.controller, &omega)?;
    Ok(BodeView {
        error: Series(response.iter().map(|(e, _)| e.norm()).collect()),
        control: Series(response.iter().map(|(_, u)| u.norm()).collect()),
        omega: Series(omega),
    })
}
