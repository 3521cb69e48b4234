//! The nonlinear multibody bicycle against independent references: the published
//! nonlinear benchmark of Basu-Mandal, Chatterjee & Papadopoulos (2007, Table 1), the
//! linear benchmark matrices of Meijaard et al. (2007, eqs. A 19–A 28, computed in
//! `bicycle::whipple` from the mass moments, not from the multibody model), energy
//! conservation while coasting, and the relaxed-tyre linear model of `bicycle::tyres`.

use faer::c64;
use preview_core::bicycle::basu::{NAMES, TABLE_1_ACCELERATIONS, TABLE_1_STATE, solve, table_1, to_paper};
use preview_core::bicycle::coast::{Start, coast};
use preview_core::bicycle::linearise::{whipple_at, whipple_matrices};
use preview_core::bicycle::{Bicycle, BicycleParameters, ParameterSet, TyreModel, WhippleMatrices, WhippleParameters};
use preview_core::linalg::convert::from_nalgebra;
use preview_core::linalg::eigenvalues;

#[test]
fn bicycle_basu_mandal_table_1_accelerations_agree_to_ten_significant_figures() {
    let c = table_1().unwrap();
    for (name, published) in NAMES.iter().zip(TABLE_1_ACCELERATIONS) {
        let ours = c.accelerations[&format!("{name}dd")];
        let digits = -((ours - published).abs() / published.abs()).log10();
        println!("{name}dd: ours {ours:+.13}, Table 1 {published:+.13}, {digits:.1} digits");
        assert!(digits >= 10.0, "{name}dd agrees on {digits:.1} significant figures only");
    }
    assert!(c.agreeing_digits >= 10.0);
}

#[test]
fn bicycle_basu_mandal_speeds_and_pitch_follow_from_the_constraints() {
    // From three of Table 1's speeds the rolling constraints give the other six, and the
    // contact constraint the pitch, as the paper printed them.
    let (q, qd) = TABLE_1_STATE;
    let (dynamics, solution) = solve(&q, &qd).unwrap();
    let [ours_q, ours_qd, _] = to_paper(&dynamics, &solution);
    for i in 0..9 {
        println!("{}: q {:+.13} vs {:+.13}, q̇ {:+.13} vs {:+.13}", NAMES[i], ours_q[i], q[i], ours_qd[i], qd[i]);
        assert!((ours_q[i] - q[i]).abs() < 1e-12, "{}", NAMES[i]);
        assert!((ours_qd[i] - qd[i]).abs() < 1e-11 * (1.0 + qd[i].abs()), "{}", NAMES[i]);
    }
    assert!(solution.residual < 1e-14, "constraint residual {}", solution.residual);
}

#[test]
fn bicycle_multibody_linearisation_is_the_meijaard_benchmark() {
    for set in [ParameterSet::Benchmark, ParameterSet::Thesis] {
        let p = set.parameters().whipple;
        let published = WhippleMatrices::new(&p).unwrap();
        let ours = whipple_matrices(&p).unwrap();
        for (name, a, b) in [
            ("M", ours.m, published.m),
            ("C1", ours.c1, published.c1),
            ("K0", ours.k0, published.k0),
            ("K2", ours.k2, published.k2),
        ] {
            let error = (a - b).abs().max();
            println!("{set:?} {name}: {a:.12} vs {b:.12}, error {error:.1e}");
            assert!(error < 1e-9, "{set:?} {name} differs by {error:e}");
        }
        // The same at other speeds: K(v) = gK0 + v²K2 and C1 independent of v.
        for v in [2.5, 6.0] {
            let (_, c1, k) = whipple_at(&p, v).unwrap();
            let k_published = published.gravity * published.k0 + v * v * published.k2;
            assert!((c1 - published.c1).abs().max() < 1e-9 && (k - k_published).abs().max() < 1e-9, "v = {v}");
        }
    }
}

#[test]
fn bicycle_coasting_conserves_energy_and_the_constraints() {
    // A large perturbation (15° of roll, 10° of steer) at 5 m/s for 10 s.
    let start = Start { speed: 5.0, roll_deg: 15.0, steer_deg: 10.0, duration: 10.0 };
    let run = coast(&WhippleParameters::benchmark(), &start).unwrap();
    let e0 = run.energy[0];
    println!(
        "E0 = {e0:.6} J, drift {:.2e} J ({:.1e} relative), residual {:.1e}, {} steps, max roll {:.1}°",
        run.energy_drift,
        run.energy_drift / e0,
        run.max_constraint_residual,
        run.steps,
        run.roll_deg.iter().fold(0.0_f64, |a, r| a.max(r.abs()))
    );
    assert_eq!(run.t.len(), 1001);
    assert!(!run.fallen);
    assert!(run.energy_drift < 1e-7 * e0, "energy drift {} J", run.energy_drift);
    assert!(run.max_constraint_residual < 1e-10, "constraint residual {}", run.max_constraint_residual);
    // The motion is not trivial: the speed trades with roll and the steer swings.
    let range =
        |v: &[f64]| v.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b)) - v.iter().fold(f64::INFINITY, |a, &b| a.min(b));
    assert!(range(&run.speed) > 1e-3 && range(&run.steer_deg) > 5.0);
}

/// max |φ| over the first and the last second of a 0.5° roll perturbation coasting.
fn roll_growth(speed: f64, duration: f64) -> f64 {
    let start = Start { speed, roll_deg: 0.5, steer_deg: 0.0, duration };
    let run = coast(&WhippleParameters::benchmark(), &start).unwrap();
    let n = run.roll_deg.len();
    let peak = |s: &[f64]| s.iter().fold(0.0_f64, |a, r| a.max(r.abs()));
    peak(&run.roll_deg[n - 101..]) / peak(&run.roll_deg[..101])
}

#[test]
fn bicycle_coasting_is_self_stable_between_the_weave_and_capsize_speeds() {
    let linear = WhippleMatrices::new(&WhippleParameters::benchmark()).unwrap();
    let (weave, capsize) = linear.stable_speed_range(10.0).unwrap();
    assert!((weave - 4.292).abs() < 1e-3 && (capsize - 6.024).abs() < 1e-3);
    // Weave-unstable below, self-stable inside, capsize-unstable above (the capsize
    // mode grows slowly: 30 s).
    for (speed, duration, stable) in [(3.5, 10.0, false), (4.7, 10.0, true), (5.5, 10.0, true), (8.0, 30.0, false)] {
        let growth = roll_growth(speed, duration);
        let abscissa = linear.spectral_abscissa(speed).unwrap();
        println!("v = {speed}: roll amplitude ×{growth:.3} over {duration} s; linear spectral abscissa {abscissa:+.4}");
        assert_eq!(abscissa < 0.0, stable);
        if stable {
            assert!(growth < 0.9, "v = {speed}: the roll does not decay (×{growth})");
        } else {
            assert!(growth > 1.1, "v = {speed}: the roll does not grow (×{growth})");
        }
    }
}

/// Eigenvalues of a 9 × 9 state matrix.
fn spectrum(a: &nalgebra::SMatrix<f64, 9, 9>) -> Vec<c64> {
    eigenvalues(&from_nalgebra(a)).unwrap()
}

#[test]
fn bicycle_relaxed_multibody_linearises_to_the_relaxed_tyre_model() {
    let p = BicycleParameters::thesis();
    let bike = Bicycle::new(&p).unwrap();
    let linear = TyreModel::new(&p).unwrap();
    for v in [1.0, 5.0, 9.0] {
        let (a, b) = bike.linearise(v).unwrap();
        let (a_ref, b_ref) = linear.linearise(v).unwrap();
        let (ea, eb) = ((a - a_ref).abs().max(), (b - b_ref).abs().max());
        println!("v = {v}: |A − A_relaxed| {ea:.1e} (of {:.1e}), |B − B_relaxed| {eb:.1e}", a_ref.abs().max());
        assert!(ea < 1e-7 * a_ref.abs().max() && eb < 1e-9 * b_ref.abs().max(), "v = {v}");
    }
}

#[test]
fn bicycle_relaxed_multibody_tends_to_the_rigid_bicycle_as_the_tyres_stiffen() {
    let v = 5.0;
    let rigid = WhippleMatrices::new(&BicycleParameters::thesis().whipple).unwrap().eigenvalues(v).unwrap();
    let mut previous = f64::INFINITY;
    for scale in [1.0, 10.0, 100.0] {
        let mut p = BicycleParameters::thesis();
        p.rear_tyre.cornering *= scale;
        p.front_tyre.cornering *= scale;
        let (a, _) = Bicycle::new(&p).unwrap().linearise(v).unwrap();
        let relaxed = spectrum(&a);
        let gap = rigid
            .iter()
            .map(|r| relaxed.iter().map(|e| (e - r).norm()).fold(f64::INFINITY, f64::min))
            .fold(0.0, f64::max);
        println!("C_s × {scale}: rigid eigenvalues within {gap:.2e} of the relaxed ones");
        assert!(gap < previous);
        previous = gap;
    }
    assert!(previous < 0.05, "{previous}");
}
