//! H2 full information (thesis §4.2.1) and output feedback (§4.3.1).

use crate::common::{Dims, TS, random_plant, siso_preview};
use crate::support::reference::h2_norm;
use faer::Scale;
use preview_core::linalg::{from_row_slice, zeros};
use preview_core::lti::StateSpace;
use preview_core::random::SplitMix64;
use preview_core::regulator::{
    FullInformationGain, GeneralisedPlant, closed_loop, closed_loop_full_information, h2_full_information,
    h2_output_feedback,
};

const DIMS: Dims = Dims { n: 4, nw: 3, nu: 2, nz: 3, ny: 2 };

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

/// x⁺ = a x + w + u, z = [x; u], measured y = x + w (only used by output feedback).
fn scalar_lqr(a: f64) -> GeneralisedPlant {
    let one = from_row_slice(1, 1, &[1.0]);
    GeneralisedPlant::from_blocks(
        from_row_slice(1, 1, &[a]),
        one.clone(),
        one.clone(),
        from_row_slice(2, 1, &[1.0, 0.0]),
        one.clone(),
        zeros(2, 1),
        from_row_slice(2, 1, &[0.0, 1.0]),
        one,
        zeros(1, 1),
        TS,
    )
    .unwrap()
}

/// Closed form for x⁺ = a x + w + u, z = [x; u] (Q = R = B = 1, L = 0):
/// X = a²X + 1 − a²X²/(1 + X) ⇔ X² − a²X − 1 = 0, so X = (a² + √(a⁴ + 4))/2;
/// F2 = −aX/(1 + X), F0 = −X/(1 + X), and
/// ‖T‖₂² = F0² + (1 + F0)²X = X/(1 + X).
#[test]
fn h2_full_information_scalar_closed_form() {
    for a in [0.0f64, 0.5, 2.0, -3.0] {
        let x = (a * a + (a.powi(4) + 4.0).sqrt()) / 2.0;
        let sol = h2_full_information(&scalar_lqr(a)).unwrap();
        assert!(rel(sol.x[(0, 0)], x) < 1e-12, "a = {a}: X = {}", sol.x[(0, 0)]);
        assert!((sol.gain.fx[(0, 0)] + a * x / (1.0 + x)).abs() < 1e-12);
        assert!((sol.gain.fw[(0, 0)] + x / (1.0 + x)).abs() < 1e-12);
        assert!(rel(sol.norm, (x / (1.0 + x)).sqrt()) < 1e-12, "a = {a}: norm {}", sol.norm);
    }
}

/// The reported FI norm is the H2 norm of the closed loop (Stein equation on Fl(P_FI, K)),
/// and every small perturbation of the gain increases it (the optimum is stationary).
#[test]
fn h2_full_information_norm_and_optimality_on_random_plants() {
    for seed in 0..8 {
        let mut rng = SplitMix64::new(seed);
        let p = random_plant(&mut rng, DIMS, 1.3, false);
        let sol = h2_full_information(&p).unwrap();
        let cl = closed_loop_full_information(&p, &sol.gain).unwrap();
        let direct = h2_norm(&cl);
        assert!(rel(sol.norm, direct) < 1e-9, "seed {seed}: {} vs {direct}", sol.norm);
        for _ in 0..4 {
            let perturbed = FullInformationGain {
                fx: &sol.gain.fx + Scale(1e-3) * rng.matrix(DIMS.nu, DIMS.n),
                fw: &sol.gain.fw + Scale(1e-3) * rng.matrix(DIMS.nu, DIMS.nw),
            };
            let other = h2_norm(&closed_loop_full_information(&p, &perturbed).unwrap());
            assert!(other > direct * (1.0 + 1e-12), "seed {seed}: perturbed {other} ≤ optimal {direct}");
        }
    }
}

/// The reported OF norm is the H2 norm of Fl(P, K) by a Stein equation, it is at least
/// the FI norm, and every small perturbation of (A_K, B_K, C_K, D_K) increases it.
#[test]
fn h2_output_feedback_norm_and_optimality_on_random_plants() {
    for seed in 0..8 {
        let mut rng = SplitMix64::new(100 + seed);
        let p = random_plant(&mut rng, DIMS, 1.2, false);
        let sol = h2_output_feedback(&p).unwrap();
        let direct = h2_norm(&closed_loop(&p, &sol.controller).unwrap());
        assert!(rel(sol.norm, direct) < 1e-9, "seed {seed}: {} vs {direct}", sol.norm);
        assert!(sol.norm >= sol.full_information.norm * (1.0 - 1e-12));
        let k = &sol.controller;
        for _ in 0..4 {
            let d = 1e-3;
            let perturbed = StateSpace::new(
                &k.a + Scale(d) * rng.matrix(DIMS.n, DIMS.n),
                &k.b + Scale(d) * rng.matrix(DIMS.n, DIMS.ny),
                &k.c + Scale(d) * rng.matrix(DIMS.nu, DIMS.n),
                &k.d + Scale(d) * rng.matrix(DIMS.nu, DIMS.ny),
                TS,
            )
            .unwrap();
            let other = h2_norm(&closed_loop(&p, &perturbed).unwrap());
            assert!(other > direct * (1.0 + 1e-12), "seed {seed}: perturbed {other} ≤ optimal {direct}");
        }
    }
}

/// With D22 ≠ 0 the controller is corrected so that the closed loop, and so the optimal
/// norm, equals that of the same plant with D22 = 0.
#[test]
fn h2_output_feedback_with_d22() {
    for seed in 0..4 {
        let with = random_plant(&mut SplitMix64::new(200 + seed), DIMS, 1.1, true);
        let without = random_plant(&mut SplitMix64::new(200 + seed), DIMS, 1.1, false);
        assert!(preview_core::linalg::max_abs(&with.d22()) > 0.1);
        let sol = h2_output_feedback(&with).unwrap();
        let reference = h2_output_feedback(&without).unwrap();
        let direct = h2_norm(&closed_loop(&with, &sol.controller).unwrap());
        assert!(rel(direct, reference.norm) < 1e-9, "seed {seed}: {direct} vs {}", reference.norm);
        assert!(rel(sol.norm, reference.norm) < 1e-12);
    }
}

/// Thesis §1.2 / App. A.1: ‖E‖₂,opt = √(cz² − 1)/cz^(N+1), here with a control weight
/// ε = 1e-5 that moves the optimum by O(ε²). Full information and output feedback both
/// reach it (the controller can rebuild every state from r).
#[test]
fn h2_siso_preview_closed_form() {
    for (cz, n) in [(2.0f64, 0), (2.0, 1), (2.0, 3), (1.05, 20)] {
        let expected = (cz * cz - 1.0f64).sqrt() / cz.powi(n as i32 + 1);
        let p = siso_preview(cz, n, 1e-5);
        let fi = h2_full_information(&p).unwrap();
        let of = h2_output_feedback(&p).unwrap();
        assert!(rel(fi.norm, expected) < 1e-7, "cz {cz}, N {n}: FI {} vs {expected}", fi.norm);
        assert!(rel(of.norm, expected) < 1e-7, "cz {cz}, N {n}: OF {} vs {expected}", of.norm);
        let direct = h2_norm(&closed_loop(&p, &of.controller).unwrap());
        assert!(rel(direct, of.norm) < 1e-8);
    }
}

/// An assumption failure surfaces as the named error before any Riccati equation.
#[test]
fn h2_reports_the_failing_assumption() {
    let mut p = scalar_lqr(2.0).system().clone();
    p.d[(1, 1)] = 0.0; // D12 = 0
    let p = GeneralisedPlant::new(p, 1, 1, 2, 1).unwrap();
    let err = h2_full_information(&p).unwrap_err();
    assert!(err.to_string().contains("(A2)"), "{err}");
}
