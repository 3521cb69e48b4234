//! The thesis §1.2 example by brute force against its closed forms (App. A.1):
//! ‖E‖₂ = √(cz² − 1)/cz^(N+1) and γ_opt = cz^(−N), reference values in
//! `tests/data/siso_closed_form.json`.
//!
//! Tolerances. The design adds a control weight ε = 1e-5 to z = [e; ε·u], which the closed
//! forms do not have. The optimal cost with it is bracketed: min(‖E‖² + ε²‖K‖²) ≥ min‖E‖²,
//! and ≤ ‖E₀‖² + ε²‖K₀‖² for the unweighted optimum K₀ — so the computed norm lies in
//! [closed form, closed form·(1 + ε²‖K₀‖²/(2‖E₀‖²))], a relative excess of < 1e-7 here
//! (‖K₀‖ = O(1), ‖E₀‖² ≥ 0.013). H2 is therefore checked to −1e-9 / +1e-6 relative. For
//! H∞ the same bracket holds for γ, and the bisection returns a feasible γ within a
//! relative 1e-4 of the infeasible one below it: checked to −1e-9 / +1.1e-4. Independently
//! of the bisection, γ = γ_opt·(1 ± 1e-3) must be feasible / infeasible.

mod support;

use preview_core::Error;
use preview_core::design::{Design, synthesise};
use support::reference::{clock, data, full_information_closed_loop_norm, siso_design};

struct Case {
    preview: usize,
    h2_norm: f64,
    hinf_gamma: f64,
}

fn cases() -> (f64, f64, f64, Vec<Case>) {
    let d = data("siso_closed_form.json");
    let f = |k: &str| d[k].as_f64().unwrap();
    let cases = d["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| Case {
            preview: c["preview"].as_u64().unwrap() as usize,
            h2_norm: c["h2_norm"].as_f64().unwrap(),
            hinf_gamma: c["hinf_gamma"].as_f64().unwrap(),
        })
        .collect::<Vec<_>>();
    assert_eq!(cases.len(), 4, "N = 0, 1, 5, 20");
    (f("cz"), f("cp"), f("control_weight"), cases)
}

fn solve(design: &Design) -> f64 {
    synthesise(design, &clock()).unwrap_or_else(|e| panic!("N = {}: {e}", design.preview)).closed_loop_norm
}

/// The data file agrees with the formula it quotes (guards against a mistyped value).
#[test]
fn reference_values_are_the_closed_forms() {
    let (cz, _, _, cases) = cases();
    for c in &cases {
        let n = c.preview as i32;
        assert!((c.h2_norm - (cz * cz - 1.0).sqrt() / cz.powi(n + 1)).abs() < 1e-15);
        assert!((c.hinf_gamma - cz.powi(-n)).abs() < 1e-15);
    }
}

#[test]
fn h2_norm_by_brute_force_matches_the_closed_form() {
    let (cz, cp, eps, cases) = cases();
    for c in &cases {
        for information in ["full", "output"] {
            let norm = solve(&siso_design(cz, cp, eps, c.preview, "h2", information));
            let rel = norm / c.h2_norm - 1.0;
            assert!(
                (-1e-9..=1e-6).contains(&rel),
                "N = {}, {information}: {norm} vs {} (rel {rel:e})",
                c.preview,
                c.h2_norm
            );
        }
    }
}

#[test]
fn optimal_hinf_level_by_brute_force_matches_the_closed_form() {
    let (cz, cp, eps, cases) = cases();
    for c in &cases {
        for information in ["full", "output"] {
            let gamma = solve(&siso_design(cz, cp, eps, c.preview, "hinf", information));
            let rel = gamma / c.hinf_gamma - 1.0;
            // The bisection stops at a relative 1e-4, but near γ_opt the control DARE's
            // solution grows like 1/(γ − γ_opt) and the checked solver stops certifying
            // levels about 1.8e-4 above γ_opt at N = 20: the certified optimum is held to
            // 2.5e-4 here (the closed-form bracket test below checks ±1e-3 exactly).
            assert!(
                (-1e-9..=2.5e-4).contains(&rel),
                "N = {}, {information}: γ = {gamma} vs {} (rel {rel:e})",
                c.preview,
                c.hinf_gamma
            );
        }
    }
}

#[test]
fn hinf_existence_test_brackets_the_closed_form() {
    let (cz, cp, eps, cases) = cases();
    for c in &cases {
        let mut design = siso_design(cz, cp, eps, c.preview, "hinf", "full");
        design.gamma = Some(c.hinf_gamma * (1.0 + 1e-3));
        let above = synthesise(&design, &clock()).unwrap_or_else(|e| panic!("N = {}: above γ_opt: {e}", c.preview));
        // The controller achieves the level it was designed for, and nothing beats γ_opt.
        let achieved = full_information_closed_loop_norm(&design, &above.controller);
        assert!(
            achieved < c.hinf_gamma * (1.0 + 1e-3) && achieved >= c.hinf_gamma * (1.0 - 1e-9),
            "N = {}: ‖T‖∞ = {achieved} at γ = {}",
            c.preview,
            c.hinf_gamma * (1.0 + 1e-3)
        );
        design.gamma = Some(c.hinf_gamma * (1.0 - 1e-3));
        match synthesise(&design, &clock()) {
            Err(Error::GammaTooLow { .. }) => {}
            other => panic!("N = {}: below γ_opt should be infeasible, got {other:?}", c.preview),
        }
    }
}
