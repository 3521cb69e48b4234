//! Numerical linearisation of the nonlinear bicycle about upright straight running:
//! Richardson-extrapolated central differences (error O(h⁴); h = 1e-3 leaves about
//! 1e-11 of truncation and rounding together), and differences of one unit for the
//! inputs, in which the accelerations are affine.

use super::coast::Coaster;
use super::motion::Loads;
use super::parameters::WhippleParameters;
use super::whipple::WhippleMatrices;
use crate::error::Result;
use nalgebra::{Matrix2, SMatrix, SVector};

/// The difference step.
const STEP: f64 = 1e-3;

/// ∂f/∂x_j at x by central differences at h and h/2, extrapolated.
pub fn derivative<const N: usize, const M: usize>(
    f: &mut dyn FnMut(&SVector<f64, N>) -> Result<SVector<f64, M>>,
    x: &SVector<f64, N>,
    j: usize,
) -> Result<SVector<f64, M>> {
    let mut central = |h: f64| -> Result<SVector<f64, M>> {
        let (mut plus, mut minus) = (*x, *x);
        plus[j] += h;
        minus[j] -= h;
        Ok((f(&plus)? - f(&minus)?) / (2.0 * h))
    };
    let (coarse, fine) = (central(STEP)?, central(STEP / 2.0)?);
    Ok((fine * 4.0 - coarse) / 3.0)
}

/// The Jacobian of f at x, column by column.
pub fn jacobian<const N: usize, const M: usize>(
    f: &mut dyn FnMut(&SVector<f64, N>) -> Result<SVector<f64, M>>,
    x: &SVector<f64, N>,
) -> Result<SMatrix<f64, M, N>> {
    let mut out = SMatrix::<f64, M, N>::zeros();
    for j in 0..N {
        out.set_column(j, &derivative(f, x, j)?);
    }
    Ok(out)
}

/// M, C1 and K = gK0 + v²K2 of the nonlinear Whipple bicycle linearised at speed v:
/// M⁻¹ from unit lean and steer torques, then −M times the Jacobians of [φ̈, δ̈] in
/// [φ, δ] (K) and in [φ̇, δ̇] (v C1).
pub fn whipple_at(p: &WhippleParameters, speed: f64) -> Result<(Matrix2<f64>, Matrix2<f64>, Matrix2<f64>)> {
    let mut coaster = Coaster::new(p)?;
    let mut accel = |x: &SVector<f64, 4>, torques: [f64; 2]| -> Result<SVector<f64, 2>> {
        let loads = Loads { torques: [0.0, torques[1], torques[0]], side_forces: [0.0; 2] };
        let y = [x[0], x[1], x[2], x[3], speed];
        let s = coaster.solve(&y, &loads)?;
        use super::multibody::index::{ROLL, STEER};
        Ok(SVector::<f64, 2>::new(s.ud[ROLL], s.ud[STEER]))
    };
    let trim = SVector::<f64, 4>::zeros();
    let base = accel(&trim, [0.0, 0.0])?;
    let m_inv = Matrix2::from_columns(&[accel(&trim, [1.0, 0.0])? - base, accel(&trim, [0.0, 1.0])? - base]);
    let m = m_inv.try_inverse().ok_or_else(|| crate::error::Error::numerical("linearised M", "is singular"))?;
    let a = jacobian(&mut |x: &SVector<f64, 4>| accel(x, [0.0, 0.0]), &trim)?;
    let k = -m * a.fixed_view::<2, 2>(0, 0);
    let c = -m * a.fixed_view::<2, 2>(0, 2);
    let c1 = if speed > 0.0 { c / speed } else { Matrix2::zeros() };
    Ok((m, c1, k))
}

/// The benchmark's M, C1, K0, K2 recovered from the nonlinear model: K0 from the
/// stiffness at v = 0, K2 and C1 at v = 1 m/s.
pub fn whipple_matrices(p: &WhippleParameters) -> Result<WhippleMatrices> {
    let (m, _, k_rest) = whipple_at(p, 0.0)?;
    let (_, c1, k_one) = whipple_at(p, 1.0)?;
    Ok(WhippleMatrices { m, c1, k0: k_rest / p.gravity, k2: k_one - k_rest, gravity: p.gravity })
}
