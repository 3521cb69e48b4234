//! Tests of the matrix-equation solvers against independent values: closed forms,
//! constructed problems with a known stabilising solution, a different algorithm (the
//! ordered Schur form of the pencil (6.6)), and the published norms of the chapter 8
//! example.

mod chapter8;
mod closed_forms;
mod condition;
mod failures;
mod polish;
mod random;

use super::{Dare, DareSolution};
use crate::linalg::{Lu, Matrix, max_abs, norm_fro};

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

/// A first-order bound on the rounding error of evaluating the DARE residual
/// `A'XA − X + Q − L̄'R̄⁻¹L̄` at `x` (`L̄ = L + B'XA`, `R̄ = R + B'XB`), relative to the scale
/// `‖A'XA‖ + ‖Q‖ + ‖L̄'R̄⁻¹L̄‖ + ‖X‖` of the solver's relative residual: each product of
/// inner dimension k is off by at most γ_k = k·u times the product of the magnitudes
/// (Higham 2002, §3.5), so no solver can certify a smaller residual when the terms
/// cancel, and a test that demands one fails on the problem, not the solver.
pub(super) fn residual_floor(data: &Data, x: &Matrix) -> f64 {
    let abs = |m: &Matrix| Matrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)].abs());
    let xb = x * &data.b;
    let r_bar = &data.r + data.b.transpose() * &xb;
    let l_bar = &data.l + xb.transpose() * &data.a;
    let k = Lu::new(&r_bar, "R̄").expect("R̄ is invertible at a solution").solve(&l_bar);
    let axa = data.a.transpose() * x * &data.a;
    let lk = l_bar.transpose() * &k;
    let scale = norm_fro(&axa) + norm_fro(&data.q) + norm_fro(&lk) + norm_fro(x);
    let (a, x_abs, b) = (abs(&data.a), abs(x), abs(&data.b));
    let l_bar_abs = abs(&data.l) + b.transpose() * &x_abs * &a;
    let magnitude = norm_fro(&(a.transpose() * &x_abs * &a))
        + norm_fro(&data.q)
        + norm_fro(x)
        + 2.0 * norm_fro(&(l_bar_abs.transpose() * abs(&k)));
    let (n, m) = (data.b.nrows(), data.b.ncols());
    let gamma = (2 * n + m + 2) as f64 * f64::EPSILON / 2.0;
    gamma * magnitude / scale.max(f64::MIN_POSITIVE)
}

/// max |x − y| / max |y|.
pub(super) fn relative_error(x: &Matrix, y: &Matrix) -> f64 {
    max_abs(&(x - y)) / max_abs(y).max(f64::MIN_POSITIVE)
}
