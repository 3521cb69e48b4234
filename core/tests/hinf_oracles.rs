//! The optimal H∞ level γ_opt of the brute-force regulator and of the efficient preview
//! synthesis against closed forms that share no code with either: the Nevanlinna–Pick
//! value of a SISO model-matching problem with two non-minimum-phase zeros (output
//! feedback with D11 ≠ 0 and D22 ≠ 0, where the coupling condition ρ(XY) < γ² decides)
//! and Parrott's value for static plants (D11 ≠ 0, preview N ≥ 0, shapes up to 3).
//!
//! Each γ is certified from both sides: from above by the closed loop the returned
//! controller achieves (its H∞ norm from the LTI toolkit's level-set iteration, a separate
//! code path from the Riccati solvers), from below by the closed form, which no
//! controller can beat.

mod support;

use preview_core::hinf::GAMMA_RELATIVE_TOLERANCE as EFFICIENT_TOLERANCE;
use preview_core::linalg::{Matrix, block, eye, hstack, singular_values, vstack, zeros};
use preview_core::lti::StateSpace;
use preview_core::preview::{Channels, PreviewProblem};
use preview_core::random::SplitMix64;
use preview_core::regulator::{
    GAMMA_RELATIVE_TOLERANCE as BRUTE_TOLERANCE, GeneralisedPlant, closed_loop, closed_loop_full_information,
    optimal_hinf_full_information, optimal_hinf_output_feedback,
};
use support::hinf::{TS, brute_plant};
use support::reference::with_shift_register;

/// Relative slack of a verdict near γ_opt. The existence tests decide from eigenvalues of
/// Riccati solutions computed to ~1e-12 relative on these well-conditioned problems; their
/// sensitivity to γ is O(1/γ), so a verdict is trustworthy more than ~1e-10 away from the
/// boundary. 1e-8 leaves two orders of margin; a 1 % bias in any test is 10⁶ times larger.
const VERDICT_SLACK: f64 = 1e-8;

/// Relative tolerance asked of the H∞ norm of a closed loop (the level-set iteration
/// returns a value within half of it of the true norm).
const NORM_RTOL: f64 = 1e-10;

/// A first-order SISO section g·(z − zero)/(z − pole), realised as
/// (A, B, C, D) = (pole, 1, g·(pole − zero), g).
#[derive(Debug, Clone, Copy)]
struct Section {
    pole: f64,
    zero: f64,
    gain: f64,
}

impl Section {
    fn c(&self) -> f64 {
        self.gain * (self.pole - self.zero)
    }
    /// The value at a real point z (not the pole).
    fn at(&self, z: f64) -> f64 {
        self.gain * (z - self.zero) / (z - self.pole)
    }
}

/// The model-matching problem z = T1·w + T2·u, y = T3·w + d22·u with stable first-order
/// sections; T2 and T3 are biproper with one real zero each outside the unit circle.
#[derive(Debug, Clone, Copy)]
struct PickProblem {
    t1: Section,
    t2: Section,
    t3: Section,
    d22: f64,
}

impl PickProblem {
    /// The exact γ_opt of output feedback. The plant is stable, so (Youla) the closed
    /// loops are T1 + T2·Q·T3 for all stable Q, i.e. every stable T with
    /// T(z1) = T1(z1) and T(z2) = T1(z2) at the zeros z1 of T2 and z2 of T3. With
    /// ζ = 1/z, f(ζ) = T(1/ζ) is analytic in the unit disc and interpolates w_i = T1(z_i)
    /// at ζ_i = 1/z_i; by Pick's theorem the least ‖f‖∞ is the smallest γ with
    /// [(γ² − w_i w_j)/(1 − ζ_i ζ_j)] ≥ 0, the larger root g = γ² of
    /// a11·a22·(g − w1²)(g − w2²) − a12²(g − w1w2)² = 0, a_ij = 1/(1 − ζ_i ζ_j).
    fn pick_gamma(&self) -> f64 {
        let (z1, z2) = (self.t2.zero, self.t3.zero);
        let (w1, w2) = (self.t1.at(z1), self.t1.at(z2));
        let a = |zi: f64, zj: f64| 1.0 / (1.0 - 1.0 / (zi * zj));
        let (a11, a22, a12) = (a(z1, z1), a(z2, z2), a(z1, z2));
        let p = a11 * a22;
        let q = a12 * a12;
        let alpha = p - q;
        let beta = -p * (w1 * w1 + w2 * w2) + 2.0 * q * w1 * w2;
        let c = (p - q) * w1 * w1 * w2 * w2;
        let g = (-beta + (beta * beta - 4.0 * alpha * c).sqrt()) / (2.0 * alpha);
        g.sqrt()
    }

    /// γ_opt of full information: the single constraint T(z1) = T1(z1).
    fn full_information_gamma(&self) -> f64 {
        self.t1.at(self.t2.zero).abs()
    }

    /// The generalised plant, inputs [w, u], outputs [z, y], state [x1; x2; x3].
    fn plant(&self) -> GeneralisedPlant {
        let (t1, t2, t3) = (self.t1, self.t2, self.t3);
        let m = |r: usize, c: usize, v: &[f64]| Matrix::from_fn(r, c, |i, j| v[i * c + j]);
        GeneralisedPlant::from_blocks(
            m(3, 3, &[t1.pole, 0.0, 0.0, 0.0, t2.pole, 0.0, 0.0, 0.0, t3.pole]),
            m(3, 1, &[1.0, 0.0, 1.0]),
            m(3, 1, &[0.0, 1.0, 0.0]),
            m(1, 3, &[t1.c(), t2.c(), 0.0]),
            m(1, 3, &[0.0, 0.0, t3.c()]),
            m(1, 1, &[t1.gain]),
            m(1, 1, &[t2.gain]),
            m(1, 1, &[t3.gain]),
            m(1, 1, &[self.d22]),
            TS,
        )
        .unwrap()
    }

    /// The same plant as a preview problem with a previewed r that enters exactly as u
    /// does (B1gr = B2g, D11gr = D12, D21gr = D22g): u = −r(k) cancels it, so γ_opt is
    /// the Pick value for every N, while the controller must use the preview states.
    fn preview_problem(&self, n: usize) -> PreviewProblem {
        let p = self.plant();
        let b = hstack(&[&p.b2(), &p.b1(), &p.b2()]);
        let d = block(&[&[&p.d12(), &p.d11(), &p.d12()], &[&p.d22(), &p.d21(), &p.d22()]]);
        let g = StateSpace::new(p.a(), b, vstack(&[&p.c1(), &p.c2()]), d, TS).unwrap();
        let channels = Channels { r: 1, w: 1, u: 1, z: 1, y: 1 };
        PreviewProblem::new(g, channels, StateSpace::gain(eye(1), TS), n).unwrap()
    }
}

impl PickProblem {
    /// The plant as a preview problem whose previewed r reaches neither z nor y: γ_opt is
    /// the Pick value for every N.
    fn idle_preview_problem(&self, n: usize) -> PreviewProblem {
        let p = self.plant();
        let b = hstack(&[&zeros(3, 1), &p.b1(), &p.b2()]);
        let d = block(&[&[&zeros(1, 1), &p.d11(), &p.d12()], &[&zeros(1, 1), &p.d21(), &p.d22()]]);
        let g = StateSpace::new(p.a(), b, vstack(&[&p.c1(), &p.c2()]), d, TS).unwrap();
        let channels = Channels { r: 1, w: 1, u: 1, z: 1, y: 1 };
        PreviewProblem::new(g, channels, StateSpace::gain(eye(1), TS), n).unwrap()
    }
}

/// Problems where the two interpolation constraints interact: the Pick value exceeds both
/// one-point values |T1(z1)| and |T1(z2)| by at least 0.5 % (checked), so the coupling
/// condition decides.
fn pick_problems() -> Vec<PickProblem> {
    let s = |pole, zero, gain| Section { pole, zero, gain };
    vec![
        PickProblem { t1: s(0.5, -0.3, 1.0), t2: s(0.2, 1.5, 1.0), t3: s(-0.4, -2.0, 0.8), d22: 0.0 },
        PickProblem { t1: s(0.5, -0.3, 1.0), t2: s(0.2, 1.5, 1.0), t3: s(-0.4, -2.0, 0.8), d22: 0.4 },
        PickProblem { t1: s(-0.7, 0.9, 2.0), t2: s(0.6, 1.2, -0.5), t3: s(0.1, 3.0, 1.5), d22: -0.3 },
        PickProblem { t1: s(0.8, 0.0, 0.3), t2: s(-0.5, -1.1, 2.0), t3: s(0.3, 1.3, 1.0), d22: 0.0 },
    ]
}

/// ‖sys‖∞, failing the test if the closed loop is unstable.
fn hinf_norm(sys: &StateSpace, what: &str) -> f64 {
    sys.hinf_norm(NORM_RTOL).unwrap_or_else(|e| panic!("{what}: {e}")).value
}

/// Asserts that the level a search returns is certified and tight: never below γ_opt =
/// `exact` (up to the verdict slack), and not above it by more than twice the search's
/// relative tolerance. The search's lower end may itself sit up to that tolerance above
/// γ_opt: near γ_opt the DARE solution grows like 1/(γ − γ_opt) and a verdict within the
/// tolerance can come out infeasible although the level is not (a conservative verdict;
/// the returned level is still certified by its controller).
fn assert_brackets(what: &str, lower: f64, gamma: f64, exact: f64, tolerance: f64) {
    assert!(gamma >= exact * (1.0 - VERDICT_SLACK), "{what}: γ = {gamma:.12} below γ_opt = {exact:.12}");
    assert!(
        gamma <= exact * (1.0 + 2.0 * tolerance),
        "{what}: γ = {gamma:.12} above γ_opt = {exact:.12} by more than 2 × {tolerance}"
    );
    assert!(lower <= gamma, "{what}: bracket [{lower}, {gamma}] is empty");
}

/// Asserts that an achieved closed-loop norm is below the level the controller was
/// designed for, and not below γ_opt (which would contradict the closed form).
fn assert_achieves(what: &str, achieved: f64, gamma: f64, exact: f64) {
    assert!(achieved < gamma * (1.0 + NORM_RTOL), "{what}: ‖T‖∞ = {achieved:.12} not below γ = {gamma:.12}");
    assert!(achieved >= exact * (1.0 - NORM_RTOL), "{what}: ‖T‖∞ = {achieved:.12} beats γ_opt = {exact:.12}");
}

#[test]
fn pick_problems_have_interacting_constraints() {
    for (case, p) in pick_problems().iter().enumerate() {
        let one_point = p.t1.at(p.t2.zero).abs().max(p.t1.at(p.t3.zero).abs());
        assert!(p.pick_gamma() > 1.005 * one_point, "case {case}: Pick {} vs one-point {one_point}", p.pick_gamma());
    }
}

fn check_brute_force_output_feedback(case: usize, p: &PickProblem) {
    let exact = p.pick_gamma();
    let gp = p.plant();
    let opt = optimal_hinf_output_feedback(&gp).unwrap();
    let what = format!("case {case}");
    assert_brackets(&what, opt.lower, opt.gamma, exact, BRUTE_TOLERANCE);
    let achieved = hinf_norm(&closed_loop(&gp, &opt.design.controller).unwrap(), &what);
    assert_achieves(&what, achieved, opt.gamma, exact);
}

/// Every problem. Their X is singular (T3's state is unobservable from z), and the DARE's
/// state balancing scales that state by up to 2²⁶, so that the balanced pencil's U₁ can
/// come out singular at feasible levels: the solver then retries on the unbalanced data
/// (scipy's DARE passes the same existence test at 1.01·γ_opt and fails it at
/// 0.99·γ_opt on every one of them: scripts/reference/pick_existence.py).
#[test]
fn brute_force_output_feedback_reaches_the_pick_value_on_every_problem() {
    for (case, p) in pick_problems().iter().enumerate() {
        check_brute_force_output_feedback(case, p);
    }
}

/// Every problem's full-information level (case 1 has the same full-information data as
/// case 0 but a different search path, which met the failure described above).
#[test]
fn brute_force_full_information_reaches_the_one_point_value() {
    for (case, p) in pick_problems().iter().enumerate() {
        let exact = p.full_information_gamma();
        let gp = p.plant();
        let opt = optimal_hinf_full_information(&gp).unwrap();
        let what = format!("case {case}");
        assert_brackets(&what, opt.lower, opt.gamma, exact, BRUTE_TOLERANCE);
        let achieved = hinf_norm(&closed_loop_full_information(&gp, &opt.design.gain).unwrap(), &what);
        assert_achieves(&what, achieved, opt.gamma, exact);
    }
}

fn check_efficient_output_feedback(what: &str, problem: &PreviewProblem, exact: f64) {
    let n = problem.preview;
    let opt = preview_core::hinf::optimal_hinf_output_feedback(problem).unwrap();
    assert_brackets(what, opt.lower, opt.design.gamma, exact, EFFICIENT_TOLERANCE);
    let k = with_shift_register(&opt.design.controller, 1, 1, n);
    let achieved = hinf_norm(&closed_loop(&brute_plant(problem), &k).unwrap(), what);
    assert_achieves(what, achieved, opt.design.gamma, exact);
}

/// Every problem, N = 0 and 3, r idle or cancelled by u (the efficient search's reduced
/// DAREs met the balancing failure described above: levels 3 % to 80 % above γ_opt).
#[test]
fn efficient_output_feedback_reaches_the_pick_value_on_every_problem() {
    for (case, p) in pick_problems().iter().enumerate() {
        for n in [0, 3] {
            for (embedding, problem) in [("idle r", p.idle_preview_problem(n)), ("cancelled r", p.preview_problem(n))] {
                check_efficient_output_feedback(
                    &format!("case {case}, N = {n}, {embedding}"),
                    &problem,
                    p.pick_gamma(),
                );
            }
        }
    }
}

/// Every problem's full-information level through the efficient search, N = 0 and 3.
#[test]
fn efficient_full_information_reaches_the_one_point_value() {
    for (case, p) in pick_problems().iter().enumerate() {
        let exact = p.full_information_gamma();
        for n in [0, 3] {
            let problem = p.preview_problem(n);
            let opt = preview_core::hinf::optimal_hinf_full_information(&problem).unwrap();
            let what = format!("case {case}, N = {n}");
            assert_brackets(&what, opt.lower, opt.design.gamma, exact, EFFICIENT_TOLERANCE);
            let cl = closed_loop_full_information(&brute_plant(&problem), &opt.design.gain).unwrap();
            assert_achieves(&what, hinf_norm(&cl, &what), opt.design.gamma, exact);
        }
    }
}

/// A static preview problem: G = D (one stable, unobservable state),
/// with random D11 = [D11r, D11w] ≠ 0, D12 (p×m, full column rank), D21w (q×lw, full row
/// rank), D21r and D22 ≠ 0.
struct StaticProblem {
    problem: PreviewProblem,
    d11: Matrix,
    d12: Matrix,
    d11w: Matrix,
    d21w: Matrix,
}

fn uniform(rng: &mut SplitMix64) -> f64 {
    2.0 * rng.unit() - 1.0
}

fn random_matrix(rng: &mut SplitMix64, r: usize, c: usize) -> Matrix {
    Matrix::from_fn(r, c, |_, _| uniform(rng))
}

/// A random static problem with lr, lw, m, p, q in 1..=3 (p ≥ m, q ≤ lw, not both D12
/// and D21w square so that γ_opt > 0), preview `n`.
fn random_static(rng: &mut SplitMix64, n: usize) -> StaticProblem {
    let pick = |rng: &mut SplitMix64, lo: usize, hi: usize| lo + (rng.next_u64() % (hi - lo + 1) as u64) as usize;
    loop {
        let (lr, lw, m) = (pick(rng, 1, 3), pick(rng, 1, 3), pick(rng, 1, 3));
        let (p, q) = (pick(rng, m, 3), pick(rng, 1, lw));
        if p == m && q == lw {
            continue;
        }
        let d11 = random_matrix(rng, p, lr + lw);
        let d12 = &random_matrix(rng, p, m) + &block(&[&[&eye(m)], &[&zeros(p - m, m)]]);
        let d21w = &random_matrix(rng, q, lw) + &hstack(&[&eye(q), &zeros(q, lw - q)]);
        let d21r = random_matrix(rng, q, lr);
        let d22 = random_matrix(rng, q, m);
        let d = block(&[&[&d11, &d12], &[&hstack(&[&d21r, &d21w]), &d22]]);
        // One stable state, driven but seen by neither z nor y: G is the static D.
        let b = random_matrix(rng, 1, lr + lw + m);
        let g = StateSpace::new(Matrix::from_fn(1, 1, |_, _| 0.3), b, zeros(p + q, 1), d, TS).unwrap();
        let channels = Channels { r: lr, w: lw, u: m, z: p, y: q };
        let problem = PreviewProblem::new(g, channels, StateSpace::gain(eye(lr), TS), n).unwrap();
        let d11w = Matrix::from_fn(p, lw, |i, j| d11[(i, lr + j)]);
        return StaticProblem { problem, d11, d12, d11w, d21w };
    }
}

/// σ̄ of `m − range-projection of m`: min over K of σ̄(m + a·K), computed by an SVD of `a`
/// (its left singular vectors beyond the rank span the orthogonal complement of its
/// range). Written here with faer's SVD so that it shares nothing with the regulator's
/// normal-equation projector.
fn residual_left(a: &Matrix, m: &Matrix) -> f64 {
    let svd = a.svd().unwrap();
    let u = svd.U();
    let rank = a.ncols().min(a.nrows());
    let complement = Matrix::from_fn(a.nrows(), a.nrows() - rank, |i, j| u[(i, rank + j)]);
    largest(&(complement.transpose() * m))
}

fn largest(m: &Matrix) -> f64 {
    singular_values(m).unwrap().first().copied().unwrap_or(0.0)
}

impl StaticProblem {
    fn has_square_block(&self) -> bool {
        self.d12.nrows() == self.d12.ncols() || self.d21w.nrows() == self.d21w.ncols()
    }

    /// Parrott's theorem on the closed loop's frequency response: at every θ it is
    /// G11 + G12·Q·G21 with G11 = [D11r·e^{−jNθ}, D11w], G12 = D12 and G21 = [I, 0;
    /// D21r·e^{−jNθ}, D21w] (the controller measures r(k) and y), whose best value is
    /// max(σ̄((I − P12)G11), σ̄(G11(I − P21))); the unitary factor e^{−jNθ} leaves both
    /// unchanged, and G21's row space is that of diag(I, D21w), so
    /// γ_opt = max(σ̄((I − P12)[D11r, D11w]), σ̄(D11w(I − P_{D21w}))), attained by a
    /// static gain. Full information drops the second term.
    fn parrott(&self, output_feedback: bool) -> f64 {
        let left = residual_left(&self.d12, &self.d11);
        if !output_feedback {
            return left;
        }
        let right = residual_left(&self.d21w.transpose().to_owned(), &self.d11w.transpose().to_owned());
        left.max(right)
    }
}

/// The number of random cases: `PROPTEST_CASES` (the variable that also sets the
/// proptest properties' count, docs/testing.md), 256 by default.
fn random_cases() -> usize {
    std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(256)
}

/// Efficient routes on every shape, the brute force where neither D12 nor D21w is square
/// (those with a square one are the next test's).
#[test]
fn static_problems_reach_parrotts_value() {
    let mut rng = SplitMix64::new(0x5eed_2008);
    let (mut full_information, mut brute_force) = (0, 0);
    for case in 0..random_cases() {
        let n = [0, 1, 3][case % 3];
        let s = random_static(&mut rng, n);
        let gp = brute_plant(&s.problem);
        let (q, lr) = (s.problem.channels.y, s.problem.channels.r);
        let what = format!("case {case}, N = {n}, {:?}", s.problem.channels);

        let exact = s.parrott(true);
        if !s.has_square_block() {
            let brute = optimal_hinf_output_feedback(&gp).unwrap();
            assert_brackets(&format!("{what}, brute OF"), brute.lower, brute.gamma, exact, BRUTE_TOLERANCE);
            let achieved = hinf_norm(&closed_loop(&gp, &brute.design.controller).unwrap(), &what);
            assert_achieves(&format!("{what}, brute OF"), achieved, brute.gamma, exact);
            brute_force += 1;
        }

        let eff = preview_core::hinf::optimal_hinf_output_feedback(&s.problem).unwrap();
        assert_brackets(&format!("{what}, efficient OF"), eff.lower, eff.design.gamma, exact, EFFICIENT_TOLERANCE);
        let k = with_shift_register(&eff.design.controller, q, lr, n);
        let achieved = hinf_norm(&closed_loop(&gp, &k).unwrap(), &what);
        assert_achieves(&format!("{what}, efficient OF"), achieved, eff.design.gamma, exact);

        // With a square D12 the full-information optimum is γ = 0, which no search reaches.
        let exact = s.parrott(false);
        if s.d12.nrows() == s.d12.ncols() {
            continue;
        }
        if !s.has_square_block() {
            let brute = optimal_hinf_full_information(&gp).unwrap();
            assert_brackets(&format!("{what}, brute FI"), brute.lower, brute.gamma, exact, BRUTE_TOLERANCE);
        }
        let eff = preview_core::hinf::optimal_hinf_full_information(&s.problem).unwrap();
        assert_brackets(&format!("{what}, efficient FI"), eff.lower, eff.design.gamma, exact, EFFICIENT_TOLERANCE);
        let cl = closed_loop_full_information(&gp, &eff.design.gain).unwrap();
        assert_achieves(&format!("{what}, efficient FI"), hinf_norm(&cl, &what), eff.design.gamma, exact);
        full_information += 1;
    }
    // The seed gives both square and tall D12; make sure full information was exercised.
    // The shapes are random: make sure each route was exercised on a fair share of them.
    let share = random_cases() / 8;
    assert!(
        full_information >= share && brute_force >= share,
        "{full_information} FI, {brute_force} brute-force cases"
    );
}

/// The brute force on the static problems with a square D12 or D21w, where its DARE can
/// report "not disconjugate": a solver failure is not a verdict on the level, so the
/// search still ends at Parrott's value.
#[test]
fn brute_force_static_problems_with_square_blocks() {
    let mut rng = SplitMix64::new(0x5eed_2008);
    let mut checked = 0;
    for case in 0..12 {
        let n = [0, 1, 3][case % 3];
        let s = random_static(&mut rng, n);
        if s.has_square_block() {
            let brute = optimal_hinf_output_feedback(&brute_plant(&s.problem)).unwrap();
            assert_brackets(&format!("case {case}"), brute.lower, brute.gamma, s.parrott(true), BRUTE_TOLERANCE);
            checked += 1;
        }
    }
    // 6 of the 12 have one with this seed.
    assert!(checked >= 3, "only {checked} of the 12 problems have a square block: the seed tests too little");
}
