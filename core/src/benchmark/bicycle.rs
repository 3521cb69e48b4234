//! The cost of one simulated second of the nonlinear multibody bicycle (`bicycle`,
//! docs/bicycle.md): the rigid Whipple bicycle coasting under adaptive Dormand–Prince
//! 5(4) at tolerance 1e-11 ([`coast`]), and the relaxed-tyre bicycle of the chapter 9
//! scenarios under RK4 at 2 ms, four evaluations a step. `--only bicycle`.

use super::{Clock, Log, Options, Table, Timing, format_seconds, measure, timing_cell};
use crate::bicycle::coast::{Start, coast};
use crate::bicycle::{Bicycle, Input, State, WhippleParameters, index};
use crate::error::Result;

/// The coasting run: 5 m/s (self-stable) from 5° of roll, 2 s.
const COAST: Start = Start { speed: 5.0, roll_deg: 5.0, steer_deg: 0.0, duration: 2.0 };
/// The RK4 step of the scenarios (s) and the simulated time of a timed call (s).
const RK4_STEP: f64 = 0.002;
const RK4_SPAN: f64 = 1.0;
/// Dormand–Prince 5(4) evaluates the model six times a step (first-same-as-last).
const DOPRI_EVALUATIONS: usize = 6;

/// One simulated second of the relaxed-tyre bicycle from 6 m/s and 0.05 rad of roll,
/// inputs zero, by RK4 at [`RK4_STEP`]; the final state.
fn relaxed_second(bike: &Bicycle) -> Result<State> {
    let mut x = State::zeros();
    x[index::FORWARD_SPEED] = 6.0;
    x[index::ROLL] = 0.05;
    let f = |x: &State| bike.derivative_static(x, &Input::zeros());
    let h = RK4_STEP;
    for _ in 0..(RK4_SPAN / h).round() as usize {
        let k1 = f(&x)?;
        let k2 = f(&(x + k1 * (h / 2.0)))?;
        let k3 = f(&(x + k2 * (h / 2.0)))?;
        let k4 = f(&(x + k3 * h))?;
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    }
    Ok(x)
}

/// A row: per simulated second, evaluations and time, time per evaluation, and how many
/// times faster than real time.
fn row(model: &str, integrator: &str, evaluations: f64, per_second: Timing) -> Vec<String> {
    vec![
        model.to_string(),
        integrator.to_string(),
        format!("{evaluations:.0}"),
        timing_cell(&per_second),
        format_seconds(per_second.seconds / evaluations),
        format!("{:.0}×", 1.0 / per_second.seconds),
    ]
}

/// Measures both models and returns the table.
pub fn run(options: &Options, clock: Clock, log: Log) -> Result<Table> {
    let benchmark = WhippleParameters::benchmark();
    let steps = coast(&benchmark, &COAST)?.steps;
    let rigid = measure(clock, options.budget, || coast(&benchmark, &COAST))?;
    let rigid_row = row(
        "rigid (Whipple), coasting at 5 m/s",
        "Dormand–Prince 5(4), tol 1e-11",
        (steps * DOPRI_EVALUATIONS) as f64 / COAST.duration,
        Timing { seconds: rigid.seconds / COAST.duration, runs: rigid.runs },
    );
    log(&format!("bicycle {}", rigid_row.join(" | ")));
    let bike = Bicycle::thesis();
    let relaxed = measure(clock, options.budget, || relaxed_second(&bike))?;
    let relaxed_row = row(
        "relaxed tyres, from 6 m/s",
        "RK4, 2 ms",
        4.0 / RK4_STEP,
        Timing { seconds: relaxed.seconds / RK4_SPAN, ..relaxed },
    );
    log(&format!("bicycle {}", relaxed_row.join(" | ")));
    Ok(Table {
        title: format!("The nonlinear multibody bicycle: cost of one simulated second; {}", options.time.describe()),
        headers: [
            "model",
            "integrator",
            "evaluations / simulated s",
            "time / simulated s",
            "per evaluation",
            "real time ×",
        ]
        .map(String::from)
        .to_vec(),
        rows: vec![rigid_row, relaxed_row],
        summary: vec![
            format!(
                "coasting: {} s from {}° of roll, benchmark parameters, {steps} steps",
                COAST.duration, COAST.roll_deg
            ),
            format!(
                "relaxed tyres: {RK4_SPAN} s, thesis parameters, inputs zero, as the chapter 9 scenarios integrate"
            ),
        ],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_smoke_run_measures_both_models() {
        let origin = std::time::Instant::now();
        let clock = move || origin.elapsed().as_secs_f64();
        let mut lines = Vec::new();
        let table =
            run(&Options { budget: 0.0, ..Options::smoke() }, &clock, &mut |l| lines.push(l.to_string())).unwrap();
        assert_eq!((table.rows.len(), lines.len()), (2, 2));
        assert_eq!(table.rows[1][2], "2000", "four evaluations every 2 ms");
        assert!(table.rows.iter().all(|r| r.len() == 6 && r[5].ends_with('×')), "{:?}", table.rows);
    }
}
