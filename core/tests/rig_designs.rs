//! The §10.2 force-control and §10.3 pre-processor designs over the synthetic standard
//! test data at 1 kHz: the printed filters play their described roles, the improvements
//! reach their targets (force ≥ 3× in mean |error| over open loop, pre-processor ≥ 4×
//! over the raw demand), the force loop stays stable with ±10 % ripple, the scenario JSON
//! and the page presets agree with the designs.

use preview_core::design::{Design, synthesise};
use preview_core::linalg::{c64, spectral_radius};
use preview_core::lti::StateSpace;
use preview_core::presets::Preset;
use preview_core::rig::force_control::{self, ForceWeights};
use preview_core::rig::{CURB_STRIKES, DATA_RATE_HZ, RigRuns, TestData, frozen_ripple_loop, peak};
use std::sync::OnceLock;

fn force() -> &'static RigRuns {
    static S: OnceLock<RigRuns> = OnceLock::new();
    S.get_or_init(|| RigRuns::force().unwrap())
}

fn preprocessing() -> &'static RigRuns {
    static S: OnceLock<RigRuns> = OnceLock::new();
    S.get_or_init(|| RigRuns::preprocessor().unwrap())
}

/// |W(e^{jωTs})| of a SISO weight at frequency `hz`.
fn gain(w: &StateSpace, hz: f64) -> f64 {
    let z = c64::cis(2.0 * std::f64::consts::PI * hz * 0.001);
    w.evaluate(z).unwrap()[(0, 0)].norm()
}

#[test]
fn rig_force_filters_play_their_described_roles() {
    let w = ForceWeights::thesis().unwrap();
    for f in [&w.wwr, &w.wwd, &w.we, &w.wu] {
        assert!(spectral_radius(&f.a).unwrap() < 1.0, "every filter is stable");
    }
    // Wwr: the steering-angle spectrum, ~0.5 rad at DC, a 1.6 Hz double corner
    // (−40 dB/decade above it: (1.6/20)² ≈ 0.0064 at 20 Hz).
    assert!((gain(&w.wwr, 0.0) - 0.5205).abs() < 1e-3);
    assert!(gain(&w.wwr, 20.0) < 0.01 * gain(&w.wwr, 0.0));
    // Wwd: "mostly low frequency": 20.6 A at DC, < 0.03 A at Nyquist.
    assert!((gain(&w.wwd, 0.0) - 20.62).abs() < 0.01 && gain(&w.wwd, 500.0) < 0.03);
    // We: large at very low frequency; 1/ω above its 0.16 Hz corner, levelling out only
    // from ~100 Hz to Nyquist (the printed reading is only partly "flat").
    assert!((gain(&w.we, 0.0) - 1000.0).abs() < 1e-6);
    let (low, mid, high) = (gain(&w.we, 10.0), gain(&w.we, 100.0), gain(&w.we, 500.0));
    assert!((low * 2.0 * std::f64::consts::PI * 10.0 * 0.001 - 1.0).abs() < 0.05, "1/ω at 10 Hz: {low}");
    assert!(mid / high < 4.0 && mid < 2.0, "level near Nyquist: {mid} … {high}");
    // Wu: zero at DC (low-frequency current free), rising to ~9.5e4 at Nyquist.
    assert!(gain(&w.wu, 0.0) < 1e-6 * gain(&w.wu, 500.0), "{}", gain(&w.wu, 0.0));
    let rising: Vec<f64> = [0.1, 1.0, 10.0, 100.0, 500.0].iter().map(|&f| gain(&w.wu, f)).collect();
    assert!(rising.windows(2).all(|p| p[1] > p[0]), "{rising:?}");
    assert!((rising[4] - 49800.0 * 4.0 * 1.9 / 3.9822).abs() < 1.0, "{}", rising[4]);
}

#[test]
fn rig_force_control_beats_open_loop_three_times() {
    let s = force();
    let mean = |name: &str| s.run(name).unwrap().overall.mean_abs_error;
    let peak_err = |name: &str| s.run(name).unwrap().overall.peak_abs_error;
    let nominal = mean("open_loop") / mean("closed_loop");
    let rippled = mean("open_loop_ripple") / mean("closed_loop_ripple");
    println!("rig-force: mean |error| improvement {nominal:.2}× nominal, {rippled:.2}× with ripple");
    assert!(nominal >= 3.0, "nominal improvement {nominal}");
    assert!(rippled >= 3.0, "improvement with ripple {rippled}");
    assert!(peak_err("open_loop") / peak_err("closed_loop") > 1.5);
    // Each track rod improves, not just the sum (the stiffer right linkage has the
    // smaller open-loop error: 2.9× nominal).
    for side in ["left", "right"] {
        let side_mean = |run: &str| s.run(run).unwrap().channels[side].mean_abs_error;
        assert!(side_mean("open_loop") / side_mean("closed_loop") >= 2.5, "{side}");
        assert!(side_mean("open_loop_ripple") / side_mean("closed_loop_ripple") >= 3.0, "{side}");
    }
    // γ%,imp at N = 25 (§10.2.2: "sufficient to achieve γ%,prev = 100.0 %").
    assert!(s.synthesised.gamma_imp_percent > 99.0);
}

#[test]
fn rig_force_loop_stays_stable_with_ripple() {
    let s = force();
    // Ripple barely moves the closed loop, while it nearly doubles the open-loop error.
    let mean = |name: &str| s.run(name).unwrap().overall.mean_abs_error;
    assert!(mean("closed_loop_ripple") < 1.2 * mean("closed_loop"));
    assert!(mean("open_loop_ripple") > 1.5 * mean("open_loop"));
    // The loop frozen at every corner of the ±10 % gain box is stable.
    for gains in [[0.9, 0.9], [1.1, 1.1], [0.9, 1.1], [1.1, 0.9], [1.0, 1.0]] {
        let cl = frozen_ripple_loop(&s.plant, &s.synthesised.controller, gains).unwrap();
        let rho = spectral_radius(&cl.a).unwrap();
        assert!(rho < 1.0, "gains {gains:?}: ρ = {rho}");
    }
    // The check can fail: a far larger gain error does destabilise the loop.
    let far = frozen_ripple_loop(&s.plant, &s.synthesised.controller, [40.0, 40.0]).unwrap();
    assert!(spectral_radius(&far.a).unwrap() > 1.0);
}

#[test]
fn rig_preprocessor_beats_raw_demand_four_times() {
    let s = preprocessing();
    let raw = &s.run("raw").unwrap().overall;
    let pre = &s.run("preprocessed").unwrap().overall;
    let ratio = raw.mean_abs_error / pre.mean_abs_error;
    println!(
        "rig-preprocessor: mean |error| improvement {ratio:.2}×, peak {:.2}×",
        raw.peak_abs_error / pre.peak_abs_error
    );
    assert!(ratio >= 4.0, "improvement {ratio}");
    assert!(pre.peak_abs_error < raw.peak_abs_error);
    // As in Fig. 10.15, the pre-processed demand needs more rotary current.
    assert!(pre.peak_current > raw.peak_current);
    assert!(s.synthesised.gamma_imp_percent > 99.9);
}

#[test]
fn rig_test_data_is_reproducible_and_shaped_like_the_thesis() {
    let a = TestData::standard();
    assert_eq!(a, TestData::standard());
    assert_ne!(a, TestData::generate(a.seed + 1, 90.0).unwrap());
    assert_eq!(a.steering_deg.len(), (90.0 * DATA_RATE_HZ) as usize);
    assert!(peak(&a.steering_deg) <= 100.0 && peak(&a.steering_deg) > 80.0);
    assert!(a.steering_deg[0] == 0.0 && a.left_force[0] == 0.0, "starts at rest");
    // Curb strikes: the largest sample-to-sample force jumps are at 57 s and 64 s.
    let jumps = |f: &[f64]| {
        let (i, _) = f
            .windows(2)
            .enumerate()
            .fold((0, 0.0), |(bi, b), (i, w)| if (w[1] - w[0]).abs() > b { (i, (w[1] - w[0]).abs()) } else { (bi, b) });
        i as f64 / DATA_RATE_HZ
    };
    for (f, strike) in [(&a.left_force, CURB_STRIKES[0]), (&a.right_force, CURB_STRIKES[1])] {
        let t = jumps(f);
        assert!((strike..strike + 1.0).contains(&t), "largest jump at {t} s");
    }
    let held = a.held(0.001, 25);
    assert_eq!(held.left_force.len(), 90_025);
    assert_eq!(held.left_force[49], a.left_force[0]);
    assert_eq!(held.left_force[50], a.left_force[1]);
    assert!(TestData::generate(1, 0.5).unwrap_err().to_string().contains("duration"));
}

#[test]
fn rig_scenario_json_has_named_runs_and_units() {
    let v = preview_core::scenario::run("rig-force").unwrap();
    for run in ["open_loop", "closed_loop", "open_loop_ripple", "closed_loop_ripple"] {
        for key in ["mean_abs_error", "peak_abs_error", "peak_current"] {
            assert!(v["runs"][run][key].as_f64().unwrap() > 0.0, "{run}.{key}");
        }
    }
    assert_eq!(v["units"]["mean_abs_error"], "N");
    assert_eq!(v["units"]["peak_current"], "A");
    let err = preview_core::scenario::run("rig").unwrap_err().to_string();
    assert!(err.contains("rig-force") && err.contains("rig-preprocessor"), "{err}");
}

/// The committed presets' design JSON gives, through `preview synth`'s path, the
/// scenario's norm (the presets test keeps the files current).
#[test]
fn rig_presets_synthesise_through_the_cli_design() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../www/presets");
    for (file, expected) in [("rig-force.json", force()), ("rig-preprocessor.json", preprocessing())] {
        let preset = Preset::from_json(&std::fs::read_to_string(dir.join(file)).unwrap()).unwrap();
        let result = synthesise(&Design::from_value(&preset.design).unwrap(), &|| 0.0).unwrap();
        let norm = expected.synthesised.h2_norm;
        assert!((result.closed_loop_norm - norm).abs() <= 1e-9 * norm, "{file}");
    }
}

#[test]
fn rig_designs_match_brute_force_on_the_augmented_plant() {
    // The efficient synthesis (plant-sized Riccati equations, ch. 4) against the
    // generalised regulator on the augmented plant of order ng + N·lr (76 and 35 here).
    for s in [force(), preprocessing()] {
        let mut design = s.design.design.clone();
        design.method = preview_core::design::Method::BruteForce;
        let brute = synthesise(&design, &|| 0.0).unwrap().closed_loop_norm;
        let efficient = s.synthesised.h2_norm;
        assert!(
            (brute - efficient).abs() <= 1e-6 * efficient,
            "{}: brute force {brute} vs efficient {efficient}",
            s.name
        );
    }
}

#[test]
fn rig_force_run_matches_a_linear_simulation_of_the_closed_loop() {
    // The run loop (ControllerRuntime with its ring buffer, the rig stepped sample by
    // sample) against lti::simulate of the lower LFT of Gc with K̄'s state space, whose
    // inputs are [y; r(k−N); …; r(k)] with r(k−N+j) = demand(k+j): first 10 s, no ripple.
    use preview_core::linalg::{Matrix, block, eye, from_row_slice, hstack, sub, vstack, zeros};
    use preview_core::lti::lft;
    use preview_core::rig::RigModel;
    use preview_core::rig::{ForceControl, force_run};
    let s = force();
    let k = &s.synthesised.controller;
    let (n_ahead, steps) = (k.preview, 10_000);
    let full = TestData::standard().held(0.001, n_ahead);
    let cut = |v: &[f64]| v[..steps + n_ahead].to_vec();
    let data = preview_core::rig::HeldData {
        ts: full.ts,
        steering_rad: cut(&full.steering_rad),
        left_force: cut(&full.left_force),
        right_force: cut(&full.right_force),
    };
    let run = force_run(&s.plant, &RigModel::thesis(), &data, ForceControl::Preview(k), None).unwrap();

    let gc = &s.plant;
    let (n, window) = (gc.order(), 2 * (n_ahead + 1));
    // P: inputs [θd; window; u], outputs [Ftl, Ftr; y = xl, xr, Ftl, Ftr, θd; window].
    let (bu, bth) = (sub(&gc.b, 0, 0, n, 2), sub(&gc.b, 0, 2, n, 1));
    let (cf, cx) = (sub(&gc.c, 0, 0, 2, n), sub(&gc.c, 2, 0, 2, n));
    let one = from_row_slice(1, 1, &[1.0]);
    let p = StateSpace::new(
        gc.a.clone(),
        hstack(&[&bth, &zeros(n, window), &bu]),
        vstack(&[&cf, &cx, &cf, &zeros(1 + window, n)]),
        block(&[
            &[&zeros(6, 1), &zeros(6, window), &zeros(6, 2)],
            &[&one, &zeros(1, window), &zeros(1, 2)],
            &[&zeros(window, 1), &eye(window), &zeros(window, 2)],
        ]),
        gc.domain,
    )
    .unwrap();
    let cl = lft(&p, &k.state_space(), 5 + window, 2).unwrap();
    let inputs = Matrix::from_fn(steps, 1 + window, |i, j| match j {
        0 => data.steering_rad[i],
        j => {
            let (tap, side) = ((j - 1) / 2, (j - 1) % 2);
            if side == 0 { data.left_force[i + tap] } else { data.right_force[i + tap] }
        }
    });
    let sim = cl.simulate(&inputs, None).unwrap();
    let mean = (0..steps)
        .map(|i| (data.left_force[i] - sim.outputs[(i, 0)]).abs() + (data.right_force[i] - sim.outputs[(i, 1)]).abs())
        .sum::<f64>()
        / (2 * steps) as f64;
    let got = run.overall.mean_abs_error;
    assert!((got - mean).abs() <= 1e-6 * mean, "run loop {got} vs linear simulation {mean}");
}

#[test]
fn rig_runs_refuse_mismatched_plants_and_data() {
    use preview_core::rig::RigModel;
    use preview_core::rig::{ForceControl, force_run, rotary_run};
    let (force, rotary) = (force(), preprocessing());
    let data = TestData::standard().held(0.001, 25);
    let err = force_run(&rotary.plant, &RigModel::thesis(), &data, ForceControl::OpenLoop, None).unwrap_err();
    assert!(err.to_string().contains("4 outputs") && err.to_string().contains("force_closed_loop"), "{err}");
    let mut short = data.clone();
    short.left_force.truncate(10);
    let err = rotary_run(&rotary.plant, &RigModel::thesis(), &short, None).unwrap_err();
    assert!(err.to_string().contains("TestData::held"), "{err}");
    let tiny = TestData::standard().held(0.001, 0);
    let few = preview_core::rig::HeldData {
        ts: 0.001,
        steering_rad: tiny.steering_rad[..20].to_vec(),
        left_force: tiny.left_force[..20].to_vec(),
        right_force: tiny.right_force[..20].to_vec(),
    };
    let k = ForceControl::Preview(&force.synthesised.controller);
    let err = force_run(&force.plant, &RigModel::thesis(), &few, k, None).unwrap_err();
    assert!(err.to_string().contains("preview of 25"), "{err}");
}

#[test]
fn rig_force_control_needs_the_preview() {
    // §10.2.3: "the best H2 non-preview controller design did not perform any better than
    // the open-loop controls … the use of preview was therefore crucial". The same
    // weights with N = 0 recover little of the N = 25 improvement.
    use preview_core::rig::RigModel;
    use preview_core::rig::{ForceControl, force_run};
    let s = force();
    let mut setup = force_control::design().unwrap();
    setup.design.preview = 0;
    let k0 = setup.synthesise().unwrap().controller;
    let data = TestData::standard().held(0.001, 0);
    let no_preview = force_run(&s.plant, &RigModel::thesis(), &data, ForceControl::Preview(&k0), None).unwrap();
    let open = s.run("open_loop").unwrap().overall.mean_abs_error;
    let preview = s.run("closed_loop").unwrap().overall.mean_abs_error;
    let n0 = no_preview.overall.mean_abs_error;
    println!("rig-force mean |error|: open loop {open:.1} N, N = 0 {n0:.1} N, N = 25 {preview:.1} N");
    assert!(n0 > 2.0 * preview && open / n0 < 1.5, "N = 0: {n0}");
}

#[test]
fn rig_designs_barely_depend_on_wr_at_n_25() {
    // Corollary 4.10 (§10.3.2): with a long enough preview Wr does not affect the
    // controller, which is why Wr = I is used where the thesis prints none. A coloured,
    // outer Wr = (z − 0.5)/(z − 0.95) on every channel changes the runs by under 5 %.
    use preview_core::design::Weight;
    use preview_core::rig::RigModel;
    use preview_core::rig::{ForceControl, force_run, rotary_run};
    let coloured = |lr: usize| {
        let diag = |v: f64| (0..lr).map(|i| (0..lr).map(|j| if i == j { v } else { 0.0 }).collect()).collect();
        Weight::StateSpace { a: diag(0.95), b: diag(1.0), c: diag(0.45), d: diag(1.0) }
    };
    let data = TestData::standard().held(0.001, 25);
    let model = RigModel::thesis();
    let (f, p) = (force(), preprocessing());
    let mut setup = f.design.clone();
    setup.design.weights.wr = Some(coloured(2));
    let k = setup.synthesise().unwrap().controller;
    let with = force_run(&f.plant, &model, &data, ForceControl::Preview(&k), None).unwrap().overall.mean_abs_error;
    let base = f.run("closed_loop").unwrap().overall.mean_abs_error;
    assert!((with - base).abs() < 0.05 * base, "force: Wr coloured {with} vs Wr = I {base}");
    let mut setup = p.design.clone();
    setup.design.weights.wr = Some(coloured(1));
    let k = setup.synthesise().unwrap().controller;
    let with = rotary_run(&p.plant, &model, &data, Some(&k)).unwrap().overall.mean_abs_error;
    let base = p.run("preprocessed").unwrap().overall.mean_abs_error;
    assert!((with - base).abs() < 0.05 * base, "pre-processor: Wr coloured {with} vs Wr = 1 {base}");
}
