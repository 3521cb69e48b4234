//! `"preview_noise": σ` of the uncertain-preview setup: the design against the
//! brute-force regulator on `noisy_preview_plant` written out here, σ → 0 against the
//! efficient design, the benefit of preview falling with σ on the preset (through the
//! page's view), every bad input refused by field, and the command line.

use crate::designs::{design, rel, synth};
use crate::support::cli::{run, synth as cli_synth};
use crate::support::reference::with_shift_register;
use preview_core::design::{Controller, Design, Levels, Synthesis};
use preview_core::regulator::{closed_loop, h2_output_feedback};
use preview_core::setups::noisy_preview_plant;
use preview_core::view;
use serde_json::{Value, json};

/// The uncertain-preview preset's design with preview noise σ.
fn preset(sigma: f64) -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../www/presets/uncertain-preview.json");
    let text = std::fs::read_to_string(path).unwrap();
    let mut v = serde_json::from_str::<Value>(&text).unwrap()["design"].clone();
    v["setup"]["preview_noise"] = json!(sigma);
    v
}

fn error(v: &Value) -> String {
    Design::from_value(v).and_then(|d| d.to_problem().map(|_| d)).err().map(|e| e.to_string()).unwrap_or_default()
}

#[test]
fn the_design_is_the_brute_force_regulator_on_the_noisy_plant() {
    let d = design(&preset(0.3));
    let result = synth(&d);
    let p = noisy_preview_plant(&d.to_problem().unwrap(), 0.3).unwrap();
    let of = h2_output_feedback(&p).unwrap();
    assert!(rel(result.closed_loop_norm, of.norm) < 1e-8, "{} vs {}", result.closed_loop_norm, of.norm);
    // The printed controller closes the noisy loop at that norm.
    let Controller::OutputFeedback { a, b, c, d: dk, order, inputs } = &result.controller else { panic!() };
    assert_eq!(*order, 1 + 10, "ng + N·lr");
    assert_eq!(inputs.iter().map(|b| b.signal.as_str()).collect::<Vec<_>>(), ["y", "r(k)+σn(k)"]);
    let rows = |r: &Vec<Vec<f64>>| preview_core::linalg::from_rows("K", r).unwrap();
    let k = preview_core::lti::StateSpace::new(rows(a), rows(b), rows(c), rows(dk), d.domain()).unwrap();
    let loop_norm = closed_loop(&p, &k).unwrap().h2_norm().unwrap();
    assert!(rel(loop_norm, of.norm) < 1e-8, "{loop_norm} vs {}", of.norm);
    // So does the runnable form the page and the simulator run, its window unused.
    let runnable = Synthesis::of(&d, Levels::AsAsked).unwrap().controller;
    assert_eq!((runnable.order(), runnable.fir.nrows()), (11, 0));
    let windowed = with_shift_register(&runnable.state_space(), 1, 1, 10);
    let run_norm = closed_loop(&p, &windowed).unwrap().h2_norm().unwrap();
    assert!(rel(run_norm, of.norm) < 1e-8, "{run_norm} vs {}", of.norm);
    let h2 = result.h2.unwrap();
    let p0 = noisy_preview_plant(&d.to_problem_with_preview(0).unwrap(), 0.3).unwrap();
    assert!(rel(h2.zero_preview, h2_output_feedback(&p0).unwrap().norm) < 1e-8);
    assert!(h2.infinite_preview.is_none() && h2.gamma_imp_percent.is_none());
    assert!(result.notes[0].contains("brute-force H2 output-feedback controller of order"), "{:?}", result.notes);
}

#[test]
fn vanishing_noise_gives_the_efficient_design() {
    let efficient = synth(&design(&preset(0.0)));
    for sigma in [1e-8, 1e-10] {
        let noisy = synth(&design(&preset(sigma)));
        let r = rel(noisy.closed_loop_norm, efficient.closed_loop_norm);
        assert!(r < 1e-8, "σ = {sigma}: {} vs {} ({r:e})", noisy.closed_loop_norm, efficient.closed_loop_norm);
    }
    // σ = 0 is today's design: efficient, with the §4.5 analysis.
    assert!(efficient.h2.unwrap().gamma_imp_percent.is_some());
}

#[test]
fn the_benefit_of_preview_falls_as_the_noise_grows_on_the_preset() {
    let d = design(&preset(0.3));
    let v = view::compute(&d, &[0, 10], &|| 0.0).unwrap();
    let noisy = v.noisy_preview.unwrap();
    assert_eq!((noisy.controller_order, noisy.benefit_shown), (11, true));
    let table = view::noisy::benefit(&d, &|| 0.0).unwrap().points;
    let sigmas: Vec<f64> = table.iter().map(|p| p.sigma).collect();
    let expected = [0.0, 0.03, 0.09, 0.3, 0.9];
    assert!(sigmas.iter().zip(expected).all(|(s, e)| (s - e).abs() < 1e-15) && sigmas.len() == 5, "{sigmas:?}");
    let benefit: Vec<f64> = table.iter().map(|p| p.benefit).collect();
    assert!(benefit[0] > 0.0, "{benefit:?}");
    assert!(benefit.windows(2).all(|b| b[1] < b[0]), "not falling: {benefit:?}");
    // At the design's own σ the table's J(N) is the design's norm; at σ = 0 the efficient one.
    assert!(rel(table[3].norm, v.closed_loop_norm) < 1e-12);
    let exact = view::compute(&design(&preset(0.0)), &[0, 10], &|| 0.0).unwrap();
    assert!(rel(table[0].norm, exact.closed_loop_norm) < 1e-12);
    // Without noise the view has no noisy block, and there is no table to ask for.
    assert!(exact.noisy_preview.is_none());
    let e = view::noisy::benefit(&design(&preset(0.0)), &|| 0.0).unwrap_err().to_string();
    assert!(e.starts_with("setup.preview_noise: is 0 or absent"), "{e}");
    // Above the order limit the view says so and the table is refused by its N.
    let long = design(&with_top(preset(0.3), "preview", json!(30)));
    let v = view::compute(&long, &[0, 30], &|| 0.0).unwrap();
    assert!(!v.noisy_preview.unwrap().benefit_shown);
    assert!(v.notes.iter().any(|n| n.contains("benefit of preview against σ is not shown")), "{:?}", v.notes);
    let e = view::noisy::benefit(&long, &|| 0.0).unwrap_err().to_string();
    assert!(e.starts_with("preview: the benefit of preview against σ is not shown"), "{e}");
}

#[test]
fn bad_inputs_name_the_field_the_cause_and_the_fix() {
    let cases = [
        (preset(-0.1), "setup.preview_noise", "negative"),
        (with_setup("preview_noise", json!("NaN")), "setup.preview_noise", "finite number"),
        (with_top(preset(0.1), "method", json!("efficient")), "method", "no plant-sized reduction"),
        (with_top(preset(0.1), "norm", json!("hinf")), "norm", "brute-force H2"),
        (with_top(preset(0.1), "information", json!("full")), "information", "no effect"),
        (with_top(preset(0.1), "preview", json!(1300)), "preview N = 1300", "brute force only"),
    ];
    for (v, field, cause) in cases {
        let e = error(&v);
        assert!(e.starts_with(field) || e.contains(field), "{field}: {e}");
        assert!(e.contains(cause), "{field}: {e}");
    }
    let mut tracking = json!({"Ts": 0.1, "setup": {"kind": "tracking", "G": {"tf": "1/(z-0.5)"}, "preview_noise": 0.1},
                              "preview": 3, "norm": "h2", "information": "output"});
    assert!(error(&tracking).starts_with("setup.preview_noise: is not a known field"), "{}", error(&tracking));
    tracking["setup"]["kind"] = json!("uncertain-preview");
    tracking["setup"]["G"] = json!({"tf": [["1/(z-0.5)", "1/(z-0.8)"]]});
    assert!(error(&tracking).is_empty(), "{}", error(&tracking));
    // A σ that swamps the noise on y, and one beside it that does not.
    let swamped = preview_core::design::synthesise(&design(&preset(1e12)), &|| 0.0).unwrap_err().to_string();
    assert!(swamped.starts_with("setup.preview_noise: σ = 1e12 is so large") && swamped.contains("(A5)"), "{swamped}");
    assert!(synth(&design(&preset(1e4))).closed_loop_norm.is_finite());
    // A problem built in code meets the brute-force limit before the budget of a design.
    let mut long = design(&preset(0.1)).to_problem().unwrap();
    long.preview = 1300;
    let e = preview_core::design::noisy::solve(&long, 0.1).unwrap_err().to_string();
    assert!(e.starts_with("preview: N = 1300") && e.contains("limit 1200") && e.contains("at most 1199"), "{e}");
    // Explicit brute force is the same design.
    let brute = synth(&design(&with_top(preset(0.1), "method", json!("brute-force"))));
    assert_eq!(brute.closed_loop_norm, synth(&design(&preset(0.1))).closed_loop_norm);
}

fn with_setup(key: &str, value: Value) -> Value {
    let mut v = preset(0.0);
    v["setup"][key] = value;
    v
}

fn with_top(mut v: Value, key: &str, value: Value) -> Value {
    v[key] = value;
    v
}

#[test]
fn the_command_line_prints_the_design_and_refuses_the_plant_form() {
    let out = cli_synth(&preset(0.3));
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let printed: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(printed["controller"]["order"], json!(11));
    let plant = run(&["plant", "-"], preset(0.3).to_string());
    let err = String::from_utf8_lossy(&plant.stderr);
    assert_eq!(plant.status.code(), Some(2), "{err}");
    assert!(err.starts_with("preview: setup.preview_noise: cannot be written"), "{err}");
    for v in [preset(-1.0), with_top(preset(0.1), "norm", json!("hinf"))] {
        let out = cli_synth(&v);
        assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
    }
}

#[test]
fn the_exported_controller_is_the_full_order_one_fed_the_noisy_measurement() {
    use preview_core::export::{Kind, Language, Runnable, export};
    let d = design(&preset(0.3));
    let runnable = Runnable::new(&d).unwrap();
    assert_eq!((runnable.kind, runnable.order(), runnable.taps()), (Kind::FullOrder, 11, 0));
    let files = export(&d, Language::Python, "noisy").unwrap();
    assert!(files[0].contents.contains("preview noise sigma = 0.3 (r_new is the measured r(k) + sigma n(k))"));
}
