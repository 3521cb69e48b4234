//! `preview export` on the command line: the files appear together, and every bad input
//! (unknown language, a design that does not synthesise, an output directory that
//! cannot be written, a bad name) exits with status 2, one stderr line naming the
//! option or field, and nothing written.

mod support;

use std::path::Path;
use std::process::{Command, Output};
use support::export::scratch;

const BIN: &str = env!("CARGO_BIN_EXE_preview");

const DESIGN: &str = r#"{"Ts": 0.1,
  "plant": {"A": [[0.5]], "B": [[0.0, 0.0, 1.0]], "C": [[0.55], [0.0], [0.55]],
            "D": [[1.0, 0.0, -1.0], [0.0, 0.0, 0.1], [1.0, 0.1, -1.0]],
            "inputs": {"r": 1, "w": 1, "u": 1}, "outputs": {"z": 2, "y": 1}},
  "preview": 5, "norm": "NORM", "information": "output", "gamma": GAMMA}"#;

fn design_file(dir: &Path, norm: &str, gamma: &str) -> String {
    let path = dir.join(format!("design_{norm}_{gamma}.json"));
    std::fs::write(&path, DESIGN.replace("NORM", norm).replace("GAMMA", gamma)).unwrap();
    path.to_string_lossy().into_owned()
}

fn preview(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

fn fails_cleanly(out: &Output, names: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "one line: {err}");
    assert!(err.contains(names), "names {names}: {err}");
    assert!(out.stdout.is_empty());
}

#[test]
fn export_writes_every_language() {
    let dir = scratch("cli-ok");
    let design = design_file(&dir, "h2", "null");
    for (lang, files) in [
        ("c", vec!["k.h", "k.c", "k_vectors.txt"]),
        ("python", vec!["k.py", "k_vectors.txt"]),
        ("matlab", vec!["k.m", "k_vectors.txt"]),
    ] {
        let out_dir = dir.join(lang);
        let out = preview(&["export", "--lang", lang, &design, "--out", out_dir.to_str().unwrap(), "--name", "k"]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let printed = String::from_utf8(out.stdout).unwrap();
        for f in files {
            assert!(out_dir.join(f).is_file(), "{lang}: {f}");
            assert!(printed.contains(f), "{lang}: prints {f}");
        }
    }
}

#[test]
fn bad_exports_exit_2_and_leave_nothing() {
    let dir = scratch("cli-bad");
    let design = design_file(&dir, "hinf", "1e-6");
    let good = design_file(&dir, "h2", "null");
    let target = dir.join("out");
    let t = target.to_str().unwrap();
    fails_cleanly(&preview(&["export", "--lang", "fortran", &good, "--out", t]), "--lang");
    fails_cleanly(&preview(&["export", &good, "--out", t]), "--lang");
    fails_cleanly(&preview(&["export", "--lang", "c", &good, "--out", t, "--name", "9lives"]), "--name");
    fails_cleanly(&preview(&["export", "--lang", "c", &design, "--out", t]), "not achievable");
    fails_cleanly(&preview(&["export", "--lang", "c", "--out", t]), "design file");
    fails_cleanly(&preview(&["export", "--lang", "c", &good, "--colour", "red"]), "--colour");
    assert!(!target.exists(), "nothing written");
    // Directories that cannot be written: under /proc, and a path that is a file.
    fails_cleanly(&preview(&["export", "--lang", "c", &good, "--out", "/proc/preview-export"]), "--out");
    fails_cleanly(&preview(&["export", "--lang", "python", &good, "--out", &good]), "--out");
    let mut left: Vec<String> =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    left.sort();
    assert_eq!(left, ["design_h2_null.json", "design_hinf_1e-6.json"], "no staging directory left behind");
}
