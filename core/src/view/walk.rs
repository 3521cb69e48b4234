//! The ZMP walk preset's simulation: the page's `servo` design (the cart-table model,
//! [`crate::walking`]) walks a footstep plan, and the trace shows the sideways motion,
//! the classic picture of ZMP preview control: the ZMP reference jumping from foot to
//! foot, the ZMP following it, and the centre of mass swaying less and earlier.
//!
//! The walk runs the design's full-information gains in Katayama's summed form
//! ([`ServoGains`]) on the design's plant G, whose first state is taken as the centre
//! of mass (as in the cart-table model's `[c, ċ, c̈]`). The whole walk is computed when
//! the run starts (it costs O(N) a sample) and handed out in pieces.

use crate::design::setup::read_setup;
use crate::design::{Design, Levels, Norm, Synthesis};
use crate::error::{Error, Result};
use crate::preview::Information;
use crate::setups::{ServoGains, Setup};
use crate::walking::{FootstepPlan, WalkTrace, walk};
use serde::{Deserialize, Serialize};

use super::series::Series;
use super::trace::{Trace, TraceLabels};

/// The sideways axis of the walk's `[forward, sideways]` traces.
const SIDEWAYS: usize = 1;

/// A `"kind": "walk"` simulation: the footstep plan and how long it lasts
/// ([`FootstepPlan::duration_s`], which the page shows before the walk is computed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WalkSimulation {
    pub plan: FootstepPlan,
    pub duration_s: f64,
}

impl WalkSimulation {
    /// An error naming the field unless the plan is valid and `duration_s` is its length.
    pub fn validate(&self) -> Result<()> {
        self.plan.validate("simulation.plan")?;
        let lasts = self.plan.duration_s();
        if !((self.duration_s - lasts).abs() <= 1e-9 * lasts) {
            return Err(Error::input(
                "simulation.duration_s",
                format!("is {} s but the footstep plan lasts {lasts} s", self.duration_s),
                format!("set it to {lasts}"),
            ));
        }
        Ok(())
    }
}

/// A walk being played.
pub struct WalkRun {
    trace: WalkTrace,
    done: usize,
}

/// An error unless `design` is an H2 full-information `servo` design with one control.
fn servo_plant(design: &Design) -> Result<crate::lti::StateSpace> {
    let not_servo = || {
        Error::input(
            "setup.kind",
            "the walk runs a servo design (the cart-table model)",
            "choose the ZMP walking preset, or set setup.kind to \"servo\"",
        )
    };
    let setup = design.setup.as_ref().ok_or_else(not_servo)?;
    let Setup::Servo(servo) = read_setup(setup, design.ts)? else { return Err(not_servo()) };
    if design.norm != Norm::H2 || design.information != Information::Full {
        let field = if design.norm != Norm::H2 { "norm" } else { "information" };
        return Err(Error::input(
            field,
            "the walk runs the H2 full-information servo controller in its summed form",
            "choose H2 and full information to play the walk",
        ));
    }
    if servo.g.inputs() != 1 {
        return Err(Error::input("setup.G", "the walk needs one control (the jerk)", "give the cart-table model"));
    }
    Ok(servo.g)
}

impl WalkRun {
    /// Synthesises `design` (a servo design) and walks the simulation's plan.
    pub fn new(design: &Design, simulation: &WalkSimulation) -> Result<Self> {
        simulation.validate()?;
        let plan = &simulation.plan;
        let g = servo_plant(design)?;
        let k = Synthesis::of(design, Levels::AsAsked)?;
        let gain = k
            .full_information_gain
            .as_ref()
            .ok_or_else(|| Error::numerical("the walk", "the design has no full-information gain"))?;
        let gains = ServoGains::from_gain(gain, 1, k.preview())?;
        Ok(WalkRun { trace: walk(&g, &gains, plan), done: 0 })
    }

    /// The next `steps` samples (fewer at the end, none after it).
    pub fn advance(&mut self, steps: usize) -> Trace {
        let range = self.done..(self.done + steps).min(self.total());
        self.done = range.end;
        let side = |v: &[[f64; 2]]| Series(v[range.clone()].iter().map(|p| p[SIDEWAYS]).collect());
        let t = &self.trace;
        Trace {
            t: Series(t.t[range.clone()].to_vec()),
            r: side(&t.zmp_reference),
            z: side(&t.zmp),
            u: side(&t.jerk),
            extra: side(&t.com),
            labels: None,
        }
    }

    pub fn reset(&mut self) {
        self.done = 0;
    }

    pub fn total(&self) -> usize {
        self.trace.t.len()
    }

    pub fn done(&self) -> usize {
        self.done
    }

    /// What the trace's series are.
    pub fn labels(&self) -> TraceLabels {
        TraceLabels {
            title: "Walking: sideways ZMP and centre of mass".into(),
            reference: "ZMP reference (m)".into(),
            output: "ZMP (m)".into(),
            control: "jerk (m/s³)".into(),
            extra: "centre of mass (m)".into(),
        }
    }
}
