//! The H2 benchmark: the efficient output-feedback synthesis
//! ([`crate::h2::synthesise`], thesis §4.3) against N, the brute-force H2 regulator on
//! the augmented plant ([`crate::regulator::h2_output_feedback`] on
//! [`PreviewProblem::augmented`](crate::preview::PreviewProblem::augmented)) beside it in
//! the same run, and the runnable controller's step time
//! ([`ControllerRuntime::step`]).

use super::plant::{CHANNELS, problem};
use super::{
    Clock, FIT_FROM, Log, Options, Table, Timing, exponent_line, format_ratio, format_seconds, measure, scaling_line,
    timing_cell,
};
use crate::error::{Error, Result};
use crate::h2::{self, ControllerRuntime};
use crate::preview::Information;
use crate::preview::PreviewProblem;
use crate::random::SplitMix64;
use crate::regulator::h2_output_feedback;

/// Controller steps per timed call (enough that reading the clock, about 1 µs for Node's
/// `process.cpuUsage()`, is well below 1 ns per step).
const STEPS_PER_CALL: usize = 10_000;

/// Distinct input samples cycled through by the step benchmark.
const INPUT_SAMPLES: usize = 1024;

/// The brute force at one N: its time and its norm's relative distance from the
/// efficient one (both solve the same problem).
struct Brute {
    time: Timing,
    norm_difference: f64,
}

/// One N of the table.
struct Row {
    n: usize,
    order: usize,
    efficient: Timing,
    brute: Option<std::result::Result<Brute, String>>,
    step: Timing,
}

/// The efficient output-feedback synthesis of `pr`.
fn efficient(pr: &PreviewProblem) -> Result<h2::H2Design> {
    h2::synthesise(pr, Information::Output)
}

/// The brute-force H2 norm: the generalised regulator on the augmented plant.
fn brute_force(pr: &PreviewProblem) -> Result<f64> {
    Ok(h2_output_feedback(&pr.augmented()?.generalised_plant()?)?.norm)
}

/// Time per [`ControllerRuntime::step`], over [`STEPS_PER_CALL`] steps on random inputs
/// from the zero state.
fn step_time(runtime: &mut ControllerRuntime, clock: Clock, budget: f64) -> Result<Timing> {
    let mut rng = SplitMix64::new(7);
    let width = CHANNELS.y + CHANNELS.r;
    let inputs: Vec<f64> = (0..INPUT_SAMPLES * width).map(|_| rng.uniform(-1.0, 1.0)).collect();
    let mut u = vec![0.0; CHANNELS.u];
    let t = measure(clock, budget, || {
        runtime.reset();
        for k in 0..STEPS_PER_CALL {
            let v = &inputs[(k % INPUT_SAMPLES) * width..][..width];
            runtime.step(&v[..CHANNELS.y], &v[CHANNELS.y..], &mut u)?;
        }
        Ok(u[0])
    })?;
    Ok(t.per(STEPS_PER_CALL))
}

fn measure_row(n: usize, options: &Options, clock: Clock) -> Result<Row> {
    let pr = problem(n)?;
    let mut design = None;
    let efficient_time = measure(clock, options.budget, || {
        design = Some(efficient(&pr)?);
        Ok(())
    })?;
    let design = design.expect("measure calls its closure at least once");
    let controller = design.output_feedback.as_ref().ok_or_else(|| Error::Numerical {
        what: "the H2 benchmark".into(),
        detail: "output-feedback synthesis returned no controller".into(),
    })?;
    let step = step_time(&mut controller.controller.runtime(), clock, options.budget)?;
    let brute = (n <= options.brute_max).then(|| {
        let norm = brute_force(&pr).map_err(|e| e.to_string())?;
        let time = measure(clock, options.budget, || brute_force(&pr)).map_err(|e| e.to_string())?;
        Ok(Brute { time, norm_difference: (norm - design.norm).abs() / norm })
    });
    Ok(Row { n, order: pr.augmented_order(), efficient: efficient_time, brute, step })
}

fn cells(row: &Row) -> Vec<String> {
    let (brute, ratio, diff) = match &row.brute {
        None => ("—".into(), "".into(), "".into()),
        Some(Err(e)) => (format!("failed: {e}"), "".into(), "".into()),
        Some(Ok(b)) => (
            timing_cell(&b.time),
            format_ratio(b.time.seconds / row.efficient.seconds),
            if b.norm_difference == 0.0 { "0".into() } else { format!("{:.1e}", b.norm_difference) },
        ),
    };
    vec![
        row.n.to_string(),
        row.order.to_string(),
        timing_cell(&row.efficient),
        brute,
        ratio,
        diff,
        format_seconds(row.step.seconds),
    ]
}

/// Measures every N of `options` and returns the table.
pub fn run(options: &Options, clock: Clock, log: Log) -> Result<Table> {
    let mut rows = Vec::new();
    for &n in &options.sizes {
        let row = measure_row(n, options, clock)?;
        log(&format!("H2 N = {n}: {}", cells(&row).join(" | ")));
        rows.push(row);
    }
    let efficient: Vec<(usize, f64)> = rows.iter().map(|r| (r.n, r.efficient.seconds)).collect();
    let brute: Vec<(usize, f64)> =
        rows.iter().filter_map(|r| Some((r.n, r.brute.as_ref()?.as_ref().ok()?.time.seconds))).collect();
    let step: Vec<(usize, f64)> = rows.iter().map(|r| (r.n, r.step.seconds)).collect();
    let speed_up = rows
        .iter()
        .filter_map(|r| Some((r.n, r.brute.as_ref()?.as_ref().ok()?.time.seconds / r.efficient.seconds)))
        .map(|(n, s)| format!("N = {n}: {}", format_ratio(s)))
        .collect::<Vec<_>>();
    let summary = [
        (!speed_up.is_empty()).then(|| {
            format!("speed-up of the efficient synthesis over the brute force, same run: {}", speed_up.join(", "))
        }),
        scaling_line("efficient synthesis", &efficient, 100, 1000),
        exponent_line("the efficient synthesis", &efficient, FIT_FROM),
        exponent_line("the brute force", &brute, 30),
        exponent_line("the controller step", &step, FIT_FROM),
    ];
    Ok(Table {
        title: format!(
            "H2 output-feedback preview synthesis (thesis §4.3) against N: §1.3 plant, ng = 4, lr = 3; {}",
            options.time.describe()
        ),
        headers: [
            "N",
            "augmented order",
            "efficient synthesis",
            "brute force",
            "speed-up",
            "norm rel. diff.",
            "controller step",
        ]
        .map(String::from)
        .to_vec(),
        rows: rows.iter().map(cells).collect(),
        summary: summary.into_iter().flatten().collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both syntheses run and agree at N = 10, and the table has one row per N.
    #[test]
    fn a_smoke_run_agrees_with_the_brute_force() {
        let origin = std::time::Instant::now();
        let clock = move || origin.elapsed().as_secs_f64();
        let mut lines = Vec::new();
        let table = run(&Options::smoke(), &clock, &mut |l| lines.push(l.to_string())).unwrap();
        assert_eq!(table.rows.len(), 1);
        assert_eq!(lines.len(), 1);
        let diff: f64 = table.rows[0][5].parse().unwrap();
        assert!(diff < 1e-8, "efficient and brute-force norms differ by {diff:e}");
        assert_eq!(table.rows[0][1], "34");
    }
}
