//! Discrete algebraic Riccati equations and Stein (discrete Lyapunov) equations.
//!
//! The DARE is written as in the thesis (Preliminaries, eq. 6.1):
//!
//! ```text
//! X = D(A, B, Q, R, L; X) = A'XA + Q − L̄'R̄⁻¹L̄,   R̄ = R + B'XB,   L̄ = L + B'XA,
//! ```
//!
//! with `L` of size m×n (the transpose of MATLAB's `S`). The same solver covers the H2
//! form (R > 0) and the H∞ form (R indefinite), and the filtering DARE (6.74) by duality.
//! Every solution comes back with its [`Diagnostics`]: callers never receive an unchecked
//! solution.

mod stein;

pub use stein::{solve_stein, SteinSolution};

use crate::error::{Error, Result, RiccatiFailure};
use crate::linalg::{eye, max_abs, norm_fro, spectral_radius, symmetrize, transpose, Lu, Matrix};

/// The data `(A, B, Q, R, L)` of the DARE `X = D(A, B, Q, R, L; X)`.
#[derive(Debug, Clone, Copy)]
pub struct Dare<'a> {
    pub a: &'a Matrix,
    pub b: &'a Matrix,
    pub q: &'a Matrix,
    pub r: &'a Matrix,
    pub l: &'a Matrix,
}

/// How well a returned solution satisfies its equation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Diagnostics {
    /// ‖D(X) − X‖_F divided by the size of the terms of the equation.
    pub relative_residual: f64,
    /// Spectral radius of the closed-loop matrix; below 1 for a stabilising solution.
    pub spectral_radius: f64,
    /// Iterations of the main solver.
    pub iterations: usize,
    /// Newton refinement steps taken after it.
    pub refinement_steps: usize,
}

/// A checked stabilising solution of a DARE.
#[derive(Debug, Clone)]
pub struct DareSolution {
    /// The stabilising solution X (symmetric).
    pub x: Matrix,
    /// R̄ = R + B'XB.
    pub r_bar: Matrix,
    /// L̄ = L + B'XA.
    pub l_bar: Matrix,
    /// The gain R̄⁻¹L̄, so that the closed loop is A − B·gain.
    pub gain: Matrix,
    /// Ac(A, B, R, L; X) = A − B R̄⁻¹ L̄.
    pub closed_loop: Matrix,
    pub diagnostics: Diagnostics,
}

impl DareSolution {
    /// The H∞ feasibility quantity ∇ = R̄₁ − R̄₂'R̄₃⁻¹R̄₂ of eq. (6.4), where R̄ is
    /// partitioned after its first `l` rows and columns (the disturbance channels).
    pub fn nabla(&self, l: usize) -> Result<Matrix> {
        let k = self.r_bar.nrows();
        let r1 = crate::linalg::sub(&self.r_bar, 0, 0, l, l);
        let r2 = crate::linalg::sub(&self.r_bar, l, 0, k - l, l);
        let r3 = crate::linalg::sub(&self.r_bar, l, l, k - l, k - l);
        let r3_inv_r2 = Lu::new(&r3, "R̄₃ in the feasibility test (6.4)")?.solve(&r2);
        let mut nabla = r1 - r2.transpose() * r3_inv_r2;
        symmetrize(&mut nabla);
        Ok(nabla)
    }
}

/// Relative residual above which a solution is rejected.
const RESIDUAL_TOLERANCE: f64 = 1e-8;
/// Closed-loop spectral radius at or above which a solution is not stabilising.
const STABILITY_MARGIN: f64 = 1.0 - 1e-10;
const MAX_DOUBLING_STEPS: usize = 100;
const MAX_NEWTON_STEPS: usize = 4;

impl<'a> Dare<'a> {
    /// Checks the shapes and finiteness of the data; `equation` names the equation in
    /// errors.
    fn validate(&self, equation: &str) -> Result<()> {
        let (n, m) = (self.a.nrows(), self.b.ncols());
        let shapes = [
            ("A", self.a, n, n),
            ("B", self.b, n, m),
            ("Q", self.q, n, n),
            ("R", self.r, m, m),
            ("L", self.l, m, n),
        ];
        for (name, mat, r, c) in shapes {
            if mat.nrows() != r || mat.ncols() != c {
                return Err(Error::dimension(
                    format!("{equation}: {name}"),
                    format!("{r}×{c}"),
                    format!("{}×{}", mat.nrows(), mat.ncols()),
                    "this is an internal inconsistency; please report it with the design",
                ));
            }
            crate::linalg::ensure_finite(mat, &format!("{equation}: {name}"))?;
        }
        Ok(())
    }

    /// `(R̄, L̄)` at `x`.
    fn bars(&self, x: &Matrix) -> (Matrix, Matrix) {
        let xb = x * self.b;
        let r_bar = self.r + self.b.transpose() * &xb;
        let l_bar = self.l + xb.transpose() * self.a;
        (r_bar, l_bar)
    }

    /// `D(X) − X`, with the size of its terms for a relative measure.
    fn residual(&self, x: &Matrix, r_bar: &Matrix, gain: &Matrix) -> (Matrix, f64) {
        let axa = self.a.transpose() * x * self.a;
        let lrl = self.l_bar_transpose_gain(x, gain);
        let res = &axa + self.q - &lrl - x;
        let scale = norm_fro(&axa) + norm_fro(self.q) + norm_fro(&lrl) + norm_fro(x);
        let _ = r_bar;
        (res, scale.max(f64::MIN_POSITIVE))
    }

    fn l_bar_transpose_gain(&self, x: &Matrix, gain: &Matrix) -> Matrix {
        let l_bar = self.l + (x * self.b).transpose() * self.a;
        l_bar.transpose() * gain
    }

    /// Solves for the stabilising solution by the structure-preserving doubling
    /// algorithm on `(A − BR⁻¹L, BR⁻¹B', Q − L'R⁻¹L)`, refines it by Newton steps
    /// (each a Stein equation in the closed loop), and checks residual and stability.
    /// `equation` names the equation in errors, e.g. `"H2 control DARE"`.
    pub fn solve(&self, equation: &str) -> Result<DareSolution> {
        self.validate(equation)?;
        let fail = |failure| Error::riccati(equation, failure);
        let r_lu = Lu::new(self.r, &format!("{equation}: R"))?;
        let r_inv_l = r_lu.solve(self.l);
        let r_inv_bt = r_lu.solve(&transpose(self.b));
        let mut ak = self.a - self.b * &r_inv_l;
        let mut gk = self.b * &r_inv_bt;
        let mut hk = self.q - self.l.transpose() * &r_inv_l;
        symmetrize(&mut gk);
        symmetrize(&mut hk);
        let n = self.a.nrows();
        let mut iterations = 0;
        loop {
            if iterations == MAX_DOUBLING_STEPS {
                return Err(fail(RiccatiFailure::NotConverged { iterations, residual: max_abs(&ak) }));
            }
            iterations += 1;
            let w = eye(n) + &gk * &hk;
            let w_lu = Lu::new(&w, "I + G·H").map_err(|e| {
                fail(RiccatiFailure::Breakdown { detail: format!("{e} (the pencil is not disconjugate)") })
            })?;
            let w_inv_a = w_lu.solve(&ak);
            let w_inv_g = w_lu.solve(&gk);
            let h_next = &hk + ak.transpose() * &hk * &w_inv_a;
            let g_next = &gk + &ak * w_inv_g * ak.transpose();
            ak = &ak * w_inv_a;
            let change = norm_fro(&(&h_next - &hk));
            hk = h_next;
            gk = g_next;
            symmetrize(&mut hk);
            symmetrize(&mut gk);
            if !crate::linalg::is_finite(&hk) {
                return Err(fail(RiccatiFailure::Breakdown { detail: "non-finite iterate".into() }));
            }
            if change <= 1e-14 * norm_fro(&hk).max(1.0) || max_abs(&ak) < 1e-300 {
                break;
            }
        }
        self.refine_and_check(hk, iterations, equation)
    }

    /// Newton refinement followed by the residual and stability checks.
    fn refine_and_check(&self, mut x: Matrix, iterations: usize, equation: &str) -> Result<DareSolution> {
        let fail = |failure| Error::riccati(equation, failure);
        let mut refinement_steps = 0;
        loop {
            let (r_bar, l_bar) = self.bars(&x);
            let gain = Lu::new(&r_bar, &format!("{equation}: R + B'XB"))
                .map_err(|e| fail(RiccatiFailure::Breakdown { detail: e.to_string() }))?
                .solve(&l_bar);
            let closed_loop = self.a - self.b * &gain;
            let (res, scale) = self.residual(&x, &r_bar, &gain);
            let relative_residual = norm_fro(&res) / scale;
            let rho = spectral_radius(&closed_loop)?;
            let done = relative_residual < 1e-14 || refinement_steps == MAX_NEWTON_STEPS || rho >= 1.0;
            if done {
                if rho >= STABILITY_MARGIN {
                    return Err(fail(RiccatiFailure::NotStabilising { spectral_radius: rho }));
                }
                if relative_residual > RESIDUAL_TOLERANCE {
                    return Err(fail(RiccatiFailure::Inaccurate { relative_residual }));
                }
                let diagnostics = Diagnostics { relative_residual, spectral_radius: rho, iterations, refinement_steps };
                return Ok(DareSolution { x, r_bar, l_bar, gain, closed_loop, diagnostics });
            }
            // Newton step: Ac'ΔAc − Δ + (D(X) − X) = 0.
            let delta = solve_stein(&closed_loop, &res, equation)?.x;
            x = x + delta;
            symmetrize(&mut x);
            refinement_steps += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::{from_row_slice, zeros};

    #[test]
    fn scalar_dare_matches_closed_form() {
        // x = 4x + 1 − 4x²/(1 + x)  ⇔  x² − 4x − 1 = 0, stabilising root 2 + √5.
        let (a, b, q, r, l) = (
            from_row_slice(1, 1, &[2.0]),
            from_row_slice(1, 1, &[1.0]),
            from_row_slice(1, 1, &[1.0]),
            from_row_slice(1, 1, &[1.0]),
            zeros(1, 1),
        );
        let sol = Dare { a: &a, b: &b, q: &q, r: &r, l: &l }.solve("test").unwrap();
        assert!((sol.x[(0, 0)] - (2.0 + 5f64.sqrt())).abs() < 1e-12, "{}", sol.x[(0, 0)]);
        assert!(sol.diagnostics.spectral_radius < 1.0);
    }
}
