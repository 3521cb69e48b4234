//! The bindings compiled to WebAssembly and run in Node.js (`wasm-pack test --node wasm`).
//!
//! These are `wasm_bindgen_test`s without `run_in_browser` (which `--node` silently
//! skips); the canvas drawing is covered by the browser tests instead.
#![cfg(target_arch = "wasm32")]

use preview_wasm::pole_zero;
use serde_json::Value;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::wasm_bindgen_test;

/// The result as JSON text, which only plain objects and arrays survive intact (a `Map`
/// would stringify to `{}`).
fn json(value: &JsValue) -> Value {
    let text: String = js_sys::JSON::stringify(value).expect("stringify").into();
    serde_json::from_str(&text).expect("valid JSON")
}

fn roots(value: &Value, key: &str) -> Vec<(f64, f64)> {
    let mut roots: Vec<(f64, f64)> = value[key]
        .as_array()
        .unwrap_or_else(|| panic!("{key} is not an array in {value}"))
        .iter()
        .map(|r| (r["re"].as_f64().expect("re"), r["im"].as_f64().expect("im")))
        .collect();
    roots.sort_by(|a, b| a.partial_cmp(b).expect("finite"));
    roots
}

fn close(found: &[(f64, f64)], expected: &[(f64, f64)]) -> bool {
    found.len() == expected.len()
        && found.iter().zip(expected).all(|(f, e)| (f.0 - e.0).abs() < 1e-12 && (f.1 - e.1).abs() < 1e-12)
}

/// The message of the `Error` a binding threw.
fn message(error: JsValue) -> String {
    error.dyn_into::<js_sys::Error>().expect("a JavaScript Error").message().into()
}

#[wasm_bindgen_test]
fn discrete_transfer_function_gives_plain_objects_with_its_roots() {
    let value = pole_zero("(z-0.5)/(z^2-1.2z+0.5)", Some(0.1)).expect("valid text");
    assert!(!value.is_instance_of::<js_sys::Map>(), "result must be a plain object");
    let v = json(&value);
    assert_eq!(v["domain"], "discrete");
    assert_eq!(v["sampleTime"], 0.1);
    // z² − 1.2z + 0.5 = (z − 0.6)² + 0.14: poles 0.6 ± j√0.14.
    let w = 0.14f64.sqrt();
    assert!(close(&roots(&v, "poles"), &[(0.6, -w), (0.6, w)]), "poles {v}");
    assert!(close(&roots(&v, "zeros"), &[(0.5, 0.0)]), "zeros {v}");
}

#[wasm_bindgen_test]
fn continuous_transfer_function_ignores_no_sample_time() {
    let v = json(&pole_zero("101/(s^3+2s^2+101s)", None).expect("valid text"));
    assert_eq!(v["domain"], "continuous");
    assert_eq!(v["sampleTime"], Value::Null);
    // s(s² + 2s + 101) = s((s + 1)² + 100): poles 0 and −1 ± 10j; no zeros.
    assert!(close(&roots(&v, "poles"), &[(-1.0, -10.0), (-1.0, 10.0), (0.0, 0.0)]), "poles {v}");
    assert_eq!(roots(&v, "zeros"), vec![]);
}

#[wasm_bindgen_test]
fn bad_text_throws_an_error_with_the_cores_message() {
    let text = "(z-0.5)/(z^2-";
    let expected = preview_core::lti::TransferFunction::parse(text, Some(0.1)).expect_err("bad text").to_string();
    let found = message(pole_zero(text, Some(0.1)).expect_err("bad text"));
    assert_eq!(found, expected);
    assert!(!found.is_empty());
}

#[wasm_bindgen_test]
fn missing_sample_time_for_z_is_reported_not_trapped() {
    let found = message(pole_zero("1/(z-0.5)", None).expect_err("z needs Ts"));
    assert!(found.contains("sample time"), "{found}");
    let found = message(pole_zero("1/(z-0.5)", Some(f64::NAN)).expect_err("NaN Ts"));
    assert!(found.contains("sample time"), "{found}");
}

/// The bicycle preset's `recording` block, with `trajectory.x` one sample short when
/// `short` is set.
fn bicycle_recording(short: bool) -> JsValue {
    let preset: Value = serde_json::from_str(include_str!("../../www/presets/bicycle-chicane.json")).expect("JSON");
    let mut recording = preset["recording"].clone();
    if short {
        recording["trajectory"]["x"].as_array_mut().expect("a series").pop();
    }
    js_sys::JSON::parse(&recording.to_string()).expect("JSON")
}

#[wasm_bindgen_test]
fn draw_bicycle_rejects_a_malformed_recording_with_a_message() {
    // Node.js has no canvas: the recording is checked before the canvas is touched.
    let canvas: web_sys::HtmlCanvasElement = JsValue::NULL.unchecked_into();
    let short = message(preview_wasm::draw_bicycle(&canvas, bicycle_recording(true), 0.0).unwrap_err());
    assert!(short.contains("recording.trajectory") && short.contains("regenerate"), "{short}");
    let not_one = js_sys::JSON::parse(r#"{"kind": "bicycle", "plan": 3}"#).unwrap();
    let wrong = message(preview_wasm::draw_bicycle(&canvas, not_one, 0.0).unwrap_err());
    assert!(wrong.contains("recording") && wrong.contains("bicycle preset"), "{wrong}");
    let rig = bicycle_recording(false);
    js_sys::Reflect::set(&rig, &"kind".into(), &"rig".into()).unwrap();
    let kind = message(preview_wasm::draw_bicycle(&canvas, rig, 0.0).unwrap_err());
    assert!(kind.starts_with("recording") && kind.contains("rig") && kind.contains("bicycle"), "{kind}");
}
