//! Thesis Table 8.1: plant (8.1) by exact Tustin, Wr = 1, z = [We·(r(k−N) − G·u); u],
//! full information, We = 1000 and We = 100/(1 − Z), N = 30, 50, 200.
//!
//! Two data files:
//! - `tests/data/table_8_1_reference.json`, written by `scripts/reference/table_8_1.py` (scipy's
//!   DARE and Lyapunov solvers on the augmented plant, mpmath for the non-causal limit and
//!   γ_low; tool versions inside): the H2 norms, γ%,imp and γ_low in full precision;
//! - `tests/data/table_8_1.json`: the thesis' printed values (one decimal) and the printed values
//!   an independent computation contradicts, each with its reason.
//!
//! The Rust routes are checked against the reference to a tolerance derived from the
//! conditioning of the problem; the printed values are checked at their printed precision.

mod support;

use preview_core::h2;
use preview_core::hinf::optimal_hinf_full_information as efficient_hinf;
use preview_core::linalg::{Matrix, eye, from_row_slice, hstack, inverse, solve};
use preview_core::lti::StateSpace;
use preview_core::preview::Information;
use preview_core::preview::PreviewProblem;
use preview_core::regulator::{h2_full_information, optimal_hinf_full_information};
use serde_json::Value;
use support::plants::{chapter8_continuous, tustin};
use support::reference::{ErrorWeight, data, table81_design, table81_design_with};

/// Relative agreement with the scipy reference. Both sides solve DAREs by backward-stable
/// methods, so each cost carries a relative error of about κ·ε, where κ, the condition
/// of the DARE, is ~1e5 for this realisation (B ~ 1e−10 against C ~ 1e2 after the 1 ms
/// Tustin); 1e5·2.2e−16 ≈ 2e−11 per solve. 1e−8 allows a factor of ~500 on that
/// estimate and is still 10⁴ times below the last printed digit (5e−5 relative).
const REFERENCE_RTOL: f64 = 1e-8;

/// The same for γ%,imp, a ratio of cost differences: (J0 − JN)/(J0 − J∞) loses the
/// digits that J0 and JN share. For We = 1000 they share ~3 (J0 ≈ 1.000e6,
/// J0 − J30 ≈ 2.5e3), so its relative error is ~1e3 × that of J, i.e. ~1e−8 × 1e3 = 1e−5.
const PERCENT_RTOL: f64 = 1e-5;

/// How far below the true supremum the crate's γ_low may stop. Every value it returns is
/// σ̄ at some frequency, so it never exceeds the supremum; its level-set iteration stops
/// when the pencil has no eigenvalue within 1e-6 of the unit circle at a level just above
/// the best value, and at a peak as flat as this one (θ ≈ 0.065) that leaves it a few
/// 1e-7 below (3e-7 observed). 1e-6 bounds that and is 100 times below the γ search's
/// tolerance, which is what γ_low serves.
const GAMMA_LOW_RTOL: f64 = 1e-6;

/// A printed one-decimal value stands for the interval ± this around it.
const HALF_PRINTED_UNIT: f64 = 0.05;

struct Reference {
    we: ErrorWeight,
    preview: usize,
    h2_norm: f64,
    gamma_imp_percent: f64,
    infinite_preview: f64,
    gamma_low: f64,
}

/// Every case of the reference file; fails unless it has the four N of each weight.
fn references() -> Vec<Reference> {
    let d = data("table_8_1_reference.json");
    assert_eq!(d["generator"], "scripts/reference/table_8_1.py");
    let mut out = Vec::new();
    for w in d["weights"].as_array().unwrap() {
        let we = ErrorWeight::from_label(w["we"].as_str().unwrap());
        for c in w["cases"].as_array().unwrap() {
            out.push(Reference {
                we,
                preview: c["preview"].as_u64().unwrap() as usize,
                h2_norm: c["h2_norm"].as_f64().unwrap(),
                gamma_imp_percent: c["gamma_imp_percent"].as_f64().unwrap(),
                infinite_preview: w["h2_norm_infinite_preview"].as_f64().unwrap(),
                gamma_low: w["gamma_low"].as_f64().unwrap(),
            });
        }
    }
    assert_eq!(out.len(), 8, "two weights × N = 0, 30, 50, 200");
    out
}

fn reference(we: ErrorWeight, n: usize) -> Reference {
    references().into_iter().find(|r| r.we == we && r.preview == n).expect("a reference for every printed case")
}

fn problem(we: ErrorWeight, n: usize) -> PreviewProblem {
    table81_design(we, n).to_problem().unwrap()
}

fn relative(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

#[test]
fn h2_column_by_brute_force() {
    for r in references() {
        let gp = problem(r.we, r.preview).augmented().unwrap().generalised_plant().unwrap();
        let norm = h2_full_information(&gp).unwrap().norm;
        let e = relative(norm, r.h2_norm);
        assert!(e <= REFERENCE_RTOL, "{:?}, N = {}: {norm} vs {} (rel {e:.1e})", r.we, r.preview, r.h2_norm);
    }
}

#[test]
fn h2_column_and_gamma_imp_efficiently() {
    for r in references() {
        let design = h2::synthesise(&problem(r.we, r.preview), Information::Full).unwrap();
        let (a, n) = (&design.analysis, r.preview);
        let what = format!("{:?}, N = {n}", r.we);
        assert!(relative(design.norm, r.h2_norm) <= REFERENCE_RTOL, "{what}: {} vs {}", design.norm, r.h2_norm);
        assert!(
            relative(a.infinite_preview_norm(), r.infinite_preview) <= REFERENCE_RTOL,
            "{what}: N → ∞ limit {} vs {}",
            a.infinite_preview_norm(),
            r.infinite_preview
        );
        let pct = a.gamma_imp_percent(n);
        assert!(
            (pct - r.gamma_imp_percent).abs() <= PERCENT_RTOL * 100.0,
            "{what}: γ%,imp {pct} vs {}",
            r.gamma_imp_percent
        );
    }
}

/// A printed value and what this code base (or the reference) says it should be.
struct Printed<'a> {
    case: &'a Value,
    quantity: &'a str,
    /// The interval the true value lies in.
    bracket: (f64, f64),
}

/// Each printed value either agrees at its printed precision (its interval meets the
/// computed bracket) or is listed as a discrepancy, and each listed one really disagrees.
fn check_printed(printed: &[Printed], discrepancies: &[Value]) {
    for p in printed {
        let value = p.case[p.quantity].as_f64().unwrap();
        let (we, n) = (p.case["we"].as_str().unwrap(), p.case["preview"].as_u64().unwrap());
        let listed = discrepancies.iter().any(|d| d["we"] == we && d["preview"] == n && d["quantity"] == p.quantity);
        let agrees = value + HALF_PRINTED_UNIT >= p.bracket.0 && value - HALF_PRINTED_UNIT <= p.bracket.1;
        let (lo, hi) = p.bracket;
        assert!(
            agrees != listed,
            "We = {we}, N = {n}: printed {} = {value}, computed [{lo}, {hi}]: {}",
            p.quantity,
            if listed { "listed as a discrepancy but agrees" } else { "disagrees and is not listed" }
        );
    }
}

/// The printed H2 norms and γ%,imp against the reference values.
#[test]
fn printed_h2_values_at_their_precision() {
    let d = data("table_8_1.json");
    let cases = d["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 6, "two weights × N = 30, 50, 200");
    let discrepancies = d["discrepancies"].as_array().unwrap();
    let mut printed = Vec::new();
    for case in cases {
        let r = reference(
            ErrorWeight::from_label(case["we"].as_str().unwrap()),
            case["preview"].as_u64().unwrap() as usize,
        );
        printed.push(Printed { case, quantity: "h2_norm", bracket: (r.h2_norm, r.h2_norm) });
        printed.push(Printed {
            case,
            quantity: "gamma_imp_percent",
            bracket: (r.gamma_imp_percent, r.gamma_imp_percent),
        });
    }
    check_printed(&printed, discrepancies);
}

/// H∞ column: the efficient optimal γ against the brute-force bisection on the augmented
/// plant (order 3 + N, +1 with the integrating We) and against γ_low from the reference
/// generator, which bounds every controller from below; then the printed levels at
/// their precision.
///
/// Both searches bracket γ_opt ([lower, γ], each within a relative 1e-4): the brackets
/// must overlap, and neither may end below the reference γ_low. At N = 200 only the
/// efficient search runs (the brute force would be order 204).
#[test]
fn hinf_column() {
    let d = data("table_8_1.json");
    let cases = d["cases"].as_array().unwrap();
    let mut printed = Vec::new();
    for case in cases {
        let we = ErrorWeight::from_label(case["we"].as_str().unwrap());
        let n = case["preview"].as_u64().unwrap() as usize;
        let r = reference(we, n);
        let pr = problem(we, n);
        let eff = efficient_hinf(&pr).unwrap();
        let (lo, hi) = (eff.lower, eff.design.gamma);
        let what = format!("{we:?}, N = {n}");
        // γ_low is a bound on γ_opt: the search may not find a feasible level below it.
        assert!(hi >= r.gamma_low * (1.0 - REFERENCE_RTOL), "{what}: γ = {hi} below γ_low = {}", r.gamma_low);
        let low = eff.gamma_low.gamma;
        assert!(
            low <= r.gamma_low * (1.0 + REFERENCE_RTOL) && low >= r.gamma_low * (1.0 - GAMMA_LOW_RTOL),
            "{what}: γ_low {low} vs reference {}",
            r.gamma_low
        );
        if n <= 50 {
            let gp = pr.augmented().unwrap().generalised_plant().unwrap();
            let brute = optimal_hinf_full_information(&gp).unwrap();
            assert!(
                lo <= brute.gamma && brute.lower <= hi,
                "{what}: [{lo}, {hi}] vs [{}, {}]",
                brute.lower,
                brute.gamma
            );
        }
        printed.push((case, (lo.max(r.gamma_low), hi)));
    }
    let printed: Vec<Printed> =
        printed.iter().map(|(case, bracket)| Printed { case, quantity: "hinf_norm", bracket: *bracket }).collect();
    check_printed(&printed, d["discrepancies"].as_array().unwrap());
}

/// G of (8.1) in the controllable companion form that `scipy.signal.tf2ss` and MATLAB's
/// `tf2ss` give: A = [−a₁, −a₂, −a₃; 1, 0, 0; 0, 1, 0], B = e₁, C ≈ 1e-8 (the 1 ms
/// plant's numerator), reached from the project's realisation by x = T·x_c with
/// T = W·W_c⁻¹ (W, W_c the controllability matrices; the coefficients by Cayley–Hamilton,
/// W·[−a₃; −a₂; −a₁] = A³b).
fn companion_form() -> StateSpace {
    let g = tustin(&chapter8_continuous(), 0.001);
    let controllability = |a: &Matrix, b: &Matrix| hstack(&[b, &(a * b), &(a * a * b)]);
    let w = controllability(&g.a, &g.b);
    let coefficients = solve(&w, &(&g.a * &g.a * &g.a * &g.b), "W").unwrap();
    let (a3, a2, a1) = (-coefficients[(0, 0)], -coefficients[(1, 0)], -coefficients[(2, 0)]);
    let ac = from_row_slice(3, 3, &[-a1, -a2, -a3, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    let bc = from_row_slice(3, 1, &[1.0, 0.0, 0.0]);
    let t = &w * inverse(&controllability(&ac, &bc), "W_c").unwrap();
    StateSpace::new(ac, bc, &g.c * &t, g.d.clone(), g.domain).unwrap()
}

/// G in the coordinates x = s·x′: (A, B/s, C·s, D).
fn scaled(g: &StateSpace, s: f64) -> StateSpace {
    let t = faer::Scale(s) * eye(g.order());
    StateSpace::new(g.a.clone(), faer::Scale(1.0 / s) * &g.b, &g.c * &t, g.d.clone(), g.domain).unwrap()
}

/// The project's realisation of G, the companion form and the companion form in
/// x = 10⁻⁴·x′ and x = 10⁴·x′.
fn realisations() -> [(&'static str, StateSpace); 4] {
    let companion = companion_form();
    assert!(companion.c.norm_l2() < 1e-6, "the companion form's C is tiny: {:?}", companion.c);
    [
        ("project", tustin(&chapter8_continuous(), 0.001)),
        ("companion", companion.clone()),
        ("companion, x = 1e-4·x′", scaled(&companion, 1e-4)),
        ("companion, x = 1e4·x′", scaled(&companion, 1e4)),
    ]
}

/// The H∞ column does not depend on G's state coordinates: the project's realisation, the
/// companion form (B ~ 1, C ~ 1e-8), and the companion form in x = 10⁻⁴·x′ and x = 10⁴·x′
/// give 1000.0 (We = 1000, N = 30), 1536.25 (We = 100/(1 − Z), N = 30; the bracket
/// [1536.23, 1536.33] of the project's realisation) and 1331.742 (N = 50, the
/// frequency-wise bound of `hinf_column`) to 2e-4, by the efficient search and, for
/// N = 30, by the brute force on the augmented plant (which balances that plant first:
/// unbalanced, the companion form in x = 10⁻⁴·x′ reads as having a pencil zero at z = 1).
#[test]
fn hinf_column_in_other_realisations() {
    let realisations = realisations();
    let cases = [
        (ErrorWeight::Static1000, 30, 1000.0),
        (ErrorWeight::Integrator100, 30, 1536.25),
        (ErrorWeight::Integrator100, 50, 1331.742),
    ];
    for (name, g) in &realisations {
        for (we, n, expected) in cases {
            let pr = table81_design_with(g, we, n).to_problem().unwrap();
            let gamma = efficient_hinf(&pr).unwrap().design.gamma;
            eprintln!("{name}, {we:?}, N = {n}: efficient γ_opt = {gamma:.6}");
            assert!(relative(gamma, expected) < 2e-4, "{name}, {we:?}, N = {n}: γ_opt = {gamma}, expected {expected}");
            if n == 30 {
                let gp = pr.augmented().unwrap().generalised_plant().unwrap();
                let brute = optimal_hinf_full_information(&gp).unwrap().gamma;
                eprintln!("{name}, {we:?}, N = {n}: brute-force γ_opt = {brute:.6}");
                assert!(
                    relative(brute, expected) < 2e-4,
                    "{name}, {we:?}, N = {n}: brute force {brute}, expected {expected}"
                );
            }
        }
    }
}
