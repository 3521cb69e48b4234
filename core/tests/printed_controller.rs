//! The controller printed in a synthesis result, connected to the augmented plant as its
//! `inputs` say, achieves the printed `closed_loop_norm`: H2 by a Stein equation on the
//! closed loop (independent of the Riccati equations that designed it), H∞ by stability
//! and a frequency sweep that must stay below γ (a sweep can only under-estimate the
//! peak, so this is a necessary check). This pins down the result's conventions — the
//! gain acts on [x_g; x_p; x_r; η_r; w], the output-feedback controller on [y; r(k)],
//! u = K·v — on a problem with every channel present and dynamic Wr and Wz.

mod support;

use preview_core::design::{Controller, Design, SynthesisResult, synthesise};
use preview_core::linalg::{Matrix, c64, from_rows, spectral_radius, sub};
use preview_core::lti::{StateSpace, lft};
use preview_core::riccati::solve_stein;
use serde_json::json;
use support::reference::{clock, response_matrix};

/// ng = 2 (unstable), lr = 1, lw = 2, m = 1, z = 2, y = 1; Wr = (z − 0.2)/(z − 0.6)-like
/// outer weight, Wz = diag(1/(1 − 0.9z⁻¹)-like low-pass, 1); N = 4.
fn design(norm: &str, information: &str) -> Design {
    let v = json!({
        "Ts": 0.1,
        "plant": {
            "A": [[1.05, 0.2], [-0.1, 0.7]],
            "B": [[0.3, 0.5, 0.0, 1.0], [0.0, 0.1, 0.4, 0.5]],
            "C": [[-1.0, 0.3], [0.0, 0.0], [1.0, 0.5]],
            "D": [[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.5], [0.2, 0.0, 0.3, 0.0]],
            "inputs": {"r": 1, "w": 2, "u": 1}, "outputs": {"z": 2, "y": 1}
        },
        "weights": {
            "Wr": {"A": [[0.6]], "B": [[1.0]], "C": [[0.4]], "D": [[1.0]]},
            "Wz": {"A": [[0.9]], "B": [[1.0, 0.0]], "C": [[0.5], [0.0]], "D": [[1.0, 0.0], [0.0, 1.0]]}
        },
        "preview": 4, "norm": norm, "information": information, "method": "brute-force"
    });
    Design::from_value(&v).unwrap()
}

fn matrix(rows: &[Vec<f64>], ncols: usize) -> Matrix {
    if rows.is_empty() { Matrix::zeros(0, ncols) } else { from_rows("controller", rows).unwrap() }
}

/// The closed loop of the augmented plant (inputs [η_r; w], output z) with the result's
/// controller, built from the result alone.
fn closed_loop(design: &Design, result: &SynthesisResult) -> StateSpace {
    let p = design.to_problem().unwrap().augmented().unwrap();
    let d = p.dims;
    match &result.controller {
        Controller::FullInformation { d: gain, inputs } => {
            let sizes: Vec<usize> = inputs.iter().map(|b| b.size).collect();
            assert_eq!(sizes, [d.ng, d.np, d.nr, d.eta_r, d.w]);
            let k = matrix(gain, d.order() + d.exogenous());
            let (kx, kw) = (sub(&k, 0, 0, d.u, d.order()), sub(&k, 0, d.order(), d.u, d.exogenous()));
            StateSpace {
                a: &p.a + &p.b2 * &kx,
                b: &p.b1 + &p.b2 * &kw,
                c: &p.c1 + &p.d12 * &kx,
                d: &p.d11 + &p.d12 * &kw,
                domain: p.domain,
            }
        }
        Controller::OutputFeedback { a, b, c, d: dk, order, inputs } => {
            let sizes: Vec<usize> = inputs.iter().map(|b| b.size).collect();
            assert_eq!(sizes, [d.y, d.eta_r]);
            let nv = d.measurements();
            let k = StateSpace {
                a: matrix(a, *order),
                b: matrix(b, nv),
                c: matrix(c, *order),
                d: matrix(dk, nv),
                domain: p.domain,
            };
            lft(&p.state_space(), &k, nv, d.u).unwrap()
        }
    }
}

/// ‖T‖₂ of a stable discrete system by its observability gramian (Stein equation).
fn h2_norm(t: &StateSpace) -> f64 {
    let gram = solve_stein(&t.a, &(t.c.transpose() * &t.c), "closed-loop observability gramian").unwrap().x;
    let m = t.b.transpose() * &gram * &t.b + t.d.transpose() * &t.d;
    (0..m.nrows()).map(|i| m[(i, i)]).sum::<f64>().sqrt()
}

fn synth(design: &Design) -> SynthesisResult {
    synthesise(design, &clock()).unwrap()
}

#[test]
fn h2_controllers_achieve_the_printed_norm() {
    for information in ["full", "output"] {
        let d = design("h2", information);
        let result = synth(&d);
        let t = closed_loop(&d, &result);
        assert!(spectral_radius(&t.a).unwrap() < 1.0, "{information}: closed loop unstable");
        let norm = h2_norm(&t);
        let rel = (norm / result.closed_loop_norm - 1.0).abs();
        assert!(rel < 1e-8, "{information}: Stein {norm} vs printed {} (rel {rel:e})", result.closed_loop_norm);
        let zero = result.h2.unwrap().zero_preview;
        assert!(zero > result.closed_loop_norm, "{information}: preview must help here ({zero} vs {norm})");
    }
}

#[test]
fn hinf_controllers_stay_below_the_printed_level() {
    for information in ["full", "output"] {
        let d = design("hinf", information);
        let result = synth(&d);
        let gamma = result.hinf.as_ref().unwrap().gamma;
        let t = closed_loop(&d, &result);
        assert!(spectral_radius(&t.a).unwrap() < 1.0, "{information}: closed loop unstable");
        let peak = (0..=2000)
            .map(|i| {
                let theta = std::f64::consts::PI * i as f64 / 2000.0;
                let m = response_matrix(&t, c64::new(theta.cos(), theta.sin()));
                m.singular_values().unwrap()[0]
            })
            .fold(0.0, f64::max);
        assert!(peak < gamma, "{information}: sampled peak {peak} ≥ γ = {gamma}");
        // The optimum is not far below: a level 1% lower is refused by brute force.
        let mut lower = d.clone();
        lower.gamma = Some(gamma * 0.99);
        assert!(synthesise(&lower, &clock()).is_err(), "{information}: γ·0.99 should be infeasible");
    }
}
