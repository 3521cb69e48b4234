//! The brute force in other state coordinates: P written in x = T·x′ has the same optima,
//! and each design it returns is the design of P carried over by T (gains F_x·T, costs
//! T'XT, covariances T⁻¹YT⁻ᵀ, the controller's estimate of x′ = T⁻¹x). The brute force
//! balances P internally and maps its results back, so this tests that mapping as well as
//! its independence from the coordinates it was handed.

use crate::common::{Dims, random_plant};
use preview_core::linalg::{Matrix, inverse, max_abs, transpose};
use preview_core::lti::StateSpace;
use preview_core::random::SplitMix64;
use preview_core::regulator::{
    GeneralisedPlant, h2_full_information, h2_output_feedback, hinf_full_information, hinf_output_feedback,
    optimal_hinf_full_information, optimal_hinf_output_feedback,
};

const DIMS: Dims = Dims { n: 4, nw: 3, nu: 1, nz: 2, ny: 2 };

/// P in x = T·x′: (T⁻¹AT, T⁻¹B, CT, D).
fn in_coordinates(p: &GeneralisedPlant, t: &Matrix) -> GeneralisedPlant {
    let ti = inverse(t, "T").unwrap();
    GeneralisedPlant::from_blocks(
        &ti * p.a() * t,
        &ti * p.b1(),
        &ti * p.b2(),
        p.c1() * t,
        p.c2() * t,
        p.d11(),
        p.d12(),
        p.d21(),
        p.d22(),
        p.domain(),
    )
    .unwrap()
}

/// A change of units: T = diag(10^(2u)), u uniform in [−1, 1), so the states' sizes span
/// up to four orders of magnitude and are not powers of two.
fn units(rng: &mut SplitMix64, n: usize) -> Matrix {
    Matrix::from_fn(n, n, |i, j| if i == j { 10f64.powf(2.0 * rng.uniform(-1.0, 1.0)) } else { 0.0 })
}

/// `a` and `b` agree to `tol` relative to the larger of them.
fn assert_close(a: &Matrix, b: &Matrix, tol: f64, what: &str) {
    let scale = max_abs(a).max(max_abs(b)).max(f64::MIN_POSITIVE);
    let error = max_abs(&(a - b)) / scale;
    assert!(error < tol, "{what}: relative difference {error:.3e}\n{a:?}\nvs\n{b:?}");
}

/// K with its state in x′ = T⁻¹x: (T⁻¹A_KT, T⁻¹B_K, C_KT, D_K).
fn controller_in(k: &StateSpace, t: &Matrix) -> StateSpace {
    let ti = inverse(t, "T").unwrap();
    StateSpace { a: &ti * &k.a * t, b: &ti * &k.b, c: &k.c * t, d: k.d.clone(), domain: k.domain }
}

fn assert_same_controller(k: &StateSpace, k_t: &StateSpace, t: &Matrix, what: &str) {
    let expected = controller_in(k, t);
    assert_close(&k_t.a, &expected.a, 1e-7, &format!("{what}: A_K"));
    assert_close(&k_t.b, &expected.b, 1e-7, &format!("{what}: B_K"));
    assert_close(&k_t.c, &expected.c, 1e-7, &format!("{what}: C_K"));
    assert_close(&k_t.d, &expected.d, 1e-7, &format!("{what}: D_K"));
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs())
}

/// The H2 designs, full information and output feedback, on random unstable plants in
/// random units.
#[test]
fn h2_designs_carry_over_to_other_units() {
    for seed in 0..6 {
        let mut rng = SplitMix64::new(700 + seed);
        let p = random_plant(&mut rng, DIMS, 1.2, seed % 2 == 1);
        let t = units(&mut rng, DIMS.n);
        let p_t = in_coordinates(&p, &t);
        let what = format!("seed {seed}");
        let (fi, fi_t) = (h2_full_information(&p).unwrap(), h2_full_information(&p_t).unwrap());
        assert!(relative(fi.norm, fi_t.norm) < 1e-9, "{what}: FI norm {} vs {}", fi.norm, fi_t.norm);
        assert_close(&fi_t.gain.fx, &(&fi.gain.fx * &t), 1e-8, &format!("{what}: F_x"));
        assert_close(&fi_t.gain.fw, &fi.gain.fw, 1e-8, &format!("{what}: F_w"));
        assert_close(&fi_t.x, &(transpose(&t) * &fi.x * &t), 1e-8, &format!("{what}: X"));
        let (of, of_t) = (h2_output_feedback(&p).unwrap(), h2_output_feedback(&p_t).unwrap());
        assert!(relative(of.norm, of_t.norm) < 1e-9, "{what}: OF norm {} vs {}", of.norm, of_t.norm);
        let ti = inverse(&t, "T").unwrap();
        assert_close(&of_t.y, &(&ti * &of.y * transpose(&ti)), 1e-8, &format!("{what}: Y"));
        assert_close(&of_t.l2, &(&ti * &of.l2), 1e-8, &format!("{what}: L2"));
        assert_same_controller(&of.controller, &of_t.controller, &t, &what);
    }
}

/// The H∞ optima agree to the search's tolerance, and at a fixed level above them the
/// central controllers carry over.
#[test]
fn hinf_designs_carry_over_to_other_units() {
    for seed in 0..4 {
        let mut rng = SplitMix64::new(800 + seed);
        let p = random_plant(&mut rng, DIMS, 1.2, seed % 2 == 1);
        let t = units(&mut rng, DIMS.n);
        let p_t = in_coordinates(&p, &t);
        let what = format!("seed {seed}");
        let fi = optimal_hinf_full_information(&p).unwrap().gamma;
        let fi_t = optimal_hinf_full_information(&p_t).unwrap().gamma;
        assert!(relative(fi, fi_t) < 2e-4, "{what}: FI γ_opt {fi} vs {fi_t}");
        let of = optimal_hinf_output_feedback(&p).unwrap().gamma;
        let of_t = optimal_hinf_output_feedback(&p_t).unwrap().gamma;
        assert!(relative(of, of_t) < 2e-4, "{what}: OF γ_opt {of} vs {of_t}");
        let gamma = 1.5 * of;
        let (f, f_t) = (hinf_full_information(&p, gamma), hinf_full_information(&p_t, gamma));
        let (f, f_t) = (f.unwrap().unwrap(), f_t.unwrap().unwrap());
        assert_close(&f_t.gain.fx, &(&f.gain.fx * &t), 1e-7, &format!("{what}: H∞ F_x"));
        assert_close(&f_t.x, &(transpose(&t) * &f.x * &t), 1e-7, &format!("{what}: H∞ X"));
        assert_close(&f_t.l_bar, &(&f.l_bar * &t), 1e-7, &format!("{what}: H∞ L̄"));
        let (k, k_t) = (hinf_output_feedback(&p, gamma), hinf_output_feedback(&p_t, gamma));
        let (k, k_t) = (k.unwrap().unwrap(), k_t.unwrap().unwrap());
        let ti = inverse(&t, "T").unwrap();
        assert_close(&k_t.y, &(&ti * &k.y * transpose(&ti)), 1e-7, &format!("{what}: H∞ Y"));
        assert_same_controller(&k.controller, &k_t.controller, &t, &format!("{what}: H∞"));
    }
}
