//! The binding of the noisy-preview benefit table (www/noisy.js):
//! `noisyBenefit(design) → {points: [{sigma, zeroPreviewNorm, norm, benefit, percent}], ms}`,
//! the benefit of preview J(0) − J(N) against σ ([`preview_core::view::noisy::benefit`]).
//! The page asks for it after it has drawn the view, in the bench's worker, since its
//! brute-force solves would hold up the edit.

use preview_core::view::noisy;
use wasm_bindgen::prelude::*;

use crate::{design_arg, js_error, now_ms, to_js};

/// The benefit table of a noisy-preview `design` (the CLI's design JSON as an object).
#[wasm_bindgen(js_name = noisyBenefit)]
pub fn noisy_benefit(design: JsValue) -> Result<JsValue, JsValue> {
    let (design, _) = design_arg(design)?;
    let table = noisy::benefit(&design, &now_ms).map_err(|e| js_error(&e, design.setup.is_some()))?;
    to_js(&table)
}
