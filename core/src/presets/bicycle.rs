//! The bicycle's page preset, `bicycle-chicane.json` (thesis §9.9.4, Fig. 9.9): the
//! design at the schedule point nearest 6 m/s and the recorded run of the nonlinear
//! multibody bicycle under the whole gain schedule.

use super::bicycle_run::{BicycleRun, PlannedPath, Trajectory};
use super::format::{Preset, RecordedRun};
use crate::bicycle::index;
use crate::bicycle::scenarios::{ScenarioRun, run_named};
use crate::error::Result;
use crate::linalg::{Matrix, to_rows};
use crate::vehicle::design::GainSchedule;
use serde_json::json;

/// The scenario the preset records.
const SCENARIO: &str = "bicycle-chicane";

/// The previews N of the preset's step-response chart: none, 2 s and the design's 6 s.
const STEPS: [usize; 3] = [0, 100, 300];

/// Every how many planned points the preset keeps one.
const PLAN_STRIDE: usize = 5;

/// The page's walkthrough of the chicane preset: what to try and what to look for.
const WALKTHROUGH: [&str; 4] = [
    "Fig. 9.9: a straight, two semicircular bends of radius 10 m in opposite directions, and a straight, tracked by the gain-scheduled full-information H2 preview controller (N = 300 samples, 6 s at Ts = 0.02 s).",
    "Press Play: the recorded run of the nonlinear multibody bicycle with relaxed tyres, seen from above, with its roll and steer angles.",
    "Watch the steer ahead of each bend: with 6 s of preview the controller starts the manoeuvre before the bend arrives.",
    "`preview scenario bicycle-chicane` prints the same run's numbers (docs/bicycle.md).",
];

/// The chicane preset (file name, preset), from a fresh run of the thesis' bicycle.
pub fn preset() -> Result<(&'static str, Preset)> {
    let (run, schedule) = run_named(SCENARIO)?;
    let preset = Preset {
        name: title(run.scenario.name),
        description: format!(
            "{} — gain-scheduled full-information H2 preview tracking (thesis §9.7–§9.9, N = 300, Ts = 0.02 s) of the nonlinear multibody bicycle with relaxed tyres",
            run.scenario.description
        ),
        design: design(&schedule)?,
        steps: STEPS.to_vec(),
        simulation: None,
        recording: Some(RecordedRun::Bicycle(recording(&run, schedule.ts))),
        walkthrough: WALKTHROUGH.iter().map(|line| line.to_string()).collect(),
        runs: None,
    };
    Ok(("bicycle-chicane.json", preset))
}

/// The `preview synth` design (docs/cli.md) for Σt at the schedule point nearest 6 m/s:
/// full information, N = the schedule's preview.
fn design(schedule: &GainSchedule) -> Result<serde_json::Value> {
    let point = schedule
        .points
        .iter()
        .min_by(|a, b| (a.speed - 6.0).abs().total_cmp(&(b.speed - 6.0).abs()))
        .expect("a schedule has points");
    let problem = point.sigma.preview_problem(&schedule.weights, schedule.preview)?;
    let rows = |m: &Matrix| to_rows(m.as_ref());
    let g = &problem.g;
    Ok(json!({
        "Ts": schedule.ts,
        "plant": { "A": rows(&g.a), "B": rows(&g.b), "C": rows(&g.c), "D": rows(&g.d),
                   "inputs": {"r": 2, "w": 0, "u": 3}, "outputs": {"z": 5, "y": 0} },
        "preview": schedule.preview,
        "norm": "h2",
        "information": "full",
        "method": "efficient",
    }))
}

/// The planned path (every [`PLAN_STRIDE`]-th point, with its planned speed) and the
/// closed-loop run at `ts`, rounded to 1e-4 for plotting.
fn recording(run: &ScenarioRun, ts: f64) -> BicycleRun {
    let points: Vec<usize> = (0..run.plan.points.len()).step_by(PLAN_STRIDE).collect();
    let planned = |f: &dyn Fn(usize) -> f64| points.iter().map(|&i| round(f(i))).collect::<Vec<_>>();
    let cl = &run.closed_loop;
    let series = |f: &dyn Fn(usize) -> f64| (0..cl.t.len()).map(|k| round(f(k))).collect::<Vec<_>>();
    BicycleRun {
        ts,
        duration_s: round(cl.t[cl.t.len() - 1]),
        metrics: run.metrics.clone(),
        plan: PlannedPath {
            x: planned(&|i| run.plan.points[i].x),
            y: planned(&|i| run.plan.points[i].y),
            speed: planned(&|i| run.plan.speed[i]),
        },
        trajectory: Trajectory {
            t: series(&|k| cl.t[k]),
            x: series(&|k| cl.p[k].x),
            y: series(&|k| cl.p[k].y),
            psi: series(&|k| cl.psi[k]),
            roll: series(&|k| cl.x_b[k][index::ROLL]),
            steer: series(&|k| cl.x_b[k][index::STEER]),
            speed: series(&|k| cl.x_b[k][index::FORWARD_SPEED]),
            reference_x: series(&|k| cl.reference[k].x),
            reference_y: series(&|k| cl.reference[k].y),
        },
    }
}

/// A number rounded to 1e-4 for the preset's plotted series (the design keeps full
/// precision); adding 0 turns a rounded −0 into 0.
fn round(v: f64) -> f64 {
    (v * 1e4).round() / 1e4 + 0.0
}

/// The page's menu label of scenario `name`: "bicycle-chicane" → "Bicycle chicane".
fn title(name: &str) -> String {
    let words = name.replace('-', " ");
    let mut chars = words.chars();
    chars.next().map(|first| first.to_uppercase().chain(chars).collect()).unwrap_or_default()
}
