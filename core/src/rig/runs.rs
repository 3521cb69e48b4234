//! The rig runs of `preview scenario rig-force` and `preview scenario rig-preprocessor`:
//! each design synthesised and run over the standard test data.
//!
//! `rig-force` runs the standard test data open loop and with the §10.2 preview
//! controller, each without and with force ripple (runs `open_loop`, `closed_loop`,
//! `open_loop_ripple`, `closed_loop_ripple`: the analogue of Table 10.5). The thesis'
//! Table 10.5 compares runs on the real rig, where the ripple is always present, so
//! `open_loop_ripple` against `closed_loop_ripple` is its like-for-like comparison.
//! `rig-preprocessor` runs the rotary loop with the raw and the pre-processed demand
//! (runs `raw`, `preprocessed`: the analogue of Table 10.7).

use super::design::{RigDesign, Synthesised};
use super::model::RigModel;
use super::pid::SAMPLE_TIME;
use super::ripple::ForceRipple;
use super::simulation::{ForceControl, RunResult, force_run, rotary_run};
use super::test_data::{DATA_RATE_HZ, STANDARD_DURATION, STANDARD_SEED, TestData};
use super::{force_control, preprocessor};
use crate::error::{Error, Result};
use crate::lti::StateSpace;
use serde_json::{Value, json};

/// A rig design, synthesised, and its named runs over the standard test data.
#[derive(Debug, Clone)]
pub struct RigRuns {
    /// The `preview scenario` name: `rig-force` or `rig-preprocessor`.
    pub name: &'static str,
    pub design: RigDesign,
    pub synthesised: Synthesised,
    /// The plant the runs simulate (Gc with the design's outputs).
    pub plant: StateSpace,
    pub runs: Vec<(&'static str, RunResult)>,
    /// The units of the errors and of the current (`"N"` or `"deg"`, `"A"`).
    pub units: (&'static str, &'static str),
}

impl RigRuns {
    /// §10.2: the force runs (Table 10.5 analogue).
    pub fn force() -> Result<RigRuns> {
        let (model, design) = (RigModel::thesis(), force_control::design()?);
        let synthesised = design.synthesise()?;
        let plant = force_control::force_closed_loop()?;
        let held = TestData::standard().held(SAMPLE_TIME, design.design.preview);
        let ripple = ForceRipple::thesis();
        let k = ForceControl::Preview(&synthesised.controller);
        let runs = vec![
            ("open_loop", force_run(&plant, &model, &held, ForceControl::OpenLoop, None)?),
            ("closed_loop", force_run(&plant, &model, &held, k, None)?),
            ("open_loop_ripple", force_run(&plant, &model, &held, ForceControl::OpenLoop, Some(&ripple))?),
            ("closed_loop_ripple", force_run(&plant, &model, &held, k, Some(&ripple))?),
        ];
        Ok(RigRuns { name: "rig-force", design, synthesised, plant, runs, units: ("N", "A") })
    }

    /// §10.3: the rotary runs (Table 10.7 analogue).
    pub fn preprocessor() -> Result<RigRuns> {
        let (model, design) = (RigModel::thesis(), preprocessor::design()?);
        let synthesised = design.synthesise()?;
        let plant = preprocessor::rotary_closed_loop()?;
        let held = TestData::standard().held(SAMPLE_TIME, design.design.preview);
        let runs = vec![
            ("raw", rotary_run(&plant, &model, &held, None)?),
            ("preprocessed", rotary_run(&plant, &model, &held, Some(&synthesised.controller))?),
        ];
        Ok(RigRuns { name: "rig-preprocessor", design, synthesised, plant, runs, units: ("deg", "A") })
    }

    /// The run called `name`.
    pub fn run(&self, name: &str) -> Option<&RunResult> {
        self.runs.iter().find(|(n, _)| *n == name).map(|(_, r)| r)
    }

    /// The runs as one JSON object keyed by their names.
    pub fn runs_json(&self) -> Result<Value> {
        Ok(Value::Object(self.runs.iter().map(|(n, r)| Ok(((*n).to_string(), to_value(r)?))).collect::<Result<_>>()?))
    }

    /// The JSON printed by `preview scenario NAME`.
    pub fn to_json(&self) -> Result<Value> {
        let (error, current) = self.units;
        Ok(json!({
            "scenario": self.name,
            "units": { "mean_abs_error": error, "peak_abs_error": error, "peak_current": current },
            "runs": self.runs_json()?,
            "design": {
                "preview": self.design.design.preview,
                "h2_norm": self.synthesised.h2_norm,
                "gamma_imp_percent": self.synthesised.gamma_imp_percent,
                "controller_order": self.synthesised.controller.order(),
            },
            "test_data": { "seed": STANDARD_SEED, "duration_s": STANDARD_DURATION, "rate_hz": DATA_RATE_HZ, "control_rate_hz": 1.0 / SAMPLE_TIME },
        }))
    }
}

/// `v` as JSON (the rig's results are plain numbers and names).
pub(super) fn to_value<T: serde::Serialize>(v: &T) -> Result<Value> {
    serde_json::to_value(v).map_err(|e| Error::Numerical { what: "rig JSON".into(), detail: e.to_string() })
}
