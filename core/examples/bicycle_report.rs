//! The chapter 9 scenarios on the nonlinear multibody bicycle under both readings of the
//! weights, and the cost of one simulated second of the model, as markdown tables:
//!
//!     cargo run --release -p preview-core --example bicycle_report [-- --only cost]

use preview_core::bicycle::coast::{Start, coast};
use preview_core::bicycle::scenarios::{NAMES, run_with, scenario};
use preview_core::bicycle::{Bicycle, WhippleParameters};
use preview_core::bicycle::{Input, State, index};
use preview_core::vehicle::design::GainSchedule;
use preview_core::vehicle::linearise::TrackingWeights;
use preview_core::vehicle::tracker::YawReference;
use std::time::Instant;

fn main() {
    let only_cost = std::env::args().any(|a| a == "cost");
    cost();
    if !only_cost {
        scenarios();
    }
}

/// Seconds of computing per simulated second: the rigid bicycle coasting (adaptive
/// Dormand–Prince at 1e-11) and the relaxed-tyre bicycle under RK4 at 2 ms (the
/// scenarios' integrator, four evaluations a step).
fn cost() {
    println!("| model | integrator | evaluations / simulated s | CPU s / simulated s |");
    println!("|---|---|---:|---:|");
    let start = Start { speed: 5.0, roll_deg: 5.0, steer_deg: 0.0, duration: 10.0 };
    let clock = Instant::now();
    let run = coast(&WhippleParameters::benchmark(), &start).expect("coasting runs");
    let seconds = clock.elapsed().as_secs_f64() / start.duration;
    println!(
        "| rigid (Whipple) | Dormand–Prince 5(4), tol 1e-11 | {:.0} | {seconds:.2e} |",
        run.steps as f64 * 6.0 / start.duration
    );
    let bike = Bicycle::thesis();
    let mut x = State::zeros();
    x[index::FORWARD_SPEED] = 6.0;
    x[index::ROLL] = 0.05;
    let (h, steps) = (0.002, 500);
    let clock = Instant::now();
    for _ in 0..steps {
        let f = |x: &State| bike.derivative_static(x, &Input::zeros()).expect("the bicycle evaluates");
        let k1 = f(&x);
        let k2 = f(&(x + k1 * (h / 2.0)));
        let k3 = f(&(x + k2 * (h / 2.0)));
        let k4 = f(&(x + k3 * h));
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    }
    let seconds = clock.elapsed().as_secs_f64() / (steps as f64 * h);
    println!("| relaxed tyres | RK4, 2 ms | {:.0} | {seconds:.2e} |", 4.0 / h);
}

/// The three scenarios under the thesis' printed weights read in SI and under the
/// millimetre tuning of [`TrackingWeights::bicycle`].
fn scenarios() {
    let bike = Bicycle::thesis();
    println!();
    println!(
        "| weights | scenario | max error (m) | rms error (m) | max roll (°) | φ_max (°) | max steer (°) | T_d (N m) | T_δ (N m) | T_φ (N m) | finish (s) |"
    );
    println!("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for (label, weights) in
        [("printed, SI", TrackingWeights::thesis_printed()), ("millimetre tuning", TrackingWeights::bicycle())]
    {
        let schedule = GainSchedule::thesis(&bike, &weights).expect("the schedule designs");
        for name in NAMES {
            match run_with(scenario(name).expect("a scenario"), &bike, &schedule, YawReference::Measured) {
                Ok(run) => {
                    let m = &run.metrics;
                    let steer = run.closed_loop.x_b.iter().map(|x| x[index::STEER].abs()).fold(0.0, f64::max);
                    println!(
                        "| {label} | {name} | {:.4} | {:.4} | {:.1} | {:.0} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} |",
                        m.max_tracking_error_m,
                        m.rms_tracking_error_m,
                        m.max_roll_deg,
                        m.roll_limit_deg,
                        steer.to_degrees(),
                        m.max_drive_torque_nm,
                        m.max_steer_torque_nm,
                        m.max_lean_torque_nm,
                        m.finish_time_s
                    );
                }
                Err(e) => println!("| {label} | {name} | lost: {e} | | | | | | | | |"),
            }
        }
    }
}
