//! Unit tests of the export module: the runnable form against the synthesis result's own
//! controller, simulated independently (no ring buffer: the stacked inputs
//! [y; r(k−N); …; r(k)] are built from the whole sequence), the names, the languages and
//! the all-or-nothing write.

use super::*;
use crate::design::{Controller, SynthesisResult, synthesise};
use crate::linalg::{Matrix, from_rows, zeros};
use crate::lti::{StateSpace, TimeDomain};
use serde_json::{Value, json};

/// The §1.2 example (G = (z − 1.05)/(z − 0.5), e = r − G·u) with `y` = e measured.
fn siso(norm: &str, information: &str, method: &str, preview: usize) -> Design {
    let mut d = json!({
        "Ts": 0.1,
        "plant": {
            "A": [[0.5]], "B": [[0.0, 0.0, 1.0]], "C": [[-0.55], [0.0], [-0.55]],
            "D": [[1.0, 0.0, -1.0], [0.0, 0.0, 0.1], [1.0, 0.1, -1.0]],
            "inputs": {"r": 1, "w": 1, "u": 1}, "outputs": {"z": 2, "y": 1}
        },
        "preview": preview, "norm": norm, "information": information, "method": method
    });
    if norm == "hinf" {
        d["gamma"] = Value::Null;
    }
    Design::from_value(&d).unwrap()
}

/// The synthesis result's controller run on `inputs` directly (no ring buffer): row k of
/// the stacked input is [y(k); r(k−N); …; r(k)] (full information:
/// [x_g; x_p; x_r; η_r; w] with x_p from the sequence), r(j) = 0 for j < 0.
fn reference(result: &SynthesisResult, runnable: &Runnable, y: &[Vec<f64>], r: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let taps = runnable.taps();
    let lr = runnable.controller.previewed;
    let past = |k: usize, j: usize| -> Vec<f64> {
        // r(k − taps + j)
        if k + j >= taps { r[k + j - taps].clone() } else { vec![0.0; lr] }
    };
    let rows: Vec<Vec<f64>> = (0..y.len())
        .map(|k| match (&result.controller, runnable.kind) {
            (Controller::FullInformation { inputs, .. }, _) => {
                let ng = inputs[0].size;
                let mut row = y[k][..ng].to_vec();
                (0..taps).for_each(|j| row.extend(past(k, j)));
                row.extend(&y[k][ng..]);
                row
            }
            (_, Kind::FullOrder) => y[k].iter().chain(&r[k]).copied().collect(),
            _ => {
                let mut row = y[k].clone();
                (0..=taps).for_each(|j| row.extend(past(k, j)));
                row
            }
        })
        .collect();
    let inputs = from_rows("inputs", &rows).unwrap();
    let sim = |ss: StateSpace| ss.simulate(&inputs, None).unwrap().outputs;
    let out: Matrix = match &result.controller {
        Controller::FullInformation { d, .. } => &inputs * from_rows("D", d).unwrap().transpose(),
        Controller::OutputFeedback { a, b, c, d, .. } => {
            let m = |x: &Vec<Vec<f64>>| from_rows("K", x).unwrap();
            sim(StateSpace { a: m(a), b: m(b), c: m(c), d: m(d), domain: TimeDomain::Discrete { ts: 0.1 } })
        }
    };
    (0..out.nrows()).map(|i| (0..out.ncols()).map(|j| out[(i, j)]).collect()).collect()
}

fn check_against_synthesis(design: &Design) {
    let result = synthesise(design, &|| 0.0).unwrap();
    let runnable = Runnable::new(design).unwrap();
    let v = vectors::run(&runnable, 7, 300).unwrap();
    assert_eq!(v.u.len(), 300);
    let want = reference(&result, &runnable, &v.y, &v.r_new);
    let scale = want.iter().flatten().fold(0.0f64, |s, x| s.max(x.abs()));
    assert!(scale > 1e-3, "the test inputs excite the controller");
    for (k, (got, want)) in v.u.iter().zip(&want).enumerate() {
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() <= 1e-11 * scale, "{design:?}: sample {k}: runtime {g}, synthesis result {w}");
        }
    }
}

#[test]
fn every_kind_of_controller_runs_as_the_synthesis_result_says() {
    for (norm, info, method) in [
        ("h2", "output", "efficient"),
        ("h2", "full", "efficient"),
        ("hinf", "output", "efficient"),
        ("hinf", "full", "efficient"),
        ("h2", "output", "brute-force"),
        ("hinf", "full", "brute-force"),
    ] {
        for n in [0, 1, 4] {
            check_against_synthesis(&siso(norm, info, method, n));
        }
    }
}

/// The full-information presets, Wr's states x_r (the ch. 8 low-pass Wr) and the servo's
/// η_r among their measured blocks, run as their synthesis results say.
#[test]
fn full_information_presets_run_as_the_synthesis_result_says() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../www/presets");
    let mut with_wr_states = 0;
    for name in ["ch8_we1000", "ch8_we_integral", "ch8_wr_lowpass", "zmp_walking", "smoothing", "bicycle-chicane"] {
        let text = std::fs::read_to_string(dir.join(format!("{name}.json"))).unwrap();
        let design = Design::from_value(&crate::presets::Preset::from_json(&text).unwrap().design).unwrap();
        assert_eq!(design.information, crate::preview::Information::Full, "{name}");
        let Controller::FullInformation { inputs, .. } = synthesise(&design, &|| 0.0).unwrap().controller else {
            panic!("{name}: not a full-information controller")
        };
        with_wr_states += usize::from(inputs[2].size > 0);
        check_against_synthesis(&design);
    }
    assert!(with_wr_states > 0, "no preset has Wr states");
}

#[test]
fn the_siso_controllers_keep_the_fir_part_m_rows_wide() {
    let r = Runnable::new(&siso("h2", "output", "efficient", 6)).unwrap();
    assert_eq!((r.kind, r.fir_rows(), r.taps()), (Kind::LowOrder, 1, 6));
    // With no w the H∞ preview reaches ξ only through u, though ξ has a state.
    let h = Runnable::new(&siso("hinf", "output", "efficient", 6)).unwrap();
    assert_eq!((h.order(), h.fir_rows()), (1, 1));
    let fi = Runnable::new(&siso("h2", "full", "efficient", 6)).unwrap();
    assert_eq!((fi.order(), fi.controller.measurements, fi.fir_rows()), (0, 3, 1));
    let signals: Vec<&str> = fi.measurement.iter().map(|b| b.signal.as_str()).collect();
    assert_eq!(signals, ["x_g", "x_r", "eta_r", "w"]);
}

#[test]
fn provenance_names_the_design() {
    let a = Runnable::new(&siso("hinf", "output", "efficient", 3)).unwrap();
    let b = Runnable::new(&siso("hinf", "output", "efficient", 4)).unwrap();
    assert_ne!(a.provenance.design_hash, b.provenance.design_hash);
    assert_eq!(a.provenance.design_hash.len(), 16);
    let text = a.description("k");
    assert!(text.contains("gamma = ") && text.contains("N = 3") && text.contains(&a.provenance.design_hash));
    let (iir, fir) = a.multiply_adds();
    assert!(text.contains(&format!("{} multiply-adds", iir + fir)));
}

#[test]
fn names_and_languages_are_checked() {
    for bad in ["", "1k", "my-controller", "k.c", &"k".repeat(64)] {
        let e = check_name(bad).unwrap_err().to_string();
        assert!(e.starts_with("--name:"), "{e}");
    }
    check_name("rig_force2").unwrap();
    assert!(Language::parse("fortran").unwrap_err().to_string().contains("use c, python or matlab"));
    assert_eq!(Language::parse("octave").unwrap(), Language::Matlab);
}

#[test]
fn the_files_of_each_language() {
    let d = siso("h2", "output", "efficient", 2);
    let names = |l| export(&d, l, "k").unwrap().into_iter().map(|f| f.name).collect::<Vec<_>>();
    assert_eq!(names(Language::C), ["k.h", "k.c", "k_vectors.txt"]);
    assert_eq!(names(Language::Python), ["k.py", "k_vectors.txt"]);
    assert_eq!(names(Language::Matlab), ["k.m", "k_vectors.txt"]);
}

#[test]
fn a_design_that_does_not_synthesise_is_an_error() {
    let mut d = siso("hinf", "output", "efficient", 2);
    d.gamma = Some(1e-6);
    assert!(matches!(export(&d, Language::C, "k"), Err(Error::GammaTooLow { .. })));
}

#[test]
fn writing_is_all_or_nothing() {
    let root = std::env::temp_dir().join(format!("preview-export-unit-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(&root).unwrap();
    let files =
        vec![File { name: "a.txt".into(), contents: "a".into() }, File { name: "b.txt".into(), contents: "b".into() }];
    // A new directory appears whole.
    let fresh = root.join("new");
    write::write_all(&fresh, &files).unwrap();
    assert_eq!(std::fs::read_to_string(fresh.join("b.txt")).unwrap(), "b");
    // Into an existing one, beside what is there.
    std::fs::write(root.join("keep.txt"), "k").unwrap();
    write::write_all(&root, &files).unwrap();
    // A target that is a file, and one whose parent is missing: errors, nothing left.
    let before = listing(&root);
    for bad in [root.join("keep.txt"), root.join("missing").join("deeper")] {
        let e = write::write_all(&bad, &files).unwrap_err().to_string();
        assert!(e.starts_with("--out: cannot write the controller into"), "{e}");
        assert_eq!(listing(&root), before);
    }
    // A file that cannot be staged (a name that is a directory path) leaves nothing.
    let broken = vec![files[0].clone(), File { name: "no/such/dir.txt".into(), contents: String::new() }];
    assert!(write::write_all(&root.join("half"), &broken).is_err());
    assert_eq!(listing(&root), before);
    std::fs::remove_dir_all(&root).unwrap();
}

fn listing(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    names
}

#[test]
fn numbers_read_back_exactly() {
    for x in [0.1, -2.5e-7, 100.0, 1e300, 5e-324, -0.0, 1.0 / 3.0] {
        assert_eq!(text::number(x).parse::<f64>().unwrap().to_bits(), x.to_bits());
    }
    let m = zeros(0, 3);
    assert!(crate::linalg::row_major(&m).is_empty());
}

/// The first four Markov parameters D, CB, CAB, CA²B of K = [A B; C D] (A of order nx).
fn markov(k: &Matrix, nx: usize) -> Vec<Matrix> {
    let (rows, cols) = (k.nrows(), k.ncols());
    let part = |r0, c0, nr, nc| crate::linalg::sub(k, r0, c0, nr, nc);
    let (a, b, c, d) = (
        part(0, 0, nx, nx),
        part(0, nx, nx, cols - nx),
        part(nx, 0, rows - nx, nx),
        part(nx, nx, rows - nx, cols - nx),
    );
    vec![d, &c * &b, &c * &a * &b, &c * &a * &a * &b]
}

#[test]
fn the_modal_form_separates_the_poles_and_keeps_the_transfer_function() {
    // A far from normal: a real pole at 0.999 coupled by 5e3 to the pair 0.995 ± 0.01i.
    let k = from_rows(
        "K",
        &[
            vec![0.999, 5e3, 0.0, 1.0, 0.0],
            vec![0.0, 0.995, 0.01, 0.5, 1.0],
            vec![0.0, -0.01, 0.995, -1.0, 0.0],
            vec![1.0, 2.0, 3.0, 0.25, 0.0],
        ],
    )
    .unwrap();
    let m = modal::modal_k(&k, 3).unwrap();
    let am = crate::linalg::sub(&m, 0, 0, 3, 3);
    // One real block and one 2×2 block: the real pole's row and column hold only itself.
    let real = (0..3).find(|&i| (am[(i, i)] - 0.999).abs() < 1e-9).expect("the real pole on the diagonal");
    for j in (0..3).filter(|&j| j != real) {
        assert!(am[(real, j)].abs() < 1e-9 && am[(j, real)].abs() < 1e-9, "{am:?}");
    }
    let pair: Vec<usize> = (0..3).filter(|&j| j != real).collect();
    let (p, q) = (pair[0], pair[1]);
    assert!((am[(p, p)] - 0.995).abs() < 1e-9 && (am[(q, q)] - 0.995).abs() < 1e-9, "{am:?}");
    assert!((am[(p, q)] * am[(q, p)] + 1e-4).abs() < 1e-12, "the pair's block has determinant |λ|²: {am:?}");
    for (want, got) in markov(&k, 3).iter().zip(&markov(&m, 3)) {
        let scale = crate::linalg::max_abs(want).max(1.0);
        assert!(crate::linalg::max_abs(&(want - got)) <= 1e-9 * scale, "{want:?} vs {got:?}");
    }
}

#[test]
fn the_float_build_keeps_k_when_the_modal_form_is_not_accurate() {
    let mut r = Runnable::new(&siso("h2", "output", "efficient", 2)).unwrap();
    assert_eq!(r.order(), 1);
    // A defective A (a Jordan block at 0.5): its eigenvectors are parallel, the modal
    // form cannot be computed accurately, and the float build must keep K.
    let k = &mut r.controller;
    k.a = from_rows("A", &[vec![0.5, 1.0], vec![0.0, 0.5]]).unwrap();
    k.b = crate::linalg::vstack(&[&k.b, &k.b]);
    k.c = crate::linalg::hstack(&[&k.c, &k.c]);
    assert!(modal::float_k(&r).is_none());
    // A diagonalisable A of the same size has one.
    r.controller.a = from_rows("A", &[vec![0.5, 1.0], vec![0.0, 0.25]]).unwrap();
    assert!(modal::float_k(&r).is_some());
}
