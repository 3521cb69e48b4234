//! Uncertain preview (Fig. 1.8): the construction against the plant written out by hand,
//! efficient against brute force, and the benefit of preview falling as the preview
//! grows less certain — through Wµ in Fig. 1.8, and through noise on the previewed signal
//! itself (the brute-force-only problem of `noisy_preview_plant`).

use crate::designs::{design, rel, synth, with};
use preview_core::h2;
use preview_core::preview::Information;
use preview_core::regulator::h2_output_feedback;
use preview_core::setups::noisy_preview_plant;
use serde_json::{Value, json};

/// x⁺ = 0.9x + d + 0.5u, zg = x; the disturbance is previewed N = 6 ahead as r̃, the
/// correction weighted by Wµ = `wmu`, y = x + 0.1v.
fn uncertain(wmu: f64, n: usize) -> Value {
    json!({
        "Ts": 0.1,
        "setup": {"kind": "uncertain-preview", "G": {"A": [[0.9]], "B": [[1.0, 0.5]], "C": [[1.0]], "D": [[0.0, 0.0]]},
                  "previewed_inputs": 1, "We": 1, "Wu": 0.3, "Wr": 1, "Wmu": wmu, "noise": 0.1},
        "preview": n, "norm": "h2", "information": "output"
    })
}

/// Fig. 1.8 by hand with Wµ = 0.3: inputs [r̃, w_µ, v, u], d = r_d − 0.3 w_µ, so
/// B = [1, −0.3, 0, 0.5]; z = [x; u]; y = x + 0.1 v.
#[test]
fn plant_matches_the_hand_derivation_and_brute_force() {
    let by_hand = json!({
        "Ts": 0.1,
        "plant": {"A": [[0.9]], "B": [[1.0, -0.3, 0.0, 0.5]], "C": [[1.0], [0.0], [1.0]],
                  "D": [[0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.1, 0.0]],
                  "inputs": {"r": 1, "w": 2, "u": 1}, "outputs": {"z": 2, "y": 1}},
        "weights": {"Wz": [[1.0, 0.0], [0.0, 0.3]]},
        "preview": 6, "norm": "h2", "information": "output"
    });
    let setup = synth(&design(&uncertain(0.3, 6)));
    let hand = synth(&design(&by_hand));
    assert!(
        rel(setup.closed_loop_norm, hand.closed_loop_norm) < 1e-12,
        "{} vs {}",
        setup.closed_loop_norm,
        hand.closed_loop_norm
    );
    let brute = synth(&design(&with(&uncertain(0.3, 6), "method", json!("brute-force"))));
    assert!(rel(setup.closed_loop_norm, brute.closed_loop_norm) < 1e-8);
    // With the correction measured at the last moment, the cost can only fall.
    let mut measured = uncertain(0.3, 6);
    measured["setup"]["correction_measured"] = json!(true);
    let measured = synth(&design(&measured));
    assert!(measured.closed_loop_norm < setup.closed_loop_norm - 1e-6);
}

/// The share of the cost that preview removes, 1 − J(N)/J(0), falls as the correction Wµ
/// (the part of the disturbance the preview does not tell) grows.
#[test]
fn benefit_of_preview_falls_as_the_correction_grows() {
    let benefit = |wmu: f64| {
        let at = |n| synth(&design(&uncertain(wmu, n))).closed_loop_norm;
        1.0 - at(6) / at(0)
    };
    let benefits: Vec<f64> = [0.0, 0.3, 1.0, 3.0].into_iter().map(benefit).collect();
    assert!(benefits[0] > 0.05, "preview should help: {benefits:?}");
    assert!(benefits.windows(2).all(|b| b[1] < b[0]), "{benefits:?}");
}

/// Noise σ·n on the previewed signal at the controller's input: the brute-force H2 cost
/// of the augmented plant with the noisy measurement. At σ = 0 it is the efficient
/// optimum; the benefit J(0) − J(N) falls as σ grows and all but vanishes for large σ.
#[test]
fn benefit_of_preview_falls_as_the_preview_noise_grows() {
    let problem = |n| design(&uncertain(0.0, n)).to_problem().unwrap();
    let cost = |n, sigma| h2_output_feedback(&noisy_preview_plant(&problem(n), sigma).unwrap()).unwrap().norm;
    let efficient = h2::synthesise(&problem(6), Information::Output).unwrap().norm;
    assert!(rel(cost(6, 0.0), efficient) < 1e-8, "{} vs {efficient}", cost(6, 0.0));
    let sigmas = [0.0, 0.1, 0.3, 1.0, 3.0, 30.0];
    let benefits: Vec<f64> = sigmas.iter().map(|&s| cost(0, s) - cost(6, s)).collect();
    assert!(benefits[0] > 0.03, "{benefits:?}");
    assert!(benefits.windows(2).all(|b| b[1] < b[0] + 1e-12), "benefit not falling: {benefits:?}");
    assert!(benefits[5] < 0.05 * benefits[0], "{benefits:?}");
}
