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

use super::dare::{Dare, DareSolution, Diagnostics};
use super::solve_stein;
use crate::error::Result;
use crate::linalg::{Matrix, eye, singular_values};

fn norm_2(m: &Matrix) -> Result<f64> {
    Ok(singular_values(m)?.first().copied().unwrap_or(0.0))
}

impl Dare<'_> {
    /// κ with ‖δX‖₂/‖X‖₂ ≤ κ·ε + O(ε²) when every datum moves by at most ε relative to
    /// its own 2-norm: κ = ‖Y‖₂(‖Q‖ + 2‖A‖‖XAc‖ + 2‖B‖‖K‖‖XAc‖ + ‖R‖‖K‖² + 2‖L‖‖K‖)/‖X‖
    /// (module comment), in the state coordinates the solver balanced the equation in
    /// (`x = D·x̃`, exact powers of two). There a datum's normwise perturbation is close
    /// to an entrywise one, which is what the solver's rounding is; in the caller's
    /// coordinates of a badly scaled plant the normwise κ is dominated by entries no
    /// rounding can reach (1e27 for the rig's order-26 H2 estimation DARE). Bounds the
    /// true relative condition number from above, and equals it for scalar equations.
    /// `f64::INFINITY` when X = 0 (any change is infinitely large relative to it).
    pub fn condition_estimate(&self, solution: &DareSolution) -> Result<f64> {
        let s = &solution.scaling;
        let (a, b, q, l) = s.scale_data(self.a, self.b, self.q, self.l);
        let x = s.scale_solution(&solution.x);
        let ac = s.scale_state_map(&solution.closed_loop);
        let gain = s.scale_reading(&solution.gain);
        let y = solve_stein(&ac, &eye(a.nrows()), "DARE condition estimate")?.x;
        let x_norm = norm_2(&x)?;
        if x_norm == 0.0 {
            return Ok(f64::INFINITY);
        }
        let xac = norm_2(&(&x * &ac))?;
        let k = norm_2(&gain)?;
        let data = norm_2(&q)?
            + 2.0 * norm_2(&a)? * xac
            + 2.0 * norm_2(&b)? * k * xac
            + norm_2(self.r)? * k * k
            + 2.0 * norm_2(&l)? * k;
        Ok(norm_2(&y)? * data / x_norm)
    }
}

/// One solved equation as a synthesis reports it: which equation, its order, the
/// solver's [`Diagnostics`], and (on request, [`SolutionReport::condition_estimate`]) κ.
/// It keeps a copy of the equation and its solution, O(n²), so that the estimate's
/// Stein solve is paid only by a caller that prints it, not by every synthesis.
#[derive(Debug, Clone)]
pub struct SolutionReport {
    pub equation: String,
    pub order: usize,
    pub diagnostics: Diagnostics,
    data: [Matrix; 5],
    solution: DareSolution,
}

impl SolutionReport {
    /// [`Dare::condition_estimate`] of the solution; `None` when X = 0 (no relative
    /// change is defined) or when the estimate's Stein equation cannot be solved
    /// accurately (a closed-loop eigenvalue next to the unit circle, where κ is very
    /// large).
    pub fn condition_estimate(&self) -> Option<f64> {
        let [a, b, q, r, l] = &self.data;
        let dare = Dare { a, b, q, r, l };
        dare.condition_estimate(&self.solution).ok().filter(|k| k.is_finite())
    }
}

impl Dare<'_> {
    /// The report of `solution`, a solution of this equation, named `equation`.
    pub fn report(&self, equation: &str, solution: &DareSolution) -> SolutionReport {
        SolutionReport {
            equation: equation.to_string(),
            order: self.a.nrows(),
            diagnostics: solution.diagnostics,
            data: [self.a.clone(), self.b.clone(), self.q.clone(), self.r.clone(), self.l.clone()],
            solution: solution.clone(),
        }
    }
}
