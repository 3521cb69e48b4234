//! `exportController` compiled to WebAssembly (`wasm-pack test --node wasm`): the files
//! of a preset's controller in each language reach JavaScript as the core's export
//! returns them (names and text, vectors included), and a bad language or name is a
//! thrown `Error` naming the option.
#![cfg(target_arch = "wasm32")]

use preview_core::design::Design;
use preview_core::export::{Language, export};
use preview_wasm::export::export_controller;
use serde_json::Value;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::wasm_bindgen_test;

const SISO_H2: &str = include_str!("../../www/presets/siso_h2.json");

fn design() -> Value {
    serde_json::from_str::<Value>(SISO_H2).expect("valid JSON")["design"].clone()
}

fn js(v: &Value) -> JsValue {
    js_sys::JSON::parse(&v.to_string()).expect("JSON")
}

#[wasm_bindgen_test]
fn exports_the_files_the_command_line_writes() {
    for (option, language) in [("c", Language::C), ("python", Language::Python), ("matlab", Language::Matlab)] {
        let files = export_controller(js(&design()), option, "siso").expect("exported");
        let text: String = js_sys::JSON::stringify(&files).expect("stringify").into();
        let files: Vec<Value> = serde_json::from_str(&text).unwrap();
        let native = export(&Design::from_value(&design()).unwrap(), language, "siso").unwrap();
        assert_eq!(files.len(), native.len(), "{option}");
        for (js_file, file) in files.iter().zip(&native) {
            assert_eq!(js_file["name"], file.name.as_str(), "{option}");
            assert_eq!(js_file["contents"], file.contents.as_str(), "{option}: {}", file.name);
        }
    }
}

#[wasm_bindgen_test]
fn bad_options_throw_errors_naming_them() {
    for (language, name, option) in [("fortran", "siso", "--lang"), ("c", "9", "--name")] {
        let e = export_controller(js(&design()), language, name).expect_err("refused");
        let message: String = e.dyn_into::<js_sys::Error>().expect("an Error").message().into();
        assert!(message.starts_with(option), "{message}");
    }
}
