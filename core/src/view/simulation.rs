//! The page's closed-loop simulation: the design's plant and controller run sample by
//! sample at the design's Ts over a preset's reference, in pieces (so the page can play
//! and pause in real time); for the rig presets, the rig's test data through the rig
//! ([`crate::rig`]); for the ZMP walk, a footstep plan ([`crate::walking`]). A preset's
//! [`Simulation`] says which; [`Playback`] runs it.
//!
//! The controller receives r(k) = ref((k + N)·Ts), N samples ahead of the plant, whose
//! reference is r_d(k) = ref(k·Ts). The reference is zero before t = 0 and the run starts
//! at rest at t = −N·Ts, so the anticipation before t = 0 is part of the trace.

use crate::design::{Design, Levels, Synthesis};
use crate::error::{Error, Result};
use crate::rig::RigSimulation;
use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::closed_loop::{ClosedLoop, OutputSignal};
use super::reference::{Reference, ReferenceSimulation};
use super::rig::RigRun;
pub use super::trace::{Trace, TraceLabels};
use super::walk::{WalkRun, WalkSimulation};

/// A running simulation.
#[derive(Debug, Clone)]
pub struct Run {
    loop_: ClosedLoop,
    reference: Reference,
    ts: f64,
    preview: usize,
    lr: usize,
    output: OutputSignal,
    /// The first regulated output of the previous sample ([`OutputSignal::value`]).
    previous_z1: f64,
    /// Samples done, counted from t = −N·Ts.
    done: usize,
    /// Samples in the whole run.
    total: usize,
}

impl Run {
    /// Synthesises the design's controller and prepares the run.
    pub fn new(design: &Design, spec: &ReferenceSimulation) -> Result<Self> {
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
            previous_z1: 0.0,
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
            trace.z.0.push(self.output.value(&s, self.previous_z1));
            self.previous_z1 = s.z[0];
            trace.u.0.push(s.u[0]);
            self.done += 1;
        }
        trace
    }

    /// Back to the start, at rest.
    pub fn reset(&mut self) {
        self.loop_.reset();
        self.previous_z1 = 0.0;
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

/// A preset's `"simulation"`, tagged by `kind`: a reference through the design's loop,
/// the rig's test data through the rig, or a footstep plan walked by the servo design.
///
/// ```text
/// {"kind": "reference", "reference": {"kind": "square", …}, "duration_s": 10}
/// {"kind": "rig", "loop": "force", "seed": 537399383, "duration_s": 90, "ripple": false}
/// {"kind": "walk", "plan": {"stride_m": 0.3, …}, "duration_s": 8}
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Simulation {
    Reference(ReferenceSimulation),
    Rig(RigSimulation),
    Walk(WalkSimulation),
}

impl Simulation {
    /// Reads a `"simulation"` object; the error names the field and the kinds there are.
    pub fn from_value(simulation: &Value) -> Result<Self> {
        Simulation::deserialize(simulation).map_err(|e| {
            Error::input(
                "simulation",
                format!("is not a simulation ({e})"),
                "write {\"kind\": \"reference\", \"reference\": {…}, \"duration_s\": …}, {\"kind\": \"rig\", \"loop\": \"force\" or \"preprocessor\", \"seed\": …, \"duration_s\": …} or {\"kind\": \"walk\", \"plan\": {…}, \"duration_s\": …}",
            )
        })
    }

    /// How long the run lasts (s).
    pub fn duration_s(&self) -> f64 {
        match self {
            Simulation::Reference(s) => s.duration_s,
            Simulation::Rig(s) => s.duration_s,
            Simulation::Walk(s) => s.duration_s,
        }
    }
}

/// A preset's simulation running: a reference through the design's loop ([`Run`]), the
/// rig's test data through the rig ([`RigRun`]) or a walk ([`WalkRun`]).
pub enum Playback {
    Reference(Box<Run>),
    Rig(Box<RigRun>),
    Walk(Box<WalkRun>),
}

impl Playback {
    /// The run `simulation` asks for, of `design`'s controller.
    pub fn new(design: &Design, simulation: &Simulation) -> Result<Self> {
        Ok(match simulation {
            Simulation::Reference(spec) => Playback::Reference(Box::new(Run::new(design, spec)?)),
            Simulation::Rig(spec) => Playback::Rig(Box::new(RigRun::new(design, spec)?)),
            Simulation::Walk(spec) => Playback::Walk(Box::new(WalkRun::new(design, spec)?)),
        })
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
