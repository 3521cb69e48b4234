//! The closed loop of Fig. 9.1 with the nonlinear vehicle: (9.3)–(9.5) integrated by
//! fixed-step fourth-order Runge–Kutta with `substeps` steps per control sample, the
//! control held constant over each sample (the hold operator H of eq. 9.2).

use super::tracker::PreviewTracker;
use super::{VehicleModel, body_velocity, rotation};
use crate::error::{Error, Result};
use nalgebra::{DVector, Vector2};

/// The sampled closed-loop trajectory: entry k is at time k·Ts.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    pub t: Vec<f64>,
    /// Position p (m).
    pub p: Vec<Vector2<f64>>,
    /// Yaw ψ (rad).
    pub psi: Vec<f64>,
    pub x_b: Vec<DVector<f64>>,
    /// The input held from k·Ts to (k + 1)·Ts.
    pub u: Vec<DVector<f64>>,
    /// The reference p_ref(k·Ts) the position should match.
    pub reference: Vec<Vector2<f64>>,
}

impl Recording {
    /// The tracking error |p(kTs) − p_ref(kTs)| at every sample (eq. 9.7).
    pub fn tracking_errors(&self) -> Vec<f64> {
        self.p.iter().zip(&self.reference).map(|(p, r)| (p - r).norm()).collect()
    }
}

/// The full state [x_b; ψ; p] and its derivative: (f(x_b, u); ρ; T(ψ) v).
fn derivative<M: VehicleModel + ?Sized>(model: &M, state: &DVector<f64>, u: &DVector<f64>) -> Result<DVector<f64>> {
    let n = model.states();
    let x_b = state.rows(0, n).into_owned();
    let mut d = DVector::zeros(n + 3);
    d.rows_mut(0, n).copy_from(&model.derivative(&x_b, u)?);
    d[n] = x_b[model.yaw_rate_index()];
    let p_dot = rotation(state[n]) * body_velocity(model, &x_b);
    d[n + 1] = p_dot.x;
    d[n + 2] = p_dot.y;
    Ok(d)
}

/// One RK4 step of length h.
fn rk4<M: VehicleModel + ?Sized>(model: &M, s: &DVector<f64>, u: &DVector<f64>, h: f64) -> Result<DVector<f64>> {
    let k1 = derivative(model, s, u)?;
    let k2 = derivative(model, &(s + &k1 * (h / 2.0)), u)?;
    let k3 = derivative(model, &(s + &k2 * (h / 2.0)), u)?;
    let k4 = derivative(model, &(s + &k3 * h), u)?;
    Ok(s + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0))
}

/// Simulates `samples` control samples from (x_b0, ψ0, p0) tracking `plan`, the time plan
/// sampled at Ts (`plan[k]` = p_ref(kTs)); `plan` needs samples + N entries, N the
/// tracker's preview, whose shift register must hold plan[0..N].
pub fn simulate<M: VehicleModel + ?Sized>(
    model: &M,
    tracker: &mut PreviewTracker,
    plan: &[Vector2<f64>],
    start: (&DVector<f64>, f64, Vector2<f64>),
    samples: usize,
    substeps: usize,
) -> Result<Recording> {
    let (n, big_n, ts) = (model.states(), tracker.schedule.preview, tracker.schedule.ts);
    if plan.len() < samples + big_n || substeps == 0 || start.0.len() != n {
        return Err(Error::input(
            "simulation",
            format!(
                "{} plan samples for {samples} steps with preview {big_n}, {substeps} substeps, x_b of {}",
                plan.len(),
                start.0.len()
            ),
            "give samples + N plan points, at least one substep, and x_b of the model's size",
        ));
    }
    let mut state = DVector::zeros(n + 3);
    state.rows_mut(0, n).copy_from(start.0);
    state[n] = start.1;
    state[n + 1] = start.2.x;
    state[n + 2] = start.2.y;
    let mut out = Recording { t: vec![], p: vec![], psi: vec![], x_b: vec![], u: vec![], reference: vec![] };
    let h = ts / substeps as f64;
    for k in 0..samples {
        let x_b = state.rows(0, n).into_owned();
        let p = Vector2::new(state[n + 1], state[n + 2]);
        let u = tracker.step(model, &x_b, state[n], p, plan[k + big_n])?;
        out.t.push(k as f64 * ts);
        out.p.push(p);
        out.psi.push(state[n]);
        out.x_b.push(x_b);
        out.reference.push(plan[k]);
        for _ in 0..substeps {
            state = rk4(model, &state, &u, h)?;
        }
        out.u.push(u);
        if !state.iter().all(|v| v.is_finite()) {
            return Err(Error::numerical(
                "closed-loop simulation",
                format!(
                    "the state became non-finite at t = {} s; shorten the step or check the model",
                    (k + 1) as f64 * ts
                ),
            ));
        }
    }
    Ok(out)
}
