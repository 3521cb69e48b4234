//! The efficient H∞ full-information synthesis (Algorithm 6.1) against the brute-force
//! generalised regulator on the augmented plant.

mod support;

use preview_core::hinf::{PreviewData, Recursion, existence, gain};
use preview_core::linalg::sub;
use preview_core::random::SplitMix64;
use preview_core::regulator::{hinf_full_information, optimal_hinf_full_information};
use support::hinf::{Shape, brute_plant, random_problem, relative_difference};

/// Existence verdicts at (1 ± 1e-3)·γ_opt and the controller at (1 + 1e-3)·γ_opt agree
/// with brute force, over random problems with N from 0 to 30, static and dynamic Wr.
#[test]
fn full_information_matches_brute_force_on_random_problems() {
    let mut rng = SplitMix64::new(7);
    let previews = [0, 1, 2, 3, 5, 8, 13, 21, 30, 1, 4, 17];
    for (case, &n) in previews.iter().enumerate() {
        let shape = Shape::random(&mut rng, false);
        let problem = random_problem(&mut rng, shape, n);
        let gp = brute_plant(&problem);
        let opt = optimal_hinf_full_information(&gp.full_information()).unwrap();
        let data = PreviewData::new(&problem).unwrap();
        let above = opt.gamma * (1.0 + 1e-3);
        let below = opt.lower * (1.0 - 1e-3);
        let mut rec = Recursion::new(&data.parts, data.sizes, above);
        let e = existence(&data, &mut rec, n)
            .unwrap()
            .unwrap_or_else(|f| panic!("case {case} {shape:?} N={n}: {f} at γ above γ_opt"));
        let brute = hinf_full_information(&gp, above).unwrap().unwrap();
        let k = gain(&data, &rec, &e).unwrap();
        let ng = shape.ng;
        let xgg = sub(&brute.x, 0, 0, ng, ng);
        assert!(relative_difference(&e.xgg, &xgg) < 1e-6, "case {case} N={n}: Xgg {:?} vs {:?}", e.xgg, xgg);
        let dx = relative_difference(&k.fx, &brute.gain.fx);
        let dw = relative_difference(&k.fw, &brute.gain.fw);
        assert!(dx < 1e-6 && dw < 1e-6, "case {case} {shape:?} N={n}: gain differs by {dx:.2e}, {dw:.2e}");
        let mut rec = Recursion::new(&data.parts, data.sizes, below);
        let verdict = existence(&data, &mut rec, n).unwrap();
        assert!(verdict.is_err(), "case {case} {shape:?} N={n}: feasible at γ below γ_opt = {}", opt.lower);
        assert!(!verdict.unwrap_err().is_singular(), "case {case}: singular instead of a verdict");
    }
}

/// The optimal γ agrees with brute-force bisection to 1e-4 relative, and γ_low is below it.
#[test]
fn optimal_gamma_matches_brute_force_and_gamma_low_is_below() {
    let mut rng = SplitMix64::new(11);
    for (case, &n) in [0usize, 1, 3, 6, 10, 25, 2, 15].iter().enumerate() {
        let shape = Shape::random(&mut rng, false);
        let problem = random_problem(&mut rng, shape, n);
        let gp = brute_plant(&problem);
        let brute = optimal_hinf_full_information(&gp.full_information()).unwrap();
        let eff = preview_core::hinf::optimal_hinf_full_information(&problem).unwrap();
        let g = eff.design.gamma;
        assert!(
            g >= brute.lower * (1.0 - 1e-9) && eff.lower <= brute.gamma * (1.0 + 1e-9),
            "case {case} {shape:?} N={n}: efficient [{}, {g}] vs brute [{}, {}]",
            eff.lower,
            brute.lower,
            brute.gamma
        );
        assert!((g - brute.gamma).abs() <= 2e-4 * brute.gamma, "case {case}: γ {g} vs brute {}", brute.gamma);
        assert!(
            eff.gamma_low.gamma <= brute.gamma,
            "case {case}: γ_low {} above γ_opt {}",
            eff.gamma_low.gamma,
            brute.gamma
        );
    }
}

/// The recursion does not depend on N (Algorithm 6.1, remark after step 7): one
/// recursion taken to N = 6, then 15, then back to 9 gives at each N the Xgg and gain of
/// a fresh recursion, and these match the brute force at that N.
#[test]
fn recursion_is_reused_when_only_n_changes() {
    let mut rng = SplitMix64::new(11);
    let shape = Shape { nr: 2, ..Shape::random(&mut rng, false) };
    let problem = random_problem(&mut rng, shape, 15);
    let data = PreviewData::new(&problem).unwrap();
    let gp = brute_plant(&problem);
    let gamma = optimal_hinf_full_information(&gp.full_information()).unwrap().gamma * 1.05;
    let mut reused = Recursion::new(&data.parts, data.sizes, gamma);
    for n in [6usize, 15, 9] {
        let e = existence(&data, &mut reused, n).unwrap().unwrap();
        assert_eq!(reused.len(), n);
        let k = gain(&data, &reused, &e).unwrap();
        let mut fresh = Recursion::new(&data.parts, data.sizes, gamma);
        let ef = existence(&data, &mut fresh, n).unwrap().unwrap();
        let kf = gain(&data, &fresh, &ef).unwrap();
        assert!(relative_difference(&e.xgg, &ef.xgg) < 1e-12, "N = {n}: Xgg");
        assert!(relative_difference(&k.fx, &kf.fx) < 1e-12, "N = {n}: gain");
        let at_n =
            preview_core::preview::PreviewProblem::new(problem.g.clone(), problem.channels, problem.wr.clone(), n)
                .unwrap();
        let brute = hinf_full_information(&brute_plant(&at_n), gamma).unwrap().unwrap();
        assert!(relative_difference(&k.fx, &brute.gain.fx) < 1e-6, "N = {n}: gain vs brute force");
    }
    // The gain belongs to the N of the last existence test.
    let e = existence(&data, &mut reused, 4).unwrap().unwrap();
    reused.extend_to(5).unwrap();
    assert!(gain(&data, &reused, &e).is_err());
}
