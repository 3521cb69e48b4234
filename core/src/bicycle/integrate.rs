//! The adaptive Dormand–Prince 5(4) Runge–Kutta method (Dormand & Prince 1980; the
//! coefficients of Hairer, Nørsett & Wanner, *Solving ODEs I*, Table II.5.2), with the
//! fifth-order solution propagated and the step controlled on the embedded
//! fourth-order error estimate.

use crate::error::{Error, Result};

const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
];
/// Fifth-order weights minus the embedded fourth-order ones.
const E: [f64; 7] =
    [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0];

/// Tolerances and step bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Relative and absolute tolerance on each component.
    pub relative: f64,
    pub absolute: f64,
    /// The largest step (s).
    pub max_step: f64,
}

/// Steps taken and rejected by [`integrate`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Statistics {
    pub accepted: usize,
    pub rejected: usize,
}

/// A right-hand side ẏ = f(t, y).
pub type RightHandSide<'a, const N: usize> = dyn FnMut(f64, &[f64; N]) -> Result<[f64; N]> + 'a;

/// Integrates ẏ = f(t, y) from `t0` to `t1` in place, starting with step `*h` and
/// leaving there the step to try next.
pub fn integrate<const N: usize>(
    f: &mut RightHandSide<'_, N>,
    y: &mut [f64; N],
    (t0, t1): (f64, f64),
    h: &mut f64,
    tol: &Tolerance,
    stats: &mut Statistics,
) -> Result<()> {
    let mut t = t0;
    let mut k = [[0.0; N]; 7];
    k[0] = f(t, y)?;
    while t < t1 {
        let wanted = h.min(tol.max_step);
        // Take the rest of the interval when it is within a hair of the wanted step.
        let last = wanted >= (t1 - t) * (1.0 - 1e-9);
        let step = if last { t1 - t } else { wanted };
        for s in 1..7 {
            let mut ys = *y;
            for (i, yi) in ys.iter_mut().enumerate() {
                *yi += step * (0..s).map(|j| A[s][j] * k[j][i]).sum::<f64>();
            }
            k[s] = f(t + C[s] * step, &ys)?;
        }
        let new: [f64; N] = std::array::from_fn(|i| y[i] + step * (0..6).map(|j| A[6][j] * k[j][i]).sum::<f64>());
        let error = (0..N)
            .map(|i| {
                let e = step * (0..7).map(|j| E[j] * k[j][i]).sum::<f64>();
                let scale = tol.absolute + tol.relative * y[i].abs().max(new[i].abs());
                (e / scale).powi(2)
            })
            .sum::<f64>()
            / N as f64;
        let error = error.sqrt();
        if !error.is_finite() {
            return Err(Error::NonFinite { what: "bicycle state (the integration diverged)".into() });
        }
        let proposal = step * (0.9 * error.max(1e-10).powf(-0.2)).clamp(0.2, 5.0);
        if error <= 1.0 {
            t = if last { t1 } else { t + step };
            *y = new;
            k[0] = k[6];
            stats.accepted += 1;
            // A step cut short to end the interval says nothing about the next one.
            *h = if last { h.max(proposal) } else { proposal };
        } else {
            stats.rejected += 1;
            *h = proposal;
        }
        if *h < 1e-12 {
            return Err(Error::numerical(
                "bicycle integration",
                "the step fell below 1e-12 s; the motion is too violent to follow",
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The harmonic oscillator over ten periods against cos t, sin t.
    #[test]
    fn follows_the_harmonic_oscillator() {
        let mut y = [1.0, 0.0];
        let (mut h, mut stats) = (0.1, Statistics::default());
        let tol = Tolerance { relative: 1e-10, absolute: 1e-12, max_step: 1.0 };
        let t1 = 20.0 * std::f64::consts::PI;
        integrate(&mut |_, y: &[f64; 2]| Ok([y[1], -y[0]]), &mut y, (0.0, t1), &mut h, &tol, &mut stats).unwrap();
        assert!((y[0] - 1.0).abs() < 1e-8 && y[1].abs() < 1e-8, "{y:?} after {stats:?}");
    }
}
