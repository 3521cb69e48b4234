//! The page's closed loop (ring-buffer time steps, z^−k frequency response) against
//! independent statements of the same loop: the full state-space interconnection built
//! with the core's LFT (delay line as states), simulated and evaluated by the core; the
//! H2 norm of the loop from its impulse response (Parseval) against Table 8.1; and the
//! H∞ level against the frequency response's peak.
#![cfg(not(target_arch = "wasm32"))]

use preview_core::design::{Design, Levels, Synthesis};
use preview_core::linalg::{Matrix, block, eye, zeros};
use preview_core::lti::{StateSpace, lft, log_frequency_grid};
use preview_core::view::closed_loop::{ClosedLoop, plant};
use preview_core::view::frequency::frequency_response;
use serde_json::{Value, json};

fn design(v: Value) -> Design {
    Design::from_value(&v).unwrap_or_else(|e| panic!("{e}"))
}

/// The toolbox demo at N = 10: output feedback, and a measurement with D22 ≠ 0 (Tustin).
fn toolbox(n: usize, norm: &str) -> Design {
    design(json!({
        "Ts": 0.002,
        "setup": {"kind": "tracking", "G": {"zpk": {"poles": [[1, 10], [1, -10]], "gain": 100}},
                  "domain": "continuous", "We": "10*z/(z - 0.99)", "disturbance": 20, "noise": 1},
        "preview": n, "norm": norm, "information": "output"
    }))
}

/// The loop as one state space from r(k) to the unweighted z: P' has state [x_p; x_g],
/// inputs [r; u] and outputs [z; y; r(k−N); …; r(k)], closed with K̄ by the core's LFT.
fn full_loop(d: &Design, k: &Synthesis) -> StateSpace {
    let g = plant(d).unwrap();
    let ch = d.channels();
    let (lr, n, ng) = (k.controller.previewed, k.preview(), g.order());
    let np = n * lr;
    let col = |m: &Matrix, c0: usize, w: usize| m.as_ref().submatrix(0, c0, m.nrows(), w).to_owned();
    let (b_r, b_u) = (col(&g.b, 0, lr), col(&g.b, lr + ch.w, ch.u));
    let (d_r, d_u) = (col(&g.d, 0, lr), col(&g.d, lr + ch.w, ch.u));
    // Shift register: x_p = [r(k−N); …; r(k−1)].
    let mut a_p = zeros(np, np);
    for i in lr..np {
        a_p[(i - lr, i)] = 1.0;
    }
    let b_p = if np == 0 { zeros(0, lr) } else { block(&[&[&zeros(np - lr, lr)], &[&eye(lr)]]) };
    // r_d = r(k − N): the first block of x_p (r(k) itself when N = 0).
    let (c_d, d_d) =
        if n == 0 { (zeros(lr, 0), eye(lr)) } else { (block(&[&[&eye(lr), &zeros(lr, np - lr)]]), zeros(lr, lr)) };
    let window_c = block(&[&[&eye(np)], &[&zeros(lr, np)]]);
    let window_d = block(&[&[&zeros(np, lr)], &[&eye(lr)]]);
    let p = StateSpace::new(
        block(&[&[&a_p, &zeros(np, ng)], &[&(&b_r * &c_d), &g.a]]),
        block(&[&[&b_p, &zeros(np, ch.u)], &[&(&b_r * &d_d), &b_u]]),
        block(&[&[&(&d_r * &c_d), &g.c], &[&window_c, &zeros(np + lr, ng)]]),
        block(&[&[&(&d_r * &d_d), &d_u], &[&window_d, &zeros(np + lr, ch.u)]]),
        g.domain,
    )
    .unwrap();
    let cl = lft(&p, &k.controller.state_space(), ch.y + (n + 1) * lr, ch.u).unwrap();
    // Keep the z rows (drop y).
    StateSpace {
        c: cl.c.as_ref().submatrix(0, 0, ch.z, cl.order()).to_owned(),
        d: cl.d.as_ref().submatrix(0, 0, ch.z, lr).to_owned(),
        ..cl
    }
}

#[test]
fn ring_buffer_loop_equals_the_state_space_interconnection() {
    for norm in ["h2", "hinf"] {
        let d = toolbox(10, norm);
        let k = Synthesis::of(&d, Levels::AsAsked).unwrap();
        let full = full_loop(&d, &k);
        let samples = 400;
        let inputs = Matrix::from_fn(samples, 1, |i, _| ((i as f64) * 0.07).sin() + if i > 30 { 1.0 } else { 0.0 });
        let reference = full.simulate(&inputs, None).unwrap();
        let mut cl = ClosedLoop::new(&d, &k.controller).unwrap();
        let scale = (0..samples).map(|i| reference.outputs[(i, 0)].abs()).fold(1e-12, f64::max);
        for i in 0..samples {
            let s = cl.step(&[inputs[(i, 0)]]);
            for (j, z) in s.z.iter().enumerate() {
                let want = reference.outputs[(i, j)];
                assert!((z - want).abs() < 1e-9 * scale.max(want.abs()), "{norm}, sample {i}, z{j}: {z} vs {want}");
            }
            assert_eq!(s.u[0], s.z[1], "z = [e; u] before weighting");
        }
        // Frequency: the delay line as z^−k against the interconnection's states.
        let omega = log_frequency_grid(0.1, 1500.0, 25).unwrap();
        let ours = frequency_response(&d, &k.controller, &omega).unwrap();
        for (w, (e, u)) in omega.iter().zip(ours) {
            let g = full.evaluate(full.frequency_point(*w)).unwrap();
            for (found, want) in [(e, g[(0, 0)]), (u, g[(1, 0)])] {
                assert!((found - want).norm() < 1e-8 * want.norm().max(1e-6), "{norm}, ω = {w}: {found} vs {want}");
            }
        }
    }
}

/// Parseval: Σ_k |z(k)|² of the weighted impulse response is ‖T‖²₂. Chapter 8, We = 1000,
/// N = 50, full information (the gain running on its plant copy): Table 8.1's 995.368.
#[test]
fn impulse_energy_is_the_table_8_1_norm() {
    let d = design(json!({
        "Ts": 0.001,
        "setup": {"kind": "tracking", "G": {"tf": "101/(s*(s^2+2*s+101))"}, "domain": "continuous",
                  "We": 1000, "measured": false},
        "preview": 50, "norm": "h2", "information": "full"
    }));
    let k = Synthesis::of(&d, Levels::AsAsked).unwrap();
    let mut cl = ClosedLoop::new(&d, &k.controller).unwrap();
    let mut energy = 0.0;
    for i in 0..20_000 {
        let s = cl.step(&[if i == 0 { 1.0 } else { 0.0 }]);
        energy += (1000.0 * s.z[0]).powi(2) + s.z[1].powi(2);
    }
    let norm = energy.sqrt();
    assert!((norm / 995.368 - 1.0).abs() < 1e-5, "{norm}");
    assert!((norm / k.closed_loop_norm - 1.0).abs() < 1e-8, "{norm} vs {}", k.closed_loop_norm);
}

/// §1.2, H∞ at N = 20: the weighted loop [e; 1e-5·u] peaks at the level achieved, and
/// that level is γ_opt = cz^−N (App. A.1) to the search's tolerance.
#[test]
fn hinf_frequency_peak_is_the_level() {
    let d = design(json!({
        "Ts": 1,
        "setup": {"kind": "tracking", "G": {"tf": "(z-1.05)/(z-0.5)"}, "Wu": 1e-5, "measured": false},
        "preview": 20, "norm": "hinf", "information": "output"
    }));
    let k = Synthesis::of(&d, Levels::AsAsked).unwrap();
    let gamma = k.closed_loop_norm;
    let omega: Vec<f64> = (1..4000).map(|i| std::f64::consts::PI * i as f64 / 4000.0).collect();
    let peak = frequency_response(&d, &k.controller, &omega)
        .unwrap()
        .iter()
        .map(|(e, u)| (e.norm_sqr() + 1e-10 * u.norm_sqr()).sqrt())
        .fold(0.0, f64::max);
    assert!(peak <= gamma * (1.0 + 1e-9), "peak {peak} above γ = {gamma}");
    assert!(peak >= gamma * (1.0 - 1e-3), "peak {peak} well below γ = {gamma}");
    assert!((gamma / 1.05f64.powi(-20) - 1.0).abs() < 2e-4, "{gamma}");
}
