//! The efficient H∞ output-feedback synthesis (Algorithm 6.2, low-order controller
//! (6.79)) against the brute-force central controller on the augmented plant.

mod support;

use preview_core::h2::{PreviewController, WINDOW_RANK_TOLERANCE};
use preview_core::hinf::{
    PreviewData, Recursion, check_output_feedback_assumptions, low_order_controller, output_feedback_existence,
};
use preview_core::linalg::{c64, max_abs, rank, sub, vstack};
use preview_core::random::SplitMix64;
use preview_core::regulator::{hinf_output_feedback, optimal_hinf_output_feedback};
use support::hinf::{Shape, brute_plant, random_problem};
use support::reference::{response_matrix, with_shift_register};

/// Verdicts at (1 ± 1e-3)·γ_opt agree with brute force, and the low-order controller,
/// fed by the delayed r(k−N) … r(k), has the brute-force central controller's transfer
/// function from [y; r(k)].
#[test]
fn output_feedback_matches_brute_force_on_random_problems() {
    let mut rng = SplitMix64::new(23);
    for (case, &n) in [0usize, 1, 2, 4, 7, 12, 20, 3].iter().enumerate() {
        let shape = Shape::random(&mut rng, true);
        let problem = random_problem(&mut rng, shape, n);
        let gp = brute_plant(&problem);
        let opt = optimal_hinf_output_feedback(&gp).unwrap();
        let data = PreviewData::new(&problem).unwrap();
        check_output_feedback_assumptions(&problem, &data).unwrap();
        let above = opt.gamma * (1.0 + 1e-3);
        let below = opt.lower * (1.0 - 1e-3);
        let mut rec = Recursion::new(&data.parts, data.sizes, above);
        let e = output_feedback_existence(&data, &mut rec, n)
            .unwrap()
            .unwrap_or_else(|f| panic!("case {case} {shape:?} N={n}: {f} above γ_opt = {}", opt.gamma));
        let kbar = low_order_controller(&problem, &data, &rec, &e).unwrap();
        assert_eq!(kbar.order(), shape.ng + shape.nr);
        let brute = hinf_output_feedback(&gp, above).unwrap().unwrap();
        let (q, lr) = (shape.q, shape.lr);
        for &(re, im) in &[(0.6, 0.8), (-0.28, 0.96), (1.5, 0.3), (0.0, -1.0)] {
            let z = c64::new(re, im);
            let kb = response_matrix(&kbar, z);
            let kf = response_matrix(&brute.controller, z);
            let scale = 1.0 + kf.norm_max();
            for u in 0..shape.m {
                for j in 0..q {
                    let d = (kb[(u, j)] - kf[(u, j)]).norm();
                    assert!(d < 1e-6 * scale, "case {case} N={n}: y-column differs by {d:.2e} at {z}");
                }
                for j in 0..lr {
                    // r(k−N+i) is column q + i·lr + j, delayed by z^−(N−i).
                    let mut sum = kb[(u, q + n * lr + j)];
                    for i in 0..n {
                        sum += kb[(u, q + i * lr + j)] / z.powi((n - i) as i32);
                    }
                    let d = (sum - kf[(u, q + j)]).norm();
                    assert!(d < 1e-6 * scale, "case {case} N={n}: r-column differs by {d:.2e} at {z}");
                }
            }
        }
        let mut rec = Recursion::new(&data.parts, data.sizes, below);
        let verdict = output_feedback_existence(&data, &mut rec, n).unwrap();
        assert!(verdict.is_err(), "case {case} {shape:?} N={n}: feasible below γ_opt = {}", opt.lower);
    }
}

/// The runnable form of K̄ (6.79) feeds its ring buffer through the fewest FIR rows any
/// realisation on that buffer can have: the rank of K̄'s columns on r(k−N+1) … r(k−1),
/// which is at most lr + lw + m (the window acts through the worst-case disturbance and
/// the control only) and at most n_K + m; and it is K̄ again to rounding. Seeded random
/// problems of several shapes and previews.
#[test]
fn the_runnable_form_has_the_window_rank_fir_rows_and_is_the_same_controller() {
    let mut rng = SplitMix64::new(67);
    let mut compressed = 0;
    for (case, &n) in [1usize, 2, 4, 7, 12, 20, 30, 3, 9, 16].iter().enumerate() {
        let shape = Shape::random(&mut rng, true);
        let problem = random_problem(&mut rng, shape, n);
        let data = PreviewData::new(&problem).unwrap();
        check_output_feedback_assumptions(&problem, &data).unwrap();
        let gamma = optimal_hinf_output_feedback(&brute_plant(&problem)).unwrap().gamma * 1.01;
        let mut rec = Recursion::new(&data.parts, data.sizes, gamma);
        let e = output_feedback_existence(&data, &mut rec, n).unwrap().unwrap();
        let kbar = low_order_controller(&problem, &data, &rec, &e).unwrap();
        let (q, lr, m, nk) = (shape.q, shape.lr, shape.m, kbar.order());
        let k = PreviewController::from_state_space(&kbar, q, lr, n).unwrap();
        let window = vstack(&[&sub(&kbar.b, 0, q + lr, nk, (n - 1) * lr), &sub(&kbar.d, 0, q + lr, m, (n - 1) * lr)]);
        let rows = k.fir.nrows();
        assert_eq!(rows, rank(&window, WINDOW_RANK_TOLERANCE).unwrap(), "case {case} {shape:?} N={n}");
        assert!(rows <= (shape.lr + shape.lw + m).min(nk + m), "case {case} {shape:?} N={n}: {rows} rows");
        compressed += usize::from(rows < nk + m);
        let back = k.state_space();
        let scale = max_abs(&kbar.b).max(max_abs(&kbar.d));
        for (name, got, want) in [("B", &back.b, &kbar.b), ("D", &back.d, &kbar.d)] {
            let err = max_abs(&(got - want));
            assert!(err < 1e-11 * scale, "case {case} {shape:?} N={n}: {name} differs by {err:.1e}");
        }
        assert_eq!((back.a, back.c), (kbar.a.clone(), kbar.c.clone()), "case {case}");
    }
    assert!(compressed >= 3, "only {compressed} of 10 cases had fewer FIR rows than n_K + m");
}

/// The optimal output-feedback γ agrees with brute-force bisection to 1e-4 relative,
/// above γ_low, and brute force accepts the returned controller's level.
#[test]
fn optimal_output_feedback_gamma_matches_brute_force() {
    let mut rng = SplitMix64::new(31);
    for (case, &n) in [0usize, 2, 5, 9, 16].iter().enumerate() {
        let shape = Shape::random(&mut rng, true);
        let problem = random_problem(&mut rng, shape, n);
        let gp = brute_plant(&problem);
        let brute = optimal_hinf_output_feedback(&gp).unwrap();
        let eff = preview_core::hinf::optimal_hinf_output_feedback(&problem).unwrap();
        let g = eff.design.gamma;
        assert!(
            g >= brute.lower * (1.0 - 1e-9) && eff.lower <= brute.gamma * (1.0 + 1e-9),
            "case {case} {shape:?} N={n}: [{}, {g}] vs brute [{}, {}]",
            eff.lower,
            brute.lower,
            brute.gamma
        );
        assert!((g - brute.gamma).abs() <= 2e-4 * brute.gamma, "case {case}: γ {g} vs brute {}", brute.gamma);
        assert!(eff.gamma_low.gamma <= g);
        assert_eq!(eff.design.controller.inputs(), shape.q + (n + 1) * shape.lr);
    }
}

/// Feedforward (§6.4, Lemma 6.15): no measurement y, a stable plant; the same routes with
/// q = 0 give the brute-force γ_opt and controller (fed by r(k−N) … r(k) only).
#[test]
fn feedforward_matches_brute_force() {
    let mut rng = SplitMix64::new(41);
    let mut done = 0;
    for (case, &n) in [0usize, 3, 8, 1, 14, 6, 2, 10].iter().enumerate() {
        let shape = Shape { q: 0, ..Shape::random(&mut rng, true) };
        let problem = random_problem(&mut rng, shape, n);
        if preview_core::linalg::spectral_radius(&problem.g.a).unwrap() >= 0.95 {
            continue;
        }
        done += 1;
        let gp = brute_plant(&problem);
        let brute = optimal_hinf_output_feedback(&gp).unwrap();
        let eff = preview_core::hinf::optimal_hinf_output_feedback(&problem).unwrap();
        let g = eff.design.gamma;
        assert!(
            (g - brute.gamma).abs() <= 2e-4 * brute.gamma,
            "case {case} {shape:?} N={n}: γ {g} vs brute {}",
            brute.gamma
        );
        let k = &eff.design.controller;
        assert_eq!(k.inputs(), (n + 1) * shape.lr);
        let kf = hinf_output_feedback(&gp, g * (1.0 + 1e-3)).unwrap().unwrap().controller;
        let kb = preview_core::hinf::hinf_output_feedback(&problem, g * (1.0 + 1e-3)).unwrap().controller;
        let z = c64::new(0.6, 0.8);
        let (rb, rf) = (response_matrix(&kb, z), response_matrix(&kf, z));
        for u in 0..shape.m {
            for j in 0..shape.lr {
                let mut sum = rb[(u, n * shape.lr + j)];
                for i in 0..n {
                    sum += rb[(u, i * shape.lr + j)] / z.powi((n - i) as i32);
                }
                let d = (sum - rf[(u, j)]).norm();
                assert!(d < 1e-6 * (1.0 + rf.norm_max()), "case {case}: feedforward controller differs by {d:.2e}");
            }
        }
    }
    assert!(done >= 3, "too few stable random plants ({done})");
}

/// The returned optimal low-order controller of each random case (N = 0, 3, 8, 15, seed
/// 53), connected to the augmented plant, gives a stable closed loop whose H∞ norm
/// (lti::hinf_norm) is below the returned γ and not below the search's lower end. (Case
/// 2 sits at γ_low, its peak at θ = 2.625: a QZ that lost the symplectic pencil's
/// unit-circle eigenvalues put the norm below the lower end.)
#[test]
fn optimal_controller_closed_loop_is_below_gamma() {
    let mut rng = SplitMix64::new(53);
    for (case, &n) in [0usize, 3, 8, 15].iter().enumerate() {
        let shape = Shape::random(&mut rng, true);
        let problem = random_problem(&mut rng, shape, n);
        let gp = brute_plant(&problem);
        let opt = preview_core::hinf::optimal_hinf_output_feedback(&problem).unwrap();
        let k = with_shift_register(&opt.design.controller, shape.q, shape.lr, n);
        let cl = preview_core::regulator::closed_loop(&gp, &k).unwrap();
        let rho = preview_core::linalg::spectral_radius(&cl.a).unwrap();
        assert!(rho < 1.0, "case {case}: closed loop unstable (ρ = {rho})");
        let norm = cl.hinf_norm(1e-6).unwrap().value;
        assert!(norm < opt.design.gamma, "case {case} N={n}: ‖T‖∞ = {norm} ≥ γ = {}", opt.design.gamma);
        assert!(norm > opt.lower * (1.0 - 1e-3), "case {case}: ‖T‖∞ = {norm} below the infeasible level {}", opt.lower);
    }
}
