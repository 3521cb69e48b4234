//! A diagonal state scaling of G for the H∞ reduction: x_g = D·x̃_g with D = diag(2^eᵢ)
//! chosen so that the rows and columns of the system matrix `[Ag, Bg; Cg, 0]` have
//! comparable 1-norms (Osborne sweeps, as in the state-space balancing of control
//! toolboxes, [`crate::linalg::balance`]).
//!
//! The reduction of Lemma 6.7 mixes x_g with the delayed reference through orthogonal
//! transformations (T̂1, T̂2), which are not invariant under a scaling of x_g: with
//! states of very different size (the ch. 8 plant in controllable canonical form has
//! B ~ 1e-10, C ~ 1e2) the reduced DARE (6.59) mixes them and no diagonal balancing of
//! it can undo that, so it becomes needlessly ill-conditioned near γ_opt. Balancing G
//! first removes this. The entries of D are powers of two, so scaling and unscaling are
//! exact; the transfer functions, the H∞ levels and the verdicts do not change.

use crate::linalg::Matrix;
use crate::linalg::balance::{osborne, scale_columns, scale_rows};
use crate::preview::PlantPartitions;

/// The diagonal of D.
pub type StateScaling = Vec<f64>;

/// D balancing `[Ag, [B1gr, B1gw, B2g]; [C1g; C2g], 0]`, and the partitions of G in the
/// scaled coordinates: `Ag ← D⁻¹AgD`, `B ← D⁻¹B`, `C ← CD` (the D terms do not change).
pub fn balance(p: &PlantPartitions) -> (PlantPartitions, StateScaling) {
    let scaling = osborne(&p.ag, &[&p.b1gr, &p.b1gw, &p.b2g], &[&p.c1g, &p.c2g]);
    let rows = |m: &Matrix| scale_rows(m, &scaling);
    let cols = |m: &Matrix| scale_columns(m, &scaling);
    let scaled = PlantPartitions {
        ag: rows(&cols(&p.ag)),
        b1gr: rows(&p.b1gr),
        b1gw: rows(&p.b1gw),
        b2g: rows(&p.b2g),
        c1g: cols(&p.c1g),
        c2g: cols(&p.c2g),
        ..p.clone()
    };
    (scaled, scaling)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::balance::{congruence_down, congruence_up};
    use crate::linalg::{from_row_slice, zeros};

    #[test]
    fn equalises_a_badly_scaled_chain_exactly_by_powers_of_two() {
        // x₁⁺ = x₁ + 1e-6 x₂, x₂⁺ = 0.5 x₂ + u, z = 1e4 x₁.
        let p = PlantPartitions {
            ag: from_row_slice(2, 2, &[1.0, 1e-6, 0.0, 0.5]),
            b1gr: zeros(2, 1),
            b1gw: zeros(2, 0),
            b2g: from_row_slice(2, 1, &[0.0, 1.0]),
            c1g: from_row_slice(1, 2, &[1e4, 0.0]),
            d11gr: zeros(1, 1),
            d11gw: zeros(1, 0),
            d12: zeros(1, 1),
            c2g: zeros(0, 2),
            d21gr: zeros(0, 1),
            d21gw: zeros(0, 0),
            d22g: zeros(0, 1),
        };
        let (s, d) = balance(&p);
        assert!(d.iter().all(|x| x.log2().fract() == 0.0), "{d:?}");
        // The coupling and the output gain end within a factor 4 of each other.
        let ratio = (s.ag[(0, 1)] / s.c1g[(0, 0)]).abs();
        assert!(ratio > 0.25 && ratio < 4.0, "{ratio}, {:?}", s.ag);
        // The transfer function is unchanged: C·A·B (the Markov parameter) is invariant.
        let markov = |q: &PlantPartitions| (&q.c1g * &q.ag * &q.b2g)[(0, 0)];
        assert_eq!(markov(&s), markov(&p));
        let x = from_row_slice(2, 2, &[2.0, 3.0, 3.0, 5.0]);
        assert_eq!(congruence_down(&congruence_up(&x, &d), &d), x);
    }
}
