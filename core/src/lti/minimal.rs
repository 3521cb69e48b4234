//! Minimal realisations by orthogonal staircase reduction.

use super::StateSpace;
use crate::error::{Error, Result};
use crate::linalg::{Matrix, block_diag, eye, hstack, norm_fro, sub, transpose};

impl StateSpace {
    /// A minimal realisation with the same transfer function: the uncontrollable states
    /// are removed by the controllability staircase of `(A, B)`, then the unobservable
    /// ones by the staircase of the dual `(A', C')` (Kalman decomposition by orthogonal
    /// transformations, Van Dooren 1981), both on the [`StateSpace::balanced`]
    /// realisation. A singular value of a staircase block counts as zero when it is at
    /// most `tol·‖[A B]‖_F`; `tol` around `1e-10` suits data known to working precision.
    /// Balancing first keeps that relative test from discarding the weakly coupled modes
    /// of a plant whose states have very different sizes (millimetres beside
    /// kilonewtons).
    pub fn minimal(&self, tol: f64) -> Result<StateSpace> {
        if !(tol.is_finite() && tol >= 0.0) {
            return Err(Error::input(
                "minimal realisation tolerance",
                format!("{tol} is not a non-negative number"),
                "give a small relative tolerance such as 1e-10",
            ));
        }
        let controllable = self.balanced().0.controllable_part(tol)?;
        let dual = StateSpace {
            a: transpose(&controllable.a),
            b: transpose(&controllable.c),
            c: transpose(&controllable.b),
            d: transpose(&controllable.d),
            domain: self.domain,
        };
        let observable = dual.controllable_part(tol)?;
        Ok(StateSpace {
            a: transpose(&observable.a),
            b: transpose(&observable.c),
            c: transpose(&observable.b),
            d: self.d.clone(),
            domain: self.domain,
        })
    }

    /// The controllable subsystem: orthogonal `Q` makes `Q'AQ` block upper Hessenberg
    /// ("staircase") with `Q'B = [B₁; 0]`. At each step the coupling block `Z` (first `B`,
    /// then the sub-diagonal block of `A` below the states found so far) is compressed by
    /// its SVD `Z = UΣV'`: the rows of `U'Z` beyond its rank vanish. The first `k` states,
    /// where the coupling becomes zero, are the controllable ones.
    fn controllable_part(&self, tol: f64) -> Result<StateSpace> {
        let (n, m) = (self.order(), self.inputs());
        let threshold = tol * norm_fro(&hstack(&[&self.a, &self.b]));
        let (mut a, mut b, mut c) = (self.a.clone(), self.b.clone(), self.c.clone());
        let (mut found, mut coupling) = (0, self.b.clone());
        while found < n && coupling.ncols() > 0 {
            let (u, rank) = compress_rows(&coupling, threshold)?;
            if rank == 0 {
                break;
            }
            let q = block_diag(&[&eye(found), &u]);
            a = q.transpose() * &a * &q;
            b = q.transpose() * &b;
            c = &c * &q;
            coupling = sub(&a, found + rank, found, n - found - rank, rank);
            found += rank;
        }
        Ok(StateSpace {
            a: sub(&a, 0, 0, found, found),
            b: sub(&b, 0, 0, found, m),
            c: sub(&c, 0, 0, c.nrows(), found),
            d: self.d.clone(),
            domain: self.domain,
        })
    }
}

/// The left singular vectors `U` of `z` (an orthogonal matrix with `U'z`'s rows beyond
/// the rank negligible) and the numerical rank: singular values above `threshold`.
fn compress_rows(z: &Matrix, threshold: f64) -> Result<(Matrix, usize)> {
    let svd = z.svd().map_err(|e| Error::numerical("SVD in the minimal realisation", format!("{e:?}")))?;
    let s = svd.S().column_vector();
    // faer returns the singular values in non-increasing order.
    let rank = (0..s.nrows()).filter(|&i| s[i] > threshold).count();
    Ok((svd.U().to_owned(), rank))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::{c64, from_row_slice};
    use crate::lti::test_support::{distance, response, scalar};
    use crate::lti::{TimeDomain, TransferFunction, series};

    fn tf(text: &str) -> TransferFunction {
        TransferFunction::parse(text, None).unwrap()
    }

    fn same_response(a: &StateSpace, b: &StateSpace) {
        for x in [c64::new(0.2, 1.1), c64::new(-0.7, 3.0), c64::new(5.0, 0.0)] {
            assert!(distance(&response(a, x), &response(b, x)) < 1e-10, "at {x}");
        }
    }

    #[test]
    fn pole_zero_cancellation_is_removed() {
        // (s + 1)/((s + 1)(s + 2)) in controller form is controllable but not observable.
        let g = tf("(s+1)/((s+1)(s+2))").to_state_space().unwrap();
        assert_eq!(g.order(), 2);
        let m = g.minimal(1e-10).unwrap();
        assert_eq!(m.order(), 1);
        same_response(&g, &m);
        assert!((m.a[(0, 0)] + 2.0).abs() < 1e-12, "remaining pole {}", m.a[(0, 0)]);
        // In series, (s + 3)/(s + 1) after 1/(s + 3) cancels the pole at −3 (observable
        // but uncontrollable in the cascade).
        let cascade =
            series(&tf("1/(s+3)").to_state_space().unwrap(), &tf("(s+3)/(s+1)").to_state_space().unwrap()).unwrap();
        let m = cascade.minimal(1e-10).unwrap();
        assert_eq!((cascade.order(), m.order()), (2, 1));
        same_response(&cascade, &m);
    }

    #[test]
    fn repeated_channels_share_states() {
        // [1/(s+1); 2/(s+1)] and [1/(s+1), 2/(s+1)] each need one state, not two.
        let col = StateSpace::from_transfer_matrix(&[vec![tf("1/(s+1)")], vec![tf("2/(s+1)")]]).unwrap();
        let row = StateSpace::from_transfer_matrix(&[vec![tf("1/(s+1)"), tf("2/(s+1)")]]).unwrap();
        for g in [col, row] {
            let m = g.minimal(1e-10).unwrap();
            assert_eq!((g.order(), m.order()), (2, 1));
            same_response(&g, &m);
        }
    }

    #[test]
    fn minimal_systems_keep_their_order() {
        let a = from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -6.0, -11.0, -6.0]);
        let g = StateSpace::new(
            a,
            from_row_slice(3, 1, &[0.0, 0.0, 1.0]),
            from_row_slice(1, 3, &[1.0, 0.25, 0.0]),
            scalar(0.0),
            TimeDomain::Continuous,
        )
        .unwrap();
        let m = g.minimal(1e-10).unwrap();
        assert_eq!(m.order(), 3);
        same_response(&g, &m);
        let gain = StateSpace::gain(scalar(2.0), TimeDomain::Continuous);
        assert_eq!(gain.minimal(1e-10).unwrap(), gain);
        assert!(g.minimal(f64::NAN).is_err());
    }
}
