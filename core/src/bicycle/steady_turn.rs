//! Steady turns of the relaxed-tyre multibody bicycle ([`Bicycle`]): the equilibria
//! 0 = f(x̄_b, ū) of eq. (9.8) with a non-zero yaw rate.
//!
//! In a steady turn every entry of x_b = [δ, δ̇, φ̇, φ, v_f, v_l, ρ, F_r, F_f] is constant
//! (the yawed axes turn with the bicycle, so v_f, v_l and the tyre forces are constant
//! there), δ̇ = φ̇ = 0, and the rider applies no lean torque (T_φ = 0). The seven
//! remaining equations
//!
//!   δ̈ = φ̈ = v̇_f = v̇_l = ρ̇ = Ḟ_r = Ḟ_f = 0
//!
//! in the nine unknowns w = [δ, φ, v_f, v_l, ρ, F_r, F_f, T_d, T_δ] close with two of
//!
//!   v_f = v,   φ = φ₀,   ρ = κ |v|  (κ the curvature of the rear contact's path, |v| its speed),
//!
//! and are solved by Newton's method with the Jacobian of [`super::linearise::jacobian`].
//! The point-mass pendulum tan φ = v² κ / g (eq. 9.21) starts the iteration; the
//! solution includes what the pendulum leaves out — the front assembly's offset as it
//! steers into the turn, the wheels' gyroscopic moments, the contact points moving
//! round the tyres' crowns as the wheels lean, and the load transfer that the tyres'
//! camber and slip forces carry.

use super::nonlinear::Bicycle;
use super::tyres::{Input, State, index};
use super::whipple::MassMoments;
use crate::error::{Error, Result};
use nalgebra::SVector;

/// One of the two quantities a steady turn is asked for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Given {
    /// The forward speed v_f (m/s).
    Speed(f64),
    /// The roll φ (rad, positive leaning right).
    Roll(f64),
    /// The curvature κ of the rear contact's path (1/m, positive turning right, towards +ψ).
    Curvature(f64),
}

/// A steady turn: the trim state and input, and the curvature of the path it runs on.
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyTurn {
    pub x_b: State,
    pub u: Input,
    /// κ = ρ / |v| (1/m).
    pub curvature: f64,
}

/// Newton iterations allowed.
const NEWTON_LIMIT: usize = 40;
/// The largest change of δ or φ in one Newton step (rad): keeps the iteration on the
/// branch the pendulum starts it on.
const ANGLE_STEP: f64 = 0.2;

/// Positions of the unknowns in w.
const STEER: usize = 0;
const ROLL: usize = 1;
const SPEED: usize = 2;
const LATERAL: usize = 3;
const YAW_RATE: usize = 4;
const REAR_FORCE: usize = 5;
const FRONT_FORCE: usize = 6;
const DRIVE: usize = 7;
const STEER_TORQUE: usize = 8;

type Unknowns = SVector<f64, 9>;

/// The steady turn with the two given quantities (of different kinds), from the
/// pendulum's estimate or from `near`, a steady turn close to the one sought.
pub fn steady_turn(bike: &Bicycle, given: [Given; 2], near: Option<&SteadyTurn>) -> Result<SteadyTurn> {
    check(given)?;
    let mut w = near.map_or_else(|| pendulum_guess(bike, given), unknowns_of);
    for _ in 0..NEWTON_LIMIT {
        let mut residual = |w: &Unknowns| residual(bike, w, given);
        let r = residual(&w)?;
        let jacobian = super::linearise::jacobian(&mut residual, &w)?;
        let mut step = jacobian.lu().solve(&(-r)).ok_or_else(|| no_turn(given, "its Jacobian is singular"))?;
        let angles = step[STEER].abs().max(step[ROLL].abs());
        if angles > ANGLE_STEP {
            step *= ANGLE_STEP / angles;
        }
        w += step;
        if !w.iter().all(|v| v.is_finite()) {
            return Err(no_turn(given, "Newton's method diverged"));
        }
        if step.iter().zip(w.iter()).all(|(s, v)| s.abs() <= 1e-10 * (1.0 + v.abs())) {
            return Ok(turn_of(&w));
        }
    }
    Err(no_turn(given, "Newton's method did not converge"))
}

/// The fastest steady turn on curvature `curvature` whose roll is `roll` (rad, of the
/// sign of the curvature), with `near` as for [`steady_turn`].
pub fn speed_at_roll(bike: &Bicycle, curvature: f64, roll: f64, near: Option<&SteadyTurn>) -> Result<SteadyTurn> {
    steady_turn(bike, [Given::Curvature(curvature), Given::Roll(roll)], near)
}

/// The two givens are finite, of different kinds, and a speed is positive.
fn check(given: [Given; 2]) -> Result<()> {
    let kind = |g: Given| std::mem::discriminant(&g);
    let value = |g: Given| match g {
        Given::Speed(v) | Given::Roll(v) | Given::Curvature(v) => v,
    };
    let bad = kind(given[0]) == kind(given[1])
        || given.iter().any(|&g| !value(g).is_finite() || matches!(g, Given::Speed(v) if v <= 0.0))
        || given.iter().any(|&g| matches!(g, Given::Roll(r) if r.abs() >= std::f64::consts::FRAC_PI_2));
    if bad {
        Err(Error::input(
            "steady turn",
            format!("{given:?} does not fix a steady turn"),
            "give two different quantities of speed (> 0 m/s), roll (|φ| < 90°) and curvature, all finite",
        ))
    } else {
        Ok(())
    }
}

/// The residuals: the seven rates of x_b that vanish in a steady turn, and the givens.
fn residual(bike: &Bicycle, w: &Unknowns, given: [Given; 2]) -> Result<Unknowns> {
    let turn = turn_of(w);
    let dx = bike.derivative_static(&turn.x_b, &turn.u)?;
    let mut r = Unknowns::zeros();
    let rates = [
        index::STEER_RATE,
        index::ROLL_RATE,
        index::FORWARD_SPEED,
        index::LATERAL_SPEED,
        index::YAW_RATE,
        index::REAR_FORCE,
        index::FRONT_FORCE,
    ];
    for (k, &i) in rates.iter().enumerate() {
        r[k] = dx[i];
    }
    for (k, g) in given.iter().enumerate() {
        r[7 + k] = match *g {
            Given::Speed(v) => w[SPEED] - v,
            Given::Roll(phi) => w[ROLL] - phi,
            Given::Curvature(c) => w[YAW_RATE] - c * w[SPEED].hypot(w[LATERAL]),
        };
    }
    Ok(r)
}

/// The trim of the unknowns (δ̇ = φ̇ = 0, T_φ = 0).
fn turn_of(w: &Unknowns) -> SteadyTurn {
    let mut x_b = State::zeros();
    x_b[index::STEER] = w[STEER];
    x_b[index::ROLL] = w[ROLL];
    x_b[index::FORWARD_SPEED] = w[SPEED];
    x_b[index::LATERAL_SPEED] = w[LATERAL];
    x_b[index::YAW_RATE] = w[YAW_RATE];
    x_b[index::REAR_FORCE] = w[REAR_FORCE];
    x_b[index::FRONT_FORCE] = w[FRONT_FORCE];
    let u = Input::new(w[DRIVE], w[STEER_TORQUE], 0.0);
    SteadyTurn { x_b, u, curvature: w[YAW_RATE] / w[SPEED].hypot(w[LATERAL]) }
}

/// The unknowns of a steady turn.
fn unknowns_of(turn: &SteadyTurn) -> Unknowns {
    let x = &turn.x_b;
    Unknowns::from_column_slice(&[
        x[index::STEER],
        x[index::ROLL],
        x[index::FORWARD_SPEED],
        x[index::LATERAL_SPEED],
        x[index::YAW_RATE],
        x[index::REAR_FORCE],
        x[index::FRONT_FORCE],
        turn.u[0],
        turn.u[1],
    ])
}

/// The point-mass estimate: tan φ = v² κ / g completes the givens; the kinematic steer
/// δ cos λ = w κ, yaw rate v κ, and the centripetal force m v² κ shared between the
/// wheels as their static loads.
fn pendulum_guess(bike: &Bicycle, given: [Given; 2]) -> Unknowns {
    let p = &bike.parameters.whipple;
    let g = p.gravity;
    let (mut v, mut phi, mut kappa) = (None, None, None);
    for g in given {
        match g {
            Given::Speed(s) => v = Some(s),
            Given::Roll(r) => phi = Some(r),
            Given::Curvature(c) => kappa = Some(c),
        }
    }
    let (v, phi, kappa) = match (v, phi, kappa) {
        (Some(v), Some(phi), _) => (v, phi, g * phi.tan() / (v * v)),
        (Some(v), _, Some(k)) => (v, (v * v * k / g).atan(), k),
        (_, Some(phi), Some(k)) => ((g * phi.tan() / k).abs().sqrt(), phi, k),
        _ => (1.0, 0.0, 0.0),
    };
    let moments = MassMoments::new(p);
    let front_share = moments.x_t / p.wheelbase;
    let force = moments.m_t * v * v * kappa;
    let mut w = Unknowns::zeros();
    w[STEER] = (p.wheelbase * kappa).atan() / p.steer_axis_tilt.cos();
    w[ROLL] = phi;
    w[SPEED] = v;
    w[YAW_RATE] = v * kappa;
    w[REAR_FORCE] = force * (1.0 - front_share);
    w[FRONT_FORCE] = force * front_share;
    w
}

fn no_turn(given: [Given; 2], why: &str) -> Error {
    Error::numerical(
        "bicycle steady turn",
        format!("no steady turn with {given:?} found: {why}; the bicycle cannot hold that turn"),
    )
}
