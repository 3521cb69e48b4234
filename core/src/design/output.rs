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
        let mut bad = None;
        self.visit_numbers(&mut |name, x| {
            if bad.is_none() && !x.is_finite() {
                bad = Some(name.to_string());
            }
        });
        match bad {
            None => Ok(()),
            Some(name) => Err(crate::Error::numerical(
                "the synthesis",
                format!(
                    "{name} came out infinite or NaN: an intermediate product overflowed or a near-singular matrix was inverted; rescale the plant and weights so that their entries and the achievable norm are closer to 1"
                ),
            )),
        }
    }

    /// Calls `visit` with every floating-point number the result prints and the JSON
    /// path of its field (a matrix's entries all under the matrix's path, e.g.
    /// `controller.D`).
    fn visit_numbers(&self, visit: &mut dyn FnMut(&str, f64)) {
        visit("closed_loop_norm", self.closed_loop_norm);
        visit("seconds", self.seconds);
        if let Some(h2) = &self.h2 {
            visit("h2.zero_preview", h2.zero_preview);
            visit_some(visit, "h2.infinite_preview", h2.infinite_preview);
            visit_some(visit, "h2.gamma_imp_percent", h2.gamma_imp_percent);
        }
        if let Some(h) = &self.hinf {
            visit("hinf.gamma", h.gamma);
            visit_some(visit, "hinf.gamma_low", h.gamma_low);
            visit_some(visit, "hinf.lower", h.lower);
            visit_some(visit, "hinf.checked_norm", h.checked_norm);
            for (i, p) in h.point_set_failures.iter().enumerate() {
                visit(&format!("hinf.point_set_failures[{i}].gamma"), p.gamma);
            }
        }
        let matrices: Vec<(&str, &Rows)> = match &self.controller {
            Controller::FullInformation { d, .. } => vec![("controller.D", d)],
            Controller::OutputFeedback { a, b, c, d, .. } => {
                vec![("controller.A", a), ("controller.B", b), ("controller.C", c), ("controller.D", d)]
            }
        };
        for (name, m) in matrices {
            m.iter().flatten().for_each(|&x| visit(name, x));
        }
        for (i, r) in self.riccati.iter().enumerate() {
            visit(&format!("riccati[{i}].relative_residual"), r.relative_residual);
            visit(&format!("riccati[{i}].closed_loop_spectral_radius"), r.closed_loop_spectral_radius);
            visit_some(visit, &format!("riccati[{i}].condition_estimate"), r.condition_estimate);
        }
    }
}

/// `visit(name, x)` when the optional number is printed.
fn visit_some(visit: &mut dyn FnMut(&str, f64), name: &str, x: Option<f64>) {
    if let Some(x) = x {
        visit(name, x);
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

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::Value;

    /// A result with every optional part present, so that every kind of number is printed.
    fn every_part() -> SynthesisResult {
        SynthesisResult {
            closed_loop_norm: 1.5,
            h2: Some(H2Summary { zero_preview: 2.0, infinite_preview: Some(1.0), gamma_imp_percent: Some(50.0) }),
            hinf: Some(HinfSummary {
                gamma: 3.0,
                gamma_low: Some(0.5),
                lower: Some(2.5),
                checked_norm: Some(2.9),
                lower_confirmed: Some(true),
                point_set_failures: vec![PointSetLevel { gamma: 2.7, detail: "singular".into() }],
            }),
            controller: Controller::OutputFeedback {
                a: vec![vec![0.5]],
                b: vec![vec![0.25, 0.75]],
                c: vec![vec![1.25]],
                d: vec![vec![0.125, 0.625]],
                order: 1,
                inputs: vec![SignalBlock::new("y", 1), SignalBlock::new("r", 1)],
            },
            riccati: vec![RiccatiSummary {
                equation: "(4.10)".into(),
                order: 1,
                method: "schur".into(),
                relative_residual: 1e-16,
                closed_loop_spectral_radius: 0.4,
                condition_estimate: Some(10.0),
            }],
            seconds: 0.01,
            notes: vec![],
        }
    }

    /// The JSON path of every floating-point number in `v` (integers such as `order`
    /// are not floating point: they print without a fraction).
    fn float_paths(v: &Value, path: String, out: &mut Vec<String>) {
        let join = |key: &str| if path.is_empty() { key.to_string() } else { format!("{path}.{key}") };
        match v {
            Value::Number(n) if n.is_f64() => out.push(path),
            Value::Array(items) => {
                items.iter().enumerate().for_each(|(i, x)| float_paths(x, format!("{path}[{i}]"), out))
            }
            Value::Object(map) => map.iter().for_each(|(k, x)| float_paths(x, join(k), out)),
            _ => {}
        }
    }

    fn pointer(path: &str) -> String {
        path.split(['.', '[']).map(|p| format!("/{}", p.trim_end_matches(']'))).collect()
    }

    #[test]
    fn every_printed_number_is_checked_under_its_own_name() {
        const MARK: f64 = 7.0625e-7;
        let printed = serde_json::to_value(every_part()).unwrap();
        let mut paths = Vec::new();
        float_paths(&printed, String::new(), &mut paths);
        assert!(paths.len() >= 19, "{paths:?}");
        for path in paths {
            let mut marked = printed.clone();
            *marked.pointer_mut(&pointer(&path)).unwrap() = MARK.into();
            let result: SynthesisResult = serde_json::from_value(marked).unwrap();
            let mut names = Vec::new();
            result.visit_numbers(&mut |name, x| {
                if x == MARK {
                    names.push(name.to_string());
                }
            });
            let matrix = path.split('[').next().unwrap();
            assert!(names == [path.as_str()] || names == [matrix], "{path} is checked as {names:?}");
        }
    }

    #[test]
    fn a_nan_among_the_h_infinity_levels_is_refused_by_name() {
        let mut result = every_part();
        assert!(result.check_finite().is_ok());
        let hinf = result.hinf.as_mut().unwrap();
        hinf.lower = Some(f64::NAN);
        let e = result.check_finite().unwrap_err().to_string();
        assert!(e.contains("hinf.lower came out infinite or NaN"), "{e}");
        let hinf = result.hinf.as_mut().unwrap();
        hinf.lower = None;
        hinf.point_set_failures[0].gamma = f64::INFINITY;
        let e = result.check_finite().unwrap_err().to_string();
        assert!(e.contains("hinf.point_set_failures[0].gamma came out"), "{e}");
    }
}
