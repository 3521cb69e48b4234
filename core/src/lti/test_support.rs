//! Test oracles written directly from the definitions, independent of the code under test.

use super::StateSpace;
use crate::linalg::{Matrix, c64, from_row_slice};
use faer::Mat;
use faer::linalg::solvers::Solve;

/// `G(x) = C(xI − A)⁻¹B + D` by a complex LU solve.
pub(crate) fn response(g: &StateSpace, x: c64) -> Mat<c64> {
    let n = g.order();
    let cplx = |m: &Matrix| Mat::from_fn(m.nrows(), m.ncols(), |i, j| c64::new(m[(i, j)], 0.0));
    let shifted = Mat::from_fn(n, n, |i, j| if i == j { x } else { c64::new(0.0, 0.0) } - cplx(&g.a)[(i, j)]);
    let resolvent_b = if n == 0 { Mat::zeros(0, g.inputs()) } else { shifted.partial_piv_lu().solve(&cplx(&g.b)) };
    &cplx(&g.c) * &resolvent_b + cplx(&g.d)
}

/// Complex matrix inverse, for closed-loop formulas in tests.
pub(crate) fn inverse(m: &Mat<c64>) -> Mat<c64> {
    m.partial_piv_lu().solve(Mat::<c64>::identity(m.nrows(), m.nrows()))
}

/// The largest entry-wise distance between two complex matrices.
pub(crate) fn distance(a: &Mat<c64>, b: &Mat<c64>) -> f64 {
    assert_eq!((a.nrows(), a.ncols()), (b.nrows(), b.ncols()));
    (0..a.nrows())
        .flat_map(|i| (0..a.ncols()).map(move |j| (i, j)))
        .map(|(i, j)| (a[(i, j)] - b[(i, j)]).norm())
        .fold(0.0, f64::max)
}

/// The `1 × 1` matrix `[v]`.
pub(crate) fn scalar(v: f64) -> Matrix {
    from_row_slice(1, 1, &[v])
}

/// Each of `want` has its own one of `got` within `tol` (relative to its modulus above
/// 1), and there are as many: two lists of roots or zeros equal as multisets.
pub(crate) fn assert_same_roots(got: &[c64], want: &[c64], tol: f64, what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: {} roots, {} expected", got.len(), want.len());
    let mut left = got.to_vec();
    for w in want {
        let (i, distance) =
            left.iter().enumerate().map(|(i, g)| (i, (g - w).norm())).min_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
        assert!(distance <= tol * w.norm().max(1.0), "{what}: {w} expected, nearest {} ({distance:e})", left[i]);
        left.swap_remove(i);
    }
}
