//! The bindings of the page's tuning bench (www/compare.js, www/bench.js):
//!
//! - `drawCompared(canvas, chart, view, overlay)`: the step, Bode, γ%,imp or
//!   preview-gain chart of a `compute` result with `overlay = {pins: [{label, view}],
//!   requirements}` drawn over it ([`charts::compare`]).
//! - `smallestPreview(design, requirements, limit)`: the smallest N ≤ `limit` whose step
//!   response meets `requirements` ([`preview_core::view::requirements`]).

use std::cell::RefCell;
use std::rc::Rc;

use preview_core::Error;
use preview_core::view::requirements::Requirements;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

use crate::charts::compare::{self, Chart, Overlay};
use crate::{SESSION, design_arg, draw_into, from_js, js_error, to_js, view_arg};

thread_local! {
    /// The last overlay read, with the JavaScript object it came from: the page draws
    /// four charts with one overlay, which is read once.
    static OVERLAY: RefCell<Option<(JsValue, Rc<Overlay>)>> = const { RefCell::new(None) };
}

/// An overlay argument, read once per JavaScript object.
fn overlay_arg(overlay: JsValue) -> Result<Rc<Overlay>, JsValue> {
    let kept = OVERLAY
        .with(|o| o.borrow().as_ref().filter(|(js, _)| js_sys::Object::is(js, &overlay)).map(|(_, v)| v.clone()));
    if let Some(o) = kept {
        return Ok(o);
    }
    let what = "an overlay {pins: [{label, view}], requirements: {…}}";
    let o: Rc<Overlay> = Rc::new(from_js(overlay.clone(), "overlay", what)?);
    o.requirements.validate().map_err(|e| js_error(&e, false))?;
    OVERLAY.with(|kept| *kept.borrow_mut() = Some((overlay, o.clone())));
    Ok(o)
}

/// Draws `chart` ("step", "bode", "gauge" or "previewGains") of a `compute` result with
/// `overlay` over it.
#[wasm_bindgen(js_name = drawCompared)]
pub fn draw_compared(canvas: &HtmlCanvasElement, chart: &str, view: JsValue, overlay: JsValue) -> Result<(), JsValue> {
    let kind = Chart::named(chart).ok_or_else(|| {
        let e =
            Error::input("chart", format!("is {chart:?}"), "name \"step\", \"bode\", \"gauge\" or \"previewGains\"");
        js_error(&e, false)
    })?;
    let (v, o) = (view_arg(view)?, overlay_arg(overlay)?);
    draw_into(canvas, |area, style| compare::draw(area, kind, &v, &o, style))
}

/// The smallest N ≤ `limit` whose unit step response meets `requirements`
/// (`{overshootPercent, settlingTime, peakControl}`, each optional):
/// `{preview: N | null, limit, figures}`.
#[wasm_bindgen(js_name = smallestPreview)]
pub fn smallest_preview(design: JsValue, requirements: JsValue, limit: usize) -> Result<JsValue, JsValue> {
    let (design, _) = design_arg(design)?;
    let what = "requirements {overshootPercent, settlingTime, peakControl}";
    let requirements: Requirements = from_js(requirements, "requirements", what)?;
    let found = SESSION
        .with(|s| s.borrow_mut().smallest_preview_meeting(&design, &requirements, limit))
        .map_err(|e| js_error(&e, design.setup.is_some()))?;
    to_js(&found)
}
