//! The H2 cost analysis of §4.5: the optimal norm for every N from one pass of (4.48),
//! its N = 0 and N → ∞ values, γ%,imp (4.49) with the radical restored, and the smallest
//! N reaching a target. Checked against brute force, the §1.2 closed form, Table 8.1
//! (docs/formulation.md) and the toolbox demo of App. B.1.

mod support;

use preview_core::h2;
use preview_core::linalg::{Matrix, eye};
use preview_core::lti::StateSpace;
use preview_core::preview::{Information, PreviewProblem, Weights};
use preview_core::random::SplitMix64;
use support::h2::*;
use support::plants::{first_order, toolbox_demo_plant, tracking_plant, with_unit};

#[test]
fn norm_for_every_n_from_one_pass_matches_brute_force() {
    for seed in 0..6 {
        let mut rng = SplitMix64::new(500 + seed);
        let measured = seed % 2 == 1;
        let shape = Shape::random(&mut rng, measured);
        let pr = random_problem(&mut rng, shape, 0);
        let info = if measured { Information::Output } else { Information::Full };
        let analysis = h2::synthesise(&pr, info).unwrap().analysis;
        for n in [0, 1, 3, 8] {
            let aug = augmented(&PreviewProblem { preview: n, ..pr.clone() });
            let brute = if measured { brute_of(&aug).norm } else { brute_fi(&aug).norm };
            let e = rel_f(analysis.norm(n), brute);
            assert!(e < 1e-8, "seed {seed}, N = {n}, {shape:?}: {e:.2e}");
        }
        assert!(rel_f(analysis.zero_preview_norm(), analysis.norm(0)) < 1e-14);
    }
}

#[test]
fn infinite_preview_limit_and_gamma_imp_are_consistent() {
    let mut rng = SplitMix64::new(42);
    let mut shape = Shape::random(&mut rng, false);
    shape.nr = 1;
    let pr = random_problem(&mut rng, shape, 0);
    let a = h2::synthesise(&pr, Information::Full).unwrap().analysis;
    // The reductions are non-negative and sum to Tr{Ŝ'ΓŜ}: at large N the norm reaches
    // the limit computed from the one Lyapunov equation for Γ.
    let d = a.reductions(400);
    assert!(d.iter().all(|&x| x >= -1e-15));
    assert!(rel_f(d.iter().sum(), a.max_reduction) < 1e-10);
    assert!(rel_f(a.norm(400), a.infinite_preview_norm()) < 1e-10);
    // The brute-force norm at N = 40 lies between the N = 0 value and the limit.
    let b = brute_fi(&augmented(&PreviewProblem { preview: 40, ..pr.clone() })).norm;
    assert!(b <= a.zero_preview_norm() + 1e-12 && b >= a.infinite_preview_norm() - 1e-12);
    let curve = a.gamma_imp_curve(60);
    assert!(curve.windows(2).all(|w| w[1] >= w[0] - 1e-12), "γ%,imp is non-decreasing");
    for n in [0, 5, 17] {
        assert!((curve[n] - a.gamma_imp_percent(n)).abs() < 1e-12);
    }
    let target = 0.5 * (curve[3] + curve[4]);
    assert_eq!(a.smallest_preview(target, 100), Some(4));
    assert_eq!(a.smallest_preview(100.0 + 1e-9, 50), None);
}

#[test]
fn section_1_2_closed_form_for_long_preview() {
    // G = (Z − cz)/(Z − cp), e = G u − r(k − N), z = [e; ρu], ρ = 1e-5, feedforward:
    // ‖E‖₂ → √(cz² − 1)/cz^(N+1) as ρ → 0 (§1.2, App. A.1).
    let (cz, cp, rho) = (1.6, 0.4, 1e-5);
    let ts = 0.1;
    let one = |v: f64| Matrix::from_fn(1, 1, |_, _| v);
    let a = one(cp);
    let b = Matrix::from_fn(1, 2, |_, j| if j == 1 { 1.0 } else { 0.0 });
    let c = Matrix::from_fn(2, 1, |i, _| if i == 0 { cp - cz } else { 0.0 });
    let d = preview_core::linalg::from_row_slice(2, 2, &[-1.0, 1.0, 0.0, rho]);
    let g = StateSpace::new(a, b, c, d, preview_core::lti::TimeDomain::Discrete { ts }).unwrap();
    let ch = preview_core::preview::Channels { r: 1, w: 0, u: 1, z: 2, y: 0 };
    let wr = StateSpace::gain(eye(1), g.domain);
    for n in [0, 2, 6, 12] {
        let pr = PreviewProblem::new(g.clone(), ch, wr.clone(), n).unwrap();
        let norm = h2::synthesise(&pr, Information::Output).unwrap().norm;
        let exact = (cz * cz - 1.0).sqrt() / cz.powi(n as i32 + 1);
        // The control weight only adds cost: ‖E‖₂ ≤ norm ≤ √(‖E₀‖² + ρ²‖K₀‖²) for the
        // unweighted optimum K₀, a relative excess of ρ²‖K₀‖²/(2‖E₀‖²). Below the closed
        // form by more than rounding (1e-9) is wrong; above it, up to 1e-4 (‖E₀‖² falls to
        // 8e-6 at N = 12, so the excess is up to ~1e-5·‖K₀‖²).
        let rel = norm / exact - 1.0;
        assert!((-1e-9..=1e-4).contains(&rel), "N = {n}: {norm} vs {exact} (rel {rel:.1e})");
    }
}

// Table 8.1's norms and γ%,imp are checked in core/tests/table_8_1.rs against the
// independent reference values (scripts/reference/table_8_1.py).

/// The toolbox demo (App. B.1): output feedback, w = [noise, output disturbance],
/// Wz = diag(10·Z/(Z − 0.99), 1), Wr = 1.
fn toolbox_demo(n: usize) -> PreviewProblem {
    let (g, ch) = tracking_plant(&toolbox_demo_plant(), 20.0, true);
    let wz = with_unit(&first_order(0.99, 1.0, 9.9, 10.0, 0.002));
    PreviewProblem::weighted(g, ch, &Weights { wz: Some(wz), wr: None, ww: None }, n).unwrap()
}

#[test]
fn toolbox_demo_reaches_its_limit_by_n_1000() {
    // γ%,imp depends only on the full-information quantities (§4.5), so it is the same
    // for the demo's output-feedback design.
    let design = h2::synthesise(&toolbox_demo(200), Information::Full).unwrap();
    let a = &design.analysis;
    let pct = a.gamma_imp_percent(1000);
    assert!(pct > 99.0 && pct <= 100.0, "γ%,imp(1000) = {pct}");
    assert!(rel_f(a.norm(1000), a.infinite_preview_norm()) < 0.01);
    let n99 = a.smallest_preview(99.0, 5000).unwrap();
    assert!(n99 <= 1000 && a.gamma_imp_percent(n99) >= 99.0 && a.gamma_imp_percent(n99 - 1) < 99.0);
    let brute = brute_fi(&augmented(&toolbox_demo(200))).norm;
    assert!(rel_f(design.norm, brute) < 1e-8, "{} vs {brute}", design.norm);
}

#[test]
fn toolbox_demo_output_feedback_norm_equals_its_closed_loop_norm() {
    // The brute-force estimation DARE of the demo's augmented plant does not solve with
    // the riccati module at present (its pencil is reported as not disconjugate), so the
    // efficient N = 200 design is checked on the closed loop of the augmented plant with
    // K̄ (plus its shift register): stable, and with the predicted H2 norm.
    let pr = toolbox_demo(200);
    let design = h2::synthesise(&pr, Information::Output).unwrap();
    let kbar = design.output_feedback.as_ref().unwrap().controller.state_space();
    let cl = closed_loop_norm(&pr, &kbar);
    assert!(rel_f(design.norm, cl) < 1e-8, "{} vs {cl}", design.norm);
}
