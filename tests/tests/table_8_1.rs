//! Thesis Table 8.1, H2 column, by brute force on the augmented plant (DESIGN §3):
//! plant (8.1) by exact Tustin, Wr = 1, z = [We·(Φr − zg); u], full information,
//! We = 1000 and We = 100/(1 − Z), N = 30, 50, 200. Reference values in
//! `data/table_8_1.json`.
//!
//! Tolerance: the references are given to three decimals, i.e. to ±5e-4 absolute
//! (≤ 2.1e-6 relative for the smallest, 239.588). We allow 1e-5 relative — five times
//! that rounding — which also covers the Riccati solutions' relative residual (< 1e-8
//! by the solver's own check) propagated through the trace formula. Each N = 200 design
//! (order 204) is solved once.

use preview_core::design::synthesize;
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
