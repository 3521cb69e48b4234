//! Shared helpers: designs from JSON, their problems and closed loops.

use crate::support::reference::with_shift_register;
use preview_core::design::{Design, SynthesisResult, synthesise};
use preview_core::lti::StateSpace;
use preview_core::preview::PreviewProblem;
use preview_core::regulator::closed_loop;
use serde_json::Value;

pub fn design(v: &Value) -> Design {
    Design::from_value(v).unwrap_or_else(|e| panic!("{e}"))
}

pub fn synth(d: &Design) -> SynthesisResult {
    synthesise(d, &|| 0.0).unwrap_or_else(|e| panic!("{e}"))
}

/// `v` with `key` set to `value` at the top level.
pub fn with(v: &Value, key: &str, value: Value) -> Value {
    let mut v = v.clone();
    v.as_object_mut().unwrap().insert(key.to_string(), value);
    v
}

/// The closed loop of the augmented plant P (inputs [η_r; w], outputs z weighted) with
/// the low-order controller K̄ (inputs [y; r(k−N); …; r(k)]).
pub fn closed_loop_with(problem: &PreviewProblem, kbar: &StateSpace) -> StateSpace {
    let ch = problem.channels;
    let k = with_shift_register(kbar, ch.y, ch.r, problem.preview);
    let p = problem.augmented().unwrap().generalised_plant().unwrap();
    closed_loop(&p, &k).unwrap()
}

/// Relative difference.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1e-300)
}
