//! A walk: the cart-table model driven by the servo preview controller in its summed
//! form along both ground axes (forward and sideways are decoupled, with the same
//! model and the same gains), over a footstep plan's ZMP reference.

use super::footsteps::FootstepPlan;
use crate::linalg::Matrix;
use crate::lti::StateSpace;
use crate::setups::ServoGains;
use serde::Serialize;

/// The sampled traces of a walk, each `[forward, sideways]` per sample.
#[derive(Debug, Clone, Default, Serialize)]
pub struct WalkTrace {
    /// Time (s).
    pub t: Vec<f64>,
    /// The ZMP reference (m).
    pub zmp_reference: Vec<[f64; 2]>,
    /// The ZMP p = C·x (m).
    pub zmp: Vec<[f64; 2]>,
    /// The centre of mass c (m).
    pub com: Vec<[f64; 2]>,
    /// The jerk, the control (m/s³).
    pub jerk: Vec<[f64; 2]>,
}

/// One axis of the loop: the plant's state and the summed error.
struct Axis {
    x: Vec<f64>,
    summed_error: f64,
}

impl Axis {
    /// u(k) = −Gi·Σᵢ≤ₖ e(i) − Gx·x(k) − Σⱼ Gp(j)·r(k + j) with e = p − r, given the ZMP
    /// p(k), r(k) and the preview r(k + 1) … r(k + N) in `ahead`.
    fn control(&mut self, gains: &ServoGains, p: f64, r: f64, ahead: impl Iterator<Item = f64>) -> f64 {
        self.summed_error += p - r;
        let state: f64 = (0..self.x.len()).map(|i| gains.state[(0, i)] * self.x[i]).sum();
        let preview: f64 = gains.preview.iter().zip(ahead).map(|(g, r)| g[(0, 0)] * r).sum();
        -gains.integral[(0, 0)] * self.summed_error - state - preview
    }

    fn advance(&mut self, a: &Matrix, b: &Matrix, u: f64) {
        let n = self.x.len();
        self.x = (0..n).map(|i| (0..n).map(|j| a[(i, j)] * self.x[j]).sum::<f64>() + b[(i, 0)] * u).collect();
    }
}

/// Walks `plan` from rest with the SISO plant `g` (state `[c, …]`, output the ZMP) and
/// `gains`, sampled at g's Ts.
pub fn walk(g: &StateSpace, gains: &ServoGains, plan: &FootstepPlan) -> WalkTrace {
    let ts = g.domain.sample_time().unwrap_or(1.0);
    let samples = (plan.duration_s() / ts).round() as usize + 1;
    let preview = gains.preview.len();
    let reference: Vec<[f64; 2]> = (0..samples + preview).map(|k| plan.zmp(k as f64 * ts)).collect();
    let mut axes: Vec<Axis> = (0..2).map(|_| Axis { x: vec![0.0; g.order()], summed_error: 0.0 }).collect();
    let mut trace = WalkTrace::default();
    for k in 0..samples {
        let (mut p, mut c, mut u) = ([0.0; 2], [0.0; 2], [0.0; 2]);
        for (d, axis) in axes.iter_mut().enumerate() {
            p[d] = (0..axis.x.len()).map(|i| g.c[(0, i)] * axis.x[i]).sum();
            c[d] = axis.x[0];
            let ahead = reference[k + 1..k + 1 + preview].iter().map(|r| r[d]);
            u[d] = axis.control(gains, p[d], reference[k][d], ahead);
            axis.advance(&g.a, &g.b, u[d]);
        }
        trace.t.push(k as f64 * ts);
        trace.zmp_reference.push(reference[k]);
        trace.zmp.push(p);
        trace.com.push(c);
        trace.jerk.push(u);
    }
    trace
}

impl WalkTrace {
    /// The ZMP error |p − r| (the Euclidean distance on the ground) at each sample.
    pub fn zmp_errors(&self) -> Vec<f64> {
        self.zmp.iter().zip(&self.zmp_reference).map(|(p, r)| (p[0] - r[0]).hypot(p[1] - r[1])).collect()
    }

    /// The largest ZMP error (m).
    pub fn max_zmp_error(&self) -> f64 {
        self.zmp_errors().into_iter().fold(0.0, f64::max)
    }

    /// The root mean square of the ZMP error over the walk (m).
    pub fn rms_zmp_error(&self) -> f64 {
        let e = self.zmp_errors();
        (e.iter().map(|v| v * v).sum::<f64>() / e.len().max(1) as f64).sqrt()
    }
}
