//! A first-order condition estimate of the stabilising solution of the DARE (6.1).
//!
//! At the solution the gain K = R̄⁻¹L̄ makes D(·) stationary (the envelope argument of
//! Lemma 6.2, which holds for indefinite R too), so perturbing the data by (δA, δB, δQ,
//! δR, δL) changes X by δX solving the Stein equation
//!
//! δX = Ac'·δX·Ac + δQ + δA'XAc + Ac'XδA − (δB·K)'XAc − Ac'X(δB·K) + K'δR·K − K'δL − δL'K
//!
//! with Ac = A − BK. Its solution operator L⁻¹: C ↦ Σₖ (Ac')ᵏ C Acᵏ is positive, so by
//! the Russo–Dye theorem its 2-norm is attained at the identity: ‖L⁻¹‖₂ = ‖Y‖₂ with
//! Y = Ac'YAc + I, one Stein solve (1/‖Y‖₂ is the separation of the Stein operator, small
//! when a closed-loop eigenvalue nears the unit circle).

use super::dare::{Dare, DareSolution};
use super::solve_stein;
use crate::error::Result;
use crate::linalg::{Matrix, eye, singular_values};

fn norm_2(m: &Matrix) -> Result<f64> {
    Ok(singular_values(m)?.first().copied().unwrap_or(0.0))
}

impl Dare<'_> {
    /// κ with ‖δX‖₂/‖X‖₂ ≤ κ·ε + O(ε²) when every datum moves by at most ε relative to
    /// its own 2-norm: κ = ‖Y‖₂(‖Q‖ + 2‖A‖‖XAc‖ + 2‖B‖‖K‖‖XAc‖ + ‖R‖‖K‖² + 2‖L‖‖K‖)/‖X‖
    /// (module comment). Bounds the true relative condition number from above, and equals
    /// it for scalar equations. `f64::INFINITY` when X = 0 (any change is infinitely large
    /// relative to it).
    pub fn condition_estimate(&self, solution: &DareSolution) -> Result<f64> {
        let n = self.a.nrows();
        let ac = &solution.closed_loop;
        let y = solve_stein(ac, &eye(n), "DARE condition estimate")?.x;
        let x_norm = norm_2(&solution.x)?;
        if x_norm == 0.0 {
            return Ok(f64::INFINITY);
        }
        let xac = norm_2(&(&solution.x * ac))?;
        let k = norm_2(&solution.gain)?;
        let data = norm_2(self.q)?
            + 2.0 * norm_2(self.a)? * xac
            + 2.0 * norm_2(self.b)? * k * xac
            + norm_2(self.r)? * k * k
            + 2.0 * norm_2(self.l)? * k;
        Ok(norm_2(&y)? * data / x_norm)
    }
}
