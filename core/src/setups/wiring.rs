//! Static wiring of subsystems into one system: the setups' block diagrams.
//!
//! The subsystems (G and any dynamic weights inside the diagram) are placed side by
//! side, `s_out = S·s_in` with `S = diag(G, W, …)`; the diagram's summing junctions are
//! two static maps
//!
//! ```text
//! s_in = H·ν + F·s_out        (what drives each subsystem)
//! ζ    = L·ν + J·s_out        (the diagram's outputs)
//! ```
//!
//! from the diagram's inputs ν. The result ν → ζ is the lower LFT of the static system
//! `[L J; H F]` with S, which also checks that the junctions close no algebraic loop
//! without a solution.

use crate::error::Result;
use crate::linalg::{Matrix, block, hstack, vstack};
use crate::lti::{StateSpace, lft};

/// The junctions of a block diagram (module documentation).
pub(super) struct Junctions {
    /// s_in from ν.
    pub h: Matrix,
    /// s_in from s_out.
    pub f: Matrix,
    /// ζ from ν.
    pub l: Matrix,
    /// ζ from s_out.
    pub j: Matrix,
}

/// The system ν → ζ of the diagram with subsystems `parts` (their inputs and outputs
/// concatenated) and junctions `w`.
pub(super) fn wire(parts: &StateSpace, w: &Junctions) -> Result<StateSpace> {
    let routing = StateSpace::gain(block(&[&[&w.l, &w.j], &[&w.h, &w.f]]), parts.domain);
    lft(&routing, parts, parts.inputs(), parts.outputs())
}

/// Row blocks side by side, then the rows stacked: `block` for rows that need not have
/// the same number of blocks (each row's blocks still share its height).
pub(super) fn rows(grid: &[&[&Matrix]]) -> Matrix {
    let stacked: Vec<Matrix> = grid.iter().map(|row| hstack(row)).collect();
    vstack(&stacked.iter().collect::<Vec<_>>())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::from_row_slice;
    use crate::lti::TimeDomain;

    /// Unity negative feedback around x⁺ = 0.5x + u, y = x: ν → y is 1/(z − 0.5 + 1) = 1/(z + 0.5).
    #[test]
    fn unity_feedback_moves_the_pole() {
        let one = |v: f64| from_row_slice(1, 1, &[v]);
        let g = StateSpace::new(one(0.5), one(1.0), one(1.0), one(0.0), TimeDomain::Discrete { ts: 1.0 }).unwrap();
        let loop_ = wire(&g, &Junctions { h: one(1.0), f: one(-1.0), l: one(0.0), j: one(1.0) }).unwrap();
        assert_eq!(loop_.order(), 1);
        assert!((loop_.a[(0, 0)] + 0.5).abs() < 1e-15, "pole {}", loop_.a[(0, 0)]);
    }
}
