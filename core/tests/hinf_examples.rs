//! The thesis' published H∞ results, reproduced by the efficient full-information
//! synthesis: §1.2 (γ_opt = cz^−N), Table 8.1's H∞ column, and the §8.2 observation
//! that H∞ and H2 preview controllers converge as N grows when there is no w.

mod support;

use preview_core::hinf::optimal_hinf_full_information;
use preview_core::linalg::{Matrix, eye, from_row_slice, hstack, max_abs, sub, vstack, zeros};
use preview_core::lti::{StateSpace, TimeDomain};
use preview_core::preview::{Channels, Information, PreviewProblem};
use support::plants::chapter8_plant;

/// The plant `[r, u] → z` as a preview problem with Wr = 1 and no w, y.
fn problem(a: Matrix, b: Matrix, c: Matrix, d: Matrix, ts: f64, n: usize) -> PreviewProblem {
    let domain = TimeDomain::Discrete { ts };
    let z = c.nrows();
    let g = StateSpace::new(a, b, c, d, domain).unwrap();
    let wr = StateSpace::gain(eye(1), domain);
    PreviewProblem::new(g, Channels { r: 1, w: 0, u: 1, z, y: 0 }, wr, n).unwrap()
}

/// §1.2: G = (Z − cz)/(Z − 0.5), e = Φr − G·u, z = [e; 1e-5·u], Wr = 1: γ_opt = cz^−N.
#[test]
fn siso_example_gamma_is_cz_to_the_minus_n() {
    let cz = 1.05;
    for n in [0usize, 1, 5, 20, 60] {
        // G = 1 + (0.5 − cz)/(Z − 0.5): x⁺ = 0.5x + u, G·u = (0.5 − cz)x + u.
        let a = from_row_slice(1, 1, &[0.5]);
        let b = from_row_slice(1, 2, &[0.0, 1.0]);
        let c = from_row_slice(2, 1, &[-(0.5 - cz), 0.0]);
        let d = from_row_slice(2, 2, &[1.0, -1.0, 0.0, 1e-5]);
        let opt = optimal_hinf_full_information(&problem(a, b, c, d, 1.0, n)).unwrap();
        let expected = cz.powi(-(n as i32));
        let g = opt.design.gamma;
        assert!((g - expected).abs() <= 2e-4 * expected, "N = {n}: γ_opt = {g}, expected cz^-N = {expected}");
        assert!(opt.gamma_low.gamma <= g, "N = {n}: γ_low {} above γ_opt {g}", opt.gamma_low.gamma);
    }
}

/// Table 8.1, We = 1000: z = [We(Φr − zg); u]; γ_opt = 1000.0 for N = 30, 50, 200.
/// N = 3000 (3 s of preview, far beyond the brute force) checks the long recursion,
/// with its flushing of decayed head entries, against the same published value.
#[test]
fn table_8_1_static_error_weight() {
    for n in [30usize, 50, 200, 3000] {
        let opt = optimal_hinf_full_information(&static_weight_problem(n, false)).unwrap();
        let g = opt.design.gamma;
        assert!((g - 1000.0).abs() < 0.05, "N = {n}: γ_opt = {g}, Table 8.1 prints 1000.0");
        assert!(opt.gamma_low.gamma <= g && opt.gamma_low.gamma > 999.95, "γ_low = {}", opt.gamma_low.gamma);
    }
}

// Table 8.1's integrating-weight rows are checked in core/tests/table_8_1.rs against the
// independent reference values (scripts/reference/table_8_1.py).

/// The ch. 8 plant with We = 1000 (Fig. 8.3) as a preview problem; with `disturbance`,
/// w is added to zg before the error is formed (Fig. 8.7).
fn static_weight_problem(n: usize, disturbance: bool) -> PreviewProblem {
    let plant = chapter8_plant();
    let (ad, bd, cd, dd) = (plant.a, plant.b, plant.c, plant.d);
    let we = 1000.0;
    let lw = usize::from(disturbance);
    let b = hstack(&[&zeros(3, 1 + lw), &bd]);
    let c = vstack(&[&(faer::Scale(-we) * &cd), &zeros(1, 3)]);
    let d = if disturbance {
        from_row_slice(2, 3, &[we, -we, -we * dd[(0, 0)], 0.0, 0.0, 1.0])
    } else {
        from_row_slice(2, 2, &[we, -we * dd[(0, 0)], 0.0, 1.0])
    };
    let domain = TimeDomain::Discrete { ts: 0.001 };
    let channels = Channels { r: 1, w: lw, u: 1, z: 2, y: 0 };
    let g = StateSpace::new(ad, b, c, d, domain).unwrap();
    PreviewProblem::new(g, channels, StateSpace::gain(eye(1), domain), n).unwrap()
}

/// How far the H∞-optimal full-information design is from the H2-optimal one: the
/// largest of the relative differences (max |·| of the difference over max |·| of the H2
/// value) of Xgg (against the H2 control DARE's solution, Lemma 4.1), of the gain on
/// the plant state x_g and of the 30 preview taps nearest the plant (r(k−N) …).
fn hinf_to_h2_distance(problem: &PreviewProblem) -> f64 {
    let rel = |a: &Matrix, b: &Matrix| max_abs(&(a - b)) / max_abs(b);
    let ng = problem.g.order();
    let h2 = preview_core::h2::synthesise(problem, Information::Full).unwrap();
    let x2 = preview_core::h2::ControlRiccati::solve(&problem.partitions()).unwrap().xgg;
    let hinf = optimal_hinf_full_information(problem).unwrap().design;
    let (k2, ki) = (h2.full_information.gain(), &hinf.gain.fx);
    let taps = 30.min(problem.preview);
    [
        rel(&hinf.existence.xgg, &x2),
        rel(&sub(ki, 0, 0, 1, ng), &sub(&k2, 0, 0, 1, ng)),
        rel(&sub(ki, 0, ng, 1, taps), &sub(&k2, 0, ng, 1, taps)),
    ]
    .into_iter()
    .fold(0.0, f64::max)
}

/// §8.2 "Convergence of H2 and H∞ preview controllers": for the ch. 8 example without w
/// (Fig. 8.3, We = 1000, Wr = 1) "the H2- and H∞-optimal closed-loops coincide for large
/// N", the central H∞ controller "converges towards the H2 controller" although γ_opt
/// stays 1000, and (ch. 11) "if the signal w is omitted and N is large, then the DARE
/// partition Xgg is identical for both the H∞ and H2 DAREs". So the distance of
/// [`hinf_to_h2_distance`] must fall at every step of N = 30, 100, 200, 400, from
/// order one (the controllers really differ at short preview) to below 1e-6 (observed:
/// 31, 1.7e-2, 4e-4, 7e-8). The thesis adds that with a non-previewable w the
/// controllers "do not necessarily converge" (Fig. 8.7, w added to zg): there the same
/// distance stays of order one at N = 400 (observed 0.78), which shows the measure
/// does not shrink by itself as N grows.
#[test]
fn hinf_and_h2_controllers_converge_without_w() {
    let distances: Vec<f64> =
        [30usize, 100, 200, 400].iter().map(|&n| hinf_to_h2_distance(&static_weight_problem(n, false))).collect();
    assert!(distances[0] > 0.1, "H∞ and H2 already agree at N = 30: {distances:?}");
    assert!(distances.windows(2).all(|w| w[1] < w[0]), "not decreasing with N: {distances:?}");
    assert!(distances[3] < 1e-6, "not converged by N = 400: {distances:?}");
    let with_w = hinf_to_h2_distance(&static_weight_problem(400, true));
    assert!(with_w > 0.1, "with w the controllers converge too ({with_w:.2e})");
}
