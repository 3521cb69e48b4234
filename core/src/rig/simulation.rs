//! The 1 kHz runs of §10.2.3 and §10.3.3 over the test data, with the runnable low-order
//! controller [`ControllerRuntime`](crate::h2::ControllerRuntime) (Fig. 4.1) in the loop,
//! and their metrics (the analogues of Tables 10.5 and 10.7: mean and peak absolute
//! error, peak current).
//!
//! Timing: at sample k the controller reads y(k) = C·x(k) (the rig's outputs have no
//! feed-through from the currents or the demand) and the newest previewed demand
//! r(k) = d(k + N), the value the plant must match N samples later; it writes u(k), which
//! is held over the sample. The error is d(k) − output(k). Open loop computes the
//! current from the demand with the constant gain of
//! [`RigParameters::static_force_per_amp`](super::RigParameters::static_force_per_amp)
//! (§10.1.5). Force ripple ([`ForceRipple`]) scales each motor's current by its
//! position-dependent gain, which makes the loop time-varying; the runs step the rig
//! state directly rather than through a linear simulation for that reason.

use super::force_control;
use super::model::{RigModel, check_plant};
use super::ripple::ForceRipple;
use super::test_data::HeldData;
use crate::error::{Error, Result};
use crate::h2::{ControllerRuntime, PreviewController};
use crate::linalg::convert::to_dmatrix;
use crate::lti::StateSpace;
use nalgebra::{DMatrix, DVector};
use serde::Serialize;
use std::collections::BTreeMap;

/// The metrics of one run (Tables 10.5 and 10.7).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RunMetrics {
    /// Mean of |error| over the run (N or deg).
    pub mean_abs_error: f64,
    /// Largest |error| (N or deg).
    pub peak_abs_error: f64,
    /// Largest |current| of the motors involved (A).
    pub peak_current: f64,
}

/// A run: the overall metrics and, for the track rods, each side's.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunResult {
    #[serde(flatten)]
    pub overall: RunMetrics,
    /// Per-channel metrics (`left`, `right` for the track rods; empty for the rotary motor).
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub channels: BTreeMap<String, RunMetrics>,
}

/// Running sums for [`RunMetrics`].
#[derive(Debug, Clone, Copy, Default)]
struct Tally {
    sum_abs: f64,
    peak: f64,
    count: usize,
    peak_current: f64,
}

impl Tally {
    fn error(&mut self, e: f64) {
        self.sum_abs += e.abs();
        self.peak = self.peak.max(e.abs());
        self.count += 1;
    }
    fn current(&mut self, i: f64) {
        self.peak_current = self.peak_current.max(i.abs());
    }
    fn metrics(&self) -> RunMetrics {
        RunMetrics {
            mean_abs_error: self.sum_abs / self.count.max(1) as f64,
            peak_abs_error: self.peak,
            peak_current: self.peak_current,
        }
    }
    fn merged(parts: &[Tally]) -> Tally {
        parts.iter().fold(Tally::default(), |t, p| Tally {
            sum_abs: t.sum_abs + p.sum_abs,
            peak: t.peak.max(p.peak),
            count: t.count + p.count,
            peak_current: t.peak_current.max(p.peak_current),
        })
    }
}

/// A discrete system stepped one sample at a time (nalgebra, no allocation per step).
struct Stepper {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    d: DMatrix<f64>,
    x: DVector<f64>,
    next: DVector<f64>,
    y: DVector<f64>,
}

impl Stepper {
    fn new(g: &StateSpace) -> Self {
        let (n, p) = (g.order(), g.outputs());
        Stepper {
            a: to_dmatrix(&g.a),
            b: to_dmatrix(&g.b),
            c: to_dmatrix(&g.c),
            d: to_dmatrix(&g.d),
            x: DVector::zeros(n),
            next: DVector::zeros(n),
            y: DVector::zeros(p),
        }
    }

    /// y = C x + D u.
    fn output(&mut self, u: &DVector<f64>) -> &DVector<f64> {
        self.y.gemv(1.0, &self.c, &self.x, 0.0);
        self.y.gemv(1.0, &self.d, u, 1.0);
        &self.y
    }

    /// x ← 0.
    fn reset(&mut self) {
        self.x.fill(0.0);
    }

    /// x ← A x + B u.
    fn advance(&mut self, u: &DVector<f64>) {
        self.next.gemv(1.0, &self.a, &self.x, 0.0);
        self.next.gemv(1.0, &self.b, u, 1.0);
        std::mem::swap(&mut self.x, &mut self.next);
    }
}

/// How the linear-motor currents are computed in a force run.
#[derive(Debug, Clone, Copy)]
pub enum ForceControl<'a> {
    /// I = demand / (static force per ampere), §10.1.5.
    OpenLoop,
    /// The preview controller K̄ of §10.2.
    Preview(&'a PreviewController),
}

/// What the force and rotary loops share: Gc stepped in time, the open-loop current per
/// newton of force demand (§10.1.5), and the preview controller's runtime, if any.
struct Driven {
    plant: Stepper,
    amps_per_newton: f64,
    runtime: Option<ControllerRuntime>,
    preview: usize,
}

impl Driven {
    fn new(gc: &StateSpace, model: &RigModel, controller: Option<&PreviewController>) -> Self {
        Driven {
            plant: Stepper::new(gc),
            amps_per_newton: 1.0 / model.parameters().static_force_per_amp(),
            runtime: controller.map(PreviewController::runtime),
            preview: controller.map_or(0, |k| k.preview),
        }
    }

    fn reset(&mut self) {
        self.plant.reset();
        if let Some(rt) = self.runtime.as_mut() {
            rt.reset();
        }
    }
}

/// One 1 kHz sample of a force run: the demands, the track-rod forces and the motor
/// currents (before ripple), left then right.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceSample {
    /// Demanded track-rod forces d(k) (N).
    pub demand: [f64; 2],
    /// Track-rod forces Ftl, Ftr (N).
    pub force: [f64; 2],
    /// Linear-motor currents u(k) (A).
    pub current: [f64; 2],
}

/// The force loop of §10.2.3 stepped one sample at a time over test data: Gc with outputs
/// [Ftl, Ftr, xl, xr] ([`force_control::force_closed_loop`]), the currents from K̄ (or
/// open loop), optional ripple; the rotary demand is the test data's steering angle.
pub struct ForceLoop {
    rig: Driven,
    ripple: Option<ForceRipple>,
    u: DVector<f64>,
    zero: DVector<f64>,
}

impl ForceLoop {
    /// The loop at rest.
    pub fn new(gc: &StateSpace, model: &RigModel, control: ForceControl, ripple: Option<&ForceRipple>) -> Result<Self> {
        check_plant(gc, 4, 4, "force run plant")?;
        let controller = match control {
            ForceControl::OpenLoop => None,
            ForceControl::Preview(k) => Some(k),
        };
        Ok(ForceLoop {
            rig: Driven::new(gc, model, controller),
            ripple: ripple.copied(),
            u: DVector::zeros(3),
            zero: DVector::zeros(3),
        })
    }

    /// The samples the controller looks ahead (0 open loop).
    pub fn preview(&self) -> usize {
        self.rig.preview
    }

    /// Back to rest.
    pub fn reset(&mut self) {
        self.rig.reset();
    }

    /// Sample `k` of `data` (which needs k + N < its length): reads the outputs, computes
    /// the currents and advances the rig.
    pub fn step(&mut self, data: &HeldData, k: usize) -> Result<ForceSample> {
        let rig = &mut self.rig;
        check_sample(data, k, rig.preview)?;
        let mut y = [0.0; 4];
        y.copy_from_slice(rig.plant.output(&self.zero).as_slice());
        let demand = [data.left_force[k], data.right_force[k]];
        let mut current = [demand[0] * rig.amps_per_newton, demand[1] * rig.amps_per_newton];
        if let Some(rt) = rig.runtime.as_mut() {
            // y of Table 10.4: [xl, xr, Ftl, Ftr, θd].
            let meas: [f64; force_control::CHANNELS.y] = [y[2], y[3], y[0], y[1], data.steering_rad[k]];
            let ahead = [data.left_force[k + rig.preview], data.right_force[k + rig.preview]];
            rt.step(&meas, &ahead, &mut current)?;
        }
        for side in 0..2 {
            let factor = self.ripple.map_or(1.0, |r| r.gain(side, y[2 + side]));
            self.u[side] = current[side] * factor;
        }
        self.u[2] = data.steering_rad[k];
        rig.plant.advance(&self.u);
        Ok(ForceSample { demand, force: [y[0], y[1]], current })
    }
}

/// A force run over `data` (held to 1 kHz with at least N extra samples): [`ForceLoop`]
/// over every sample, with its metrics.
pub fn force_run(
    gc: &StateSpace,
    model: &RigModel,
    data: &HeldData,
    control: ForceControl,
    ripple: Option<&ForceRipple>,
) -> Result<RunResult> {
    let mut rig = ForceLoop::new(gc, model, control, ripple)?;
    let steps = run_length(data, rig.preview())?;
    let mut tallies = [Tally::default(); 2];
    for k in 0..steps {
        let s = rig.step(data, k)?;
        for (side, tally) in tallies.iter_mut().enumerate() {
            tally.error(s.demand[side] - s.force[side]);
            tally.current(s.current[side]);
        }
    }
    Ok(RunResult {
        overall: Tally::merged(&tallies).metrics(),
        channels: BTreeMap::from([("left".into(), tallies[0].metrics()), ("right".into(), tallies[1].metrics())]),
    })
}

/// One 1 kHz sample of a rotary run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotarySample {
    /// The steering demand d(k) (rad).
    pub demand: f64,
    /// The demand fed to the PID: d(k) raw, or the pre-processor's r̃(k) (rad).
    pub modified: f64,
    /// The rotary angle θs (rad).
    pub angle: f64,
    /// The rotary motor current IMotorrot (A).
    pub current: f64,
}

/// The rotary loop of §10.3.3 stepped one sample at a time over test data: Gc with
/// outputs [θs, IMotorrot] ([`super::preprocessor::rotary_closed_loop`]); the linear
/// motors are driven open loop from the force demands; the PID is fed the raw demand, or
/// the pre-processor's r̃.
pub struct RotaryLoop {
    rig: Driven,
    u: DVector<f64>,
}

impl RotaryLoop {
    /// The loop at rest.
    pub fn new(gc: &StateSpace, model: &RigModel, preprocessor: Option<&PreviewController>) -> Result<Self> {
        check_plant(gc, 2, 1, "rotary run plant")?;
        Ok(RotaryLoop { rig: Driven::new(gc, model, preprocessor), u: DVector::zeros(3) })
    }

    /// The samples the pre-processor looks ahead (0 without it).
    pub fn preview(&self) -> usize {
        self.rig.preview
    }

    /// Back to rest.
    pub fn reset(&mut self) {
        self.rig.reset();
    }

    /// Sample `k` of `data` (which needs k + N < its length).
    pub fn step(&mut self, data: &HeldData, k: usize) -> Result<RotarySample> {
        let rig = &mut self.rig;
        check_sample(data, k, rig.preview)?;
        self.u[0] = data.left_force[k] * rig.amps_per_newton;
        self.u[1] = data.right_force[k] * rig.amps_per_newton;
        self.u[2] = match rig.runtime.as_mut() {
            None => data.steering_rad[k],
            Some(rt) => {
                let mut modified = [0.0];
                rt.step(&[], &[data.steering_rad[k + rig.preview]], &mut modified)?;
                modified[0]
            }
        };
        let y = rig.plant.output(&self.u);
        let (angle, current) = (y[0], y[1]);
        rig.plant.advance(&self.u);
        Ok(RotarySample { demand: data.steering_rad[k], modified: self.u[2], angle, current })
    }
}

/// A rotary run over `data`: [`RotaryLoop`] over every sample, errors in degrees,
/// current in A.
pub fn rotary_run(
    gc: &StateSpace,
    model: &RigModel,
    data: &HeldData,
    preprocessor: Option<&PreviewController>,
) -> Result<RunResult> {
    let mut rig = RotaryLoop::new(gc, model, preprocessor)?;
    let steps = run_length(data, rig.preview())?;
    let mut tally = Tally::default();
    for k in 0..steps {
        let s = rig.step(data, k)?;
        tally.error((s.demand - s.angle).to_degrees());
        tally.current(s.current);
    }
    Ok(RunResult { overall: tally.metrics(), channels: BTreeMap::new() })
}

/// Sample `k` and the value N ahead of it are in `data`.
fn check_sample(data: &HeldData, k: usize, preview: usize) -> Result<()> {
    let total = [data.steering_rad.len(), data.left_force.len(), data.right_force.len()].into_iter().min().unwrap_or(0);
    if k + preview < total {
        Ok(())
    } else {
        Err(Error::input(
            "test data",
            format!("sample {k} with a preview of {preview} samples is past its {total} samples"),
            "step only the samples run_length gives (hold the data with N extra samples)",
        ))
    }
}

/// The number of samples of a run that previews `preview` samples ahead (the data less
/// its N extra samples), after checking that the three signals have equal lengths.
pub fn run_length(data: &HeldData, preview: usize) -> Result<usize> {
    let total = data.steering_rad.len();
    if data.left_force.len() != total || data.right_force.len() != total {
        return Err(Error::dimension(
            "test data",
            format!("{total} samples of each force, like the steering angle"),
            format!("{} and {}", data.left_force.len(), data.right_force.len()),
            "hold all three signals with TestData::held",
        ));
    }
    if total <= preview {
        return Err(Error::input(
            "test data",
            format!("{total} samples cannot feed a preview of {preview} samples"),
            "hold the test data with at least N extra samples (TestData::held(ts, N))",
        ));
    }
    Ok(total - preview)
}
