//! Efficient output-feedback and feedforward H2 preview synthesis (Lemmas 4.8, 4.9,
//! 4.12, §4.4) and the runnable low-order controller, against the brute-force
//! generalised regulator on the augmented plant.

mod support;

use preview_core::h2;
use preview_core::linalg::{Matrix, sub, zeros};
use preview_core::preview::Information;
use preview_core::preview::PreviewProblem;
use preview_core::random::SplitMix64;
use support::h2::*;

/// Random controller inputs: columns [y(k); r(k)].
fn random_inputs(rng: &mut SplitMix64, q: usize, lr: usize, steps: usize) -> Matrix {
    rng.matrix(q + lr, steps)
}

/// Runs the efficient runtime on the input columns [y; r(k)].
fn run_runtime(design: &h2::H2Design, inputs: &Matrix, q: usize) -> Matrix {
    let k = &design.output_feedback.as_ref().unwrap().controller;
    let mut rt = k.runtime();
    let m = k.c.nrows();
    let mut out = zeros(m, inputs.ncols());
    let mut u = vec![0.0; m];
    for t in 0..inputs.ncols() {
        let col: Vec<f64> = (0..inputs.nrows()).map(|i| inputs[(i, t)]).collect();
        rt.step(&col[..q], &col[q..], &mut u).unwrap();
        for (i, v) in u.iter().enumerate() {
            out[(i, t)] = *v;
        }
    }
    out
}

/// The inputs [y; r(k−N); …; r(k)] of K̄ (4.42) from the columns [y; r(k)].
fn stacked_inputs(inputs: &Matrix, q: usize, lr: usize, n: usize) -> Matrix {
    let steps = inputs.ncols();
    Matrix::from_fn(q + (n + 1) * lr, steps, |i, t| {
        if i < q {
            return inputs[(i, t)];
        }
        let (tap, c) = ((i - q) / lr, (i - q) % lr);
        let lag = n - tap;
        if t >= lag { inputs[(q + c, t - lag)] } else { 0.0 }
    })
}

struct OfCheck {
    norm: f64,
    runtime: f64,
    kbar: f64,
}

fn of_errors(pr: &PreviewProblem, rng: &mut SplitMix64) -> OfCheck {
    let design = h2::synthesise(pr, Information::Output).unwrap();
    let aug = augmented(pr);
    let of = brute_of(&aug);
    let (q, lr, n) = (pr.channels.y, pr.channels.r, pr.preview);
    let inputs = random_inputs(rng, q, lr, 3 * n + 40);
    let want = simulate(&of.k, &inputs);
    let got = run_runtime(&design, &inputs, q);
    let kbar = design.output_feedback.as_ref().unwrap().controller.state_space();
    let got_bar = simulate(&kbar, &stacked_inputs(&inputs, q, lr, n));
    OfCheck { norm: rel_f(design.norm, of.norm), runtime: rel(&got, &want), kbar: rel(&got_bar, &want) }
}

#[test]
fn output_feedback_matches_brute_force() {
    for (seed, n) in [(1, 0), (2, 1), (3, 4), (4, 9), (5, 0), (6, 2), (7, 15)] {
        let mut rng = SplitMix64::new(100 + seed);
        let shape = Shape::random(&mut rng, true);
        let pr = random_problem(&mut rng, shape, n);
        let e = of_errors(&pr, &mut rng);
        assert!(
            e.norm < 1e-8 && e.runtime < 1e-9 && e.kbar < 1e-9,
            "seed {seed}, N = {n}, {shape:?}: norm {:.2e}, runtime {:.2e}, K̄ {:.2e}",
            e.norm,
            e.runtime,
            e.kbar
        );
    }
}

#[test]
fn estimation_riccati_solution_is_block_diagonal() {
    let mut rng = SplitMix64::new(7);
    let mut shape = Shape::random(&mut rng, true);
    shape.nr = 2;
    let pr = random_problem(&mut rng, shape, 5);
    let aug = augmented(&pr);
    let of = brute_of(&aug);
    let design = h2::synthesise(&pr, Information::Output).unwrap();
    let yg = &design.output_feedback.unwrap().estimator.yg;
    let ng = yg.nrows();
    let mut want = zeros(of.y.nrows(), of.y.ncols());
    want.as_mut().submatrix_mut(0, 0, ng, ng).copy_from(yg.as_ref());
    assert!(rel(&want, &of.y) < 1e-8, "Lemma 4.8: Y = diag(Yg, 0), error {:.2e}", rel(&want, &of.y));
}

#[test]
fn feedforward_matches_brute_force_and_open_loop_w_cost() {
    for (seed, n) in [(1, 0), (2, 3), (3, 10)] {
        let mut rng = SplitMix64::new(200 + seed);
        let shape = Shape::random(&mut rng, false);
        let pr = random_problem(&mut rng, shape, n);
        let e = of_errors(&pr, &mut rng);
        assert!(
            e.norm < 1e-8 && e.runtime < 1e-9 && e.kbar < 1e-9,
            "seed {seed}, N = {n}, {shape:?}: norm {:.2e}, runtime {:.2e}, K̄ {:.2e}",
            e.norm,
            e.runtime,
            e.kbar
        );
        // §4.4: a feedforward controller does not alter Tw→z, so the w part of the cost
        // is the open-loop ‖Gzw‖²₂ = Tr{D11gw'D11gw + B1gw' Wo B1gw}.
        let design = h2::synthesise(&pr, Information::Output).unwrap();
        let p = pr.partitions();
        let q = preview_core::linalg::transpose(&p.c1g) * &p.c1g;
        let wo = preview_core::riccati::solve_stein(&p.ag, &q, "Wo").unwrap().x;
        let t = preview_core::linalg::transpose(&p.b1gw) * &wo * &p.b1gw
            + preview_core::linalg::transpose(&p.d11gw) * &p.d11gw;
        let open = (0..t.nrows()).map(|i| t[(i, i)]).sum::<f64>();
        assert!(
            (design.analysis.w_cost - open).abs() <= 1e-9 * open.max(1e-12),
            "w cost {} vs open loop {open}",
            design.analysis.w_cost
        );
    }
}

#[test]
fn feedforward_of_an_unstable_plant_names_the_assumption() {
    let mut rng = SplitMix64::new(5);
    let mut shape = Shape::random(&mut rng, false);
    shape.unstable = true;
    let pr = random_problem(&mut rng, shape, 3);
    let err = h2::synthesise(&pr, Information::Output).unwrap_err();
    assert!(err.to_string().contains("(A4)") && err.to_string().contains("stable"), "{err}");
}

#[test]
fn closed_loop_response_equals_brute_force() {
    // P in closed loop with the runtime and, separately, with the brute-force
    // controller, driven by the same η_r and w: the regulated outputs coincide. (D22 = 0
    // here to avoid the algebraic loop; the D22 loop shift is covered by the open-loop
    // comparisons above.)
    let mut rng = SplitMix64::new(300);
    let mut shape = Shape::random(&mut rng, true);
    shape.nr = 1;
    shape.d22 = false;
    let pr = random_problem(&mut rng, shape, 6);
    let aug = augmented(&pr);
    let brute = brute_of(&aug);
    let design = h2::synthesise(&pr, Information::Output).unwrap();
    let mut rt = design.output_feedback.as_ref().unwrap().controller.runtime();
    let (ch, steps) = (pr.channels, 80);
    let exo = rng.matrix(ch.r + ch.w, steps);
    let (mut x_brute, mut x_k) = (zeros(aug.a.nrows(), 1), zeros(brute.k.order(), 1));
    let mut x_eff = zeros(aug.a.nrows(), 1);
    let mut u = vec![0.0; ch.u];
    let mut worst: f64 = 0.0;
    for t in 0..steps {
        let e = sub(&exo, 0, t, ch.r + ch.w, 1);
        let y = &aug.c2 * &x_brute + &aug.d21 * &e;
        let u_brute = &brute.k.c * &x_k + &brute.k.d * &y;
        let z_brute = &aug.c1 * &x_brute + &aug.d11 * &e + &aug.d12 * &u_brute;
        x_k = &brute.k.a * &x_k + &brute.k.b * &y;
        x_brute = &aug.a * &x_brute + &aug.b1 * &e + &aug.b2 * &u_brute;

        let y = &aug.c2 * &x_eff + &aug.d21 * &e;
        let col: Vec<f64> = (0..y.nrows()).map(|i| y[(i, 0)]).collect();
        rt.step(&col[..ch.y], &col[ch.y..], &mut u).unwrap();
        let u_eff = Matrix::from_fn(ch.u, 1, |i, _| u[i]);
        let z_eff = &aug.c1 * &x_eff + &aug.d11 * &e + &aug.d12 * &u_eff;
        x_eff = &aug.a * &x_eff + &aug.b1 * &e + &aug.b2 * &u_eff;
        worst = worst.max((&z_eff - &z_brute).norm_l2() / z_brute.norm_l2().max(1.0));
    }
    assert!(worst < 1e-9, "closed-loop z differs by {worst:.2e}");
}
