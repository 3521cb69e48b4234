//! The page's presets (`www/presets/`): their format ([`Preset`], docs/presets.md) and
//! the presets that are computed rather than written by hand — the rig's (thesis §10.2,
//! §10.3) and the bicycle's recorded run (§9.9.4) — which `cargo run -p preview-core
//! --example presets` writes and a test keeps current.
//!
//! | file | holds |
//! |---|---|
//! | `format.rs` | [`Preset`], [`RecordedRun`]: the typed preset file |
//! | `bicycle_run.rs` | [`BicycleRun`]: the bicycle's recorded run, with its checks and interpolation |
//! | `rig.rs` | the rig presets, built from the designs and runs of `preview scenario` |
//! | `bicycle.rs` | the chicane preset, from a fresh run of the nonlinear bicycle |

mod bicycle;
mod bicycle_run;
mod format;
mod rig;

pub use bicycle_run::{BicycleRun, PlannedPath, Pose, Trajectory};
pub use format::{Preset, RecordedRun};

use crate::error::{Error, Result};
use serde_json::Value;

/// The computed presets as (file name in `www/presets/`, preset), in menu order.
pub fn generated() -> Result<Vec<(&'static str, Preset)>> {
    let mut presets = rig::presets()?;
    presets.push(bicycle::preset()?);
    Ok(presets)
}

/// `v` as JSON (the presets hold designs and runs of plain numbers and names).
fn json_of<T: serde::Serialize>(v: &T) -> Result<Value> {
    serde_json::to_value(v).map_err(|e| Error::numerical("the preset", format!("does not serialise ({e})")))
}
