//! The power-steering test rig of thesis chapter 10 and Appendix B.2: a linear model of
//! the rig, its existing rotary PID loop, and the two preview designs of §10.2 (track-rod
//! force control) and §10.3 (rotary preview pre-processor), run at 1 kHz over synthetic
//! "standard test data".
//!
//! | file | holds |
//! |---|---|
//! | `parameters.rs` | [`RigParameters`]: Table 10.2 with the Table 10.3 replacements, each with its source and unit |
//! | `model.rs` | [`RigModel`]: the sixteen equations of App. B.2 as M q̈ + D q̇ + K q = F τ, and a state space with named outputs ([`Signal`]) |
//! | `pid.rs` | [`RotaryPid`]: the existing rotary PID-with-feedforward loop at 1 ms, and the closed loop Gc ([`closed_loop`]) |
//! | `test_data.rs` | [`TestData`]: the seeded synthetic standard test data (20 Hz held to 1 kHz, curb strikes at 57 s and 64 s) |
//! | `design.rs` | [`RigDesign`]: a rig design as `preview synth` design JSON, and its synthesis |
//! | [`force_control`] | §10.2: the H2 output-feedback preview design of Fig. 10.6, N = 25 |
//! | [`preprocessor`] | §10.3: the H2 preview pre-processor of Fig. 10.11, N = 25 |
//! | `ripple.rs` | [`ForceRipple`]: the ±10 % position-dependent force-current gain of the linear motors (Fig. 10.9) |
//! | `simulation.rs` | the 1 kHz loops ([`ForceLoop`], [`RotaryLoop`]), whole runs and their Table 10.5 / 10.7 metrics ([`RunResult`]) |
//! | `runs.rs` | [`RigRuns`]: the runs `preview scenario rig-force` and `rig-preprocessor` print |
//! | `playback.rs` | [`RigSimulation`]: a rig preset's `"simulation"`, what the page plays |
//!
//! The two designs are modules of their own ([`force_control`], [`preprocessor`]): each
//! has its plant, weights, channels and preview length under the same names.

mod design;
pub mod force_control;
mod model;
mod parameters;
mod pid;
mod playback;
pub mod preprocessor;
mod ripple;
mod runs;
mod simulation;
mod test_data;

pub use design::{RigDesign, Synthesised};
pub use model::{RigModel, Signal};
pub use parameters::RigParameters;
pub use pid::{RotaryPid, SAMPLE_TIME, closed_loop};
pub use playback::{RigLoop, RigSimulation};
pub use ripple::{ForceRipple, frozen_ripple_loop};
pub use runs::RigRuns;
pub use simulation::{
    ForceControl, ForceLoop, ForceSample, RotaryLoop, RotarySample, RunMetrics, RunResult, force_run, rotary_run,
    run_length,
};
pub use test_data::{CURB_STRIKES, DATA_RATE_HZ, HeldData, STANDARD_DURATION, STANDARD_SEED, TestData, peak};
