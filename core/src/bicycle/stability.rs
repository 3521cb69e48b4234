//! The rigid Whipple bicycle's eigenvalues against forward speed, told apart by mode —
//! the figure of Meijaard et al. (2007), Fig. 3 (thesis App. C.1) — with the weave and
//! capsize speeds that bound its self-stable range.
//!
//! At rest the four eigenvalues are real (±√ of the inverted double pendulum's). The two
//! positive ones meet and become the complex weave pair; of the two negative ones the
//! larger is the capsize mode (near zero at speed, crossing it at the capsize speed) and
//! the smaller the castering mode. [`modes`] labels the eigenvalues at one speed so.

use super::ParameterSet;
use super::whipple::WhippleMatrices;
use crate::error::{Error, Result};
use faer::c64;
use serde::{Deserialize, Serialize};

/// |Im λ| below this share of |λ| counts as real (the eigensolver's rounding).
const REAL_TOLERANCE: f64 = 1e-9;

/// The eigenvalues of the rigid model on a grid of forward speeds, by mode, and the
/// bounds of its self-stable range (all in 1/s and m/s).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct EigenvalueSweep {
    /// Which parameter set: "benchmark" or "thesis".
    pub parameters: String,
    /// The forward speeds v, evenly spaced from 0.
    pub speeds: Vec<f64>,
    /// Re λ of the two weave eigenvalues at each speed: two real ones below the speed
    /// where they meet, the common real part of the pair above it.
    pub weave_real: [Vec<f64>; 2],
    /// |Im λ| of the weave pair (0 where its eigenvalues are real).
    pub weave_imag: Vec<f64>,
    /// The capsize eigenvalue (real).
    pub capsize: Vec<f64>,
    /// The castering eigenvalue (real).
    pub castering: Vec<f64>,
    /// The weave speed: above it the weave pair is damped.
    pub weave_speed: f64,
    /// The capsize speed: above it the capsize mode grows.
    pub capsize_speed: f64,
}

/// The rigid model's eigenvalues at one speed, by mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Modes {
    /// The weave pair (or the two real eigenvalues that become it), larger real part first.
    pub weave: [c64; 2],
    pub capsize: f64,
    pub castering: f64,
}

/// Labels the four eigenvalues `values` (sorted by real part, as
/// [`WhippleMatrices::eigenvalues`] gives them) by mode: a complex pair is the weave;
/// with none, the two largest are. Of the other two the larger is capsize. Two complex
/// pairs cannot be told apart and are an error.
pub fn modes(values: &[c64], speed: f64) -> Result<Modes> {
    let is_real = |e: &c64| e.im.abs() <= REAL_TOLERANCE * e.norm().max(1.0);
    let (real, complex): (Vec<c64>, Vec<c64>) = values.iter().partition(|e| is_real(e));
    let (weave, others) = match (real.as_slice(), complex.as_slice()) {
        ([r0, r1], [c0, c1]) => ([*c0, *c1], [r0.re, r1.re]),
        ([r0, r1, r2, r3], []) => ([*r3, *r2], [r0.re, r1.re]),
        _ => {
            return Err(Error::numerical(
                format!("the bicycle's eigenvalues at {speed} m/s"),
                format!(
                    "are {} real and {} complex, not the weave pair with two real modes",
                    real.len(),
                    complex.len()
                ),
            ));
        }
    };
    Ok(Modes { weave, castering: others[0].min(others[1]), capsize: others[0].max(others[1]) })
}

/// The rigid model of `set` at `points` speeds from 0 to `v_max` (m/s), with its weave
/// and capsize speeds found by bisection on the sign of the largest real part
/// ([`WhippleMatrices::stable_speed_range`]).
pub fn eigenvalue_sweep(set: ParameterSet, v_max: f64, points: usize) -> Result<EigenvalueSweep> {
    if !(v_max.is_finite() && v_max > 0.0) {
        return Err(Error::input("v_max", format!("{v_max} m/s is not a top speed"), "give a speed above 0, e.g. 10"));
    }
    if points < 2 {
        return Err(Error::input(
            "points",
            format!("{points} speeds draw no curve"),
            "give two speeds or more, e.g. 201",
        ));
    }
    let rigid = WhippleMatrices::new(&set.parameters().whipple)?;
    let (weave_speed, capsize_speed) = rigid.stable_speed_range(v_max)?;
    let speeds: Vec<f64> = (0..points).map(|i| v_max * i as f64 / (points - 1) as f64).collect();
    let mut sweep = EigenvalueSweep {
        parameters: set.name().into(),
        speeds: Vec::with_capacity(points),
        weave_real: [Vec::with_capacity(points), Vec::with_capacity(points)],
        weave_imag: Vec::with_capacity(points),
        capsize: Vec::with_capacity(points),
        castering: Vec::with_capacity(points),
        weave_speed,
        capsize_speed,
    };
    for v in speeds {
        let m = modes(&rigid.eigenvalues(v)?, v)?;
        sweep.speeds.push(v);
        sweep.weave_real[0].push(m.weave[0].re);
        sweep.weave_real[1].push(m.weave[1].re);
        sweep.weave_imag.push(m.weave[0].im.abs());
        sweep.capsize.push(m.capsize);
        sweep.castering.push(m.castering);
    }
    Ok(sweep)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sweep(set: ParameterSet) -> EigenvalueSweep {
        eigenvalue_sweep(set, 10.0, 201).unwrap()
    }

    /// The sweep's value at speed `v` (a grid point).
    fn at(s: &EigenvalueSweep, series: &[f64], v: f64) -> f64 {
        series[s.speeds.iter().position(|&x| (x - v).abs() < 1e-12).unwrap()]
    }

    #[test]
    fn benchmark_weave_and_capsize_speeds_are_meijaards() {
        // Meijaard et al. (2007), §6: v_w ≈ 4.292 m/s, v_c ≈ 6.024 m/s.
        let s = sweep(ParameterSet::Benchmark);
        assert!((s.weave_speed - 4.292).abs() < 1e-3, "weave {}", s.weave_speed);
        assert!((s.capsize_speed - 6.024).abs() < 1e-3, "capsize {}", s.capsize_speed);
        assert_eq!(s.parameters, "benchmark");
    }

    #[test]
    fn the_weave_is_damped_only_above_the_weave_speed_and_capsize_grows_above_its_own() {
        for set in [ParameterSet::Benchmark, ParameterSet::Thesis] {
            let s = sweep(set);
            for (i, &v) in s.speeds.iter().enumerate() {
                assert_eq!(s.weave_real[0][i] < 0.0, v > s.weave_speed, "{set:?} weave at {v}");
                assert_eq!(s.capsize[i] > 0.0, v > s.capsize_speed, "{set:?} capsize at {v}");
                assert!(s.castering[i] < s.capsize[i], "{set:?} at {v}");
            }
        }
    }

    #[test]
    fn at_rest_the_modes_are_the_inverted_pendulums_and_the_weave_oscillates_at_speed() {
        // Meijaard et al. (2007), Table 2 at v = 0: ±3.13164324790656 and ±5.53094371765393.
        let s = sweep(ParameterSet::Benchmark);
        let close = |a: f64, b: f64| (a - b).abs() < 1e-10;
        assert!(close(s.weave_real[0][0], 5.53094371765393) && close(s.weave_real[1][0], 3.13164324790656));
        assert!(close(s.capsize[0], -3.13164324790656) && close(s.castering[0], -5.53094371765393));
        assert_eq!(s.weave_imag[0], 0.0);
        // At 5 m/s (Table 2): the weave −0.77534188219585 ± 4.46486771378823i, capsize
        // −0.32286642900409, castering −14.07838969279822.
        for weave in &s.weave_real {
            assert!(close(at(&s, weave, 5.0), -0.77534188219585));
        }
        assert!(close(at(&s, &s.weave_imag, 5.0), 4.46486771378823));
        assert!(close(at(&s, &s.capsize, 5.0), -0.32286642900409));
        assert!(close(at(&s, &s.castering, 5.0), -14.07838969279822));
    }

    #[test]
    fn a_sweep_without_speeds_names_the_field() {
        let e = eigenvalue_sweep(ParameterSet::Thesis, f64::NAN, 201).unwrap_err();
        assert!(e.to_string().starts_with("v_max:"), "{e}");
        let e = eigenvalue_sweep(ParameterSet::Thesis, 10.0, 1).unwrap_err();
        assert!(e.to_string().starts_with("points:"), "{e}");
    }
}
