//! The rigid-tyre Whipple matrices and eigenvalues, computed from the 25 parameters,
//! against the published benchmark (Meijaard et al. 2007; tests/data/meijaard_2007.json).

use faer::c64;
use preview_core::bicycle::{BicycleParameters, ParameterSet, WhippleMatrices, WhippleParameters, linearisation};
use serde_json::Value;

fn published() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/data/meijaard_2007.json");
    serde_json::from_str(&std::fs::read_to_string(path).expect("reference data")).expect("valid JSON")
}

fn num(v: &Value) -> f64 {
    v.as_f64().expect("a number")
}

fn close(got: f64, want: f64, tol: f64) -> bool {
    (got - want).abs() <= tol * want.abs().max(1.0)
}

#[test]
fn bicycle_parameters_are_table_1() {
    let p = WhippleParameters::benchmark();
    let t = &published()["parameters"];
    let pairs = [
        ("w", p.wheelbase),
        ("c", p.trail),
        ("g", p.gravity),
        ("rR", p.rear_wheel.radius),
        ("mR", p.rear_wheel.mass),
        ("IRxx", p.rear_wheel.i_xx),
        ("IRyy", p.rear_wheel.i_yy),
        ("xB", p.rear_body.x),
        ("zB", p.rear_body.z),
        ("mB", p.rear_body.mass),
        ("IBxx", p.rear_body.i_xx),
        ("IByy", p.rear_body.i_yy),
        ("IBzz", p.rear_body.i_zz),
        ("IBxz", p.rear_body.i_xz),
        ("xH", p.front_frame.x),
        ("zH", p.front_frame.z),
        ("mH", p.front_frame.mass),
        ("IHxx", p.front_frame.i_xx),
        ("IHyy", p.front_frame.i_yy),
        ("IHzz", p.front_frame.i_zz),
        ("IHxz", p.front_frame.i_xz),
        ("rF", p.front_wheel.radius),
        ("mF", p.front_wheel.mass),
        ("IFxx", p.front_wheel.i_xx),
        ("IFyy", p.front_wheel.i_yy),
    ];
    for (name, value) in pairs {
        assert_eq!(value, num(&t[name]), "{name}");
    }
    assert_eq!(p.steer_axis_tilt, std::f64::consts::PI / 10.0);
}

#[test]
fn bicycle_matrices_match_the_benchmark_to_1e_10() {
    let m = WhippleMatrices::new(&WhippleParameters::benchmark()).unwrap();
    let want = &published()["matrices"];
    for (name, got) in [("M", m.m), ("C1", m.c1), ("K0", m.k0), ("K2", m.k2)] {
        for i in 0..2 {
            for j in 0..2 {
                let w = num(&want[name][i][j]);
                println!("{name}[{i}][{j}] = {:.14} (published {w:.14})", got[(i, j)]);
                assert!(close(got[(i, j)], w, 1e-10), "{name}[{i}][{j}]: {} vs {w}", got[(i, j)]);
            }
        }
    }
}

/// The published eigenvalues of one Table 2 row, sorted as `WhippleMatrices::eigenvalues`.
fn row_eigenvalues(row: &Value) -> Vec<c64> {
    let mut e: Vec<c64> = match row.get("real") {
        Some(real) => real.as_array().unwrap().iter().map(|x| c64::new(num(x), 0.0)).collect(),
        None => {
            let (re, im) = (num(&row["weave"][0]), num(&row["weave"][1]));
            vec![
                c64::new(num(&row["capsize"]), 0.0),
                c64::new(re, -im),
                c64::new(re, im),
                c64::new(num(&row["castering"]), 0.0),
            ]
        }
    };
    e.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    e
}

#[test]
fn bicycle_eigenvalues_over_0_to_10_match_table_2() {
    let m = WhippleMatrices::new(&WhippleParameters::benchmark()).unwrap();
    let data = published();
    let rows = data["eigenvalues"]["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 11);
    let mut worst: f64 = 0.0;
    for row in rows {
        let v = num(&row["v"]);
        let got = m.eigenvalues(v).unwrap();
        for (g, w) in got.iter().zip(row_eigenvalues(row)) {
            let err = (g - w).norm() / w.norm().max(1.0);
            worst = worst.max(err);
            assert!(err <= 1e-10, "v = {v}: {g:?} vs {w:?}");
        }
    }
    println!("worst relative eigenvalue error over Table 2: {worst:.2e}");
}

#[test]
fn bicycle_weave_and_capsize_speeds_match_table_2() {
    let m = WhippleMatrices::new(&WhippleParameters::benchmark()).unwrap();
    let speeds = &published()["speeds"];
    let (weave, capsize) = m.stable_speed_range(10.0).unwrap();
    println!("weave {weave:.14} m/s, capsize {capsize:.14} m/s");
    assert!(close(weave, num(&speeds["weave"]), 1e-10), "weave {weave}");
    assert!(close(capsize, num(&speeds["capsize"]), 1e-10), "capsize {capsize}");
    // At the weave speed the weave pair sits on the imaginary axis at the published frequency.
    let at_weave = m.eigenvalues(num(&speeds["weave"])).unwrap();
    assert!(
        at_weave.iter().any(|e| e.re.abs() < 1e-9 && close(e.im, num(&speeds["weave_frequency"]), 1e-10)),
        "{at_weave:?}"
    );
    // Self-stable between the two, unstable on either side.
    assert!(m.spectral_abscissa(5.0).unwrap() < 0.0);
    assert!(m.spectral_abscissa(4.0).unwrap() > 0.0 && m.spectral_abscissa(7.0).unwrap() > 0.0);
}

#[test]
fn bicycle_thesis_table_c1_differs_only_in_the_wheel_inertias() {
    // IRxx 0.06 and IFxx 0.14 enter M only through I_Txx (= M11) and I_Tzz: M11 drops by
    // 0.0003 + 0.0005 from the benchmark's 80.81722.
    let thesis = WhippleMatrices::new(&BicycleParameters::thesis().whipple).unwrap();
    assert!((thesis.m[(0, 0)] - (80.81722 - 0.0008)).abs() < 1e-12, "{}", thesis.m[(0, 0)]);
    let benchmark = WhippleMatrices::new(&WhippleParameters::benchmark()).unwrap();
    assert_eq!(thesis.k0, benchmark.k0);
    // Table C.1 prints the front frame's tensor as (0.0546, −0.0162, 0.0114): the
    // benchmark's (0.05892, −0.00756, 0.00708) in axes turned by about 10.3° — same
    // trace and determinant (parameters.rs notes).
    let h = WhippleParameters::benchmark().front_frame;
    let printed = (0.0546, -0.0162, 0.0114);
    assert!((h.i_xx + h.i_zz - (printed.0 + printed.2)).abs() < 1e-15);
    assert!((h.i_xx * h.i_zz - h.i_xz * h.i_xz - (printed.0 * printed.2 - printed.1 * printed.1)).abs() < 1e-15);
    let axis = |xx: f64, xz: f64, zz: f64| 0.5 * (2.0 * xz).atan2(xx - zz);
    let turned = (axis(h.i_xx, h.i_xz, h.i_zz) - axis(printed.0, printed.1, printed.2)).to_degrees();
    assert!((turned - 10.3).abs() < 0.05, "{turned}");
}

#[test]
fn bicycle_bad_parameters_and_speeds_are_errors_naming_the_fix() {
    let mut p = WhippleParameters::benchmark();
    p.rear_body.mass = -85.0;
    let e = WhippleMatrices::new(&p).unwrap_err().to_string();
    assert!(e.contains("rear_body.mass") && e.contains("positive"), "{e}");
    let mut p = WhippleParameters::benchmark();
    p.front_wheel.i_yy = 1.0;
    let e = WhippleMatrices::new(&p).unwrap_err().to_string();
    assert!(e.contains("Iyy ≤ 2Ixx"), "{e}");
    for speed in [-1.0, f64::NAN, f64::INFINITY] {
        let e = linearisation(speed, ParameterSet::Benchmark).unwrap_err().to_string();
        assert!(e.contains("not a forward speed") && e.contains("--speed"), "{e}");
    }
    // Standing still is allowed: Table 2's v = 0 row.
    let still = linearisation(0.0, ParameterSet::Benchmark).unwrap();
    assert!((still.eigenvalues_rigid[3][0] - 5.53094371765393).abs() < 1e-10);
}

#[test]
fn bicycle_linearise_reports_both_models() {
    let l = linearisation(5.0, ParameterSet::Benchmark).unwrap();
    assert_eq!(l.M[0][1], l.M[1][0]);
    assert_eq!(l.eigenvalues_rigid.len(), 4);
    assert_eq!(l.eigenvalues_relaxed.len(), 9);
    assert!((l.eigenvalues_rigid[0][0] + 14.07838969279822).abs() < 1e-10);
}
