//! The rig presets' simulation: the standard test data, regenerated
//! from its seed ([`RigSimulation`]), played at 1 kHz through the rig closed loop Gc with
//! the controller designed on the page: the core's [`ForceLoop`] (§10.2.3) and
//! [`RotaryLoop`] (§10.3.3), stepped in pieces so the page can play and pause.
//!
//! The page's design is the preset's `preview synth` design, perhaps with another N or
//! other weights; its H2 output-feedback synthesis gives the runnable low-order controller
//! K̄ (4.42) that the loop runs. The trace is the left track rod (demand, force, current)
//! or the rotary motor (demand, angle, current), from t = 0.

use crate::design::{Design, Norm};
use crate::error::{Error, Result};
use crate::preview::Channels;
use crate::preview::Information;
use crate::rig::{
    ForceControl, ForceLoop, ForceRipple, HeldData, RigDesign, RigLoop, RigModel, RigSimulation, RotaryLoop,
    SAMPLE_TIME, force_control, preprocessor, run_length,
};

use super::trace::{Trace, TraceLabels};

/// The rig loop being played.
enum Loop {
    Force(ForceLoop),
    Rotary(RotaryLoop),
}

/// A running rig simulation.
pub struct RigRun {
    rig: Loop,
    data: HeldData,
    done: usize,
    total: usize,
}

/// The channels the rig loop `rig` feeds its controller.
fn channels_of(rig: RigLoop) -> Channels {
    match rig {
        RigLoop::Force => force_control::CHANNELS,
        RigLoop::Preprocessor => preprocessor::CHANNELS,
    }
}

/// The page's design can run in the rig: H2 output feedback at 1 ms on a plant with the
/// rig loop's channels.
fn check_design(design: &Design, spec: &RigSimulation) -> Result<()> {
    if (design.ts - SAMPLE_TIME).abs() > 1e-12 {
        return Err(Error::input(
            "Ts",
            format!("is {} s but the rig runs at 1 kHz", design.ts),
            "set Ts to 0.001 to play the rig's test data",
        ));
    }
    if design.norm != Norm::H2 || design.information != Information::Output {
        let field = if design.norm != Norm::H2 { "norm" } else { "information" };
        return Err(Error::input(
            field,
            "the rig simulation runs the H2 output-feedback low-order controller K̄ (4.42)",
            "choose H2 and output feedback to play the rig's test data",
        ));
    }
    let (want, got) = (channels_of(spec.rig_loop), design.channels());
    if (want.r, want.u, want.y) != (got.r, got.u, got.y) {
        return Err(Error::input(
            "plant.inputs",
            format!(
                "has r = {}, u = {}, y = {} but the rig loop needs r = {}, u = {}, y = {}",
                got.r, got.u, got.y, want.r, want.u, want.y
            ),
            "keep the rig preset's plant (change N or the weights, not its channels)",
        ));
    }
    if spec.ripple && spec.rig_loop == RigLoop::Preprocessor {
        return Err(Error::input(
            "simulation.ripple",
            "the pre-processor runs drive the linear motors open loop, without ripple",
            "set \"ripple\": false for \"loop\": \"preprocessor\"",
        ));
    }
    Ok(())
}

impl RigRun {
    /// Synthesises the design's controller and prepares the run over the spec's data.
    pub fn new(design: &Design, spec: &RigSimulation) -> Result<Self> {
        check_design(design, spec)?;
        let k = RigDesign { design: design.clone() }.synthesise()?.controller;
        let model = RigModel::thesis();
        let data = spec.data(k.preview)?;
        let rig = match spec.rig_loop {
            RigLoop::Force => {
                let ripple = spec.ripple.then(ForceRipple::thesis);
                let gc = force_control::force_closed_loop()?;
                Loop::Force(ForceLoop::new(&gc, &model, ForceControl::Preview(&k), ripple.as_ref())?)
            }
            RigLoop::Preprocessor => {
                Loop::Rotary(RotaryLoop::new(&preprocessor::rotary_closed_loop()?, &model, Some(&k))?)
            }
        };
        let total = run_length(&data, k.preview)?;
        Ok(RigRun { rig, data, done: 0, total })
    }

    /// The next `steps` samples (fewer at the end of the run, none after it).
    pub fn advance(&mut self, steps: usize) -> Result<Trace> {
        let count = steps.min(self.total - self.done);
        let mut trace = Trace::default();
        for k in self.done..self.done + count {
            let (demand, output, current) = match &mut self.rig {
                Loop::Force(rig) => {
                    let s = rig.step(&self.data, k)?;
                    (s.demand[0], s.force[0], s.current[0])
                }
                Loop::Rotary(rig) => {
                    let s = rig.step(&self.data, k)?;
                    (s.demand.to_degrees(), s.angle.to_degrees(), s.current)
                }
            };
            trace.t.0.push(k as f64 * self.data.ts);
            trace.r.0.push(demand);
            trace.z.0.push(output);
            trace.u.0.push(current);
        }
        self.done += count;
        Ok(trace)
    }

    /// Back to the start, at rest.
    pub fn reset(&mut self) {
        match &mut self.rig {
            Loop::Force(rig) => rig.reset(),
            Loop::Rotary(rig) => rig.reset(),
        }
        self.done = 0;
    }

    pub fn total(&self) -> usize {
        self.total
    }

    pub fn done(&self) -> usize {
        self.done
    }

    /// What the trace's series are.
    pub fn labels(&self) -> TraceLabels {
        let labels = |title: &str, output: &str, control: &str| TraceLabels {
            title: title.into(),
            reference: "demand".into(),
            output: output.into(),
            control: control.into(),
            extra: String::new(),
        };
        match self.rig {
            Loop::Force(_) => labels("Left track rod: demanded and achieved force", "force (N)", "current (A)"),
            Loop::Rotary(_) => labels("Rotary motor: demanded and achieved angle", "angle (deg)", "motor current (A)"),
        }
    }
}
