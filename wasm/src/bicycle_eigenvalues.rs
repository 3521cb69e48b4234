//! The bindings of the bicycle preset's eigenvalue chart
//! ([`charts::bicycle_eigenvalues`]): the sweep is computed once per preset load
//! (`bicycleEigenvalues`) and drawn from then on (`drawBicycleEigenvalues`), e.g. at each
//! resize.

use preview_core::Error;
use preview_core::bicycle::ParameterSet;
use preview_core::bicycle::stability::{EigenvalueSweep, eigenvalue_sweep};
use preview_core::vehicle::design::thesis_speeds;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

use crate::charts::bicycle_eigenvalues::RunSpeeds;
use crate::{charts, draw_into, from_js, js_error, to_js};

/// The speed range of the chart, 0 to this (m/s), as Meijaard et al. (2007) Fig. 3.
const TOP_SPEED: f64 = 10.0;
/// Speeds of the sweep: every 0.05 m/s.
const POINTS: usize = 201;

/// The rigid Whipple bicycle's eigenvalues at 201 speeds from 0 to 10 m/s by mode, and its
/// weave and capsize speeds, for the parameter set `parameters` ("benchmark" or
/// "thesis"): `{parameters, speeds, weaveReal: [re₁, re₂], weaveImag, capsize, castering,
/// weaveSpeed, capsizeSpeed}` ([`EigenvalueSweep`]). Another name throws an `Error` with
/// `field` "parameters".
#[wasm_bindgen(js_name = bicycleEigenvalues)]
pub fn bicycle_eigenvalues(parameters: &str) -> Result<JsValue, JsValue> {
    let set = ParameterSet::named(parameters, "parameters").map_err(|e| js_error(&e, false))?;
    to_js(&eigenvalue_sweep(set, TOP_SPEED, POINTS).map_err(|e| js_error(&e, false))?)
}

/// Draws a `bicycleEigenvalues` result into `canvas` with the forward speeds of the
/// preset's recorded run (`recording.trajectory.speed`, m/s) and the design speeds of the
/// thesis' gain schedule (V_f = 0.1, 1, …, 10 m/s, which the bicycle preset is generated
/// with: `GainSchedule::thesis`).
#[wasm_bindgen(js_name = drawBicycleEigenvalues)]
pub fn draw_bicycle_eigenvalues(canvas: &HtmlCanvasElement, sweep: JsValue, speeds: &[f64]) -> Result<(), JsValue> {
    let sweep: EigenvalueSweep = from_js(sweep, "sweep", "the result of bicycleEigenvalues()")?;
    let speeds = speed_range(speeds).map_err(|e| js_error(&e, false))?;
    let design_speeds = thesis_speeds();
    let run = RunSpeeds { speeds, design_speeds: &design_speeds };
    draw_into(canvas, |area, style| charts::bicycle_eigenvalues::draw(area, &sweep, &run, style))
}

/// The lowest to the highest of the run's speeds; an error naming the field when there
/// are none or one is not a finite speed.
pub fn speed_range(speeds: &[f64]) -> Result<std::ops::Range<f64>, Error> {
    let bad = speeds.iter().position(|v| !(v.is_finite() && *v >= 0.0));
    if speeds.is_empty() || bad.is_some() {
        let at = bad.map_or(String::new(), |i| format!(" ({} at {i})", speeds[i]));
        return Err(Error::input(
            "recording.trajectory.speed",
            format!("is not a list of forward speeds{at}"),
            "regenerate the preset (`cargo run -p preview-core --example presets`)",
        ));
    }
    let (lo, hi) = speeds.iter().fold((f64::INFINITY, 0.0_f64), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    Ok(lo..hi)
}

#[cfg(test)]
mod tests {
    use super::speed_range;

    #[test]
    fn the_run_speed_range_is_checked() {
        assert_eq!(speed_range(&[6.0, 5.9, 10.0]).unwrap(), 5.9..10.0);
        assert!(speed_range(&[]).unwrap_err().to_string().starts_with("recording.trajectory.speed:"));
        let e = speed_range(&[6.0, f64::NAN]).unwrap_err().to_string();
        assert!(e.contains("NaN at 1"), "{e}");
    }
}
