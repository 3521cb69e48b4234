//! Shared helpers of the H∞ integration tests: random preview problems and the
//! brute-force generalised regulator on their augmented plant.

use faer::Scale;
use preview_core::linalg::{Matrix, eye, zeros};
use preview_core::lti::{StateSpace, TimeDomain};
use preview_core::preview::{Channels, PreviewProblem};
use preview_core::random::SplitMix64;
use preview_core::regulator::GeneralisedPlant;

pub const TS: TimeDomain = TimeDomain::Discrete { ts: 0.1 };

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
    pub fn random(rng: &mut SplitMix64, output_feedback: bool) -> Self {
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
pub fn random_wr(rng: &mut SplitMix64, lr: usize, nr: usize) -> StateSpace {
    let a = Scale(0.4) * rng.matrix(nr, nr);
    let b = Scale(0.5) * rng.matrix(nr, lr);
    let c = Scale(0.5) * rng.matrix(lr, nr);
    let d = eye(lr) + Scale(0.25) * rng.matrix(lr, lr);
    StateSpace::new(a, b, c, d, TS).unwrap()
}

/// A random preview problem of `shape` (unstable plants allowed), preview `n`. When
/// `output_feedback`, D21gw has full row rank q.
pub fn random_problem(rng: &mut SplitMix64, shape: Shape, n: usize) -> PreviewProblem {
    loop {
        let Shape { ng, lr, lw, m, p, q, nr } = shape;
        let a = Scale(0.9) * rng.matrix(ng, ng);
        let b = rng.matrix(ng, lr + lw + m);
        let c = rng.matrix(p + q, ng);
        let mut d = Scale(0.5) * rng.matrix(p + q, lr + lw + m);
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
pub fn brute_plant(problem: &PreviewProblem) -> GeneralisedPlant {
    let p = problem.augmented().unwrap();
    GeneralisedPlant::from_blocks(p.a, p.b1, p.b2, p.c1, p.c2, p.d11, p.d12, p.d21, p.d22, p.domain).unwrap()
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
