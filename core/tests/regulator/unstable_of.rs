//! An unstable ng = 3 plant with N = 5 whose disturbance w reaches both z and y
//! (`tests/data/designs/of_ng3_n5_unstable.json`): the brute force must agree with the
//! efficient synthesis and with the values of an independent solver (a QZ-based DARE
//! and SLICOT's SB10DD on the same augmented plant): H2 output feedback 11.559100817,
//! H∞ optimal output feedback 13.7951, full information 1.25856.

use preview_core::design::{Design, SynthesisResult, synthesise};
use serde_json::{Value, json};

fn design(norm: &str, information: &str, method: &str) -> Design {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/data/designs/of_ng3_n5_unstable.json");
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    v["norm"] = json!(norm);
    v["information"] = json!(information);
    v["method"] = json!(method);
    Design::from_value(&v).unwrap()
}

fn run(norm: &str, information: &str, method: &str) -> SynthesisResult {
    let d = design(norm, information, method);
    synthesise(&d, &|| 0.0).unwrap_or_else(|e| panic!("{norm} {information} {method}: {e}"))
}

#[test]
fn h2_output_feedback_brute_force_matches_the_reference() {
    for method in ["brute-force", "efficient"] {
        let r = run("h2", "output", method);
        let err = (r.closed_loop_norm - 11.559100817).abs() / 11.559100817;
        assert!(err < 1e-9, "{method}: {} (relative error {err:e})", r.closed_loop_norm);
    }
}

/// The optimal levels to the search tolerance (1e-4 relative) plus the reference's
/// printed digits.
#[test]
fn hinf_optima_match_the_reference() {
    for (information, reference) in [("output", 13.7951), ("full", 1.25856)] {
        for method in ["brute-force", "efficient"] {
            let r = run("hinf", information, method);
            let err = (r.closed_loop_norm - reference).abs() / reference;
            assert!(err < 1.5e-4, "{information} {method}: γ = {} vs {reference} ({err:e})", r.closed_loop_norm);
        }
    }
}
