//! Runs the `preview` binary for the command-line tests: one place that spawns it, pipes
//! the input in and collects status, stdout and stderr.

use serde_json::Value;
use std::io::Write;
use std::process::{Command, Output, Stdio};

/// Runs `preview args…` with `stdin` (text or raw bytes) piped in.
pub fn run(args: &[&str], stdin: impl AsRef<[u8]>) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_preview"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the preview binary runs");
    child.stdin.take().unwrap().write_all(stdin.as_ref()).unwrap();
    child.wait_with_output().unwrap()
}

/// `preview synth -` on the design text `text`.
pub fn synth_text(text: impl AsRef<[u8]>) -> Output {
    run(&["synth", "-"], text)
}

/// `preview synth -` on a design.
pub fn synth(design: &Value) -> Output {
    synth_text(design.to_string())
}

/// Whether a message holds a run of more than 24 digits (a number not in short form,
/// e.g. 1e300 written out as 301 digits).
pub fn has_long_decimal(message: &str) -> bool {
    message.split(|c: char| !c.is_ascii_digit()).any(|run| run.len() > 24)
}
