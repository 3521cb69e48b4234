use super::*;
use serde_json::json;

/// The ch. 8-style tracking design shape: 2 states, r, w, u → z (2), y (1).
fn valid() -> Value {
    json!({
        "Ts": 0.01,
        "plant": {
            "A": [[0.9, 0.1], [0.0, 0.8]],
            "B": [[0.0, 0.1, 1.0], [0.0, 0.0, 0.5]],
            "C": [[-1.0, 0.0], [0.0, 0.0], [1.0, 0.0]],
            "D": [[1.0, 0.0, 0.0], [0.0, 0.0, 0.1], [0.0, 0.1, 0.0]],
            "inputs": {"r": 1, "w": 1, "u": 1},
            "outputs": {"z": 2, "y": 1}
        },
        "weights": {
            "Wz": [[10.0, 0.0], [0.0, 1.0]],
            "Wr": {"A": [[0.5]], "B": [[1.0]], "C": [[0.25]], "D": [[1.0]]},
            "Ww": 2.0
        },
        "preview": 5,
        "norm": "hinf",
        "information": "output",
        "gamma": 3.5,
        "method": "brute-force"
    })
}

fn error_of(v: &Value) -> String {
    let d = Design::from_value(v);
    match d {
        Err(e) => e.to_string(),
        Ok(d) => d.to_problem().err().map(|e| e.to_string()).unwrap_or_else(|| panic!("design was accepted: {v}")),
    }
}

fn with(path: &[&str], value: Value) -> Value {
    let mut v = valid();
    let mut at = &mut v;
    for key in &path[..path.len() - 1] {
        at = at.get_mut(*key).unwrap();
    }
    at.as_object_mut().unwrap().insert(path[path.len() - 1].to_string(), value);
    v
}

fn without(path: &[&str]) -> Value {
    let mut v = valid();
    let mut at = &mut v;
    for key in &path[..path.len() - 1] {
        at = at.get_mut(*key).unwrap();
    }
    at.as_object_mut().unwrap().remove(path[path.len() - 1]);
    v
}

#[test]
fn valid_design_becomes_a_problem() {
    let d = Design::from_value(&valid()).unwrap();
    assert_eq!(
        (d.preview, d.norm, d.information, d.gamma, d.method),
        (5, Norm::Hinf, Information::Output, Some(3.5), Method::BruteForce)
    );
    let p = d.to_problem().unwrap();
    assert_eq!(p.channels, Channels { r: 1, w: 1, u: 1, z: 2, y: 1 });
    // Ww = 2 scales the w column; Wz = diag(10, 1) scales the first z row.
    assert_eq!(p.g.d[(0, 1)], 0.0);
    assert_eq!(p.g.d[(1, 2)], 0.1);
    assert_eq!(p.g.d[(2, 1)], 0.2);
    assert_eq!(p.g.c[(0, 0)], -10.0);
    assert_eq!(p.wr.order(), 1);
    assert_eq!(p.augmented_order(), 2 + 5 + 1);
}

#[test]
fn defaults_and_round_trip() {
    let d = Design::from_value(&without(&["method"])).unwrap();
    assert_eq!(d.method, Method::Efficient);
    let d = Design::from_value(&without(&["weights"])).unwrap();
    assert_eq!(d.weights, DesignWeights::default());
    let original = Design::from_value(&valid()).unwrap();
    let text = serde_json::to_string(&original).unwrap();
    assert_eq!(Design::from_json(&text).unwrap(), original);
    let via_serde: Design = serde_json::from_str(&text).unwrap();
    assert_eq!(via_serde, original);
}

#[test]
fn static_plant_with_empty_matrices() {
    let mut v = with(&["weights"], json!({}));
    v["plant"] = json!({"A": [], "B": [], "C": [], "D": [[1.0, -1.0], [0.0, 0.1]],
        "inputs": {"r": 1, "w": 0, "u": 1}, "outputs": {"z": 2, "y": 0}});
    let p = Design::from_value(&v).unwrap().to_problem().unwrap();
    assert_eq!((p.g.order(), p.g.inputs(), p.g.outputs()), (0, 2, 2));
}

#[test]
fn malformed_json_gives_line_and_column() {
    let err = Design::from_json("{\n  \"Ts\": 0.1,\n  \"plant\": [1, 2,]\n}").unwrap_err().to_string();
    assert!(err.contains("not valid JSON") && err.contains("line 3"), "{err}");
}

#[test]
fn each_bad_field_is_named() {
    let cases: Vec<(Value, &str)> = vec![
        (with(&["plant", "B"], json!([[0.0, 0.1], [0.0, 0.0]])), "plant.B"),
        (with(&["plant", "C"], json!([[1.0, 0.0]])), "plant.C"),
        (with(&["plant", "A"], json!([[0.9, 0.1], [0.0]])), "plant.A[1]"),
        (with(&["plant", "A"], json!([[0.9, "NaN"], [0.0, 0.8]])), "plant.A[0][1]"),
        (with(&["plant", "D"], json!([[1.0, null, 0.0], [0.0, 0.0, 0.1], [0.0, 0.1, 0.0]])), "plant.D[0][1]"),
        (with(&["plant", "inputs", "w"], json!(2)), "plant.inputs"),
        (with(&["plant", "outputs", "y"], json!(-1)), "plant.outputs.y"),
        (with(&["preview"], json!(-3)), "preview"),
        (with(&["preview"], json!("30")), "preview"),
        (with(&["Ts"], json!(0.0)), "Ts"),
        (with(&["norm"], json!("H-infinity")), "norm"),
        (with(&["method"], json!("fast")), "method"),
        (with(&["information"], json!("partial")), "information"),
        (with(&["gamma"], json!(-1.0)), "gamma"),
        (with(&["norm"], json!("h2")), "gamma"),
        (with(&["weights", "Wr"], json!({"A": [[1.5]], "B": [[1.0]], "C": [[1.0]], "D": [[1.0]]})), "Wr"),
        (with(&["weights", "Wr"], json!({"A": [[0.5]], "B": [[1.0]], "C": [[1.0]], "D": [[0.0]]})), "Wr"),
        (with(&["weights", "Wz"], json!([[1.0]])), "weights.Wz"),
        (
            with(&["weights", "Ww"], json!({"A": [[0.5]], "B": [[1.0, 0.0]], "C": [[1.0]], "D": [[1.0]]})),
            "weights.Ww.B",
        ),
        (with(&["weights", "Wy"], json!(1.0)), "weights.Wy"),
        (with(&["preveiw"], json!(3)), "preveiw"),
        (without(&["plant", "D"]), "plant.D"),
        (without(&["preview"]), "preview"),
        (without(&["plant", "inputs", "u"]), "plant.inputs.u"),
        (with(&["plant", "inputs", "u"], json!(0)), "plant.inputs.u"),
    ];
    for (design, field) in cases {
        let err = error_of(&design);
        assert!(err.contains(field), "expected the message to name {field}: {err}");
        assert!(!err.contains('\n'), "one line: {err}");
    }
}

#[test]
fn unknown_key_suggests_the_right_one() {
    let err = error_of(&with(&["preveiw"], json!(3)));
    assert!(err.contains("did you mean \"preview\""), "{err}");
    let err = error_of(&with(&["method"], json!("bruteforce")));
    assert!(err.contains("did you mean \"brute-force\""), "{err}");
}
