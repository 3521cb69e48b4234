//! The rig benchmark: the runnable low-order controllers of the §10.2 force
//! control and the §10.3 pre-processor ([`ControllerRuntime::step`], Fig. 4.1) against
//! the rig's 1 ms sample (1 kHz, §10.1.6), their synthesis time, and the time of a whole
//! closed-loop run over the 90 s standard test data (90 000 samples of rig and
//! controller: [`force_run`], [`rotary_run`]). `--only rig`.

use super::{Clock, Log, Options, Table, Timing, format_seconds, measure, timing_cell};
use crate::error::Result;
use crate::h2::PreviewController;
use crate::rig::{
    ForceControl, HeldData, RigDesign, RigModel, SAMPLE_TIME, TestData, force_control, force_run, preprocessor,
    rotary_run, run_length,
};

/// One design of the table.
struct Row {
    order: usize,
    preview: usize,
    synthesis: Timing,
    step: Timing,
    run: Timing,
    steps: usize,
}

/// The controller's inputs `[y; r(k)]` at sample `k` of the test data.
type Inputs<'a> = &'a dyn Fn(&HeldData, usize) -> Vec<f64>;

/// Time per [`ControllerRuntime::step`](crate::h2::ControllerRuntime::step): each timed
/// call runs the whole test data from rest, on inputs made beforehand.
fn step_time(k: &PreviewController, data: &HeldData, inputs: Inputs, clock: Clock, budget: f64) -> Result<Timing> {
    let steps = run_length(data, k.preview)?;
    let q = k.measurements;
    let samples: Vec<Vec<f64>> = (0..steps).map(|i| inputs(data, i)).collect();
    let mut runtime = k.runtime();
    let mut u = vec![0.0; k.c.nrows()];
    let t = measure(clock, budget, || {
        runtime.reset();
        for v in &samples {
            runtime.step(&v[..q], &v[q..], &mut u)?;
        }
        Ok(u[0])
    })?;
    Ok(t.per(steps))
}

/// Synthesis, step and whole-run times of one design; `run` is its closed-loop run.
fn measure_row(
    setup: &RigDesign,
    inputs: Inputs,
    run: &dyn Fn(&PreviewController, &HeldData) -> Result<()>,
    options: &Options,
    clock: Clock,
) -> Result<Row> {
    let synthesis = measure(clock, options.budget, || setup.synthesise())?;
    let k = setup.synthesise()?.controller;
    let data = TestData::standard().held(SAMPLE_TIME, k.preview);
    let steps = run_length(&data, k.preview)?;
    let step = step_time(&k, &data, inputs, clock, options.budget)?;
    let run = measure(clock, options.budget, || run(&k, &data))?;
    Ok(Row { order: k.order(), preview: k.preview, synthesis, step, run, steps })
}

/// `seconds` as a percentage of the 1 ms sample.
fn of_budget(seconds: f64) -> String {
    format!("{:.3} %", 100.0 * seconds / SAMPLE_TIME)
}

fn cells(name: &str, row: &Row) -> Vec<String> {
    let per_step = row.run.seconds / row.steps as f64;
    vec![
        name.to_string(),
        row.order.to_string(),
        row.preview.to_string(),
        timing_cell(&row.synthesis),
        format_seconds(row.step.seconds),
        of_budget(row.step.seconds),
        timing_cell(&row.run),
        format_seconds(per_step),
        of_budget(per_step),
    ]
}

/// Measures both rig designs and returns the table.
pub fn run(options: &Options, clock: Clock, log: Log) -> Result<Table> {
    let model = RigModel::thesis();
    let force_gc = force_control::force_closed_loop()?;
    let rotary_gc = preprocessor::rotary_closed_loop()?;
    // y of Table 10.4 [xl, xr, Ftl, Ftr, θd] (positions at rest, forces as demanded), then
    // the force demands N samples ahead.
    let force_inputs = |d: &HeldData, i: usize| {
        let ahead = i + force_control::PREVIEW;
        vec![0.0, 0.0, d.left_force[i], d.right_force[i], d.steering_rad[i], d.left_force[ahead], d.right_force[ahead]]
    };
    let rotary_inputs = |d: &HeldData, i: usize| vec![d.steering_rad[i + preprocessor::PREVIEW]];
    let force_loop = |k: &PreviewController, d: &HeldData| {
        force_run(&force_gc, &model, d, ForceControl::Preview(k), None).map(|_| ())
    };
    let rotary_loop = |k: &PreviewController, d: &HeldData| rotary_run(&rotary_gc, &model, d, Some(k)).map(|_| ());
    // A design that does not synthesise on this target is a row saying why.
    let rows = [
        ("force control (§10.2)", measure_row(&force_control::design()?, &force_inputs, &force_loop, options, clock)),
        ("pre-processor (§10.3)", measure_row(&preprocessor::design()?, &rotary_inputs, &rotary_loop, options, clock)),
    ];
    let rows: Vec<Vec<String>> = rows
        .into_iter()
        .map(|(name, row)| match row {
            Ok(row) => cells(name, &row),
            Err(e) => vec![name.to_string(), format!("failed: {e}")],
        })
        .collect();
    for row in &rows {
        log(&format!("rig {}", row.join(" | ")));
    }
    Ok(Table {
        title: format!(
            "Rig controllers (thesis ch. 10) against the 1 ms sample: H2 preview designs at N = 25, standard test data; {}",
            options.time.describe()
        ),
        headers: [
            "design",
            "controller order",
            "N",
            "synthesis",
            "controller step",
            "of 1 ms",
            "90 s run (rig + controller)",
            "run per step",
            "of 1 ms",
        ]
        .map(String::from)
        .to_vec(),
        rows,
        summary: vec![
            "controller step: ControllerRuntime::step (Fig. 4.1) over the 90 000 samples of the test data from rest"
                .to_string(),
            "90 s run: force_run / rotary_run, the rig's closed loop Gc (nalgebra) and the controller, 90 000 steps"
                .to_string(),
        ],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both designs are measured: the orders and N of the §10.2 and §10.3 controllers,
    /// and a run covering the 90 000 samples.
    #[test]
    fn a_smoke_run_measures_both_designs() {
        let origin = std::time::Instant::now();
        let clock = move || origin.elapsed().as_secs_f64();
        let mut lines = Vec::new();
        let table =
            run(&Options { budget: 0.0, ..Options::smoke() }, &clock, &mut |l| lines.push(l.to_string())).unwrap();
        assert_eq!((table.rows.len(), lines.len()), (2, 2));
        assert_eq!(table.rows[0][2], "25");
        assert_eq!(table.rows[1][2], "25");
        assert!(table.rows.iter().all(|r| r.len() == 9), "{:?}", table.rows);
        assert!(table.rows.iter().all(|r| r[5].ends_with(" %")));
    }
}
