//! `exportController(design, language, name)`: the controller of a design as the files
//! `preview export` writes (C, Python or Octave/MATLAB, with the test vectors), for the
//! page to download.

use super::{design_arg, js_error, to_js};
use preview_core::export::{File, Language, export};
use serde::Serialize;
use wasm_bindgen::prelude::*;

/// One file for the page: its name and text.
#[derive(Serialize)]
struct FileJs<'a> {
    name: &'a str,
    contents: &'a str,
}

/// The files of `design`'s controller in `language` (`"c"`, `"python"` or `"matlab"`),
/// named `name`: an array of `{name, contents}`, or a thrown `Error` with its `field`.
#[wasm_bindgen(js_name = exportController)]
pub fn export_controller(design: JsValue, language: &str, name: &str) -> Result<JsValue, JsValue> {
    let (design, _) = design_arg(design)?;
    let uses_setup = design.setup.is_some();
    let files: Vec<File> =
        Language::parse(language).and_then(|l| export(&design, l, name)).map_err(|e| js_error(&e, uses_setup))?;
    to_js(&files.iter().map(|f| FileJs { name: &f.name, contents: &f.contents }).collect::<Vec<_>>())
}
