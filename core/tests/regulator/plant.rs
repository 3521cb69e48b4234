//! The plant type, its validation, the assumption checks and the closed-loop formula.

use crate::common::{Dims, TS, random_plant};
use preview_core::error::{Assumption, Error};
use preview_core::linalg::{Lu, Matrix, column, eye, from_row_slice, max_abs, zeros};
use preview_core::lti::{StateSpace, TimeDomain};
use preview_core::random::SplitMix64;
use preview_core::regulator::{
    GeneralisedPlant, OUTPUT_FEEDBACK_ASSUMPTIONS, check_assumption, check_assumptions, closed_loop,
};

fn m(r: usize, c: usize, v: &[f64]) -> Matrix {
    from_row_slice(r, c, v)
}

/// The nine partitions of a plant, to build variants that break one assumption each.
#[derive(Clone)]
struct Blocks([Matrix; 9]);

impl Blocks {
    fn plant(&self) -> GeneralisedPlant {
        let [a, b1, b2, c1, c2, d11, d12, d21, d22] = self.0.clone();
        GeneralisedPlant::from_blocks(a, b1, b2, c1, c2, d11, d12, d21, d22, TS).unwrap()
    }

    fn with(&self, index: usize, value: Matrix) -> GeneralisedPlant {
        let mut b = self.clone();
        b.0[index] = value;
        b.plant()
    }
}

/// A 2-state plant with an unstable mode at 2 that meets (A1)–(A6):
/// A = diag(0.5, 2), B1 = I, B2 = [1; 1], C1 = [1, 1; 0, 0], C2 = [1, 1], D12 = [0; 1],
/// D21 = [0, 1].
fn base() -> Blocks {
    Blocks([
        m(2, 2, &[0.5, 0.0, 0.0, 2.0]),
        m(2, 2, &[1.0, 0.0, 0.0, 1.0]),
        m(2, 1, &[1.0, 1.0]),
        m(2, 2, &[1.0, 1.0, 0.0, 0.0]),
        m(1, 2, &[1.0, 1.0]),
        zeros(2, 2),
        m(2, 1, &[0.0, 1.0]),
        m(1, 2, &[0.0, 1.0]),
        zeros(1, 1),
    ])
}

/// A 1-state plant, A = 0.5, with u → z and w → y free of unit-circle zeros.
fn scalar_base() -> Blocks {
    Blocks([
        m(1, 1, &[0.5]),
        m(1, 2, &[1.0, 0.0]),
        m(1, 1, &[1.0]),
        m(2, 1, &[1.0, 0.0]),
        m(1, 1, &[1.0]),
        zeros(2, 2),
        m(2, 1, &[0.0, 1.0]),
        m(1, 2, &[0.0, 1.0]),
        zeros(1, 1),
    ])
}

fn failing(p: &GeneralisedPlant) -> Assumption {
    match check_assumptions(p, &OUTPUT_FEEDBACK_ASSUMPTIONS) {
        Err(Error::Assumption { assumption, .. }) => assumption,
        other => panic!("expected an assumption failure, got {other:?}"),
    }
}

#[test]
fn base_plants_meet_every_assumption() {
    check_assumptions(&base().plant(), &OUTPUT_FEEDBACK_ASSUMPTIONS).unwrap();
    check_assumptions(&scalar_base().plant(), &OUTPUT_FEEDBACK_ASSUMPTIONS).unwrap();
}

#[test]
fn a1_uncontrollable_unstable_mode() {
    // B2 = [1; 0]: the mode at 2 is not reachable from u.
    let p = base().with(2, m(2, 1, &[1.0, 0.0]));
    assert_eq!(failing(&p), Assumption::A1);
    let msg = check_assumption(&p, Assumption::A1).unwrap_err().to_string();
    assert!(msg.contains("(A1)") && msg.contains("2.000000"), "{msg}");
    // A stable uncontrollable mode is fine: move the unstable mode to 0.9.
    let mut stable = base();
    stable.0[0] = m(2, 2, &[0.5, 0.0, 0.0, 0.9]);
    check_assumption(&stable.with(2, m(2, 1, &[1.0, 0.0])), Assumption::A1).unwrap();
}

#[test]
fn a1_mode_on_the_unit_circle_counts_as_unstable() {
    // A marginally stable, uncontrollable integrator at 1.
    let mut blocks = base();
    blocks.0[0] = m(2, 2, &[0.5, 0.0, 0.0, 1.0]);
    assert_eq!(failing(&blocks.with(2, m(2, 1, &[1.0, 0.0]))), Assumption::A1);
}

#[test]
fn a2_control_not_weighted() {
    assert_eq!(failing(&base().with(6, zeros(2, 1))), Assumption::A2);
}

#[test]
fn a3_zero_on_the_unit_circle_from_u_to_z() {
    // z1 = −0.5x + u with x⁺ = 0.5x + u: G_zu = (Z − 1)/(Z − 0.5), a zero at 1; z2 = 0.
    let b = scalar_base();
    let mut blocks = b.clone();
    blocks.0[3] = m(2, 1, &[-0.5, 0.0]);
    blocks.0[6] = m(2, 1, &[1.0, 0.0]);
    let p = blocks.plant();
    assert_eq!(failing(&p), Assumption::A3);
    // Moving the zero to 0.9 (c = −0.4) passes.
    blocks.0[3] = m(2, 1, &[-0.4, 0.0]);
    check_assumption(&blocks.plant(), Assumption::A3).unwrap();
}

#[test]
fn a3_zero_at_minus_one_and_complex_pair() {
    // G_zu = (Z + 1)/(Z − 0.5): c = 1.5, a zero at −1.
    let mut blocks = scalar_base();
    blocks.0[3] = m(2, 1, &[1.5, 0.0]);
    blocks.0[6] = m(2, 1, &[1.0, 0.0]);
    assert_eq!(failing(&blocks.plant()), Assumption::A3);
    // A complex pair on the circle: two states, z = [k x + u; 0] (D12 = [1; 0]) and
    // A = Rot(π/3) + B2 k, so that A − B2 D12⁺ C1 = Rot(π/3), with eigenvalues e^{±jπ/3},
    // is unobservable from (I − D12 D12⁺) C1 = 0: the pencil loses rank at e^{±jπ/3}.
    let (c, s) = ((std::f64::consts::PI / 3.0).cos(), (std::f64::consts::PI / 3.0).sin());
    let b2 = m(2, 1, &[1.0, 1.0]);
    let k = m(1, 2, &[0.3, -0.1]);
    let a = m(2, 2, &[c, -s, s, c]) + &b2 * &k;
    let p = GeneralisedPlant::from_blocks(
        a,
        m(2, 2, &[1.0, 0.0, 0.0, 1.0]),
        b2,
        preview_core::linalg::vstack(&[&k, &zeros(1, 2)]),
        m(1, 2, &[1.0, 1.0]),
        zeros(2, 2),
        m(2, 1, &[1.0, 0.0]),
        m(1, 2, &[0.0, 1.0]),
        zeros(1, 1),
        TS,
    )
    .unwrap();
    assert_eq!(failing(&p), Assumption::A3);
}

#[test]
fn a4_unobservable_unstable_mode() {
    assert_eq!(failing(&base().with(4, m(1, 2, &[1.0, 0.0]))), Assumption::A4);
}

#[test]
fn a5_measurement_without_noise() {
    assert_eq!(failing(&base().with(7, zeros(1, 2))), Assumption::A5);
}

#[test]
fn a6_zero_on_the_unit_circle_from_w_to_y() {
    // y = −0.5x + w1 with x⁺ = 0.5x + w1: G_yw1 = (Z − 1)/(Z − 0.5); w2 does not reach y.
    let mut blocks = scalar_base();
    blocks.0[4] = m(1, 1, &[-0.5]);
    blocks.0[7] = m(1, 2, &[1.0, 0.0]);
    assert_eq!(failing(&blocks.plant()), Assumption::A6);
}

#[test]
fn constructor_rejects_bad_plants() {
    let sys = base().plant().system().clone();
    let err = GeneralisedPlant::new(sys.clone(), 2, 1, 3, 1).unwrap_err();
    assert!(matches!(err, Error::Dimension { .. }), "{err}");
    let err = GeneralisedPlant::new(sys.clone(), 1, 1, 2, 1).unwrap_err();
    assert!(err.to_string().contains("plant inputs"), "{err}");
    let continuous = StateSpace { domain: TimeDomain::Continuous, ..sys };
    let err = GeneralisedPlant::new(continuous, 2, 1, 2, 1).unwrap_err();
    assert!(err.to_string().contains("continuous"), "{err}");
    let b = base();
    let [a, b1, _, c1, c2, d11, d12, d21, d22] = b.0.clone();
    let err = GeneralisedPlant::from_blocks(a, b1, zeros(3, 1), c1, c2, d11, d12, d21, d22, TS).unwrap_err();
    assert!(err.to_string().contains("plant.B2"), "{err}");
}

#[test]
fn partitions_and_full_information_variant() {
    let p = base().plant();
    assert_eq!((p.order(), p.nw(), p.nu(), p.nz(), p.ny()), (2, 2, 1, 2, 1));
    assert_eq!(p.b2(), m(2, 1, &[1.0, 1.0]));
    assert_eq!(p.d21(), m(1, 2, &[0.0, 1.0]));
    let fi = p.full_information();
    assert_eq!(fi.ny(), 4);
    assert_eq!(fi.c2(), preview_core::linalg::vstack(&[&eye(2), &zeros(2, 2)]));
    assert_eq!(fi.d21(), preview_core::linalg::vstack(&[&zeros(2, 2), &eye(2)]));
    assert_eq!((fi.a(), fi.b1(), fi.c1(), fi.d12()), (p.a(), p.b1(), p.c1(), p.d12()));
}

/// The closed-loop state space reproduces a step-by-step simulation of plant and
/// controller in which the algebraic loop u = C_K ξ + D_K(C2x + D21w + D22u) is solved
/// at every step.
#[test]
fn closed_loop_matches_loop_simulation() {
    let mut rng = SplitMix64::new(7);
    let p = random_plant(&mut rng, Dims { n: 3, nw: 3, nu: 2, nz: 4, ny: 2 }, 0.8, true);
    let k = StateSpace::new(
        faer::Scale(0.3) * rng.matrix(2, 2),
        rng.matrix(2, 2),
        rng.matrix(2, 2),
        faer::Scale(0.3) * rng.matrix(2, 2),
        TS,
    )
    .unwrap();
    let cl = closed_loop(&p, &k).unwrap();
    let loop_lu = Lu::new(&(eye(2) - &k.d * p.d22()), "loop").unwrap();
    let (mut x, mut xi, mut xc) = (zeros(3, 1), zeros(2, 1), zeros(5, 1));
    for _ in 0..20 {
        let w = column(&[rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)]);
        let u = loop_lu.solve(&(&k.c * &xi + &k.d * (p.c2() * &x + p.d21() * &w)));
        let y = p.c2() * &x + p.d21() * &w + p.d22() * &u;
        let z = p.c1() * &x + p.d11() * &w + p.d12() * &u;
        let zc = &cl.c * &xc + &cl.d * &w;
        assert!(max_abs(&(&z - &zc)) < 1e-12 * (1.0 + max_abs(&z)), "z differs");
        x = p.a() * &x + p.b1() * &w + p.b2() * &u;
        xi = &k.a * &xi + &k.b * &y;
        xc = &cl.a * &xc + &cl.b * &w;
        let stacked = preview_core::linalg::vstack(&[&x, &xi]);
        assert!(max_abs(&(&stacked - &xc)) < 1e-12 * (1.0 + max_abs(&stacked)));
    }
}

#[test]
fn closed_loop_rejects_a_mismatched_controller() {
    let p = base().plant();
    let k = StateSpace::gain(zeros(2, 1), TS);
    let err = closed_loop(&p, &k).unwrap_err();
    assert!(err.to_string().contains("controller"), "{err}");
}
