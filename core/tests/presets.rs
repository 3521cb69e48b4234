//! The page's presets (`www/presets/`): every file is a [`Preset`] that holds exactly
//! what it says (read and written back, it is the same JSON), the menu lists every file
//! once, every design reads, and the computed presets are what `cargo run --release -p
//! preview-core --example presets` writes today.

use preview_core::design::Design;
use preview_core::presets::{Preset, generated};
use serde_json::Value;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../www/presets")
}

fn text(file: &str) -> String {
    let path = dir().join(file);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// How far apart two numbers of the same field may be.
#[derive(Clone, Copy)]
struct Tolerance {
    relative: f64,
    absolute: f64,
}

const EXACT: Tolerance = Tolerance { relative: 0.0, absolute: 0.0 };

/// The same JSON, numbers within `tol` (an integer and the float of the same value are
/// the same number), objects with the same keys.
fn same(a: &Value, b: &Value, tol: Tolerance) -> bool {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            (x - y).abs() <= tol.absolute + tol.relative * x.abs().max(y.abs())
        }
        (Value::Array(x), Value::Array(y)) => x.len() == y.len() && x.iter().zip(y).all(|(x, y)| same(x, y, tol)),
        (Value::Object(x), Value::Object(y)) => {
            x.len() == y.len() && x.iter().all(|(k, v)| y.get(k).is_some_and(|w| same(v, w, tol)))
        }
        _ => a == b,
    }
}

#[test]
fn every_preset_file_is_a_preset_listed_once_with_a_walkthrough() {
    let index: Value = serde_json::from_str(&text("index.json")).unwrap();
    let listed: Vec<String> =
        index["presets"].as_array().unwrap().iter().map(|v| v.as_str().unwrap().to_string()).collect();
    let unique: BTreeSet<&String> = listed.iter().collect();
    assert_eq!(unique.len(), listed.len(), "index.json lists a file twice: {listed:?}");
    let files: BTreeSet<String> = std::fs::read_dir(dir())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|f| f.ends_with(".json") && f != "index.json")
        .collect();
    assert_eq!(files, listed.iter().cloned().collect(), "index.json and the files of www/presets/ differ");
    for file in &listed {
        let text = text(file);
        let preset = Preset::from_json(&text).unwrap_or_else(|e| panic!("{file}: {e}"));
        let written = serde_json::to_value(&preset).unwrap();
        let read: Value = serde_json::from_str(&text).unwrap();
        assert!(same(&written, &read, EXACT), "{file}: the typed preset does not hold all of the file");
        Design::from_value(&preset.design).unwrap_or_else(|e| panic!("{file}: design: {e}"));
        let steps = preset.walkthrough.len();
        assert!((3..=6).contains(&steps), "{file}: a walkthrough of 3 to 6 steps, not {steps}");
    }
}

#[test]
fn computed_presets_are_current() {
    let fix = "run `cargo run --release -p preview-core --example presets`";
    for (file, fresh) in generated().unwrap() {
        let committed: Value = serde_json::from_str(&text(file)).unwrap_or_else(|e| panic!("{file}: {e}; {fix}"));
        // The bicycle's series are rounded to 1e-4 after a long nonlinear run, so a last
        // bit elsewhere can move one by a unit of rounding; the rig's numbers are exact
        // up to the platform's `sin`.
        let tol = if file.starts_with("bicycle") {
            Tolerance { relative: 0.0, absolute: 2e-4 }
        } else {
            Tolerance { relative: 1e-9, absolute: 1e-12 }
        };
        assert!(same(&serde_json::to_value(&fresh).unwrap(), &committed, tol), "{file} is out of date; {fix}");
    }
}

/// A file is refused with the field to fix: a simulation beside a recording, neither,
/// an unknown simulation kind, an unknown field.
#[test]
fn malformed_presets_name_the_field() {
    let base: Value = serde_json::from_str(&text("siso_h2.json")).unwrap();
    let error = |edit: &dyn Fn(&mut Value)| {
        let mut p = base.clone();
        edit(&mut p);
        Preset::from_json(&p.to_string()).unwrap_err().to_string()
    };
    let none = error(&|p| {
        p.as_object_mut().unwrap().remove("simulation");
    });
    assert!(none.starts_with("simulation"), "{none}");
    let both = error(&|p| {
        p["recording"] = serde_json::from_str::<Value>(&text("bicycle-chicane.json")).unwrap()["recording"].clone()
    });
    assert!(both.starts_with("recording"), "{both}");
    let kind = error(&|p| p["simulation"]["kind"] = "replay".into());
    assert!(kind.starts_with("preset") && kind.contains("replay") && kind.contains("reference"), "{kind}");
    let unknown = error(&|p| p["colour"] = "red".into());
    assert!(unknown.contains("colour"), "{unknown}");
}
