//! Shared test support for the efficient H2 tests: random preview problems, and the
//! brute-force H2 generalised regulator (thesis §4.2.1, §4.3.1; the `regulator` module)
//! on the augmented plant P of docs/formulation.md (the `preview` module): the oracle the
//! efficient results are checked against.

use preview_core::linalg::{Lu, Matrix, spectral_radius, sub, zeros};
use preview_core::lti::{StateSpace, TimeDomain};
use preview_core::preview::{AugmentedPlant, Channels, PreviewProblem};
use preview_core::random::SplitMix64;
use preview_core::regulator::{GeneralisedPlant, h2_full_information, h2_output_feedback};

use super::reference::{h2_norm, with_shift_register};

/// A random n×n matrix scaled to spectral radius `rho`.
pub fn with_radius(rng: &mut SplitMix64, n: usize, rho: f64) -> Matrix {
    loop {
        let a = rng.matrix(n, n);
        let r = spectral_radius(&a).unwrap();
        if r > 1e-3 {
            return faer::Scale(rho / r) * &a;
        }
    }
}

pub fn disc() -> TimeDomain {
    TimeDomain::Discrete { ts: 0.01 }
}

/// Options for a random problem.
#[derive(Debug, Clone, Copy)]
pub struct Shape {
    pub ng: usize,
    pub nr: usize,
    pub ch: Channels,
    pub unstable: bool,
    pub d22: bool,
}

impl Shape {
    pub fn random(rng: &mut SplitMix64, measured: bool) -> Self {
        // z has more channels than u: with D12 square (Q − L'R⁻¹L = 0) the riccati
        // module's solver fails on the brute-force DARE (4.4) of the augmented plant
        // ("pencil not disconjugate"), although the efficient ng-sized one solves.
        let u = rng.int(1, 2);
        let z = rng.int(u + 1, 3);
        // Likewise w has more channels than y (D21gw not square), for the DARE (4.32).
        let y = if measured { rng.int(1, 2) } else { 0 };
        let w = if measured { rng.int(y + 1, 3) } else { rng.int(0, 2) };
        let ch = Channels { r: rng.int(1, 3), w, u, z, y };
        Shape {
            ng: rng.int(1, 4),
            nr: if rng.int(0, 1) == 1 { rng.int(1, 2) } else { 0 },
            ch,
            unstable: measured && rng.int(0, 1) == 1,
            d22: measured && rng.int(0, 2) == 0,
        }
    }
}

/// A random discrete preview problem of the given shape.
pub fn random_problem(rng: &mut SplitMix64, s: Shape, n: usize) -> PreviewProblem {
    let Channels { r, w, u, z, y } = s.ch;
    let rho =
        if s.unstable { 1.1 + 0.3 * rng.uniform(-1.0, 1.0).abs() } else { 0.2 + 0.7 * rng.uniform(-1.0, 1.0).abs() };
    let a = with_radius(rng, s.ng, rho);
    let b = rng.matrix(s.ng, r + w + u);
    let c = rng.matrix(z + y, s.ng);
    let mut d = rng.matrix(z + y, r + w + u);
    // D12 full column rank and D21gw full row rank, comfortably.
    for i in 0..u {
        d[(i, r + w + i)] += 2.0;
    }
    for i in 0..y {
        d[(z + i, r + i)] += 2.0;
    }
    if !s.d22 {
        for i in 0..y {
            for j in 0..u {
                d[(z + i, r + w + j)] = 0.0;
            }
        }
    }
    let g = StateSpace::new(a, b, c, d, disc()).unwrap();
    PreviewProblem { g, channels: s.ch, wr: random_outer(rng, r, s.nr), preview: n, eta_unit: 1.0 }
}

/// A random outer (stable, minimum-phase, invertible D) lr × lr weight of order nr.
pub fn random_outer(rng: &mut SplitMix64, lr: usize, nr: usize) -> StateSpace {
    loop {
        let mut dr = faer::Scale(0.3) * &rng.matrix(lr, lr);
        for i in 0..lr {
            dr[(i, i)] += 1.0;
        }
        if nr == 0 {
            return StateSpace::gain(dr, disc());
        }
        let rho = 0.3 + 0.6 * rng.uniform(-1.0, 1.0).abs();
        let ar = with_radius(rng, nr, rho);
        let br = rng.matrix(nr, lr);
        let cr = faer::Scale(0.5) * &rng.matrix(lr, nr);
        let zeros_m = &ar - &br * Lu::new(&dr, "Dr").unwrap().solve(&cr);
        if spectral_radius(&zeros_m).unwrap() < 0.95 {
            return StateSpace::new(ar, br, cr, dr, disc()).unwrap();
        }
    }
}

/// The augmented generalised plant P of docs/formulation.md, assembled by the `preview` module.
pub fn augmented(pr: &PreviewProblem) -> AugmentedPlant {
    pr.augmented().unwrap()
}

fn regulator_plant(p: &AugmentedPlant) -> GeneralisedPlant {
    GeneralisedPlant::from_blocks(
        p.a.clone(),
        p.b1.clone(),
        p.b2.clone(),
        p.c1.clone(),
        p.c2.clone(),
        p.d11.clone(),
        p.d12.clone(),
        p.d21.clone(),
        p.d22.clone(),
        p.domain,
    )
    .unwrap()
}

/// Brute-force full information on P (the `regulator` module): X of (4.4), F2, F0 and
/// the optimal norm.
pub struct BruteFi {
    pub x: Matrix,
    pub f2: Matrix,
    pub f0: Matrix,
    pub norm: f64,
}

pub fn brute_fi(p: &AugmentedPlant) -> BruteFi {
    let fi = h2_full_information(&regulator_plant(p)).unwrap();
    BruteFi { x: fi.x, f2: fi.gain.fx, f0: fi.gain.fw, norm: fi.norm }
}

/// Brute-force output feedback on P (the `regulator` module): the full-order
/// controller (4.33)–(4.37) with inputs [y; r(k)], Y of (4.32) and the optimal norm.
pub struct BruteOf {
    pub y: Matrix,
    pub k: StateSpace,
    pub norm: f64,
}

pub fn brute_of(p: &AugmentedPlant) -> BruteOf {
    let of = h2_output_feedback(&regulator_plant(p)).unwrap();
    BruteOf { y: of.y, k: of.controller, norm: of.norm }
}

/// Simulates x⁺ = Ax + Bu, y = Cx + Du from zero on the input columns `u` (one column
/// per sample), returning the output columns.
pub fn simulate(sys: &StateSpace, u: &Matrix) -> Matrix {
    let mut x = zeros(sys.order(), 1);
    let mut out = zeros(sys.outputs(), u.ncols());
    for k in 0..u.ncols() {
        let uk = sub(u, 0, k, u.nrows(), 1);
        let yk = &sys.c * &x + &sys.d * &uk;
        out.as_mut().submatrix_mut(0, k, sys.outputs(), 1).copy_from(yk.as_ref());
        x = &sys.a * &x + &sys.b * &uk;
    }
    out
}

/// Relative difference ‖a − b‖_F / max(‖b‖_F, tiny).
pub fn rel(a: &Matrix, b: &Matrix) -> f64 {
    (a - b).norm_l2() / b.norm_l2().max(1e-300)
}

pub fn rel_f(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// ‖Fl(P, K)‖₂ for the efficient output-feedback design of `pr`, evaluated on the closed
/// loop of the augmented plant (independent of both estimation DAREs).
pub fn closed_loop_norm(pr: &PreviewProblem, kbar: &StateSpace) -> f64 {
    let k = with_shift_register(kbar, pr.channels.y, pr.channels.r, pr.preview);
    let p = augmented(pr).generalised_plant().unwrap();
    h2_norm(&preview_core::regulator::closed_loop(&p, &k).unwrap())
}
