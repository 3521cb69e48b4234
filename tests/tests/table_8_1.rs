//! Thesis Table 8.1 (docs/formulation.md): plant (8.1) by exact Tustin, Wr = 1,
//! z = [We·(Φr − zg); u], full information, We = 1000 and We = 100/(1 − Z),
//! N = 30, 50, 200. Reference values in `data/table_8_1.json`.
//!
//! H2 column: by brute force on the augmented plant, against the independent values of
//! docs/formulation.md.
//!
//! Tolerance: the references are given to three decimals, i.e. to ±5e-4 absolute
//! (≤ 2.1e-6 relative for the smallest, 239.588). We allow 1e-5 relative — five times
//! that rounding — which also covers the Riccati solutions' relative residual (< 1e-8
//! by the solver's own check) propagated through the trace formula. Each N = 200 design
//! (order 204) is solved once.

use preview_core::design::{Controller, Method, Norm, synthesize};
use preview_core::linalg::Matrix;
use preview_core::regulator::optimal_hinf_full_information;
use preview_tests::{ErrorWeight, clock, data, table81_design};

const RELATIVE_TOLERANCE: f64 = 1e-5;

#[test]
fn h2_column_by_brute_force() {
    let d = data("table_8_1.json");
    let mut failures = Vec::new();
    for case in d["cases"].as_array().unwrap() {
        let we = ErrorWeight::from_label(case["we"].as_str().unwrap());
        let n = case["preview"].as_u64().unwrap() as usize;
        let expected = case["h2_norm"].as_f64().unwrap();
        let result = synthesize(&table81_design(we, n), &clock()).unwrap_or_else(|e| panic!("{we:?}, N = {n}: {e}"));
        let rel = (result.closed_loop_norm / expected - 1.0).abs();
        eprintln!(
            "{we:?} N = {n}: {:.6} (reference {expected}, rel {rel:.1e}, {:.2} s)",
            result.closed_loop_norm, result.seconds
        );
        if rel > RELATIVE_TOLERANCE {
            failures.push(format!("{we:?}, N = {n}: {} vs {expected} (rel {rel:.2e})", result.closed_loop_norm));
        }
        // More preview never costs more: the N = 0 reference is the largest.
        let zero = result.h2.as_ref().unwrap().zero_preview;
        assert!(
            zero >= result.closed_loop_norm,
            "{we:?}, N = {n}: zero-preview cost {zero} below {}",
            result.closed_loop_norm
        );
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// H∞ column: the efficient optimal γ (`preview synth`, `"norm": "hinf"`, `"gamma":
/// null`) against the brute-force bisection on the augmented plant (order 4 + N), at
/// every N of the table.
///
/// Both searches bracket γ_opt to a relative 1e-4 ([lower, γ] with the design at γ), so
/// the efficient γ must lie in the brute force's bracket widened by that tolerance, and
/// the two brackets must overlap. For N = 30 and 50 the printed full-information gain is
/// also closed around the augmented plant: its H∞ norm must be at most γ.
///
/// What we get against what the thesis prints (observed with this test's output):
///
/// | We | N | thesis | efficient | brute-force bracket |
/// |---|---|---|---|---|
/// | 1000 | 30, 50, 200 | 1000.0 | 1000.001 | [999.99, 1000.09] |
/// | 100/(1−Z) | 30 | 1536.3 | 1536.25 | [1536.23, 1536.33] |
/// | 100/(1−Z) | 50 | 1330.2 | 1331.74 | [1331.73, 1331.83] |
/// | 100/(1−Z) | 200 | 1326.2 | 1331.74 | [1331.73, 1331.83] |
///
/// (The efficient search found N = 30 infeasible at 1536.17 and feasible at 1536.25,
/// the brute force infeasible at 1536.23: γ_opt ∈ [1536.23, 1536.25].)
///
/// The We = 1000 rows and the N = 30 row agree with the thesis to its one decimal. The
/// printed 1330.2 and 1326.2 cannot be right for this plant and weight: every closed
/// loop has ‖T‖∞ ≥ γ_low = 1331.74 (Lemma 7.5, a frequency-wise bound that does not
/// depend on N, attained at θ ≈ 0.065 rad/sample), the brute force independently finds
/// γ_opt ≈ 1331.7 at N = 50, and a γ_opt that still falls between N = 50 and 200
/// contradicts the thesis' own Conjecture 7.1 (γ_opt reaches γ_low for long preview),
/// which our values follow from N = 50 on. Most likely the thesis' rows were computed
/// with slightly different data (e.g. the rounded coefficients it prints for (8.1)); the
/// test records the printed values and checks that they lie below γ_low, so a change in
/// γ_low that would explain them fails it.
///
/// Two numerical measures make the efficient N = 30 value agree with the brute force:
/// G is balanced before the reduction (its orthogonal T̂1/T̂2 mix badly scaled states
/// otherwise: B ~ 1e-10 and C ~ 1e2 in this realisation), and the reduced DARE's
/// inputs are scaled to a unit-diagonal R. Near γ_opt its solution still grows like
/// 1/(γ − γ_opt) (~1e11 at γ_opt + 1), so verdicts within ~1e-4 of γ_opt may come out
/// infeasible when they are not (conservative: the returned level is always certified).
#[test]
fn hinf_column_efficient_against_brute_force() {
    let d = data("table_8_1.json");
    let mut failures = Vec::new();
    for case in d["cases"].as_array().unwrap() {
        let we = ErrorWeight::from_label(case["we"].as_str().unwrap());
        let n = case["preview"].as_u64().unwrap() as usize;
        let printed = case["thesis_printed_hinf"].as_f64().unwrap();
        let mut design = table81_design(we, n);
        design.norm = Norm::Hinf;
        design.method = Method::Efficient;
        let eff = synthesize(&design, &clock()).unwrap_or_else(|e| panic!("{we:?}, N = {n}: {e}"));
        let hinf = eff.hinf.as_ref().unwrap();
        let (gamma, gamma_low) = (hinf.gamma, hinf.gamma_low.unwrap());
        let augmented = design.to_problem().unwrap().augmented().unwrap();
        let brute = optimal_hinf_full_information(&augmented.generalized_plant().unwrap()).unwrap();
        eprintln!(
            "{we:?} N = {n}: efficient {gamma:.4} (γ_low {gamma_low:.4}), brute force [{:.4}, {:.4}], thesis {printed}",
            brute.lower, brute.gamma
        );
        let tolerance = 1e-4 * brute.gamma;
        if gamma < brute.lower - tolerance || gamma > brute.gamma + tolerance {
            failures.push(format!(
                "{we:?}, N = {n}: efficient {gamma} outside brute force [{}, {}]",
                brute.lower, brute.gamma
            ));
        }
        assert!(
            gamma_low <= brute.gamma,
            "{we:?}, N = {n}: γ_low {gamma_low} above the brute force's γ {}",
            brute.gamma
        );
        match we {
            // Printed to one decimal: 1000.0 and 1536.3 within ±0.05 of the optimum's
            // bracket.
            ErrorWeight::Static1000 => assert!((gamma - printed).abs() < 0.05 + tolerance, "{we:?}, N = {n}: {gamma}"),
            ErrorWeight::Integrator100 if n == 30 => {
                assert!((gamma - printed).abs() < 0.05 + tolerance, "{we:?}, N = {n}: {gamma}")
            }
            ErrorWeight::Integrator100 => {
                assert!(printed < gamma_low, "{we:?}, N = {n}: printed {printed} ≥ γ_low {gamma_low}")
            }
        }
        if n <= 50 {
            let norm = full_information_closed_loop_norm(&augmented, &eff.controller);
            assert!(norm <= gamma * (1.0 + 1e-6), "{we:?}, N = {n}: closed loop ‖T‖∞ = {norm} above γ = {gamma}");
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// ‖T[η_r; w]→z‖∞ of the augmented plant under u = D·[x; η_r; w] (the printed gain).
fn full_information_closed_loop_norm(p: &preview_core::preview::AugmentedPlant, k: &Controller) -> f64 {
    let Controller::FullInformation { d, .. } = k else { panic!("expected a full-information gain") };
    let gain = Matrix::from_fn(d.len(), d[0].len(), |i, j| d[i][j]);
    let n = p.a.nrows();
    let (fx, fw) = (gain.as_ref().subcols(0, n).to_owned(), gain.as_ref().subcols(n, gain.ncols() - n).to_owned());
    let closed = preview_core::lti::StateSpace::new(
        &p.a + &p.b2 * &fx,
        &p.b1 + &p.b2 * &fw,
        &p.c1 + &p.d12 * &fx,
        &p.d11 + &p.d12 * &fw,
        p.domain,
    )
    .unwrap();
    closed.hinf_norm(1e-7).unwrap().value
}
