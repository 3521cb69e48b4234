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

    /// Balances the doubling data `(Â, G, H)` by Osborne-type sweeps: for each state `i`
    /// the 1-norm of the entries of `T⁻¹[Â G; H Â']T` that depend on `dᵢ`,
    ///
    /// ```text
    /// φ(f) = c₁f + c₂/f + c₃f² + c₄/f²,   dᵢ ← f·dᵢ,
    /// ```
    ///
    /// (c₁: column `i` of `Â` and row `i` of `H` off the diagonal; c₂: row `i` of `Â` and
    /// of `G` off the diagonal; c₃ = |Hᵢᵢ|, c₄ = |Gᵢᵢ|) is minimised over powers of two
    /// (φ is convex in log f), and the step is taken if it lowers φ by 5 %. Scale factors
    /// stay within `2^±300`.
    pub(super) fn balance(a_hat: &Matrix, g: &Matrix, h: &Matrix) -> Self {
        let n = a_hat.nrows();
        let (mut a, mut g, mut h) = (a_hat.clone(), g.clone(), h.clone());
        let mut exponents = vec![0i32; n];
        for _ in 0..MAX_SWEEPS {
            let mut changed = false;
            for i in 0..n {
                let off = |m: &Matrix, row: bool| -> f64 {
                    (0..n).filter(|&j| j != i).map(|j| if row { m[(i, j)].abs() } else { m[(j, i)].abs() }).sum()
                };
                let c =
                    [off(&a, false) + off(&h, true), off(&a, true) + off(&g, true), h[(i, i)].abs(), g[(i, i)].abs()];
                // Nothing grows (or nothing shrinks) with dᵢ: φ has no minimum, leave dᵢ.
                if c[0] + c[2] == 0.0 || c[1] + c[3] == 0.0 || !c.iter().all(|v| v.is_finite()) {
                    continue;
                }
                let range = (-MAX_LOG2_SCALE - exponents[i], MAX_LOG2_SCALE - exponents[i]);
                let e = best_exponent(c, range);
                if e == 0 || cost(c, e) >= 0.95 * cost(c, 0) {
                    continue;
                }
                scale_state(&mut a, &mut g, &mut h, i, f64::exp2(e as f64));
                exponents[i] += e;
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
    pub(super) fn scale_data(
        &self,
        a: &Matrix,
        b: &Matrix,
        q: &Matrix,
        l: &Matrix,
    ) -> (Matrix, Matrix, Matrix, Matrix) {
        let b_s = Matrix::from_fn(b.nrows(), b.ncols(), |i, j| b[(i, j)] / self.d(i));
        (self.scale_state_map(a), b_s, self.scale_solution(q), self.scale_reading(l))
    }

    /// `D⁻¹ M D`: a map of the state (a closed loop) in the scaled coordinates.
    pub(super) fn scale_state_map(&self, m: &Matrix) -> Matrix {
        Matrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)] * self.d(j) / self.d(i))
    }

    /// `M D`: a matrix reading the state (a gain) in the scaled coordinates.
    pub(super) fn scale_reading(&self, m: &Matrix) -> Matrix {
        Matrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)] * self.d(j))
    }

    /// `X̃ = D X D`, the inverse of [`StateScaling::unscale_solution`].
    pub(super) fn scale_solution(&self, x: &Matrix) -> Matrix {
        let n = x.nrows();
        Matrix::from_fn(n, n, |i, j| x[(i, j)] * self.d(i) * self.d(j))
    }

    /// `X = D⁻¹ X̃ D⁻¹`.
    pub(super) fn unscale_solution(&self, x_scaled: &Matrix) -> Matrix {
        let n = x_scaled.nrows();
        Matrix::from_fn(n, n, |i, j| x_scaled[(i, j)] / (self.d(i) * self.d(j)))
    }
}

/// φ(2^e) = c₁2^e + c₂2^−e + c₃4^e + c₄4^−e.
fn cost(c: [f64; 4], e: i32) -> f64 {
    let f = f64::exp2(e as f64);
    c[0] * f + c[1] / f + c[2] * f * f + c[3] / (f * f)
}

/// The integer exponent in `range` minimising the convex φ(2^e): bisection on the sign of
/// dφ/de ∝ c₁f − c₂/f + 2c₃f² − 2c₄/f², then the better of the two neighbours.
fn best_exponent(c: [f64; 4], (lo, hi): (i32, i32)) -> i32 {
    let slope = |e: f64| {
        let f = f64::exp2(e);
        let s = c[0] * f - c[1] / f + 2.0 * c[2] * f * f - 2.0 * c[3] / (f * f);
        if s.is_nan() { 0.0 } else { s }
    };
    let (mut lo_f, mut hi_f) = (lo as f64, hi as f64);
    for _ in 0..40 {
        let mid = 0.5 * (lo_f + hi_f);
        if slope(mid) > 0.0 { hi_f = mid } else { lo_f = mid }
    }
    let below = (lo_f.floor() as i32).clamp(lo, hi);
    let above = (below + 1).min(hi);
    if cost(c, above) < cost(c, below) { above } else { below }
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
