//! The chapter 9 scenarios on the nonlinear multibody bicycle under both readings of the
//! weights, as a markdown table (the cost of a simulated second of the model is a
//! benchmark: `cargo bench -p preview-core --features bench --bench synthesis -- --only bicycle`):
//!
//!     cargo run --release -p preview-core --example bicycle_report

use preview_core::bicycle::scenarios::{NAMES, run_with, scenario};
use preview_core::bicycle::{Bicycle, index};
use preview_core::vehicle::design::GainSchedule;
use preview_core::vehicle::linearise::TrackingWeights;
use preview_core::vehicle::tracker::YawReference;

fn main() {
    scenarios();
}

/// The three scenarios under the thesis' printed weights read in SI and under the
/// millimetre tuning of [`TrackingWeights::bicycle`].
fn scenarios() {
    let bike = Bicycle::thesis();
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
