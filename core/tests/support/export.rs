//! Shared support of the export tests: the designs exported (every preset and stored
//! design, and the random designs from committed seeds that synthesise), the export into a
//! scratch directory, the test-vector reader, the comparison, and the tools (the C
//! compiler, the project's Python with numpy, octave-cli), which must be present: a
//! missing tool fails the test with how to install it.

use preview_core::design::Design;
use preview_core::export::{Language, Runnable, export_runnable, write::write_all};
use preview_core::random::SplitMix64;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The repository root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

/// A fresh scratch directory for `what` under the test target directory.
pub fn scratch(what: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("export").join(what);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A design to export: a label and the design.
pub struct Case {
    pub label: String,
    pub design: Design,
}

/// The designs of www/presets/ (their `design`) and tests/data/designs/.
pub fn stored_designs() -> Vec<Case> {
    let mut cases = Vec::new();
    for dir in ["www/presets", "tests/data/designs"] {
        let mut paths: Vec<PathBuf> = std::fs::read_dir(root().join(dir)).unwrap().map(|e| e.unwrap().path()).collect();
        paths.sort();
        for path in paths.into_iter().filter(|p| p.extension().is_some_and(|e| e == "json")) {
            let value: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
            let design = value.get("design").unwrap_or(&value);
            if design.get("Ts").is_none() {
                continue; // the preset index
            }
            let stem = path.file_stem().unwrap().to_string_lossy().replace('-', "_");
            cases.push(Case { label: stem, design: Design::from_value(design).unwrap() });
        }
    }
    cases
}

/// A random stable plant design from `seed`: ng 1–4, r 1–2, w > y, z > u, N 0–12, H2 or
/// H∞ (optimal γ), output or full information, efficient or brute force.
pub fn random_design(seed: u64) -> Case {
    let mut rng = SplitMix64::new(seed);
    let mut int = |lo: usize, hi: usize| lo + (rng.next_u64() % (hi - lo + 1) as u64) as usize;
    let (ng, r, u) = (int(1, 4), int(1, 2), int(1, 2));
    let (y, z) = (int(1, 2), u + int(1, 2));
    let w = y + int(0, 1);
    let n = int(0, 12);
    let norm = ["h2", "hinf"][int(0, 1)];
    let information = ["output", "full"][int(0, 1)];
    let method = ["efficient", "efficient", "brute-force"][int(0, 2)];
    let mut rng = SplitMix64::new(seed ^ 0xA5A5);
    let mut matrix = |rows: usize, cols: usize| -> Vec<Vec<f64>> {
        (0..rows).map(|_| (0..cols).map(|_| 2.0 * rng.unit() - 1.0).collect()).collect()
    };
    // A scaled below spectral radius 0.9 by its ∞-norm bound.
    let mut a = matrix(ng, ng);
    let bound: f64 = a.iter().map(|row| row.iter().map(|x| x.abs()).sum::<f64>()).fold(0.0, f64::max);
    a.iter_mut().flatten().for_each(|x| *x *= 0.9 / bound.max(1e-9));
    let b = matrix(ng, r + w + u);
    let c = matrix(z + y, ng);
    let mut d = matrix(z + y, r + w + u);
    // D12 (z ← u) full column rank and D21 (y ← w) full row rank, comfortably.
    for i in 0..u {
        d[i][r + w + i] += 2.0;
    }
    for i in 0..y {
        d[z + i][r + i] += 2.0;
    }
    let mut design = json!({
        "Ts": 0.01,
        "plant": {"A": a, "B": b, "C": c, "D": d,
                  "inputs": {"r": r, "w": w, "u": u}, "outputs": {"z": z, "y": y}},
        "preview": n, "norm": norm, "information": information, "method": method
    });
    if norm == "hinf" {
        design["gamma"] = Value::Null;
    }
    let label = format!("random_{seed}_{norm}_{information}_{}", method.replace('-', "_"));
    Case { label, design: Design::from_value(&design).unwrap() }
}

/// The committed seeds of the random designs.
pub const RANDOM_SEEDS: std::ops::Range<u64> = 1..13;

/// Every stored design, each of which must synthesise, and the random designs that do
/// (a random plant may have no solution, e.g. a γ search that fails), with their
/// runnable controllers; fails unless at least three in four random designs synthesise.
pub fn cases() -> Vec<(Case, Runnable)> {
    let runnable = |c: &Case| Runnable::new(&c.design);
    let mut ok: Vec<(Case, Runnable)> = stored_designs()
        .into_iter()
        .map(|c| match runnable(&c) {
            Ok(r) => (c, r),
            Err(e) => panic!("{}: a stored design does not synthesise ({e})", c.label),
        })
        .collect();
    let (mut dropped, total) = (0, RANDOM_SEEDS.count());
    for c in RANDOM_SEEDS.map(random_design) {
        match runnable(&c) {
            Ok(r) => ok.push((c, r)),
            Err(e) => {
                eprintln!("{}: does not synthesise, not exported ({e})", c.label);
                dropped += 1;
            }
        }
    }
    eprintln!("{dropped} of {total} random designs do not synthesise");
    assert!(dropped * 4 <= total, "{dropped} of {total} random designs do not synthesise");
    ok
}

/// Exports `runnable` in `language` as `name` into a scratch directory; returns it.
pub fn export_to(runnable: &Runnable, language: Language, name: &str, what: &str) -> PathBuf {
    let dir = scratch(what);
    write_all(&dir, &export_runnable(runnable, language, name).unwrap()).unwrap();
    dir
}

/// The test vectors: rows of (y, r_new, u).
pub struct Vectors {
    pub inputs: Vec<Vec<f64>>,
    pub u: Vec<Vec<f64>>,
}

/// Reads `NAME_vectors.txt`, splitting each row after `inputs` numbers.
pub fn read_vectors(path: &Path, inputs: usize) -> Vectors {
    let text = std::fs::read_to_string(path).unwrap();
    let mut v = Vectors { inputs: Vec::new(), u: Vec::new() };
    for line in text.lines().filter(|l| !l.starts_with('#')) {
        let row: Vec<f64> = line.split_whitespace().map(|x| x.parse().unwrap()).collect();
        v.inputs.push(row[..inputs].to_vec());
        v.u.push(row[inputs..].to_vec());
    }
    v
}

/// Parses rows of whitespace-separated numbers (a program's output).
pub fn parse_rows(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split_whitespace().map(|x| x.parse().unwrap_or_else(|_| panic!("not a number: {x}"))).collect())
        .collect()
}

/// The relative error the exports are held to (docs/export.md): each sample's error
/// over the largest |u| of its channel so far; the sample counts must agree.
pub fn relative_error(want: &[Vec<f64>], got: &[Vec<f64>]) -> f64 {
    assert_eq!(want.len(), got.len(), "sample count");
    preview_core::export::vectors::relative_error(want, got)
}

/// Runs `cmd`, failing the test with its stderr if it cannot start or fails; `missing`
/// says how to install the tool.
pub fn run(cmd: &mut Command, missing: &str) -> String {
    let out = cmd.output().unwrap_or_else(|e| panic!("cannot run {:?} ({e}): {missing}", cmd.get_program()));
    assert!(
        out.status.success(),
        "{:?} failed ({}):\n{}\n{}",
        cmd,
        out.status,
        String::from_utf8_lossy(&out.stderr),
        String::from_utf8_lossy(&out.stdout)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// The C compiler: $CC or cc.
pub fn cc() -> String {
    std::env::var("CC").unwrap_or_else(|_| "cc".into())
}

/// The strict flags every exported C file must compile with.
pub const C_FLAGS: [&str; 5] = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"];

/// The project's Python with numpy: $PREVIEW_PYTHON or .venv/bin/python.
pub fn python() -> PathBuf {
    std::env::var_os("PREVIEW_PYTHON").map_or_else(|| root().join(".venv/bin/python"), PathBuf::from)
}

/// How to get the project's Python and Octave.
pub const SETUP: &str = "run scripts/setup.sh (it creates .venv with numpy and python-control and installs octave-cli)";
