//! Everything the page shows for one design, computed at once (in a Web Worker on the
//! page) as plain data: the numbers, the controller's poles and zeros, step responses for
//! several N, the Bode magnitudes of T(r→e) and T(r→u), and the γ%,imp curve over N.
//! The charts (`crate::charts`) draw from this data alone.

use preview_core::design::{Design, Information, Norm};
use preview_core::error::{Error, Result};
use preview_core::linalg::{Matrix, block, c64, eigenvalues, eye, sub, zeros};
use preview_core::lti::{StateSpace, log_frequency_grid};
use serde::{Deserialize, Serialize};

use crate::closed_loop::{ClosedLoop, OutputSignal, frequency_response};
use crate::control::{Synthesis, synthesise};
use crate::series::Series;

/// The share of the possible H2 improvement the gauge marks (thesis §4.5, §8: 99 %).
pub const GAUGE_TARGET_PERCENT: f64 = 99.0;
/// The longest preview searched for the gauge's target.
const MAX_GAUGE_PREVIEW: usize = 100_000;
/// Points of the Bode plot, from 10⁻⁴ of the Nyquist frequency to it.
const BODE_POINTS: usize = 240;
/// Series longer than this are thinned for the page.
const MAX_POINTS: usize = 2000;
/// Zeros of the preview path are computed up to this order (a QZ of that size, ~0.1 s).
pub const MAX_ZERO_ORDER: usize = 150;
/// Step responses run at most this many samples after the step.
const MAX_STEP_SAMPLES: usize = 20_000;

/// A complex number as JavaScript sees it.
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
    /// Remarks to show with the numbers.
    pub notes: Vec<String>,
}

/// The default preview lengths of the step chart: 0, N/4, N/2 and N.
pub fn default_steps(n: usize) -> Vec<usize> {
    let mut v = vec![0, n / 4, n / 2, n];
    v.dedup();
    v
}

/// Computes the view of `design` with step responses for the preview lengths `steps`.
/// `clock_ms` reads a clock in milliseconds.
pub fn compute(design: &Design, steps: &[usize], clock_ms: &dyn Fn() -> f64) -> Result<View> {
    let start = clock_ms();
    let main = synthesise(design, design.preview)?;
    let synthesis_ms = clock_ms() - start;
    let output = OutputSignal::of(design);
    let mut notes = Vec::new();
    let (poles, zeros, zeros_computed) = pole_zero(&main)?;
    if !zeros_computed {
        notes.push(format!(
            "zeros of the preview path are not shown: they are computed for a square r → u path up to order {MAX_ZERO_ORDER}"
        ));
    }
    if design.information == Information::Full {
        notes.push(
            "full information: K̄ runs the gain on a copy of the weighted plant and of Wr, exact for w = 0".into(),
        );
    }
    let analysis = main.analysis.as_ref();
    let preview_for99 = analysis.and_then(|a| a.smallest_preview(GAUGE_TARGET_PERCENT, MAX_GAUGE_PREVIEW));
    if design.norm == Norm::Hinf {
        notes.push("γ%,imp and the H2 norms are those of the H2 full-information design of the same problem".into());
    }
    let curve_max = (2 * design.preview).max(preview_for99.map_or(0, |n| n + n / 4)).clamp(50, MAX_GAUGE_PREVIEW);
    let curve = analysis.map(|a| a.gamma_imp_curve(curve_max)).unwrap_or_default();
    let step_views = step_responses(design, &main, steps, output)?;
    Ok(View {
        norm: if design.norm == Norm::H2 { "h2" } else { "hinf" }.into(),
        information: if design.information == Information::Full { "full" } else { "output" }.into(),
        preview: design.preview,
        sample_time: design.ts,
        closed_loop_norm: main.closed_loop_norm,
        gamma: main.hinf.map(|h| h.gamma),
        gamma_opt: main.hinf.map(|h| h.gamma_opt),
        gamma_low: main.hinf.map(|h| h.gamma_low),
        gamma_imp_percent: analysis.map(|a| a.gamma_imp_percent(design.preview)),
        preview_for99,
        zero_preview_norm: analysis.map(|a| a.zero_preview_norm()),
        infinite_preview_norm: analysis.map(|a| a.infinite_preview_norm()),
        controller_order: main.controller.order(),
        synthesis_ms,
        poles,
        zeros,
        zeros_computed,
        output_label: output.label().into(),
        steps: step_views,
        bode: bode(design, &main)?,
        gamma_imp_curve: thin_curve(&curve),
        notes,
    })
}

/// The poles of K̄ with its window's poles at the origin, and the zeros of the preview
/// path r(k) → u (y = 0) realised with the window as states [ξ; r(k−N); …; r(k−1)].
fn pole_zero(k: &Synthesis) -> Result<(Vec<Complex>, Vec<Complex>, bool)> {
    let kb = &k.controller;
    let (nk, lr, n) = (kb.order(), k.lr, k.preview);
    let m = kb.outputs();
    let mut poles: Vec<Complex> = eigenvalues(&kb.a)?.into_iter().map(Complex::from).collect();
    poles.extend(std::iter::repeat_n(Complex { re: 0.0, im: 0.0 }, n * lr));
    let order = nk + n * lr;
    if lr != m || order > MAX_ZERO_ORDER {
        return Ok((poles, Vec::new(), false));
    }
    let np = n * lr;
    let window = |mat: &Matrix, rows: usize| (sub(mat, 0, k.q, rows, np), sub(mat, 0, k.q + np, rows, lr));
    let (b_p, b_r) = window(&kb.b, nk);
    let (d_p, d_r) = window(&kb.d, m);
    // The shift register: block i ← block i + 1, the last ← r(k).
    let mut shift = zeros(np, np);
    for i in lr..np {
        shift[(i - lr, i)] = 1.0;
    }
    let entry = if np == 0 { zeros(0, lr) } else { block(&[&[&zeros(np - lr, lr)], &[&eye(lr)]]) };
    let path = StateSpace::new(
        block(&[&[&kb.a, &b_p], &[&zeros(np, nk), &shift]]),
        block(&[&[&b_r], &[&entry]]),
        block(&[&[&kb.c, &d_p]]),
        d_r,
        kb.domain,
    )?;
    let zeros = path.zeros()?.into_iter().map(Complex::from).collect();
    Ok((poles, zeros, true))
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

/// The unit step responses for each preview length in `steps` (the design's own N uses
/// `main`; the others are synthesised at their N), on a common time axis: each is run
/// until it settles, then all are run to the longest of those lengths.
fn step_responses(
    design: &Design,
    main: &Synthesis,
    steps: &[usize],
    output: OutputSignal,
) -> Result<Vec<StepResponse>> {
    let lead = steps.iter().copied().max().unwrap_or(0);
    let lead = lead + lead / 10 + 5;
    let controllers = steps
        .iter()
        .map(|&n| if n == design.preview { Ok(main.clone()) } else { synthesise_for_step(design, n) })
        .collect::<Result<Vec<_>>>()?;
    let mut length = 0;
    for k in &controllers {
        length = length.max(step_response(design, k, lead, output, None)?.1);
    }
    controllers.iter().map(|k| Ok(step_response(design, k, lead, output, Some(length))?.0)).collect()
}

/// The design at another preview length for the step chart: at the design's H∞ level
/// when that level is achievable there, at that N's optimum otherwise (a shorter preview
/// needs a larger γ); each response carries the level it was drawn at.
fn synthesise_for_step(design: &Design, n: usize) -> Result<Synthesis> {
    match synthesise(design, n) {
        Err(Error::GammaTooLow { .. }) if design.gamma.is_some() => {
            synthesise(&Design { gamma: None, ..design.clone() }, n)
        }
        other => other,
    }
}

/// The response to r₁ = 1 from sample `lead` on (as the plant sees it), `length` samples
/// long, or (`None`) until output and control have settled; with the samples run.
fn step_response(
    design: &Design,
    k: &Synthesis,
    lead: usize,
    output: OutputSignal,
    length: Option<usize>,
) -> Result<(StepResponse, usize)> {
    let mut cl = ClosedLoop::new(design, k)?;
    let mut r_new = vec![0.0; k.lr];
    let min_after = (2 * lead).max(50);
    let (mut t, mut r, mut y, mut u) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut last_change = 0;
    for i in 0..length.unwrap_or(lead + MAX_STEP_SAMPLES) {
        r_new[0] = if i + k.preview >= lead { 1.0 } else { 0.0 };
        let s = cl.step(&r_new);
        let out = match output {
            OutputSignal::Tracked => s.r_delayed[0] - s.z[0],
            OutputSignal::FirstRegulated => s.z[0],
        };
        let moved = |prev: Option<&f64>, now: f64| prev.is_none_or(|p| (now - p).abs() > 1e-6 * (1.0 + now.abs()));
        if moved(y.last(), out) || moved(u.last(), s.u[0]) {
            last_change = i;
        }
        t.push((i as f64 - lead as f64) * design.ts);
        r.push(s.r_delayed[0]);
        y.push(out);
        u.push(s.u[0]);
        if length.is_none() && i > lead + min_after && i - last_change > min_after / 2 {
            break;
        }
    }
    let response = StepResponse {
        preview: k.preview,
        closed_loop_norm: k.closed_loop_norm,
        t: thin(&t),
        reference: thin(&r),
        output: thin(&y),
        control: thin(&u),
    };
    Ok((response, t.len()))
}

/// |T(r→e)| and |T(r→u)| from 10⁻⁴ of the Nyquist frequency to it.
fn bode(design: &Design, k: &Synthesis) -> Result<BodeView> {
    let nyquist = std::f64::consts::PI / design.ts;
    let omega = log_frequency_grid(1e-4 * nyquist, nyquist, BODE_POINTS)?;
    let response = frequency_response(design, k, &omega)?;
    Ok(BodeView {
        error: Series(response.iter().map(|(e, _)| e.norm()).collect()),
        control: Series(response.iter().map(|(_, u)| u.norm()).collect()),
        omega: Series(omega),
    })
}
