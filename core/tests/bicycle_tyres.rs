//! The relaxed-tyre bicycle (App. C): its 4-DOF equations reduce exactly to the
//! benchmark's Whipple equations under the no-slip constraints, its eigenvalues approach
//! the rigid ones as σ → 0 with stiff tyres, and the simulation model linearises to it.

use faer::c64;
use nalgebra::{DVector, Matrix2, SMatrix, Vector2, Vector4};
use preview_core::bicycle::{Bicycle, BicycleParameters, ParameterSet, TyreModel, WhippleMatrices};
use preview_core::bicycle::{STATES, index};
use preview_core::linalg::convert::from_nalgebra;
use preview_core::linalg::eigenvalues;
use preview_core::vehicle::{VehicleModel, numerical_jacobians};

fn benchmark() -> BicycleParameters {
    ParameterSet::Benchmark.parameters()
}

/// The roll and steer torques the 4-DOF equations need for the motion (φ, δ) and its
/// derivatives when the wheels do not slip: Ẏ_P = vψ (so a_y = vρ) and
/// w ρ = (v δ + c δ̇) cos λ, the side forces eliminated with the lateral and yaw rows.
fn constrained_torques(t: &TyreModel, v: f64, q: Vector2<f64>, qd: Vector2<f64>, qdd: Vector2<f64>) -> Vector2<f64> {
    let w = t.wheelbase;
    let rho = (v * q[1] * t.cos_tilt + t.trail_normal * qd[1]) / w;
    let rho_dot = (v * qd[1] * t.cos_tilt + t.trail_normal * qdd[1]) / w;
    let accel = Vector4::new(v * rho, rho_dot, qdd[0], qdd[1]);
    let lhs = t.m4 * accel
        + v * t.c4 * Vector4::new(0.0, rho, qd[0], qd[1])
        + t.gravity * t.k4 * Vector4::new(0.0, 0.0, q[0], q[1]);
    let lateral = t.force_map.fixed_rows::<2>(0).into_owned();
    let forces = lateral.lu().solve(&lhs.fixed_rows::<2>(0).into_owned()).unwrap();
    lhs.fixed_rows::<2>(2) - t.force_map.fixed_rows::<2>(2) * forces
}

#[test]
fn bicycle_no_slip_constraints_recover_the_whipple_matrices() {
    let p = benchmark();
    let t = TyreModel::new(&p).unwrap();
    let whipple = WhippleMatrices::new(&p.whipple).unwrap();
    let g = p.whipple.gravity;
    let e = [Vector2::new(1.0, 0.0), Vector2::new(0.0, 1.0)];
    let z = Vector2::zeros();
    for v in [0.0, 3.0, 7.5] {
        let column = |j: usize, which: usize| match which {
            0 => constrained_torques(&t, v, z, z, e[j]),
            1 => constrained_torques(&t, v, z, e[j], z),
            _ => constrained_torques(&t, v, e[j], z, z),
        };
        let build = |which| Matrix2::from_columns(&[column(0, which), column(1, which)]);
        let (m, c, k) = (build(0), build(1), build(2));
        let tol = 1e-12 * 100.0;
        assert!((m - whipple.m).abs().max() < tol, "M at v = {v}: {m} vs {}", whipple.m);
        assert!((c - v * whipple.c1).abs().max() < tol, "vC1 at v = {v}: {c}");
        assert!((k - (g * whipple.k0 + v * v * whipple.k2)).abs().max() < tol, "K at v = {v}: {k}");
    }
}

#[test]
fn bicycle_four_dof_matrices_are_symmetric_and_gyroscopic() {
    let t = TyreModel::new(&BicycleParameters::thesis()).unwrap();
    assert_eq!(t.m4, t.m4.transpose());
    assert!(t.m4.cholesky().is_some());
    assert_eq!(t.c4, -t.c4.transpose());
    assert_eq!(t.k4, t.k4.transpose());
    // The static loads carry the weight.
    let total = t.moments.m_t * t.gravity;
    assert!((t.normal_loads[0] + t.normal_loads[1] - total).abs() < 1e-9);
}

/// The relaxed model's eigenvalues at speed v with both tyres' σ and C_s scaled.
fn relaxed_eigenvalues(sigma: f64, cornering: f64, v: f64) -> Vec<c64> {
    let mut p = benchmark();
    for tyre in [&mut p.rear_tyre, &mut p.front_tyre] {
        tyre.relaxation_length = sigma;
        tyre.cornering = cornering;
    }
    let (a, _) = TyreModel::new(&p).unwrap().linearise(v).unwrap();
    eigenvalues(&from_nalgebra(&a)).unwrap()
}

#[test]
fn bicycle_relaxed_tyres_approach_the_rigid_model() {
    let rigid = WhippleMatrices::new(&benchmark().whipple).unwrap();
    for v in [2.0, 5.0, 8.0] {
        let want = rigid.eigenvalues(v).unwrap();
        let mut previous = f64::INFINITY;
        // Three refinements: beyond them the eigenproblem (stiffness ~1e7) loses accuracy.
        for k in 0..3 {
            let scale = 10f64.powi(k);
            let got = relaxed_eigenvalues(0.1 / scale, 14.325 * scale * scale, v);
            // Each rigid eigenvalue against the nearest relaxed one.
            let err = want
                .iter()
                .map(|w| got.iter().map(|g| (g - w).norm()).fold(f64::INFINITY, f64::min) / w.norm().max(1.0))
                .fold(0.0, f64::max);
            println!(
                "v = {v}: σ = {:.0e} m, C_s = {:.3e}: worst relative distance {err:.2e}",
                0.1 / scale,
                14.325 * scale * scale
            );
            assert!(err < previous, "not converging at v = {v}");
            previous = err;
        }
        assert!(previous < 3e-4, "v = {v}: {previous}");
    }
}

#[test]
fn bicycle_simulation_model_linearises_to_the_relaxed_model() {
    let bike = Bicycle::thesis();
    for v in [0.1, 4.0, 10.0] {
        let trim = bike.straight_trim(v).unwrap();
        let (a, b) = bike.jacobians(&trim).unwrap();
        let (na, nb) = numerical_jacobians(&bike, &trim).unwrap();
        let scale = a.abs().max();
        assert!((&a - &na).abs().max() < 1e-6 * scale, "A at v = {v}");
        assert!((&b - &nb).abs().max() < 1e-6 * b.abs().max(), "B at v = {v}");
        // The trim is an equilibrium (9.8).
        assert!(bike.derivative(&trim.x_b, &trim.u).unwrap().abs().max() == 0.0);
    }
}

#[test]
fn bicycle_steady_turn_has_pendulum_roll() {
    // Hold a steady turn with the nonlinear roll terms: integrate from rest-in-roll with a
    // steer-angle servo (a stiff PD steer torque to a fixed steer) and a lean torque of
    // zero; after transients tan φ ≈ v ρ / g within the front-assembly and gyroscopic
    // corrections (a few per cent at these speeds).
    let bike = Bicycle::thesis();
    let v = 6.0;
    let mut x = SMatrix::<f64, STATES, 1>::zeros();
    x[index::FORWARD_SPEED] = v;
    let h = 1e-3;
    let mut phi_ref_err = f64::INFINITY;
    for step in 0..40_000 {
        // Roll stabilised by steering into the lean (a simple rider), aiming at 25°.
        let target = 25f64.to_radians();
        let steer_demand = 2.0 * (x[index::ROLL] - target) + 0.5 * x[index::ROLL_RATE] + 0.08;
        let t_steer = 30.0 * (steer_demand - x[index::STEER]) - 2.0 * x[index::STEER_RATE];
        let u = DVector::from_vec(vec![0.0, t_steer, 0.0]);
        let f = |x: &SMatrix<f64, STATES, 1>| bike.derivative(&DVector::from_column_slice(x.as_slice()), &u).unwrap();
        let k1 = SMatrix::<f64, STATES, 1>::from_column_slice(f(&x).as_slice());
        let k2 = SMatrix::<f64, STATES, 1>::from_column_slice(f(&(x + k1 * (h / 2.0))).as_slice());
        let k3 = SMatrix::<f64, STATES, 1>::from_column_slice(f(&(x + k2 * (h / 2.0))).as_slice());
        let k4 = SMatrix::<f64, STATES, 1>::from_column_slice(f(&(x + k3 * h)).as_slice());
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        if step == 39_999 {
            let predicted = (v * x[index::YAW_RATE] / 9.81).atan();
            phi_ref_err = (x[index::ROLL] - predicted).abs() / predicted.abs();
            println!(
                "roll {:.3}°, pendulum {:.3}°, yaw rate {:.4}",
                x[index::ROLL].to_degrees(),
                predicted.to_degrees(),
                x[index::YAW_RATE]
            );
        }
    }
    assert!(phi_ref_err < 0.05, "{phi_ref_err}");
}

#[test]
fn bicycle_four_dof_mass_matrix_is_the_kinetic_energy_of_the_four_bodies() {
    // An independent route to M4, straight from Table 1: T = ½ Σ m v_y² + ½ ω'Iω with
    // the lateral velocity of each mass centre Ẏ_P + x ψ̇ − z φ̇ (+ d δ̇ on the front
    // assembly, d its signed distance from the steer axis) and ω = (φ̇ + δ̇ sin λ, ·,
    // ψ̇ + δ̇ cos λ) (the steer terms on the front assembly only).
    let p = BicycleParameters::thesis();
    let w = p.whipple;
    let (sl, cl) = w.steer_axis_tilt.sin_cos();
    // (mass, x, z, Ixx, Izz, Ixz, steered)
    let bodies = [
        (w.rear_wheel.mass, 0.0, -w.rear_wheel.radius, w.rear_wheel.i_xx, w.rear_wheel.i_xx, 0.0, false),
        (w.rear_body.mass, w.rear_body.x, w.rear_body.z, w.rear_body.i_xx, w.rear_body.i_zz, w.rear_body.i_xz, false),
        (
            w.front_frame.mass,
            w.front_frame.x,
            w.front_frame.z,
            w.front_frame.i_xx,
            w.front_frame.i_zz,
            w.front_frame.i_xz,
            true,
        ),
        (w.front_wheel.mass, w.wheelbase, -w.front_wheel.radius, w.front_wheel.i_xx, w.front_wheel.i_xx, 0.0, true),
    ];
    let mut m4 = nalgebra::Matrix4::<f64>::zeros();
    for (m, x, z, ixx, izz, ixz, steered) in bodies {
        let s = if steered { 1.0 } else { 0.0 };
        let d = (x - w.wheelbase - w.trail) * cl - z * sl;
        let j = nalgebra::RowVector4::new(1.0, x, -z, s * d);
        let omega = SMatrix::<f64, 2, 4>::new(0.0, 0.0, 1.0, s * sl, 0.0, 1.0, 0.0, s * cl);
        let inertia = Matrix2::new(ixx, ixz, ixz, izz);
        m4 += m * j.transpose() * j + omega.transpose() * inertia * omega;
    }
    let t = TyreModel::new(&p).unwrap();
    assert!((m4 - t.m4).abs().max() < 1e-12, "{m4} vs {}", t.m4);
}
