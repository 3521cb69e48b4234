//! The chapter 8 example plant (8.1): the Tustin discretisation of
//! 101/(s(s² + 2s + 101)) at Ts = 0.001 s (docs/formulation.md), with poles at 1 and near 1,
//! in the tracking set-up z = [We(Φr − z_g); u], Wr = 1, full information.

use super::{Data, relative_error};
use crate::linalg::{Matrix, block, block_diag, eye, hstack, vstack, zeros};

const TS: f64 = 0.001;

/// `(A, B, C, D)` of the plant ([`crate::fixtures::chapter8_plant`]).
pub(super) fn plant() -> (Matrix, Matrix, Matrix, Matrix) {
    let g = crate::fixtures::chapter8_plant();
    (g.a, g.b, g.c, g.d)
}

/// The augmented FI plant of docs/formulation.md for the tracking problem with static Wr = 1,
/// preview N ≥ 1: state [x_g; x_p], exogenous η = r, z = [We(r(k−N) − y_g); u].
/// Returns (A, B1, B2, C1, D12) (D11 = 0 because r reaches z only through the delay).
pub(super) fn augmented(we: f64, n: usize) -> (Matrix, Matrix, Matrix, Matrix, Matrix) {
    let (ag, bg, cg, dg) = plant();
    let ap = Matrix::from_fn(n, n, |i, j| if j == i + 1 { 1.0 } else { 0.0 });
    let bp = Matrix::from_fn(n, 1, |i, _| if i + 1 == n { 1.0 } else { 0.0 });
    let cp = Matrix::from_fn(1, n, |_, j| if j == 0 { 1.0 } else { 0.0 });
    let a = block_diag(&[&ag, &ap]);
    let b1 = vstack(&[&zeros(3, 1), &bp]);
    let b2 = vstack(&[&bg, &zeros(n, 1)]);
    let c1 = block(&[&[&(-we * &cg), &(we * &cp)], &[&zeros(1, 3), &zeros(1, n)]]);
    let d12 = vstack(&[&(-we * &dg), &eye(1)]);
    (a, b1, b2, c1, d12)
}

/// The H2 control DARE (Q, R, L) = (C1'C1, D12'D12, D12'C1) of (A, B2).
fn h2_data(a: &Matrix, b2: &Matrix, c1: &Matrix, d12: &Matrix) -> Data {
    Data { a: a.clone(), b: b2.clone(), q: c1.transpose() * c1, r: d12.transpose() * d12, l: d12.transpose() * c1 }
}

/// The H∞ FI DARE of §6.2.1 with D11 = 0: B = [B1 B2], R = diag(−γ²I, D12'D12),
/// L = [0; D12'C1].
fn hinf_data(a: &Matrix, b1: &Matrix, b2: &Matrix, c1: &Matrix, d12: &Matrix, gamma: f64) -> Data {
    let lw = b1.ncols();
    Data {
        a: a.clone(),
        b: hstack(&[b1, b2]),
        q: c1.transpose() * c1,
        r: block_diag(&[&(-(gamma * gamma) * eye(lw)), &(d12.transpose() * d12)]),
        l: vstack(&[&zeros(lw, a.nrows()), &(d12.transpose() * c1)]),
    }
}

#[test]
fn plant_has_the_expected_poles_and_gains() {
    let (ag, bg, cg, dg) = plant();
    let poles = crate::linalg::eigenvalues(&ag).unwrap();
    let expected = [num_complex(1.0, 0.0), exp_pole(-1.0, 10.0), exp_pole(-1.0, -10.0)];
    for p in expected {
        // Tustin maps s to (1 + sT/2)/(1 − sT/2), which agrees with e^{sT} to O((sT)³).
        let closest = poles.iter().map(|q| (q - p).norm()).fold(f64::INFINITY, f64::min);
        assert!(closest < 1e-6, "pole {p} missing from {poles:?}");
    }
    // The printed (rounded) form 1.26e-8 (Z+1)³/((Z−1)(Z² − 1.998Z + 0.998)) at Z = 2.
    let printed = 1.26e-8 * 27.0 / (4.0 - 3.996 + 0.998);
    let at_2 = (&cg * crate::linalg::inverse(&(faer::Scale(2.0) * eye(3) - &ag), "2I − A").unwrap() * &bg)[(0, 0)]
        + dg[(0, 0)];
    assert!((at_2 - printed).abs() < 5e-3 * printed, "G(2) = {at_2} vs {printed}");
}

fn num_complex(re: f64, im: f64) -> crate::linalg::c64 {
    crate::linalg::c64::new(re, im)
}

fn exp_pole(re: f64, im: f64) -> crate::linalg::c64 {
    let (s, c) = (im * TS).sin_cos();
    let m = (re * TS).exp();
    num_complex(m * c, m * s)
}

/// The H2 norm of the FI closed loop (u = Fx + F₀η, docs/formulation.md) from the control DARE of
/// the augmented plant: with D11 = 0 and the optimal F₀ = −R̄⁻¹B2'XB1,
/// ‖T‖₂² = Tr(B1'XB1 − (B2'XB1)'R̄⁻¹(B2'XB1)).
fn fi_h2_norm(we: f64, n: usize) -> f64 {
    let (a, b1, b2, c1, d12) = augmented(we, n);
    let sol = h2_data(&a, &b2, &c1, &d12).solve();
    assert!(
        sol.diagnostics.relative_residual < 1e-13 && sol.diagnostics.spectral_radius < 1.0,
        "{:?}",
        sol.diagnostics
    );
    let m = b2.transpose() * &sol.x * &b1;
    let r_bar = d12.transpose() * &d12 + b2.transpose() * &sol.x * &b2;
    let cost = b1.transpose() * &sol.x * &b1 - m.transpose() * crate::linalg::solve(&r_bar, &m, "R̄").unwrap();
    cost[(0, 0)].sqrt()
}

/// Table 8.1's H2 column for We = 1000 as recomputed by an independent brute-force
/// synthesis (docs/formulation.md): 998.748 (N = 30), 995.368 (N = 50), 992.094 (N = 200).
#[test]
fn h2_norms_match_table_8_1() {
    for (n, published) in [(30, 998.748), (50, 995.368), (200, 992.094)] {
        let norm = fi_h2_norm(1000.0, n);
        assert!((norm - published).abs() < 6e-4, "N = {n}: {norm} vs {published}");
    }
}

/// The plant-sized H2 DARE (the ng = 3 equation of Lemma 4.1) is the x_g block of the
/// augmented one: the delay line does not change the plant's own cost-to-go.
#[test]
fn plant_dare_is_the_plant_block_of_the_augmented_dare() {
    let we = 1000.0;
    let (ag, bg, cg, dg) = plant();
    let d12 = vstack(&[&(-we * &dg), &eye(1)]);
    let c1 = vstack(&[&(-we * &cg), &zeros(1, 3)]);
    let small = h2_data(&ag, &bg, &c1, &d12).solve();
    let (a, _, b2, c1, d12) = augmented(we, 30);
    let big = h2_data(&a, &b2, &c1, &d12).solve();
    let block = crate::linalg::sub(&big.x, 0, 0, 3, 3);
    assert!(relative_error(&block, &small.x) < 1e-9, "{:?} vs {:?}", block, small.x);
    assert!(small.diagnostics.relative_residual < 1e-14, "{:?}", small.diagnostics);
    small.ensure_nonnegative("ch. 8 H2 DARE").unwrap();
}

/// The H∞ FI DARE of the ch. 8 tracking problem at N = 5. Table 8.1 gives γ_opt = 1000.0
/// for We = 1000: above it the DARE has a stabilising, feasible (∇ < 0) and non-negative
/// solution; below it the pencil (6.6) has unit-circle eigenvalues.
#[test]
fn hinf_fi_dare_solves_above_the_optimum_and_fails_below() {
    let (a, b1, b2, c1, d12) = augmented(1000.0, 5);
    for gamma in [1001.0, 1010.0, 1100.0, 1500.0, 2000.0, 5000.0] {
        let sol = hinf_data(&a, &b1, &b2, &c1, &d12, gamma).solve();
        let d = sol.diagnostics;
        assert!(
            d.relative_residual < 1e-13 && d.balanced_residual < 1e-13 && d.spectral_radius < 1.0,
            "γ {gamma}: {d:?}"
        );
        sol.ensure_feasible(1, "H∞ FI DARE").unwrap();
        sol.ensure_nonnegative("H∞ FI DARE").unwrap();
    }
    for gamma in [999.0, 900.0] {
        assert_unit_circle(hinf_data(&a, &b1, &b2, &c1, &d12, gamma));
    }
    // The same at N = 30, within 0.05 % of the optimum on either side.
    let (a, b1, b2, c1, d12) = augmented(1000.0, 30);
    let sol = hinf_data(&a, &b1, &b2, &c1, &d12, 1000.5).solve();
    assert!(
        sol.diagnostics.relative_residual < 1e-13 && sol.diagnostics.spectral_radius < 1.0,
        "{:?}",
        sol.diagnostics
    );
    sol.ensure_feasible(1, "H∞ FI DARE").unwrap();
    sol.ensure_nonnegative("H∞ FI DARE").unwrap();
    // Below the optimum there is no stabilising solution. At N = 30 the pencil also has
    // 60 eigenvalues at 0 and ∞ (the delay line), and whether QZ reports the critical
    // pair as on the unit circle or miscounts the stable subspace is not robust, so only
    // the verdict is checked here; N = 5 above checks the classification.
    let err = hinf_data(&a, &b1, &b2, &c1, &d12, 999.5).dare().solve("H∞ FI DARE").unwrap_err();
    assert!(matches!(err, crate::error::Error::Riccati { .. }), "{err}");
}

fn assert_unit_circle(data: Data) {
    let err = data.dare().solve("H∞ FI DARE").unwrap_err();
    assert!(
        matches!(
            err,
            crate::error::Error::Riccati { failure: crate::error::RiccatiFailure::UnitCircleEigenvalues { .. }, .. }
        ),
        "{err}"
    );
}

/// Balancing matters: the same H∞ problem with its plant states in badly chosen units
/// (x = T x̃, T = diag(1/k, 1, k, 1, …)) breaks the unbalanced doubling (I + GₖHₖ looks
/// singular), while the balanced solver returns X̃ = T'XT entry for entry.
#[test]
fn balancing_recovers_badly_scaled_states() {
    let (a, b1, b2, c1, d12) = augmented(1000.0, 5);
    let reference = hinf_data(&a, &b1, &b2, &c1, &d12, 1100.0).solve();
    for k in [1e30, 1e60] {
        let (mut t, mut t_inv) = (eye(8), eye(8));
        (t[(0, 0)], t[(2, 2)], t_inv[(0, 0)], t_inv[(2, 2)]) = (1.0 / k, k, k, 1.0 / k);
        let data = hinf_data(&(&t_inv * &a * &t), &(&t_inv * &b1), &(&t_inv * &b2), &(&c1 * &t), &d12, 1100.0);
        assert!(data.dare().solve_unbalanced("unbalanced").is_err(), "k {k:e}: unbalanced solve succeeded");
        let sol = data.solve();
        let expected = t.transpose() * &reference.x * &t;
        let worst = (0..8)
            .flat_map(|i| (0..8).map(move |j| (i, j)))
            .filter(|&(i, j)| expected[(i, j)] != 0.0)
            .map(|(i, j)| ((sol.x[(i, j)] - expected[(i, j)]) / expected[(i, j)]).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-7, "k {k:e}: entry-wise relative error {worst:e}");
        assert!((sol.diagnostics.spectral_radius - reference.diagnostics.spectral_radius).abs() < 1e-8);
    }
}
