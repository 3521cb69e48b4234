//! The poles of K̄ (its IIR part's and the N·lr of its shift register, at the origin) and
//! the zeros of its preview path r(k) → u (y = 0).

use super::Complex;
use crate::error::Result;
use crate::h2::PreviewController;
use crate::linalg::{block, eigenvalues, eye, sub, zeros};
use crate::lti::StateSpace;

/// Zeros of the preview path are computed up to this order (a QZ of that size).
pub const MAX_ZERO_ORDER: usize = 150;

/// The poles of K̄ with its window's poles at the origin, and (when the path is square
/// and its realisation at most [`MAX_ZERO_ORDER`] states) the zeros of the preview path
/// realised with the window as states [ξ; r(k−N); …; r(k−1)]; with whether they were.
pub fn pole_zero(k: &PreviewController) -> Result<(Vec<Complex>, Vec<Complex>, bool)> {
    let (nk, lr, n, m) = (k.order(), k.previewed, k.preview, k.c.nrows());
    let mut poles: Vec<Complex> = eigenvalues(&k.a)?.into_iter().map(Complex::from).collect();
    poles.extend(std::iter::repeat_n(Complex { re: 0.0, im: 0.0 }, n * lr));
    if lr != m || nk + n * lr > MAX_ZERO_ORDER {
        return Ok((poles, Vec::new(), false));
    }
    let kb = k.state_space();
    let (np, q) = (n * lr, k.measurements);
    let window = |mat: &crate::linalg::Matrix, rows: usize| (sub(mat, 0, q, rows, np), sub(mat, 0, q + np, rows, lr));
    let (b_p, b_r) = window(&kb.b, nk);
    let (d_p, d_r) = window(&kb.d, m);
    // The shift register: block i ← block i + 1, the last ← r(k).
    let mut shift = zeros(np, np);
    for i in lr..np {
        shift[(i - lr, i)] = 1.0;
    }
    let entry = if np == 0 { zeros(0, lr) } else { block(&[&[&zeros(np - lr, lr)], &[&eye(lr)]]) };
    let path = StateSpace::new(
        block(&[&[&kb.a, &b_p], &[&zeros(np, nk), &shift]]),
        block(&[&[&b_r], &[&entry]]),
        block(&[&[&kb.c, &d_p]]),
        d_r,
        kb.domain,
    )?;
    let zeros = path.zeros()?.into_iter().map(Complex::from).collect();
    Ok((poles, zeros, true))
}
