//! The closed-loop manoeuvres of Figs. 9.9–9.11: the gain-scheduled FI preview tracker
//! on the simulation bicycle, started at v_max with zero roll; and the page preset's design.

use preview_core::bicycle::Bicycle;
use preview_core::bicycle::index;
use preview_core::bicycle::scenarios::{ScenarioRun, run_with, scenario};
use preview_core::presets::Preset;
use preview_core::vehicle::design::GainSchedule;
use preview_core::vehicle::linearise::TrackingWeights;
use preview_core::vehicle::tracker::YawReference;

fn schedule(bike: &Bicycle) -> GainSchedule {
    GainSchedule::thesis(bike, &TrackingWeights::bicycle()).unwrap()
}

/// The simulated speed stays within `tol` of the planned speed at the same time.
fn follows_speed_plan(run: &ScenarioRun, tol: f64) -> f64 {
    let cl = &run.closed_loop;
    let worst = (0..cl.t.len())
        .map(|k| (cl.x_b[k][index::FORWARD_SPEED] - run.plan.speed_at(cl.t[k])).abs())
        .fold(0.0, f64::max);
    assert!(worst < tol, "{}: speed off the plan by {worst}", run.scenario.name);
    worst
}

/// Runs the named scenarios with `weights` and ψ̄ chosen by `yaw`.
fn run_all(names: &[&str], weights: &TrackingWeights, yaw: YawReference) -> Vec<ScenarioRun> {
    let bike = Bicycle::thesis();
    let schedule = GainSchedule::thesis(&bike, weights).unwrap();
    names.iter().map(|name| run_with(scenario(name).unwrap(), &bike, &schedule, yaw).unwrap()).collect()
}

/// Centimetre tracking, roll within φ_max + `roll_excess` degrees, the speed braking
/// into the corners and back to v_max.
fn assert_within_limits(run: &ScenarioRun, speed_tolerance: f64, roll_excess: f64) {
    let (name, m) = (run.scenario.name, &run.metrics);
    let speed_error = follows_speed_plan(run, speed_tolerance);
    println!("{name}: {m:?}, worst speed error {speed_error:.3} m/s");
    assert_eq!(m.model, "nonlinear-multibody");
    assert!(m.max_tracking_error_m < 0.02, "{name}: {m:?}");
    assert!(m.rms_tracking_error_m < 0.005, "{name}: {m:?}");
    assert!(m.max_roll_deg < m.roll_limit_deg + roll_excess, "{name}: {m:?}");
    // Braking into the corners (the roll limit binds: √(c g tan φ_max) < v_max) and
    // accelerating out of them back to v_max.
    assert!(
        m.min_planned_speed < 0.6 * 10.0 && (m.min_speed - m.min_planned_speed).abs() < speed_tolerance,
        "{name}: {m:?}"
    );
    assert!(m.final_speed > 9.8, "{name}: {m:?}");
    assert!(m.worst_design_radius < 1.0);
}

#[test]
fn bicycle_scenarios_track_within_limits_and_brake_into_corners() {
    // The planner limits the roll of the upright designs' model (bicycle::design_lean),
    // which the loop holds in a steady bend: round the chicane's bends it settles 0.25°
    // above it (the H2 optimum's trade of input against error), so 20.2° against 20°.
    // On the rising-and-falling curvature the roll lags the plan's and overshoots it by
    // 1° after the peak curvature (21.0°; docs/bicycle.md).
    let runs = run_all(&["bicycle-chicane", "bicycle-curvature"], &TrackingWeights::bicycle(), YawReference::Measured);
    assert_within_limits(&runs[0], 0.3, 0.5);
    assert_within_limits(&runs[1], 0.3, 1.2);
}

#[test]
fn bicycle_tight_chicane_is_lost_on_the_multibody_model() {
    // At φ_max = 30° round 5 m bends the controller, designed about upright straight
    // running, does not hold the multibody bicycle (it held the earlier partly
    // linearised model): it holds the first bend at 28.4° and falls as it rolls out of
    // it towards the second, driving the roll down with lean torque while the steer
    // stays in the turn (docs/bicycle.md; planned with φ_max = 20° the same path is
    // held, 25° is already lost). This test fails once a design holds it.
    let bike = Bicycle::thesis();
    let schedule = schedule(&bike);
    let lost = run_with(scenario("bicycle-tight-chicane").unwrap(), &bike, &schedule, YawReference::Measured);
    match lost {
        Ok(run) => panic!("the tight chicane is held now: {:?} — update docs/bicycle.md and this test", run.metrics),
        Err(e) => assert!(e.to_string().contains("fell over"), "{e}"),
    }
}

#[test]
fn bicycle_printed_weights_in_metres_give_up_speed_tracking() {
    // With W2 = diag(30, 0.2, 1.5) against W1 = 100 per metre the optimum lets the
    // bicycle fall metres behind the plan rather than spend drive torque; the manoeuvre
    // is then lost in the first bend.
    let bike = Bicycle::thesis();
    let printed = GainSchedule::thesis(&bike, &TrackingWeights::thesis_printed()).unwrap();
    match run_with(scenario("bicycle-chicane").unwrap(), &bike, &printed, YawReference::Measured) {
        Ok(run) => assert!(run.metrics.max_tracking_error_m > 1.0, "{:?}", run.metrics),
        Err(e) => {
            println!("{e}");
            assert!(e.to_string().contains("diverged"), "{e}")
        }
    }
}

const PRESET: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../www/presets/bicycle-chicane.json");

/// The page preset's design block is a valid `preview synth` input whose H2 norm is the
/// schedule's at 6 m/s (the presets test keeps the file current).
#[test]
fn bicycle_chicane_preset_designs_the_schedule_point() {
    let schedule = schedule(&Bicycle::thesis());
    let preset = Preset::from_json(&std::fs::read_to_string(PRESET).expect("the committed preset")).unwrap();
    let design = preview_core::design::Design::from_value(&preset.design).unwrap();
    let norm = preview_core::design::synthesise(&design, &|| 0.0).unwrap().closed_loop_norm;
    let six = schedule.points.iter().find(|p| p.speed == 6.0).unwrap();
    assert!((norm - six.norm).abs() < 1e-9 * six.norm, "{norm} vs {}", six.norm);
}
