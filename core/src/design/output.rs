//! The JSON result of `preview synth` (docs/cli.md).

use super::Rows;
use crate::linalg::{Matrix, to_rows};
use crate::lti::StateSpace;
use crate::riccati::{DareMethod, SolutionReport};
use serde::{Deserialize, Serialize};

/// What `preview synth` prints.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SynthesisResult {
    /// h2: the optimal ‖T[η_r; w]→z‖₂; hinf: the level γ the returned controller achieves
    /// (‖T[η_r; w]→z‖∞ < γ).
    pub closed_loop_norm: f64,
    /// The H2 cost analysis of §4.5 (h2 designs only).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub h2: Option<H2Summary>,
    /// The H∞ levels (hinf designs only).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub hinf: Option<HinfSummary>,
    pub controller: Controller,
    /// The plant-sized Riccati equations of an efficient synthesis (at the returned γ
    /// for H∞): how well each solution satisfies its equation and how sensitive it is.
    #[serde(skip_serializing_if = "Vec::is_empty", default)]
    pub riccati: Vec<RiccatiSummary>,
    /// Synthesis time in seconds.
    pub seconds: f64,
    /// Why a field is `null`, and other remarks a user should read with the numbers.
    #[serde(skip_serializing_if = "Vec::is_empty", default)]
    pub notes: Vec<String>,
}

impl SynthesisResult {
    /// An error naming the first number of the result that is not finite (JSON would
    /// print it as `null`): the answer is refused rather than printed with a NaN.
    pub fn check_finite(&self) -> crate::Result<()> {
        let rows = |m: &Rows| m.iter().flatten().all(|x| x.is_finite());
        let mut numbers = vec![("closed_loop_norm", self.closed_loop_norm)];
        if let Some(h2) = &self.h2 {
            numbers.push(("h2.zero_preview", h2.zero_preview));
            numbers.extend(h2.infinite_preview.map(|x| ("h2.infinite_preview", x)));
            numbers.extend(h2.gamma_imp_percent.map(|x| ("h2.gamma_imp_percent", x)));
        }
        if let Some(h) = &self.hinf {
            numbers.push(("hinf.gamma", h.gamma));
            numbers.extend(h.gamma_low.map(|x| ("hinf.gamma_low", x)));
        }
        let controller = match &self.controller {
            Controller::FullInformation { d, .. } => rows(d),
            Controller::OutputFeedback { a, b, c, d, .. } => rows(a) && rows(b) && rows(c) && rows(d),
        };
        for r in &self.riccati {
            numbers.push(("riccati.relative_residual", r.relative_residual));
            numbers.push(("riccati.closed_loop_spectral_radius", r.closed_loop_spectral_radius));
        }
        let bad = numbers.iter().find(|(_, x)| !x.is_finite()).map(|(name, _)| *name);
        match bad.or((!controller).then_some("controller")) {
            None => Ok(()),
            Some(name) => Err(crate::Error::numerical(
                "the synthesis",
                format!(
                    "{name} came out infinite or NaN: an intermediate product overflowed or a near-singular matrix was inverted; rescale the plant and weights so that their entries and the achievable norm are closer to 1"
                ),
            )),
        }
    }
}

/// The H2 cost for N = 0, for N → ∞, and the share of the possible reduction that N
/// achieves (§4.5, eqs. (4.48), (4.49); docs/formulation.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct H2Summary {
    /// The optimal H2 norm with N = 0 (same plant, weights and information).
    pub zero_preview: f64,
    /// The limit N → ∞ (4.48); `None` when the method used does not compute it.
    pub infinite_preview: Option<f64>,
    /// γ%,imp (4.49); `None` when the method used does not compute it.
    pub gamma_imp_percent: Option<f64>,
}

/// The H∞ level achieved, the lower bound γ_low of §7.2, and the levels at which the
/// efficient synthesis met a point-set failure (§7.3) and stepped aside.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HinfSummary {
    pub gamma: f64,
    /// γ_low of Lemma 7.5; `None` when the method used does not compute it.
    pub gamma_low: Option<f64>,
    /// The lower end of an optimal search's bracket: γ_opt ∈ [lower, gamma]; `None` at
    /// a given γ.
    #[serde(default)]
    pub lower: Option<f64>,
    /// ‖Fl(P, K)‖∞ of the returned controller around the augmented plant, taken
    /// independently of the synthesis; `None` when it was not checked.
    #[serde(default)]
    pub checked_norm: Option<f64>,
    /// Whether the brute force refuses `lower` as well (true also when `lower` is
    /// γ_low); `None` when not checked.
    #[serde(default)]
    pub lower_confirmed: Option<bool>,
    /// Every level at which a reduction step or the reduced DARE was singular (§7.3):
    /// no verdict was taken there, a level beside it was tried instead.
    #[serde(skip_serializing_if = "Vec::is_empty", default)]
    pub point_set_failures: Vec<PointSetLevel>,
}

/// A level γ without a verdict (a point-set failure, §7.3) and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointSetLevel {
    pub gamma: f64,
    pub detail: String,
}

/// One solved Riccati equation of a synthesis (docs/numerics.md, the DARE solver).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RiccatiSummary {
    /// Which equation, with its number in the thesis.
    pub equation: String,
    pub order: usize,
    /// `"doubling"` or `"schur"`.
    pub method: String,
    /// ‖D(X) − X‖ over the norms of the equation's terms, in the caller's coordinates.
    pub relative_residual: f64,
    /// ρ(A − B R̄⁻¹L̄), below 1 for the stabilising solution.
    pub closed_loop_spectral_radius: f64,
    /// κ with ‖δX‖/‖X‖ ≤ κ·ε for relative data perturbations ε (first order), in the
    /// state coordinates the solver balanced the equation in; `None` when X = 0 (no
    /// relative change is defined) or when it cannot be estimated (a closed-loop
    /// eigenvalue next to the unit circle, κ huge).
    pub condition_estimate: Option<f64>,
}

impl From<&SolutionReport> for RiccatiSummary {
    fn from(r: &SolutionReport) -> Self {
        let d = &r.diagnostics;
        RiccatiSummary {
            equation: r.equation.clone(),
            order: r.order,
            method: match d.method {
                DareMethod::Doubling => "doubling",
                DareMethod::Schur => "schur",
            }
            .to_string(),
            relative_residual: d.relative_residual,
            closed_loop_spectral_radius: d.spectral_radius,
            condition_estimate: r.condition_estimate(),
        }
    }
}

/// A named block of a controller's input vector.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SignalBlock {
    pub signal: String,
    pub size: usize,
}

impl SignalBlock {
    pub fn new(signal: &str, size: usize) -> Self {
        SignalBlock { signal: signal.to_string(), size }
    }
}

/// The synthesised controller; `inputs` lists the blocks of its input vector in order,
/// and its output is the control u.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind")]
pub enum Controller {
    /// u = D·[x_g; x_p; x_r; η_r; w].
    #[serde(rename = "full-information")]
    FullInformation {
        #[serde(rename = "D")]
        d: Rows,
        inputs: Vec<SignalBlock>,
    },
    /// x_K(k+1) = A x_K + B v, u = C x_K + D v, with v the stacked `inputs`
    /// (`[y; r(k)]` for the full-order brute-force controller, `[y; r(k−N); …; r(k)]` for
    /// the low-order K̄ of (4.42)).
    #[serde(rename = "output-feedback")]
    OutputFeedback {
        #[serde(rename = "A")]
        a: Rows,
        #[serde(rename = "B")]
        b: Rows,
        #[serde(rename = "C")]
        c: Rows,
        #[serde(rename = "D")]
        d: Rows,
        order: usize,
        inputs: Vec<SignalBlock>,
    },
}

impl Controller {
    /// A full-information gain acting on the listed input blocks.
    pub fn full_information(gain: &Matrix, inputs: Vec<SignalBlock>) -> Self {
        Controller::FullInformation { d: to_rows(gain.as_ref()), inputs }
    }

    /// A dynamic controller fed by the listed input blocks.
    pub fn output_feedback(k: &StateSpace, inputs: Vec<SignalBlock>) -> Self {
        Controller::OutputFeedback {
            a: to_rows(k.a.as_ref()),
            b: to_rows(k.b.as_ref()),
            c: to_rows(k.c.as_ref()),
            d: to_rows(k.d.as_ref()),
            order: k.order(),
            inputs,
        }
    }
}
