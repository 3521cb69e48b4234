//! The rig scenarios of `preview scenario rig-force` and `preview scenario
//! rig-preprocessor` and the page presets built from the same designs.
//!
//! `rig-force` runs the standard test data open loop and with the §10.2 preview
//! controller, each without and with force ripple (runs `open_loop`, `closed_loop`,
//! `open_loop_ripple`, `closed_loop_ripple`: the analogue of Table 10.5). The thesis'
//! Table 10.5 compares runs on the real rig, where the ripple is always present, so
//! `open_loop_ripple` against `closed_loop_ripple` is its like-for-like comparison.
//! `rig-preprocessor` runs the rotary loop with the raw and the pre-processed demand
//! (runs `raw`, `preprocessed`: the analogue of Table 10.7).

use super::model::RigModel;
use super::pid::SAMPLE_TIME;
use super::ripple::ForceRipple;
use super::simulation::{ForceControl, Run, force_run, rotary_run};
use super::test_data::{DATA_RATE_HZ, HeldData, STANDARD_DURATION, STANDARD_SEED, TestData};
use super::{PreviewSetup, Synthesised, force_control, preprocessor};
use crate::error::{Error, Result};
use crate::lti::StateSpace;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

/// A scenario's designs and runs.
#[derive(Debug, Clone)]
pub struct Scenario {
    pub name: &'static str,
    pub setup: PreviewSetup,
    pub synthesised: Synthesised,
    /// The plant the runs simulate (Gc with the scenario's outputs).
    pub plant: StateSpace,
    pub runs: Vec<(&'static str, Run)>,
    /// The units of the errors and of the current (`"N"` or `"deg"`, `"A"`).
    pub units: (&'static str, &'static str),
}

impl Scenario {
    /// The run called `name`.
    pub fn run(&self, name: &str) -> Option<&Run> {
        self.runs.iter().find(|(n, _)| *n == name).map(|(_, r)| r)
    }

    /// The runs as one JSON object keyed by their names.
    pub fn runs_json(&self) -> Result<Value> {
        Ok(Value::Object(self.runs.iter().map(|(n, r)| Ok(((*n).to_string(), to_value(r)?))).collect::<Result<_>>()?))
    }

    /// The JSON printed by `preview scenario NAME`.
    pub fn to_json(&self) -> Result<Value> {
        let h2 = &self.synthesised.h2;
        let (error, current) = self.units;
        Ok(json!({
            "scenario": self.name,
            "units": { "mean_abs_error": error, "peak_abs_error": error, "peak_current": current },
            "runs": self.runs_json()?,
            "design": {
                "preview": self.setup.design.preview,
                "h2_norm": h2.norm,
                "gamma_imp_percent": h2.gamma_imp_percent(),
                "controller_order": self.synthesised.controller.order(),
            },
            "test_data": { "seed": STANDARD_SEED, "duration_s": STANDARD_DURATION, "rate_hz": DATA_RATE_HZ, "control_rate_hz": 1.0 / SAMPLE_TIME },
        }))
    }
}

fn to_value<T: serde::Serialize>(v: &T) -> Result<Value> {
    serde_json::to_value(v).map_err(|e| Error::Numerical { what: "scenario JSON".into(), detail: e.to_string() })
}

/// §10.2: the force runs (Table 10.5 analogue).
pub fn force() -> Result<Scenario> {
    let (model, setup) = (RigModel::thesis(), force_control::setup()?);
    let synthesised = setup.synthesize()?;
    let plant = force_control::force_closed_loop()?;
    let held = TestData::standard().held(SAMPLE_TIME, setup.design.preview);
    let ripple = ForceRipple::thesis();
    let k = ForceControl::Preview(&synthesised.controller);
    let runs = vec![
        ("open_loop", force_run(&plant, &model, &held, ForceControl::OpenLoop, None)?),
        ("closed_loop", force_run(&plant, &model, &held, k, None)?),
        ("open_loop_ripple", force_run(&plant, &model, &held, ForceControl::OpenLoop, Some(&ripple))?),
        ("closed_loop_ripple", force_run(&plant, &model, &held, k, Some(&ripple))?),
    ];
    Ok(Scenario { name: "rig-force", setup, synthesised, plant, runs, units: ("N", "A") })
}

/// §10.3: the rotary runs (Table 10.7 analogue).
pub fn preprocessing() -> Result<Scenario> {
    let (model, setup) = (RigModel::thesis(), preprocessor::setup()?);
    let synthesised = setup.synthesize()?;
    let plant = preprocessor::rotary_closed_loop()?;
    let held = TestData::standard().held(SAMPLE_TIME, setup.design.preview);
    let runs = vec![
        ("raw", rotary_run(&plant, &model, &held, None)?),
        ("preprocessed", rotary_run(&plant, &model, &held, Some(&synthesised.controller))?),
    ];
    Ok(Scenario { name: "rig-preprocessor", setup, synthesised, plant, runs, units: ("deg", "A") })
}

/// `preview scenario rig-force`.
pub fn rig_force() -> Result<Value> {
    force()?.to_json()
}

/// `preview scenario rig-preprocessor`.
pub fn rig_preprocessor() -> Result<Value> {
    preprocessing()?.to_json()
}

/// Which rig loop a page simulation plays.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RigLoop {
    /// §10.2: the linear-motor currents from the force controller.
    Force,
    /// §10.3: the rotary demand through the pre-processor.
    Preprocessor,
}

/// A rig preset's `"simulation"`: the test data, regenerated from its seed, played at
/// 1 kHz through the rig with the controller designed on the page.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigSimulation {
    pub rig: RigLoop,
    /// The test data's seed ([`STANDARD_SEED`] for the standard data).
    pub seed: u64,
    /// Its length (s).
    pub duration_s: f64,
    /// With the ±10 % force ripple of [`ForceRipple::thesis`] (force loop only).
    #[serde(default)]
    pub ripple: bool,
}

impl RigSimulation {
    /// The standard test data through `rig`, without ripple.
    pub fn standard(rig: RigLoop) -> Self {
        RigSimulation { rig, seed: STANDARD_SEED, duration_s: STANDARD_DURATION, ripple: false }
    }

    /// The test data held to 1 kHz with `preview` extra samples (the last preview window).
    pub fn data(&self, preview: usize) -> Result<HeldData> {
        Ok(TestData::generate(self.seed, self.duration_s)?.held(SAMPLE_TIME, preview))
    }
}

/// The page presets `www/presets/rig-force.json` and `www/presets/rig-preprocessor.json`
/// as (file name, JSON), in the page's preset schema `{name, description, design,
/// simulation, steps}`: `design` is the `preview synth` JSON (docs/cli.md), `steps` the
/// preview lengths of the step-response chart, `simulation` a [`RigSimulation`]. Beside
/// them, `walkthrough` (the design in steps, as text) and `runs` (what `preview
/// scenario` prints for the preset's design, for reference).
pub fn presets() -> Result<Vec<(&'static str, Value)>> {
    let force = force()?;
    let pre = preprocessing()?;
    let force_preset = json!({
        "name": "Rig: track-rod force control",
        "description": "Thesis §10.2: H2 output-feedback preview control of the two track-rod forces of the power-steering test rig by the linear-motor currents, N = 25 at 1 kHz, with the printed filters Wwr, Wwd, Wwy, We, Wu (Fig. 10.6). Plant inputs [r: demanded Ftl, Ftr (N); w: θd, wd (2), wy (5); u: IMotorl, IMotorr (A)], outputs [z: Φr − F (2), u (2); y: xl, xr (m), Ftl, Ftr (N), θd (rad)]. The simulation plays the 90 s standard test data through the rig with the controller designed here (left track rod shown).",
        "design": to_value(&force.setup.design)?,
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
        "design": to_value(&pre.setup.design)?,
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
