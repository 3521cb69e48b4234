//! The `preview` command line against its contract (DESIGN §5): a valid design prints
//! one parseable JSON object with the documented keys; every class of bad input exits
//! with status 2 and exactly one stderr line that names the field; nothing panics.

use serde_json::{Value, json};
use std::io::Write;
use std::process::{Command, Output, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_preview");

/// Runs `preview args…` with `stdin` piped in.
fn run(args: &[&str], stdin: &str) -> Output {
    let mut child = Command::new(BIN)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the preview binary runs");
    child.stdin.take().unwrap().write_all(stdin.as_bytes()).unwrap();
    child.wait_with_output().unwrap()
}

/// `preview synth -` on a design.
fn synth(design: &Value) -> Output {
    run(&["synth", "-"], &design.to_string())
}

/// The §1.2 example (G = (Z − 1.05)/(Z − 0.5), e = Φr − G·u, control weight 1e-5) with
/// N = 3, brute force.
fn siso() -> Value {
    json!({
        "Ts": 1.0,
        "plant": {
            "A": [[0.5]], "B": [[0.0, 1.0]], "C": [[0.55], [0.0]], "D": [[1.0, -1.0], [0.0, 1e-5]],
            "inputs": {"r": 1, "w": 0, "u": 1}, "outputs": {"z": 2, "y": 0}
        },
        "preview": 3, "norm": "h2", "information": "full", "method": "brute-force"
    })
}

fn set(mut v: Value, path: &[&str], value: Value) -> Value {
    let mut at = &mut v;
    for key in &path[..path.len() - 1] {
        at = at.get_mut(*key).unwrap();
    }
    at.as_object_mut().unwrap().insert(path[path.len() - 1].to_string(), value);
    v
}

fn stdout_json(out: &Output) -> Value {
    assert!(out.status.success(), "exit {:?}, stderr: {}", out.status, String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout.clone()).unwrap();
    assert_eq!(text.trim_end().lines().count(), 1, "one JSON object on one line: {text}");
    serde_json::from_str(&text).expect("stdout is JSON")
}

/// Exit 2, empty stdout, one stderr line naming `field`, no panic text.
fn assert_bad_input(out: &Output, field: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert!(out.stdout.is_empty(), "nothing on stdout: {}", String::from_utf8_lossy(&out.stdout));
    assert_eq!(err.trim_end().lines().count(), 1, "exactly one line: {err}");
    assert!(err.contains(field), "the message names {field}: {err}");
    assert!(!err.contains("panicked") && !err.contains("internal error"), "{err}");
}

#[test]
fn h2_full_information_design_prints_the_contract_keys() {
    let v = stdout_json(&synth(&siso()));
    let norm = v["closed_loop_norm"].as_f64().unwrap();
    // §1.2: ‖E‖₂ = √(cz² − 1)/cz^(N+1); the 1e-5 control weight moves it by ~1e-10.
    let cz: f64 = 1.05;
    assert!((norm - (cz * cz - 1.0).sqrt() / cz.powi(4)).abs() < 1e-7, "{norm}");
    let zero = v["h2"]["zero_preview"].as_f64().unwrap();
    assert!((zero - (cz * cz - 1.0).sqrt() / cz).abs() < 1e-7, "{zero}");
    assert!(v["h2"]["infinite_preview"].is_null() && v["h2"]["gamma_imp_percent"].is_null());
    assert_eq!(v["controller"]["kind"], "full-information");
    let d = v["controller"]["D"].as_array().unwrap();
    // u (1 row) acting on [x_g (1); x_p (3); x_r (0); η_r (1); w (0)].
    assert_eq!((d.len(), d[0].as_array().unwrap().len()), (1, 5));
    let names: Vec<&str> =
        v["controller"]["inputs"].as_array().unwrap().iter().map(|b| b["signal"].as_str().unwrap()).collect();
    assert_eq!(names, ["x_g", "x_p", "x_r", "eta_r", "w"]);
    assert!(v["seconds"].as_f64().unwrap() >= 0.0);
    assert!(v.get("hinf").is_none());
}

#[test]
fn hinf_output_feedback_design_from_a_file() {
    let design = set(set(siso(), &["norm"], json!("hinf")), &["information"], json!("output"));
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli_hinf_of.json");
    std::fs::write(&path, design.to_string()).unwrap();
    let v = stdout_json(&run(&["synth", path.to_str().unwrap()], ""));
    let gamma = v["hinf"]["gamma"].as_f64().unwrap();
    // γ_opt = cz^(−N), bisected to a relative 1e-4.
    let expected = 1.05f64.powi(-3);
    assert!(gamma >= expected * (1.0 - 1e-6) && gamma <= expected * (1.0 + 2e-4), "{gamma} vs {expected}");
    assert_eq!(v["closed_loop_norm"].as_f64().unwrap(), gamma);
    assert!(v["hinf"]["gamma_low"].is_null());
    let c = &v["controller"];
    assert_eq!(c["kind"], "output-feedback");
    assert_eq!(c["inputs"][1]["signal"], "r(k)");
    let order = c["order"].as_u64().unwrap() as usize;
    assert_eq!(c["A"].as_array().unwrap().len(), order);
    assert_eq!(c["B"][0].as_array().unwrap().len(), 1, "inputs [y (0); r(k) (1)]");
}

#[test]
fn hinf_at_a_given_gamma_and_below_the_optimum() {
    let design = set(set(siso(), &["norm"], json!("hinf")), &["gamma"], json!(1.0));
    let v = stdout_json(&synth(&design));
    assert_eq!(v["hinf"]["gamma"].as_f64().unwrap(), 1.0);
    let too_low = set(design, &["gamma"], json!(0.5));
    assert_bad_input(&synth(&too_low), "γ = 0.5");
}

#[test]
fn help_and_version() {
    let help = run(&["--help"], "");
    assert!(help.status.success());
    let text = String::from_utf8_lossy(&help.stdout);
    assert!(text.contains("preview synth DESIGN.json") && text.contains("brute-force"), "{text}");
    let version = run(&["--version"], "");
    assert_eq!(String::from_utf8_lossy(&version.stdout).trim(), format!("preview {}", env!("CARGO_PKG_VERSION")));
}

#[test]
fn malformed_json() {
    let out = run(&["synth", "-"], "{\"Ts\": 1.0, \"plant\": {\"A\": [[0.5],]}}");
    assert_bad_input(&out, "not valid JSON");
    assert!(String::from_utf8_lossy(&out.stderr).contains("line 1 column"));
}

#[test]
fn wrong_dimensions() {
    assert_bad_input(&synth(&set(siso(), &["plant", "B"], json!([[0.0, 1.0, 2.0]]))), "plant.B");
    assert_bad_input(&synth(&set(siso(), &["plant", "C"], json!([[0.55]]))), "plant.C");
    assert_bad_input(&synth(&set(siso(), &["weights"], json!({"Wr": [[1.0, 0.0], [0.0, 1.0]]}))), "weights.Wr");
}

#[test]
fn nan_like_values() {
    assert_bad_input(&synth(&set(siso(), &["plant", "A"], json!([["NaN"]]))), "plant.A[0][0]");
    assert_bad_input(&synth(&set(siso(), &["plant", "D"], json!([[1.0, null], [0.0, 1e-5]]))), "plant.D[0][1]");
    assert_bad_input(&synth(&set(siso(), &["Ts"], json!("Infinity"))), "Ts");
}

#[test]
fn negative_preview() {
    assert_bad_input(&synth(&set(siso(), &["preview"], json!(-5))), "preview");
}

#[test]
fn unstabilisable_plant_names_the_assumption() {
    // x₁ has pole 1.5 and is reached by neither r nor u.
    let plant = json!({
        "A": [[1.5, 0.0], [0.0, 0.5]], "B": [[0.0, 0.0], [0.0, 1.0]], "C": [[1.0, 0.55], [0.0, 0.0]],
        "D": [[1.0, -1.0], [0.0, 1e-5]], "inputs": {"r": 1, "w": 0, "u": 1}, "outputs": {"z": 2, "y": 0}
    });
    let out = synth(&set(siso(), &["plant"], plant));
    assert_bad_input(&out, "(A1)");
    assert!(String::from_utf8_lossy(&out.stderr).contains("plant"));
}

#[test]
fn wr_not_outer() {
    let nmp = json!({"A": [[0.5]], "B": [[1.0]], "C": [[2.0]], "D": [[1.0]]});
    assert_bad_input(&synth(&set(siso(), &["weights"], json!({"Wr": nmp}))), "weights.Wr");
    let unstable = json!({"A": [[1.2]], "B": [[1.0]], "C": [[0.1]], "D": [[1.0]]});
    assert_bad_input(&synth(&set(siso(), &["weights"], json!({"Wr": unstable}))), "weights.Wr");
}

#[test]
fn unknown_or_unavailable_method() {
    let out = synth(&set(siso(), &["method"], json!("fast")));
    assert_bad_input(&out, "method");
    let efficient = synth(&set(set(siso(), &["method"], json!("efficient")), &["norm"], json!("hinf")));
    assert_bad_input(&efficient, "method");
    assert!(String::from_utf8_lossy(&efficient.stderr).contains("brute-force"));
}

#[test]
fn unknown_key_and_bad_command_line() {
    let out = synth(&set(siso(), &["preveiw"], json!(3)));
    assert_bad_input(&out, "preveiw");
    assert!(String::from_utf8_lossy(&out.stderr).contains("did you mean \"preview\""));
    assert_bad_input(&run(&["synth", "/nonexistent/design.json"], ""), "/nonexistent/design.json");
    assert_bad_input(&run(&["frobnicate"], ""), "frobnicate");
    assert_bad_input(&run(&[], ""), "preview synth");
}

#[test]
fn too_large_for_brute_force_names_n() {
    let out = synth(&set(siso(), &["preview"], json!(5000)));
    assert_bad_input(&out, "N = 5000");
    assert!(String::from_utf8_lossy(&out.stderr).contains("efficient"));
}

/// A square, invertible D21 with an unstable plant: the estimation DARE has
/// Q − L'R⁻¹L = 0 and plain doubling stops at the non-stabilising X = 0 (regression for
/// the regularised doubling start). Brute force and the efficient synthesis must agree.
#[test]
fn output_feedback_with_square_d21_and_unstable_plant() {
    let design = json!({
        "Ts": 1.0,
        "plant": {
            "A": [[2.0]], "B": [[0.0, 1.0, 1.0]], "C": [[1.0], [0.0], [1.0]],
            "D": [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 2.0, 0.0]],
            "inputs": {"r": 1, "w": 1, "u": 1}, "outputs": {"z": 2, "y": 1}
        },
        "preview": 0, "norm": "h2", "information": "output", "method": "brute-force"
    });
    let brute = stdout_json(&synth(&design))["closed_loop_norm"].as_f64().unwrap();
    let efficient = stdout_json(&synth(&set(design, &["method"], json!("efficient"))))["closed_loop_norm"].as_f64().unwrap();
    assert!((brute / efficient - 1.0).abs() < 1e-9, "brute force {brute} vs efficient {efficient}");
}
