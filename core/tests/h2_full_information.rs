//! Efficient full-information H2 preview synthesis (Lemmas 4.1–4.2, Cor. 4.3) against
//! the brute-force DARE on the augmented plant, and against the chapter 5 recursion.

mod support;

use preview_core::h2::{self, ControlRiccati, FullInformation, OuterWeight, recursion};
use preview_core::linalg::{hstack, sub, transpose};
use preview_core::preview::Information;
use preview_core::random::SplitMix64;
use support::h2::*;

/// Relative errors of the efficient FI gain and norm against brute force.
fn fi_errors(seed: u64, n: usize) -> (f64, f64) {
    let mut rng = SplitMix64::new(seed);
    let shape = Shape::random(&mut rng, false);
    let pr = random_problem(&mut rng, shape, n);
    let design = h2::synthesise(&pr, Information::Full).unwrap();
    let brute = brute_fi(&augmented(&pr));
    let gain = design.full_information.gain();
    (rel(&gain, &hstack(&[&brute.f2, &brute.f0])), rel_f(design.norm, brute.norm))
}

#[test]
fn gains_and_norm_match_brute_force_for_short_and_zero_preview() {
    for (seed, n) in [(1, 0), (2, 1), (3, 2), (4, 5), (5, 0), (6, 3), (7, 12)] {
        let (eg, en) = fi_errors(seed, n);
        assert!(eg < 1e-8 && en < 1e-8, "seed {seed}, N = {n}: gain error {eg:.2e}, norm error {en:.2e}");
    }
}

#[test]
fn stein_sum_gives_the_blocks_of_the_augmented_dare_solution() {
    let mut rng = SplitMix64::new(11);
    let mut shape = Shape::random(&mut rng, false);
    shape.nr = 2;
    let n = 7;
    let pr = random_problem(&mut rng, shape, n);
    let parts = pr.partitions();
    let wr = OuterWeight::new(&pr).unwrap();
    let ctl = ControlRiccati::solve(&parts).unwrap();
    let fi = FullInformation::new(&ctl, &parts, &wr, n).unwrap();
    let x = brute_fi(&augmented(&pr)).x;
    let (ng, lr, nr) = (parts.ag.nrows(), pr.channels.r, 2);
    assert!(rel(&ctl.xgg, &sub(&x, 0, 0, ng, ng)) < 1e-9, "Xgg");
    // (4.21): block j of Xgp is A'cg^j S.
    let mut s_j = ctl.s.clone();
    for j in 0..n {
        let blk = sub(&x, 0, ng + j * lr, ng, lr);
        assert!(rel(&s_j, &blk) < 1e-8, "Xgp block {j}: {:.2e}", rel(&s_j, &blk));
        s_j = transpose(&ctl.acg) * &s_j;
    }
    assert!(rel(&fi.xgr, &sub(&x, 0, ng + n * lr, ng, nr)) < 1e-8, "Xgr (4.22)");
}

#[test]
fn chapter_5_recursion_and_receding_horizon_reproduce_x_n() {
    let mut rng = SplitMix64::new(21);
    let mut shape = Shape::random(&mut rng, false);
    shape.nr = 0;
    shape.ch.w = 0;
    let pr0 = random_problem(&mut rng, shape, 0);
    let parts = pr0.partitions();
    let ctl = ControlRiccati::solve(&parts).unwrap();
    let ident = preview_core::lti::StateSpace::gain(preview_core::linalg::eye(shape.ch.r), disc());
    let mut x = ctl.xgg.clone();
    for n in 0..6 {
        let pr = preview_core::preview::PreviewProblem { wr: ident.clone(), preview: n, ..pr0.clone() };
        let brute = brute_fi(&augmented(&pr));
        assert!(rel(&x, &brute.x) < 1e-8, "recursion (5.4) at N = {n}: {:.2e}", rel(&x, &brute.x));
        let lambda = recursion::receding_horizon(&parts, &ctl.xgg, n).unwrap();
        assert!(rel(&lambda, &brute.x) < 1e-8, "Λ(N) = X[N] (5.10) at N = {n}: {:.2e}", rel(&lambda, &brute.x));
        // (5.8): the receding-horizon control equals the preview controller.
        let (f2, f0) = recursion::receding_horizon_gains(&parts, &lambda, n).unwrap();
        let wr = OuterWeight::new(&pr).unwrap();
        let fi = FullInformation::new(&ctl, &parts, &wr, n).unwrap();
        assert!(rel(&f2, &hstack(&[&fi.f2g, &fi.f2p])) < 1e-8, "RHC gain on the state at N = {n}");
        assert!(rel(&f0, &fi.f0r) < 1e-8, "RHC gain on r(k) at N = {n}");
        x = recursion::next_solution(&parts, n, &x).unwrap();
    }
}
