//! Every preset of the page (`www/presets/`) read through `Design::from_json` and computed
//! natively, with the numbers the thesis states for it checked against their independent
//! sources: the §1.2 closed forms (App. A.1) and Table 8.1 (docs/formulation.md, brute force).
#![cfg(not(target_arch = "wasm32"))]

use preview_core::design::Design;
use preview_core::presets::Preset;
use preview_core::view::simulation::{Playback, Simulation};

mod support;
use support::presets::{names, read, simulation, view_of};

/// Every preset listed in `index.json` has its fields and computes to finite numbers, a
/// settling loop, one step response per listed N and a simulation over its reference (or,
/// for the bicycle, a valid recorded run).
#[test]
fn every_preset_computes() {
    let listed = names();
    assert!(listed.len() >= 6, "{listed:?}");
    for name in listed {
        let p = read(&name);
        assert!(p["name"].is_string() && p["description"].is_string(), "{name}: name and description");
        let v = view_of(&p);
        assert!(v.closed_loop_norm.is_finite() && v.closed_loop_norm > 0.0, "{name}: {}", v.closed_loop_norm);
        assert_eq!(v.steps.len(), p["steps"].as_array().unwrap().len(), "{name}");
        for s in &v.steps {
            assert!(s.output.as_slice().iter().chain(s.control.as_slice()).all(|x| x.is_finite()), "{name}");
            // The loop settles: the output ends near its final value.
            let out = s.output.as_slice();
            let tail = &out[out.len() * 9 / 10..];
            let spread = tail.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
                - tail.iter().cloned().fold(f64::INFINITY, f64::min);
            assert!(spread < 0.05, "{name}, N = {}: output still moving at the end ({spread})", s.preview);
        }
        let typed = Preset::from_json(&p.to_string()).unwrap_or_else(|e| panic!("{name}: {e}"));
        if typed.recording.is_some() {
            // A recorded run to play back (the bicycle), checked by `from_json`.
            continue;
        }
        let design = Design::from_value(&p["design"]).unwrap();
        let mut run = Playback::new(&design, &simulation(&p)).unwrap_or_else(|e| panic!("{name}: {e}"));
        let trace = run.advance(run.total()).unwrap();
        assert_eq!(trace.t.as_slice().len(), run.total());
        assert!(trace.z.as_slice().iter().all(|x| x.is_finite()), "{name}: simulation");
        eprintln!(
            "{name}: norm {:.6}, γ%,imp {:?}, N99 {:?}",
            v.closed_loop_norm, v.gamma_imp_percent, v.preview_for99
        );
    }
}

/// §1.2 (App. A.1): ‖E‖₂ = √(cz² − 1)/cz^(N+1) for H2 and γ_opt = cz^(−N) for H∞, with
/// cz = 1.05, N = 20. The control weight 1e-5 moves them by less than 1e-4 relative.
#[test]
fn siso_presets_meet_the_closed_forms() {
    let cz: f64 = 1.05;
    let h2 = view_of(&read("siso_h2.json"));
    let expected = (cz * cz - 1.0).sqrt() / cz.powi(21);
    assert!((h2.closed_loop_norm / expected - 1.0).abs() < 1e-4, "{} vs {expected}", h2.closed_loop_norm);
    let hinf = view_of(&read("siso_hinf.json"));
    let gamma_opt = cz.powi(-20);
    let found = hinf.gamma_opt.unwrap();
    assert!((found / gamma_opt - 1.0).abs() < 1e-3, "{found} vs {gamma_opt}");
    assert!(hinf.gamma_low.unwrap() <= found * (1.0 + 1e-9));
    // Fig. 1.2/1.3: the feedforward K(Z) has N zeros from preview plus the plant's pole.
    assert!(hinf.zeros_computed && hinf.zeros.len() >= 20, "{} zeros", hinf.zeros.len());
    // The page does not run the O(n³) checks of `preview synth`, and says so for H∞ only.
    let uncertified = |notes: &[String]| notes.iter().any(|n| n.contains("existence tests alone"));
    assert!(uncertified(&hinf.notes) && !uncertified(&h2.notes), "{:?}", hinf.notes);
}

/// Table 8.1 at N = 50 (docs/formulation.md): 995.368 / 76.59 % and 282.026 / 97.19 %.
#[test]
fn chapter8_presets_meet_table_8_1() {
    for (name, norm, imp) in [("ch8_we1000.json", 995.368, 76.59), ("ch8_we_integral.json", 282.026, 97.19)] {
        let v = view_of(&read(name));
        assert!((v.closed_loop_norm / norm - 1.0).abs() < 1e-5, "{name}: {}", v.closed_loop_norm);
        assert!((v.gamma_imp_percent.unwrap() - imp).abs() < 0.006, "{name}: {:?}", v.gamma_imp_percent);
        let n99 = v.preview_for99.unwrap();
        let curve = v.gamma_imp_curve.percent.as_slice();
        assert!(n99 < curve.len() && curve[n99] >= 99.0 && curve[n99 - 1] < 99.0, "{name}: N99 = {n99}");
    }
}

/// The toolbox demo: γ%,imp at N = 1000 within 1 % of the N → ∞ limit (100 %).
#[test]
fn toolbox_demo_approaches_its_limit() {
    let mut p = read("toolbox_demo.json");
    p["design"]["preview"] = 1000.into();
    p["steps"] = serde_json::json!([1000]);
    let v = view_of(&p);
    assert!(v.gamma_imp_percent.unwrap() > 99.0, "{:?}", v.gamma_imp_percent);
    assert!(v.closed_loop_norm >= v.infinite_preview_norm.unwrap() * (1.0 - 1e-9));
}

/// With a chosen H∞ level, the step chart still shows shorter previews (which cannot reach
/// that level) at their own optimum, each response carrying its level.
#[test]
fn hinf_level_too_low_for_a_shorter_preview_falls_back_to_its_optimum() {
    let mut p = read("siso_hinf.json");
    let gamma_opt_20 = 1.05f64.powi(-20);
    p["design"]["gamma"] = (gamma_opt_20 * 1.01).into();
    let v = view_of(&p);
    assert!((v.closed_loop_norm / (gamma_opt_20 * 1.01) - 1.0).abs() < 1e-12, "{}", v.closed_loop_norm);
    for s in &v.steps {
        let own_optimum = 1.05f64.powi(-(s.preview as i32));
        let level = s.closed_loop_norm;
        if s.preview == 20 {
            assert_eq!(level, v.closed_loop_norm);
        } else {
            assert!((level / own_optimum - 1.0).abs() < 2e-4, "N = {}: {level} vs {own_optimum}", s.preview);
        }
    }
}

/// The rig presets' simulation is the scenario's run (`preview scenario`, the preset's
/// `runs`): the whole 90 s played through the page's simulation gives the left track
/// rod's (or the rotary motor's) metrics that the core computes.
#[test]
fn rig_presets_play_the_scenario_runs() {
    for (name, run_name, channel) in
        [("rig-force.json", "closed_loop", "left"), ("rig-preprocessor.json", "preprocessed", "")]
    {
        let p = read(name);
        let design = Design::from_value(&p["design"]).unwrap();
        let mut run = Playback::new(&design, &simulation(&p)).unwrap();
        let trace = run.advance(run.total()).unwrap();
        let (r, z, u) = (trace.r.as_slice(), trace.z.as_slice(), trace.u.as_slice());
        assert_eq!(r.len(), 90_000, "{name}: 90 s at 1 kHz");
        let mean = r.iter().zip(z).map(|(a, b)| (a - b).abs()).sum::<f64>() / r.len() as f64;
        let peak = r.iter().zip(z).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        let current = u.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let run_json = &p["runs"][run_name];
        let want = if channel.is_empty() { run_json } else { &run_json["channels"][channel] };
        for (what, got, key) in
            [("mean", mean, "mean_abs_error"), ("peak", peak, "peak_abs_error"), ("current", current, "peak_current")]
        {
            let w = want[key].as_f64().unwrap();
            assert!((got - w).abs() <= 1e-9 * w.abs().max(1.0), "{name}: {what} {got} vs {w}");
        }
        assert_eq!(run.labels().reference, "demand");
    }
}

/// The rig simulation runs the page's controller, so an N the user chose changes the run,
/// and a design the rig cannot run is refused with the field to change.
#[test]
fn rig_simulation_uses_the_pages_design_and_refuses_others() {
    let p = read("rig-preprocessor.json");
    let error_at = |d: &serde_json::Value| {
        let design = Design::from_value(d).unwrap();
        let mut run = Playback::new(&design, &simulation(&p)).unwrap();
        let t = run.advance(20_000).unwrap();
        t.r.as_slice().iter().zip(t.z.as_slice()).map(|(a, b)| (a - b).abs()).sum::<f64>()
    };
    let mut short = p["design"].clone();
    short["preview"] = 2.into();
    assert!(error_at(&short) > 1.5 * error_at(&p["design"]), "N = 2 tracks worse than N = 25");
    for (key, value, field) in [("norm", serde_json::json!("hinf"), "norm"), ("Ts", serde_json::json!(0.002), "Ts")] {
        let mut d = p["design"].clone();
        d[key] = value;
        let design = Design::from_value(&d).unwrap();
        let e = Playback::new(&design, &simulation(&p)).err().expect("refused");
        assert!(e.to_string().starts_with(field), "{e}");
    }
    let mut ripple = p["simulation"].clone();
    ripple["ripple"] = true.into();
    let e = Playback::new(&Design::from_value(&p["design"]).unwrap(), &Simulation::from_value(&ripple).unwrap())
        .err()
        .expect("refused");
    assert!(e.to_string().starts_with("simulation.ripple"), "{e}");
}
