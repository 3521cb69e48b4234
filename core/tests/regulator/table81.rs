//! Thesis Table 8.1 by brute force on the augmented plant, built here by hand: the
//! example plant (8.1), the Tustin discretisation of 101/(s(s² + 2s + 101)) at
//! Ts = 0.001 s (docs/formulation.md), preview tracking with z = [We·(Φr − z_g); u], Wr = 1,
//! full information. Reference values: H2 norms from docs/formulation.md (independent brute-force
//! values), H∞ levels from the thesis' Table 8.1 (printed to one decimal).
//! The plant has gains ~1e-8 and poles at and near 1: the hard case for the solvers.

use preview_core::linalg::{Matrix, block, eye, from_row_slice, vstack, zeros};
use preview_core::lti::{DiscretisationMethod, TimeDomain, TransferFunction};
use preview_core::regulator::{
    GeneralisedPlant, Infeasibility, h2_full_information, hinf_full_information, optimal_hinf_full_information,
};

/// The error weight We.
#[derive(Clone, Copy, Debug)]
enum ErrorWeight {
    /// We = 1000.
    Static,
    /// We = 100/(1 − Z): x_e⁺ = x_e + e, We·e = −100 x_e.
    Integrating,
}

/// The augmented plant, state [x_g (3); x_p (N); x_e (0 or 1)], w = r(k), u, z = [We·e; u]
/// with e = r(k − N) − z_g, no measurement (full information only).
fn table81_plant(preview: usize, we: ErrorWeight) -> GeneralisedPlant {
    let g = TransferFunction::new(vec![101.0], vec![1.0, 2.0, 101.0, 0.0], TimeDomain::Continuous)
        .unwrap()
        .to_state_space()
        .unwrap()
        .discretise(0.001, DiscretisationMethod::Tustin)
        .unwrap();
    let (ng, n) = (g.order(), preview);
    assert!(n >= 1);
    let mut ap = zeros(n, n);
    for i in 0..n - 1 {
        ap[(i, i + 1)] = 1.0;
    }
    let mut bp = zeros(n, 1);
    bp[(n - 1, 0)] = 1.0;
    let mut cp = zeros(1, n);
    cp[(0, 0)] = 1.0;
    let neg = |m: &Matrix| faer::Scale(-1.0) * m;
    let sc = |k: f64, m: &Matrix| faer::Scale(k) * m;
    let d12_u = from_row_slice(1, 1, &[1.0]);
    match we {
        ErrorWeight::Static => GeneralisedPlant::from_blocks(
            block(&[&[&g.a, &zeros(ng, n)], &[&zeros(n, ng), &ap]]),
            vstack(&[&zeros(ng, 1), &bp]),
            vstack(&[&g.b, &zeros(n, 1)]),
            block(&[&[&sc(-1000.0, &g.c), &sc(1000.0, &cp)], &[&zeros(1, ng), &zeros(1, n)]]),
            zeros(0, ng + n),
            zeros(2, 1),
            vstack(&[&sc(-1000.0, &g.d), &d12_u]),
            zeros(0, 1),
            zeros(0, 1),
            g.domain,
        ),
        ErrorWeight::Integrating => GeneralisedPlant::from_blocks(
            block(&[
                &[&g.a, &zeros(ng, n), &zeros(ng, 1)],
                &[&zeros(n, ng), &ap, &zeros(n, 1)],
                &[&neg(&g.c), &cp, &eye(1)],
            ]),
            vstack(&[&zeros(ng, 1), &bp, &zeros(1, 1)]),
            vstack(&[&g.b, &zeros(n, 1), &neg(&g.d)]),
            block(&[
                &[&zeros(1, ng), &zeros(1, n), &from_row_slice(1, 1, &[-100.0])],
                &[&zeros(1, ng), &zeros(1, n), &zeros(1, 1)],
            ]),
            zeros(0, ng + n + 1),
            zeros(2, 1),
            vstack(&[&zeros(1, 1), &d12_u]),
            zeros(0, 1),
            zeros(0, 1),
            g.domain,
        ),
    }
    .unwrap()
}

/// The independent H2 values of docs/formulation.md (to the printed 3 decimals).
#[test]
fn table81_h2_norms() {
    for (we, n, expected) in [
        (ErrorWeight::Static, 30, 998.748),
        (ErrorWeight::Static, 50, 995.368),
        (ErrorWeight::Static, 200, 992.094),
        (ErrorWeight::Integrating, 30, 420.202),
        (ErrorWeight::Integrating, 50, 282.026),
        (ErrorWeight::Integrating, 200, 239.588),
    ] {
        let sol = h2_full_information(&table81_plant(n, we)).unwrap();
        assert!((sol.norm - expected).abs() < 6e-4, "{we:?}, N = {n}: {} vs {expected}", sol.norm);
    }
}

/// Table 8.1's H∞ column at N = 30 and 50 where it reproduces: to the printed decimal
/// plus the search's relative 1e-4.
#[test]
fn table81_hinf_levels() {
    for (we, n, expected, tol) in [
        (ErrorWeight::Static, 30, 1000.0, 0.15),
        (ErrorWeight::Static, 50, 1000.0, 0.15),
        (ErrorWeight::Integrating, 30, 1536.3, 0.2),
    ] {
        let best = optimal_hinf_full_information(&table81_plant(n, we)).unwrap();
        assert!((best.gamma - expected).abs() < tol, "{we:?}, N = {n}: γ {} vs {expected}", best.gamma);
    }
}

/// Where Table 8.1 does not reproduce: We = 100/(1 − Z) at N = 50 (printed 1330.2) and
/// N = 200 (printed 1326.2). With the exact discretisation this brute force finds
/// γ_opt ≈ 1331.73–1331.79 at both N: the control DARE's closed-loop spectral radius
/// reaches 1 there (0.99978 at γ = 1331.79, 0.99991 at 1331.75; a Newton homotopy in γ
/// from the SDA solution converges down to 1331.75 and loses stability at 1331.74) while
/// ∇ < 0 and X > 0 hold, i.e. the extended symplectic pencil (6.6) loses its dichotomy.
/// Its non-zero eigenvalues do not depend on N (thesis Lemma 7.4), so this is the
/// N-independent bound γ_low of Lemma 7.5, and the printed 1330.2 and 1326.2 lie below
/// it: they cannot be reached with this plant. Checked here: the printed levels are
/// infeasible for want of a stabilising DARE solution, and the optimum sits within
/// 0.15 % above 1330.2.
#[test]
fn table81_hinf_weighted_n50_is_at_the_dichotomy_bound() {
    let p = table81_plant(50, ErrorWeight::Integrating);
    let verdict = hinf_full_information(&p, 1330.2).unwrap();
    assert!(matches!(verdict, Err(Infeasibility::ControlRiccati(_))), "{verdict:?}");
    let best = optimal_hinf_full_information(&p).unwrap();
    assert!(best.gamma > 1330.2 && best.gamma < 1330.2 * 1.0015, "γ {}", best.gamma);
}

/// At N = 200 the weighted optimum equals the N = 50 one (the dichotomy bound above),
/// and the unweighted one stays at 1000.0 as printed. Order 204: slow in a debug build.
#[test]
#[ignore = "order-204 γ searches, minutes in a debug build; run with -- --ignored"]
fn table81_hinf_n200() {
    let at50 = optimal_hinf_full_information(&table81_plant(50, ErrorWeight::Integrating)).unwrap();
    let at200 = optimal_hinf_full_information(&table81_plant(200, ErrorWeight::Integrating)).unwrap();
    assert!((at200.gamma - at50.gamma).abs() <= 2e-4 * at50.gamma, "{} vs {}", at200.gamma, at50.gamma);
    assert!(hinf_full_information(&table81_plant(200, ErrorWeight::Integrating), 1326.2).unwrap().is_err());
    let unweighted = optimal_hinf_full_information(&table81_plant(200, ErrorWeight::Static)).unwrap();
    assert!((unweighted.gamma - 1000.0).abs() < 0.15, "γ {}", unweighted.gamma);
}
