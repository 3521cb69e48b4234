//! The page's closed-loop simulation: the design's plant and controller run sample by
//! sample at the design's Ts over a preset's reference, in pieces (so the page can play
//! and pause in real time); or, for the rig presets, the rig's test data through the rig
//! ([`crate::rig`]). [`Playback`] is either, as a preset's `"simulation"` asks.
//!
//! The controller receives r(k) = ref((k + N)·Ts), N samples ahead of the plant, whose
//! reference is r_d(k) = ref(k·Ts). The reference is zero before t = 0 and the run starts
//! at rest at t = −N·Ts, so the anticipation before t = 0 is part of the trace.

use crate::design::{Design, Levels, Synthesis};
use crate::error::{Error, Result};
use crate::rig::RigSimulation;
use serde_json::Value;

use super::closed_loop::{ClosedLoop, OutputSignal};
use super::reference::{Reference, SimulationSpec};
use super::rig::RigRun;
pub use super::trace::{Trace, TraceLabels};
use super::walk::WalkRun;

/// A running simulation.
#[derive(Debug, Clone)]
pub struct Run {
    loop_: ClosedLoop,
    reference: Reference,
    ts: f64,
    preview: usize,
    lr: usize,
    output: OutputSignal,
    /// Samples done, counted from t = −N·Ts.
    done: usize,
    /// Samples in the whole run.
    total: usize,
}

impl Run {
    /// Synthesises the design's controller and prepares the run.
    pub fn new(design: &Design, spec: &SimulationSpec) -> Result<Self> {
        spec.validate()?;
        let k = Synthesis::of(design, Levels::AsAsked)?;
        let total = k.preview() + (spec.duration_s / design.ts).round() as usize + 1;
        Ok(Run {
            loop_: ClosedLoop::new(design, &k.controller)?,
            reference: spec.reference.clone(),
            ts: design.ts,
            preview: k.preview(),
            lr: k.controller.previewed,
            output: OutputSignal::of(design),
            done: 0,
            total,
        })
    }

    /// The next `steps` samples (fewer at the end of the run, none after it).
    pub fn advance(&mut self, steps: usize) -> Trace {
        let count = steps.min(self.total - self.done);
        let mut trace = Trace::default();
        let mut r_new = vec![0.0; self.lr];
        for _ in 0..count {
            let k = self.done as f64 - self.preview as f64;
            let ahead = (k + self.preview as f64) * self.ts;
            r_new[0] = if ahead < 0.0 { 0.0 } else { self.reference.at(ahead) };
            let s = self.loop_.step(&r_new);
            trace.t.0.push(k * self.ts);
            trace.r.0.push(s.r_delayed[0]);
            trace.z.0.push(self.output.value(&s));
            trace.u.0.push(s.u[0]);
            self.done += 1;
        }
        trace
    }

    /// Back to the start, at rest.
    pub fn reset(&mut self) {
        self.loop_.reset();
        self.done = 0;
    }

    /// Samples in the whole run and samples done.
    pub fn total(&self) -> usize {
        self.total
    }

    pub fn done(&self) -> usize {
        self.done
    }
}

/// A preset's simulation running: a reference through the design's loop ([`Run`]), or
/// the rig's test data through the rig ([`RigRun`]).
pub enum Playback {
    Reference(Box<Run>),
    Rig(Box<RigRun>),
    Walk(Box<WalkRun>),
}

impl Playback {
    /// `simulation` is `{"reference": {…}, "duration_s": …}`, a rig preset's
    /// `{"rig": "force" | "preprocessor", "seed": …, "duration_s": …, "ripple": …}` or the
    /// ZMP walk's `{"walk": {footstep plan}}` ([`WalkRun`]).
    pub fn new(design: &Design, simulation: &Value) -> Result<Self> {
        let unreadable = |what: &str, fix: &str, e: serde_json::Error| {
            Error::input("simulation", format!("is not {what} ({e})"), fix)
        };
        if simulation.get("rig").is_some() {
            let spec: RigSimulation = serde_json::from_value(simulation.clone()).map_err(|e| {
                let fix =
                    "write {\"rig\": \"force\" or \"preprocessor\", \"seed\": …, \"duration_s\": …, \"ripple\": false}";
                unreadable("a rig simulation", fix, e)
            })?;
            return Ok(Playback::Rig(Box::new(RigRun::new(design, &spec)?)));
        }
        if let Some(walk) = simulation.get("walk") {
            let plan = serde_json::from_value(walk.clone()).map_err(|e| {
                let fix = "write {\"walk\": {\"stride_m\", \"width_m\", \"period_s\", \"steps\", \"stand_s\"}}";
                unreadable("a footstep plan", fix, e)
            })?;
            return Ok(Playback::Walk(Box::new(WalkRun::new(design, &plan)?)));
        }
        let spec: SimulationSpec = serde_json::from_value(simulation.clone())
            .map_err(|e| unreadable("a simulation", "write {\"reference\": {\"kind\": …}, \"duration_s\": …}", e))?;
        Ok(Playback::Reference(Box::new(Run::new(design, &spec)?)))
    }

    /// The next `steps` samples (fewer at the end of the run, none after it).
    pub fn advance(&mut self, steps: usize) -> Result<Trace> {
        match self {
            Playback::Reference(run) => Ok(run.advance(steps)),
            Playback::Rig(run) => run.advance(steps),
            Playback::Walk(run) => Ok(run.advance(steps)),
        }
    }

    /// Back to the start, at rest.
    pub fn reset(&mut self) {
        match self {
            Playback::Reference(run) => run.reset(),
            Playback::Rig(run) => run.reset(),
            Playback::Walk(run) => run.reset(),
        }
    }

    /// Samples in the whole run.
    pub fn total(&self) -> usize {
        match self {
            Playback::Reference(run) => run.total(),
            Playback::Rig(run) => run.total(),
            Playback::Walk(run) => run.total(),
        }
    }

    /// Samples done so far.
    pub fn done(&self) -> usize {
        match self {
            Playback::Reference(run) => run.done(),
            Playback::Rig(run) => run.done(),
            Playback::Walk(run) => run.done(),
        }
    }

    /// What the trace's series are.
    pub fn labels(&self) -> TraceLabels {
        match self {
            Playback::Reference(_) => TraceLabels::default(),
            Playback::Rig(run) => run.labels(),
            Playback::Walk(run) => run.labels(),
        }
    }
}
