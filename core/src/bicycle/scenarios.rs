//! The closed-loop bicycle manoeuvres of §9.9.4 (Figs. 9.9–9.11): a path, the time
//! plan of §9.9.2, the gain-scheduled FI preview tracker of §9.7–§9.9.3 and the
//! simulation model of [`super::Bicycle`], started at v_max with zero roll.
//!
//! The plan limits the roll through the upright designs' own steady-turn relation
//! φ = c(v) v² κ / g ([`super::design_lean`]), which the loop holds in a bend, rather
//! than the pendulum's tan φ. On the multibody bicycle with relaxed tyres and the
//! weights of [`TrackingWeights::bicycle`], the chicane is tracked within 13 mm and
//! 20.2° of roll (φ_max = 20°), the rising-and-falling curvature within 6 mm and 21.0°;
//! the tight chicane (φ_max = 30°, 5 m bends) is lost at the end of its first bend, and
//! the thesis' printed weights read in SI lose all three (docs/bicycle.md).

use super::design_lean::DesignLean;
use super::nonlinear::Bicycle;
use super::tyres::index;
use crate::error::{Error, Result};
use crate::vehicle::VehicleModel;
use crate::vehicle::design::GainSchedule;
use crate::vehicle::linearise::TrackingWeights;
use crate::vehicle::path_plan::{Limits, PathBuilder, TimePlan, plan_with};
use crate::vehicle::simulate::{Recording, simulate};
use crate::vehicle::tracker::{PreviewTracker, YawReference};
use serde::{Deserialize, Serialize};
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Metrics {
    /// The simulation model: the multibody bicycle with relaxed tyres of [`super::Bicycle`].
    pub model: String,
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
    let speeds: Vec<f64> = schedule.points.iter().map(|p| p.speed).collect();
    let lean = DesignLean::new(bike, &speeds)?;
    let roll_max = scenario.limits.roll_max;
    let time_plan = plan_with(&scenario.path, &scenario.limits, &|radius| lean.turn_speed(radius, roll_max))?;
    let ts = schedule.ts;
    let samples = (time_plan.duration() / ts).ceil() as usize + 1;
    let reference = time_plan.sample(ts, samples + schedule.preview);
    let mut tracker = PreviewTracker::new(schedule.clone(), yaw, &reference[..schedule.preview])?;
    let start = bike.straight_trim(scenario.limits.v_max)?.x_b;
    let closed_loop = simulate(bike, &mut tracker, &reference, (&start, 0.0, reference[0]), samples, SUBSTEPS)?;
    let metrics = metrics(&scenario, &time_plan, &closed_loop, schedule);
    Ok(ScenarioRun { scenario, plan: time_plan, closed_loop, metrics })
}

/// Runs the scenario called `name` with the thesis' bicycle and schedule, ψ̄ measured;
/// the run and the schedule it ran under.
pub fn run_named(name: &str) -> Result<(ScenarioRun, GainSchedule)> {
    let scenario = scenario(name)?;
    let bike = Bicycle::thesis();
    let schedule = GainSchedule::thesis(&bike, &TrackingWeights::bicycle())?;
    Ok((run_with(scenario, &bike, &schedule, YawReference::Measured)?, schedule))
}

fn metrics(scenario: &Scenario, time_plan: &TimePlan, cl: &Recording, schedule: &GainSchedule) -> Metrics {
    let errors = cl.tracking_errors();
    let speeds: Vec<f64> = cl.x_b.iter().map(|x| x[index::FORWARD_SPEED]).collect();
    let largest = |input: usize| cl.u.iter().map(|u| u[input].abs()).fold(0.0, f64::max);
    Metrics {
        model: "nonlinear-multibody".into(),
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
