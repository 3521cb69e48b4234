//! Transfer functions as ratios of polynomials in s or z.

use super::TimeDomain;

/// A SISO transfer function `num(x)/den(x)` with `x = s` (continuous) or `x = z`
/// (discrete). Coefficients are stored highest power first, as in `[1, 2, 101]` for
/// `s² + 2s + 101`.
#[derive(Debug, Clone, PartialEq)]
pub struct TransferFunction {
    pub num: Vec<f64>,
    pub den: Vec<f64>,
    pub domain: TimeDomain,
}
