//! ZMP preview control (Kajita et al. 2003) against an independent derivation of the
//! classical servo solution of Katayama et al. (1985), written here with its own
//! Riccati equation: the 4-state incremental system X = [e; Δx] of the cart-table model,
//! its DARE solved by the structure-preserving doubling algorithm in nalgebra (neither
//! the library's Riccati solvers nor its linear algebra), the gains
//!
//! ```text
//! K = (R + B̃'PB̃)⁻¹B̃'PÃ = [Gi, Gx],   Gp(j) = (R + B̃'PB̃)⁻¹B̃'(Ãc')^(j−1)PẼ,   Ãc = Ã − B̃K
//! ```
//!
//! and the incremental law Δu(k) = −Gi·e(k) − Gx·Δx(k) − Σⱼ Gp(j)·Δp_ref(k + j) run on
//! the cart-table model, against the library's summed-form walk.

use nalgebra::{Matrix1, Matrix3, Matrix4, Vector3, Vector4};
use preview_core::view::closed_loop::OutputSignal;
use preview_core::walking::{FootstepPlan, ZmpWalking};

/// The Katayama solution for the Kajita parameters, derived independently.
struct Katayama {
    a: Matrix3<f64>,
    b: Vector3<f64>,
    c: Vector3<f64>,
    gi: f64,
    gx: Vector3<f64>,
    gp: Vec<f64>,
}

/// The stabilising solution of P = Q + A'PA − A'PB(R + B'PB)⁻¹B'PA by the
/// structure-preserving doubling algorithm (Chu, Fan, Lin 2005): quadratically convergent.
fn doubling_dare(a: Matrix4<f64>, b: Vector4<f64>, q: Matrix4<f64>, r: f64) -> Matrix4<f64> {
    let (mut ak, mut gk, mut hk) = (a, b * b.transpose() / r, q);
    for _ in 0..200 {
        // (I + GH)⁻¹ through a pivoted LU (nalgebra's 4×4 inverse is the cofactor formula).
        let w = (Matrix4::identity() + gk * hk).lu();
        let solve = |m: Matrix4<f64>| w.solve(&m).expect("I + GH invertible");
        let next_h = hk + ak.transpose() * hk * solve(ak);
        let next_g = gk + ak * solve(gk * ak.transpose());
        let next_a = ak * solve(ak);
        let converged = (next_h - hk).norm() <= 1e-15 * next_h.norm();
        (ak, gk, hk) = (next_a, next_g, next_h);
        if converged {
            return hk;
        }
    }
    panic!("doubling did not converge");
}

fn katayama(z: &ZmpWalking) -> Katayama {
    let t = z.ts;
    let a = Matrix3::new(1.0, t, t * t / 2.0, 0.0, 1.0, t, 0.0, 0.0, 1.0);
    let b = Vector3::new(t.powi(3) / 6.0, t * t / 2.0, t);
    let c = Vector3::new(1.0, 0.0, -z.com_height / z.gravity);
    // X = [e; Δx]: e⁺ = e + C·A·Δx + C·B·Δu − Δp_ref, Δx⁺ = A·Δx + B·Δu.
    let ca = c.transpose() * a;
    let mut at = Matrix4::identity();
    at.fixed_view_mut::<1, 3>(0, 1).copy_from(&ca);
    at.fixed_view_mut::<3, 3>(1, 1).copy_from(&a);
    let bt = Vector4::new(c.dot(&b), b[0], b[1], b[2]);
    let et = Vector4::new(-1.0, 0.0, 0.0, 0.0);
    let q = Matrix4::from_diagonal(&Vector4::new(z.qe, 0.0, 0.0, 0.0));
    let p = doubling_dare(at, bt, q, z.r);
    let residual = q + at.transpose() * p * at
        - at.transpose() * p * bt * (bt.transpose() * p * at) / (z.r + (bt.transpose() * p * bt)[0])
        - p;
    assert!(residual.norm() < 1e-9 * p.norm(), "DARE residual {:e} of ‖P‖ {:e}", residual.norm(), p.norm());
    let lambda = 1.0 / (z.r + (bt.transpose() * p * bt)[0]);
    let k = lambda * bt.transpose() * p * at;
    let ac = at - bt * k;
    let mut x = p * et;
    let gp = (0..z.preview)
        .map(|_| {
            let g = lambda * (bt.transpose() * x)[0];
            x = ac.transpose() * x;
            g
        })
        .collect();
    Katayama { a, b, c, gi: k[0], gx: Vector3::new(k[1], k[2], k[3]), gp }
}

fn relative(a: f64, b: f64, scale: f64) -> f64 {
    (a - b).abs() / scale
}

#[test]
fn gains_equal_the_classical_katayama_solution() {
    let z = ZmpWalking::kajita();
    let reference = katayama(&z);
    let gains = z.gains().unwrap();
    let gi = gains.integral[(0, 0)];
    assert!(relative(gi, reference.gi, reference.gi.abs()) < 1e-8, "Gi {gi} vs {}", reference.gi);
    for i in 0..3 {
        let (got, want) = (gains.state[(0, i)], reference.gx[i]);
        assert!(relative(got, want, want.abs()) < 1e-8, "Gx[{i}] {got} vs {want}");
    }
    assert_eq!(gains.preview.len(), 320);
    let largest = reference.gp.iter().fold(0.0_f64, |m, g| m.max(g.abs()));
    for (j, (got, want)) in gains.preview.iter().zip(&reference.gp).enumerate() {
        let got = got[(0, 0)];
        assert!(relative(got, *want, largest) < 1e-8, "Gp({}) {got} vs {want}", j + 1);
    }
    // The classic curve: the gains on the near future dominate and decay towards zero.
    let tail = reference.gp.last().unwrap().abs();
    assert!(tail < 1e-2 * largest, "Gp(N) = {tail:e} is not small against max |Gp| = {largest:e}");
}

/// The ZMP of the incremental law with the independent gains for the ZMP reference `r`
/// (N samples longer than the run), from rest.
fn incremental_law(k: &Katayama, r: &[f64]) -> Vec<f64> {
    let n = k.gp.len();
    let samples = r.len() - n;
    // Δu sums to u from u(−1), the law at k = −1 at rest with nothing summed: the preview
    // window then already held r(0) … r(N − 1).
    let mut u: f64 = -(1..=n).map(|j| k.gp[j - 1] * r[j - 1]).sum::<f64>();
    let (mut x, mut x_prev) = (Vector3::zeros(), Vector3::zeros());
    let mut zmp = Vec::with_capacity(samples);
    for i in 0..samples {
        let p = k.c.dot(&x);
        let e = p - r[i];
        let preview: f64 = (1..=n).map(|j| k.gp[j - 1] * (r[i + j] - r[i + j - 1])).sum();
        u += -k.gi * e - k.gx.dot(&(x - x_prev)) - preview;
        zmp.push(p);
        x_prev = x;
        x = k.a * x + k.b * Matrix1::new(u);
    }
    zmp
}

/// The walk of the incremental law, axis by axis: the ZMP at each sample.
fn incremental_walk(k: &Katayama, plan: &FootstepPlan, ts: f64, axis: usize) -> Vec<f64> {
    let samples = (plan.duration_s() / ts).round() as usize + 1;
    let r: Vec<f64> = (0..samples + k.gp.len()).map(|i| plan.zmp(i as f64 * ts)[axis]).collect();
    incremental_law(k, &r)
}

#[test]
fn the_walk_equals_the_incremental_law_and_settles_on_the_last_foot() {
    let z = ZmpWalking::kajita();
    let run = z.run().unwrap();
    let reference = katayama(&z);
    for axis in 0..2 {
        let expected = incremental_walk(&reference, &z.plan, z.ts, axis);
        assert_eq!(expected.len(), run.trace.zmp.len());
        let worst = expected.iter().zip(&run.trace.zmp).map(|(e, p)| (e - p[axis]).abs()).fold(0.0, f64::max);
        assert!(worst < 1e-7, "axis {axis}: the summed-form walk departs from the incremental law by {worst:e} m");
    }
    let (last_com, last_ref) = (run.trace.com.last().unwrap(), run.trace.zmp_reference.last().unwrap());
    for axis in 0..2 {
        assert!((last_com[axis] - last_ref[axis]).abs() < 1e-3, "CoM {last_com:?} vs the last ZMP {last_ref:?}");
    }
    let rms = run.trace.rms_zmp_error();
    assert!(rms.is_finite() && rms < run.trace.max_zmp_error(), "rms {rms}");
}

#[test]
fn scenario_prints_the_gains_and_the_errors() {
    let v = preview_core::scenario::run("zmp-walking").unwrap();
    let gains = ZmpWalking::kajita().gains().unwrap();
    assert_eq!(v["preview_gains"].as_array().unwrap().len(), 320);
    assert_eq!(v["integral_gain"].as_f64().unwrap(), gains.integral[(0, 0)]);
    assert_eq!(v["state_gain"].as_array().unwrap().len(), 3);
    for key in ["max_zmp_error_m", "rms_zmp_error_m"] {
        let e = v[key].as_f64().unwrap();
        assert!(e.is_finite() && e > 0.0 && e < 0.3, "{key} = {e}");
    }
    // The README prints these figures: they are the scenario's, rounded as printed.
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../README.md")).unwrap();
    let readme = readme.split_whitespace().collect::<Vec<_>>().join(" ");
    let gp = v["preview_gains"].as_array().unwrap();
    let number = |key: &str| v[key].as_f64().unwrap();
    let printed = [
        format!("Gi = {:.3}", number("integral_gain")),
        format!("Gp(1) = {:.3}", gp[0].as_f64().unwrap()).replace('-', "−"),
        format!("Gp(320) = {:.3}", gp[319].as_f64().unwrap()).replace('-', "−"),
        format!("error of {:.4} m rms", number("rms_zmp_error_m")),
        format!("at most {:.4} m", number("max_zmp_error_m")),
    ];
    for text in printed {
        assert!(readme.contains(&text), "README.md does not print \"{text}\"");
    }
}

/// The cart-table model in the design JSON: the chain of integrators c⃛ = u, held by ZOH.
fn design_json(preview: usize) -> String {
    format!(
        r#"{{ "Ts": 0.005, "preview": {preview}, "norm": "h2", "information": "full",
             "setup": {{ "kind": "servo", "domain": "continuous", "discretise": "zoh",
                         "G": {{ "A": [[0, 1, 0], [0, 0, 1], [0, 0, 0]], "B": [[0], [0], [1]],
                                 "C": [[1, 0, -0.0830612244897959]], "D": [[0]] }},
                         "We": 1, "Wu": 0.001 }} }}"#
    )
}

/// The page's design (the `servo` setup in JSON) shows the classical gains on its
/// preview-gain chart: the gains on Δr(k − N + j) are Gi at j = 0 and −Gp(j) for
/// j = 1 … N.
#[test]
fn the_servo_design_shows_the_classical_preview_gains() {
    let reference = katayama(&ZmpWalking::kajita());
    let design = preview_core::design::Design::from_json(&design_json(320)).unwrap();
    let view = preview_core::view::compute(&design, &[320], &|| 0.0).unwrap();
    let lines = &view.preview_gains.lines;
    assert_eq!(lines.len(), 1, "one control, one previewed channel");
    let taps = lines[0].gains.as_slice();
    assert_eq!(taps.len(), 321, "j = 0 … N");
    let largest = reference.gp.iter().fold(0.0_f64, |m, g| m.max(g.abs()));
    assert!(relative(taps[0], reference.gi, reference.gi) < 1e-8, "tap 0 {} vs Gi {}", taps[0], reference.gi);
    // Tap j pairs with Gp(j), the gp[j − 1] of the reference, up to the newest, Gp(N).
    assert_eq!(taps.len() - 1, reference.gp.len());
    for (i, (tap, gp)) in taps.iter().skip(1).zip(&reference.gp).enumerate() {
        assert!(relative(*tap, -gp, largest) < 1e-8, "tap {}: {tap} vs −Gp = {}", i + 1, -gp);
    }
}

/// The page's preset plays the scenario's walk: its sideways ZMP, CoM and jerk are the
/// scenario's (the design JSON, the page's synthesis and its playback against
/// [`ZmpWalking::run`]).
#[test]
fn the_page_preset_walks_the_scenario() {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../www/presets/zmp_walking.json")).unwrap();
    let preset = preview_core::presets::Preset::from_json(&text).unwrap();
    let design = preview_core::design::Design::from_value(&preset.design).unwrap();
    let mut run = preview_core::view::simulation::Playback::new(&design, &preset.simulation.unwrap()).unwrap();
    let trace = run.advance(run.total()).unwrap();
    let expected = ZmpWalking::kajita().run().unwrap().trace;
    assert_eq!(trace.t.as_slice().len(), expected.t.len());
    let worst =
        |got: &[f64], want: &[[f64; 2]]| got.iter().zip(want).map(|(g, w)| (g - w[1]).abs()).fold(0.0, f64::max);
    assert!(worst(trace.z.as_slice(), &expected.zmp) < 1e-9, "ZMP");
    assert!(worst(trace.extra.as_slice(), &expected.com) < 1e-9, "CoM");
    assert!(worst(trace.r.as_slice(), &expected.zmp_reference) == 0.0, "reference");
    assert_eq!(run.labels().extra, "centre of mass (m)");
}

fn preset_design() -> preview_core::design::Design {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../www/presets/zmp_walking.json")).unwrap();
    let preset = preview_core::presets::Preset::from_json(&text).unwrap();
    preview_core::design::Design::from_value(&preset.design).unwrap()
}

/// The step chart of the preset shows the ZMP's response to a unit step of the ZMP
/// reference (not the error for a unit increment): at N = 320 it is the independent
/// incremental law's, sample by sample, and its figures are a servo's for every N (no
/// steady-state error, finite overshoot, a rise time that preview changes).
#[test]
fn the_preset_step_chart_is_the_zmp_following_a_reference_step() {
    let design = preset_design();
    assert_eq!(OutputSignal::of(&design), OutputSignal::TrackedFromIncrements);
    let synthesis = preview_core::design::Synthesis::of(&design, preview_core::design::Levels::AsAsked).unwrap();
    let run = &preview_core::view::step::step_runs(&design, &[&synthesis], OutputSignal::of(&design)).unwrap()[0];
    let lead = run.t.iter().position(|&t| t >= 0.0).unwrap();
    let reference = katayama(&ZmpWalking::kajita());
    let r: Vec<f64> = (0..run.t.len() + 320).map(|i| if i >= lead { 1.0 } else { 0.0 }).collect();
    let expected = incremental_law(&reference, &r);
    let worst = expected.iter().zip(&run.output).map(|(e, p)| (e - p).abs()).fold(0.0, f64::max);
    assert!(worst < 1e-7, "the step chart's ZMP departs from the incremental law's by {worst:e} m");
    assert!(run.reference.iter().zip(&r).all(|(a, b)| a == b), "the plotted reference is the unit step");

    let steps = [0, 40, 320];
    let view = preview_core::view::compute(&design, &steps, &|| 0.0).unwrap();
    assert_eq!(view.output_label, "zg");
    assert!(view.notes.iter().any(|n| n.starts_with("servo setup")), "{:?}", view.notes);
    let rise: Vec<f64> = view.steps.iter().map(|s| s.figures.rise_time.expect("the ZMP rises")).collect();
    for s in &view.steps {
        let f = &s.figures;
        assert!(f.steady_state_error.abs() < 1e-6, "N = {}: steady-state error {}", s.preview, f.steady_state_error);
        let overshoot = f.overshoot_percent.expect("overshoot of the ZMP");
        assert!(overshoot.is_finite() && overshoot < 50.0, "N = {}: overshoot {overshoot} %", s.preview);
        assert!(f.settling_time.is_some_and(f64::is_finite), "N = {}: {f:?}", s.preview);
    }
    assert!(view.steps[2].figures.anticipation_samples > view.steps[1].figures.anticipation_samples);
    assert!(rise.windows(2).all(|w| w[0] != w[1]), "the rise time does not change with N: {rise:?}");
}
