//! The H∞ benchmark: against N, the efficient full-information existence test
//! (Algorithm 6.1, Lemma 6.9) and output-feedback existence test (Algorithm 6.2: Xgg,
//! Yg and ρ(Xgg·Yg) < γ², what the thesis times in Fig. 6.7), the output-feedback design
//! at one γ ([`crate::hinf::hinf_output_feedback`]), the whole optimal output-feedback
//! design ([`crate::hinf::optimal_hinf_output_feedback`]), and beside them the
//! brute-force central controller at the same γ on the augmented plant
//! ([`crate::regulator::hinf_output_feedback`], what the thesis times in Fig. 1.6).
//!
//! The single-γ quantities are measured at γ = [`GAMMA_MARGIN`] × the optimum found for
//! that N, where every test passes and so does all its work.

use super::plant::problem;
use super::{
    Clock, FIT_FROM, Log, Options, Table, Timing, exponent_line, format_ratio, format_seconds, measure, scaling_line,
    timing_cell,
};
use crate::error::{Error, Result};
use crate::hinf::{self, PreviewData, Recursion, existence, optimal_hinf_output_feedback, output_feedback_existence};
use crate::preview::PreviewProblem;
use crate::regulator;

/// The single-γ tests run at this multiple of γ_opt (feasible, near the optimum).
pub const GAMMA_MARGIN: f64 = 1.01;

/// Thesis §6.2.2 / Fig. 6.7 (MATLAB, 3.2 GHz Pentium 4, 2008), N = 1000: seconds per
/// output-feedback existence test (Xgg, Yg and the test).
pub const THESIS_EXISTENCE_SECONDS: f64 = 0.459;
/// The same, to compute the controller at one γ.
pub const THESIS_CONTROLLER_SECONDS: f64 = 0.941;
/// Thesis §1.3 / Fig. 1.6: the brute-force output-feedback controller at one γ,
/// extrapolated to N = 1000 (16.5 hours).
pub const THESIS_BRUTE_FORCE_SECONDS: f64 = 16.5 * 3600.0;
/// The N of the thesis' figures.
pub const THESIS_N: usize = 1000;

/// One N of the table.
struct Row {
    n: usize,
    order: usize,
    gamma_opt: f64,
    trials: usize,
    full_information_test: Timing,
    output_feedback_test: Timing,
    design: Timing,
    optimal: Timing,
    brute: Option<std::result::Result<Timing, String>>,
}

/// A rejected level where the test should pass: a benchmark bug, not a user's.
fn rejected(what: &str, gamma: f64, why: impl std::fmt::Display) -> Error {
    Error::numerical(format!("the H∞ benchmark's {what}"), format!("rejected γ = {gamma} above the optimum: {why}"))
}

/// Algorithm 6.1's existence test at `gamma` (the recursion included).
fn full_information_test(data: &PreviewData, gamma: f64) -> Result<()> {
    let mut rec = Recursion::new(&data.parts, data.sizes, gamma);
    existence(data, &mut rec, data.n)?.map(|_| ()).map_err(|why| rejected("full-information test", gamma, why))
}

/// Algorithm 6.2's existence test at `gamma` (the recursion included).
fn output_feedback_test(data: &PreviewData, gamma: f64) -> Result<()> {
    let mut rec = Recursion::new(&data.parts, data.sizes, gamma);
    output_feedback_existence(data, &mut rec, data.n)?
        .map(|_| ())
        .map_err(|why| rejected("output-feedback test", gamma, why))
}

/// The brute-force central controller at `gamma` on the augmented plant.
fn brute_force(pr: &PreviewProblem, gamma: f64) -> Result<()> {
    let p = pr.augmented()?.generalised_plant()?;
    regulator::hinf_output_feedback(&p, gamma)?.map(|_| ()).map_err(|why| rejected("brute force", gamma, why))
}

fn measure_row(n: usize, options: &Options, clock: Clock) -> Result<Row> {
    let pr = problem(n)?;
    let budget = options.budget;
    let mut found = None;
    let optimal = measure(clock, budget, || {
        found = Some(optimal_hinf_output_feedback(&pr)?);
        Ok(())
    })?;
    let found = found.expect("measure calls its closure at least once");
    let gamma = GAMMA_MARGIN * found.design.gamma;
    let data = PreviewData::new(&pr)?;
    let brute =
        (n <= options.brute_max).then(|| measure(clock, budget, || brute_force(&pr, gamma)).map_err(|e| e.to_string()));
    Ok(Row {
        n,
        order: pr.augmented_order(),
        gamma_opt: found.design.gamma,
        trials: found.trials,
        full_information_test: measure(clock, budget, || full_information_test(&data, gamma))?,
        output_feedback_test: measure(clock, budget, || output_feedback_test(&data, gamma))?,
        design: measure(clock, budget, || hinf::hinf_output_feedback(&pr, gamma))?,
        optimal,
        brute,
    })
}

fn cells(row: &Row) -> Vec<String> {
    let (brute, ratio) = match &row.brute {
        None => ("—".into(), "".into()),
        Some(Err(e)) => (format!("failed: {e}"), "".into()),
        Some(Ok(t)) => (timing_cell(t), format_ratio(t.seconds / row.design.seconds)),
    };
    vec![
        row.n.to_string(),
        row.order.to_string(),
        timing_cell(&row.full_information_test),
        timing_cell(&row.output_feedback_test),
        timing_cell(&row.design),
        brute,
        ratio,
        timing_cell(&row.optimal),
        row.trials.to_string(),
        format!("{:.6}", row.gamma_opt),
    ]
}

/// The thesis' MATLAB figures at N = 1000, as a row.
fn thesis_row() -> Vec<String> {
    let mut row = vec![String::new(); 10];
    row[0] = format!("{THESIS_N} (thesis)");
    row[3] = format_seconds(THESIS_EXISTENCE_SECONDS);
    row[4] = format_seconds(THESIS_CONTROLLER_SECONDS);
    row[5] = "16.5 h (extrapolated)".into();
    row[6] = format_ratio(THESIS_BRUTE_FORCE_SECONDS / THESIS_CONTROLLER_SECONDS);
    row
}

/// Measures every N of `options` and returns the table.
pub fn run(options: &Options, clock: Clock, log: Log) -> Result<Table> {
    let mut rows = Vec::new();
    for &n in &options.sizes {
        let row = measure_row(n, options, clock)?;
        log(&format!("H∞ N = {n}: {}", cells(&row).join(" | ")));
        rows.push(row);
    }
    let series = |f: fn(&Row) -> f64| rows.iter().map(|r| (r.n, f(r))).collect::<Vec<_>>();
    let fi_test = series(|r| r.full_information_test.seconds);
    let of_test = series(|r| r.output_feedback_test.seconds);
    let design = series(|r| r.design.seconds);
    let optimal = series(|r| r.optimal.seconds);
    let brute: Vec<(usize, f64)> =
        rows.iter().filter_map(|r| Some((r.n, r.brute.as_ref()?.as_ref().ok()?.seconds))).collect();
    let speed_up = brute
        .iter()
        .filter_map(|&(n, t)| Some(format!("N = {n}: {}", format_ratio(t / super::at(&design, n)?))))
        .collect::<Vec<_>>();
    let thesis = super::at(&of_test, THESIS_N).map(|t| {
        format!(
            "output-feedback existence test at N = {THESIS_N}: {} here, {} in the thesis (Fig. 6.7, MATLAB 2008): {} faster",
            format_seconds(t),
            format_seconds(THESIS_EXISTENCE_SECONDS),
            format_ratio(THESIS_EXISTENCE_SECONDS / t)
        )
    });
    let summary = [
        (!speed_up.is_empty()).then(|| {
            format!(
                "speed-up of the efficient design at one γ over the brute force at the same γ: {}",
                speed_up.join(", ")
            )
        }),
        thesis,
        scaling_line("output-feedback existence test", &of_test, 100, 1000),
        scaling_line("optimal output-feedback design", &optimal, 100, 1000),
        exponent_line("the full-information existence test", &fi_test, FIT_FROM),
        exponent_line("the output-feedback existence test", &of_test, FIT_FROM),
        exponent_line("the design at one γ", &design, FIT_FROM),
        exponent_line("the optimal output-feedback design", &optimal, FIT_FROM),
        exponent_line("the brute force", &brute, 30),
    ];
    let mut table_rows: Vec<Vec<String>> = rows.iter().map(cells).collect();
    table_rows.push(thesis_row());
    Ok(Table {
        title: format!(
            "H∞ output-feedback preview synthesis (thesis §6.2–6.3, Alg. 6.1–6.2) against N: §1.3 plant, ng = 4, lr = 3; \
             single-γ columns at γ = {GAMMA_MARGIN}·γ_opt; {}",
            options.time.describe()
        ),
        headers: [
            "N",
            "augmented order",
            "FI existence test",
            "OF existence test",
            "OF design at one γ",
            "brute force at one γ",
            "speed-up",
            "optimal OF design",
            "γ trials",
            "γ_opt",
        ]
        .map(String::from)
        .to_vec(),
        rows: table_rows,
        summary: summary.into_iter().flatten().collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every quantity runs at N = 10, the brute force accepts the efficient γ, and the
    /// thesis row closes the table.
    #[test]
    fn a_smoke_run_passes_every_test() {
        let origin = std::time::Instant::now();
        let clock = move || origin.elapsed().as_secs_f64();
        let table = run(&Options::smoke(), &clock, &mut |_| {}).unwrap();
        assert_eq!(table.rows.len(), 2);
        assert!(!table.rows[0][5].starts_with("failed"), "{}", table.rows[0][5]);
        assert!(table.rows[1][0].contains("thesis"));
        let gamma: f64 = table.rows[0][9].parse().unwrap();
        assert!(gamma > 0.0);
    }
}
