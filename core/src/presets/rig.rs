//! The rig's page presets, `rig-force.json` and `rig-preprocessor.json` (thesis §10.2,
//! §10.3), built from the designs and runs that `preview scenario` prints.

use super::format::Preset;
use super::json_of;
use crate::error::Result;
use crate::rig::{RigLoop, RigRuns, RigSimulation};
use crate::view::simulation::Simulation;

/// The rig presets as (file name, preset): the design of [`RigRuns`], the standard test
/// data through its loop, and its runs for reference.
pub fn presets() -> Result<Vec<(&'static str, Preset)>> {
    let force = RigRuns::force()?;
    let pre = RigRuns::preprocessor()?;
    Ok(vec![
        (
            "rig-force.json",
            preset("Rig: track-rod force control", FORCE_DESCRIPTION, &FORCE_WALKTHROUGH, &force, RigLoop::Force)?,
        ),
        (
            "rig-preprocessor.json",
            preset(
                "Rig: rotary preview pre-processor",
                PREPROCESSOR_DESCRIPTION,
                &PREPROCESSOR_WALKTHROUGH,
                &pre,
                RigLoop::Preprocessor,
            )?,
        ),
    ])
}

/// The preset of `runs`' design, with the step responses at N = 0, 10 and the design's
/// N, playing the standard test data through `rig_loop`.
fn preset(name: &str, description: &str, walkthrough: &[&str], runs: &RigRuns, rig_loop: RigLoop) -> Result<Preset> {
    let design = &runs.design.design;
    Ok(Preset {
        name: name.into(),
        description: description.into(),
        design: json_of(design)?,
        steps: vec![0, 10, design.preview],
        simulation: Some(Simulation::Rig(RigSimulation::standard(rig_loop))),
        recording: None,
        walkthrough: walkthrough.iter().map(|line| line.to_string()).collect(),
        runs: Some(runs.runs_json()?),
    })
}

const FORCE_DESCRIPTION: &str = "Thesis §10.2: H2 output-feedback preview control of the two track-rod forces of the power-steering test rig by the linear-motor currents, N = 25 at 1 kHz, with the printed filters Wwr, Wwd, Wwy, We, Wu (Fig. 10.6). Plant inputs [r: demanded Ftl, Ftr (N); w: θd, wd (2), wy (5); u: IMotorl, IMotorr (A)], outputs [z: Φr − F (2), u (2); y: xl, xr (m), Ftl, Ftr (N), θd (rad)]. The simulation plays the 90 s standard test data through the rig with the controller designed here (left track rod shown).";

const FORCE_WALKTHROUGH: [&str; 5] = [
    "Model the rig from the sixteen equations of App. B.2 (Table 10.2 with the Table 10.3 replacements) and close the existing rotary PID loop at 1 ms: Gc.",
    "Build the generalised plant of Fig. 10.6 on Gc: z = [Φr − F; u], y = [xl, xr, Ftl, Ftr, θd].",
    "Shape the inputs with Ww = diag(Wwr, Wwd, Wwd, Wwy) and the outputs with Wz = diag(We, We, Wu, Wu).",
    "Synthesise the H2 output-feedback preview controller with N = 25 (γ%,imp ≈ 99.7 %).",
    "Play the standard test data at 1 kHz open loop and closed loop, with and without ±10 % force ripple.",
];

const PREPROCESSOR_DESCRIPTION: &str = "Thesis §10.3: an H2 feedforward preview pre-processor that modifies the steering demand fed to the rig's existing PID loop Gc so that the rotary motor follows the previewed demand, N = 25 at 1 kHz, We = 1e3, Wr = 1 (Fig. 10.11). Plant inputs [r: demanded angle (rad); u: modified demand (rad)], outputs [z: Φr − θs, IMotorrot (A)]. The simulation plays the 90 s standard test data through the rig with the pre-processor designed here (the linear motors open loop).";

const PREPROCESSOR_WALKTHROUGH: [&str; 4] = [
    "Model the rig and close the existing rotary PID loop at 1 ms: Gc from the demand to the rotary angle and current.",
    "Form the pre-processing problem of Fig. 10.11: z = [We·(Φr − θs); IMotorrot], no measurement (feedforward).",
    "Synthesise the H2 feedforward preview controller with We = 1e3, Wr = 1, N = 25.",
    "Feed the pre-processed demand r̃ to the PID loop and compare with the raw demand over the test data.",
];
