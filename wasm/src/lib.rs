//! WebAssembly bindings of Preview Lab and the charts of its page.
//!
//! Data and drawing are split so that synthesis can run in a Web Worker and drawing on
//! the main thread. The data is the core's ([`preview_core::view`]); this crate holds the
//! bindings and the charts only:
//!
//! - `compute(design) → View`: synthesis and everything the page shows, in one session
//!   per module instance that keeps what the next edit does not change
//!   ([`preview_core::view::Session`]); `computeJson` gives it as JSON bytes, which the
//!   page's worker sends and the page reads with `parseView`, one pass each way.
//! - `drawPoleZero`, `drawStepResponse`, `drawBode`, `drawGauge`, `drawPreviewGains` (canvas, view) and
//!   `drawSimulation(canvas, trace)`: the charts ([`charts`]), sharp on HiDPI.
//! - `new Simulator(design, simulation)`: the closed loop at the design's Ts over a
//!   preset's reference, or the rig over its test data, advanced in pieces
//!   ([`simulation`], [`rig`]).
//! - `controllerJson(design)`, `designJson(design)`: the CLI's result and the normalised
//!   design, for export; `exportController(design, language, name)`: the controller as
//!   C, Python or Octave/MATLAB files ([`export`]).
//! - `poleZero(text, sampleTime)`: the poles and zeros of a typed transfer function.
//! - `plantRoots(setup, Ts, channel)`, `plantWithRoots(setup, Ts, channel, moved)`: the
//!   plant map's roots of one channel of G, and G rebuilt from moved roots ([`plant_roots`]).
//! - `drawCompared`, `smallestPreview`: the tuning bench's overlays and requirement
//!   search ([`tuning`]).
//! - `noisyBenefit(design)`: a noisy-preview design's benefit of preview against σ,
//!   asked for after its view is drawn ([`noisy`]).
//! - `drawBicycle(canvas, recording, t)`: a frame of the bicycle preset's recorded run;
//!   `bicycleEigenvalues(parameters)`, `drawBicycleEigenvalues(canvas, sweep, speeds)`:
//!   the bicycle's eigenvalues against speed ([`bicycle_eigenvalues`]).
//!
//! Arguments are read with serde-wasm-bindgen; results are plain objects (its
//! JSON-compatible serializer) with long series as `Float64Array`. Every failure reaches
//! JavaScript as a thrown `Error` whose `message` names the cause and the fix and whose
//! `field` is the JSON path at fault (`"setup.G.tf"`, `"preview"`, `"gamma"`, …), never
//! as a trap: a panic would be a bug, and the panic hook makes it readable.

#[cfg(feature = "bench")]
pub mod bench;
pub mod bicycle_eigenvalues;
pub mod canvas;
pub mod charts;
pub mod export;
pub mod noisy;
pub mod plant_roots;
pub mod tuning;

use preview_core::Error;
use preview_core::design::{Design, MAX_PREVIEW, synthesise};
use preview_core::linalg::c64;
use preview_core::lti::{TimeDomain, TransferFunction};
use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::Value;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

use charts::pole_zero::PoleZeroMap;
use preview_core::presets::RecordedRun;
use preview_core::view::simulation::{Playback, Simulation, Trace};
use preview_core::view::{self, Session, View};
use std::cell::RefCell;
use std::rc::Rc;

thread_local! {
    /// The view session of this module instance (the page's worker has one).
    static SESSION: RefCell<Session> = RefCell::default();
    /// The last view a chart was drawn from, with the JavaScript object it was read
    /// from: the page draws four charts from one view, which is read once.
    static DRAWN: RefCell<Option<(JsValue, Rc<View>)>> = const { RefCell::new(None) };
}

/// A `compute` result as a [`View`], read once per JavaScript object.
fn view_arg(view: JsValue) -> Result<Rc<View>, JsValue> {
    let kept =
        DRAWN.with(|d| d.borrow().as_ref().filter(|(js, _)| js_sys::Object::is(js, &view)).map(|(_, v)| v.clone()));
    if let Some(v) = kept {
        return Ok(v);
    }
    let v: Rc<View> = Rc::new(from_js(view.clone(), "view", "the result of compute()")?);
    DRAWN.with(|d| *d.borrow_mut() = Some((view, v.clone())));
    Ok(v)
}

/// Runs when the module is instantiated: panics print their message and location to the
/// console instead of a bare "unreachable executed".
#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}

/// The JSON path an error is about, for the page to show the message beside that field.
/// `uses_setup` says where plant-level failures belong (`"setup"` or `"plant"`).
pub fn field_of(e: &Error, uses_setup: bool) -> String {
    let plant = if uses_setup { "setup" } else { "plant" };
    match e {
        Error::Input { field, .. } => field.clone(),
        Error::Dimension { what, .. } => what.clone(),
        Error::NonFinite { .. } | Error::Assumption { .. } | Error::Riccati { .. } | Error::Numerical { .. } => {
            plant.to_string()
        }
        Error::NotOuter { .. } => if uses_setup { "setup.Wr" } else { "weights.Wr" }.to_string(),
        Error::GammaTooLow { .. } => "gamma".to_string(),
        Error::TooLarge { .. } => "preview".to_string(),
    }
}

/// A JavaScript `Error` with the core's message and a `field` property.
fn js_error(e: &Error, uses_setup: bool) -> JsValue {
    let error = js_sys::Error::new(&e.to_string());
    // Setting a property on a fresh Error object cannot fail.
    let _ = js_sys::Reflect::set(&error, &"field".into(), &field_of(e, uses_setup).into());
    error.into()
}

/// A plain JavaScript value as `T`, or an `Error` naming `field`.
fn from_js<T: DeserializeOwned>(value: JsValue, field: &str, what: &str) -> Result<T, JsValue> {
    serde_wasm_bindgen::from_value(value)
        .map_err(|e| js_error(&Error::input(field, format!("is not {what} ({e})"), format!("pass {what}")), false))
}

/// `value` as a plain JavaScript object (JSON-compatible: objects, not `Map`s).
fn to_js<T: Serialize>(value: &T) -> Result<JsValue, JsValue> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| js_sys::Error::new(&format!("cannot pass the result to JavaScript: {e}")).into())
}

/// `value` (a [`to_js`] result) with every non-empty array of numbers (the core's
/// [`view::Series`]) turned into a `Float64Array`: long series cross to the main thread
/// as one transferable buffer each.
fn typed_series(value: JsValue) -> JsValue {
    if let Some(array) = value.dyn_ref::<js_sys::Array>() {
        if array.length() > 0 && array.get(0).as_f64().is_some() {
            return js_sys::Float64Array::new(array).into();
        }
        for i in 0..array.length() {
            array.set(i, typed_series(array.get(i)));
        }
    } else if value.is_object() {
        let object: &js_sys::Object = value.unchecked_ref();
        for key in js_sys::Object::keys(object).iter() {
            if let Ok(item) = js_sys::Reflect::get(object, &key) {
                // Setting a property of a plain object made by `to_js` cannot fail.
                let _ = js_sys::Reflect::set(object, &key, &typed_series(item));
            }
        }
    }
    value
}

/// Milliseconds on the JavaScript clock (`Date.now()`, available in workers too).
fn now_ms() -> f64 {
    js_sys::Date::now()
}

/// A design object and its optional `"steps"` list (the preview lengths of the step
/// chart, an extension the page may add to the CLI's schema).
pub fn read_design(mut v: Value) -> Result<(Design, Option<Vec<usize>>), Error> {
    let steps = v.as_object_mut().and_then(|o| o.remove("steps")).filter(|s| !s.is_null());
    let design = Design::from_value(&v)?;
    let steps = steps
        .map(|s| {
            let list = s.as_array().ok_or_else(|| {
                Error::input("steps", "expected an array of preview lengths", "write e.g. \"steps\": [0, 30, 200]")
            })?;
            list.iter()
                .enumerate()
                .map(|(i, n)| {
                    n.as_u64().filter(|&n| n <= MAX_PREVIEW).map(|n| n as usize).ok_or_else(|| {
                        Error::input(
                            format!("steps[{i}]"),
                            "is not a whole number ≥ 0",
                            "give preview lengths in samples",
                        )
                    })
                })
                .collect::<Result<Vec<_>, Error>>()
        })
        .transpose()?;
    Ok((design, steps))
}

/// The design argument of an export, read and checked.
fn design_arg(design: JsValue) -> Result<(Design, Option<Vec<usize>>), JsValue> {
    let v: Value = from_js(design, "design", "a design object")?;
    if !v.is_object() {
        let e = Error::input(
            "design",
            "is not an object",
            "pass the design as an object {\"Ts\": …, \"setup\" or \"plant\": …, …}",
        );
        return Err(js_error(&e, false));
    }
    let uses_setup = v.get("setup").is_some();
    read_design(v).map_err(|e| js_error(&e, uses_setup))
}

/// Synthesises `design` (the CLI's design JSON as an object, optionally with
/// `"steps": [N, …]`) and returns everything the page shows: a [`View`].
#[wasm_bindgen]
pub fn compute(design: JsValue) -> Result<JsValue, JsValue> {
    to_js(&session_view(design)?).map(typed_series)
}

/// [`compute`] as UTF-8 JSON bytes, which cross from the worker to the page (a
/// transferred buffer) and into WebAssembly ([`parse_view`]) as one copy each way instead
/// of a call per number.
#[wasm_bindgen(js_name = computeJson)]
pub fn compute_json(design: JsValue) -> Result<Vec<u8>, JsValue> {
    let v = session_view(design)?;
    serde_json::to_vec(&v).map_err(|e| js_sys::Error::new(&format!("cannot write the view as JSON: {e}")).into())
}

/// A [`compute_json`] result as the object [`compute`] gives (its series plain arrays),
/// kept with its [`View`] so that the charts drawn from the object read nothing again.
#[wasm_bindgen(js_name = parseView)]
pub fn parse_view(json: &[u8]) -> Result<JsValue, JsValue> {
    let unreadable =
        |e: &dyn std::fmt::Display| js_sys::Error::new(&format!("cannot read the view from the worker: {e}"));
    let v: View = serde_json::from_slice(json).map_err(|e| unreadable(&e))?;
    let text = std::str::from_utf8(json).map_err(|e| unreadable(&e))?;
    let object = js_sys::JSON::parse(text)?;
    DRAWN.with(|d| *d.borrow_mut() = Some((object.clone(), Rc::new(v))));
    Ok(object)
}

/// The view of `design` in this module instance's session.
fn session_view(design: JsValue) -> Result<View, JsValue> {
    let (design, steps) = design_arg(design)?;
    let steps = steps.unwrap_or_else(|| view::default_steps(design.preview));
    SESSION.with(|s| s.borrow_mut().compute(&design, &steps, &now_ms)).map_err(|e| js_error(&e, design.setup.is_some()))
}

/// Draws `chart` into `canvas` or throws.
fn draw_into<F>(canvas: &HtmlCanvasElement, chart: F) -> Result<(), JsValue>
where
    F: FnOnce(
        &plotters::drawing::DrawingArea<canvas::Canvas, plotters::coord::Shift>,
        charts::Style,
    ) -> Result<
        (),
        plotters::drawing::DrawingAreaErrorKind<<canvas::Canvas as plotters::prelude::DrawingBackend>::ErrorType>,
    >,
{
    canvas::draw(canvas, chart).map_err(|e| js_sys::Error::new(&e).into())
}

/// The pole-zero map of a [`View`]'s controller.
fn controller_map(v: &View) -> PoleZeroMap {
    let c = |r: &view::Complex| c64::new(r.re, r.im);
    PoleZeroMap {
        poles: v.poles.iter().map(c).collect(),
        zeros: v.zeros.iter().map(c).collect(),
        domain: TimeDomain::Discrete { ts: v.sample_time },
    }
}

/// Draws the controller's pole-zero map (with the unit circle) of a `compute` result.
#[wasm_bindgen(js_name = drawPoleZero)]
pub fn draw_pole_zero(canvas: &HtmlCanvasElement, view: JsValue) -> Result<(), JsValue> {
    let v = view_arg(view)?;
    let map = controller_map(&v);
    draw_into(canvas, |area, style| charts::pole_zero::draw(area, &map, style))
}

/// Draws the step responses (output and control, one line per N) of a `compute` result.
#[wasm_bindgen(js_name = drawStepResponse)]
pub fn draw_step_response(canvas: &HtmlCanvasElement, view: JsValue) -> Result<(), JsValue> {
    let v = view_arg(view)?;
    draw_into(canvas, |area, style| charts::step_response::draw(area, &v, style))
}

/// Draws the Bode magnitudes of T(r→e) and T(r→u) of a `compute` result.
#[wasm_bindgen(js_name = drawBode)]
pub fn draw_bode(canvas: &HtmlCanvasElement, view: JsValue) -> Result<(), JsValue> {
    let v = view_arg(view)?;
    draw_into(canvas, |area, style| charts::bode::draw(area, &v, style))
}

/// Draws the γ%,imp gauge (with the N that reaches 99 %) of a `compute` result.
#[wasm_bindgen(js_name = drawGauge)]
pub fn draw_gauge(canvas: &HtmlCanvasElement, view: JsValue) -> Result<(), JsValue> {
    let v = view_arg(view)?;
    draw_into(canvas, |area, style| charts::gauge::draw(area, &v, style))
}

/// Draws the preview gains (the gain on the reference j samples ahead) of a `compute` result.
#[wasm_bindgen(js_name = drawPreviewGains)]
pub fn draw_preview_gains(canvas: &HtmlCanvasElement, view: JsValue) -> Result<(), JsValue> {
    let v = view_arg(view)?;
    draw_into(canvas, |area, style| charts::preview_gains::draw(area, &v, style))
}

/// Draws a simulation trace `{t, r, z, u}` (what `Simulator.advance` returns, or the
/// page's concatenation of several), with optional `labels` (`Simulator.labels`).
#[wasm_bindgen(js_name = drawSimulation)]
pub fn draw_simulation(canvas: &HtmlCanvasElement, trace: JsValue) -> Result<(), JsValue> {
    let t: Trace = from_js(trace, "trace", "a trace {t, r, z, u}")?;
    draw_into(canvas, |area, style| charts::simulation::draw(area, &t, style))
}

/// The closed loop of a design run sample by sample over a preset's reference, or the
/// rig over its test data.
#[wasm_bindgen]
pub struct Simulator {
    run: Playback,
}

#[wasm_bindgen]
impl Simulator {
    /// `design`: a design object; `simulation`: a preset's `simulation`
    /// ([`Simulation`]: `{"kind": "reference" | "rig" | "walk", …}`).
    #[wasm_bindgen(constructor)]
    pub fn new(design: JsValue, simulation: JsValue) -> Result<Simulator, JsValue> {
        let (design, _) = design_arg(design)?;
        let spec: Value = from_js(simulation, "simulation", "a preset's simulation object")?;
        let spec = Simulation::from_value(&spec).map_err(|e| js_error(&e, false))?;
        let run = Playback::new(&design, &spec).map_err(|e| js_error(&e, design.setup.is_some()))?;
        Ok(Simulator { run })
    }

    /// The next `steps` samples as `{t, r, z, u}` (Float64Arrays; fewer at the end).
    pub fn advance(&mut self, steps: usize) -> Result<JsValue, JsValue> {
        let trace = self.run.advance(steps).map_err(|e| js_error(&e, false))?;
        let object = to_js(&trace)?;
        // Each series a Float64Array, empty ones too (past the end of the run).
        let extra = (!trace.extra.is_empty()).then_some(("extra", &trace.extra));
        for (key, series) in
            [("t", &trace.t), ("r", &trace.r), ("z", &trace.z), ("u", &trace.u)].into_iter().chain(extra)
        {
            let typed = js_sys::Float64Array::from(series.as_slice());
            js_sys::Reflect::set(&object, &key.into(), &typed)?;
        }
        Ok(object)
    }

    /// Back to the start, at rest.
    pub fn reset(&mut self) {
        self.run.reset();
    }

    /// Samples in the whole run (from t = −N·Ts to the duration; from 0 for the rig).
    #[wasm_bindgen(getter)]
    pub fn total(&self) -> usize {
        self.run.total()
    }

    /// Samples done so far.
    #[wasm_bindgen(getter)]
    pub fn done(&self) -> usize {
        self.run.done()
    }

    /// What the series are: `{title, reference, output, control}`, for `drawSimulation`'s
    /// trace `labels`.
    #[wasm_bindgen(getter)]
    pub fn labels(&self) -> Result<JsValue, JsValue> {
        to_js(&self.run.labels())
    }
}

/// The CLI's result JSON (`preview synth`) for `design`, as text.
#[wasm_bindgen(js_name = controllerJson)]
pub fn controller_json(design: JsValue) -> Result<String, JsValue> {
    let (design, _) = design_arg(design)?;
    let seconds = || now_ms() / 1000.0;
    let result = synthesise(&design, &seconds).map_err(|e| js_error(&e, design.setup.is_some()))?;
    serde_json::to_string_pretty(&result).map_err(|e| js_sys::Error::new(&e.to_string()).into())
}

/// The design, checked and with its defaults written out, as JSON text (what the CLI and
/// `compute` read back).
#[wasm_bindgen(js_name = designJson)]
pub fn design_json(design: JsValue) -> Result<String, JsValue> {
    let (design, _) = design_arg(design)?;
    serde_json::to_string_pretty(&design.to_value()).map_err(|e| js_sys::Error::new(&e.to_string()).into())
}

/// The poles and zeros of the transfer function `text` (in `s`, or in `z` with the sample
/// time `sampleTime` in seconds): `{domain, sampleTime, poles: [{re, im}], zeros}`.
#[wasm_bindgen(js_name = poleZero)]
pub fn pole_zero(text: &str, sample_time: Option<f64>) -> Result<JsValue, JsValue> {
    let map = TransferFunction::parse(text, sample_time)
        .and_then(|tf| PoleZeroMap::of(&tf))
        .map_err(|e| js_error(&e, false))?;
    #[derive(Serialize)]
    #[serde(rename_all = "camelCase")]
    struct PoleZeroJs {
        domain: &'static str,
        sample_time: Option<f64>,
        poles: Vec<view::Complex>,
        zeros: Vec<view::Complex>,
    }
    to_js(&PoleZeroJs {
        domain: if map.domain.is_discrete() { "discrete" } else { "continuous" },
        sample_time: map.domain.sample_time(),
        poles: map.poles.iter().copied().map(view::Complex::from).collect(),
        zeros: map.zeros.iter().copied().map(view::Complex::from).collect(),
    })
}

/// Draws frame `t` (seconds) of the bicycle preset's animation into `canvas`: the top
/// view of the planned path with the bicycle at t, and the roll and steer traces with a
/// cursor at t (thesis §9.9.4, Fig. 9.9). `recording` is the preset's `recording` block
/// ([`RecordedRun::Bicycle`]); malformed data throws an `Error` naming the field.
#[wasm_bindgen(js_name = drawBicycle)]
pub fn draw_bicycle(canvas: &HtmlCanvasElement, recording: JsValue, t: f64) -> Result<(), JsValue> {
    let RecordedRun::Bicycle(run) = from_js(
        recording,
        "recording",
        "a bicycle preset's recording {kind: \"bicycle\", ts, duration_s, metrics, plan, trajectory}",
    )?;
    run.validate().map_err(|e| js_error(&e, false))?;
    draw_into(canvas, |area, style| charts::bicycle::draw(area, &run, t, style))
}
