//! The page's presets (`www/presets/`), read and computed natively (shared by the tests).

use preview_core::design::Design;
use preview_core::view::simulation::Simulation;
use preview_core::view::{View, compute};
use serde_json::Value;

pub fn presets_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../www/presets")
}

/// A preset file, parsed.
pub fn read(name: &str) -> Value {
    let path = presets_dir().join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The preset files in menu order (`index.json`).
pub fn names() -> Vec<String> {
    read("index.json")["presets"].as_array().unwrap().iter().map(|v| v.as_str().unwrap().to_string()).collect()
}

/// The view of a preset: its design read through `Design::from_json`, its step list.
pub fn view_of(preset: &Value) -> View {
    let design = Design::from_json(&preset["design"].to_string()).unwrap_or_else(|e| panic!("{e}"));
    let steps: Vec<usize> = preset["steps"].as_array().unwrap().iter().map(|n| n.as_u64().unwrap() as usize).collect();
    compute(&design, &steps, &|| 0.0).unwrap_or_else(|e| panic!("{}: {e}", preset["name"]))
}

/// A preset's `simulation`, typed.
pub fn simulation(preset: &Value) -> Simulation {
    Simulation::from_value(&preset["simulation"]).unwrap_or_else(|e| panic!("{}: {e}", preset["name"]))
}
