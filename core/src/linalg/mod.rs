//! Dense linear algebra on `faer` matrices: construction, block assembly, solves with a
//! singularity check, and eigenvalues.
//!
//! The crate's matrix type is [`Matrix`] (`faer::Mat<f64>`, column-major). Conversions to
//! `nalgebra`, used by the small hot loops, live in [`convert`] and nowhere else.

pub mod balance;
pub mod convert;
pub mod householder;
mod pencil;
pub mod qz;

use crate::error::{Error, Result};
use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef, Side};

pub use faer::c64;
pub use pencil::{PencilEigenvalue, generalised_eigenvalues};

/// The crate's dense real matrix.
pub type Matrix = Mat<f64>;

/// An `r × c` matrix of zeros.
pub fn zeros(r: usize, c: usize) -> Matrix {
    Mat::zeros(r, c)
}

/// The `n × n` identity.
pub fn eye(n: usize) -> Matrix {
    Mat::identity(n, n)
}

/// A matrix from rows of equal length. Ragged rows are a caller error reported as
/// [`Error::Dimension`] naming `what`.
pub fn from_rows(what: &str, rows: &[Vec<f64>]) -> Result<Matrix> {
    let ncols = rows.first().map_or(0, Vec::len);
    if let Some((i, row)) = rows.iter().enumerate().find(|(_, r)| r.len() != ncols) {
        return Err(Error::dimension(
            format!("{what}, row {}", i + 1),
            format!("{ncols} columns like row 1"),
            format!("{} columns", row.len()),
            "give every row the same number of entries",
        ));
    }
    Ok(Mat::from_fn(rows.len(), ncols, |i, j| rows[i][j]))
}

/// A matrix from a row-major slice, for literals in code and tests.
pub fn from_row_slice(r: usize, c: usize, data: &[f64]) -> Matrix {
    assert_eq!(data.len(), r * c, "from_row_slice: {r}×{c} needs {} entries", r * c);
    Mat::from_fn(r, c, |i, j| data[i * c + j])
}

/// A column vector.
pub fn column(data: &[f64]) -> Matrix {
    Mat::from_fn(data.len(), 1, |i, _| data[i])
}

/// The entries of `m` row by row (row-major storage).
pub fn row_major(m: &Matrix) -> Vec<f64> {
    (0..m.nrows()).flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)])).collect()
}

/// Σ aᵢbᵢ over the shorter length, in four interleaved partial sums, so that the
/// additions do not wait on one another (and the compiler can use vector lanes).
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut sums = [0.0; 4];
    let (a4, b4) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: f64 = a4.remainder().iter().zip(b4.remainder()).map(|(x, y)| x * y).sum();
    for (x, y) in a4.zip(b4) {
        for l in 0..4 {
            sums[l] += x[l] * y[l];
        }
    }
    (sums[0] + sums[1]) + (sums[2] + sums[3]) + tail
}

/// The rows of `m`, for serialisation.
pub fn to_rows(m: MatRef<'_, f64>) -> Vec<Vec<f64>> {
    (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect()).collect()
}

/// `m'` as an owned matrix.
pub fn transpose(m: &Matrix) -> Matrix {
    m.transpose().to_owned()
}

/// Assembles a block matrix from a grid of blocks. Every block in a block row must have
/// the same number of rows and every block in a block column the same number of columns
/// (zero-sized blocks included), so the layout is unambiguous.
pub fn block(grid: &[&[&Matrix]]) -> Matrix {
    let row_heights: Vec<usize> = grid.iter().map(|r| r.first().map_or(0, |b| b.nrows())).collect();
    let col_widths: Vec<usize> = grid.first().map_or(Vec::new(), |r| r.iter().map(|b| b.ncols()).collect());
    let mut out = zeros(row_heights.iter().sum(), col_widths.iter().sum());
    let mut r0 = 0;
    for (bi, brow) in grid.iter().enumerate() {
        assert_eq!(brow.len(), col_widths.len(), "block: block row {bi} has the wrong number of blocks");
        let mut c0 = 0;
        for (bj, b) in brow.iter().enumerate() {
            assert!(
                b.nrows() == row_heights[bi] && b.ncols() == col_widths[bj],
                "block: block ({bi},{bj}) is {}×{}, expected {}×{}",
                b.nrows(),
                b.ncols(),
                row_heights[bi],
                col_widths[bj]
            );
            out.as_mut().submatrix_mut(r0, c0, b.nrows(), b.ncols()).copy_from(b.as_ref());
            c0 += col_widths[bj];
        }
        r0 += row_heights[bi];
    }
    out
}

/// `[a₁, a₂, …]` side by side (equal row counts).
pub fn hstack(blocks: &[&Matrix]) -> Matrix {
    block(&[blocks])
}

/// `[a₁; a₂; …]` stacked (equal column counts).
pub fn vstack(blocks: &[&Matrix]) -> Matrix {
    let rows: Vec<[&Matrix; 1]> = blocks.iter().map(|b| [*b]).collect();
    let grid: Vec<&[&Matrix]> = rows.iter().map(|r| &r[..]).collect();
    block(&grid)
}

/// `diag(a₁, a₂, …)`.
pub fn block_diag(blocks: &[&Matrix]) -> Matrix {
    let nr: usize = blocks.iter().map(|b| b.nrows()).sum();
    let nc: usize = blocks.iter().map(|b| b.ncols()).sum();
    let mut out = zeros(nr, nc);
    let (mut r0, mut c0) = (0, 0);
    for b in blocks {
        out.as_mut().submatrix_mut(r0, c0, b.nrows(), b.ncols()).copy_from(b.as_ref());
        r0 += b.nrows();
        c0 += b.ncols();
    }
    out
}

/// The sub-block of `m` with rows `r0..r0+nr` and columns `c0..c0+nc`, owned.
pub fn sub(m: &Matrix, r0: usize, c0: usize, nr: usize, nc: usize) -> Matrix {
    m.as_ref().submatrix(r0, c0, nr, nc).to_owned()
}

/// `(m + m')/2`, in place.
pub fn symmetrize(m: &mut Matrix) {
    let n = m.nrows();
    for j in 0..n {
        for i in 0..j {
            let v = 0.5 * (m[(i, j)] + m[(j, i)]);
            m[(i, j)] = v;
            m[(j, i)] = v;
        }
    }
}

/// The largest absolute entry (0 for an empty matrix).
pub fn max_abs(m: &Matrix) -> f64 {
    if m.nrows() == 0 || m.ncols() == 0 { 0.0 } else { m.norm_max() }
}

/// The Frobenius norm.
pub fn norm_fro(m: &Matrix) -> f64 {
    m.norm_l2()
}

/// Whether every entry is finite.
pub fn is_finite(m: &Matrix) -> bool {
    (0..m.ncols()).all(|j| (0..m.nrows()).all(|i| m[(i, j)].is_finite()))
}

/// [`Error::NonFinite`] naming `what` unless every entry of `m` is finite.
pub fn ensure_finite(m: &Matrix, what: &str) -> Result<()> {
    if is_finite(m) { Ok(()) } else { Err(Error::NonFinite { what: what.to_string() }) }
}

/// An LU factorisation that has been checked to be numerically non-singular.
pub struct Lu {
    lu: faer::linalg::solvers::PartialPivLu<f64>,
}

impl Lu {
    /// Factorises the square matrix `a`; `what` names it in the error when `a` is singular
    /// to working precision (smallest pivot below `n·ε` times the largest).
    pub fn new(a: &Matrix, what: &str) -> Result<Self> {
        assert_eq!(a.nrows(), a.ncols(), "Lu::new: {what} is not square");
        if !is_finite(a) {
            return Err(Error::NonFinite { what: what.to_string() });
        }
        let lu = a.partial_piv_lu();
        let u = lu.U();
        let n = a.nrows();
        let pivots = (0..n).map(|i| u[(i, i)].abs());
        let (min, max) = pivots.fold((f64::INFINITY, 0.0f64), |(lo, hi), p| (lo.min(p), hi.max(p)));
        if n > 0 && !(min > max * (n as f64) * f64::EPSILON) {
            let detail = if max > 0.0 {
                format!("matrix is singular to working precision (pivot ratio {:.3e})", min / max)
            } else {
                "matrix is zero to working precision (its entries are zero or underflowed)".to_string()
            };
            return Err(Error::numerical(what.to_string(), detail));
        }
        Ok(Lu { lu })
    }

    /// `a⁻¹ b`.
    pub fn solve(&self, b: &Matrix) -> Matrix {
        self.lu.solve(b)
    }

    /// `b a⁻¹`, i.e. `(a'⁻¹ b')'`.
    pub fn solve_right(&self, b: &Matrix) -> Matrix {
        self.lu.solve_transpose(b.transpose()).transpose().to_owned()
    }

    /// `a⁻¹`.
    pub fn inverse(&self) -> Matrix {
        self.lu.solve(eye(self.lu.U().nrows()))
    }
}

/// `a⁻¹ b`, with [`Error::Numerical`] naming `what` when `a` is singular.
pub fn solve(a: &Matrix, b: &Matrix, what: &str) -> Result<Matrix> {
    Ok(Lu::new(a, what)?.solve(b))
}

/// `a⁻¹`, with [`Error::Numerical`] naming `what` when `a` is singular.
pub fn inverse(a: &Matrix, what: &str) -> Result<Matrix> {
    Ok(Lu::new(a, what)?.inverse())
}

/// The eigenvalues of a square matrix, computed on its Osborne-balanced similar
/// D⁻¹aD (D diagonal, powers of two, so exact) as LAPACK's `geev` does: a matrix whose
/// entries span many orders of magnitude (e.g. XY with X, Y in badly scaled state
/// coordinates) otherwise loses its small eigenvalues' digits to rounding of the large
/// entries.
///
/// The Schur form is nalgebra's Francis QR with an iteration cap (LAPACK's `dlahqr`
/// allows 30·max(10, n) iterations; this allows 100·max(10, n)), then, if that stalls,
/// faer's: faer's routine did not return on a balanced closed loop of order 102 from the
/// randomised cross-check, which nalgebra solves in 14 ms.
pub fn eigenvalues(a: &Matrix) -> Result<Vec<c64>> {
    let n = a.nrows();
    if n == 0 {
        return Ok(Vec::new());
    }
    if !is_finite(a) {
        return Err(Error::NonFinite { what: "matrix passed to the eigenvalue solver".into() });
    }
    let d = balance::osborne(a, &[], &[]);
    let a = balance::scale_rows(&balance::scale_columns(a, &d), &d);
    // The QR iteration squares entries: a matrix near the overflow or underflow threshold
    // is first scaled by a power of two (exactly), and its eigenvalues scaled back. The
    // power stays within 2^±1000, finite even for a subnormal top (down to 2^-1074).
    let top = max_abs(&a);
    let scale = if top > 2f64.powi(100) || (top > 0.0 && top < 2f64.powi(-100)) {
        2f64.powi((-top.log2().round()).clamp(-1000.0, 1000.0) as i32)
    } else {
        1.0
    };
    let m = nalgebra::DMatrix::from_fn(n, n, |i, j| scale * a[(i, j)]);
    if let Some(schur) = nalgebra::linalg::Schur::try_new(m, f64::EPSILON, 100 * n.max(10)) {
        return Ok(schur.complex_eigenvalues().iter().map(|l| c64::new(l.re / scale, l.im / scale)).collect());
    }
    // nalgebra's shifts stall on some matrices (e.g. long nilpotent chains) where faer's
    // multishift iteration converges.
    let ev = (faer::Scale(scale) * &a).eigenvalues();
    let ev = ev.map_err(|e| Error::numerical("eigenvalues", format!("the QR iteration did not converge ({e:?})")))?;
    Ok(ev.into_iter().map(|l| l / scale).collect())
}

/// The spectral radius max |λᵢ(a)| (0 for an empty matrix).
pub fn spectral_radius(a: &Matrix) -> Result<f64> {
    Ok(eigenvalues(a)?.iter().map(|l| l.norm()).fold(0.0, f64::max))
}

/// The eigenvalues of the symmetric part of `a`, ascending.
pub fn symmetric_eigenvalues(a: &Matrix) -> Result<Vec<f64>> {
    if a.nrows() == 0 {
        return Ok(Vec::new());
    }
    let mut s = a.clone();
    symmetrize(&mut s);
    let mut ev = s
        .self_adjoint_eigenvalues(Side::Lower)
        .map_err(|e| Error::numerical("symmetric eigenvalues", format!("the iteration did not converge: {e:?}")))?;
    ev.sort_by(f64::total_cmp);
    Ok(ev)
}

/// The singular values of `a`, descending.
pub fn singular_values(a: &Matrix) -> Result<Vec<f64>> {
    if a.nrows() == 0 || a.ncols() == 0 {
        return Ok(Vec::new());
    }
    let mut s = a
        .singular_values()
        .map_err(|e| Error::numerical("singular values", format!("the iteration did not converge: {e:?}")))?;
    s.sort_by(|x, y| y.total_cmp(x));
    Ok(s)
}

/// The numerical rank: singular values above `rtol` times the largest.
pub fn rank(a: &Matrix, rtol: f64) -> Result<usize> {
    let s = singular_values(a)?;
    let top = s.first().copied().unwrap_or(0.0);
    Ok(s.iter().filter(|&&x| x > rtol * top && x > 0.0).count())
}

/// A factorisation `a ≈ L·R` of the numerical rank ρ (singular values above `rtol` times
/// the largest): L = U₁ (orthonormal columns, rows × ρ) and R = Σ₁V₁' (ρ × columns), from
/// the thin SVD a = UΣV'. The error ‖a − L·R‖₂ is the first dropped singular value.
pub fn rank_factor(a: &Matrix, rtol: f64) -> Result<(Matrix, Matrix)> {
    if a.nrows() == 0 || a.ncols() == 0 {
        return Ok((zeros(a.nrows(), 0), zeros(0, a.ncols())));
    }
    let svd = a.thin_svd().map_err(|e| Error::numerical("SVD (rank factorisation)", format!("{e:?}")))?;
    let s = svd.S().column_vector();
    // faer returns the singular values in non-increasing order.
    let top = s[0];
    let rank = (0..s.nrows()).filter(|&i| s[i] > rtol * top && s[i] > 0.0).count();
    let left = sub(&svd.U().to_owned(), 0, 0, a.nrows(), rank);
    let right = Matrix::from_fn(rank, a.ncols(), |i, j| s[i] * svd.V()[(j, i)]);
    Ok((left, right))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rank_factor_keeps_the_rank_and_reproduces_the_matrix() {
        // Rank 2: the third row is the first plus twice the second.
        let a = from_row_slice(3, 4, &[1.0, 2.0, 0.0, -1.0, 0.5, 0.0, 3.0, 1.0, 2.0, 2.0, 6.0, 1.0]);
        let (l, r) = rank_factor(&a, 1e-12).unwrap();
        assert_eq!((l.ncols(), r.nrows()), (2, 2));
        assert!(max_abs(&(&l * &r - &a)) < 1e-14 * max_abs(&a));
        assert!(max_abs(&(l.transpose() * &l - eye(2))) < 1e-15);
        let (l0, r0) = rank_factor(&zeros(2, 3), 1e-12).unwrap();
        assert_eq!((l0.ncols(), r0.nrows()), (0, 0));
    }

    #[test]
    fn block_assembles_in_place() {
        let a = from_row_slice(1, 2, &[1.0, 2.0]);
        let b = from_row_slice(1, 1, &[3.0]);
        let c = zeros(2, 2);
        let d = from_row_slice(2, 1, &[4.0, 5.0]);
        let m = block(&[&[&a, &b], &[&c, &d]]);
        assert_eq!(to_rows(m.as_ref()), vec![vec![1.0, 2.0, 3.0], vec![0.0, 0.0, 4.0], vec![0.0, 0.0, 5.0]]);
    }

    #[test]
    fn lu_detects_singular_and_solves_regular() {
        let s = from_row_slice(2, 2, &[1.0, 2.0, 2.0, 4.0]);
        assert!(Lu::new(&s, "S").is_err());
        // The square of 1e-300 underflows to zero: said so, not as a pivot ratio of NaN.
        let underflowed = from_row_slice(1, 1, &[1e-300 * 1e-300]);
        let e = Lu::new(&underflowed, "D'D").err().unwrap().to_string();
        assert!(e.contains("zero to working precision") && !e.contains("NaN"), "{e}");
        let a = from_row_slice(2, 2, &[4.0, 1.0, 2.0, 3.0]);
        let lu = Lu::new(&a, "A").unwrap();
        let x = lu.solve(&eye(2));
        assert!(norm_fro(&(&a * &x - eye(2))) < 1e-14);
        let y = lu.solve_right(&eye(2));
        assert!(norm_fro(&(&y * &a - eye(2))) < 1e-14);
    }

    #[test]
    fn eigenvalues_of_rotation() {
        let a = from_row_slice(2, 2, &[0.0, -2.0, 2.0, 0.0]);
        assert!((spectral_radius(&a).unwrap() - 2.0).abs() < 1e-14);
    }

    #[test]
    fn eigenvalues_of_subnormal_and_tiny_matrices_are_finite() {
        for (top, second) in [(5e-324, 0.0), (1e-320, 2e-321), (f64::MIN_POSITIVE, 0.5 * f64::MIN_POSITIVE)] {
            let a = from_row_slice(2, 2, &[top, 0.0, 0.0, second]);
            let mut ev: Vec<f64> = eigenvalues(&a).unwrap().iter().map(|l| l.re).collect();
            ev.sort_by(f64::total_cmp);
            assert_eq!(ev, [second, top], "{top:e}");
        }
    }

    #[test]
    fn ragged_rows_name_the_row() {
        let err = from_rows("plant.A", &[vec![1.0, 2.0], vec![3.0]]).unwrap_err();
        assert!(err.to_string().contains("plant.A, row 2"), "{err}");
    }
}
