//! The standard assumptions (A1)–(A6) of the generalised regulator (thesis §4.2.1,
//! §4.3.1, §6.2.1, §6.3.1), each checked numerically.
//!
//! - (A1), (A4): PBH tests. For every eigenvalue λ of A with |λ| ≥ 1 − [`UNIT_CIRCLE_TOLERANCE`],
//!   `[A − λI, B2]` (A1) or `[A − λI; C2]` (A4) must have rank n.
//! - (A2), (A5): rank of D12 (full column) and D21 (full row).
//! - (A3): under (A2), with D12⁺ = (D12'D12)⁻¹D12', column operations turn the pencil
//!   `[A − λI, B2; C1, D12]` into `[A − B2 D12⁺ C1 − λI, 0; (I − D12 D12⁺) C1, D12]`, whose
//!   columns of D12 are independent of the rest. So (A3) holds iff the pair
//!   `((I − D12 D12⁺) C1, A − B2 D12⁺ C1)` has no unobservable mode on the unit circle —
//!   again a PBH test, on the eigenvalues of `A − B2 D12⁺ C1` within the tolerance of the
//!   circle. (A6) is the dual: (A3) for `(A', C2', B1', D21')`, which needs (A5).
//!
//! Ranks use singular values relative to the largest ([`RANK_TOLERANCE`]); a complex
//! matrix X = Xr + jXi has half the rank of its real form `[Xr, −Xi; Xi, Xr]`.

use super::GeneralisedPlant;
use crate::error::{Assumption, Error, Result, short_complex};
use crate::linalg::balance::{osborne, scale_columns, scale_rows};
use crate::linalg::{Lu, Matrix, block, c64, eigenvalues, eye, hstack, rank, transpose, zeros};

/// Relative tolerance of the numerical ranks: singular values below this times the
/// largest count as zero.
pub const RANK_TOLERANCE: f64 = 1e-9;

/// Eigenvalues within this distance of the unit circle are treated as on it (they are
/// the candidate points of the PBH tests; the rank test then decides).
pub const UNIT_CIRCLE_TOLERANCE: f64 = 1e-6;

/// The assumptions a full-information problem needs.
pub const FULL_INFORMATION_ASSUMPTIONS: [Assumption; 3] = [Assumption::A1, Assumption::A2, Assumption::A3];

/// The assumptions an output-feedback problem needs.
pub const OUTPUT_FEEDBACK_ASSUMPTIONS: [Assumption; 6] =
    [Assumption::A1, Assumption::A2, Assumption::A3, Assumption::A4, Assumption::A5, Assumption::A6];

/// Checks each assumption in `list` in turn; the error names the first that fails.
/// The tests run on P's [`GeneralisedPlant::balanced`] form, so that they do not depend
/// on the state coordinates P is written in.
pub fn check_assumptions(p: &GeneralisedPlant, list: &[Assumption]) -> Result<()> {
    check_balanced_assumptions(&p.balanced().0, list)
}

/// [`check_assumptions`] on a plant already balanced.
pub(super) fn check_balanced_assumptions(p: &GeneralisedPlant, list: &[Assumption]) -> Result<()> {
    list.iter().try_for_each(|&a| check_balanced(p, a))
}

/// Checks one assumption; [`Error::Assumption`] names it (with the offending
/// eigenvalue or rank) when it fails. (A3) is tested under (A2) and (A6) under (A5):
/// when that prerequisite fails, its error is returned. Like [`check_assumptions`], it
/// tests P's balanced form.
pub fn check_assumption(p: &GeneralisedPlant, assumption: Assumption) -> Result<()> {
    check_balanced(&p.balanced().0, assumption)
}

/// [`check_assumption`] on a plant already balanced.
fn check_balanced(p: &GeneralisedPlant, assumption: Assumption) -> Result<()> {
    match assumption {
        Assumption::A1 => pbh(&p.a(), &p.b2(), assumption, Region::OutsideOpenDisc, "uncontrollable from u"),
        Assumption::A4 => {
            pbh(&transpose(&p.a()), &transpose(&p.c2()), assumption, Region::OutsideOpenDisc, "unobservable from y")
        }
        Assumption::A2 => full_column_rank(&p.d12(), assumption, "D12"),
        Assumption::A5 => full_column_rank(&transpose(&p.d21()), assumption, "D21'"),
        Assumption::A3 => {
            full_column_rank(&p.d12(), Assumption::A2, "D12")?;
            no_unit_circle_zeros(&p.a(), &p.b2(), &p.c1(), &p.d12(), assumption)
        }
        Assumption::A6 => {
            full_column_rank(&transpose(&p.d21()), Assumption::A5, "D21'")?;
            no_unit_circle_zeros(
                &transpose(&p.a()),
                &transpose(&p.c2()),
                &transpose(&p.b1()),
                &transpose(&p.d21()),
                assumption,
            )
        }
    }
}

/// Which eigenvalues are candidates of a PBH test.
#[derive(Clone, Copy)]
enum Region {
    /// |λ| ≥ 1 − tol (stabilisability, detectability).
    OutsideOpenDisc,
    /// ||λ| − 1| ≤ tol (zeros on the unit circle).
    OnCircle,
}

impl Region {
    fn contains(self, lambda: c64) -> bool {
        let r = lambda.norm();
        match self {
            Region::OutsideOpenDisc => r >= 1.0 - UNIT_CIRCLE_TOLERANCE,
            Region::OnCircle => (r - 1.0).abs() <= UNIT_CIRCLE_TOLERANCE,
        }
    }
}

/// PBH: every eigenvalue λ of `a` in `region` must give `[a − λI, b]` rank n.
///
/// The rank is read from the raw matrix and, where that looks short, again from the
/// Osborne-balanced `(D⁻¹aD, D⁻¹b)` ([`osborne`]; D holds powers of two, so it is an
/// exact representation of the same matrix up to a similarity): a mode counts as lost
/// only if neither shows full rank. With states of very different sizes (the rig's
/// millimetres beside its kilonewtons) the raw singular values are dominated by the
/// largest entries and a relative test misreads a weakly coupled mode as a lost rank;
/// balancing is no cure-all either (it can stretch a delay chain), hence both.
fn pbh(a: &Matrix, b: &Matrix, assumption: Assumption, region: Region, what: &str) -> Result<()> {
    let n = a.nrows();
    // Balanced only when a raw rank looks short (most tests never need it).
    let mut balanced = None;
    // A conjugate pair has conjugate PBH matrices of equal rank: test the upper member.
    for lambda in
        eigenvalues(a)?.into_iter().filter(|&l| l.im >= -f64::EPSILON * l.norm().max(1.0) && region.contains(l))
    {
        let r = pbh_rank(a, b, lambda)?;
        let r = if r < n {
            let (a, b) = balanced.get_or_insert_with(|| {
                let d = osborne(a, &[b], &[]);
                (scale_rows(&scale_columns(a, &d), &d), scale_rows(b, &d))
            });
            r.max(pbh_rank(a, b, lambda)?)
        } else {
            r
        };
        if r < n {
            return Err(Error::Assumption {
                assumption,
                detail: format!(
                    "the mode at λ = {} (|λ| = {}) is {what} (PBH rank {r} < {n})",
                    short_complex(lambda.re, lambda.im),
                    short_complex(lambda.norm(), 0.0)
                ),
            });
        }
    }
    Ok(())
}

/// The rank of `[a − λI, b]`.
fn pbh_rank(a: &Matrix, b: &Matrix, lambda: c64) -> Result<usize> {
    let n = a.nrows();
    let re = hstack(&[&(a - scaled(&eye(n), lambda.re)), b]);
    let im = hstack(&[&scaled(&eye(n), -lambda.im), &zeros(n, b.ncols())]);
    complex_rank(&re, &im)
}

/// The rank of the complex matrix `re + j·im`, from its real form.
fn complex_rank(re: &Matrix, im: &Matrix) -> Result<usize> {
    let neg_im = scaled(im, -1.0);
    Ok(rank(&block(&[&[re, &neg_im], &[im, re]]), RANK_TOLERANCE)? / 2)
}

/// `d` must have full column rank.
fn full_column_rank(d: &Matrix, assumption: Assumption, name: &str) -> Result<()> {
    let r = rank(d, RANK_TOLERANCE)?;
    if r < d.ncols() {
        return Err(Error::Assumption {
            assumption,
            detail: format!("{name} is {}×{} with rank {r}, not {}", d.nrows(), d.ncols(), d.ncols()),
        });
    }
    Ok(())
}

/// (A3) for `(a, b, c, d)` with `d` of full column rank: no unobservable mode of
/// `((I − d d⁺) c, a − b d⁺ c)` on the unit circle (see the module docs).
fn no_unit_circle_zeros(a: &Matrix, b: &Matrix, c: &Matrix, d: &Matrix, assumption: Assumption) -> Result<()> {
    let dtd = Lu::new(&(d.transpose() * d), "D'D")?;
    let d_pinv_c = dtd.solve(&(d.transpose() * c));
    let a_r = a - b * &d_pinv_c;
    let c_r = c - d * &d_pinv_c;
    pbh(&transpose(&a_r), &transpose(&c_r), assumption, Region::OnCircle, "a zero of the pencil on the unit circle")
}

/// `k·m`.
fn scaled(m: &Matrix, k: f64) -> Matrix {
    faer::Scale(k) * m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::from_row_slice;

    /// x₁⁺ = x₁ + 10⁶·x₂, x₂⁺ = 0.5·x₂ + 10⁻⁶·u: the mode at z = 1 is controllable (through
    /// x₂), but the raw [A − I, B] has singular values 10⁶ and 10⁻⁶ (ratio below
    /// [`RANK_TOLERANCE`]); balanced, x₂ is rescaled by 2⁻²⁰ and both are of order one.
    #[test]
    fn a_weakly_coupled_mode_of_a_badly_scaled_system_is_not_misread() {
        let a = from_row_slice(2, 2, &[1.0, 1e6, 0.0, 0.5]);
        let b = from_row_slice(2, 1, &[0.0, 1e-6]);
        let raw = hstack(&[&(&a - &eye(2)), &b]);
        assert!(rank(&raw, RANK_TOLERANCE).unwrap() < 2, "the raw test would misread it");
        pbh(&a, &b, Assumption::A1, Region::OutsideOpenDisc, "uncontrollable from u").unwrap();
        // An uncontrollable mode at z = 1 is still found.
        let cut = from_row_slice(2, 2, &[1.0, 0.0, 0.0, 0.5]);
        let e = pbh(&cut, &b, Assumption::A1, Region::OutsideOpenDisc, "uncontrollable from u").unwrap_err();
        assert!(e.to_string().contains("PBH rank 1 < 2"), "{e}");
    }
}
