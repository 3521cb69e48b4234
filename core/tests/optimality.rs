//! Optimality by perturbation: no nearby controller does better than the returned one.
//!
//! H2: the closed-loop cost J(K) = ‖Fl(P, K)‖₂² is smooth in the controller's
//! realisation, so at the optimum its derivative along every direction Δ vanishes:
//! J(K ± εΔ) = J(K) + O(ε²) with no O(ε) term. The test measures the odd part
//! J(K + εΔ) − J(K − εΔ) (2ε·J′ plus O(ε³)) against the even part
//! J(K + εΔ) + J(K − εΔ) − 2J(K) (ε²·J″ > 0): a controller off the optimum by δ has
//! J′ ~ δ and fails once δ ≫ ε. Costs come from the LTI toolkit's Gramian (not from the
//! synthesis' trace formulas), on the augmented plant with the efficient controller fed
//! through a delay line.
//!
//! H∞: the central controller at a level just above γ_opt; no perturbed controller may
//! reach a closed-loop norm below the search's lower end γ_opt ≥ lower.

mod support;

use preview_core::h2;
use preview_core::linalg::{Matrix, max_abs};
use preview_core::lti::StateSpace;
use preview_core::preview::Information;
use preview_core::random::SplitMix64;
use preview_core::regulator::{FullInformationGain, closed_loop, closed_loop_full_information};
use support::hinf::{Shape, brute_plant, random_problem};
use support::reference::with_shift_register;

/// Relative perturbation size: ε·J″ ~ 1e-3·J dominates the rounding of J (~1e-13·J
/// times the Gramian's condition) by many orders, and the O(ε³) part of the odd term
/// (~1e-9·J) stays far below the even part.
const EPSILON: f64 = 1e-3;

/// |odd| ≤ this × even. At the optimum the ratio is O(ε) ≈ 1e-3; a controller off the
/// optimum by δ gives a ratio ~ δ/ε, so 0.05 fails any δ above ~5e-5 relative.
const ODD_OVER_EVEN: f64 = 0.05;

/// Directions tried per problem.
const DIRECTIONS: usize = 4;

fn h2_cost(sys: &StateSpace) -> f64 {
    sys.h2_norm().unwrap().powi(2)
}

/// `k` with every realisation matrix moved by `t·ε·scale·Δ`, Δ the direction drawn for
/// index `dir`.
fn perturbed(k: &StateSpace, dir: &[Matrix; 4], t: f64) -> StateSpace {
    let step = |m: &Matrix, d: &Matrix| m + faer::Scale(t * EPSILON * (1.0 + max_abs(m))) * d;
    StateSpace {
        a: step(&k.a, &dir[0]),
        b: step(&k.b, &dir[1]),
        c: step(&k.c, &dir[2]),
        d: step(&k.d, &dir[3]),
        domain: k.domain,
    }
}

fn direction(rng: &mut SplitMix64, k: &StateSpace) -> [Matrix; 4] {
    [
        rng.matrix(k.a.nrows(), k.a.ncols()),
        rng.matrix(k.b.nrows(), k.b.ncols()),
        rng.matrix(k.c.nrows(), k.c.ncols()),
        rng.matrix(k.d.nrows(), k.d.ncols()),
    ]
}

/// Asserts that `cost` is stationary with positive curvature at `k` along random
/// directions.
fn assert_stationary(what: &str, rng: &mut SplitMix64, k: &StateSpace, cost: impl Fn(&StateSpace) -> f64) {
    let j0 = cost(k);
    for d in 0..DIRECTIONS {
        let dir = direction(rng, k);
        let (plus, minus) = (cost(&perturbed(k, &dir, 1.0)), cost(&perturbed(k, &dir, -1.0)));
        let (odd, even) = (plus - minus, plus + minus - 2.0 * j0);
        assert!(even > 0.0, "{what}, direction {d}: J = {j0}, J(±ε) = {plus}, {minus}: not a minimum");
        assert!(
            odd.abs() <= ODD_OVER_EVEN * even,
            "{what}, direction {d}: odd part {odd:.3e} vs even part {even:.3e}: J has a slope at K"
        );
    }
}

#[test]
fn efficient_h2_output_feedback_is_stationary() {
    let mut rng = SplitMix64::new(401);
    for (case, n) in [0usize, 2, 5, 1].into_iter().enumerate() {
        let shape = Shape::random(&mut rng, true);
        let problem = random_problem(&mut rng, shape, n);
        let design = h2::synthesise(&problem, Information::Output).unwrap();
        let kbar = design.output_feedback.as_ref().unwrap().controller.state_space();
        let k = with_shift_register(&kbar, shape.q, shape.lr, n);
        let gp = brute_plant(&problem);
        let what = format!("case {case} {shape:?} N = {n}");
        let cost = |k: &StateSpace| h2_cost(&closed_loop(&gp, k).unwrap());
        // The Gramian cost agrees with the synthesis' own norm (trace formulas).
        let j0 = cost(&k);
        assert!((j0.sqrt() / design.norm - 1.0).abs() < 1e-9, "{what}: ‖T‖₂ = {} vs {}", j0.sqrt(), design.norm);
        assert_stationary(&what, &mut rng, &k, cost);
    }
}

#[test]
fn efficient_h2_full_information_is_stationary() {
    let mut rng = SplitMix64::new(402);
    for (case, n) in [0usize, 3, 6].into_iter().enumerate() {
        let shape = Shape::random(&mut rng, false);
        let problem = random_problem(&mut rng, shape, n);
        let design = h2::synthesise(&problem, Information::Full).unwrap();
        let gp = brute_plant(&problem);
        let gain = design.full_information.gain();
        let k = StateSpace::gain(gain, problem.g.domain);
        let nx = gp.order();
        let cost = |k: &StateSpace| {
            let fx = Matrix::from_fn(k.d.nrows(), nx, |i, j| k.d[(i, j)]);
            let fw = Matrix::from_fn(k.d.nrows(), k.d.ncols() - nx, |i, j| k.d[(i, nx + j)]);
            h2_cost(&closed_loop_full_information(&gp, &FullInformationGain { fx, fw }).unwrap())
        };
        let what = format!("case {case} {shape:?} N = {n}");
        assert!((cost(&k).sqrt() / design.norm - 1.0).abs() < 1e-9, "{what}: norm differs");
        assert_stationary(&what, &mut rng, &k, cost);
    }
}

#[test]
fn no_nearby_controller_beats_the_hinf_optimum() {
    let mut rng = SplitMix64::new(403);
    for (case, n) in [0usize, 2, 4].into_iter().enumerate() {
        let shape = Shape::random(&mut rng, true);
        let problem = random_problem(&mut rng, shape, n);
        let gp = brute_plant(&problem);
        let opt = preview_core::regulator::optimal_hinf_output_feedback(&gp).unwrap();
        let k = &opt.design.controller;
        let norm = |k: &StateSpace| closed_loop(&gp, k).unwrap().hinf_norm(1e-10).map(|n| n.value);
        for t in [1.0, -1.0, 10.0, -10.0] {
            for d in 0..DIRECTIONS {
                let dir = direction(&mut rng, k);
                // An unstable closed loop (infinite norm) is no better either.
                if let Ok(value) = norm(&perturbed(k, &dir, t)) {
                    assert!(
                        value >= opt.lower * (1.0 - 1e-10),
                        "case {case} N = {n}, step {t}, direction {d}: ‖T‖∞ = {value} below γ_opt ≥ {}",
                        opt.lower
                    );
                }
            }
        }
    }
}
