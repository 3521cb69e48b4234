//! The roll the §9.9.3 designs hold in a bend: the steady turns of the bicycle's
//! linearisation about upright straight running, the model the gain schedule is
//! synthesised on.
//!
//! With ẋ_b = A(v) x_b + B(v) u ([`Bicycle::linearise`]) a steady turn of curvature κ has
//! δ̇ = φ̇ = v̇_f = v̇_l = ρ̇ = Ḟ_r = Ḟ_f = 0, ρ = κ v and no lean torque: eight linear
//! equations in [δ, φ, v_l, ρ, F_r, F_f, T_d, T_δ], solved for κ = 1. The roll is
//! linear in the curvature,
//!
//!   φ = c(v) v² κ / g,
//!
//! with c(v) = 1.006 at 6 m/s: the pendulum tan φ = v² κ / g with tan φ replaced by φ,
//! corrected by the gyroscopic moments and the steer geometry. A controller designed on
//! this model holds its roll rather than the nonlinear model's: round the chicane's 10 m
//! bends at 5.975 m/s the closed loop settles at 21.1° (this relation gives 20.97°),
//! where the nonlinear steady turn leans 19.5° ([`super::steady_turn`]), the difference
//! held by about 25 N m of lean torque (docs/bicycle.md). Planning with this relation
//! keeps the closed-loop roll within φ_max.

use super::nonlinear::Bicycle;
use super::tyres::index;
use crate::error::{Error, Result};
use nalgebra::{SMatrix, SVector};

/// c(v) at a list of speeds, interpolated linearly between them (clamped outside).
#[derive(Debug, Clone, PartialEq)]
pub struct DesignLean {
    speeds: Vec<f64>,
    coefficients: Vec<f64>,
    gravity: f64,
}

/// Fixed-point iterations of [`DesignLean::turn_speed`]: c(v) varies slowly (0.68 at
/// 1 m/s, 0.2 % per m/s above 4 m/s), so the iteration contracts, by a factor of 1e-3 or
/// better per step where the plans turn.
const ITERATIONS: usize = 8;

impl DesignLean {
    /// c(v) of `bike` at `speeds` (strictly increasing, positive, at least one).
    pub fn new(bike: &Bicycle, speeds: &[f64]) -> Result<Self> {
        if speeds.is_empty() || speeds.windows(2).any(|w| w[1] <= w[0]) || speeds.iter().any(|&v| !(v > 0.0)) {
            return Err(Error::input(
                "design lean speeds",
                format!("{speeds:?} is not a strictly increasing list of positive speeds"),
                "list the design speeds in increasing order, e.g. [1, 2, …, 10] m/s",
            ));
        }
        let gravity = bike.parameters.whipple.gravity;
        let coefficients =
            speeds.iter().map(|&v| Ok(lean_per_curvature(bike, v)? * gravity / (v * v))).collect::<Result<Vec<_>>>()?;
        Ok(DesignLean { speeds: speeds.to_vec(), coefficients, gravity })
    }

    /// c(v), linear between the tabulated speeds.
    pub fn coefficient(&self, speed: f64) -> f64 {
        let (s, c) = (&self.speeds, &self.coefficients);
        let i = s.partition_point(|&x| x <= speed).clamp(1, s.len().max(2) - 1);
        if s.len() == 1 || speed <= s[0] {
            return c[0];
        }
        if speed >= s[s.len() - 1] {
            return c[c.len() - 1];
        }
        let f = (speed - s[i - 1]) / (s[i] - s[i - 1]);
        c[i - 1] + (c[i] - c[i - 1]) * f
    }

    /// The speed v at which the linearised bicycle's steady turn on radius `radius` (m)
    /// rolls `roll` (rad): v² = g radius roll / c(v), by fixed-point iteration from
    /// c = 1 (infinite for a straight).
    pub fn turn_speed(&self, radius: f64, roll: f64) -> f64 {
        let mut v = (self.gravity * radius * roll).sqrt();
        for _ in 0..ITERATIONS {
            if !v.is_finite() {
                break;
            }
            v = (self.gravity * radius * roll / self.coefficient(v)).sqrt();
        }
        v
    }
}

/// The roll per unit curvature (rad m) of the steady turns of the linearisation about
/// upright straight running at `speed`.
pub fn lean_per_curvature(bike: &Bicycle, speed: f64) -> Result<f64> {
    use index::*;
    let (a, b) = bike.linearise(speed)?;
    let unknowns = [STEER, ROLL, LATERAL_SPEED, YAW_RATE, REAR_FORCE, FRONT_FORCE];
    let rates = [STEER_RATE, ROLL_RATE, FORWARD_SPEED, LATERAL_SPEED, YAW_RATE, REAR_FORCE, FRONT_FORCE];
    let mut m = SMatrix::<f64, 8, 8>::zeros();
    for (r, &i) in rates.iter().enumerate() {
        for (k, &j) in unknowns.iter().enumerate() {
            m[(r, k)] = a[(i, j)];
        }
        m[(r, 6)] = b[(i, 0)];
        m[(r, 7)] = b[(i, 1)];
    }
    // ρ = κ v with κ = 1.
    m[(7, 3)] = 1.0;
    let rhs = SVector::<f64, 8>::from_fn(|r, _| if r == 7 { speed } else { 0.0 });
    let solution = m.lu().solve(&rhs).ok_or_else(|| {
        Error::numerical("linearised steady turn", format!("is singular at {speed} m/s: no steady turn there"))
    })?;
    Ok(solution[1])
}
