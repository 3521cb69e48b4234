//! The bicycle preset's recorded run (`"recording": {"kind": "bicycle", …}`, thesis
//! §9.9.4, Figs. 9.9–9.11): the planned path and the closed-loop trajectory of the
//! nonlinear multibody bicycle under the gain-scheduled preview tracker, sampled at Ts,
//! which the page plays back as an animated top view beside the roll and steer traces.

use std::ops::Range;

use crate::bicycle::scenarios::Metrics;
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// The planned path, a point every few decimetres, with its planned speed (m/s).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlannedPath {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub speed: Vec<f64>,
}

/// The closed-loop trajectory sampled at Ts: position (m), yaw ψ, roll and steer angles
/// (rad), forward speed (m/s) and the reference point the tracker was steering for (m).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Trajectory {
    pub t: Vec<f64>,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub psi: Vec<f64>,
    pub roll: Vec<f64>,
    pub steer: Vec<f64>,
    pub speed: Vec<f64>,
    pub reference_x: Vec<f64>,
    pub reference_y: Vec<f64>,
}

/// A recorded run of the bicycle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BicycleRun {
    /// The sample time of the trajectory (s).
    pub ts: f64,
    /// Its length (s).
    pub duration_s: f64,
    /// The run's headline numbers; the page marks ±`roll_limit_deg` on the roll trace.
    pub metrics: Metrics,
    pub plan: PlannedPath,
    pub trajectory: Trajectory,
}

/// The bicycle's pose and angles at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    pub t: f64,
    pub x: f64,
    pub y: f64,
    pub psi: f64,
    pub roll: f64,
    pub steer: f64,
}

/// The error of a recording that drawing cannot use: the field, the cause, and the fix
/// (the file is generated, so the fix is to generate it again).
fn unusable(field: &str, cause: String) -> Error {
    Error::input(
        format!("recording.{field}"),
        cause,
        "regenerate the preset (`cargo run -p preview-core --example presets`)",
    )
}

impl BicycleRun {
    /// Checks what playing it relies on: a path of at least two points, a trajectory of
    /// at least two samples with strictly increasing times, equal lengths, finite
    /// numbers, a positive roll limit.
    pub fn validate(&self) -> Result<()> {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        let p = &self.plan;
        if p.x.len() < 2
            || [&p.y, &p.speed].iter().any(|s| s.len() != p.x.len())
            || ![&p.x, &p.y, &p.speed].iter().all(|s| finite(s))
        {
            return Err(unusable(
                "plan",
                format!(
                    "x, y and speed must be equally long lists of at least two finite numbers (got {}, {} and {})",
                    p.x.len(),
                    p.y.len(),
                    p.speed.len()
                ),
            ));
        }
        let tr = &self.trajectory;
        let n = tr.t.len();
        let series = [&tr.t, &tr.x, &tr.y, &tr.psi, &tr.roll, &tr.steer, &tr.speed, &tr.reference_x, &tr.reference_y];
        if n < 2 || series.iter().any(|s| s.len() != n || !finite(s)) {
            return Err(unusable(
                "trajectory",
                format!("every series must be a list of finite numbers as long as t, of at least two (t has {n})"),
            ));
        }
        if tr.t.windows(2).any(|w| !(w[1] > w[0])) {
            return Err(unusable("trajectory.t", "does not increase strictly".into()));
        }
        let limit = self.metrics.roll_limit_deg;
        if !(limit.is_finite() && limit > 0.0) {
            return Err(unusable("metrics.roll_limit_deg", format!("is {limit}, not a positive angle")));
        }
        Ok(())
    }

    /// The time span [t_0, t_end] of the trajectory (s).
    pub fn span(&self) -> Range<f64> {
        let t = &self.trajectory.t;
        t[0]..t[t.len() - 1]
    }

    /// The pose at `t`, linear between samples; t is clamped to [`Self::span`] (a NaN t
    /// is the start).
    pub fn pose(&self, t: f64) -> Pose {
        let tr = &self.trajectory;
        let span = self.span();
        let t = if t.is_nan() { span.start } else { t.clamp(span.start, span.end) };
        let i = tr.t.partition_point(|&ti| ti <= t).clamp(1, tr.t.len() - 1);
        let f = (t - tr.t[i - 1]) / (tr.t[i] - tr.t[i - 1]);
        let at = |s: &[f64]| s[i - 1] + (s[i] - s[i - 1]) * f;
        Pose { t, x: at(&tr.x), y: at(&tr.y), psi: at(&tr.psi), roll: at(&tr.roll), steer: at(&tr.steer) }
    }
}
