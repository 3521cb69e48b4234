//! The simulation bicycle of §9.9 as a vehicle of the class (9.3)–(9.5): the nonlinear
//! multibody Whipple bicycle of [`super::motion`] with the lateral no-slip constraints
//! replaced by the relaxed side forces of App. C, eqs. (C.1)–(C.2),
//!
//!   (σ/|v|) Ḟ + F = N (C_c γ − C_s v_y/|v|),
//!
//! evaluated nonlinearly: v_y the lateral velocity of the wheel's material contact point,
//! γ the wheel plane's camber, |v| the wheel centre's speed along its rolling direction
//! and N the normal load the multibody model carries at that instant (the constraint
//! force of the front contact and the vertical momentum balance for the rear). The law
//! is used multiplied through by |v|/σ, so it stays finite as v → 0.
//!
//! The state is that of [`super::tyres`], x_b = [δ, δ̇, φ̇, φ, v_f, v_l, ρ, F_r, F_f]: the
//! pitch is solved from the contact constraint at each evaluation, the wheel rates from
//! the longitudinal rolling constraints, and position, yaw and wheel angles do not enter
//! the dynamics. Inputs u = [T_d, T_δ, T_φ]. About straight running the linearisation is
//! that of [`TyreModel::linearise`] (`core/tests/bicycle_multibody.rs`).

use super::motion::{Contact, Dynamics, Loads, Solution};
use super::multibody::{self, DOF, Geometry};
use super::parameters::BicycleParameters;
use super::tyres::{INPUTS, Input, STATES, State, index};
use crate::error::{Error, Result};
use crate::vehicle::{Trim, VehicleModel};
use nalgebra::{DMatrix, DVector};
use std::cell::Cell;

/// Roll beyond which the bicycle has fallen over (60°).
const FALLEN: f64 = 60.0 * std::f64::consts::PI / 180.0;

/// The relaxed-tyre multibody bicycle, x_b = [δ, δ̇, φ̇, φ, v_f, v_l, ρ, F_r, F_f],
/// u = [T_d, T_δ, T_φ].
#[derive(Debug, Clone, PartialEq)]
pub struct Bicycle {
    pub dynamics: Dynamics,
    /// The parameters it was built from.
    pub parameters: BicycleParameters,
    /// The tyres' [σ, C_s, C_c], rear then front.
    pub tyres: [[f64; 3]; 2],
    /// The last pitch solved: Newton's starting point for the next evaluation.
    pitch_guess: Cell<f64>,
}

impl Bicycle {
    /// The bicycle with the given parameters.
    pub fn new(parameters: &BicycleParameters) -> Result<Self> {
        parameters.validate()?;
        let tyre = |y: &super::parameters::Tyre| [y.relaxation_length, y.cornering, y.camber];
        Ok(Bicycle {
            dynamics: Dynamics::new(Geometry::new(&parameters.whipple), Contact::relaxed()),
            parameters: *parameters,
            tyres: [tyre(&parameters.rear_tyre), tyre(&parameters.front_tyre)],
            pitch_guess: Cell::new(0.0),
        })
    }

    /// The thesis' bicycle ([`BicycleParameters::thesis`]).
    pub fn thesis() -> Self {
        Bicycle::new(&BicycleParameters::thesis()).expect("the thesis parameters are valid")
    }

    /// The solved multibody state at x_b under u.
    pub fn solve(&self, x: &State, u: &Input) -> Result<Solution> {
        if !(x.iter().chain(u.iter()).all(|v| v.is_finite())) {
            return Err(Error::NonFinite {
                what: "bicycle state or input (the simulation diverged; the controller does not hold this manoeuvre)"
                    .into(),
            });
        }
        if x[index::ROLL].abs() > FALLEN {
            return Err(Error::numerical(
                "bicycle simulation",
                format!(
                    "roll reached {:.0}°: the bicycle fell over (the closed loop diverged); the controller does not hold this manoeuvre — check the weights and the time plan",
                    x[index::ROLL].to_degrees()
                ),
            ));
        }
        let mut q = [0.0; DOF];
        q[multibody::index::ROLL] = x[index::ROLL];
        q[multibody::index::STEER] = x[index::STEER];
        q[multibody::index::PITCH] = self.pitch_guess.get();
        let speeds = [
            x[index::FORWARD_SPEED],
            x[index::LATERAL_SPEED],
            x[index::YAW_RATE],
            x[index::ROLL_RATE],
            x[index::STEER_RATE],
        ];
        let loads = Loads { torques: [u[0], u[1], u[2]], side_forces: [x[index::REAR_FORCE], x[index::FRONT_FORCE]] };
        let s = self.dynamics.solve(&q, &speeds, &loads)?;
        self.pitch_guess.set(s.q[multibody::index::PITCH]);
        Ok(s)
    }

    /// ẋ_b: the multibody accelerations and the relaxation laws.
    pub fn derivative_static(&self, x: &State, u: &Input) -> Result<State> {
        use multibody::index as m;
        let s = self.solve(x, u)?;
        let mut dx = State::zeros();
        dx[index::STEER] = s.u[m::STEER];
        dx[index::STEER_RATE] = s.ud[m::STEER];
        dx[index::ROLL_RATE] = s.ud[m::ROLL];
        dx[index::ROLL] = s.u[m::ROLL];
        dx[index::FORWARD_SPEED] = s.ud[m::FORWARD];
        dx[index::LATERAL_SPEED] = s.ud[m::LATERAL];
        dx[index::YAW_RATE] = s.ud[m::YAW];
        let forces = [x[index::REAR_FORCE], x[index::FRONT_FORCE]];
        for (i, rate) in [index::REAR_FORCE, index::FRONT_FORCE].into_iter().enumerate() {
            let [sigma, c_s, c_c] = self.tyres[i];
            let (n, speed) = (s.normal_loads[i].max(0.0), s.rolling_speed[i].abs());
            dx[rate] = (-n * c_s * s.slip[i] + speed * (n * c_c * s.camber[i] - forces[i])) / sigma;
        }
        Ok(dx)
    }

    /// The Jacobians of ẋ_b at the straight-running trim of `speed`: Richardson central
    /// differences in the states ([`super::linearise::jacobian`]), unit differences in
    /// the inputs (ẋ_b is affine in u).
    pub fn linearise(
        &self,
        speed: f64,
    ) -> Result<(nalgebra::SMatrix<f64, STATES, STATES>, nalgebra::SMatrix<f64, STATES, INPUTS>)> {
        let mut trim = State::zeros();
        trim[index::FORWARD_SPEED] = speed;
        let a = super::linearise::jacobian(&mut |x: &State| self.derivative_static(x, &Input::zeros()), &trim)?;
        let base = self.derivative_static(&trim, &Input::zeros())?;
        let mut b = nalgebra::SMatrix::<f64, STATES, INPUTS>::zeros();
        for j in 0..INPUTS {
            let mut u = Input::zeros();
            u[j] = 1.0;
            b.set_column(j, &(self.derivative_static(&trim, &u)? - base));
        }
        Ok((a, b))
    }
}

impl VehicleModel for Bicycle {
    fn states(&self) -> usize {
        STATES
    }

    fn inputs(&self) -> usize {
        INPUTS
    }

    fn velocity_indices(&self) -> [usize; 2] {
        [index::FORWARD_SPEED, index::LATERAL_SPEED]
    }

    fn yaw_rate_index(&self) -> usize {
        index::YAW_RATE
    }

    fn derivative(&self, x_b: &DVector<f64>, u: &DVector<f64>) -> Result<DVector<f64>> {
        let (x, u) = (fixed::<STATES>(x_b, "x_b")?, fixed::<INPUTS>(u, "u")?);
        Ok(DVector::from_column_slice(self.derivative_static(&x, &u)?.as_slice()))
    }

    /// Straight running at `speed`: every state zero but v_f, no input (eq. 9.8 holds
    /// exactly: the speed equation has no resistance).
    fn straight_trim(&self, speed: f64) -> Result<Trim> {
        check_speed(speed)?;
        let mut x_b = DVector::zeros(self.states());
        x_b[index::FORWARD_SPEED] = speed;
        Ok(Trim { x_b, u: DVector::zeros(self.inputs()) })
    }

    /// The numerical Jacobians of the multibody model at the trim ([`Bicycle::linearise`]).
    fn jacobians(&self, trim: &Trim) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
        let (a, b) = self.linearise(trim.x_b[index::FORWARD_SPEED])?;
        Ok((
            DMatrix::from_column_slice(a.nrows(), a.ncols(), a.as_slice()),
            DMatrix::from_column_slice(b.nrows(), b.ncols(), b.as_slice()),
        ))
    }
}

/// A forward speed a straight-running trim can have: finite and positive (the tyre
/// laws and the scheduling of §9.9.3 are written for forward motion).
pub fn check_speed(speed: f64) -> Result<()> {
    if speed.is_finite() && speed > 0.0 {
        Ok(())
    } else {
        Err(Error::input(
            "speed",
            format!("{speed} m/s is not a positive forward speed"),
            "give a forward speed above 0 m/s (e.g. --speed 5); riding backwards is not modelled",
        ))
    }
}

/// A dynamic vector as a fixed-size one, or a dimension error naming `what`.
fn fixed<const N: usize>(v: &DVector<f64>, what: &str) -> Result<nalgebra::SVector<f64, N>> {
    if v.len() == N {
        Ok(nalgebra::SVector::<f64, N>::from_column_slice(v.as_slice()))
    } else {
        Err(Error::dimension(
            format!("bicycle {what}"),
            format!("{N} entries"),
            format!("{}", v.len()),
            "pass x_b and u in the order of bicycle::index",
        ))
    }
}
