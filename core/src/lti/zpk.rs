//! Zero-pole-gain form `G(x) = k·Π(x − zᵢ)/Π(x − pⱼ)` and its conversion to and from
//! [`TransferFunction`].

use super::{TimeDomain, TransferFunction, poly, tf::check_sample_time};
use crate::error::{Error, Result};
use crate::linalg::c64;

/// How close (relative to `max(1, |λ|)`) two roots must be to count as a conjugate pair,
/// and how small an imaginary part must be for a root to count as real.
pub(super) const CONJUGATE_TOL: f64 = 1e-9;

/// `G(x) = gain·Π(x − zeros[i]) / Π(x − poles[j])` with `x = s` or `z`. Complex zeros
/// and poles come in conjugate pairs, so the transfer function has real coefficients.
#[derive(Debug, Clone, PartialEq)]
pub struct ZeroPoleGain {
    pub zeros: Vec<c64>,
    pub poles: Vec<c64>,
    pub gain: f64,
    pub domain: TimeDomain,
}

impl ZeroPoleGain {
    /// Checks that every value is finite, that complex zeros and poles come in conjugate
    /// pairs and that a discrete sample time is positive.
    pub fn new(zeros: Vec<c64>, poles: Vec<c64>, gain: f64, domain: TimeDomain) -> Result<Self> {
        let g = ZeroPoleGain { zeros, poles, gain, domain };
        g.to_transfer_function()?;
        Ok(g)
    }

    /// The transfer function `gain·Π(x − zᵢ) / Π(x − pⱼ)`, each conjugate pair `λ, λ̄`
    /// multiplied out as the real quadratic `x² − 2Re(λ)x + |λ|²`.
    pub fn to_transfer_function(&self) -> Result<TransferFunction> {
        if !self.gain.is_finite() {
            return Err(Error::NonFinite { what: "zero-pole-gain gain".into() });
        }
        if let TimeDomain::Discrete { ts } = self.domain {
            check_sample_time(ts)?;
        }
        let num = poly::scale(&real_polynomial(&self.zeros, "zeros")?, self.gain);
        TransferFunction::new(num, real_polynomial(&self.poles, "poles")?, self.domain)
    }
}

impl TransferFunction {
    /// The zeros and poles (roots of the numerator and denominator) and the gain
    /// `lead(num)/lead(den)`. A zero transfer function has no zeros and gain 0.
    pub fn to_zero_pole_gain(&self) -> Result<ZeroPoleGain> {
        let g = TransferFunction::new(self.num.clone(), self.den.clone(), self.domain)?;
        Ok(ZeroPoleGain { zeros: g.zeros()?, poles: g.poles()?, gain: g.num[0], domain: g.domain })
    }
}

/// `Π(x − λᵢ)` with real coefficients, or an error naming a complex root without its
/// conjugate partner among `roots` (`what` is "zeros" or "poles").
fn real_polynomial(roots: &[c64], what: &str) -> Result<Vec<f64>> {
    Ok(real_factors(roots, what)?.iter().fold(vec![1.0], |p, f| poly::mul(&p, f)))
}

/// The real factors of `Π(x − λᵢ)` in the order of `roots`: `[1, −r]` for a real root
/// `r`, `[1, −2Re(λ), |λ|²]` for a conjugate pair `λ, λ̄` (the mean of the two as given,
/// so that a pair that is conjugate to rounding gives real coefficients). An error names
/// a complex root without its partner (`what` is "zeros" or "poles").
pub(super) fn real_factors(roots: &[c64], what: &str) -> Result<Vec<Vec<f64>>> {
    let field = format!("zero-pole-gain {what}");
    if roots.iter().any(|r| !(r.re.is_finite() && r.im.is_finite())) {
        return Err(Error::NonFinite { what: field });
    }
    let close = |a: c64, b: c64| (a - b).norm() <= CONJUGATE_TOL * a.norm().max(1.0);
    let mut used = vec![false; roots.len()];
    let mut factors = Vec::new();
    for i in 0..roots.len() {
        if used[i] {
            continue;
        }
        used[i] = true;
        let r = roots[i];
        if r.im.abs() <= CONJUGATE_TOL * r.norm().max(1.0) {
            factors.push(vec![1.0, -r.re]);
            continue;
        }
        let Some(j) = (i + 1..roots.len()).find(|&j| !used[j] && close(roots[j], r.conj())) else {
            return Err(Error::input(
                field,
                format!("the complex value {r} has no conjugate partner {}", r.conj()),
                "list complex zeros and poles in conjugate pairs, so that the system has real coefficients",
            ));
        };
        used[j] = true;
        let mean = (r + roots[j].conj()) * 0.5;
        factors.push(vec![1.0, -2.0 * mean.re, mean.norm_sqr()]);
    }
    Ok(factors)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> c64 {
        c64::new(re, im)
    }

    #[test]
    fn zpk_to_tf_multiplies_out() {
        // 2(s + 3)/(s((s + 1)² + 100)) = (2s + 6)/(s³ + 2s² + 101s)
        let g = ZeroPoleGain::new(
            vec![c(-3.0, 0.0)],
            vec![c(-1.0, 10.0), c(0.0, 0.0), c(-1.0, -10.0)],
            2.0,
            TimeDomain::Continuous,
        )
        .unwrap();
        let tf = g.to_transfer_function().unwrap();
        assert_eq!(tf.num, vec![2.0, 6.0]);
        assert_eq!(tf.den, vec![1.0, 2.0, 101.0, 0.0]);
    }

    #[test]
    fn tf_to_zpk_round_trip() {
        let tf = TransferFunction::parse("100*(z-0.5)/(z^2-1.8*z+0.9)", Some(0.1)).unwrap();
        let g = tf.to_zero_pole_gain().unwrap();
        assert_eq!(g.gain, 100.0);
        assert!((g.zeros[0] - c(0.5, 0.0)).norm() < 1e-15);
        // Poles 0.9 ± 0.3j.
        assert!(g.poles.iter().all(|p| (p.re - 0.9).abs() < 1e-14 && (p.im.abs() - 0.3).abs() < 1e-14));
        let back = g.to_transfer_function().unwrap();
        for (a, b) in back.num.iter().chain(&back.den).zip(tf.num.iter().chain(&tf.den)) {
            assert!((a - b).abs() < 1e-13, "{back} vs {tf}");
        }
        let zero = TransferFunction::new(vec![0.0], vec![1.0, 1.0], TimeDomain::Continuous).unwrap();
        let g = zero.to_zero_pole_gain().unwrap();
        assert!(g.zeros.is_empty() && g.gain == 0.0);
    }

    #[test]
    fn unpaired_complex_root_is_an_error() {
        let e = ZeroPoleGain::new(vec![], vec![c(-1.0, 2.0), c(-1.0, 2.0)], 1.0, TimeDomain::Continuous).unwrap_err();
        assert!(e.to_string().contains("zero-pole-gain poles") && e.to_string().contains("conjugate"), "{e}");
        assert!(ZeroPoleGain::new(vec![c(f64::NAN, 0.0)], vec![], 1.0, TimeDomain::Continuous).is_err());
    }
}
