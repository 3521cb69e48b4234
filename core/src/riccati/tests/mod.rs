//! Tests of the matrix-equation solvers against independent values: closed forms,
//! constructed problems with a known stabilising solution, a different algorithm (the
//! ordered Schur form of the pencil (6.6)), and the published norms of the chapter 8
//! example.

mod chapter8;
mod closed_forms;
mod condition;
mod failures;
mod random;

use super::{Dare, DareSolution};
use crate::linalg::{Matrix, max_abs};
use crate::random::SplitMix64;

/// Seeded random test problems (SplitMix64), so every one is reproducible.
pub(super) struct Rng(SplitMix64);

impl Rng {
    pub(super) fn new(seed: u64) -> Self {
        Rng(SplitMix64::new(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(1)))
    }

    /// Uniform on [−1, 1).
    pub(super) fn uniform(&mut self) -> f64 {
        2.0 * self.0.unit() - 1.0
    }

    /// Uniform integer in lo..=hi.
    pub(super) fn int(&mut self, lo: usize, hi: usize) -> usize {
        lo + (self.0.next_u64() % (hi - lo + 1) as u64) as usize
    }

    pub(super) fn matrix(&mut self, r: usize, c: usize) -> Matrix {
        Matrix::from_fn(r, c, |_, _| self.uniform())
    }
}

/// Owned DARE data, for building test problems.
pub(super) struct Data {
    pub a: Matrix,
    pub b: Matrix,
    pub q: Matrix,
    pub r: Matrix,
    pub l: Matrix,
}

impl Data {
    pub(super) fn dare(&self) -> Dare<'_> {
        Dare { a: &self.a, b: &self.b, q: &self.q, r: &self.r, l: &self.l }
    }

    pub(super) fn solve(&self) -> DareSolution {
        match self.dare().solve("test DARE") {
            Ok(sol) => sol,
            Err(e) => panic!("{e}"),
        }
    }
}

/// max |x − y| / max |y|.
pub(super) fn relative_error(x: &Matrix, y: &Matrix) -> f64 {
    max_abs(&(x - y)) / max_abs(y).max(f64::MIN_POSITIVE)
}
