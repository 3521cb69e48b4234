//! `preview plant` and `Design::general_form`: every setup preset written out in the
//! `"plant"` + `"weights"` form synthesises to the same optimum and controller, through
//! the library and through the command line; the pre-processing preset's Gc is the rig's.

use crate::designs::{design, rel, synth};
use preview_core::design::{Controller, Design};
use preview_core::linalg::{sub, to_rows};
use preview_core::rig::preprocessor::rotary_closed_loop;
use serde_json::{Value, json};
use std::path::PathBuf;

/// The setup presets, named by their kind.
const PRESETS: [&str; 6] =
    ["tracking-integral", "uncertain-preview", "robust-tracking", "mixed-sensitivity", "preprocessing", "smoothing"];

fn preset_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../www/presets").join(format!("{name}.json"))
}

fn preset(name: &str) -> Value {
    let text = std::fs::read_to_string(preset_path(name)).unwrap();
    serde_json::from_str::<Value>(&text).unwrap()["design"].clone()
}

/// A design of every setup kind, with its kind: the setup presets, the ZMP preset
/// (`servo`), the §1.2 SISO preset (`tracking`) and a disturbance-rejection design.
fn designs() -> Vec<(&'static str, Value)> {
    let mut all: Vec<(&str, Value)> = PRESETS.iter().map(|&name| (name, preset(name))).collect();
    all.push(("servo", preset("zmp_walking")));
    all.push(("tracking", preset("siso_h2")));
    all.push((
        "disturbance",
        json!({
            "Ts": 0.1,
            "setup": {"kind": "disturbance", "G": {"tf": [["1/(z-0.5)", "1/(z-0.8)"]]}, "We": 2, "noise": 0.1},
            "preview": 5, "norm": "h2", "information": "output"
        }),
    ));
    all
}

fn same_controller(a: &Controller, b: &Controller) -> bool {
    serde_json::to_value(a).unwrap() == serde_json::to_value(b).unwrap()
}

#[test]
fn general_form_synthesises_to_the_same_optimum() {
    for (name, v) in designs() {
        let d = design(&v);
        assert_eq!(d.setup_kind().map(|k| k.name()), Some(name));
        let general = d.general_form().unwrap();
        assert!(general.get("setup").is_none() && general.get("plant").is_some(), "{name}");
        let again = design(&general);
        let (a, b) = (synth(&d), synth(&again));
        assert!(
            rel(a.closed_loop_norm, b.closed_loop_norm) < 1e-12,
            "{name}: {} vs {}",
            a.closed_loop_norm,
            b.closed_loop_norm
        );
        assert!(same_controller(&a.controller, &b.controller), "{name}: controllers differ");
    }
}

#[test]
fn command_line_prints_the_plant_form() {
    let bin = env!("CARGO_BIN_EXE_preview");
    for (name, v) in designs() {
        let dir = std::env::temp_dir().join(format!("preview-plant-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("design.json");
        std::fs::write(&file, v.to_string()).unwrap();
        let out = std::process::Command::new(bin).arg("plant").arg(&file).output().unwrap();
        assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
        let printed: Value = serde_json::from_slice(&out.stdout).unwrap();
        for key in ["Ts", "plant", "weights", "preview"] {
            assert!(printed.get(key).is_some(), "{name}: no {key}");
        }
        // The channel counts: the setup's, and they partition the printed matrices.
        let ch = design(&v).channels();
        let count = |block: &str, key: &str| printed["plant"][block][key].as_u64().map(|c| c as usize);
        let (inputs, outputs) = ([("r", ch.r), ("w", ch.w), ("u", ch.u)], [("z", ch.z), ("y", ch.y)]);
        for (block, keys) in [("inputs", &inputs[..]), ("outputs", &outputs[..])] {
            for &(key, want) in keys {
                assert_eq!(count(block, key), Some(want), "{name}: plant.{block}.{key}");
            }
        }
        let d_rows: Vec<Vec<f64>> = serde_json::from_value(printed["plant"]["D"].clone()).unwrap();
        assert_eq!(d_rows.len(), ch.z + ch.y, "{name}: D's rows are z and y");
        assert!(d_rows.iter().all(|row| row.len() == ch.r + ch.w + ch.u), "{name}: D's columns are r, w and u");
        let via_cli = synth(&Design::from_value(&printed).unwrap()).closed_loop_norm;
        let direct = synth(&design(&v)).closed_loop_norm;
        assert!(rel(via_cli, direct) < 1e-12, "{name}: {via_cli} vs {direct}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
    let out = std::process::Command::new(bin).arg("plant").arg("/nonexistent/design.json").output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}

/// The pre-processing preset carries the rig's Gc (demand column); fails when the rig
/// model changes and the preset is not rewritten.
#[test]
fn preprocessing_preset_holds_the_rigs_closed_loop() {
    let g = &preset("preprocessing")["setup"]["G"];
    let gc = rotary_closed_loop().unwrap();
    let n = gc.order();
    let rows = |v: &Value| -> Vec<Vec<f64>> { serde_json::from_value(v.clone()).unwrap() };
    let demand_b = sub(&gc.b, 0, 2, n, 1);
    let demand_d = sub(&gc.d, 0, 2, 2, 1);
    for (found, want) in [
        (rows(&g["A"]), to_rows(gc.a.as_ref())),
        (rows(&g["B"]), to_rows(demand_b.as_ref())),
        (rows(&g["C"]), to_rows(gc.c.as_ref())),
        (rows(&g["D"]), to_rows(demand_d.as_ref())),
    ] {
        let scale = want.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
        let diff = found.iter().flatten().zip(want.iter().flatten()).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        assert_eq!(found.len(), want.len());
        assert!(diff <= 1e-12 * scale, "preset out of date: {diff}");
    }
}
