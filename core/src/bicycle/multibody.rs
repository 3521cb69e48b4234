//! The kinematics of the nonlinear Whipple–Carvallo bicycle: four rigid bodies (rear
//! wheel R, rear frame B with the rider, front frame H, front wheel F) on flat ground,
//! evaluated on [`Jet`]s so that every position comes with its exact velocity and
//! acceleration.
//!
//! Axes are those of [`super::BicycleParameters`] (x forward, y right, z down, the benchmark's
//! reference configuration). The generalised coordinates are
//!
//!   q = [x, y, ψ, φ, θ, β_R, δ, β_F]
//!
//! — the rear contact point (x, y) on the ground, yaw ψ about the vertical, roll φ about
//! the yawed x axis, pitch θ of the rear frame about its y axis (zero in the reference
//! configuration), the rear wheel's rotation β_R relative to the rear frame, steer δ of
//! the front frame about the steer axis s = (sin λ, 0, cos λ) (positive to the right),
//! and the front wheel's rotation β_F. The rear wheel centre sits r_R above the rear
//! contact along the rolled frame's z axis; the front contact is the lowest point of the
//! front wheel's rim, F_o + r_F d/|d| with d = n₃ − (n₃·e₂)e₂ (e₂ the front axle), and
//! the holonomic contact constraint is that its height vanish (solved for θ in
//! [`super::motion`]).
//!
//! The generalised speeds are u = [v_f, v_l, ψ̇, φ̇, θ̇, β̇_R, δ̇, β̇_F]: the rear contact's
//! velocity in the yawed axes, (ẋ, ẏ) = T(ψ)[v_f, v_l] (the body-axis velocity of the
//! vehicle class (9.3)–(9.5)), and the coordinate rates.

use super::jet::{Jet, M3, V3};
use super::parameters::WhippleParameters;
use nalgebra::{Matrix3, Vector3};

/// Number of generalised coordinates and speeds.
pub const DOF: usize = 8;

/// Positions in q and u.
pub mod index {
    pub const X: usize = 0;
    pub const Y: usize = 1;
    /// In u: the forward and lateral speeds of the rear contact (yawed axes).
    pub const FORWARD: usize = 0;
    pub const LATERAL: usize = 1;
    pub const YAW: usize = 2;
    pub const ROLL: usize = 3;
    pub const PITCH: usize = 4;
    pub const REAR_WHEEL: usize = 5;
    pub const STEER: usize = 6;
    pub const FRONT_WHEEL: usize = 7;
}

/// The four bodies in the order of [`Motion::bodies`].
pub const BODIES: [&str; 4] = ["rear wheel", "rear frame", "front frame", "front wheel"];

/// Mass, mass-centre inertia (body axes) of one body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    pub mass: f64,
    pub inertia: Matrix3<f64>,
}

/// The geometry and mass distribution the kinematics need.
#[derive(Debug, Clone, PartialEq)]
pub struct Geometry {
    pub rear_radius: f64,
    pub front_radius: f64,
    pub gravity: f64,
    /// Bodies in the order of [`BODIES`].
    pub bodies: [MassProperties; 4],
    /// Mass centres of the rear frame and of the front frame in the reference
    /// configuration.
    rear_frame_centre: Vector3<f64>,
    front_frame_centre: Vector3<f64>,
    /// The steer axis' ground point (w + c, 0, 0) and the front wheel centre (w, 0, −r_F).
    steer_point: Vector3<f64>,
    front_wheel_centre: Vector3<f64>,
    /// R_y(λ): the steer axis is R_y(λ) z.
    tilt: Matrix3<f64>,
}

impl Geometry {
    /// The geometry of validated Whipple parameters.
    pub fn new(p: &WhippleParameters) -> Self {
        let wheel = |w: &super::parameters::Wheel| MassProperties {
            mass: w.mass,
            inertia: Matrix3::from_diagonal(&Vector3::new(w.i_xx, w.i_yy, w.i_xx)),
        };
        let frame = |b: &super::parameters::Body| MassProperties {
            mass: b.mass,
            inertia: Matrix3::new(b.i_xx, 0.0, b.i_xz, 0.0, b.i_yy, 0.0, b.i_xz, 0.0, b.i_zz),
        };
        let (sl, cl) = p.steer_axis_tilt.sin_cos();
        Geometry {
            rear_radius: p.rear_wheel.radius,
            front_radius: p.front_wheel.radius,
            gravity: p.gravity,
            bodies: [wheel(&p.rear_wheel), frame(&p.rear_body), frame(&p.front_frame), wheel(&p.front_wheel)],
            rear_frame_centre: Vector3::new(p.rear_body.x, 0.0, p.rear_body.z),
            front_frame_centre: Vector3::new(p.front_frame.x, 0.0, p.front_frame.z),
            steer_point: Vector3::new(p.wheelbase + p.trail, 0.0, 0.0),
            front_wheel_centre: Vector3::new(p.wheelbase, 0.0, -p.front_wheel.radius),
            tilt: Matrix3::new(cl, 0.0, sl, 0.0, 1.0, 0.0, -sl, 0.0, cl),
        }
    }

    /// The motion of every body and contact for coordinates q, speeds u and their rates u̇.
    pub fn motion(&self, q: &[f64; DOF], u: &[f64; DOF], ud: &[f64; DOF]) -> Motion {
        use index::*;
        let (s, c) = q[YAW].sin_cos();
        let (vf, vl, r) = (u[FORWARD], u[LATERAL], u[YAW]);
        let x = Jet::new(q[X], c * vf - s * vl, c * ud[FORWARD] - s * ud[LATERAL] - r * (s * vf + c * vl));
        let y = Jet::new(q[Y], s * vf + c * vl, s * ud[FORWARD] + c * ud[LATERAL] + r * (c * vf - s * vl));
        let coordinate = |i: usize| Jet::new(q[i], u[i], ud[i]);
        let rolled = M3::axis(2, coordinate(YAW)).mul(&M3::axis(0, coordinate(ROLL)));
        let rear_frame = rolled.mul(&M3::axis(1, coordinate(PITCH)));
        let rear_wheel = rear_frame.mul(&M3::axis(1, coordinate(REAR_WHEEL)));
        let steer =
            M3::constant(&self.tilt).mul(&M3::axis(2, coordinate(STEER))).mul(&M3::constant(&self.tilt.transpose()));
        let front_frame = rear_frame.mul(&steer);
        let front_wheel = front_frame.mul(&M3::axis(1, coordinate(FRONT_WHEEL)));

        let rear_contact = V3([x, y, Jet::constant(0.0)]);
        let rear_centre = rear_contact - rolled.column(2).scale(Jet::constant(self.rear_radius));
        let in_rear_frame =
            |p: Vector3<f64>| rear_centre + rear_frame.apply(&(p + Vector3::new(0.0, 0.0, self.rear_radius)));
        let steer_point = in_rear_frame(self.steer_point);
        let in_front_frame = |p: Vector3<f64>| steer_point + front_frame.apply(&(p - self.steer_point));
        let front_centre = in_front_frame(self.front_wheel_centre);
        let axle = front_frame.column(1);
        let tilt = axle.0[2];
        let down = V3([-(tilt * axle.0[0]), -(tilt * axle.0[1]), Jet::constant(1.0) - tilt * tilt]);
        let front_contact = front_centre
            + down.scale(Jet::constant(self.front_radius) * (Jet::constant(1.0) - tilt * tilt).sqrt().recip());

        let rear_heading = rolled.column(0).value();
        let front_heading = axle.value().cross(&Vector3::z()).normalize();
        Motion {
            bodies: [
                BodyMotion { centre: rear_centre, rotation: rear_wheel },
                BodyMotion { centre: in_rear_frame(self.rear_frame_centre), rotation: rear_frame },
                BodyMotion { centre: in_front_frame(self.front_frame_centre), rotation: front_frame },
                BodyMotion { centre: front_centre, rotation: front_wheel },
            ],
            contacts: [
                ContactMotion {
                    point: rear_contact,
                    wheel: 0,
                    heading: rear_heading,
                    camber: rolled.column(1).value().z.asin(),
                },
                ContactMotion { point: front_contact, wheel: 3, heading: front_heading, camber: axle.value().z.asin() },
            ],
        }
    }
}

/// One body's mass centre and orientation.
#[derive(Debug, Clone, Copy)]
pub struct BodyMotion {
    pub centre: V3,
    pub rotation: M3,
}

/// One wheel's ground contact: the geometric contact point and the wheel it belongs to.
#[derive(Debug, Clone, Copy)]
pub struct ContactMotion {
    pub point: V3,
    /// Index of the wheel in [`Motion::bodies`].
    pub wheel: usize,
    /// The rolling direction t (horizontal, in the wheel plane).
    pub heading: Vector3<f64>,
    /// The wheel plane's camber, asin(e₂·n₃) for the axle e₂ (positive leaning right).
    pub camber: f64,
}

impl ContactMotion {
    /// The lateral direction n₃ × t (horizontal, to the wheel's right).
    pub fn lateral(&self) -> Vector3<f64> {
        Vector3::z().cross(&self.heading)
    }
}

/// Every body and contact at one instant.
#[derive(Debug, Clone, Copy)]
pub struct Motion {
    pub bodies: [BodyMotion; 4],
    pub contacts: [ContactMotion; 2],
}

impl Motion {
    /// The velocity of the wheel's material point at contact `i`, v_o + ω × r, and its
    /// time derivative a_o + α × r + ω × ṙ (r = contact − wheel centre, which moves over
    /// the rim as the wheel rolls): the rolling constraints and their rates.
    pub fn contact_velocity(&self, i: usize) -> (Vector3<f64>, Vector3<f64>) {
        let contact = &self.contacts[i];
        let wheel = &self.bodies[contact.wheel];
        let r = contact.point - wheel.centre;
        let (w, a) = wheel.rotation.angular();
        (wheel.centre.rate() + w.cross(&r.value()), wheel.centre.second() + a.cross(&r.value()) + w.cross(&r.rate()))
    }
}
