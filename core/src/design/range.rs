//! The range of numbers a design's matrices may hold. The synthesis multiplies entries
//! together — `D'D`, `B'XB` with X of the size of `C'C`, `A'XA` — so products of four
//! entries must stay inside the doubles: entries up to [`LARGEST`] in size keep them
//! below 1e300 (the largest double is 1.8e308), where an entry of 1e300 would square to
//! infinity and come back as NaN. Numbers below the normal range (subnormals, under
//! 2.2e-308) carry only a few bits and vanish in any product, and the previewed-signal
//! weight Wr is inverted by the controller, so its entries must be large enough for
//! that; a setup's scalar weights are held to the same range, so that a control weight
//! whose square would underflow is refused by its field. Each refusal names the entry
//! and says how to rescale.
//!
//! Wr alone is a gain on the previewed signal whose size the H2 cost separates out
//! (docs/numerics.md): when its B and D entries lie outside the range, η_r is counted in
//! the power of two nearest below their largest ([`wr_unit`]), Wr's entries are checked
//! relative to it, and the efficient syntheses solve the problem in that unit (H2 by the
//! separation of its cost, H∞ with w in the same unit; the brute force refuses it).

use super::{Design, Rows, Weight, join};
use crate::error::{Error, Result, short};
use crate::linalg::to_rows;
use crate::lti::StateSpace;

/// The largest entry a design's matrices may hold (products of four stay below 1e300).
pub const LARGEST: f64 = 1e75;

/// The smallest non-zero gain a weight may be: products of four such stay above 1e-300,
/// inside the normal doubles (a control weight's square is D'D), and Wr's inverse, in
/// the controller, stays below [`LARGEST`].
pub(super) const SMALLEST_GAIN: f64 = 1e-75;

/// An error for a scalar weight `gain` (at `field`) whose size is outside
/// [`SMALLEST_GAIN`] … [`LARGEST`] (0 is a gain too).
pub(super) fn check_gain(gain: f64, field: &str) -> Result<()> {
    let why = "is so small that the synthesis' products of it (a control weight's square in D'D) underflow the doubles";
    check_entry(gain, field, SMALLEST_GAIN, why)
}

/// The unit η_r is counted in for the weight `wr`: 1 while the largest of its B and D
/// entries lies in [`SMALLEST_GAIN`] … [`LARGEST`] (or Wr is absent or zero), else the
/// power of two at or below that entry, which divides exactly.
pub(super) fn wr_unit(wr: &Option<Weight>) -> f64 {
    let largest = |rows: &[&Rows]| rows.iter().flat_map(|m| m.iter().flatten()).fold(0.0f64, |a, &x| a.max(x.abs()));
    let size = match wr {
        None => return 1.0,
        Some(Weight::Gain(d)) => largest(&[d]),
        Some(Weight::StateSpace { b, d, .. }) => largest(&[b, d]),
    };
    if size == 0.0 || (SMALLEST_GAIN..=LARGEST).contains(&size) { 1.0 } else { size.log2().floor().exp2() }
}

/// An error for the number `x` (at `entry`) above [`LARGEST`] in size, or non-zero and
/// below `smallest`, which `too_small` explains.
fn check_entry(x: f64, entry: &str, smallest: f64, too_small: &str) -> Result<()> {
    if x.abs() > LARGEST {
        return Err(Error::input(
            entry,
            format!(
                "{} is too large: the synthesis multiplies entries together (D'D, B'XB), and products of entries this size overflow the largest double (1.8e308)",
                short(x)
            ),
            format!("express the plant and weights in units that keep every entry below {}", short(LARGEST)),
        ));
    }
    if x != 0.0 && x.abs() < smallest {
        return Err(Error::input(
            entry,
            format!("{} {too_small}", short(x)),
            format!("write 0, or rescale so that the entry is at least {} in size", short(smallest)),
        ));
    }
    Ok(())
}

/// An error for the first entry of `rows` (named `field`) outside the range, if any.
fn check(rows: &Rows, field: &str, smallest: f64) -> Result<()> {
    check_in_unit(rows, field, smallest, 1.0)
}

/// As [`check`] for the entries divided by `unit` (a power of two, exact); an error then
/// says that it is relative to the unit.
fn check_in_unit(rows: &Rows, field: &str, smallest: f64, unit: f64) -> Result<()> {
    let why = if smallest > f64::MIN_POSITIVE {
        "is so small that its inverse (the controller inverts Wr) would overflow"
    } else {
        "is below the normal range of doubles (2.2e-308): it keeps only a few bits and every product with it underflows"
    };
    for (i, row) in rows.iter().enumerate() {
        for (j, &x) in row.iter().enumerate() {
            check_entry(x / unit, &format!("{field}[{i}][{j}]"), smallest, why).map_err(|e| relative(e, x, unit))?;
        }
    }
    Ok(())
}

/// An entry's error from [`check_entry`] on `x`/`unit` restated for `x` itself.
fn relative(e: Error, x: f64, unit: f64) -> Error {
    match e {
        Error::Input { field, problem, fix } if unit != 1.0 => Error::Input {
            field,
            problem: format!(
                "{} is {} times Wr's largest entry, by which η_r is counted; as a multiple of it, {problem}",
                short(x),
                short(x / unit)
            ),
            fix,
        },
        other => other,
    }
}

/// Every matrix of a weight (`field` names it); `smallest_d` bounds its D's non-zero
/// entries (A, B and C only need to be normal numbers). B and D are checked in the
/// unit `unit` ([`wr_unit`]; 1 for the other weights).
fn check_weight(w: &Option<Weight>, field: &str, smallest_d: f64, unit: f64) -> Result<()> {
    match w {
        None => Ok(()),
        Some(Weight::Gain(d)) => check_in_unit(d, field, smallest_d, unit),
        Some(Weight::StateSpace { a, b, c, d }) => {
            check(a, &join(field, "A"), f64::MIN_POSITIVE)?;
            check_in_unit(b, &join(field, "B"), f64::MIN_POSITIVE, unit)?;
            check(c, &join(field, "C"), f64::MIN_POSITIVE)?;
            check_in_unit(d, &join(field, "D"), smallest_d, unit)
        }
    }
}

/// An error naming the first entry of a setup's realised G (`field`, e.g. `setup.G`)
/// outside the range: checked as soon as G is read, before the setup computes with it
/// (robust tracking factors it with a Riccati equation of its own).
pub(super) fn check_realisation(sys: &StateSpace, field: &str) -> Result<()> {
    [(&sys.a, "A"), (&sys.b, "B"), (&sys.c, "C"), (&sys.d, "D")]
        .into_iter()
        .try_for_each(|(m, key)| check(&to_rows(m.as_ref()), &join(field, key), f64::MIN_POSITIVE))
}

/// An error naming the first entry of the plant or the weights outside the range.
pub(super) fn check_design(design: &Design) -> Result<()> {
    let p = &design.plant;
    let w = &design.weights;
    let checked = [(&p.a, "A"), (&p.b, "B"), (&p.c, "C"), (&p.d, "D")]
        .into_iter()
        .try_for_each(|(m, key)| check(m, &join("plant", key), f64::MIN_POSITIVE))
        .and_then(|()| check_weight(&w.wz, "weights.Wz", f64::MIN_POSITIVE, 1.0))
        .and_then(|()| check_weight(&w.ww, "weights.Ww", f64::MIN_POSITIVE, 1.0))
        .and_then(|()| check_weight(&w.wr, "weights.Wr", SMALLEST_GAIN, wr_unit(&w.wr)));
    // A setup's plant and weights are built from its fields: say so with the entry.
    match checked {
        Err(Error::Input { field, problem, fix }) if design.setup.is_some() => {
            Err(Error::Input { field: format!("setup (its {field})"), problem, fix })
        }
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_range_includes_its_limits() {
        let why = "is too small";
        for x in [LARGEST, -LARGEST, SMALLEST_GAIN, -SMALLEST_GAIN, 0.0] {
            assert!(check_entry(x, "e", SMALLEST_GAIN, why).is_ok(), "{x}");
        }
        for x in [1.01e75, -1.01e75, 9.9e-76, -9.9e-76] {
            assert!(check_entry(x, "e", SMALLEST_GAIN, why).is_err(), "{x}");
        }
    }

    #[test]
    fn a_refusal_says_why_and_relative_to_what() {
        let message = |e: Error| e.to_string();
        // A subnormal plant entry; a Wr entry whose inverse would overflow, in the
        // design's unit and relative to Wr's largest entry.
        let subnormal = message(check(&vec![vec![5e-324]], "plant.A", f64::MIN_POSITIVE).unwrap_err());
        assert!(subnormal.starts_with("plant.A[0][0]: 5e-324 is below the normal range"), "{subnormal}");
        let tiny = message(check_in_unit(&vec![vec![1e-80]], "weights.Wr", SMALLEST_GAIN, 1.0).unwrap_err());
        assert!(tiny.starts_with("weights.Wr[0][0]: 1e-80 is so small that its inverse"), "{tiny}");
        let wr = vec![vec![1e300, 0.0], vec![0.0, 1e200]];
        let unit = wr_unit(&Some(Weight::Gain(wr.clone())));
        let relative = message(check_in_unit(&wr, "weights.Wr", SMALLEST_GAIN, unit).unwrap_err());
        assert!(relative.starts_with("weights.Wr[1][1]: 1e200 is "), "{relative}");
        assert!(relative.contains("times Wr's largest entry") && relative.contains("its inverse"), "{relative}");
    }

    /// A small plain design (no setup) with `weights`.
    fn plain(weights: serde_json::Value) -> Result<Design> {
        Design::from_value(&serde_json::json!({
            "Ts": 1.0, "preview": 2, "norm": "h2", "information": "full", "weights": weights,
            "plant": {"A": [[0.5]], "B": [[0.0, 1.0]], "C": [[1.0], [0.0]], "D": [[-1.0, 0.0], [0.0, 1.0]],
                      "inputs": {"r": 1, "w": 0, "u": 1}, "outputs": {"z": 2, "y": 0}}
        }))
    }

    #[test]
    fn every_weight_is_checked_and_named_as_the_design_gives_it() {
        let field = |weights| match check_design(&plain(weights).unwrap()) {
            Err(Error::Input { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        assert_eq!(field(serde_json::json!({"Wz": [[1.0, 0.0], [0.0, 1e300]]})), "weights.Wz[1][1]");
        assert_eq!(
            field(serde_json::json!({"Wr": {"A": [[5e-324]], "B": [[1.0]], "C": [[1.0]], "D": [[1.0]]}})),
            "weights.Wr.A[0][0]"
        );
        assert_eq!(
            field(serde_json::json!({"Wr": {"A": [[0.5]], "B": [[1.0]], "C": [[1e300]], "D": [[1.0]]}})),
            "weights.Wr.C[0][0]"
        );
        assert!(check_design(&plain(serde_json::json!({"Wz": [[2.0, 0.0], [0.0, 1.0]]})).unwrap()).is_ok());
    }

    #[test]
    fn eta_is_counted_in_another_unit_only_outside_the_range() {
        let gain = |x: f64| Some(Weight::Gain(vec![vec![x, 0.0], vec![0.0, 0.5 * x]]));
        for x in [1.0, 3.0, -7.5, LARGEST, SMALLEST_GAIN, 1e-70] {
            assert_eq!(wr_unit(&gain(x)), 1.0, "Wr {x}");
        }
        assert_eq!((wr_unit(&None), wr_unit(&gain(0.0))), (1.0, 1.0));
        // Outside: the power of two at or below the largest entry, so Wr/unit is in [1, 2).
        for (x, unit) in
            [(1e308, 2f64.powi(1023)), (-3e80, 2f64.powi(267)), (1e-300, 2f64.powi(-997)), (5e-324, 5e-324)]
        {
            assert_eq!(wr_unit(&gain(x)), unit, "Wr {x}");
            assert!((1.0..2.0).contains(&(x.abs() / unit)), "Wr {x}");
        }
        // A state-space Wr: its B and D count, its C does not (C is checked as it is).
        let ss = |b: f64, c: f64, d: f64| {
            Some(Weight::StateSpace { a: vec![vec![0.5]], b: vec![vec![b]], c: vec![vec![c]], d: vec![vec![d]] })
        };
        assert_eq!(wr_unit(&ss(1e300, 1.0, 1.0)), 2f64.powi(996));
        assert_eq!(wr_unit(&ss(1.0, 1e300, 1.0)), 1.0);
        assert_eq!(wr_unit(&ss(1.0, 1.0, 1e-100)), 1.0);
    }
}
