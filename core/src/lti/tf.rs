//! Transfer functions as ratios of polynomials in s or z.

use std::fmt;

use super::{TimeDomain, poly};
use crate::error::{Error, Result};
use crate::linalg::c64;

/// A SISO transfer function `num(x)/den(x)` with `x = s` (continuous) or `x = z`
/// (discrete). Coefficients are stored highest power first, as in `[1, 2, 101]` for
/// `s² + 2s + 101`. Built by [`TransferFunction::new`] the denominator is monic and
/// neither polynomial has leading zeros.
#[derive(Debug, Clone, PartialEq)]
pub struct TransferFunction {
    pub num: Vec<f64>,
    pub den: Vec<f64>,
    pub domain: TimeDomain,
}

impl TransferFunction {
    /// `num/den` after checking that the coefficients are finite, the denominator is not
    /// zero and a discrete sample time is positive. Leading zeros are dropped and both
    /// polynomials are divided by the leading denominator coefficient (monic `den`).
    pub fn new(num: Vec<f64>, den: Vec<f64>, domain: TimeDomain) -> Result<Self> {
        let field = "transfer function";
        if num.iter().chain(&den).any(|c| !c.is_finite()) {
            return Err(Error::NonFinite { what: format!("{field} coefficients") });
        }
        if poly::is_zero(&den) {
            return Err(Error::input(
                field,
                "the denominator is zero",
                "give a denominator with a non-zero coefficient",
            ));
        }
        if let TimeDomain::Discrete { ts } = domain {
            check_sample_time(ts)?;
        }
        let den = poly::trim(&den);
        let lead = den[0];
        Ok(TransferFunction { num: poly::scale(&num, 1.0 / lead), den: poly::scale(&den, 1.0 / lead), domain })
    }

    /// The variable's name: `s` (continuous) or `z` (discrete).
    pub fn variable(&self) -> char {
        if self.domain.is_discrete() { 'z' } else { 's' }
    }

    /// `num(x)/den(x)` at a complex point `x`.
    pub fn evaluate(&self, x: c64) -> c64 {
        poly::eval(&self.num, x) / poly::eval(&self.den, x)
    }

    /// The poles: the roots of the denominator (eigenvalues of its companion matrix).
    pub fn poles(&self) -> Result<Vec<c64>> {
        poly::roots(&self.den)
    }

    /// The (finite) zeros: the roots of the numerator. A zero transfer function has none.
    pub fn zeros(&self) -> Result<Vec<c64>> {
        poly::roots(&self.num)
    }

    /// Whether `deg num ≤ deg den`, i.e. the system has a state-space realisation.
    pub fn is_proper(&self) -> bool {
        poly::is_zero(&self.num) || poly::degree(&self.num) <= poly::degree(&self.den)
    }

    /// The steady-state gain: `G(0)` for a continuous system, `G(1)` for a discrete one.
    /// A pole at that point (an integrator) makes it infinite, reported as an error.
    pub fn dc_gain(&self) -> Result<f64> {
        let point = if self.domain.is_discrete() { 1.0 } else { 0.0 };
        let den = poly::eval(&self.den, c64::new(point, 0.0)).re;
        if den == 0.0 {
            return Err(Error::input(
                "transfer function",
                format!("it has a pole at {} = {point} (an integrator), so its DC gain is infinite", self.variable()),
                "remove the integrator, or look at the gain of the rest of the system",
            ));
        }
        Ok(poly::eval(&self.num, c64::new(point, 0.0)).re / den)
    }
}

/// A sample time must be a positive finite number of seconds.
pub(crate) fn check_sample_time(ts: f64) -> Result<()> {
    if ts.is_finite() && ts > 0.0 {
        Ok(())
    } else {
        Err(Error::input(
            "Ts",
            format!("sample time {ts} is not a positive number"),
            "give the sample time in seconds, e.g. 0.001",
        ))
    }
}

/// A coefficient in the shortest form that reads back exactly: plain decimals for
/// moderate magnitudes, exponent notation (`1e-8`) otherwise.
pub(super) fn number(c: f64) -> String {
    let a = c.abs();
    if a == 0.0 || (1e-4..1e6).contains(&a) { format!("{c}") } else { format!("{c:e}") }
}

/// A polynomial as `2 s^2 - s + 0.5`, highest power first, zero terms omitted.
fn polynomial(p: &[f64], x: char) -> String {
    let p = poly::trim(p);
    let n = p.len() - 1;
    let mut out = String::new();
    for (i, &c) in p.iter().enumerate().filter(|(_, c)| **c != 0.0) {
        let power = n - i;
        let sign = if c < 0.0 { "-" } else { "+" };
        if out.is_empty() {
            out.push_str(if c < 0.0 { "-" } else { "" });
        } else {
            out.push_str(&format!(" {sign} "));
        }
        let mag = c.abs();
        match (power, mag == 1.0) {
            (0, _) => out.push_str(&number(mag)),
            (_, true) => {}
            (_, false) => out.push_str(&format!("{} ", number(mag))),
        }
        match power {
            0 => {}
            1 => out.push(x),
            _ => out.push_str(&format!("{x}^{power}")),
        }
    }
    if out.is_empty() { "0".into() } else { out }
}

/// Parenthesised when it has more than one term.
pub(super) fn factor(p: &[f64], x: char) -> String {
    let text = polynomial(p, x);
    if p.iter().filter(|c| **c != 0.0).count() > 1 { format!("({text})") } else { text }
}

impl fmt::Display for TransferFunction {
    /// A readable expression that [`TransferFunction::parse`] reads back, e.g.
    /// `(100 z - 50)/(z^2 - 1.8 z + 0.81)`; a polynomial denominator `1` is omitted.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.variable();
        if self.den == [1.0] {
            f.write_str(&polynomial(&self.num, x))
        } else {
            write!(f, "{}/{}", factor(&self.num, x), factor(&self.den, x))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn new_trims_and_normalises() {
        let g = TransferFunction::new(vec![0.0, 2.0, 4.0], vec![0.0, 2.0, 0.0, 8.0], TimeDomain::Continuous).unwrap();
        assert_eq!(g.num, vec![1.0, 2.0]);
        assert_eq!(g.den, vec![1.0, 0.0, 4.0]);
        assert!(TransferFunction::new(vec![1.0], vec![0.0, 0.0], TimeDomain::Continuous).is_err());
        assert!(TransferFunction::new(vec![f64::NAN], vec![1.0], TimeDomain::Continuous).is_err());
        assert!(TransferFunction::new(vec![1.0], vec![1.0], TimeDomain::Discrete { ts: 0.0 }).is_err());
    }

    #[test]
    fn poles_zeros_and_dc_gain() {
        // 2(s + 3)/((s + 1)(s + 2)): zero −3, poles −1, −2, DC gain 3.
        let g = TransferFunction::new(vec![2.0, 6.0], vec![1.0, 3.0, 2.0], TimeDomain::Continuous).unwrap();
        let mut p: Vec<f64> = g.poles().unwrap().iter().map(|p| p.re).collect();
        p.sort_by(f64::total_cmp);
        assert!((p[0] + 2.0).abs() < 1e-14 && (p[1] + 1.0).abs() < 1e-14);
        assert!((g.zeros().unwrap()[0].re + 3.0).abs() < 1e-14);
        assert!((g.dc_gain().unwrap() - 3.0).abs() < 1e-15);
        let integrator = TransferFunction::new(vec![1.0], vec![1.0, -1.0], TimeDomain::Discrete { ts: 0.1 }).unwrap();
        assert!(integrator.dc_gain().unwrap_err().to_string().contains("z = 1"));
    }

    #[test]
    fn display_is_readable() {
        let empty = TransferFunction { num: vec![], den: vec![0.0, 2.0], domain: TimeDomain::Continuous };
        assert_eq!(empty.to_string(), "0/2");
        let g =
            TransferFunction::new(vec![100.0, -50.0], vec![1.0, -1.8, 0.81], TimeDomain::Discrete { ts: 1.0 }).unwrap();
        assert_eq!(g.to_string(), "(100 z - 50)/(z^2 - 1.8 z + 0.81)");
        let g = TransferFunction::new(vec![-1e-8, 0.0], vec![1.0], TimeDomain::Continuous).unwrap();
        assert_eq!(g.to_string(), "-1e-8 s");
        let g = TransferFunction::new(vec![1.0], vec![1.0, 0.0], TimeDomain::Continuous).unwrap();
        assert_eq!(g.to_string(), "1/s");
    }
}
