//! H∞ full information (thesis §6.2.1), the output-feedback central controller (§6.3.1)
//! and the γ search.

use crate::common::{Dims, TS, peak_gain, random_plant, siso_preview};
use preview_core::error::Error;
use preview_core::linalg::{from_row_slice, max_abs, zeros};
use preview_core::lti::StateSpace;
use preview_core::random::SplitMix64;
use preview_core::regulator::{
    GAMMA_RELATIVE_TOLERANCE, GeneralisedPlant, Infeasibility, closed_loop, closed_loop_full_information,
    gamma_lower_bound_full_information, gamma_lower_bound_output_feedback, h2_full_information, h2_output_feedback,
    hinf_full_information, hinf_output_feedback, optimal_hinf_full_information, optimal_hinf_output_feedback,
};

const DIMS: Dims = Dims { n: 4, nw: 3, nu: 2, nz: 3, ny: 2 };
const SWEEP: usize = 3000;

/// x⁺ = w + u, z = [x; ρu]. Every controller gives
/// ‖z‖² = Σ (w(k) + u(k))² + ρ²u(k)² ≥ ρ²/(1 + ρ²)·‖w‖² (minimise each term over u(k)),
/// with equality for u = −w/(1 + ρ²): γ_opt = ρ/√(1 + ρ²), and it is attained, so every
/// γ > γ_opt is feasible. Here X = C1'C1 = 1 (A = 0) and
/// ∇ = (1 − γ²) − 1/(1 + ρ²) = ρ²/(1 + ρ²) − γ².
fn one_step(rho: f64) -> GeneralisedPlant {
    let one = from_row_slice(1, 1, &[1.0]);
    GeneralisedPlant::from_blocks(
        zeros(1, 1),
        one.clone(),
        one.clone(),
        from_row_slice(2, 1, &[1.0, 0.0]),
        one.clone(),
        zeros(2, 1),
        from_row_slice(2, 1, &[0.0, rho]),
        one,
        zeros(1, 1),
        TS,
    )
    .unwrap()
}

fn feasible_fi(p: &GeneralisedPlant, gamma: f64) -> bool {
    hinf_full_information(p, gamma).unwrap().is_ok()
}

fn feasible_of(p: &GeneralisedPlant, gamma: f64) -> bool {
    hinf_output_feedback(p, gamma).unwrap().is_ok()
}

#[test]
fn one_step_full_information_closed_form() {
    for rho in [0.3, 1.0, 2.0] {
        let p = one_step(rho);
        let opt = rho / (1.0 + rho * rho).sqrt();
        assert!(!feasible_fi(&p, opt * (1.0 - 1e-3)) && feasible_fi(&p, opt * (1.0 + 1e-3)), "ρ = {rho}");
        let gamma = 0.9 * opt;
        match hinf_full_information(&p, gamma).unwrap() {
            Err(Infeasibility::ControlNotFeasible { max_eigenvalue }) => {
                let expected = rho * rho / (1.0 + rho * rho) - gamma * gamma;
                assert!((max_eigenvalue - expected).abs() < 1e-12, "{max_eigenvalue} vs {expected}");
            }
            other => panic!("expected ∇ < 0 to fail, got {other:?}"),
        }
        let best = optimal_hinf_full_information(&p).unwrap();
        assert!(best.gamma >= opt && best.gamma <= opt * (1.0 + GAMMA_RELATIVE_TOLERANCE), "{} vs {opt}", best.gamma);
        assert!(best.lower <= opt);
        // The returned law tends to u = −w/(1 + ρ²) and achieves its γ.
        assert!((best.design.gain.fw[(0, 0)] + 1.0 / (1.0 + rho * rho)).abs() < 1e-2);
        let cl = closed_loop_full_information(&p, &best.design.gain).unwrap();
        assert!(peak_gain(&cl, SWEEP) < best.gamma);
    }
}

/// Thesis §1.2: γ_opt = cz^−N, for full information and output feedback (the control
/// weight ε = 1e-5 moves it by O(ε²)). The verdict flips across γ_opt(1 ± 1e-3), the
/// search lands within its tolerance, and the closed loop of the returned controller is
/// stable with a peak gain below its γ.
#[test]
fn siso_preview_gamma_opt() {
    for (cz, n) in [(2.0f64, 0), (2.0, 1), (2.0, 2), (1.05, 20)] {
        let p = siso_preview(cz, n, 1e-5);
        let opt = cz.powi(-(n as i32));
        let below = opt * (1.0 - 1e-3);
        let above = opt * (1.0 + 1e-3);
        assert!(!feasible_fi(&p, below) && feasible_fi(&p, above), "FI, cz {cz}, N {n}");
        assert!(!feasible_of(&p, below) && feasible_of(&p, above), "OF, cz {cz}, N {n}");
        let fi = optimal_hinf_full_information(&p).unwrap();
        let of = optimal_hinf_output_feedback(&p).unwrap();
        for (what, g) in [("FI", fi.gamma), ("OF", of.gamma)] {
            assert!((g - opt).abs() <= 2.0 * GAMMA_RELATIVE_TOLERANCE * opt, "{what}, cz {cz}, N {n}: {g} vs {opt}");
        }
        let cl = closed_loop(&p, &of.design.controller).unwrap();
        let peak = peak_gain(&cl, SWEEP);
        assert!(peak < of.gamma && peak > 0.99 * opt, "cz {cz}, N {n}: peak {peak}, γ {}", of.gamma);
        let cl_fi = closed_loop_full_information(&p, &fi.design.gain).unwrap();
        assert!(peak_gain(&cl_fi, SWEEP) < fi.gamma);
    }
}

/// On random plants (unstable, D11 ≠ 0): the OF optimum is at least the FI optimum and
/// the lower bounds; the verdict flips across each optimum; the central controllers at
/// 1.05·γ_opt give stable closed loops whose peak gain is below γ.
#[test]
fn random_plants_optimal_levels_and_closed_loops() {
    for seed in 0..5 {
        let p = random_plant(&mut SplitMix64::new(300 + seed), DIMS, 1.2, seed % 2 == 1);
        let fi = optimal_hinf_full_information(&p).unwrap();
        let of = optimal_hinf_output_feedback(&p).unwrap();
        assert!(gamma_lower_bound_full_information(&p).unwrap() <= fi.gamma);
        assert!(gamma_lower_bound_output_feedback(&p).unwrap() <= of.gamma);
        assert!(of.gamma >= fi.lower, "seed {seed}: OF {} < FI {}", of.gamma, fi.lower);
        assert!(!feasible_fi(&p, fi.lower * (1.0 - 1e-3)) && feasible_fi(&p, fi.gamma));
        assert!(!feasible_of(&p, of.lower * (1.0 - 1e-3)) && feasible_of(&p, of.gamma));
        for gamma in [1.05 * of.gamma, 3.0 * of.gamma] {
            let k = hinf_output_feedback(&p, gamma).unwrap().unwrap();
            let peak = peak_gain(&closed_loop(&p, &k.controller).unwrap(), SWEEP);
            assert!(peak < gamma, "seed {seed}: OF peak {peak} ≥ γ {gamma}");
            let f = hinf_full_information(&p, gamma).unwrap().unwrap();
            let peak = peak_gain(&closed_loop_full_information(&p, &f.gain).unwrap(), SWEEP);
            assert!(peak < gamma, "seed {seed}: FI peak {peak} ≥ γ {gamma}");
        }
    }
}

/// Markov parameters D, CB, CAB, CA²B of a system (coordinate free).
fn markov(k: &StateSpace) -> Vec<preview_core::linalg::Matrix> {
    let mut out = vec![k.d.clone()];
    let mut ab = k.b.clone();
    for _ in 0..3 {
        out.push(&k.c * &ab);
        ab = &k.a * &ab;
    }
    out
}

/// As γ → ∞ the H∞ central controllers tend to the H2-optimal ones (the FI gain and the
/// OF controller's transfer function), at rate O(γ⁻²).
#[test]
fn large_gamma_recovers_h2() {
    for seed in 0..3 {
        let p = random_plant(&mut SplitMix64::new(400 + seed), DIMS, 1.1, seed == 2);
        let gamma = 1e4;
        let h2 = h2_full_information(&p).unwrap();
        let hinf = hinf_full_information(&p, gamma).unwrap().unwrap();
        let scale = max_abs(&h2.gain.matrix());
        assert!(max_abs(&(hinf.gain.matrix() - h2.gain.matrix())) < 1e-5 * scale, "seed {seed}: FI gains differ");
        let h2 = h2_output_feedback(&p).unwrap();
        let hinf = hinf_output_feedback(&p, gamma).unwrap().unwrap();
        for (a, b) in markov(&hinf.controller).iter().zip(markov(&h2.controller)) {
            assert!(max_abs(&(a - &b)) < 1e-5 * (1.0 + max_abs(&b)), "seed {seed}: OF controllers differ");
        }
    }
}

#[test]
fn bad_gamma_and_assumptions_are_errors() {
    let p = one_step(1.0);
    for gamma in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let err = hinf_full_information(&p, gamma).unwrap_err();
        assert!(err.to_string().starts_with("gamma:"), "{err}");
    }
    let mut sys = p.system().clone();
    sys.d[(1, 1)] = 0.0; // D12 = 0
    let bad = GeneralisedPlant::new(sys, 1, 1, 2, 1).unwrap();
    for err in [
        hinf_full_information(&bad, 1.0).unwrap_err(),
        hinf_output_feedback(&bad, 1.0).unwrap_err(),
        optimal_hinf_output_feedback(&bad).unwrap_err(),
    ] {
        assert!(matches!(err, Error::Assumption { .. }) && err.to_string().contains("(A2)"), "{err}");
    }
    let why = hinf_full_information(&p, 0.5).unwrap().unwrap_err();
    let err = why.into_error(0.5);
    assert!(matches!(err, Error::GammaTooLow { .. }) && err.to_string().contains("∇ < 0"), "{err}");
}

/// Output estimation: x⁺ = w1, y = x + ρw2, z = x + u. With an impulse pair
/// w1(k−1) = a, w2(k) = b every linear causal controller outputs u(k) = −h0(a + ρb) and
/// nothing else reaches z, so ‖T‖∞² ≥ min_h0 ‖[1 − h0, −ρh0]‖² = ρ²/(1 + ρ²), attained by
/// u = −y/(1 + ρ²): γ_opt = ρ/√(1 + ρ²). Full information would reach 0 (u = −x), so
/// the output-feedback level is set by the filtering DARE (6.74), which here is the dual
/// of [`one_step`]'s control DARE: its feasibility quantity is ρ²/(1 + ρ²) − γ².
#[test]
fn output_estimation_closed_form() {
    let rho = 0.5f64;
    let p = GeneralisedPlant::from_blocks(
        zeros(1, 1),
        from_row_slice(1, 2, &[1.0, 0.0]),
        zeros(1, 1),
        from_row_slice(1, 1, &[1.0]),
        from_row_slice(1, 1, &[1.0]),
        zeros(1, 2),
        from_row_slice(1, 1, &[1.0]),
        from_row_slice(1, 2, &[0.0, rho]),
        zeros(1, 1),
        TS,
    )
    .unwrap();
    let opt = rho / (1.0 + rho * rho).sqrt();
    assert!(!feasible_of(&p, opt * (1.0 - 1e-3)) && feasible_of(&p, opt * (1.0 + 1e-3)));
    assert!(feasible_fi(&p, 0.1 * opt));
    // The FI search runs towards γ_opt = 0 until the existence test fails numerically.
    let fi = optimal_hinf_full_information(&p).unwrap();
    assert!(fi.gamma < 1e-4 * opt, "FI γ {}", fi.gamma);
    assert!(peak_gain(&closed_loop_full_information(&p, &fi.design.gain).unwrap(), SWEEP) < fi.gamma);
    let gamma = 0.9 * opt;
    match hinf_output_feedback(&p, gamma).unwrap() {
        Err(Infeasibility::FilterNotFeasible { max_eigenvalue }) => {
            let expected = rho * rho / (1.0 + rho * rho) - gamma * gamma;
            assert!((max_eigenvalue - expected).abs() < 1e-12, "{max_eigenvalue} vs {expected}");
        }
        other => panic!("expected the filter feasibility test to fail, got {other:?}"),
    }
    let best = optimal_hinf_output_feedback(&p).unwrap();
    assert!(best.gamma >= opt && best.gamma <= opt * (1.0 + GAMMA_RELATIVE_TOLERANCE), "{} vs {opt}", best.gamma);
    assert!((best.design.controller.d[(0, 0)] + 1.0 / (1.0 + rho * rho)).abs() < 1e-2);
    assert!(peak_gain(&closed_loop(&p, &best.design.controller).unwrap(), SWEEP) < best.gamma);
}
