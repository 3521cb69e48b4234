//! Mixed sensitivity (§1.4.4): the closed loop from the output disturbance d to z is
//! [−WS·S; WKS·KS; WT·GKS] of the feedback loop u = K_y·y, computed here from G and the
//! controller's y-part by scalar arithmetic; H2 and H∞ efficient against brute force.

use crate::designs::{closed_loop_with, design, rel, synth, with};
use preview_core::h2;
use preview_core::linalg::{c64, sub};
use preview_core::lti::StateSpace;
use preview_core::preview::Information;
use serde_json::{Value, json};

fn mixed(norm: &str) -> Value {
    json!({
        "Ts": 0.05,
        "setup": {"kind": "mixed-sensitivity", "G": {"tf": "0.1*(z + 0.8)/((z - 0.95)*(z - 0.5))"},
                  "We": "0.2/(z - 0.9)", "Wu": 0.2, "WT": 0.5, "Wr": 1},
        "preview": 6, "norm": norm, "information": "output"
    })
}

/// The controller's feedback part: K̄ with only its y input (r = 0).
fn feedback_part(kbar: &StateSpace) -> StateSpace {
    StateSpace { b: sub(&kbar.b, 0, 0, kbar.order(), 1), d: sub(&kbar.d, 0, 0, 1, 1), ..kbar.clone() }
}

#[test]
fn disturbance_response_is_the_weighted_s_ks_t() {
    let d = design(&mixed("h2"));
    let problem = d.to_problem().unwrap();
    let kbar = h2::synthesise(&problem, Information::Output).unwrap().output_feedback.unwrap().controller.state_space();
    let cl = closed_loop_with(&problem, &kbar);
    let ky = feedback_part(&kbar);
    let g = preview_core::lti::TransferFunction::parse("0.1*(z + 0.8)/((z - 0.95)*(z - 0.5))", Some(0.05)).unwrap();
    let ws = preview_core::lti::TransferFunction::parse("0.2/(z - 0.9)", Some(0.05)).unwrap();
    for k in 1..40 {
        let z = c64::from_polar(1.0, 0.08 * k as f64);
        let (gz, kz) = (g.evaluate(z), ky.evaluate(z).unwrap()[(0, 0)]);
        let s = c64::new(1.0, 0.0) / (c64::new(1.0, 0.0) - gz * kz);
        let expected = [-ws.evaluate(z) * s, 0.2 * kz * s, 0.5 * gz * kz * s];
        let found = cl.evaluate(z).unwrap();
        for (row, want) in expected.iter().enumerate() {
            let got = found[(row, 1)];
            assert!((got - want).norm() < 1e-9 * want.norm().max(1.0), "row {row} at {z}: {got} vs {want}");
        }
    }
}

#[test]
fn h2_and_hinf_efficient_equal_brute_force() {
    for norm in ["h2", "hinf"] {
        let efficient = synth(&design(&mixed(norm))).closed_loop_norm;
        let brute = synth(&design(&with(&mixed(norm), "method", json!("brute-force")))).closed_loop_norm;
        let tol = if norm == "h2" { 1e-8 } else { 1e-5 };
        assert!(rel(efficient, brute) < tol, "{norm}: {efficient} vs {brute}");
    }
    // Without WT, z has no T block and the optimum can only fall.
    let mut no_t = mixed("h2");
    no_t["setup"].as_object_mut().unwrap().remove("WT");
    assert!(synth(&design(&no_t)).closed_loop_norm < synth(&design(&mixed("h2"))).closed_loop_norm);
}
