//! Shared helpers of the H∞ integration tests: random preview problems and the
//! brute-force generalised regulator on their augmented plant.
#![allow(dead_code)]

use preview_core::linalg::{Matrix, eye, zeros};
use preview_core::lti::{StateSpace, TimeDomain};
use preview_core::preview::{Channels, PreviewProblem};
use preview_core::regulator::GeneralizedPlant;

pub const TS: TimeDomain = TimeDomain::Discrete { ts: 0.1 };

/// A small deterministic generator (xorshift64*), so the tests need no dependency.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform in [-1, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
    pub fn matrix(&mut self, r: usize, c: usize, scale: f64) -> Matrix {
        Matrix::from_fn(r, c, |_, _| scale * self.uniform())
    }
}

/// The shape of a random problem.
#[derive(Debug, Clone, Copy)]
pub struct Shape {
    pub ng: usize,
    pub lr: usize,
    pub lw: usize,
    pub m: usize,
    pub p: usize,
    pub q: usize,
    pub nr: usize,
}

impl Shape {
    pub fn random(rng: &mut Rng, output_feedback: bool) -> Self {
        let m = 1 + rng.below(2);
        Shape {
            ng: 1 + rng.below(3),
            lr: 1 + rng.below(2),
            // With output feedback lw > q, so that w cannot be reconstructed from y (Yg ≠ 0).
            lw: if output_feedback { 2 } else { rng.below(2) },
            m,
            p: m + 1 + rng.below(2),
            q: if output_feedback { 1 } else { 0 },
            nr: rng.below(3),
        }
    }
}

/// A random stable, minimum-phase, square Wr of order `nr` (Dr near I, small Br·Cr).
pub fn random_wr(rng: &mut Rng, lr: usize, nr: usize) -> StateSpace {
    let a = rng.matrix(nr, nr, 0.4);
    let b = rng.matrix(nr, lr, 0.5);
    let c = rng.matrix(lr, nr, 0.5);
    let d = eye(lr) + rng.matrix(lr, lr, 0.25);
    StateSpace::new(a, b, c, d, TS).unwrap()
}

/// A random preview problem of `shape` (unstable plants allowed), preview `n`. When
/// `output_feedback`, D21gw has full row rank q.
pub fn random_problem(rng: &mut Rng, shape: Shape, n: usize) -> PreviewProblem {
    loop {
        let Shape { ng, lr, lw, m, p, q, nr } = shape;
        let a = rng.matrix(ng, ng, 0.9);
        let b = rng.matrix(ng, lr + lw + m, 1.0);
        let c = rng.matrix(p + q, ng, 1.0);
        let mut d = rng.matrix(p + q, lr + lw + m, 0.5);
        // D12 with full column rank: identity on top of its rows.
        for i in 0..m {
            for j in 0..m {
                d[(i, lr + lw + j)] += if i == j { 1.0 } else { 0.0 };
            }
        }
        for i in 0..q {
            for j in 0..m {
                d[(p + i, lr + lw + j)] = 0.0;
            }
            if lw > 0 {
                d[(p + i, lr + (i % lw))] += 1.0;
            }
        }
        let g = StateSpace::new(a, b, c, d, TS).unwrap();
        let wr = random_wr(rng, lr, nr);
        let channels = Channels { r: lr, w: lw, u: m, z: p, y: q };
        if let Ok(problem) = PreviewProblem::new(g, channels, wr, n) {
            return problem;
        }
    }
}

/// The augmented plant P of `problem` as a generalised plant (the brute-force oracle).
pub fn brute_plant(problem: &PreviewProblem) -> GeneralizedPlant {
    let p = problem.augmented().unwrap();
    GeneralizedPlant::from_blocks(p.a, p.b1, p.b2, p.c1, p.c2, p.d11, p.d12, p.d21, p.d22, p.domain).unwrap()
}

/// max |a − b| / (1 + max |b|).
pub fn relative_difference(a: &Matrix, b: &Matrix) -> f64 {
    assert_eq!((a.nrows(), a.ncols()), (b.nrows(), b.ncols()));
    let diff = a - b;
    preview_core::linalg::max_abs(&diff) / (1.0 + preview_core::linalg::max_abs(b))
}

pub fn zero(r: usize, c: usize) -> Matrix {
    zeros(r, c)
}

/// C(zI − A)⁻¹B + D at the complex point `z`.
pub fn response(s: &StateSpace, z: preview_core::linalg::c64) -> faer::Mat<preview_core::linalg::c64> {
    use faer::linalg::solvers::Solve;
    use preview_core::linalg::c64;
    let cplx = |m: &Matrix| faer::Mat::from_fn(m.nrows(), m.ncols(), |i, j| c64::new(m[(i, j)], 0.0));
    let n = s.order();
    let pencil = faer::Mat::from_fn(n, n, |i, j| if i == j { z } else { c64::new(0.0, 0.0) }) - cplx(&s.a);
    let x = pencil.partial_piv_lu().solve(cplx(&s.b));
    cplx(&s.c) * x + cplx(&s.d)
}

/// The efficient output-feedback controller, whose inputs are [y; r(k−N); …; r(k)],
/// fed from [y; r(k)] through an N-step delay line x_p = [r(k−N); …; r(k−1)]: a
/// controller for the augmented plant's measurement [y; r(k)].
pub fn with_delay_line(k: &StateSpace, q: usize, lr: usize, n: usize) -> StateSpace {
    let np = n * lr;
    let ap = Matrix::from_fn(np, np, |i, j| if j == i + lr { 1.0 } else { 0.0 });
    let bp = Matrix::from_fn(np, lr, |i, j| if i + lr == np + j { 1.0 } else { 0.0 });
    let c = preview_core::linalg::vstack(&[&eye(np), &zeros(lr, np)]);
    let d = preview_core::linalg::vstack(&[&zeros(np, lr), &eye(lr)]);
    let line = StateSpace::new(ap, bp, c, d, k.domain).unwrap();
    let measured = preview_core::lti::append(&[&StateSpace::gain(eye(q), k.domain), &line]).unwrap();
    preview_core::lti::series(&measured, k).unwrap()
}
