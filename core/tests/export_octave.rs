//! The exported Octave/MATLAB function file, run by `octave-cli` on the test vectors of
//! every design that synthesises: `step` reproduces the Rust controller's u, the `full`
//! realisation of `matrices` gives the same u, and `ss` (with Octave's control package)
//! returns those matrices with the sample time.

mod support;

use preview_core::export::Language;
use std::process::Command;
use support::export::*;

/// Plays the vectors through NAME('step'), then (after "---") through the `full`
/// realisation, then checks NAME('ss') once.
fn driver(name: &str, check_ss: bool) -> String {
    let ss = if check_ss {
        format!(
            "[kb, fs] = {name}('ss');\n[a2, b2, c2, d2, ts] = ssdata(fs);\n\
             if ~isequal(a2, full.A) || ~isequal(d2, full.D) || abs(ts - c.Ts) > 0\n  error('ss differs from matrices');\nend\n\
             [a3, b3] = ssdata(kb);\nif ~isequal(b3, kbar.B)\n  error('kbar ss differs');\nend\n"
        )
    } else {
        String::new()
    };
    format!(
        "data = load('{name}_vectors.txt');\nc = {name}('data');\ns = {name}('init');\n\
         for k = 1:rows(data)\n  [u, s] = {name}('step', s, data(k, 1:c.NY), data(k, c.NY + 1:c.NY + c.NR));\n  printf('%.17g ', u); printf('\\n');\nend\n\
         printf('---\\n');\n[kbar, full] = {name}('matrices');\nx = zeros(rows(full.A), 1);\n\
         for k = 1:rows(data)\n  v = data(k, 1:c.NY + c.NR)';\n  printf('%.17g ', full.C * x + full.D * v); printf('\\n');\n  x = full.A * x + full.B * v;\nend\n{ss}"
    )
}

#[test]
fn octave_function_reproduces_the_rust_controller() {
    let mut report = Vec::new();
    for (i, (case, runnable)) in cases().into_iter().enumerate() {
        let name = &case.label;
        let dir = export_to(&runnable, Language::Matlab, name, &format!("octave/{name}"));
        let inputs = runnable.controller.measurements + runnable.controller.previewed;
        let v = read_vectors(&dir.join(format!("{name}_vectors.txt")), inputs);
        let script = dir.join("driver.m");
        // The control package is loaded by the first design only (it takes a second).
        std::fs::write(&script, driver(name, i == 0)).unwrap();
        let out = run(Command::new("octave-cli").args(["--no-gui", "--quiet", "driver.m"]).current_dir(&dir), SETUP);
        let (step, full) = out.split_once("---\n").expect("both runs printed");
        let (e_step, e_full) = (relative_error(&v.u, &parse_rows(step)), relative_error(&v.u, &parse_rows(full)));
        report.push(format!("{name}: step {e_step:.1e}, matrices full {e_full:.1e}"));
        assert!(e_step <= 1e-10, "{name}: step is {e_step:e} from the Rust controller");
        assert!(e_full <= 1e-8, "{name}: matrices' full is {e_full:e} from the Rust controller");
    }
    eprintln!("{}", report.join("\n"));
}
