//! Robust preview tracking (Fig. 1.9): the H∞ design's margin γ⁻¹ holds for hundreds of
//! random coprime-factor perturbations with ‖[ΔM ΔN]‖∞ = 0.99·γ⁻¹, at the reported
//! optimum and just above it; the closed loop's norm (computed independently, by
//! `hinf_norm` on the loop) is within γ; the optimum is the brute-force regulator's on
//! the augmented plant; and preview does not cost margin.
//!
//! w enters the state and the measurement through the innovations form of M⁻¹, so the
//! state is exactly reconstructable from y and the estimation DARE's solution Y is zero
//! up to rounding: the brute force's Y ≥ 0 test has to accept it, and does.

use crate::designs::{closed_loop_with, design, synth, with};
use preview_core::hinf::{GAMMA_RELATIVE_TOLERANCE, hinf_output_feedback, optimal_hinf_output_feedback};
use preview_core::linalg::{from_row_slice, spectral_radius, sub, vstack};
use preview_core::lti::{StateSpace, TimeDomain, lft, stack_inputs};
use preview_core::random::SplitMix64;
use serde_json::{Value, json};

const TS: f64 = 0.1;

/// An unstable, lightly damped plant; tracking weight ρ = 0.5.
fn robust(n: usize) -> Value {
    json!({
        "Ts": TS,
        "setup": {"kind": "robust-tracking", "G": {"tf": "0.2*(z + 0.5)/((z - 1.1)*(z - 0.6))"}, "rho": 0.5, "Wr": 1},
        "preview": n, "norm": "hinf", "information": "output"
    })
}

/// A random stable SISO system of order 0–2 (poles within 0.9).
fn random_stable(rng: &mut SplitMix64) -> StateSpace {
    let mut u = || 2.0 * rng.unit() - 1.0;
    let order = (u().abs() * 3.0) as usize;
    let a = match order {
        0 => from_row_slice(0, 0, &[]),
        1 => from_row_slice(1, 1, &[0.9 * u()]),
        _ => {
            let (r, t) = (0.9 * u().abs(), std::f64::consts::PI * u());
            from_row_slice(2, 2, &[r * t.cos(), r * t.sin(), -r * t.sin(), r * t.cos()])
        }
    };
    let b = preview_core::linalg::Matrix::from_fn(order, 1, |_, _| u());
    let c = preview_core::linalg::Matrix::from_fn(1, order, |_, _| u());
    StateSpace::new(a, b, c, from_row_slice(1, 1, &[u()]), TimeDomain::Discrete { ts: TS }).unwrap()
}

/// The loop of the robust design at N = 5 with the central controller at level `gamma`
/// survives 300 random perturbations of size 0.99·γ⁻¹, and its norm is below γ.
fn survives_perturbations_within_the_margin(gamma: f64) {
    let problem = design(&robust(5)).to_problem().unwrap();
    let k = hinf_output_feedback(&problem, gamma).unwrap().controller;
    let cl = closed_loop_with(&problem, &k);
    assert!(spectral_radius(&cl.a).unwrap() < 1.0);
    // z = [ρe; y; u]; inputs [η_r; w]. The robustness channel w → q = [y; u]:
    let q = StateSpace {
        b: sub(&cl.b, 0, 1, cl.order(), 1),
        c: sub(&cl.c, 1, 0, 2, cl.order()),
        d: sub(&cl.d, 1, 1, 2, 1),
        ..cl.clone()
    };
    let whole = cl.hinf_norm(1e-9).unwrap().value;
    let channel = q.hinf_norm(1e-9).unwrap().value;
    assert!(
        whole < gamma * (1.0 + 1e-6) && channel <= whole * (1.0 + 1e-9),
        "‖T‖ = {whole}, ‖T w→q‖ = {channel}, γ = {gamma}"
    );
    // The loop with the perturbed plant: w = [ΔM ΔN]·[−y; u] fed back from q.
    let with_q = StateSpace { c: vstack(&[&cl.c, &q.c]), d: vstack(&[&cl.d, &sub(&cl.d, 1, 0, 2, 2)]), ..cl.clone() };
    let mut rng = SplitMix64::new(0x5eed_0019);
    let mut worst = 0.0f64;
    for sample in 0..300 {
        let (dm, dn) = (random_stable(&mut rng), random_stable(&mut rng));
        let delta = stack_inputs(&[&dm.scaled(-1.0), &dn]).unwrap();
        let size = delta.hinf_norm(1e-9).unwrap().value;
        let delta = delta.scaled(0.99 / (gamma * size));
        let perturbed = lft(&with_q, &delta, 2, 1).unwrap();
        let radius = spectral_radius(&perturbed.a).unwrap();
        worst = worst.max(radius);
        assert!(radius < 1.0, "γ = {gamma}, sample {sample}: perturbed loop unstable (spectral radius {radius})");
    }
    assert!(worst > 0.5, "the perturbations barely moved the loop ({worst})");
}

/// At the optimum the synthesis reports (the upper end of its bracket, the margin the
/// page and `preview synth` print) the central controller holds the margin it claims.
#[test]
fn closed_loop_survives_perturbations_within_the_reported_margin() {
    let reported = synth(&design(&robust(5))).hinf.unwrap().gamma;
    survives_perturbations_within_the_margin(reported);
}

/// Slightly above the optimum, where the central controller is well conditioned.
#[test]
fn closed_loop_survives_perturbations_within_the_margin_above_the_optimum() {
    let problem = design(&robust(5)).to_problem().unwrap();
    survives_perturbations_within_the_margin(1.02 * optimal_hinf_output_feedback(&problem).unwrap().design.gamma);
}

/// The efficient optimum against the brute-force regulator's on the augmented plant.
/// Each search stops once its bracket [lower, γ] is narrower than
/// GAMMA_RELATIVE_TOLERANCE·γ, and both brackets hold the same γ_opt, so they overlap and
/// their upper ends differ by less than that share.
#[test]
fn optimum_is_the_brute_force_optimum() {
    for n in [0, 2, 5] {
        let efficient = synth(&design(&robust(n))).hinf.unwrap();
        let brute = synth(&design(&with(&robust(n), "method", json!("brute-force")))).hinf.unwrap();
        let (ge, gb) = (efficient.gamma, brute.gamma);
        let (le, lb) = (efficient.lower.unwrap(), brute.lower.unwrap());
        assert!(lb <= ge && le <= gb, "N = {n}: efficient [{le}, {ge}] and brute force [{lb}, {gb}] do not overlap");
        assert!((ge - gb).abs() <= GAMMA_RELATIVE_TOLERANCE * ge.max(gb), "N = {n}: γ {ge} vs brute force {gb}");
    }
}

/// The margin γ⁻¹ against N: preview cannot lower it (γ_opt non-increasing).
#[test]
fn margin_does_not_fall_with_preview() {
    let gammas: Vec<f64> = [0, 2, 5, 10].into_iter().map(|n| synth(&design(&robust(n))).hinf.unwrap().gamma).collect();
    assert!(gammas.windows(2).all(|g| g[1] <= g[0] * (1.0 + 1e-4)), "{gammas:?}");
    assert!(gammas[3] < gammas[0], "preview should help tracking here: {gammas:?}");
}
