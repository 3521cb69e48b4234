//! Real polynomials as coefficient vectors, highest power first (`[1, 2, 101]` is
//! `x² + 2x + 101`): the arithmetic the transfer-function parser and the conversions
//! between transfer-function, zero-pole-gain and state-space forms share.

use crate::error::Result;
use crate::linalg::{c64, eigenvalues, zeros};

/// Drops leading (highest-power) exact zeros, keeping at least one coefficient.
pub(crate) fn trim(p: &[f64]) -> Vec<f64> {
    let first = p.iter().position(|&c| c != 0.0).unwrap_or(p.len().saturating_sub(1));
    if p.is_empty() { vec![0.0] } else { p[first..].to_vec() }
}

/// Whether the polynomial is identically zero.
pub(crate) fn is_zero(p: &[f64]) -> bool {
    p.iter().all(|&c| c == 0.0)
}

/// The degree of a trimmed polynomial (0 for constants, including the zero polynomial).
pub(crate) fn degree(p: &[f64]) -> usize {
    trim(p).len() - 1
}

/// `p + q`.
pub(crate) fn add(p: &[f64], q: &[f64]) -> Vec<f64> {
    let n = p.len().max(q.len());
    let at = |v: &[f64], i: usize| if i + v.len() >= n { v[i + v.len() - n] } else { 0.0 };
    trim(&(0..n).map(|i| at(p, i) + at(q, i)).collect::<Vec<_>>())
}

/// `k·p`.
pub(crate) fn scale(p: &[f64], k: f64) -> Vec<f64> {
    trim(&p.iter().map(|c| c * k).collect::<Vec<_>>())
}

/// `p·q` (discrete convolution of the coefficients).
pub(crate) fn mul(p: &[f64], q: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; p.len() + q.len() - 1];
    for (i, a) in p.iter().enumerate() {
        for (j, b) in q.iter().enumerate() {
            out[i + j] += a * b;
        }
    }
    trim(&out)
}

/// `pᵏ`.
pub(crate) fn pow(p: &[f64], k: u32) -> Vec<f64> {
    (0..k).fold(vec![1.0], |acc, _| mul(&acc, p))
}

/// `p(x)` at a complex point, by Horner's rule.
pub(crate) fn eval(p: &[f64], x: c64) -> c64 {
    p.iter().fold(c64::new(0.0, 0.0), |acc, &c| acc * x + c)
}

/// The number of trailing zero coefficients, i.e. the multiplicity of the root at 0.
pub(crate) fn zero_root_multiplicity(p: &[f64]) -> usize {
    p.iter().rev().take_while(|&&c| c == 0.0).count()
}

/// The roots of `p`: exact zeros for the trailing zero coefficients, the rest as the
/// eigenvalues of the companion matrix of the monic polynomial (first row `−aᵢ/a₀`,
/// ones on the subdiagonal). The zero polynomial and constants have no roots.
pub(crate) fn roots(p: &[f64]) -> Result<Vec<c64>> {
    let p = trim(p);
    let nz = zero_root_multiplicity(&p).min(p.len() - 1);
    let core = &p[..p.len() - nz];
    let n = core.len() - 1;
    let mut companion = zeros(n, n);
    for j in 0..n {
        companion[(0, j)] = -core[j + 1] / core[0];
    }
    for i in 1..n {
        companion[(i, i - 1)] = 1.0;
    }
    let mut r = eigenvalues(&companion)?;
    r.extend(std::iter::repeat_n(c64::new(0.0, 0.0), nz));
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arithmetic_matches_hand_expansion() {
        // (x + 1)(x − 2) = x² − x − 2
        assert_eq!(mul(&[1.0, 1.0], &[1.0, -2.0]), vec![1.0, -1.0, -2.0]);
        assert_eq!(add(&[1.0, 0.0, 0.0], &[-1.0, 3.0]), vec![1.0, -1.0, 3.0]);
        assert_eq!(add(&[1.0, 2.0], &[-1.0, 0.0]), vec![2.0]);
        assert_eq!(pow(&[1.0, 1.0], 3), vec![1.0, 3.0, 3.0, 1.0]);
        assert_eq!(trim(&[0.0, 0.0]), vec![0.0]);
        assert_eq!(degree(&[0.0, 3.0, 1.0]), 1);
        let v = eval(&[1.0, 0.0, 1.0], c64::new(0.0, 1.0));
        assert!(v.norm() < 1e-15);
    }

    #[test]
    fn roots_of_known_polynomials() {
        // s(s² + 2s + 101): 0, −1 ± 10j
        let mut r = roots(&[1.0, 2.0, 101.0, 0.0]).unwrap();
        r.sort_by(|a, b| a.im.total_cmp(&b.im));
        let expect = [c64::new(-1.0, -10.0), c64::new(0.0, 0.0), c64::new(-1.0, 10.0)];
        for (a, b) in r.iter().zip(expect) {
            assert!((a - b).norm() < 1e-12, "{a} vs {b}");
        }
        // 2(x − 3)(x + 0.5) = 2x² − 5x − 3
        let mut r = roots(&[2.0, -5.0, -3.0]).unwrap();
        r.sort_by(|a, b| a.re.total_cmp(&b.re));
        assert!((r[0].re + 0.5).abs() < 1e-14 && (r[1].re - 3.0).abs() < 1e-14);
        assert!(roots(&[4.0]).unwrap().is_empty());
        assert_eq!(roots(&[1.0, 0.0, 0.0]).unwrap().len(), 2);
    }
}
