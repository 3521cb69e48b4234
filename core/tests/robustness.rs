//! Bad and extreme input through `preview synth` and `preview bicycle`: every run ends
//! with a finite answer (exit 0) or one line naming the cause (exit 2), never an
//! internal error or NaN; resources are estimated and refused up front; the JSON is read
//! exactly as written. One test per class of failure found by fuzzing (tests/fuzz.rs).

use serde_json::{Value, json};
use std::path::Path;
use std::process::Output;

mod support;

use support::cli::{has_long_decimal, run, synth, synth_text};

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Exit 0 with every number of the answer finite (JSON has no NaN: serde writes it as
/// `null`, so no `null` may stand where a number was due).
fn assert_finite_answer(out: &Output) -> Value {
    assert_eq!(out.status.code(), Some(0), "stderr: {}", stderr(out));
    let v: Value = serde_json::from_slice(&out.stdout).expect("stdout is JSON");
    assert!(v["closed_loop_norm"].as_f64().is_some_and(f64::is_finite), "{v}");
    for key in ["A", "B", "C", "D"] {
        if let Some(rows) = v["controller"][key].as_array() {
            for x in rows.iter().flat_map(|r| r.as_array().unwrap()) {
                assert!(x.as_f64().is_some_and(f64::is_finite), "controller.{key} holds {x}");
            }
        }
    }
    for (block, key) in [("h2", "zero_preview"), ("hinf", "gamma")] {
        if let Some(x) = v.get(block).map(|b| &b[key]) {
            assert!(x.as_f64().is_some_and(f64::is_finite), "{block}.{key} = {x}");
        }
    }
    v
}

/// Exit 2 with one short line that contains every one of `words`.
fn assert_refused(out: &Output, words: &[&str]) -> String {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}, stdout: {}", String::from_utf8_lossy(&out.stdout));
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    assert!(err.len() < 1200, "a short message, not {} bytes", err.len());
    for w in words {
        assert!(err.contains(w), "the message names {w:?}: {err}");
    }
    assert!(!err.contains("internal error") && !err.contains("panicked"), "{err}");
    err
}

/// Exit 0 with a finite answer, or exit 2 with a message containing `words`.
fn assert_answer_or_reason(out: &Output, words: &[&str]) {
    if out.status.code() == Some(0) {
        assert_finite_answer(out);
    } else {
        assert_refused(out, words);
    }
}

/// The repository's test design: ng = 4, lr = 3, lw = 2, m = 1, q = 1, D22 ≠ 0.
fn test_design() -> Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/designs/h2_of_ng4_lr3_n100.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// A small SISO plant with r, w and u (one each), z = 2, y = 1.
fn small() -> Value {
    json!({
        "Ts": 1.0,
        "plant": {
            "A": [[0.5]], "B": [[0.0, 0.3, 1.0]], "C": [[0.55], [0.0], [1.0]],
            "D": [[1.0, 0.2, -1.0], [0.0, 0.0, 0.1], [0.0, 0.5, 0.0]],
            "inputs": {"r": 1, "w": 1, "u": 1}, "outputs": {"z": 2, "y": 1}
        },
        "preview": 3, "norm": "h2", "information": "output"
    })
}

fn with(mut v: Value, pointer: &str, value: Value) -> Value {
    *v.pointer_mut(pointer).unwrap_or_else(|| panic!("{pointer}")) = value;
    v
}

fn with_key(mut v: Value, key: &str, value: Value) -> Value {
    v.as_object_mut().unwrap().insert(key.into(), value);
    v
}

#[test]
fn entries_whose_products_overflow_are_named_not_answered_with_nan() {
    for norm in ["h2", "hinf"] {
        let d = with_key(with(small(), "/plant/D/0/1", json!(1e300)), "norm", json!(norm));
        let err = assert_refused(&synth(&d), &["plant.D[0][1]", "1e300"]);
        assert!(err.contains("overflow"), "{err}");
    }
}

/// The small plant with `Wr`, `norm`, `information` and `method` set.
fn small_with(wr: Value, norm: &str, information: &str, method: &str) -> Value {
    let d = with_key(small(), "weights", json!({ "Wr": wr }));
    let d = with_key(with_key(d, "norm", json!(norm)), "information", json!(information));
    with_key(d, "method", json!(method))
}

fn number(v: &Value, pointer: &str) -> f64 {
    v.pointer(pointer).and_then(Value::as_f64).unwrap_or_else(|| panic!("{pointer} in {v}"))
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    serde_json::from_value(v.clone()).unwrap()
}

/// The H2 cost separates: r is measured, so the optimal controller does not depend on
/// Wr's size α, and ‖T‖₂² = α²·J_η + J_w. Two designs inside the range (α = 1 and 2)
/// give J_η and J_w, and with them the norms at any α; a Wr of 1e308, whose products
/// would overflow, and one of 1e-300 or 5e-324, whose products vanish, must give those
/// norms and the controller designed at α = 1 (its gain on η_r times α for full
/// information). Static and dynamic Wr (its B and D scaled by α), both information
/// structures.
#[test]
fn an_extreme_wr_is_a_gain_that_the_h2_synthesis_scales_out_exactly() {
    let static_wr = |a: f64| json!([[a]]);
    let dynamic_wr = |a: f64| json!({"A": [[0.5]], "B": [[0.7 * a]], "C": [[0.5]], "D": [[a]]});
    let wrs: [&dyn Fn(f64) -> Value; 2] = [&static_wr, &dynamic_wr];
    for (wr, information) in wrs.iter().flat_map(|wr| ["output", "full"].map(|i| (wr, i))) {
        let answer = |a: f64| assert_finite_answer(&synth(&small_with(wr(a), "h2", information, "efficient")));
        let (one, two) = (answer(1.0), answer(2.0));
        for key in ["/closed_loop_norm", "/h2/zero_preview", "/h2/infinite_preview"] {
            // J(1)² = J_η + J_w and J(2)² = 4 J_η + J_w.
            let (j1, j2) = (number(&one, key).powi(2), number(&two, key).powi(2));
            let (eta, w) = ((j2 - j1) / 3.0, (4.0 * j1 - j2) / 3.0);
            assert!(eta > 0.01 * j1 && w > 0.01 * j1, "both parts count: {eta}, {w}");
            for alpha in [1e308, 1e200, 1e-100, 1e-300, 5e-324] {
                let v = answer(alpha);
                let expected = (alpha * eta.sqrt()).hypot(w.sqrt());
                let got = number(&v, key);
                // J_η and J_w come from a difference of the two squared norms, each
                // accurate to about 1e-15 relative: 1e-12 leaves room for the cancellation.
                assert!(
                    (got / expected - 1.0).abs() < 1e-12,
                    "{information} Wr {alpha}: {key} {got}, expected {expected}"
                );
                let percent = |v: &Value| number(v, "/h2/gamma_imp_percent");
                if alpha > 1.0 {
                    assert!((percent(&v) - percent(&one)).abs() < 1e-9, "γ%,imp is a ratio of η costs");
                }
            }
        }
        for alpha in [1e308, 1e-300] {
            let v = answer(alpha);
            let (k, k1) = (&v["controller"], &one["controller"]);
            if information == "full" {
                // The gain on [x_g; x_p; x_r; η_r; w] (one w): η_r is its last column but one.
                let (g, g1) = (matrix(&k["D"]), matrix(&k1["D"]));
                let eta = g1[0].len() - 2;
                for (j, (x, x1)) in g[0].iter().zip(&g1[0]).enumerate() {
                    let expected = if j == eta { alpha * x1 } else { *x1 };
                    assert!((x - expected).abs() <= 1e-12 * expected.abs(), "gain column {j}: {x} vs {expected}");
                }
            } else {
                for key in ["A", "B", "C", "D"] {
                    let (m, m1) = (matrix(&k[key]), matrix(&k1[key]));
                    let scale = m1.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
                    for (x, x1) in m.iter().flatten().zip(m1.iter().flatten()) {
                        assert!((x - x1).abs() <= 1e-12 * scale, "controller.{key}: {x} vs {x1} at Wr {alpha}");
                    }
                }
            }
        }
    }
}

/// The H∞ worst case weighs r against w, so an extreme Wr is solved with w counted in
/// Wr's unit too: the closed loop of any controller is then the design's divided by the
/// unit, exactly. Without w (full information) the levels are those of Wr = 1 times
/// Wr's size (to the γ search's tolerance, 1e-4, which brackets both; γ_low, a closed
/// form, to 1e-12); with w they are those of the design written in that unit, which is
/// in range (Wr = 1e200 is 2^664 times 1.306…, w 2^-664 times its own). Where w in
/// Wr's unit leaves the doubles (Wr = 1e308, 1e-300 against w ~ 0.3), it is refused by
/// name.
#[test]
fn an_extreme_wr_scales_the_hinf_levels_exactly() {
    let no_w = |wr: f64| {
        let d = small_with(json!([[wr]]), "hinf", "full", "efficient");
        let d =
            with(with(d, "/plant/B", json!([[0.0, 1.0]])), "/plant/D", json!([[1.0, -1.0], [0.0, 0.1], [0.0, 0.0]]));
        with(d, "/plant/inputs/w", json!(0))
    };
    let one = assert_finite_answer(&synth(&no_w(1.0)));
    for alpha in [1e308, 1e200, 1e-200, 1e-300] {
        let v = assert_finite_answer(&synth(&no_w(alpha)));
        let (g, g1) = (number(&v, "/hinf/gamma") / alpha, number(&one, "/hinf/gamma"));
        assert!((g / g1 - 1.0).abs() <= 1e-4, "Wr {alpha}: γ/α {g} vs {g1}");
        let (low, low1) = (number(&v, "/hinf/gamma_low") / alpha, number(&one, "/hinf/gamma_low"));
        assert!((low / low1 - 1.0).abs() <= 1e-12, "Wr {alpha}: γ_low/α {low} vs {low1}");
    }
    let unit = 2f64.powi(664);
    let with_w = |wr: f64, w_scale: f64| {
        let d = small_with(json!([[wr]]), "hinf", "full", "efficient");
        let d = with(with(d, "/plant/B/0/1", json!(0.3 * w_scale)), "/plant/D/0/1", json!(0.2 * w_scale));
        with(d, "/plant/D/2/1", json!(0.5 * w_scale))
    };
    let (v, in_unit) = (
        assert_finite_answer(&synth(&with_w(1e200, 1.0))),
        assert_finite_answer(&synth(&with_w(1e200 / unit, 1.0 / unit))),
    );
    for key in ["/hinf/gamma", "/hinf/gamma_low", "/hinf/lower"] {
        let (x, x1) = (number(&v, key), unit * number(&in_unit, key));
        assert!((x / x1 - 1.0).abs() <= 1e-12, "{key}: {x} vs {x1}");
    }
    let (k, k1) = (matrix(&v["controller"]["D"]), matrix(&in_unit["controller"]["D"]));
    // [x_g; x_p (3); η_r; w]: the η_r and w columns times the unit.
    for (j, (x, x1)) in k[0].iter().zip(&k1[0]).enumerate() {
        let expected = if j >= 4 { unit * x1 } else { *x1 };
        assert!((x - expected).abs() <= 1e-12 * expected.abs().max(1e-300), "gain column {j}: {x} vs {expected}");
    }
    for wr in [1e308, 1e-300] {
        let err = assert_refused(
            &synth(&small_with(json!([[wr]]), "hinf", "output", "efficient")),
            &["weights.Wr", "\"norm\": \"h2\""],
        );
        assert!(err.contains("worst case"), "{err}");
    }
}

/// The brute force carries Wr in its augmented plant: an extreme Wr is refused by name,
/// with the efficient route as the fix; so, by Wr, is an H2 norm that would itself
/// overflow.
#[test]
fn an_extreme_wr_is_refused_by_name_where_it_cannot_be_scaled_out() {
    for norm in ["hinf", "h2"] {
        for wr in [1e308, 1e-300, 5e-324] {
            let d = small_with(json!([[wr]]), norm, "output", "brute-force");
            assert_refused(&synth(&d), &["weights.Wr", "brute-force", "\"method\": \"efficient\""]);
        }
    }
    // ‖T‖₂ ≈ 1.7e308 · 0.29 · 100 with the error weighted a hundredfold: beyond the doubles.
    let d = with(
        with(small_with(json!([[1.7e308]]), "h2", "output", "efficient"), "/plant/C/0/0", json!(55.0)),
        "/plant/D/0",
        json!([100.0, 20.0, -100.0]),
    );
    assert_refused(&synth(&d), &["weights.Wr", "largest double"]);
}

#[test]
fn an_extreme_setup_disturbance_is_an_answer_or_a_reason() {
    let d = json!({"Ts": 0.1, "setup": {"kind": "disturbance", "G": {"tf": [["1/(z - 0.5)", "1/(z - 0.8)"]]}, "domain": "discrete",
        "previewed_inputs": 1, "disturbance": 1e308, "Wu": 0.1}, "preview": 5, "norm": "h2", "information": "full"});
    assert_answer_or_reason(&synth(&d), &["setup", "1e308"]);
}

#[test]
fn a_huge_entry_in_a_brute_force_design_is_refused_by_name() {
    let d = with(test_design(), "/plant/A/2/0", json!(1e308));
    assert_refused(&synth(&d), &["plant.A[2][0]"]);
}

#[test]
fn a_huge_state_matrix_with_a_dynamic_wr_is_an_answer_or_a_reason() {
    let d = json!({"Ts": 1.0, "plant": {"A": [[5e149]], "B": [[1.0, 1.0]], "C": [[1.0], [0.0]],
        "D": [[1.0, -1.0], [0.0, 1.0]], "inputs": {"r": 1, "w": 0, "u": 1}, "outputs": {"z": 2, "y": 0}},
        "weights": {"Wr": {"A": [[0.5]], "B": [[1.0]], "C": [[0.5]], "D": [[1.0]]}},
        "preview": 4, "norm": "hinf", "information": "full"});
    assert_answer_or_reason(&synth(&d), &["plant.A[0][0]"]);
}

#[test]
fn hinf_output_feedback_at_long_preview_runs_in_linear_memory() {
    // N = 3000: closing the loop through D22 over the whole (N+1)·lr input would need
    // gigabytes; the static feedback keeps it O(N).
    let d = with_key(
        with_key(with_key(test_design(), "norm", json!("hinf")), "method", json!("efficient")),
        "preview",
        json!(3000),
    );
    let v = assert_finite_answer(&synth(&with_key(d, "gamma", json!(6.0))));
    assert_eq!(v["controller"]["B"][0].as_array().unwrap().len(), 1 + 3001 * 3);
}

#[test]
fn a_design_too_large_is_refused_up_front_naming_a_preview_that_fits() {
    let d = with_key(test_design(), "preview", json!(20_000));
    let err = assert_refused(&synth(&d), &["preview", "at most", "efficient"]);
    let n: u64 = err.split("at most ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
    assert!(n > 10 && n < 20_000, "{err}");
    let d = with_key(with_key(test_design(), "method", json!("efficient")), "preview", json!(1_000_000));
    let d = with_key(with_key(d, "norm", json!("hinf")), "information", json!("full"));
    assert_refused(&synth(&d), &["preview", "memory"]);
}

#[test]
fn a_repeated_key_is_an_error_naming_it() {
    let text = br#"{"norm": "h2", "norm": "hinf", "Ts": 1}"#;
    assert_refused(&synth_text(text), &["norm", "twice"]);
}

#[test]
fn whole_numbers_may_be_written_as_floats_and_a_bom_is_skipped() {
    for n in ["30.0", "3e1", "30"] {
        let text = small().to_string().replace("\"preview\":3", &format!("\"preview\":{n}"));
        let v = assert_finite_answer(&synth_text(text.as_bytes()));
        assert_eq!(v["controller"]["B"][0].as_array().unwrap().len(), 1 + 31, "{n}");
    }
    let zero = small().to_string().replace("\"preview\":3", "\"preview\":-0");
    assert_finite_answer(&synth_text(zero.as_bytes()));
    let text = format!("\u{feff}{}", small());
    assert_finite_answer(&synth_text(text.as_bytes()));
    assert_refused(&synth(&with_key(small(), "preview", json!(1e7))), &["preview", "larger than"]);
    assert_refused(&synth(&with_key(small(), "preview", json!(2.5))), &["preview", "2.5", "whole"]);
}

#[test]
fn messages_quote_little_of_the_input_and_numbers_in_short_form() {
    let long = "x".repeat(10_000_000);
    let err = assert_refused(&synth(&with_key(small(), "norm", json!(long))), &["norm"]);
    assert!(err.len() < 600, "{} bytes", err.len());
    let err = assert_refused(&synth(&with_key(small(), &"k".repeat(100_000), json!(1))), &["is not a known field"]);
    assert!(err.len() < 600, "{} bytes", err.len());
    let d = with_key(with_key(small(), "norm", json!("hinf")), "gamma", json!(1e-300));
    let err = assert_refused(&synth(&d), &["1e-300"]);
    assert!(!err.contains("0.0000000000"), "{err}");
    assert_refused(&synth_text(b"{\"Ts\": \xff\xfe}"), &["UTF-8"]);
}

/// The design of a preset of `www/presets/`.
fn preset(name: &str) -> Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../www/presets").join(name);
    let v: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    v["design"].clone()
}

/// A static weight whose square underflows (the control weight's D'D) is refused naming
/// the setup's field, not the Riccati step that would fail on it.
#[test]
fn static_weights_whose_squares_underflow_are_refused_by_name() {
    for (file, pointer, field) in [
        ("uncertain-preview.json", "/setup/Wu", "setup.Wu"),
        ("uncertain-preview.json", "/setup/We", "setup.We"),
        ("robust-tracking.json", "/setup/Wr", "setup.Wr"),
    ] {
        for x in [1e-300, -1e-100, 9.9e-76] {
            let err = assert_refused(&synth(&with(preset(file), pointer, json!(x))), &[field, "underflow"]);
            assert!(!has_long_decimal(&err), "{file} {pointer} = {x:e}: {err}");
        }
        // At the limit it is a weight like any other.
        let out = synth(&with(preset(file), pointer, json!(1e-75)));
        assert!(out.status.code() == Some(0) || !String::from_utf8_lossy(&out.stderr).contains("underflow"));
    }
}

#[test]
fn setup_readers_quote_extreme_numbers_in_short_form() {
    let extremes = [1e300, -1e300, 1e-300, -1e-300, 5e-324, 1e308, 1.01e75, 2.225e-308];
    let cases = [
        ("robust-tracking.json", vec!["/setup/rho", "/setup/Wr"]),
        (
            "uncertain-preview.json",
            vec![
                "/setup/previewed_inputs",
                "/setup/We",
                "/setup/Wu",
                "/setup/Wr",
                "/setup/Wmu",
                "/setup/noise",
                "/setup/G/A/0/0",
                "/setup/G/B/0/1",
            ],
        ),
    ];
    for (file, pointers) in cases {
        for pointer in pointers {
            for x in extremes {
                let out = synth(&with(preset(file), pointer, json!(x)));
                if out.status.code() == Some(0) {
                    assert_finite_answer(&out);
                    continue;
                }
                let err = assert_refused(&out, &[]);
                assert!(!has_long_decimal(&err), "{file} {pointer} = {x:e}: {err}");
            }
        }
    }
    // The numbers a setup reader refuses itself are quoted as written.
    let err = assert_refused(&synth(&with(preset("robust-tracking.json"), "/setup/rho", json!(-1e-300))), &["rho"]);
    assert!(err.contains("-1e-300 is not a non-negative number"), "{err}");
    let d = with(preset("uncertain-preview.json"), "/setup/previewed_inputs", json!(1e300));
    assert_refused(&synth(&d), &["previewed_inputs", "1e300 is larger than"]);
    let tf = json!({"tf": "1e300/(z - 1.1)"});
    let err = assert_refused(&synth(&with(preset("robust-tracking.json"), "/setup/G", tf)), &["setup.G", "too large"]);
    assert!(!has_long_decimal(&err), "{err}");
}

#[test]
fn an_uncontrollable_mode_of_a_huge_plant_is_quoted_in_short_form() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/designs/of_ng3_n5_unstable.json");
    let d: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let d = with_key(with(d, "/plant/A/0/2", json!(1e74)), "method", json!("brute-force"));
    let err = assert_refused(&synth(&d), &["uncontrollable", "λ = "]);
    assert!(!has_long_decimal(&err), "{err}");
}

#[test]
fn messages_say_in_plain_words_before_internal_names() {
    // An assumption that fails is said in plain words with the part of the design to
    // change, and its symbol follows in parentheses.
    let unreachable = with(with(small(), "/plant/A/0/0", json!(1.5)), "/plant/B/0/2", json!(0.0));
    let unweighted = with(with(small(), "/plant/D/0/2", json!(0.0)), "/plant/D/1/2", json!(0.0));
    let noiseless = with(small(), "/plant/D/2/1", json!(0.0));
    for (d, symbol, part) in [
        (unreachable, "(A1)", "change the plant"),
        (unweighted, "(A2)", "change the weights"),
        (noiseless, "(A5)", "change the noise model"),
    ] {
        let err = assert_refused(&synth(&d), &[symbol, part]);
        let message = err.trim_start_matches("preview: ");
        let plain = &message[..message.find('(').unwrap()];
        assert!(plain.contains(part) && plain.split_whitespace().count() >= 8, "{symbol} not said first: {err}");
        assert!(message[plain.len()..].starts_with(&format!("(assumption {symbol}")), "{err}");
    }
    // A level below the optimum says so first, whatever internal names follow.
    let d = with_key(with_key(test_design(), "norm", json!("hinf")), "method", json!("efficient"));
    for gamma in [0.5, 1e-3] {
        let err = stderr(&synth(&with_key(d.clone(), "gamma", json!(gamma))));
        assert!(err.contains("not achievable"), "{err}");
        for symbol in ["St3", "kernel head conditioning", "NoConvergence"] {
            if let Some(at) = err.find(symbol) {
                assert!(err[..at].contains('('), "{symbol} without a plain explanation before it: {err}");
            }
        }
    }
}

#[test]
fn bicycle_speed_out_of_range_names_the_option() {
    for speed in ["1e154", "1e300", "-1", "NaN", "inf"] {
        let out = run(&["bicycle", "linearise", "--speed", speed], b"");
        assert_refused(&out, &["--speed"]);
    }
}
