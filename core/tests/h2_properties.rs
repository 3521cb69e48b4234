//! Property test: the efficient H2 synthesis against the brute-force generalised
//! regulator on the augmented plant over a few hundred random problems — stable and
//! unstable G, lr, lw, m, p, q from 1 to 3, N from 0 to 80, static and dynamic Wr, Wz, Ww,
//! full information, output feedback and feedforward. Checked: the optimal norm
//! (relative 1e-8), the full-information gain (relative 1e-8) and the output sequence of
//! the runnable controller against the full-order brute-force controller on the same
//! random inputs (relative 1e-9).

mod support;

use preview_core::h2;
use preview_core::linalg::{Matrix, hstack, zeros};
use preview_core::preview::{Information, PreviewProblem, Weights};
use preview_core::random::SplitMix64;
use support::h2::*;

const CASES: u64 = 240;

/// N: mostly short, sometimes up to 80 with a one-channel r (brute force stays small).
fn preview_length(rng: &mut SplitMix64, lr: usize) -> usize {
    match rng.int(0, 9) {
        0 => 0,
        1 if lr == 1 => rng.int(40, 80),
        2 => rng.int(15, 30),
        _ => rng.int(1, 12),
    }
}

/// Re-weights a random problem with dynamic Wz and Ww (absorbed by `preview`).
fn with_dynamic_weights(rng: &mut SplitMix64, pr: PreviewProblem) -> PreviewProblem {
    let ch = pr.channels;
    let wz = random_outer(rng, ch.z, 1);
    let ww = (ch.w > 0).then(|| random_outer(rng, ch.w, 1));
    let weights = Weights { wz: Some(wz), wr: Some(pr.wr.clone()), ww };
    PreviewProblem::weighted(pr.g, ch, &weights, pr.preview).unwrap()
}

fn runtime_outputs(k: &h2::PreviewController, inputs: &Matrix, q: usize) -> Matrix {
    let mut rt = k.runtime();
    let m = k.c.nrows();
    let mut out = zeros(m, inputs.ncols());
    let mut u = vec![0.0; m];
    let mut col = vec![0.0; inputs.nrows()];
    for t in 0..inputs.ncols() {
        for (i, c) in col.iter_mut().enumerate() {
            *c = inputs[(i, t)];
        }
        rt.step(&col[..q], &col[q..], &mut u).unwrap();
        for (i, v) in u.iter().enumerate() {
            out[(i, t)] = *v;
        }
    }
    out
}

/// The relative error of a norm, measured on its square against the larger of the
/// brute-force value and 1e-5 of the size of G's output matrices (a problem whose optimal
/// cost is zero, e.g. a square minimum-phase plant that tracks perfectly, has norms that
/// are rounding noise of order √ε).
fn norm_error(efficient: f64, brute: f64, pr: &PreviewProblem) -> f64 {
    let scale = pr.g.c.norm_l2().powi(2) + pr.g.d.norm_l2().powi(2);
    (efficient * efficient - brute * brute).abs() / (brute * brute).max(1e-5 * scale)
}

#[derive(Default)]
struct Worst {
    norm: f64,
    gain: f64,
    response: f64,
    cases: [usize; 3],
}

#[test]
fn efficient_equals_brute_force_on_random_problems() {
    let mut worst = Worst::default();
    for seed in 0..CASES {
        let mut rng = SplitMix64::new(10_000 + seed);
        let kind = rng.int(0, 2); // 0 full information, 1 output feedback, 2 feedforward
        let shape = Shape::random(&mut rng, kind == 1);
        let n = preview_length(&mut rng, shape.ch.r);
        let mut pr = random_problem(&mut rng, shape, n);
        if rng.int(0, 2) == 0 {
            pr = with_dynamic_weights(&mut rng, pr);
        }
        let info = if kind == 0 { Information::Full } else { Information::Output };
        let label = format!("seed {seed}, kind {kind}, N = {n}, {shape:?}");
        let design = h2::synthesise(&pr, info).unwrap_or_else(|e| panic!("{label}: efficient: {e}"));
        let aug = augmented(&pr);
        worst.cases[kind] += 1;
        if kind == 0 {
            let brute = brute_fi(&aug);
            let e = rel(&design.full_information.gain(), &hstack(&[&brute.f2, &brute.f0]));
            assert!(e < 1e-8, "{label}: gain error {e:.2e}");
            worst.gain = worst.gain.max(e);
            let e = norm_error(design.norm, brute.norm, &pr);
            assert!(e < 1e-8, "{label}: norm error {e:.2e}");
            worst.norm = worst.norm.max(e);
        } else {
            let brute = brute_of(&aug);
            let e = norm_error(design.norm, brute.norm, &pr);
            assert!(e < 1e-8, "{label}: norm error {e:.2e}");
            worst.norm = worst.norm.max(e);
            let (q, lr) = (pr.channels.y, pr.channels.r);
            let inputs = rng.matrix(q + lr, 2 * n + 30);
            let want = simulate(&brute.k, &inputs);
            let got = runtime_outputs(&design.output_feedback.as_ref().unwrap().controller, &inputs, q);
            let e = rel(&got, &want);
            assert!(e < 1e-9, "{label}: controller output error {e:.2e}");
            worst.response = worst.response.max(e);
        }
    }
    println!(
        "{CASES} cases (FI {}, OF {}, FF {}): worst relative errors: norm {:.1e}, FI gain {:.1e}, controller output {:.1e}",
        worst.cases[0], worst.cases[1], worst.cases[2], worst.norm, worst.gain, worst.response
    );
    assert!(worst.cases.iter().all(|&c| c > 40));
}
