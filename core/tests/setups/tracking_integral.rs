//! Integral action (Fig. 1.7 / 8.9): zero steady-state error for steps in the reference
//! and constant output disturbances, with output feedback and with full information;
//! without the integrator the same disturbance leaves an error.

use crate::designs::{closed_loop_with, design, rel, synth, with};
use preview_core::h2;
use preview_core::linalg::{Matrix, spectral_radius, sub, zeros};
use preview_core::preview::Information;
use preview_core::regulator::{FullInformationGain, closed_loop_full_information};
use serde_json::{Value, json};

/// A lightly damped second-order plant, N = 8.
fn integral_design() -> Value {
    json!({
        "Ts": 0.05,
        "setup": {"kind": "tracking-integral", "G": {"tf": "0.2*(z + 0.5)/(z^2 - 1.5*z + 0.7)"},
                  "We": 1, "We2": 0.5, "Wu": 0.1, "Wr": 1, "disturbance": 1, "noise": 0.1},
        "preview": 8, "norm": "h2", "information": "output"
    })
}

/// The closed loop's response from [η_r; w_o; v] to the unweighted error e (z₁ with
/// We1 = 1): its DC gain from r and w_o is the steady-state error to unit steps.
fn steady_state_errors(cl: &preview_core::lti::StateSpace) -> (f64, f64) {
    assert!(spectral_radius(&cl.a).unwrap() < 1.0, "closed loop unstable");
    let dc = cl.dc_gain().unwrap();
    (dc[(0, 0)], dc[(0, 1)])
}

/// The error after `steps` samples of a unit step in r and a step of 0.7 in w_o,
/// simulated sample by sample.
fn simulated_error(cl: &preview_core::lti::StateSpace, steps: usize) -> f64 {
    let mut u = zeros(steps, cl.inputs());
    for k in 0..steps {
        u[(k, 0)] = 1.0;
        u[(k, 1)] = 0.7;
    }
    let sim = cl.simulate(&u, None).unwrap();
    let y: &Matrix = &sim.outputs;
    y[(steps - 1, 0)]
}

#[test]
fn output_feedback_tracks_steps_and_rejects_constant_disturbances() {
    let d = design(&integral_design());
    let problem = d.to_problem().unwrap();
    let of = h2::synthesise(&problem, Information::Output).unwrap();
    let kbar = of.output_feedback.as_ref().unwrap().controller.state_space();
    let cl = closed_loop_with(&problem, &kbar);
    let (from_r, from_w) = steady_state_errors(&cl);
    assert!(from_r.abs() < 1e-9 && from_w.abs() < 1e-9, "steady-state error {from_r:e} (r), {from_w:e} (w_o)");
    let rho = spectral_radius(&cl.a).unwrap();
    let steps = ((1e-14f64).ln() / rho.ln()).ceil() as usize + 50;
    let late = simulated_error(&cl, steps.min(20_000));
    assert!(late.abs() < 1e-9, "error {late:e} after {steps} samples (spectral radius {rho})");
    // The efficient optimum is the brute-force one.
    let brute = synth(&design(&with(&integral_design(), "method", json!("brute-force"))));
    assert!(rel(of.norm, brute.closed_loop_norm) < 1e-8, "{} vs {}", of.norm, brute.closed_loop_norm);
}

#[test]
fn full_information_has_zero_steady_state_error_too() {
    let d = design(&with(&integral_design(), "information", json!("full")));
    let problem = d.to_problem().unwrap();
    let fi = h2::synthesise(&problem, Information::Full).unwrap();
    let p = problem.augmented().unwrap().generalised_plant().unwrap();
    let k = fi.full_information.gain();
    let n = p.order();
    let gain = FullInformationGain { fx: sub(&k, 0, 0, k.nrows(), n), fw: sub(&k, 0, n, k.nrows(), k.ncols() - n) };
    let cl = closed_loop_full_information(&p, &gain).unwrap();
    let (from_r, from_w) = steady_state_errors(&cl);
    assert!(from_r.abs() < 1e-9 && from_w.abs() < 1e-9, "steady-state error {from_r:e} (r), {from_w:e} (w_o)");
}

/// The same loop without the integrator (the plain tracking setup) keeps an error under
/// a constant disturbance: the property above comes from the integral action.
#[test]
fn without_the_integrator_a_constant_disturbance_leaves_an_error() {
    let plain = json!({
        "Ts": 0.05,
        "setup": {"kind": "tracking", "G": {"tf": "0.2*(z + 0.5)/(z^2 - 1.5*z + 0.7)"},
                  "We": 1, "Wu": 0.1, "Wr": 1, "disturbance": 1, "noise": 0.1},
        "preview": 8, "norm": "h2", "information": "output"
    });
    let problem = design(&plain).to_problem().unwrap();
    let of = h2::synthesise(&problem, Information::Output).unwrap();
    let cl = closed_loop_with(&problem, &of.output_feedback.unwrap().controller.state_space());
    let (_, from_w) = steady_state_errors(&cl);
    assert!(from_w.abs() > 1e-3, "steady-state error {from_w:e}");
}
