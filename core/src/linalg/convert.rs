//! Conversions between `faer` and `nalgebra` matrices. Both are column-major, so each
//! conversion is one copy of the column-major data; this module is the only place the
//! two libraries meet.

use super::Matrix;
use faer::Mat;
use nalgebra::{DMatrix, SMatrix};

/// A `faer` matrix as an `nalgebra` dynamic matrix.
pub fn to_dmatrix(m: &Matrix) -> DMatrix<f64> {
    DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

/// An `nalgebra` matrix (dynamic or static) as a `faer` matrix.
pub fn from_nalgebra<R: nalgebra::Dim, C: nalgebra::Dim, S: nalgebra::RawStorage<f64, R, C>>(
    m: &nalgebra::Matrix<f64, R, C, S>,
) -> Matrix {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

/// A `faer` matrix as a fixed-size `nalgebra` matrix; `None` when the sizes differ.
pub fn to_smatrix<const R: usize, const C: usize>(m: &Matrix) -> Option<SMatrix<f64, R, C>> {
    (m.nrows() == R && m.ncols() == C).then(|| SMatrix::from_fn(|i, j| m[(i, j)]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::from_row_slice;

    #[test]
    fn round_trip_preserves_layout() {
        let m = from_row_slice(2, 3, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        let d = to_dmatrix(&m);
        assert_eq!(d[(1, 2)], 6.0);
        assert_eq!(from_nalgebra(&d), m);
        let s: SMatrix<f64, 2, 3> = to_smatrix(&m).unwrap();
        assert_eq!(s[(0, 1)], 2.0);
        assert!(to_smatrix::<3, 2>(&m).is_none());
    }
}
