//! The second Newton refinement, on the caller's own equation (`Balanced::polish`), on
//! an equation where balancing alone leaves the caller's residual high.
//!
//! `wide_scaling_dare.json` is the H2 estimation DARE of a random preview design (order
//! 13, three measurements; the design the randomised cross-check numbers 231), written
//! out exactly. Its states need a balancing range of 2²⁴: after the refinement in
//! balanced coordinates the balanced residual is 6e-16 but the caller's is 3.4e-10,
//! because the balanced residual is normwise in the scaled coordinates and the small
//! entries of X that the scaling stretches keep relative errors. The refinement brings
//! it to 2e-16.

use super::{Data, residual_floor};
use crate::linalg::{Matrix, from_rows};
use crate::riccati::DareMethod;

fn wide_scaling_dare() -> Data {
    let v: serde_json::Value = serde_json::from_str(include_str!("wide_scaling_dare.json")).unwrap();
    let m = |key: &str| -> Matrix {
        let rows: Vec<Vec<f64>> = serde_json::from_value(v[key].clone()).unwrap();
        from_rows(key, &rows).unwrap()
    };
    Data { a: m("a"), b: m("b"), q: m("q"), r: m("r"), l: m("l") }
}

#[test]
fn a_widely_balanced_equation_reaches_the_floor_in_the_callers_coordinates() {
    let data = wide_scaling_dare();
    let sol = data.solve();
    let d = sol.diagnostics;
    assert!(d.scaling_range >= 2f64.powi(20), "the fixture no longer needs a wide balancing: {d:?}");
    let floor = residual_floor(&data, &sol.x).max(1e-13);
    assert!(d.relative_residual < floor && d.balanced_residual < floor, "{d:?}");
    // Doubling's result fails the checks here and the Schur method's is at the floor in
    // balanced coordinates already: no step there, one on the caller's equation.
    assert_eq!((d.method, d.refinement_steps), (DareMethod::Schur, 1), "{d:?}");
}
