//! `preview bicycle linearise` and `preview scenario` (the bicycle scenarios).

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_preview");

fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(BIN).args(args).output().expect("the preview binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

#[test]
fn bicycle_cli_linearise_prints_the_benchmark() {
    let (code, out, err) = run(&["bicycle", "linearise", "--speed", "5"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!((v["M"][0][1].as_f64().unwrap() - 2.31941332208709).abs() < 1e-12);
    assert!((v["K2"][1][1].as_f64().unwrap() - 2.65431523794604).abs() < 1e-12);
    let rigid = v["eigenvalues_rigid"].as_array().unwrap();
    assert_eq!(rigid.len(), 4);
    assert!((rigid[0][0].as_f64().unwrap() + 14.07838969279822).abs() < 1e-10);
    assert_eq!(v["eigenvalues_relaxed"].as_array().unwrap().len(), 9);
    let (code, out, _) = run(&["bicycle", "linearise", "--speed", "5", "--parameters", "thesis"]);
    assert_eq!(code, 0);
    assert!(out.contains("\"parameters\":\"thesis\""));
    let (code, american, _) = run(&["bicycle", "linearize", "--speed", "5", "--parameters", "thesis"]);
    assert_eq!((code, american), (0, out), "`linearize` is the same command");
}

#[test]
fn bicycle_cli_bad_input_names_the_fix() {
    for (args, needle) in [
        (vec!["bicycle", "linearise", "--speed", "-2"], "not a forward speed"),
        (vec!["bicycle", "linearise", "--speed", "fast"], "not a number"),
        (vec!["bicycle", "linearise", "--speed", "3", "--parameters", "x"], "benchmark"),
        (vec!["bicycle"], "--speed V"),
        (vec!["scenario", "bicycle-loop"], "bicycle-chicane, bicycle-curvature, bicycle-tight-chicane"),
    ] {
        let (code, _, err) = run(&args);
        assert_eq!(code, 2, "{args:?}");
        assert!(err.contains(needle) && err.lines().count() == 1, "{args:?}: {err}");
    }
}

#[test]
fn bicycle_cli_scenario_prints_the_metrics() {
    let (code, out, err) = run(&["scenario", "bicycle-chicane"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in ["max_tracking_error_m", "rms_tracking_error_m", "max_roll_deg", "roll_limit_deg", "finish_time_s"] {
        assert!(v[key].is_number(), "{key} in {out}");
    }
    assert!(v["max_tracking_error_m"].as_f64().unwrap() < 0.1);
}

#[test]
fn bicycle_cli_basu_mandal_prints_the_accelerations_in_the_papers_coordinates() {
    let (code, out, err) = run(&["bicycle", "basu-mandal"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let a = &v["accelerations"];
    for (name, published) in [("xdd", -0.5041626315047), ("psidd", -7.8555281128244), ("betafdd", 2.4548072904550)] {
        let ours = a[name].as_f64().unwrap();
        assert!((ours - published).abs() < 1e-10 * published.abs(), "{name}: {ours}");
    }
    assert_eq!(a.as_object().unwrap().len(), 9);
}

#[test]
fn bicycle_cli_coast_samples_at_100_hz_and_rejects_bad_flags() {
    let (code, out, err) = run(&["bicycle", "coast", "--speed", "5", "--roll", "2", "--duration", "1"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for field in ["t", "roll_deg", "steer_deg", "speed", "energy"] {
        assert_eq!(v[field].as_array().unwrap().len(), 101, "{field}");
    }
    assert_eq!(v["fallen"], false);
    for (args, needle) in [
        (vec!["bicycle", "coast", "--speed", "5"], "--roll"),
        (vec!["bicycle", "coast", "--speed", "5", "--roll", "75"], "roll"),
        (vec!["bicycle", "coast", "--speed", "5", "--roll", "1", "--wind", "3"], "unknown flag"),
        (vec!["bicycle", "coast", "--speed", "5", "--roll"], "needs a value"),
    ] {
        let (code, _, err) = run(&args);
        assert_eq!(code, 2, "{args:?}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}
