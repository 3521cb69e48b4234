//! The rig presets' `"simulation"` block, the page's playback of a rig design: which loop
//! it plays and the test data, regenerated from its seed, that it plays at 1 kHz.

use super::pid::SAMPLE_TIME;
use super::test_data::{HeldData, STANDARD_DURATION, STANDARD_SEED, TestData};
use crate::error::Result;
use serde::{Deserialize, Serialize};

/// Which rig loop a page simulation plays.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RigLoop {
    /// §10.2: the linear-motor currents from the force controller.
    Force,
    /// §10.3: the rotary demand through the pre-processor.
    Preprocessor,
}

/// A rig preset's `"simulation"` (`"kind": "rig"`): the test data, regenerated from its seed, played at
/// 1 kHz through the rig with the controller designed on the page.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigSimulation {
    /// The loop played.
    #[serde(rename = "loop")]
    pub rig_loop: RigLoop,
    /// The test data's seed ([`STANDARD_SEED`] for the standard data).
    pub seed: u64,
    /// Its length (s).
    pub duration_s: f64,
    /// With the ±10 % force ripple of [`ForceRipple::thesis`](super::ForceRipple::thesis)
    /// (force loop only).
    #[serde(default)]
    pub ripple: bool,
}

impl RigSimulation {
    /// The standard test data through `rig_loop`, without ripple.
    pub fn standard(rig_loop: RigLoop) -> Self {
        RigSimulation { rig_loop, seed: STANDARD_SEED, duration_s: STANDARD_DURATION, ripple: false }
    }

    /// The test data held to 1 kHz with `preview` extra samples (the last preview window).
    pub fn data(&self, preview: usize) -> Result<HeldData> {
        Ok(TestData::generate(self.seed, self.duration_s)?.held(SAMPLE_TIME, preview))
    }
}
