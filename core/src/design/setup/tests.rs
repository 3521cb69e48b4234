//! The `"setup"` form against independent statements of the same problems: the Table 8.1
//! values of docs/formulation.md (brute force, computed elsewhere) and the `"plant"` form written
//! out by hand from Fig. 8.2.

use crate::design::{Design, synthesise};
use crate::linalg::to_rows;
use serde_json::{Value, json};

fn clock() -> impl Fn() -> f64 {
    || 0.0
}

fn design(v: Value) -> Design {
    Design::from_value(&v).unwrap_or_else(|e| panic!("{e}"))
}

fn h2_norm(d: &Design) -> (f64, f64) {
    let r = synthesise(d, &clock()).unwrap_or_else(|e| panic!("{e}"));
    (r.closed_loop_norm, r.h2.unwrap().gamma_imp_percent.unwrap())
}

/// The chapter 8 example as a setup: G of (8.1) in s, Tustin at 1 ms, Wr = Wu = 1.
fn chapter8_setup(we: &str, n: usize) -> Value {
    json!({
        "Ts": 0.001,
        "setup": {"kind": "tracking", "G": {"tf": "101/(s*(s^2+2*s+101))"}, "domain": "continuous",
                  "discretise": "tustin", "We": we, "Wu": "1", "Wr": "1", "measured": false},
        "preview": n, "norm": "h2", "information": "full"
    })
}

/// Table 8.1 (the independent brute-force values of docs/formulation.md): H2 norm to 1e-5 relative (the
/// references have three decimals), γ%,imp to the printed two decimals.
#[test]
fn chapter8_setup_reproduces_table_8_1() {
    let cases = [
        ("1000", 30, 998.748, 39.85),
        ("1000", 50, 995.368, 76.59),
        ("1000", 200, 992.094, 99.98),
        ("100/(1-Z)", 30, 420.202, 83.77),
        ("100/(1-Z)", 50, 282.026, 97.19),
        ("100/(1-Z)", 200, 239.588, 100.0),
    ];
    for (we, n, norm, imp) in cases {
        let (found, found_imp) = h2_norm(&design(chapter8_setup(we, n)));
        assert!((found / norm - 1.0).abs() < 1e-5, "We = {we}, N = {n}: {found} vs {norm}");
        assert!((found_imp - imp).abs() < 0.006, "We = {we}, N = {n}: γ%,imp {found_imp} vs {imp}");
    }
}

/// Fig. 8.2 written out by hand in the `"plant"` form: Ĝ from a different (observer
/// canonical) realisation of 101/(s(s² + 2s + 101)), Tustin at 1 ms, inputs [r, u],
/// z = [r_d − Ĝu; u], Wz = diag(We, 1).
fn chapter8_plant(wz: Value, n: usize) -> Value {
    let g = crate::fixtures::chapter8_plant();
    let (a, b, c, d) = (to_rows(g.a.as_ref()), to_rows(g.b.as_ref()), to_rows(g.c.as_ref()), g.d[(0, 0)]);
    json!({
        "Ts": 0.001,
        "plant": {"A": a, "B": [[0.0, b[0][0]], [0.0, b[1][0]], [0.0, b[2][0]]],
                  "C": [[-c[0][0], -c[0][1], -c[0][2]], [0.0, 0.0, 0.0]], "D": [[1.0, -d], [0.0, 1.0]],
                  "inputs": {"r": 1, "w": 0, "u": 1}, "outputs": {"z": 2, "y": 0}},
        "weights": {"Wz": wz},
        "preview": n, "norm": "h2", "information": "full"
    })
}

#[test]
fn chapter8_setup_equals_the_hand_written_plant_form() {
    let integrator = json!({"A": [[1.0]], "B": [[1.0, 0.0]], "C": [[-100.0], [0.0]], "D": [[0.0, 0.0], [0.0, 1.0]]});
    for (we, wz) in [("1000", json!([[1000.0, 0.0], [0.0, 1.0]])), ("100/(1-z)", integrator)] {
        for n in [0, 7, 60] {
            let (a, ia) = h2_norm(&design(chapter8_setup(we, n)));
            let (b, ib) = h2_norm(&design(chapter8_plant(wz.clone(), n)));
            assert!((a / b - 1.0).abs() < 1e-8, "We = {we}, N = {n}: setup {a} vs plant {b}");
            assert!((ia - ib).abs() < 1e-6, "We = {we}, N = {n}: γ%,imp {ia} vs {ib}");
        }
    }
}

/// Disturbance rejection: G = [1/(z − 0.5), 1/(z − 0.8)] with inputs [r; u] is the plant
/// x⁺ = diag(0.5, 0.8)x + [r; u], zg = x₁ + x₂, z = [2·zg; u], y = zg.
#[test]
fn disturbance_setup_equals_the_plant_form() {
    let setup = json!({
        "Ts": 0.1,
        "setup": {"kind": "disturbance", "G": {"tf": [["1/(z-0.5)", "1/(z-0.8)"]]}, "We": 2, "noise": 0.1},
        "preview": 5, "norm": "h2", "information": "output"
    });
    let plant = json!({
        "Ts": 0.1,
        "plant": {"A": [[0.5, 0.0], [0.0, 0.8]], "B": [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
                  "C": [[1.0, 1.0], [0.0, 0.0], [1.0, 1.0]],
                  "D": [[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.1, 0.0]],
                  "inputs": {"r": 1, "w": 1, "u": 1}, "outputs": {"z": 2, "y": 1}},
        "weights": {"Wz": [[2.0, 0.0], [0.0, 1.0]]},
        "preview": 5, "norm": "h2", "information": "output"
    });
    let (a, _) = h2_norm(&design(setup));
    let (b, _) = h2_norm(&design(plant));
    assert!((a / b - 1.0).abs() < 1e-9, "{a} vs {b}");
}

#[test]
fn normalised_design_reads_back_to_itself() {
    let d = design(chapter8_setup("100/(1-z)", 30));
    let v = d.to_value();
    assert!(v.get("plant").is_none() && v.get("setup").is_some(), "{v}");
    assert_eq!(Design::from_value(&v).unwrap(), d);
    let p = design(chapter8_plant(json!(1000), 3));
    assert_eq!(Design::from_value(&p.to_value()).unwrap(), p);
}

fn error(v: Value) -> String {
    Design::from_value(&v).unwrap_err().to_string()
}

#[test]
fn errors_name_the_setup_field() {
    let with = |key: &str, value: Value| {
        let mut v = chapter8_setup("1000", 5);
        v["setup"][key] = value;
        v
    };
    let e = error(with("G", json!({"tf": "101/(s*(s^2+*101))"})));
    assert!(e.starts_with("setup.G.tf: at character"), "{e}");
    let e = error(with("G", json!({"tf": "1/(z-0.5)"})));
    assert!(e.starts_with("setup.G.tf: is written in z") && e.contains("setup.domain"), "{e}");
    let e = error(with("Wr", json!("1/(z-1.5)")));
    assert!(e.starts_with("setup.Wr: is not outer"), "{e}");
    let e = error(with("We", json!([[1.0, 2.0]])));
    assert!(e.starts_with("setup.We"), "{e}");
    let e = error(with("discretise", json!("bilinear")));
    assert!(e.starts_with("setup.discretise") && e.contains("tustin"), "{e}");
    let e = error(with("G", json!({"zpk": {"poles": [[1, 10]], "gain": 1}})));
    assert!(e.starts_with("setup.G.zpk") && e.contains("conjugate"), "{e}");
    let e = error(with("G", json!({"tf": "1/s", "A": [[1]]})));
    assert!(e.starts_with("setup.G:") && e.contains("exactly one"), "{e}");
    let e = error(with("Wee", json!(1)));
    assert!(e.starts_with("setup.Wee") && e.contains("did you mean \"We\""), "{e}");
    let mut both = chapter8_setup("1000", 5);
    both["plant"] = json!({});
    assert!(error(both).starts_with("setup: is given together"));
}

/// The three forms of G name the same plant: 100/((s − cp)(s − c̄p)), cp = 1 + 10j, as
/// zero-pole-gain, as text and as a state space (controllable canonical form by hand),
/// each by ZOH at 2 ms.
#[test]
fn plant_forms_agree() {
    let with_g = |g: Value| {
        design(json!({
            "Ts": 0.002,
            "setup": {"kind": "tracking", "G": g, "domain": "continuous", "discretise": "zoh", "noise": 1, "disturbance": 20},
            "preview": 10, "norm": "h2", "information": "output"
        }))
    };
    let zpk = h2_norm(&with_g(json!({"zpk": {"zeros": [], "poles": [[1, 10], [1, -10]], "gain": 100}})));
    let tf = h2_norm(&with_g(json!({"tf": "100/(s^2 - 2s + 101)"})));
    let ss = h2_norm(&with_g(json!({"A": [[0, 1], [-101, 2]], "B": [[0], [1]], "C": [[100, 0]], "D": [[0]]})));
    for (name, other) in [("tf", tf), ("ss", ss)] {
        assert!((zpk.0 / other.0 - 1.0).abs() < 1e-9, "zpk {} vs {name} {}", zpk.0, other.0);
    }
}
