//! The equations of motion of the nonlinear bicycle by Kane's method, evaluated
//! numerically on the exact kinematics of [`super::multibody`].
//!
//! For generalised speeds u (8) the velocity of each body's mass centre and its angular
//! velocity are linear in u: v_i = J_i u, ω_i = Ω_i u. The columns of J_i and Ω_i are
//! the accelerations for u = 0, u̇ = e_j (one jet pass each); the velocity-dependent
//! remainders a_i⁰, α_i⁰ come from one pass with the actual u and u̇ = 0. The rolling
//! constraints (the wheels' material contact points have no velocity along the rows of
//! [`Contact`]) read B u = 0 and, differentiated, B u̇ + b = 0, with B and b from the
//! same passes. Splitting u into independent speeds u_I and dependent ones u_D
//! (B_D nonsingular), u = N u_I with N = [I; −B_D⁻¹ B_I], and Kane's equations are
//!
//!   Nᵀ M N u̇_I = Nᵀ (f − M u̇_p),   u̇ = N u̇_I + u̇_p,   u̇_p = [0; −B_D⁻¹ b],
//!
//! M = Σ m_i J_iᵀJ_i + Ω_iᵀ I_i Ω_i and f = Σ J_iᵀ(m_i g n₃ − m_i a_i⁰) + Ω_iᵀ(−I_i α_i⁰ −
//! ω_i × I_i ω_i) + Q (applied torques and tyre forces). The constraint forces are the
//! multipliers λ = B_D⁻ᵀ (M u̇ − f)_D; the front normal load is the one on the front
//! contact's vertical row and the rear one follows from the vertical momentum balance.
//!
//! The pitch θ is not a state: for every roll and steer it is the root of the front
//! contact's height, found by Newton's method to machine precision.

use super::multibody::{DOF, Geometry, Motion, index};
use crate::error::{Error, Result};
use nalgebra::{DMatrix, DVector, SMatrix, SVector, Vector3};

/// Which wheel and which direction a rolling constraint row holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Row {
    /// No slip along the wheel's rolling direction.
    Longitudinal(usize),
    /// No side slip (the Whipple model's knife edge; relaxed tyres drop it).
    Lateral(usize),
    /// No vertical velocity of the contact point (the rate of the pitch constraint).
    Normal(usize),
}

/// Rear and front contact indices.
pub const REAR: usize = 0;
pub const FRONT: usize = 1;

/// How the wheels meet the ground: which speeds are independent and which constraints
/// determine the rest.
#[derive(Debug, Clone, PartialEq)]
pub struct Contact {
    pub rows: Vec<Row>,
    pub independent: Vec<usize>,
    pub dependent: Vec<usize>,
}

impl Contact {
    /// Knife-edge wheels rolling without slip (the Whipple–Carvallo bicycle): three
    /// degrees of freedom, u_I = [v_f, φ̇, δ̇].
    pub fn rigid() -> Self {
        use index::*;
        Contact {
            rows: vec![
                Row::Longitudinal(REAR),
                Row::Lateral(REAR),
                Row::Longitudinal(FRONT),
                Row::Lateral(FRONT),
                Row::Normal(FRONT),
            ],
            independent: vec![FORWARD, ROLL, STEER],
            dependent: vec![LATERAL, YAW, PITCH, REAR_WHEEL, FRONT_WHEEL],
        }
    }

    /// Tyres that roll without longitudinal slip but slip sideways under the side forces
    /// of App. C: five degrees of freedom, u_I = [v_f, v_l, ψ̇, φ̇, δ̇].
    pub fn relaxed() -> Self {
        use index::*;
        Contact {
            rows: vec![Row::Longitudinal(REAR), Row::Longitudinal(FRONT), Row::Normal(FRONT)],
            independent: vec![FORWARD, LATERAL, YAW, ROLL, STEER],
            dependent: vec![PITCH, REAR_WHEEL, FRONT_WHEEL],
        }
    }
}

/// Applied loads: the inputs u = [T_d, T_δ, T_φ] (drive torque on the rear wheel,
/// positive forwards; steer torque; lean torque between ground and rear frame) and the
/// tyres' lateral forces [F_r, F_f] (positive to the wheel's right).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Loads {
    pub torques: [f64; 3],
    pub side_forces: [f64; 2],
}

/// The state of the bicycle at one instant, solved: coordinates (with the pitch from
/// the contact constraint), every speed, and the accelerations.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    pub q: [f64; DOF],
    pub u: [f64; DOF],
    pub ud: [f64; DOF],
    /// Normal loads [N_r, N_f] (N, positive pressing on the ground).
    pub normal_loads: [f64; 2],
    /// Lateral slip velocity of each wheel's material contact point (m/s, to its right).
    pub slip: [f64; 2],
    /// Camber of each wheel (rad, positive leaning right).
    pub camber: [f64; 2],
    /// Forward speed of each wheel centre along its rolling direction (m/s).
    pub rolling_speed: [f64; 2],
    /// Kinetic plus gravitational energy (J; zero height at the ground).
    pub energy: f64,
    /// The largest residual of the contact constraints: the front contact's height (m)
    /// and the material contact points' velocities along the constrained rows (m/s).
    pub residual: f64,
}

/// The bicycle's equations of motion for one kind of contact.
#[derive(Debug, Clone, PartialEq)]
pub struct Dynamics {
    pub geometry: Geometry,
    pub contact: Contact,
}

/// Newton iterations allowed for the pitch.
const NEWTON_LIMIT: usize = 40;

impl Dynamics {
    /// The bicycle of `geometry` with the given contact.
    pub fn new(geometry: Geometry, contact: Contact) -> Self {
        Dynamics { geometry, contact }
    }

    /// The pitch θ at which the front wheel touches the ground, for the roll and steer of
    /// `q` (its pitch entry is the starting guess), by Newton's method on the front
    /// contact's height (derivative from a jet pass with θ̇ = 1).
    pub fn pitch(&self, q: &[f64; DOF]) -> Result<f64> {
        let mut q = *q;
        let mut rate = [0.0; DOF];
        rate[index::PITCH] = 1.0;
        for _ in 0..NEWTON_LIMIT {
            let height = self.geometry.motion(&q, &rate, &[0.0; DOF]).contacts[FRONT].point.0[2];
            let step = height.v / height.d;
            if !step.is_finite() {
                break;
            }
            q[index::PITCH] -= step;
            if step.abs() <= 4.0 * f64::EPSILON * (1.0 + q[index::PITCH].abs()) {
                return Ok(q[index::PITCH]);
            }
        }
        Err(Error::numerical(
            "bicycle pitch constraint",
            format!(
                "Newton's method found no pitch putting the front wheel on the ground at roll {:.1}° and steer {:.1}°; the bicycle has fallen or folded",
                q[index::ROLL].to_degrees(),
                q[index::STEER].to_degrees()
            ),
        ))
    }

    /// Solves the bicycle at coordinates `q` (the pitch is solved, the rest used as
    /// given) with independent speeds `independent` (in the order of
    /// [`Contact::independent`]) under `loads`.
    pub fn solve(&self, q: &[f64; DOF], independent: &[f64], loads: &Loads) -> Result<Solution> {
        let mut q = *q;
        q[index::PITCH] = self.pitch(&q)?;
        let jac = self.jacobians(&q);
        let (ind, dep) = (&self.contact.independent, &self.contact.dependent);
        let rows = DMatrix::from_fn(self.contact.rows.len(), DOF, |r, j| {
            jac.row(self.contact.rows[r]).dot(&jac.contacts[row_wheel(self.contact.rows[r])].column(j))
        });
        let b_dep = rows.select_columns(dep.iter()).lu();
        let coupling = b_dep.solve(&rows.select_columns(ind.iter())).ok_or_else(singular)?;
        let u_dep = -&coupling * DVector::from_column_slice(independent);
        let mut u = [0.0; DOF];
        ind.iter().zip(independent).for_each(|(&i, &v)| u[i] = v);
        dep.iter().zip(u_dep.iter()).for_each(|(&i, &v)| u[i] = v);

        let bias = self.geometry.motion(&q, &u, &[0.0; DOF]);
        let b = DVector::from_iterator(
            self.contact.rows.len(),
            self.contact.rows.iter().map(|&r| jac.row(r).dot(&bias.contact_velocity(row_wheel(r)).1)),
        );
        let (mass, force) = self.mass_and_force(&jac, &bias, loads);
        let particular_dep = b_dep.solve(&(-b)).ok_or_else(singular)?;
        let mut null = DMatrix::zeros(DOF, ind.len());
        let mut particular = DVector::zeros(DOF);
        for (k, &i) in ind.iter().enumerate() {
            null[(i, k)] = 1.0;
        }
        for (k, &i) in dep.iter().enumerate() {
            null.set_row(i, &(-coupling.row(k)));
            particular[i] = particular_dep[k];
        }
        let reduced = null.transpose() * &mass * &null;
        let rhs = null.transpose() * (&force - &mass * &particular);
        let cholesky = reduced.cholesky().ok_or_else(|| {
            Error::numerical("bicycle mass matrix NᵀMN", "is not positive definite; check the masses and inertias")
        })?;
        let ud = &null * cholesky.solve(&rhs) + particular;
        let residual_force = (&mass * &ud - &force).select_rows(dep.iter());
        let multipliers =
            rows.select_columns(dep.iter()).transpose().lu().solve(&residual_force).ok_or_else(singular)?;
        let udv = SVector::<f64, DOF>::from_column_slice(ud.as_slice());
        let ud: [f64; DOF] = std::array::from_fn(|i| ud[i]);
        let front_normal =
            self.contact.rows.iter().position(|&r| r == Row::Normal(FRONT)).map_or(0.0, |k| -multipliers[k]);
        let vertical: f64 = (0..4)
            .map(|i| self.geometry.bodies[i].mass * ((jac.bodies[i].0 * udv).z + bias.bodies[i].centre.second().z))
            .sum();
        let weight: f64 = self.geometry.bodies.iter().map(|b| b.mass * self.geometry.gravity).sum();
        let normal_loads = [weight - vertical - front_normal, front_normal];
        Ok(self.summary(q, u, ud, normal_loads, &bias, &rows))
    }

    /// The Jacobians at q: one jet pass per speed with u = 0, u̇ = e_j, so that every
    /// acceleration is the velocity Jacobian's column j.
    fn jacobians(&self, q: &[f64; DOF]) -> Jacobians {
        let mut jac = Jacobians {
            bodies: std::array::from_fn(|_| (SMatrix::zeros(), SMatrix::zeros())),
            contacts: [SMatrix::zeros(); 2],
            directions: [[Vector3::zeros(); 3]; 2],
        };
        for col in 0..DOF {
            let mut ud = [0.0; DOF];
            ud[col] = 1.0;
            let m = self.geometry.motion(q, &[0.0; DOF], &ud);
            for (b, body) in m.bodies.iter().enumerate() {
                jac.bodies[b].0.set_column(col, &body.centre.second());
                jac.bodies[b].1.set_column(col, &body.rotation.angular().1);
            }
            for c in 0..2 {
                jac.contacts[c].set_column(col, &m.contact_velocity(c).1);
                jac.directions[c] = [m.contacts[c].heading, m.contacts[c].lateral(), Vector3::z()];
            }
        }
        jac
    }

    /// M and f of the module notes.
    fn mass_and_force(&self, jac: &Jacobians, bias: &Motion, loads: &Loads) -> (DMatrix<f64>, DVector<f64>) {
        let g = self.geometry.gravity;
        let mut mass = SMatrix::<f64, DOF, DOF>::zeros();
        let mut force = SVector::<f64, DOF>::zeros();
        for (i, props) in self.geometry.bodies.iter().enumerate() {
            let (jv, jw) = &jac.bodies[i];
            let r = bias.bodies[i].rotation.value();
            let inertia = r * props.inertia * r.transpose();
            let (w, a0) = bias.bodies[i].rotation.angular();
            mass += props.mass * jv.transpose() * jv + jw.transpose() * inertia * jw;
            let translational = props.mass * (g * Vector3::z() - bias.bodies[i].centre.second());
            force += jv.transpose() * translational - jw.transpose() * (inertia * a0 + w.cross(&(inertia * w)));
        }
        let [drive, steer, lean] = loads.torques;
        force[index::REAR_WHEEL] -= drive;
        force[index::STEER] += steer;
        force[index::ROLL] += lean;
        for c in 0..2 {
            force += jac.contacts[c].transpose() * (jac.directions[c][1] * loads.side_forces[c]);
        }
        (DMatrix::from_column_slice(DOF, DOF, mass.as_slice()), DVector::from_column_slice(force.as_slice()))
    }

    /// The solution's derived quantities: tyre kinematics, energy and residuals.
    fn summary(
        &self,
        q: [f64; DOF],
        u: [f64; DOF],
        ud: [f64; DOF],
        normal_loads: [f64; 2],
        bias: &Motion,
        rows: &DMatrix<f64>,
    ) -> Solution {
        let g = self.geometry.gravity;
        let mut energy = 0.0;
        for (i, props) in self.geometry.bodies.iter().enumerate() {
            let body = &bias.bodies[i];
            let r = body.rotation.value();
            let (w, _) = body.rotation.angular();
            let v = body.centre.rate();
            energy += 0.5 * props.mass * v.norm_squared() + 0.5 * w.dot(&(r * props.inertia * r.transpose() * w))
                - props.mass * g * body.centre.value().z;
        }
        let velocity = |c: usize| bias.contact_velocity(c).0;
        let slip = [0, 1].map(|c| velocity(c).dot(&bias.contacts[c].lateral()));
        let rolling_speed =
            [0, 1].map(|c| bias.bodies[bias.contacts[c].wheel].centre.rate().dot(&bias.contacts[c].heading));
        let speeds = DVector::from_column_slice(&u);
        let residual = (rows * speeds).amax().max(bias.contacts[FRONT].point.0[2].v.abs());
        Solution {
            q,
            u,
            ud,
            normal_loads,
            slip,
            camber: bias.contacts.map(|c| c.camber),
            rolling_speed,
            energy,
            residual,
        }
    }
}

/// The wheel a constraint row belongs to.
fn row_wheel(row: Row) -> usize {
    match row {
        Row::Longitudinal(c) | Row::Lateral(c) | Row::Normal(c) => c,
    }
}

fn singular() -> Error {
    Error::numerical(
        "bicycle constraint Jacobian",
        "is singular: the chosen speeds do not determine the others at this configuration (a wheel on its side?)",
    )
}

/// Per-body translational and rotational Jacobians (J_i, Ω_i), per-contact Jacobians of
/// the material contact point's velocity, and each contact's (t, l, n₃) directions.
struct Jacobians {
    bodies: [(SMatrix<f64, 3, DOF>, SMatrix<f64, 3, DOF>); 4],
    contacts: [SMatrix<f64, 3, DOF>; 2],
    directions: [[Vector3<f64>; 3]; 2],
}

impl Jacobians {
    /// The direction a constraint row constrains.
    fn row(&self, row: Row) -> Vector3<f64> {
        match row {
            Row::Longitudinal(c) => self.directions[c][0],
            Row::Lateral(c) => self.directions[c][1],
            Row::Normal(c) => self.directions[c][2],
        }
    }
}
