//! The exported C controller in the rig's closed loop: the rig-force preset exported as
//! C, compiled into a small program that steps it on binary doubles read from a pipe,
//! and driven sample by sample from Rust against the rig model Gc of §10.2 over the 90 s
//! standard test data. The run's figures (mean and peak |error|, peak current, overall
//! and per track rod) must be those of `preview scenario rig-force`'s `closed_loop` to
//! 1e-9.
//!
//! The loop is written out here, apart from the rig's own run loop: at sample k, y(k) =
//! C x(k) (no feed-through), the controller reads [xl, xr, Ftl, Ftr, θd(k)] and the
//! demand N samples ahead, and its currents drive Gc with θd(k) over the sample.

mod support;

use preview_core::export::{Language, Runnable};
use preview_core::rig::SAMPLE_TIME;
use preview_core::rig::TestData;
use preview_core::rig::force_control::force_closed_loop;
use serde_json::Value;
use std::io::{Read, Write};
use std::process::{Command, Stdio};
use support::export::*;

/// Steps the controller on NY + NR doubles per sample from stdin, writes NU doubles.
const PIPE_MAIN: &str = r#"#include <stdio.h>
#include "rig.h"

int main(void)
{
    rig_state s;
    double y[rig_NY], r[rig_NR], u[rig_NU];
    rig_init(&s);
    while (fread(y, sizeof y, 1, stdin) == 1 && fread(r, sizeof r, 1, stdin) == 1) {
        rig_step(&s, y, r, u);
        if (fwrite(u, sizeof u, 1, stdout) != 1 || fflush(stdout) != 0) {
            return 1;
        }
    }
    return 0;
}
"#;

/// Mean and peak |error| and peak |current| of one run, as the scenario prints them.
#[derive(Default, Clone, Copy)]
struct Figures {
    sum_abs: f64,
    count: usize,
    peak: f64,
    peak_current: f64,
}

impl Figures {
    fn add(&mut self, error: f64, current: f64) {
        self.sum_abs += error.abs();
        self.count += 1;
        self.peak = self.peak.max(error.abs());
        self.peak_current = self.peak_current.max(current.abs());
    }
    fn merged(a: Figures, b: Figures) -> Figures {
        Figures {
            sum_abs: a.sum_abs + b.sum_abs,
            count: a.count + b.count,
            peak: a.peak.max(b.peak),
            peak_current: a.peak_current.max(b.peak_current),
        }
    }
    fn check(&self, want: &Value, what: &str) {
        for (key, got) in [
            ("mean_abs_error", self.sum_abs / self.count as f64),
            ("peak_abs_error", self.peak),
            ("peak_current", self.peak_current),
        ] {
            let w = want[key].as_f64().unwrap_or_else(|| panic!("{what}.{key} missing"));
            assert!((got - w).abs() <= 1e-9 * w.abs(), "{what}.{key}: exported C {got}, scenario {w}");
        }
    }
}

/// The C controller as a child process fed through pipes.
struct Piped {
    child: std::process::Child,
    input: std::process::ChildStdin,
    output: std::process::ChildStdout,
}

impl Piped {
    fn step(&mut self, y: &[f64], r: &[f64], u: &mut [f64]) {
        let bytes: Vec<u8> = y.iter().chain(r).flat_map(|x| x.to_ne_bytes()).collect();
        self.input.write_all(&bytes).unwrap();
        let mut buf = vec![0u8; 8 * u.len()];
        self.output.read_exact(&mut buf).unwrap();
        for (x, b) in u.iter_mut().zip(buf.chunks_exact(8)) {
            *x = f64::from_ne_bytes(b.try_into().unwrap());
        }
    }
}

#[test]
fn exported_c_reproduces_the_rig_force_closed_loop() {
    // The scenario as the command line prints it.
    let out = run(Command::new(env!("CARGO_BIN_EXE_preview")).args(["scenario", "rig-force"]), "");
    let scenario: Value = serde_json::from_str(&out).unwrap();
    let want = &scenario["runs"]["closed_loop"];

    let case = stored_designs().into_iter().find(|c| c.label == "rig_force").expect("the rig-force preset");
    let runnable = Runnable::new(&case.design).unwrap();
    let n = runnable.taps();
    assert_eq!(n, scenario["design"]["preview"].as_u64().unwrap() as usize);
    let dir = export_to(&runnable, Language::C, "rig", "closed-loop");
    std::fs::write(dir.join("pipe.c"), PIPE_MAIN).unwrap();
    let exe = dir.join("pipe");
    let mut cc_cmd = Command::new(cc());
    cc_cmd.args(C_FLAGS).arg("-O2").arg("-o").arg(&exe).arg(dir.join("pipe.c")).arg(dir.join("rig.c"));
    run(&mut cc_cmd, "install a C compiler (Debian: apt-get install gcc)");
    let mut child = Command::new(&exe).stdin(Stdio::piped()).stdout(Stdio::piped()).spawn().unwrap();
    let (input, output) = (child.stdin.take().unwrap(), child.stdout.take().unwrap());
    let mut controller = Piped { child, input, output };

    // Gc with inputs [IMotorl, IMotorr, θd], outputs [Ftl, Ftr, xl, xr].
    let gc = force_closed_loop().unwrap();
    let data = TestData::standard().held(SAMPLE_TIME, n);
    let (order, steps) = (gc.order(), data.steering_rad.len() - n);
    let mut x = vec![0.0; order];
    let mut sides = [Figures::default(); 2];
    let mut current = [0.0; 2];
    for k in 0..steps {
        let out: Vec<f64> = (0..4).map(|i| (0..order).map(|j| gc.c[(i, j)] * x[j]).sum()).collect();
        let meas = [out[2], out[3], out[0], out[1], data.steering_rad[k]];
        let ahead = [data.left_force[k + n], data.right_force[k + n]];
        controller.step(&meas, &ahead, &mut current);
        let demand = [data.left_force[k], data.right_force[k]];
        for side in 0..2 {
            sides[side].add(demand[side] - out[side], current[side]);
        }
        let u = [current[0], current[1], data.steering_rad[k]];
        x = (0..order)
            .map(|i| {
                (0..order).map(|j| gc.a[(i, j)] * x[j]).sum::<f64>() + (0..3).map(|j| gc.b[(i, j)] * u[j]).sum::<f64>()
            })
            .collect();
    }
    drop(controller.input);
    assert!(controller.child.wait().unwrap().success());

    Figures::merged(sides[0], sides[1]).check(want, "closed_loop");
    sides[0].check(&want["channels"]["left"], "closed_loop.left");
    sides[1].check(&want["channels"]["right"], "closed_loop.right");
}
