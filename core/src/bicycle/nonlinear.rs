//! The bicycle as a vehicle of the class (9.3)–(9.5): the simulation model of §9.9.
//!
//! What is exact and what is linearised:
//! - **Exact:** the planar kinematics ψ̇ = ρ, ṗ = T(ψ)[v_f; v_l] (eqs. 9.4–9.5, in
//!   [`crate::vehicle`]), so headings turn through any angle; the forward-speed dynamics
//!   m_e v̇_f = T_d / r_R at any speed, with every lateral coefficient evaluated at the
//!   current v_f (speed-scheduled, not frozen); the rear-frame roll as an inverted
//!   pendulum about the ground line — gravity moment g m_T z_T sin φ, the d'Alembert
//!   coupling −m_T z_T cos φ between lateral acceleration and roll, and the centripetal
//!   term m_T z_T sin φ φ̇² — so that steady cornering obeys tan φ = v_f ρ / g as the
//!   planner's pendulum (9.21) assumes.
//! - **Linearised about upright straight running:** everything else in the lateral
//!   dynamics of [`TyreModel`] — steer geometry, gyroscopic coupling, the front-frame
//!   terms, the tyre side-slip and camber laws (C.1)–(C.2) with static normal loads.
//!
//! The model is not the fully nonlinear multibody Whipple model (that would need the
//! exact contact geometry and pitch constraint); at the trims of §9.9.3 (straight
//! running) its Jacobians equal [`TyreModel::linearise`].

use super::parameters::BicycleParameters;
use super::tyres::{Input, State, TyreModel, index, solve_mass};
use crate::error::{Error, Result};
use crate::vehicle::{Trim, VehicleModel};
use nalgebra::{DMatrix, DVector, Vector4};

/// Roll beyond which the bicycle has fallen over (60°): the model is not meant for it
/// (its partly exact mass matrix loses definiteness near 72°).
const FALLEN: f64 = 60.0 * std::f64::consts::PI / 180.0;

/// The simulation bicycle of §9.9.1: x_b = [δ, δ̇, φ̇, φ, v_f, v_l, ρ, F_r, F_f],
/// u = [T_d, T_δ, T_φ].
#[derive(Debug, Clone, PartialEq)]
pub struct Bicycle {
    pub model: TyreModel,
}

impl Bicycle {
    /// The bicycle with the given parameters.
    pub fn new(parameters: &BicycleParameters) -> Result<Self> {
        Ok(Bicycle { model: TyreModel::new(parameters)? })
    }

    /// The thesis' bicycle ([`BicycleParameters::thesis`]).
    pub fn thesis() -> Self {
        Bicycle { model: TyreModel::new(&BicycleParameters::thesis()).expect("the thesis parameters are valid") }
    }

    /// ẋ_b with the roll-pendulum terms exact (module notes).
    pub fn derivative_static(&self, x: &State, u: &Input) -> Result<State> {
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
        let m = &self.model;
        let mz = m.moments.m_t * m.moments.z_t;
        let (sin_phi, cos_phi) = x[index::ROLL].sin_cos();
        let mut mass = m.m4;
        mass[(0, 2)] = -mz * cos_phi;
        mass[(2, 0)] = -mz * cos_phi;
        let correction = Vector4::new(
            -mz * sin_phi * x[index::ROLL_RATE].powi(2),
            0.0,
            -m.gravity * mz * (sin_phi - x[index::ROLL]),
            0.0,
        );
        let accel = solve_mass(&mass, &(m.generalised_forces(x, u[1], u[2]) + correction))?;
        Ok(m.assemble(x, u, &accel))
    }
}

impl VehicleModel for Bicycle {
    fn states(&self) -> usize {
        super::tyres::STATES
    }

    fn inputs(&self) -> usize {
        super::tyres::INPUTS
    }

    fn velocity_indices(&self) -> [usize; 2] {
        [index::FORWARD_SPEED, index::LATERAL_SPEED]
    }

    fn yaw_rate_index(&self) -> usize {
        index::YAW_RATE
    }

    fn derivative(&self, x_b: &DVector<f64>, u: &DVector<f64>) -> Result<DVector<f64>> {
        let (x, u) = (fixed::<{ super::tyres::STATES }>(x_b, "x_b")?, fixed::<{ super::tyres::INPUTS }>(u, "u")?);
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

    /// The analytic Jacobians [`TyreModel::linearise`] at the trim's speed.
    fn jacobians(&self, trim: &Trim) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
        let (a, b) = self.model.linearise(trim.x_b[index::FORWARD_SPEED])?;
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
