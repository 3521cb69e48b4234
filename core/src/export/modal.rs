//! The realisation of the float build: the IIR part [A B; C D] in real modal form,
//! ξ = V ξ̃ with Ã = V⁻¹AV block diagonal (one 1×1 block per real pole, one 2×2 block
//! [Re λ, Im λ; −Im λ, Re λ] per complex pair), B̃ = V⁻¹B, C̃ = CV, D unchanged.
//!
//! Why: the synthesis' observer-form K̄ can be far from normal. The rig force
//! controller's A has entries up to 7e4 and poles at 0.999, 0.995 ± 0.013i: rounding its
//! coefficients to float (relative 6e-8) alone moves u by 2e-3 of its range. In modal form
//! each pole is held by its own 2×2 block, whose rounding moves only that pole, by
//! 6e-8·|λ|; the same float build is then within 2e-5. The transformation V itself can be
//! ill-conditioned (1e9 for that controller), so the modal form computed in double differs
//! from the synthesis' realisation by about 1e-9 of u: far inside float's accuracy, but
//! not the double build's bit-for-bit match, which therefore keeps the synthesis'
//! realisation.

use super::Runnable;
use super::vectors;
use crate::linalg::{Lu, Matrix, c64, hstack, is_finite, sub, vstack};

/// The modal form is used only when, in double, it reproduces the synthesis'
/// realisation on the test vectors to this fraction of each channel's range (a basis too
/// ill-conditioned to invert accurately fails it).
const AGREEMENT: f64 = 1e-7;

/// The K of the float build: the modal form of [`Runnable::k_matrix`] when A has one and
/// it passes the [`AGREEMENT`] check on the test vectors, else `None` (the float build
/// rounds K itself).
pub fn float_k(r: &Runnable) -> Option<Matrix> {
    let nx = r.order();
    if nx == 0 {
        return None;
    }
    let modal = modal_k(&r.k_matrix(), nx)?;
    let mut controller = r.controller.clone();
    let (rows, cols) = (modal.nrows(), modal.ncols());
    controller.a = sub(&modal, 0, 0, nx, nx);
    controller.b = sub(&modal, 0, nx, nx, cols - nx);
    controller.c = sub(&modal, nx, 0, rows - nx, nx);
    let modal_run = Runnable { controller, ..r.clone() };
    let want = vectors::run(r, vectors::SEED, vectors::STEPS).ok()?;
    let got = vectors::run(&modal_run, vectors::SEED, vectors::STEPS).ok()?;
    (vectors::relative_error(&want.u, &got.u) <= AGREEMENT).then_some(modal)
}

/// An imaginary part at most this fraction of |λ| (or 1e-300 absolute) counts as a real
/// pole.
const REAL_POLE: f64 = 1e-12;

/// K = [Ã B̃; C̃ D] of the modal form of K = [A B; C D] with A of order `nx`, or `None`
/// when A has no basis of eigenvectors that can be inverted (a defective A): the float
/// build then keeps K.
pub(super) fn modal_k(k: &Matrix, nx: usize) -> Option<Matrix> {
    let (rows, cols) = (k.nrows(), k.ncols());
    let (a, b) = (sub(k, 0, 0, nx, nx), sub(k, 0, nx, nx, cols - nx));
    let (c, d) = (sub(k, nx, 0, rows - nx, nx), sub(k, nx, nx, rows - nx, cols - nx));
    let v = real_eigenbasis(&a)?;
    let lu = Lu::new(&v, "modal basis").ok()?;
    let (at, bt, ct) = (lu.solve(&(&a * &v)), lu.solve(&b), &c * &v);
    let modal = vstack(&[&hstack(&[&at, &bt]), &hstack(&[&ct, &d])]);
    is_finite(&modal).then_some(modal)
}

/// The real basis [Re v, Im v] per complex pair (the eigenvector of the eigenvalue with
/// positive imaginary part) and v per real eigenvalue; `None` unless the eigenvalues
/// pair up.
fn real_eigenbasis(a: &Matrix) -> Option<Matrix> {
    let n = a.nrows();
    let eigen = a.eigen().ok()?;
    let (s, u) = (eigen.S(), eigen.U());
    let lambda: Vec<c64> = (0..n).map(|i| s[i]).collect();
    let is_real = |l: c64| l.im.abs() <= REAL_POLE * l.norm().max(1e-300);
    let mut columns: Vec<Vec<f64>> = Vec::with_capacity(n);
    for (j, &l) in lambda.iter().enumerate() {
        if is_real(l) {
            columns.push((0..n).map(|i| u[(i, j)].re).collect());
        } else if l.im > 0.0 {
            columns.push((0..n).map(|i| u[(i, j)].re).collect());
            columns.push((0..n).map(|i| u[(i, j)].im).collect());
        }
    }
    let conjugates = lambda.iter().filter(|l| !is_real(**l) && l.im < 0.0).count();
    let pairs = lambda.iter().filter(|l| !is_real(**l) && l.im > 0.0).count();
    (columns.len() == n && conjugates == pairs).then(|| Matrix::from_fn(n, n, |i, j| columns[j][i]))
}
