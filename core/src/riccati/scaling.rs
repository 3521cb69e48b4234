//! Symplectic balancing of a DARE: a diagonal state scaling `x = D x̃` chosen so that the
//! doubling data `(Â, G, H)` have rows and columns of comparable size.
//!
//! In the scaled coordinates the DARE has the data `(D⁻¹AD, D⁻¹B, DQD, R, LD)` and the
//! solution `X̃ = DXD`; the doubling data become `(D⁻¹ÂD, D⁻¹GD⁻¹, DHD)`, which is the
//! similarity `T⁻¹ [Â G; H Â'] T` with `T = diag(D, D⁻¹)` of the associated symplectic
//! (Hamiltonian-like) matrix — the structure-preserving balancing of Benner (2000,
//! "Symplectic balancing of Hamiltonian matrices", SIAM J. Sci. Comput. 22(5)), done
//! with Osborne sweeps on the 1-norms. The entries of `D` are powers of two, so scaling
//! and unscaling are exact.
//!
//! Input scaling is not needed: `Â = A − BR⁻¹L`, `G = BR⁻¹B'` and `H = Q − L'R⁻¹L` do
//! not change under `u = E ũ`, and `R̄`, `L̄` are formed in the caller's coordinates.

use crate::linalg::Matrix;

/// Largest |log₂ dᵢ| allowed, so that `D` and `D⁻¹` stay far from overflow.
const MAX_LOG2_SCALE: i32 = 300;
const MAX_SWEEPS: usize = 40;

/// The diagonal state scaling `x = D x̃`, `D = diag(2^eᵢ)`.
#[derive(Debug, Clone)]
pub(super) struct StateScaling {
    exponents: Vec<i32>,
}

impl StateScaling {
    /// No scaling, for order `n`.
    pub(super) fn identity(n: usize) -> Self {
        StateScaling { exponents: vec![0; n] }
    }

    /// Balances the doubling data `(Â, G, H)`: for each state `i`, the scaled 1-norms of
    /// the entries that grow with `dᵢ` (column `i` of `Â` off its diagonal, row `i` of
    /// `H`) and of those that shrink (row `i` of `Â`, row `i` of `G`) are equalised to
    /// within a factor of four (Osborne's rule: a step is taken only if it reduces their
    /// sum by 5 %). Scale factors are kept within `2^±300`.
    pub(super) fn balance(a_hat: &Matrix, g: &Matrix, h: &Matrix) -> Self {
        let n = a_hat.nrows();
        let (mut a, mut g, mut h) = (a_hat.clone(), g.clone(), h.clone());
        let mut exponents = vec![0i32; n];
        for _ in 0..MAX_SWEEPS {
            let mut changed = false;
            for i in 0..n {
                let grow: f64 = (0..n).filter(|&j| j != i).map(|j| a[(j, i)].abs()).sum::<f64>()
                    + (0..n).map(|j| h[(i, j)].abs()).sum::<f64>();
                let shrink: f64 = (0..n).filter(|&j| j != i).map(|j| a[(i, j)].abs()).sum::<f64>()
                    + (0..n).map(|j| g[(i, j)].abs()).sum::<f64>();
                if grow == 0.0 || shrink == 0.0 || !(grow * shrink).is_finite() {
                    continue;
                }
                let e = (0.5 * (shrink / grow).log2()).round() as i32;
                let f = f64::exp2(e as f64);
                if e == 0 || grow * f + shrink / f >= 0.95 * (grow + shrink) {
                    continue;
                }
                let target = (exponents[i] + e).clamp(-MAX_LOG2_SCALE, MAX_LOG2_SCALE);
                if target == exponents[i] {
                    continue;
                }
                scale_state(&mut a, &mut g, &mut h, i, f64::exp2((target - exponents[i]) as f64));
                exponents[i] = target;
                changed = true;
            }
            if !changed {
                break;
            }
        }
        StateScaling { exponents }
    }

    fn d(&self, i: usize) -> f64 {
        f64::exp2(self.exponents[i] as f64)
    }

    /// max dᵢ / min dᵢ (1 when unscaled).
    pub(super) fn range(&self) -> f64 {
        let (lo, hi) = self.exponents.iter().fold((0, 0), |(lo, hi), &e| (e.min(lo), e.max(hi)));
        f64::exp2((hi - lo) as f64)
    }

    /// The DARE data `(D⁻¹AD, D⁻¹B, DQD, LD)` in scaled coordinates (R is unchanged).
    pub(super) fn scale_data(&self, a: &Matrix, b: &Matrix, q: &Matrix, l: &Matrix) -> (Matrix, Matrix, Matrix, Matrix) {
        let n = a.nrows();
        let a_s = Matrix::from_fn(n, n, |i, j| a[(i, j)] * self.d(j) / self.d(i));
        let b_s = Matrix::from_fn(n, b.ncols(), |i, j| b[(i, j)] / self.d(i));
        let q_s = Matrix::from_fn(n, n, |i, j| q[(i, j)] * self.d(i) * self.d(j));
        let l_s = Matrix::from_fn(l.nrows(), n, |i, j| l[(i, j)] * self.d(j));
        (a_s, b_s, q_s, l_s)
    }

    /// `X = D⁻¹ X̃ D⁻¹`.
    pub(super) fn unscale_solution(&self, x_scaled: &Matrix) -> Matrix {
        let n = x_scaled.nrows();
        Matrix::from_fn(n, n, |i, j| x_scaled[(i, j)] / (self.d(i) * self.d(j)))
    }
}

/// Applies `dᵢ ← f·dᵢ` to the working copies of `(Â, G, H)`.
fn scale_state(a: &mut Matrix, g: &mut Matrix, h: &mut Matrix, i: usize, f: f64) {
    let n = a.nrows();
    for j in 0..n {
        a[(i, j)] /= f;
        a[(j, i)] *= f;
        g[(i, j)] /= f;
        g[(j, i)] /= f;
        h[(i, j)] *= f;
        h[(j, i)] *= f;
    }
}
