//! The page's API compiled to WebAssembly and run in Node.js (`wasm-pack test --node
//! wasm`): `compute` on every preset gives plain objects with typed-array series, and
//! `computeJson` read back by `parseView` gives the same view exactly; every error is a
//! JavaScript `Error` with the `field` it is about, the `Simulator` reproduces the native
//! run sample for sample, the exports read back, and `bicycleEigenvalues` gives the
//! bicycle's self-stable range.
#![cfg(target_arch = "wasm32")]

use preview_core::bicycle::stability::EigenvalueSweep;
use preview_core::design::Design;
use preview_core::rig::{
    ForceControl, ForceLoop, RigDesign, RigLoop, RigModel, RigSimulation, RotaryLoop, force_control, preprocessor,
};
use preview_core::view::View;
use preview_core::view::simulation::Run;
use preview_core::view::simulation::Simulation;
use preview_wasm::bicycle_eigenvalues::bicycle_eigenvalues;
use preview_wasm::{Simulator, compute, compute_json, controller_json, design_json, parse_view};
use serde_json::{Value, json};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::wasm_bindgen_test;

const PRESETS: [(&str, &str); 8] = [
    ("siso_h2", include_str!("../../www/presets/siso_h2.json")),
    ("siso_hinf", include_str!("../../www/presets/siso_hinf.json")),
    ("ch8_we1000", include_str!("../../www/presets/ch8_we1000.json")),
    ("ch8_wr_lowpass", include_str!("../../www/presets/ch8_wr_lowpass.json")),
    ("ch8_we_integral", include_str!("../../www/presets/ch8_we_integral.json")),
    ("toolbox_demo", include_str!("../../www/presets/toolbox_demo.json")),
    ("rig-force", include_str!("../../www/presets/rig-force.json")),
    ("rig-preprocessor", include_str!("../../www/presets/rig-preprocessor.json")),
];

fn preset(name: &str) -> Value {
    let text = PRESETS.iter().find(|(n, _)| *n == name).expect("a preset").1;
    serde_json::from_str(text).expect("valid JSON")
}

/// A JSON value as the page passes it: a plain JavaScript object.
fn js(v: &Value) -> JsValue {
    js_sys::JSON::parse(&v.to_string()).expect("JSON")
}

fn get(obj: &JsValue, key: &str) -> JsValue {
    js_sys::Reflect::get(obj, &key.into()).expect("property")
}

fn float64(obj: &JsValue, key: &str) -> Vec<f64> {
    get(obj, key).dyn_into::<js_sys::Float64Array>().unwrap_or_else(|_| panic!("{key} is not a Float64Array")).to_vec()
}

/// The design of a preset with its step list, as the page passes it to `compute`.
fn design_with_steps(p: &Value) -> Value {
    let mut d = p["design"].clone();
    d["steps"] = p["steps"].clone();
    d
}

#[wasm_bindgen_test]
fn compute_gives_plain_objects_with_typed_series_for_every_preset() {
    for (name, _) in PRESETS {
        let p = preset(name);
        let view = compute(js(&design_with_steps(&p))).unwrap_or_else(|e| panic!("{name}: {e:?}"));
        assert!(!view.is_instance_of::<js_sys::Map>(), "{name}: plain object");
        for key in ["closedLoopNorm", "synthesisMs", "controllerOrder", "preview"] {
            assert!(get(&view, key).as_f64().is_some_and(f64::is_finite), "{name}: {key}");
        }
        assert_eq!(get(&view, "norm").as_string().unwrap(), p["design"]["norm"].as_str().unwrap());
        let hinf = p["design"]["norm"] == "hinf";
        for key in ["gamma", "gammaOpt", "gammaLow"] {
            assert_eq!(get(&view, key).as_f64().is_some(), hinf, "{name}: {key}");
        }
        let steps = js_sys::Array::from(&get(&view, "steps"));
        assert_eq!(steps.length() as usize, p["steps"].as_array().unwrap().len(), "{name}");
        let first = steps.get(0);
        let t = float64(&first, "t");
        assert!(
            t.len() > 10 && float64(&first, "output").len() == t.len() && float64(&first, "control").len() == t.len()
        );
        let bode = get(&view, "bode");
        assert_eq!(float64(&bode, "omega").len(), float64(&bode, "error").len());
        let curve = get(&view, "gammaImpCurve");
        assert_eq!(float64(&curve, "preview").len(), float64(&curve, "percent").len());
        let poles = js_sys::Array::from(&get(&view, "poles"));
        assert!(get(&poles.get(0), "re").as_f64().is_some(), "{name}: poles are {{re, im}}");
    }
}

/// The view of `compute` read back from JavaScript (its time stamp set to `ms`).
fn view_of(object: JsValue, ms: f64) -> View {
    let mut v: View = serde_wasm_bindgen::from_value(object).expect("a view");
    v.synthesis_ms = ms;
    v
}

#[wasm_bindgen_test]
fn the_view_as_json_is_the_computed_view_exactly() {
    for (name, _) in PRESETS {
        let design = js(&design_with_steps(&preset(name)));
        let json = compute_json(design.clone()).unwrap_or_else(|e| panic!("{name}: {e:?}"));
        let object = parse_view(&json).unwrap_or_else(|e| panic!("{name}: {e:?}"));
        let from_text = view_of(object, 0.0);
        assert_eq!(from_text, view_of(compute(design).expect("computes"), 0.0), "{name}");
        assert!(from_text.steps.iter().all(|s| s.t.as_slice().len() > 10), "{name}: the series came along");
    }
    let e = parse_view(br#"{"norm": "h2"}"#).expect_err("not a view");
    let message: String = e.dyn_into::<js_sys::Error>().expect("an Error").message().into();
    assert!(message.starts_with("cannot read the view from the worker: missing field"), "{message}");
}

/// The message and `field` of the `Error` a binding threw.
fn thrown(e: JsValue) -> (String, String) {
    let field = get(&e, "field").as_string().expect("a field property");
    let error = e.dyn_into::<js_sys::Error>().expect("a JavaScript Error");
    (error.message().into(), field)
}

#[wasm_bindgen_test]
fn errors_are_javascript_errors_with_their_field() {
    let base = preset("ch8_we1000")["design"].clone();
    let with = |edit: &dyn Fn(&mut Value)| {
        let mut d = base.clone();
        edit(&mut d);
        thrown(compute(js(&d)).expect_err("a bad design"))
    };
    let (m, f) = with(&|d| d["setup"]["G"]["tf"] = json!("101/(s*(s^2 +* 101))"));
    assert_eq!(f, "setup.G.tf");
    assert!(m.starts_with("setup.G.tf: at character"), "{m}");
    let (_, f) = with(&|d| d["preview"] = json!(-3));
    assert_eq!(f, "preview");
    let (_, f) = with(&|d| d["setup"]["Wr"] = json!("1/(z - 1.5)"));
    assert_eq!(f, "setup.Wr");
    let (_, f) = with(&|d| d["steps"] = json!([0, 2.5]));
    assert_eq!(f, "steps[1]");
    let (m, f) = with(&|d| {
        d["norm"] = json!("hinf");
        d["gamma"] = json!(1.0);
        d["preview"] = json!(5);
    });
    assert_eq!(f, "gamma");
    assert!(m.contains("not achievable") && m.contains("choose γ above"), "{m}");
    let (_, f) = thrown(compute(JsValue::from_str("not a design")).expect_err("not an object"));
    assert_eq!(f, "design");
    let (m, f) = thrown(
        Simulator::new(js(&base), js(&json!({"kind": "reference", "reference": {"kind": "saw"}}))).err().expect("bad"),
    );
    assert_eq!(f, "simulation");
    assert!(m.contains("saw"), "{m}");
}

#[wasm_bindgen_test]
fn simulator_reproduces_the_native_run() {
    let p = preset("toolbox_demo");
    let mut sim = Simulator::new(js(&p["design"]), js(&p["simulation"])).expect("simulator");
    let design = Design::from_value(&p["design"]).unwrap();
    let Simulation::Reference(spec) = Simulation::from_value(&p["simulation"]).unwrap() else {
        panic!("toolbox_demo simulates a reference")
    };
    let mut native = Run::new(&design, &spec).unwrap();
    for chunk in [1, 99, 400] {
        let got = sim.advance(chunk).unwrap();
        let want = native.advance(chunk);
        for (key, series) in [("t", &want.t), ("r", &want.r), ("z", &want.z), ("u", &want.u)] {
            assert_eq!(float64(&got, key), series.0, "{key}");
        }
    }
    assert_eq!(sim.done(), 500);
    sim.reset();
    native.reset();
    assert_eq!(float64(&sim.advance(50).unwrap(), "u"), native.advance(50).u.0);
    // The run ends: nothing after the last sample.
    let rest = sim.total() - sim.done();
    assert_eq!(float64(&sim.advance(rest + 10).unwrap(), "t").len(), rest);
    assert!(float64(&sim.advance(10).unwrap(), "t").is_empty());
}

#[wasm_bindgen_test]
fn exports_read_back() {
    let p = preset("siso_h2");
    let text = design_json(js(&p["design"])).expect("design JSON");
    let normalised: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(Design::from_value(&normalised).unwrap(), Design::from_value(&p["design"]).unwrap());
    assert_eq!(normalised["method"], "efficient", "defaults written out");
    let result: Value = serde_json::from_str(&controller_json(js(&p["design"])).expect("controller JSON")).unwrap();
    let expected = (1.05f64 * 1.05 - 1.0).sqrt() / 1.05f64.powi(21);
    assert!((result["closed_loop_norm"].as_f64().unwrap() / expected - 1.0).abs() < 1e-4, "{result}");
    assert_eq!(result["controller"]["kind"], "output-feedback");
}

/// The rig Simulator, at an N the page chose (15, not the preset's 25), plays exactly
/// the core's rig loop with the same controller: its first steps sample for sample.
#[wasm_bindgen_test]
fn rig_simulator_steps_are_the_core_rig_loop() {
    for (name, rig) in [("rig-force", RigLoop::Force), ("rig-preprocessor", RigLoop::Preprocessor)] {
        let mut p = preset(name);
        p["design"]["preview"] = json!(15);
        let mut sim = Simulator::new(js(&p["design"]), js(&p["simulation"])).expect("rig simulator");
        assert_eq!(sim.total(), 90_000, "{name}");
        let design = Design::from_value(&p["design"]).unwrap();
        let k = RigDesign { design }.synthesise().unwrap().controller;
        assert_eq!(k.preview, 15);
        let data = RigSimulation::standard(rig).data(k.preview).unwrap();
        let model = RigModel::thesis();
        let mut want = (Vec::new(), Vec::new(), Vec::new());
        let mut push = |r: f64, z: f64, u: f64| {
            want.0.push(r);
            want.1.push(z);
            want.2.push(u);
        };
        match rig {
            RigLoop::Force => {
                let gc = force_control::force_closed_loop().unwrap();
                let mut rig = ForceLoop::new(&gc, &model, ForceControl::Preview(&k), None).unwrap();
                for i in 0..3000 {
                    let s = rig.step(&data, i).unwrap();
                    push(s.demand[0], s.force[0], s.current[0]);
                }
            }
            RigLoop::Preprocessor => {
                let gc = preprocessor::rotary_closed_loop().unwrap();
                let mut rig = RotaryLoop::new(&gc, &model, Some(&k)).unwrap();
                for i in 0..3000 {
                    let s = rig.step(&data, i).unwrap();
                    push(s.demand.to_degrees(), s.angle.to_degrees(), s.current);
                }
            }
        }
        let (mut r, mut z, mut u) = (Vec::new(), Vec::new(), Vec::new());
        for chunk in [1, 999, 2000] {
            let got = sim.advance(chunk).unwrap();
            r.extend(float64(&got, "r"));
            z.extend(float64(&got, "z"));
            u.extend(float64(&got, "u"));
        }
        assert_eq!((r, z, u), want, "{name}");
        // Something happens in the first 3 s: the demand moves and the loop follows.
        assert!(want.0.iter().any(|x| x.abs() > 1e-3) && want.2.iter().any(|x| x.abs() > 1e-6), "{name}");
        let labels = sim.labels().unwrap();
        assert_eq!(get(&labels, "reference").as_string().unwrap(), "demand");
    }
}

#[wasm_bindgen_test]
fn bicycle_eigenvalues_bound_the_self_stable_range() {
    let sweep = |set: &str| -> EigenvalueSweep {
        serde_wasm_bindgen::from_value(bicycle_eigenvalues(set).expect("a parameter set")).expect("a sweep")
    };
    // Meijaard et al. (2007): v_w ≈ 4.292 m/s, v_c ≈ 6.024 m/s.
    let benchmark = sweep("benchmark");
    assert!((benchmark.weave_speed - 4.292).abs() < 1e-3, "{}", benchmark.weave_speed);
    assert!((benchmark.capsize_speed - 6.024).abs() < 1e-3, "{}", benchmark.capsize_speed);
    let thesis = sweep("thesis");
    assert_eq!((thesis.parameters.as_str(), thesis.speeds.len(), thesis.speeds[200]), ("thesis", 201, 10.0));
    for (i, &v) in thesis.speeds.iter().enumerate() {
        assert_eq!(thesis.weave_real[0][i] < 0.0, v > thesis.weave_speed, "weave at {v} m/s");
        assert_eq!(thesis.capsize[i] > 0.0, v > thesis.capsize_speed, "capsize at {v} m/s");
    }
    let (m, f) = thrown(bicycle_eigenvalues("penny-farthing").expect_err("no such set"));
    assert_eq!(f, "parameters");
    assert!(m.contains("benchmark") && m.contains("thesis"), "{m}");
}
