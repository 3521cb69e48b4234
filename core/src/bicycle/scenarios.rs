//! The closed-loop bicycle manoeuvres of §9.9.4 (Figs. 9.9–9.11): a path, the time
//! plan of §9.9.2, the gain-scheduled FI preview tracker of §9.7–§9.9.3 and the
//! simulation model of [`super::Bicycle`], started at v_max with zero roll.
//!
//! On the multibody bicycle with relaxed tyres and the weights of
//! [`TrackingWeights::bicycle`], the chicane and the rising-and-falling curvature stay
//! within 13 mm of the path and φ_max + 2° of roll; the tight chicane (φ_max = 30°, 5 m
//! bends) is lost in its first bend, and the thesis' printed weights read in SI lose all
//! three (docs/bicycle.md).

use super::nonlinear::Bicycle;
use super::tyres::index;
use crate::error::{Error, Result};
use crate::vehicle::VehicleModel;
use crate::vehicle::design::GainSchedule;
use crate::vehicle::linearise::TrackingWeights;
use crate::vehicle::path_plan::{Limits, PathBuilder, TimePlan, plan};
use crate::vehicle::simulate::{Recording, simulate};
use crate::vehicle::tracker::{PreviewTracker, YawReference};
use serde::Serialize;
use std::f64::consts::PI;

/// Path sample spacing (m).
const PATH_STEP: f64 = 0.1;
/// RK4 steps per control sample: 2 ms at Ts = 0.02 s.
const SUBSTEPS: usize = 10;

/// The scenario names, for the command line and its errors.
pub const NAMES: [&str; 3] = ["bicycle-chicane", "bicycle-curvature", "bicycle-tight-chicane"];

/// A manoeuvre: a path and its planning limits.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    pub name: &'static str,
    pub description: &'static str,
    pub path: Vec<nalgebra::Vector2<f64>>,
    /// φ_max in degrees, as the scenario states it.
    pub roll_limit_deg: f64,
    pub limits: Limits,
}

/// The scenario called `name` (one of [`NAMES`]).
pub fn scenario(name: &str) -> Result<Scenario> {
    let chicane =
        |radius: f64| PathBuilder::new(PATH_STEP).straight(25.0).arc(radius, PI).arc(radius, -PI).straight(40.0).points;
    match name {
        "bicycle-chicane" => Ok(Scenario {
            name: "bicycle-chicane",
            description: "Fig. 9.9: a straight, two semicircular bends of radius 10 m in opposite directions, a straight; φ_max = 20°",
            path: chicane(10.0),
            roll_limit_deg: 20.0,
            limits: Limits::thesis(20.0),
        }),
        "bicycle-curvature" => Ok(Scenario {
            name: "bicycle-curvature",
            description: "Fig. 9.10: a 30 m bend whose curvature rises to 0.15 1/m and falls again (κ = 0.15 sin²(πs/30)); φ_max = 20°",
            path: PathBuilder::new(PATH_STEP)
                .straight(25.0)
                .curve(30.0, |s| 0.15 * (PI * s / 30.0).sin().powi(2))
                .straight(40.0)
                .points,
            roll_limit_deg: 20.0,
            limits: Limits::thesis(20.0),
        }),
        "bicycle-tight-chicane" => Ok(Scenario {
            name: "bicycle-tight-chicane",
            description: "Fig. 9.11: the chicane with the peak curvature doubled (radius 5 m); φ_max = 30°",
            path: chicane(5.0),
            roll_limit_deg: 30.0,
            limits: Limits::thesis(30.0),
        }),
        other => Err(Error::input(
            "scenario",
            format!("\"{other}\" is not a bicycle scenario"),
            format!("use one of {}", NAMES.join(", ")),
        )),
    }
}

/// The headline numbers of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    /// The simulation model: the multibody bicycle with relaxed tyres of [`super::Bicycle`].
    pub model: &'static str,
    pub max_tracking_error_m: f64,
    pub rms_tracking_error_m: f64,
    pub max_roll_deg: f64,
    pub roll_limit_deg: f64,
    /// When the time plan reaches the end of the path (the bicycle follows it within
    /// the tracking error).
    pub finish_time_s: f64,
    /// The lowest planned and simulated forward speeds, and the simulated final speed.
    pub min_planned_speed: f64,
    pub min_speed: f64,
    pub final_speed: f64,
    /// max_k ρ(A_g + B_2g F_g) over the schedule's design points.
    pub worst_design_radius: f64,
    /// The largest drive torque |T_d| the controller applied (N m).
    pub max_drive_torque_nm: f64,
    /// The largest steer torque |T_δ| (N m).
    pub max_steer_torque_nm: f64,
    /// The largest lean (roll) torque |T_φ| (N m).
    pub max_lean_torque_nm: f64,
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct ScenarioRun {
    pub scenario: Scenario,
    pub plan: TimePlan,
    pub closed_loop: Recording,
    pub metrics: Metrics,
}

/// Runs `scenario` with a given schedule (shared between runs to design once).
pub fn run_with(scenario: Scenario, bike: &Bicycle, schedule: &GainSchedule, yaw: YawReference) -> Result<ScenarioRun> {
    let time_plan = plan(&scenario.path, &scenario.limits)?;
    let ts = schedule.ts;
    let samples = (time_plan.duration() / ts).ceil() as usize + 1;
    let reference = time_plan.sample(ts, samples + schedule.preview);
    let mut tracker = PreviewTracker::new(schedule.clone(), yaw, &reference[..schedule.preview])?;
    let start = bike.straight_trim(scenario.limits.v_max)?.x_b;
    let closed_loop = simulate(bike, &mut tracker, &reference, (&start, 0.0, reference[0]), samples, SUBSTEPS)?;
    let metrics = metrics(&scenario, &time_plan, &closed_loop, schedule);
    Ok(ScenarioRun { scenario, plan: time_plan, closed_loop, metrics })
}

/// Runs the scenario called `name` with the thesis' bicycle and schedule, ψ̄ measured.
pub fn run_named(name: &str) -> Result<ScenarioRun> {
    let scenario = scenario(name)?;
    let bike = Bicycle::thesis();
    let schedule = GainSchedule::thesis(&bike, &TrackingWeights::bicycle())?;
    run_with(scenario, &bike, &schedule, YawReference::Measured)
}

fn metrics(scenario: &Scenario, time_plan: &TimePlan, cl: &Recording, schedule: &GainSchedule) -> Metrics {
    let errors = cl.tracking_errors();
    let speeds: Vec<f64> = cl.x_b.iter().map(|x| x[index::FORWARD_SPEED]).collect();
    let largest = |input: usize| cl.u.iter().map(|u| u[input].abs()).fold(0.0, f64::max);
    Metrics {
        model: "nonlinear-multibody",
        max_tracking_error_m: errors.iter().copied().fold(0.0, f64::max),
        rms_tracking_error_m: (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt(),
        max_roll_deg: cl.x_b.iter().map(|x| x[index::ROLL].abs()).fold(0.0, f64::max).to_degrees(),
        roll_limit_deg: scenario.roll_limit_deg,
        finish_time_s: time_plan.duration(),
        min_planned_speed: time_plan.speed.iter().copied().fold(f64::INFINITY, f64::min),
        min_speed: speeds.iter().copied().fold(f64::INFINITY, f64::min),
        final_speed: speeds[speeds.len() - 1],
        worst_design_radius: schedule.points.iter().map(|p| p.closed_loop_radius).fold(0.0, f64::max),
        max_drive_torque_nm: largest(0),
        max_steer_torque_nm: largest(1),
        max_lean_torque_nm: largest(2),
    }
}

/// A number rounded to 1e-4 for the preset's plotted series (the design keeps full
/// precision).
fn round(v: f64) -> f64 {
    (v * 1e4).round() / 1e4
}

/// The page's menu label of scenario `name`: "bicycle-chicane" → "Bicycle chicane".
fn title(name: &str) -> String {
    let words = name.replace('-', " ");
    let mut chars = words.chars();
    chars.next().map(|first| first.to_uppercase().chain(chars).collect()).unwrap_or_default()
}

/// The previews N of the preset's step-response chart: none, 2 s and the design's 6 s.
pub const PRESET_STEPS: [usize; 3] = [0, 100, 300];

/// The page's walkthrough of the chicane preset: what to try and what to look for.
const WALKTHROUGH: [&str; 4] = [
    "Fig. 9.9: a straight, two semicircular bends of radius 10 m in opposite directions, and a straight, tracked by the gain-scheduled full-information H2 preview controller (N = 300 samples, 6 s at Ts = 0.02 s).",
    "Press Play: the recorded run of the nonlinear multibody bicycle with relaxed tyres, seen from above, with its roll and steer angles.",
    "Watch the steer ahead of each bend: with 6 s of preview the controller starts the manoeuvre before the bend arrives.",
    "`preview scenario bicycle-chicane` prints the same run's numbers (docs/bicycle.md).",
];

/// The page preset of a run (`www/presets/<name>.json`): `{name, description, design,
/// steps, recording, walkthrough}` (the walkthrough: [`WALKTHROUGH`]). `design` is the `preview synth` design (docs/cli.md) for Σt at the design
/// point nearest 6 m/s (full information, N = 300); `steps` lists the previews of the
/// page's step-response chart ([`PRESET_STEPS`]); `recording` (`"kind": "bicycle"`)
/// holds the planned path (every 0.5 m, with its planned speed) and the closed-loop run
/// at Ts (x, y, ψ, roll, steer, speed, and the reference point), which the page plays
/// back as an animated top view. There is no `simulation` block: the run is of the
/// nonlinear model under the whole gain schedule, not of the linear design.
pub fn preset(run: &ScenarioRun, schedule: &GainSchedule) -> Result<serde_json::Value> {
    let point = schedule
        .points
        .iter()
        .min_by(|a, b| (a.speed - 6.0).abs().total_cmp(&(b.speed - 6.0).abs()))
        .expect("a schedule has points");
    let problem = point.sigma.preview_problem(&schedule.weights, schedule.preview)?;
    let rows = |m: &crate::linalg::Matrix| crate::linalg::to_rows(m.as_ref());
    let g = &problem.g;
    let design = serde_json::json!({
        "Ts": schedule.ts,
        "plant": { "A": rows(&g.a), "B": rows(&g.b), "C": rows(&g.c), "D": rows(&g.d),
                   "inputs": {"r": 2, "w": 0, "u": 3}, "outputs": {"z": 5, "y": 0} },
        "preview": schedule.preview,
        "norm": "h2",
        "information": "full",
        "method": "efficient",
    });
    let stride = 5;
    let plan_points: Vec<usize> = (0..run.plan.points.len()).step_by(stride).collect();
    let cl = &run.closed_loop;
    let series = |f: &dyn Fn(usize) -> f64| (0..cl.t.len()).map(|k| round(f(k))).collect::<Vec<_>>();
    let recording = serde_json::json!({
        "kind": "bicycle",
        "ts": schedule.ts,
        "duration_s": round(cl.t[cl.t.len() - 1]),
        "metrics": run.metrics,
        "plan": {
            "x": plan_points.iter().map(|&i| round(run.plan.points[i].x)).collect::<Vec<_>>(),
            "y": plan_points.iter().map(|&i| round(run.plan.points[i].y)).collect::<Vec<_>>(),
            "speed": plan_points.iter().map(|&i| round(run.plan.speed[i])).collect::<Vec<_>>(),
        },
        "trajectory": {
            "t": series(&|k| cl.t[k]),
            "x": series(&|k| cl.p[k].x),
            "y": series(&|k| cl.p[k].y),
            "psi": series(&|k| cl.psi[k]),
            "roll": series(&|k| cl.x_b[k][index::ROLL]),
            "steer": series(&|k| cl.x_b[k][index::STEER]),
            "speed": series(&|k| cl.x_b[k][index::FORWARD_SPEED]),
            "reference_x": series(&|k| cl.reference[k].x),
            "reference_y": series(&|k| cl.reference[k].y),
        },
    });
    Ok(serde_json::json!({
        "name": title(run.scenario.name),
        "description": format!("{} — gain-scheduled full-information H2 preview tracking (thesis §9.7–§9.9, N = 300, Ts = 0.02 s) of the nonlinear multibody bicycle with relaxed tyres", run.scenario.description),
        "design": design,
        "steps": PRESET_STEPS,
        "recording": recording,
        "walkthrough": WALKTHROUGH,
    }))
}
