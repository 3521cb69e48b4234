//! Numbers and number lists as source text, shared by the language generators.

use super::Runnable;

/// The shortest decimal that reads back as exactly `x` (C, Python and MATLAB all parse
/// it to the same double: "0.1", "-2.5e-7", "100.0").
pub fn number(x: f64) -> String {
    format!("{x:?}")
}

/// `values` as comma-separated numbers, `per_line` to a line, each line starting with
/// `indent` and lines joined by `line_end` (which holds the comma and the line break).
pub fn wrapped(values: &[f64], per_line: usize, indent: &str, line_end: &str) -> String {
    let lines: Vec<String> = values
        .chunks(per_line.max(1))
        .map(|chunk| format!("{indent}{}", chunk.iter().map(|&x| number(x)).collect::<Vec<_>>().join(", ")))
        .collect();
    lines.join(line_end)
}

/// `text` with every line prefixed by `prefix` (trailing spaces trimmed).
pub fn prefixed(text: &str, prefix: &str) -> String {
    text.lines().map(|l| format!("{prefix}{l}").trim_end().to_string()).collect::<Vec<_>>().join("\n")
}

/// `template` with the size placeholders (`@NY@`, `@NR@`, `@NU@`, `@NX@`, `@N@`, `@NV@`,
/// `@TS@`) of `r` and then the `extra` ones replaced.
pub fn fill(template: &str, r: &Runnable, extra: &[(&str, String)]) -> String {
    let k = &r.controller;
    let sizes = [
        ("@NY@", k.measurements.to_string()),
        ("@NR@", k.previewed.to_string()),
        ("@NU@", r.controls().to_string()),
        ("@NX@", r.order().to_string()),
        ("@NV@", r.fir_rows().to_string()),
        ("@N@", r.taps().to_string()),
        ("@TS@", number(r.provenance.ts)),
    ];
    sizes.iter().chain(extra).fold(template.to_string(), |t, (key, value)| t.replace(key, value))
}
