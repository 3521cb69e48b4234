//! The plant map's bindings compiled to WebAssembly and run in Node.js (`wasm-pack test
//! --node wasm`): `plantRoots` gives a plain object with the channel's roots and both
//! held gains, `plantWithRoots` rebuilds G from moved roots, and bad input throws an
//! `Error` whose message names the field.
#![cfg(target_arch = "wasm32")]

use preview_wasm::plant_roots::{plant_roots, plant_with_roots};
use serde_json::{Value, json};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::wasm_bindgen_test;

/// A JSON value as the page passes it: a plain JavaScript object.
fn js(v: &Value) -> JsValue {
    js_sys::JSON::parse(&v.to_string()).expect("JSON")
}

/// A result as JSON text read back, which only plain objects and arrays survive intact.
fn json_of(v: &JsValue) -> Value {
    let text: String = js_sys::JSON::stringify(v).expect("stringify").into();
    serde_json::from_str(&text).expect("valid JSON")
}

/// The chapter 8 plant, continuous, discretised at Ts = 1 ms.
fn chapter_8() -> Value {
    json!({"kind": "tracking", "G": {"tf": "101/(s*(s^2 + 2*s + 101))"}, "domain": "continuous", "We": 1000})
}

#[wasm_bindgen_test]
fn plant_roots_reads_the_channel_and_plant_with_roots_rebuilds_g() {
    let g = json_of(&plant_roots(js(&chapter_8()), 0.001, JsValue::NULL).expect("readable"));
    assert_eq!((&g["form"], &g["editable"], &g["continuous"]), (&json!("tf"), &json!(true), &json!(true)));
    assert_eq!((&g["output"], &g["input"], &g["realisable"]), (&json!(0), &json!(0), &json!(true)));
    assert_eq!(g["poles"].as_array().map(Vec::len), Some(3));
    assert_eq!(g["discretePoles"].as_array().map(Vec::len), Some(3));
    assert!((g["dcGain"].as_f64().expect("dcGain") - 1.0).abs() < 1e-12, "{g}");
    assert!((g["highFrequencyGain"].as_f64().expect("highFrequencyGain") - 101.0).abs() < 1e-12, "{g}");
    let moved = json!({
        "zeros": [],
        "poles": [{"re": 0, "im": 0}, {"re": -1.5, "im": 10}, {"re": -1.5, "im": -10}],
        "lock": "dc",
        "value": 1,
    });
    let channel = js(&json!({"output": 0, "input": 0}));
    let g = plant_with_roots(js(&chapter_8()), 0.001, channel, js(&moved)).expect("rebuilt");
    assert_eq!(json_of(&g), json!({"tf": "102.25/(s (s^2 + 3 s + 102.25))"}));
}

#[wasm_bindgen_test]
fn bad_input_throws_an_error_naming_the_field() {
    let message =
        |e: JsValue| -> String { e.dyn_into::<js_sys::Error>().expect("a JavaScript Error").message().into() };
    let row = json!({"kind": "tracking", "G": {"tf": [["1/(s+1)", "2/(s+3)"]]}, "domain": "continuous", "We": 1});
    let e = message(plant_roots(js(&row), 0.01, js(&json!({"output": 1, "input": 0}))).expect_err("no output 2"));
    assert!(e.starts_with("channel: G has 1 output, so it has no output 2"), "{e}");
    let e = message(plant_with_roots(js(&row), 0.01, js(&json!({"output": 0})), js(&json!({}))).expect_err("no input"));
    assert!(e.starts_with("channel: is not a channel {output, input}"), "{e}");
    let e = message(plant_roots(js(&row), f64::NAN, JsValue::NULL).expect_err("no sample time"));
    assert!(e.starts_with("Ts: "), "{e}");
}
