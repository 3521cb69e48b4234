//! The Stein equation `X = A'XA + Q` (the discrete Lyapunov equation of the thesis'
//! eq. (2)), by squared Smith iteration.

use crate::error::{Error, Result, RiccatiFailure};
use crate::linalg::{max_abs, norm_fro, spectral_radius, Matrix};

/// A checked solution of `X = A'XA + Q`.
#[derive(Debug, Clone)]
pub struct SteinSolution {
    pub x: Matrix,
    /// ‖A'XA + Q − X‖_F / (‖A'XA‖_F + ‖Q‖_F + ‖X‖_F).
    pub relative_residual: f64,
    pub iterations: usize,
}

const MAX_SQUARINGS: usize = 64;

/// Solves `X = A'XA + Q` for stable `A` by the squared Smith iteration
/// `X ← X + Aₖ'XAₖ, Aₖ₊₁ = Aₖ²`, which sums `Σ (A')ʲ Q Aʲ` in ⌈log₂⌉ steps.
/// `equation` names the equation in errors.
pub fn solve_stein(a: &Matrix, q: &Matrix, equation: &str) -> Result<SteinSolution> {
    let rho = spectral_radius(a)?;
    if rho >= 1.0 {
        return Err(Error::riccati(
            format!("{equation} (Stein equation)"),
            RiccatiFailure::NotStabilising { spectral_radius: rho },
        ));
    }
    let mut x = q.clone();
    let mut ak = a.clone();
    let mut iterations = 0;
    while max_abs(&ak) > 0.0 {
        if iterations == MAX_SQUARINGS {
            return Err(Error::riccati(
                format!("{equation} (Stein equation)"),
                RiccatiFailure::NotConverged { iterations, residual: max_abs(&ak) },
            ));
        }
        iterations += 1;
        let term = ak.transpose() * &x * &ak;
        let small = norm_fro(&term) <= 1e-17 * norm_fro(&x);
        x = x + term;
        if small {
            break;
        }
        ak = &ak * &ak;
    }
    let axa = a.transpose() * &x * a;
    let res = &axa + q - &x;
    let scale = (norm_fro(&axa) + norm_fro(q) + norm_fro(&x)).max(f64::MIN_POSITIVE);
    Ok(SteinSolution { relative_residual: norm_fro(&res) / scale, x, iterations })
}
