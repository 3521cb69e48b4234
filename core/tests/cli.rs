//! The `preview` command line against its contract (docs/cli.md): a valid design prints
//! one parseable JSON object with the documented keys; every class of bad input exits
//! with status 2 and exactly one stderr line that names the field; nothing panics.

use serde_json::{Value, json};
use std::process::Output;

mod support;

use support::cli::{run, synth};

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
    assert!(text.contains("preview synth design.json") && text.contains("brute-force"), "{text}");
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
fn unknown_method() {
    let out = synth(&set(siso(), &["method"], json!("fast")));
    assert_bad_input(&out, "method");
    assert!(String::from_utf8_lossy(&out.stderr).contains("brute-force"));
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
    let efficient =
        stdout_json(&synth(&set(design, &["method"], json!("efficient"))))["closed_loop_norm"].as_f64().unwrap();
    assert!((brute / efficient - 1.0).abs() < 1e-9, "brute force {brute} vs efficient {efficient}");
}

/// A plant with a measurement for the H∞ tests: G = (Z − 1.05)/(Z − 0.5) tracking
/// r(k − N), with measurement noise and an output disturbance (w = [noise, disturbance]),
/// and a first-order Wr; N = 6 (augmented order 8, within the brute force's reach).
fn measured(information: &str, method: &str) -> Value {
    json!({
        "Ts": 0.1,
        "plant": {
            "A": [[0.5]], "B": [[0.0, 0.0, 0.3, 1.0]], "C": [[0.55], [0.0], [-0.55]],
            "D": [[1.0, 0.0, -1.0, -1.0], [0.0, 0.0, 0.0, 0.1], [0.0, 0.2, 1.0, 1.0]],
            "inputs": {"r": 1, "w": 2, "u": 1}, "outputs": {"z": 2, "y": 1}
        },
        "weights": { "Wr": {"A": [[0.8]], "B": [[1.0]], "C": [[0.2]], "D": [[1.0]]} },
        "preview": 6, "norm": "hinf", "information": information, "gamma": null, "method": method
    })
}

/// A JSON array of rows as a matrix (`cols` gives the width of an empty array).
fn matrix(v: &Value, cols: usize) -> preview_core::linalg::Matrix {
    let rows = v.as_array().unwrap();
    let width = rows.first().map_or(cols, |r| r.as_array().unwrap().len());
    preview_core::linalg::Matrix::from_fn(rows.len(), width, |i, j| rows[i][j].as_f64().unwrap())
}

/// Both searches bracket γ_opt from above to a relative 1e-4 (docs/cli.md: "gamma" null is
/// the optimum), so the two printed levels agree to that; γ_low (Lemma 7.5) lies below.
#[test]
fn efficient_hinf_matches_brute_force() {
    for information in ["full", "output"] {
        let eff = stdout_json(&synth(&measured(information, "efficient")));
        let brute = stdout_json(&synth(&measured(information, "brute-force")));
        let (a, b) = (eff["hinf"]["gamma"].as_f64().unwrap(), brute["hinf"]["gamma"].as_f64().unwrap());
        assert!((a - b).abs() <= 1e-4 * a.max(b), "{information}: efficient γ {a} vs brute force {b}");
        assert_eq!(eff["closed_loop_norm"].as_f64().unwrap(), a);
        let low = eff["hinf"]["gamma_low"].as_f64().unwrap();
        assert!(low > 0.0 && low <= a, "{information}: γ_low {low} vs γ {a}");
        assert!(eff.get("h2").is_none());
    }
    // The full-information gain acts on [x_g (1); x_p (6); x_r (1); η_r (1); w (2)].
    let fi = stdout_json(&synth(&measured("full", "efficient")));
    assert_eq!(fi["controller"]["kind"], "full-information");
    assert_eq!(fi["controller"]["D"][0].as_array().unwrap().len(), 1 + 6 + 1 + 1 + 2);
    // The default method is efficient.
    let mut d = measured("full", "efficient");
    d.as_object_mut().unwrap().remove("method");
    assert_eq!(stdout_json(&synth(&d))["hinf"], fi["hinf"]);
}

/// The printed low-order K̄ (inputs [y; r(k−N); …; r(k)]), fed through a shift register
/// from r(k) and closed around the augmented plant (lower LFT), is stable and its
/// ‖T[η_r; w]→z‖∞ is at most the printed γ, and at least the optimum (it is optimal).
#[test]
fn efficient_hinf_output_feedback_controller_achieves_gamma() {
    use preview_core::design::Design;
    use preview_core::linalg::{Matrix, eye, vstack, zeros};
    use preview_core::lti::{StateSpace, append, lft, series};
    let design = measured("output", "efficient");
    let v = stdout_json(&synth(&design));
    let gamma = v["hinf"]["gamma"].as_f64().unwrap();
    let k = &v["controller"];
    assert_eq!(k["kind"], "output-feedback");
    let problem = Design::from_json(&design.to_string()).unwrap().to_problem().unwrap();
    let (q, lr, m, n) = (1, 1, 1, 6);
    let order = k["order"].as_u64().unwrap() as usize;
    assert_eq!(order, 2, "K̄ has the order ng + nr of (6.79)");
    let domain = problem.g.domain;
    let kbar = StateSpace::new(
        matrix(&k["A"], order),
        matrix(&k["B"], q + (n + 1) * lr),
        matrix(&k["C"], order),
        matrix(&k["D"], q + (n + 1) * lr),
        domain,
    )
    .unwrap();
    // r(k) ↦ [r(k−N); …; r(k)]: the shift register x_p = [r(k−N); …; r(k−1)].
    let np = n * lr;
    let shift = StateSpace::new(
        Matrix::from_fn(np, np, |i, j| if j == i + lr { 1.0 } else { 0.0 }),
        Matrix::from_fn(np, lr, |i, j| if i + lr == np + j { 1.0 } else { 0.0 }),
        vstack(&[&eye(np), &zeros(lr, np)]),
        vstack(&[&zeros(np, lr), &eye(lr)]),
        domain,
    )
    .unwrap();
    let feed = append(&[&StateSpace::gain(eye(q), domain), &shift]).unwrap();
    let controller = series(&feed, &kbar).unwrap();
    let plant = problem.augmented().unwrap().state_space();
    let closed = lft(&plant, &controller, q + lr, m).unwrap();
    let rho = preview_core::linalg::spectral_radius(&closed.a).unwrap();
    assert!(rho < 1.0, "closed loop unstable (ρ = {rho})");
    let norm = closed.hinf_norm(1e-7).unwrap().value;
    assert!(norm <= gamma * (1.0 + 1e-6), "‖T‖∞ = {norm} above γ = {gamma}");
    let brute = stdout_json(&synth(&measured("output", "brute-force")));
    let lower = brute["hinf"]["gamma"].as_f64().unwrap() * (1.0 - 1e-4);
    assert!(norm >= lower * (1.0 - 1e-6), "‖T‖∞ = {norm} below the optimum's bracket {lower}");
}

/// A level below the optimum exits with status 2 and names the achievable level (the
/// optimum printed by the `"gamma": null` run); a level above it gives the central
/// controller at exactly that level.
#[test]
fn efficient_hinf_at_a_given_gamma() {
    for information in ["full", "output"] {
        let optimum = stdout_json(&synth(&measured(information, "efficient")))["hinf"]["gamma"].as_f64().unwrap();
        let above = 1.05 * optimum;
        let v = stdout_json(&synth(&set(measured(information, "efficient"), &["gamma"], json!(above))));
        assert_eq!(v["closed_loop_norm"].as_f64().unwrap(), above, "{information}");
        assert_eq!(v["hinf"]["gamma"].as_f64().unwrap(), above, "{information}");
        let low = 0.9 * optimum;
        let out = synth(&set(measured(information, "efficient"), &["gamma"], json!(low)));
        assert_bad_input(&out, &format!("γ = {low}"));
        let err = String::from_utf8_lossy(&out.stderr);
        let named: f64 = err
            .split("choose γ above ")
            .nth(1)
            .and_then(|t| t.split_whitespace().next())
            .and_then(|t| t.parse().ok())
            .unwrap_or_else(|| panic!("{information}: no achievable level in: {err}"));
        assert!((named - optimum).abs() <= 1e-5 * optimum, "{information}: names {named}, optimum {optimum}");
    }
}

/// A synthesis reports each Riccati equation it solved: the efficient H2
/// full-information design its control DARE, the H∞ output-feedback design the reduced
/// DARE and the estimation DARE at the returned γ, the brute force its equations of the
/// augmented order; each solution satisfies its equation and stabilises, and the
/// control equations have a condition estimate.
#[test]
fn designs_report_their_riccati_equations() {
    let efficient = set(siso(), &["method"], json!("efficient"));
    let h2 = stdout_json(&synth(&efficient));
    let hinf = stdout_json(&synth(&set(set(efficient, &["norm"], json!("hinf")), &["information"], json!("output"))));
    let brute_h2 = stdout_json(&synth(&set(siso(), &["information"], json!("output"))));
    let brute_hinf = stdout_json(&synth(&set(siso(), &["norm"], json!("hinf"))));
    for (v, equations) in [
        (&h2, vec!["H2 control DARE (4.8)"]),
        (&hinf, vec!["reduced H∞ full-information DARE (6.59)", "H∞ estimation DARE (6.76)"]),
        (&brute_h2, vec!["H2 control DARE (4.4)", "H2 estimation DARE (4.32)"]),
        (&brute_hinf, vec!["H∞ control DARE (6.1)"]),
    ] {
        let reports = v["riccati"].as_array().unwrap_or_else(|| panic!("no riccati in {v}"));
        let names: Vec<&str> = reports.iter().map(|r| r["equation"].as_str().unwrap()).collect();
        assert_eq!(names, equations);
        for r in reports {
            assert!(r["relative_residual"].as_f64().unwrap() < 1e-8, "{r}");
            assert!(r["closed_loop_spectral_radius"].as_f64().unwrap() < 1.0, "{r}");
            assert!(["doubling", "schur"].contains(&r["method"].as_str().unwrap()), "{r}");
            assert!(r["order"].as_u64().unwrap() >= 1, "{r}");
            assert!(r["condition_estimate"].is_null() || r["condition_estimate"].as_f64().unwrap() > 0.0, "{r}");
        }
    }
    assert!(h2["riccati"][0]["condition_estimate"].as_f64().is_some(), "{h2}");
    // The brute force's equations are of the augmented order ng + N·lr = 1 + 3, and its
    // control DAREs have a condition estimate (the estimation DARE of this design without
    // measurement noise has X = 0, where no relative condition is defined).
    for v in [&brute_h2, &brute_hinf] {
        assert!(v["riccati"].as_array().unwrap().iter().all(|r| r["order"] == 4), "{v}");
        assert!(v["riccati"][0]["condition_estimate"].as_f64().is_some_and(|k| k > 0.0), "{v}");
    }
}
