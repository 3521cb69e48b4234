//! The exported C against the Rust controller: for every preset and stored design that
//! synthesises and for random designs, the C compiles with `cc -std=c99 -Wall -Wextra
//! -Werror -pedantic`, calls nothing outside itself and holds no writable global, and
//! on the test vectors reproduces the Rust controller's u to 1e-12 (double) and 1e-4
//! (float build, whose K is in modal form where that is well defined), each sample's
//! error relative to the largest |u| of its channel so far.

mod support;

use preview_core::export::{Language, Runnable};
use std::path::Path;
use std::process::Command;
use support::export::*;

/// A main that plays NAME_vectors.txt through NAME_step and prints u, one line a sample.
fn harness(name: &str) -> String {
    format!(
        r#"#include <stdio.h>
#include "{name}.h"

/* Reads one number of the vector file. */
static double next_number(FILE *f)
{{
    double v = 0.0;
    if (fscanf(f, "%lf", &v) != 1) {{
        fprintf(stderr, "bad vector file\n");
    }}
    return v;
}}

int main(int argc, char **argv)
{{
    {name}_state s;
    {name}_real y[{name}_NY + 1], r[{name}_NR + 1], u[{name}_NU];
    unsigned int i;
    int c;
    FILE *f;
    if (argc != 2 || (f = fopen(argv[1], "r")) == NULL) {{
        return 2;
    }}
    {name}_init(&s);
    while ((c = fgetc(f)) != EOF) {{
        if (c == '#') {{
            while ((c = fgetc(f)) != '\n' && c != EOF) {{
            }}
            continue;
        }}
        if (c == '\n' || c == ' ') {{
            continue;
        }}
        ungetc(c, f);
        for (i = 0u; i < {name}_NY; ++i) y[i] = ({name}_real)next_number(f);
        for (i = 0u; i < {name}_NR; ++i) r[i] = ({name}_real)next_number(f);
        for (i = 0u; i < {name}_NU; ++i) (void)next_number(f);
        {name}_step(&s, y, r, u);
        for (i = 0u; i < {name}_NU; ++i) printf("%.17g ", (double)u[i]);
        printf("\n");
    }}
    fclose(f);
    return 0;
}}
"#
    )
}

/// NAME.c compiled with the strict flags into an object (`float`: with -DNAME_FLOAT).
fn compile(dir: &Path, name: &str, float: bool) -> std::path::PathBuf {
    let obj = dir.join(format!("{name}{}.o", if float { "_float" } else { "" }));
    let mut cmd = Command::new(cc());
    cmd.args(C_FLAGS).arg("-O2").arg("-c").arg("-o").arg(&obj).arg(dir.join(format!("{name}.c")));
    if float {
        cmd.arg(format!("-D{name}_FLOAT"));
    }
    run(&mut cmd, "install a C compiler (Debian: apt-get install gcc)");
    obj
}

/// Links NAME.c (strictly compiled) with the harness, runs it on the vectors and returns
/// its u.
fn run_c(dir: &Path, name: &str, float: bool) -> Vec<Vec<f64>> {
    let obj = compile(dir, name, float);
    let main = dir.join("harness.c");
    std::fs::write(&main, harness(name)).unwrap();
    let exe = dir.join(if float { "harness_float" } else { "harness_double" });
    let mut cmd = Command::new(cc());
    cmd.args(["-std=c99", "-O2", "-o"]).arg(&exe).arg(&main).arg(&obj);
    if float {
        cmd.arg(format!("-D{name}_FLOAT"));
    }
    run(&mut cmd, "install a C compiler (Debian: apt-get install gcc)");
    parse_rows(&run(Command::new(&exe).arg(dir.join(format!("{name}_vectors.txt"))), "the harness was just built"))
}

/// The symbols of NAME.o: none undefined (no library calls) and none writable.
fn check_self_contained(dir: &Path, name: &str) {
    let obj = compile(dir, name, false);
    let symbols = run(Command::new("nm").arg(&obj), "install binutils (Debian: apt-get install binutils)");
    for line in symbols.lines() {
        let kind = line.split_whitespace().rev().nth(1).unwrap_or("");
        assert!(
            !matches!(kind, "U" | "D" | "d" | "B" | "b" | "C"),
            "{name}.o: {line}: the controller must call nothing and hold no writable global"
        );
    }
}

fn inputs(r: &Runnable) -> usize {
    r.controller.measurements + r.controller.previewed
}

#[test]
fn c_builds_reproduce_the_rust_controller() {
    let mut report = Vec::new();
    for (case, runnable) in cases() {
        let name = &case.label;
        let dir = export_to(&runnable, Language::C, name, &format!("c/{name}"));
        check_self_contained(&dir, name);
        let v = read_vectors(&dir.join(format!("{name}_vectors.txt")), inputs(&runnable));
        let double = relative_error(&v.u, &run_c(&dir, name, false));
        // float: over the samples inside float's range (an unstable controller's output
        // overflows float long before the file's 1e150).
        let in_range = v.u.iter().take_while(|u| u.iter().all(|x| x.abs() < 1e30)).count();
        let float = relative_error(&v.u[..in_range], &run_c(&dir, name, true)[..in_range]);
        let verdict = if double <= 1e-12 && float <= 1e-4 { "" } else { "  FAILS" };
        report.push(format!(
            "{name}: n_K = {}, N = {}: double {double:.1e}, float {float:.1e}{verdict}",
            runnable.order(),
            runnable.taps()
        ));
    }
    let report = report.join("\n");
    eprintln!("{report}");
    assert!(
        !report.contains("FAILS"),
        "the C builds must match the Rust controller to 1e-12 (double) and 1e-4 (float)"
    );
}

#[test]
fn the_header_has_the_documented_interface() {
    let case = stored_designs().into_iter().find(|c| c.label == "rig_force").unwrap();
    let runnable = Runnable::new(&case.design).unwrap();
    let dir = export_to(&runnable, Language::C, "rig", "c-interface");
    let h = std::fs::read_to_string(dir.join("rig.h")).unwrap();
    let c = std::fs::read_to_string(dir.join("rig.c")).unwrap();
    for text in [
        "#define rig_NY 5",
        "#define rig_NR 2",
        "#define rig_NU 2",
        "#define rig_N 25",
        "} rig_state;",
        "void rig_init(rig_state *s);",
        "void rig_reset(rig_state *s);",
        "void rig_step(rig_state *s, const rig_real y[rig_NY], const rig_real r_new[rig_NR], rig_real u[rig_NU]);",
        "typedef double rig_real;",
        "#ifdef rig_FLOAT",
        "Design hash (FNV-1a 64 of the design JSON): ",
        "Ts = 0.001 s; N = 25",
        "multiply-adds",
    ] {
        assert!(h.contains(text), "rig.h lacks {text:?}");
    }
    assert!(c.contains("static const rig_real rig_K["));
    assert!(c.contains("% rig_N;"), "the ring buffer index wraps modulo N");
    assert!(!c.contains("malloc") && !c.contains("#include <"), "no allocation, no library headers");
}
