//! Steady turns of the relaxed-tyre multibody bicycle and of its linearisation about
//! upright running, against the point-mass pendulum tan φ = v² κ / g (eq. 9.21) the
//! planner of §9.9.2 prints.

use preview_core::bicycle::design_lean::{DesignLean, lean_per_curvature};
use preview_core::bicycle::steady_turn::{Given, SteadyTurn, speed_at_roll, steady_turn};
use preview_core::bicycle::{Bicycle, index};

fn roll_deg(t: &SteadyTurn) -> f64 {
    t.x_b[index::ROLL].to_degrees()
}

fn pendulum_deg(speed: f64, curvature: f64) -> f64 {
    (speed * speed * curvature / 9.81).atan().to_degrees()
}

#[test]
fn bicycle_steady_turn_is_an_equilibrium_of_the_model() {
    let bike = Bicycle::thesis();
    let turn = steady_turn(&bike, [Given::Speed(6.0), Given::Curvature(0.1)], None).unwrap();
    let rates = bike.derivative_static(&turn.x_b, &turn.u).unwrap();
    println!("{turn:?}\nẋ_b = {rates:?}");
    for i in [index::STEER_RATE, index::ROLL_RATE, index::FORWARD_SPEED, index::LATERAL_SPEED, index::YAW_RATE] {
        assert!(rates[i].abs() < 1e-9, "ẋ_b[{i}] = {}", rates[i]);
    }
    assert!(rates[index::REAR_FORCE].abs() < 1e-6 && rates[index::FRONT_FORCE].abs() < 1e-6, "{rates:?}");
    assert!((turn.curvature - 0.1).abs() < 1e-12);
    assert_eq!(turn.u[2], 0.0, "no lean torque in a steady turn");
    // Steering into the turn with a small steer torque (N m), and the same turn mirrored.
    assert!(turn.x_b[index::STEER] > 0.0 && turn.u[1].abs() < 1.0, "{turn:?}");
    let left = steady_turn(&bike, [Given::Speed(6.0), Given::Curvature(-0.1)], None).unwrap();
    assert!((left.x_b[index::ROLL] + turn.x_b[index::ROLL]).abs() < 1e-9);
}

#[test]
fn bicycle_steady_turn_lean_is_the_pendulum_at_small_lean_and_below_it_at_20_degrees() {
    let bike = Bicycle::thesis();
    // At 0.7° of lean the model and the pendulum agree to 0.3 %.
    let gentle = steady_turn(&bike, [Given::Speed(5.0), Given::Curvature(0.005)], None).unwrap();
    let (model, pendulum) = (roll_deg(&gentle), pendulum_deg(5.0, 0.005));
    println!("v = 5 m/s, κ = 0.005 1/m: model {model:.4}°, pendulum {pendulum:.4}°");
    assert!((model / pendulum - 1.0).abs() < 3e-3, "{model} vs {pendulum}");
    // Round the chicane's 10 m bends at the pendulum's 20° speed the model leans 19.5°:
    // the mass centre runs inside the rear contact's circle as the bicycle leans, which
    // outweighs the wheels' gyroscopic moments.
    let speed = (10.0 * 9.81 * 20f64.to_radians().tan()).sqrt();
    let bend = steady_turn(&bike, [Given::Speed(speed), Given::Curvature(0.1)], None).unwrap();
    let model = roll_deg(&bend);
    println!("v = {speed:.3} m/s, κ = 0.1 1/m: model {model:.3}°, pendulum 20°");
    assert!((19.3..19.7).contains(&model), "{model}");
    // So the model holds 20° at a higher speed than the pendulum plans.
    let fastest = speed_at_roll(&bike, 0.1, 20f64.to_radians(), None).unwrap();
    let v = fastest.x_b[index::FORWARD_SPEED];
    println!("20° at κ = 0.1 1/m: model {v:.4} m/s, pendulum {speed:.4} m/s");
    assert!((roll_deg(&fastest) - 20.0).abs() < 1e-9 && (6.0..6.1).contains(&v), "{v}");
}

#[test]
fn bicycle_steady_turn_rejects_givens_that_do_not_fix_a_turn() {
    let bike = Bicycle::thesis();
    for given in [
        [Given::Speed(5.0), Given::Speed(6.0)],
        [Given::Speed(-1.0), Given::Curvature(0.1)],
        [Given::Roll(f64::NAN), Given::Curvature(0.1)],
        [Given::Roll(2.0), Given::Speed(5.0)],
    ] {
        let e = steady_turn(&bike, given, None).unwrap_err().to_string();
        assert!(e.contains("steady turn"), "{e}");
    }
}

#[test]
fn bicycle_upright_linearisation_leans_in_proportion_to_the_lateral_acceleration() {
    // The model the §9.9.3 designs are synthesised on: φ = c(v) v² κ / g, c ≈ 1.
    let bike = Bicycle::thesis();
    let speeds: Vec<f64> = (1..=10).map(f64::from).collect();
    let lean = DesignLean::new(&bike, &speeds).unwrap();
    let c6 = lean.coefficient(6.0);
    println!("c(6 m/s) = {c6:.5}, c(1) = {:.5}, c(10) = {:.5}", lean.coefficient(1.0), lean.coefficient(10.0));
    assert!((1.003..1.009).contains(&c6), "{c6}");
    assert!((c6 - lean_per_curvature(&bike, 6.0).unwrap() * 9.81 / 36.0).abs() < 1e-12);
    // Round the chicane's 10 m bends at the pendulum's 20° speed: 20.97°, where the
    // nonlinear steady turn leans 19.5° and the closed loop settled at 21.1°.
    let v = (10.0 * 9.81 * 20f64.to_radians().tan()).sqrt();
    let linear = (lean.coefficient(v) * v * v * 0.1 / 9.81).to_degrees();
    assert!((20.9..21.05).contains(&linear), "{linear}");
    // The planner's turn speed inverts the relation: 5.84 m/s for 20° on 10 m.
    let turn = lean.turn_speed(10.0, 20f64.to_radians());
    let roll = lean.coefficient(turn) * turn * turn / (9.81 * 10.0);
    println!("turn speed for 20° on 10 m: {turn:.4} m/s");
    assert!((roll - 20f64.to_radians()).abs() < 1e-9 && (5.83..5.85).contains(&turn), "{turn}");
    assert_eq!(lean.turn_speed(f64::INFINITY, 0.3), f64::INFINITY);
    let e = DesignLean::new(&bike, &[2.0, 1.0]).unwrap_err().to_string();
    assert!(e.contains("design lean speeds"), "{e}");
}
