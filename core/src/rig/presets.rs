//! The rig's page presets, `www/presets/rig-force.json` and `www/presets/rig-preprocessor.json`,
//! built from the designs and runs that `preview scenario` prints.

use super::playback::{RigLoop, RigSimulation};
use super::runs::{RigRuns, to_value};
use super::{force_control, preprocessor};
use crate::error::Result;
use serde_json::{Value, json};

/// The page presets `www/presets/rig-force.json` and `www/presets/rig-preprocessor.json`
/// as (file name, JSON), in the page's preset schema `{name, description, design,
/// simulation, steps}`: `design` is the `preview synth` JSON (docs/cli.md), `steps` the
/// preview lengths of the step-response chart, `simulation` a [`RigSimulation`]. Beside
/// them, `walkthrough` (the design in steps, as text) and `runs` (what `preview
/// scenario` prints for the preset's design, for reference).
pub fn presets() -> Result<Vec<(&'static str, Value)>> {
    let force = RigRuns::force()?;
    let pre = RigRuns::preprocessor()?;
    let force_preset = json!({
        "name": "Rig: track-rod force control",
        "description": "Thesis §10.2: H2 output-feedback preview control of the two track-rod forces of the power-steering test rig by the linear-motor currents, N = 25 at 1 kHz, with the printed filters Wwr, Wwd, Wwy, We, Wu (Fig. 10.6). Plant inputs [r: demanded Ftl, Ftr (N); w: θd, wd (2), wy (5); u: IMotorl, IMotorr (A)], outputs [z: Φr − F (2), u (2); y: xl, xr (m), Ftl, Ftr (N), θd (rad)]. The simulation plays the 90 s standard test data through the rig with the controller designed here (left track rod shown).",
        "design": to_value(&force.design.design)?,
        "steps": [0, 10, force_control::PREVIEW],
        "simulation": to_value(&RigSimulation::standard(RigLoop::Force))?,
        "walkthrough": [
            "Model the rig from the sixteen equations of App. B.2 (Table 10.2 with the Table 10.3 replacements) and close the existing rotary PID loop at 1 ms: Gc.",
            "Build the generalised plant of Fig. 10.6 on Gc: z = [Φr − F; u], y = [xl, xr, Ftl, Ftr, θd].",
            "Shape the inputs with Ww = diag(Wwr, Wwd, Wwd, Wwy) and the outputs with Wz = diag(We, We, Wu, Wu).",
            "Synthesise the H2 output-feedback preview controller with N = 25 (γ%,imp ≈ 99.7 %).",
            "Play the standard test data at 1 kHz open loop and closed loop, with and without ±10 % force ripple.",
        ],
        "runs": force.runs_json()?,
    });
    let pre_preset = json!({
        "name": "Rig: rotary preview pre-processor",
        "description": "Thesis §10.3: an H2 feedforward preview pre-processor that modifies the steering demand fed to the rig's existing PID loop Gc so that the rotary motor follows the previewed demand, N = 25 at 1 kHz, We = 1e3, Wr = 1 (Fig. 10.11). Plant inputs [r: demanded angle (rad); u: modified demand (rad)], outputs [z: Φr − θs, IMotorrot (A)]. The simulation plays the 90 s standard test data through the rig with the pre-processor designed here (the linear motors open loop).",
        "design": to_value(&pre.design.design)?,
        "steps": [0, 10, preprocessor::PREVIEW],
        "simulation": to_value(&RigSimulation::standard(RigLoop::Preprocessor))?,
        "walkthrough": [
            "Model the rig and close the existing rotary PID loop at 1 ms: Gc from the demand to the rotary angle and current.",
            "Form the pre-processing problem of Fig. 10.11: z = [We·(Φr − θs); IMotorrot], no measurement (feedforward).",
            "Synthesise the H2 feedforward preview controller with We = 1e3, Wr = 1, N = 25.",
            "Feed the pre-processed demand r̃ to the PID loop and compare with the raw demand over the test data.",
        ],
        "runs": pre.runs_json()?,
    });
    Ok(vec![("rig-force.json", force_preset), ("rig-preprocessor.json", pre_preset)])
}
