//! Coasting: the uncontrolled nonlinear Whipple bicycle (no torques, no dissipation)
//! from a perturbed upright state, `preview bicycle coast`.
//!
//! The state is y = [φ, δ, φ̇, δ̇, v_f]: the motion does not depend on the position, the
//! yaw or the wheel angles (flat ground, round wheels), the pitch is solved from the
//! contact constraint at every evaluation and the other speeds from the rolling
//! constraints, so the constraints hold to rounding throughout. The integrator is the
//! adaptive Dormand–Prince 5(4) of [`super::integrate`] at relative and absolute
//! tolerances 1e-11; the total energy, which the rolling constraints do not change,
//! measures its error.

use super::integrate::{Statistics, Tolerance, integrate};
use super::motion::{Contact, Dynamics, Loads, Solution};
use super::multibody::{DOF, Geometry, index};
use super::parameters::WhippleParameters;
use crate::error::{Error, Result};
use serde::Serialize;

/// Output sample rate (Hz).
pub const SAMPLE_RATE: f64 = 100.0;
/// Roll beyond which the bicycle has fallen (a real frame would touch the ground).
pub const FALLEN_DEG: f64 = 60.0;
/// The longest coast the command simulates (s).
pub const MAX_DURATION: f64 = 600.0;

/// The integrator's tolerances.
pub const TOLERANCE: Tolerance = Tolerance { relative: 1e-11, absolute: 1e-11, max_step: 0.01 };

/// A coasting run, sampled at [`SAMPLE_RATE`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Coast {
    pub t: Vec<f64>,
    pub roll_deg: Vec<f64>,
    pub steer_deg: Vec<f64>,
    /// Forward speed of the rear contact v_f (m/s).
    pub speed: Vec<f64>,
    /// Kinetic plus gravitational energy (J).
    pub energy: Vec<f64>,
    /// Whether the roll passed [`FALLEN_DEG`] (the run stops there).
    pub fallen: bool,
    /// max |E(t) − E(0)| (J).
    pub energy_drift: f64,
    /// The largest constraint residual met (m or m/s).
    pub max_constraint_residual: f64,
    pub integrator: String,
    pub steps: usize,
}

/// The initial condition and length of a coast.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Start {
    pub speed: f64,
    pub roll_deg: f64,
    pub steer_deg: f64,
    pub duration: f64,
}

impl Start {
    fn validate(&self) -> Result<()> {
        let checks = [
            ("speed", self.speed, self.speed >= 0.0, "give a forward speed of 0 m/s or more, e.g. --speed 5"),
            ("roll", self.roll_deg, self.roll_deg.abs() < FALLEN_DEG, "give a roll angle within ±60°, e.g. --roll 1"),
            ("steer", self.steer_deg, self.steer_deg.abs() < 60.0, "give a steer angle within ±60°"),
            (
                "duration",
                self.duration,
                self.duration > 0.0 && self.duration <= MAX_DURATION,
                "give a duration in seconds above 0 and at most 600, e.g. --duration 10",
            ),
        ];
        for (field, value, ok, fix) in checks {
            if !(value.is_finite() && ok) {
                return Err(Error::input(field, format!("{value} is out of range"), fix));
            }
        }
        Ok(())
    }
}

/// The rigid-wheel bicycle and a right-hand side for the coasting state.
pub struct Coaster {
    pub dynamics: Dynamics,
    pitch_guess: f64,
}

impl Coaster {
    pub fn new(p: &WhippleParameters) -> Result<Self> {
        p.validate()?;
        Ok(Coaster { dynamics: Dynamics::new(Geometry::new(p), Contact::rigid()), pitch_guess: 0.0 })
    }

    /// The solved bicycle at y = [φ, δ, φ̇, δ̇, v_f] under `loads`.
    pub fn solve(&mut self, y: &[f64; 5], loads: &Loads) -> Result<Solution> {
        let mut q = [0.0; DOF];
        q[index::ROLL] = y[0];
        q[index::STEER] = y[1];
        q[index::PITCH] = self.pitch_guess;
        let s = self.dynamics.solve(&q, &[y[4], y[2], y[3]], loads)?;
        self.pitch_guess = s.q[index::PITCH];
        Ok(s)
    }

    /// ẏ with no torques.
    pub fn derivative(&mut self, y: &[f64; 5]) -> Result<[f64; 5]> {
        let s = self.solve(y, &Loads::default())?;
        Ok([s.u[index::ROLL], s.u[index::STEER], s.ud[index::ROLL], s.ud[index::STEER], s.ud[index::FORWARD]])
    }
}

/// Coasts the bicycle of `p` from `start` (rates zero).
pub fn coast(p: &WhippleParameters, start: &Start) -> Result<Coast> {
    start.validate()?;
    let mut coaster = Coaster::new(p)?;
    let mut y = [start.roll_deg.to_radians(), start.steer_deg.to_radians(), 0.0, 0.0, start.speed];
    let mut out = Coast {
        t: vec![],
        roll_deg: vec![],
        steer_deg: vec![],
        speed: vec![],
        energy: vec![],
        fallen: false,
        energy_drift: 0.0,
        max_constraint_residual: 0.0,
        integrator: format!(
            "adaptive Dormand–Prince 5(4), relative and absolute tolerance {:e}, steps ≤ {} s",
            TOLERANCE.relative, TOLERANCE.max_step
        ),
        steps: 0,
    };
    let samples = (start.duration * SAMPLE_RATE).round() as usize;
    let (mut h, mut stats) = (1e-3, Statistics::default());
    for k in 0..=samples {
        let t = k as f64 / SAMPLE_RATE;
        if k > 0 {
            let mut f = |_t: f64, y: &[f64; 5]| coaster.derivative(y);
            integrate(&mut f, &mut y, ((k - 1) as f64 / SAMPLE_RATE, t), &mut h, &TOLERANCE, &mut stats)?;
        }
        let s = coaster.solve(&y, &Loads::default())?;
        out.t.push(t);
        out.roll_deg.push(y[0].to_degrees());
        out.steer_deg.push(y[1].to_degrees());
        out.speed.push(y[4]);
        out.energy.push(s.energy);
        out.energy_drift = out.energy_drift.max((s.energy - out.energy[0]).abs());
        out.max_constraint_residual = out.max_constraint_residual.max(s.residual);
        if y[0].to_degrees().abs() > FALLEN_DEG {
            out.fallen = true;
            break;
        }
    }
    out.steps = stats.accepted;
    Ok(out)
}
