//! The named scenarios of `preview scenario NAME`: each runs a worked example of the
//! thesis in closed loop and returns its headline numbers as JSON.

use crate::bicycle::scenarios;
use crate::error::{Error, Result};
use crate::rig;
use crate::walking;
use serde_json::Value;

/// The scenario names, in the order `preview --help` lists them.
pub const NAMES: [&str; 6] =
    ["rig-force", "rig-preprocessor", "bicycle-chicane", "bicycle-curvature", "bicycle-tight-chicane", "zmp-walking"];

/// Runs the scenario called `name`.
/// - `rig-force`: §10.2 track-rod force control, runs `open_loop`, `closed_loop`,
///   `open_loop_ripple`, `closed_loop_ripple` (Table 10.5).
/// - `rig-preprocessor`: §10.3 rotary pre-processor, runs `raw`, `preprocessed`
///   (Table 10.7).
/// - `bicycle-chicane`, `bicycle-curvature`, `bicycle-tight-chicane`: the manoeuvres of
///   Figs. 9.9–9.11 tracked by the gain-scheduled FI H2 preview controller.
/// - `zmp-walking`: ZMP preview control of a walking robot (Kajita et al. 2003), the
///   summed-form gains and the ZMP errors of a footstep walk.
pub fn run(name: &str) -> Result<Value> {
    match name {
        "rig-force" => rig::RigRuns::force()?.to_json(),
        "rig-preprocessor" => rig::RigRuns::preprocessor()?.to_json(),
        "bicycle-chicane" | "bicycle-curvature" | "bicycle-tight-chicane" => {
            let (run, _) = scenarios::run_named(name)?;
            serde_json::to_value(&run.metrics).map_err(|e| Error::numerical("scenario metrics", e.to_string()))
        }
        "zmp-walking" => walking::ZmpWalking::kajita().to_json(),
        _ => Err(Error::input(
            "scenario",
            format!("\"{name}\" is not a scenario"),
            format!("use one of {}", NAMES.join(", ")),
        )),
    }
}
