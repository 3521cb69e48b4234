//! `preview synth` with `"method": "efficient"` for H2 (docs/cli.md): the same norm as the
//! brute force, the §4.5 block filled in, the low-order controller K̄ of (4.42), and
//! preview lengths far beyond the brute force's reach.

use serde_json::{Value, json};
use std::io::Write;
use std::process::{Command, Stdio};

fn synth(design: &Value) -> Value {
    let mut child = Command::new(env!("CARGO_BIN_EXE_preview"))
        .args(["synth", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(design.to_string().as_bytes()).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// A plant with a measurement: G = (Z − 1.05)/(Z − 0.5) tracking r(k − N), with an
/// output disturbance and measurement noise (w = [noise, disturbance]).
fn design(information: &str, method: &str, n: usize) -> Value {
    json!({
        "Ts": 0.1,
        "plant": {
            "A": [[0.5]], "B": [[0.0, 0.0, 0.3, 1.0]], "C": [[0.55], [0.0], [-0.55]],
            "D": [[1.0, 0.0, -1.0, -1.0], [0.0, 0.0, 0.0, 0.1], [0.0, 0.2, 1.0, 1.0]],
            "inputs": {"r": 1, "w": 2, "u": 1}, "outputs": {"z": 2, "y": 1}
        },
        "weights": { "Wr": {"A": [[0.8]], "B": [[1.0]], "C": [[0.2]], "D": [[1.0]]} },
        "preview": n, "norm": "h2", "information": information, "method": method
    })
}

#[test]
fn efficient_matches_brute_force_through_the_cli() {
    for information in ["full", "output"] {
        let eff = synth(&design(information, "efficient", 6));
        let brute = synth(&design(information, "brute-force", 6));
        let (a, b) = (eff["closed_loop_norm"].as_f64().unwrap(), brute["closed_loop_norm"].as_f64().unwrap());
        assert!((a - b).abs() <= 1e-8 * b, "{information}: {a} vs {b}");
        let (z0, zb) = (eff["h2"]["zero_preview"].as_f64().unwrap(), brute["h2"]["zero_preview"].as_f64().unwrap());
        assert!((z0 - zb).abs() <= 1e-8 * zb, "{information}: zero preview {z0} vs {zb}");
        let inf = eff["h2"]["infinite_preview"].as_f64().unwrap();
        let pct = eff["h2"]["gamma_imp_percent"].as_f64().unwrap();
        assert!(inf <= a && a <= z0 && (0.0..=100.0).contains(&pct), "{eff}");
    }
}

#[test]
fn efficient_output_feedback_returns_the_low_order_controller() {
    let n = 4000;
    let v = synth(&design("output", "efficient", n));
    let k = &v["controller"];
    assert_eq!(k["kind"], "output-feedback");
    // Order ng + nr = 2, inputs [y; r(k−N); …; r(k)].
    assert_eq!(k["order"], 2);
    assert_eq!(k["B"][0].as_array().unwrap().len(), 1 + n + 1);
    assert_eq!(k["inputs"][1]["size"], n + 1);
    // Default method is efficient.
    let mut d = design("full", "efficient", n);
    d.as_object_mut().unwrap().remove("method");
    let fi = synth(&d);
    assert_eq!(fi["controller"]["D"][0].as_array().unwrap().len(), 1 + n + 1 + 1 + 2);
}
