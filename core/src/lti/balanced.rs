//! The Osborne-balanced realisation of a system: exact diagonal state scaling by powers
//! of two ([`crate::linalg::balance`]).

use super::StateSpace;
use crate::linalg::balance::{osborne, scale_columns, scale_rows};

impl StateSpace {
    /// The same system in the state coordinates x = D·x̃ that balance its whole system
    /// matrix `[A, B; C, ·]` (`D⁻¹AD`, `D⁻¹B`, `CD`, D unchanged), and the diagonal of D.
    /// D holds powers of two, so the transfer function and every rank are exactly those
    /// of `self`; rank decisions relative to the largest entries (staircases, PBH tests)
    /// stop depending on how the states happen to be scaled.
    pub fn balanced(&self) -> (StateSpace, Vec<f64>) {
        let d = osborne(&self.a, &[&self.b], &[&self.c]);
        let system = StateSpace {
            a: scale_rows(&scale_columns(&self.a, &d), &d),
            b: scale_rows(&self.b, &d),
            c: scale_columns(&self.c, &d),
            d: self.d.clone(),
            domain: self.domain,
        };
        (system, d)
    }
}
