//! The extended symplectic pencil (ESP) of eq. (6.6) and what it tells about a DARE
//! (Lemmas 6.1–6.2, after Ionescu and Weiss 1992): its eigenvalues decide whether a
//! stabilising solution can exist (no unit-circle eigenvalues: dichotomic), and the
//! stable deflating subspace `U = [U₁; U₂; U₃]` gives `X = U₂U₁⁻¹` when `U₁` is
//! invertible (disconjugate), computed here by the Schur method on the pencil with its
//! infinite eigenvalues deflated.

use crate::linalg::qz::GeneralisedSchur;
use crate::linalg::{Matrix, block, eye, transpose, zeros};
use faer::linalg::solvers::Solve;

/// The pencil `M − λZ` of eq. (6.6):
///
/// ```text
/// M = [A  0  B ]      Z = [I   0    0]
///     [Q −I  L']          [0  −A'   0]
///     [L  0  R ]          [0  −B'   0]
/// ```
pub(super) fn extended_symplectic_pencil(
    a: &Matrix,
    b: &Matrix,
    q: &Matrix,
    r: &Matrix,
    l: &Matrix,
) -> (Matrix, Matrix) {
    let (n, m) = (a.nrows(), b.ncols());
    let (znn, znm, zmn, zmm) = (zeros(n, n), zeros(n, m), zeros(m, n), zeros(m, m));
    let minus_i = -eye(n);
    let lt = transpose(l);
    let big_m = block(&[&[a, &znn, b], &[q, &minus_i, &lt], &[l, &zmn, r]]);
    let minus_at = -transpose(a);
    let minus_bt = -transpose(b);
    let big_z = block(&[&[&eye(n), &znn, &znm], &[&znn, &minus_at, &znm], &[&zmn, &minus_bt, &zmm]]);
    (big_m, big_z)
}

/// Smallest singular value of U₁ (orthonormal basis) below which the pencil counts as
/// not disconjugate: X = U₂U₁⁻¹ would exceed 1e13 in size.
const DISCONJUGATE_TOLERANCE: f64 = 1e-13;

/// Relative size of β below which a pencil eigenvalue α/β counts as infinite.
const INFINITE_TOLERANCE: f64 = 1e-13;

/// Why the Schur method gives no solution.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum SubspaceFailure {
    /// The QZ algorithm failed on the deflated pencil.
    Qz(String),
    /// The number of eigenvalues inside the unit disk is not n (the pencil is singular
    /// or not dichotomic); `closest_modulus` is the modulus nearest 1.
    WrongDimension { stable: usize, n: usize, closest_modulus: f64 },
    /// U₁ is singular: the pencil is not disconjugate (Lemma 6.2).
    NotDisconjugate { sigma_min: f64 },
    /// An eigenvalue lies within [`UNIT_CIRCLE_TOLERANCE`] of the unit circle (not
    /// dichotomic, Lemma 6.1).
    UnitCircle { closest_modulus: f64 },
}

/// Distance of a pencil eigenvalue's modulus from 1 within which it counts as on the
/// unit circle. A semisimple unit-circle pair of the pencil moves by O(√ε) under
/// rounding, so a stricter test would miss it; the Schur method is only tried after
/// doubling has failed, so a legitimate eigenvalue this close (a stabilising solution
/// with a closed-loop pole within 1e-6 of the circle) is not misjudged on the normal path.
pub(super) const UNIT_CIRCLE_TOLERANCE: f64 = 1e-6;

/// The pencil (6.6) with its m infinite eigenvalues of the input block deflated.
///
/// The last m columns of `Z` vanish and those of `M` are `C = [B; L'; R]`. With
/// `C = Q[R₀; 0]` (Householder QR) and `W` the last 2n columns of Q, `WᴴC = 0`, so
/// `(M − λZ)[x; μ; u] = 0` implies `Wᴴ(M₁ − λZ₁)[x; μ] = 0` for the first 2n columns
/// M₁, Z₁: the 2n×2n pencil `(WᴴM₁, WᴴZ₁)` has the finite spectrum of (6.6), and its
/// deflating subspaces are those of (6.6) without their u part (the compression of
/// SLICOT's SG02AD and of MATLAB's `dare`).
pub(super) fn deflated_pencil(a: &Matrix, b: &Matrix, q: &Matrix, r: &Matrix, l: &Matrix) -> (Matrix, Matrix) {
    let (n, m) = (a.nrows(), b.ncols());
    let (big_m, big_z) = extended_symplectic_pencil(a, b, q, r, l);
    let c = crate::linalg::sub(&big_m, 0, 2 * n, 2 * n + m, m);
    let w = crate::linalg::sub(&c.qr().compute_Q(), 0, m, 2 * n + m, 2 * n);
    let wt = transpose(&w);
    let m1 = crate::linalg::sub(&big_m, 0, 0, 2 * n + m, 2 * n);
    let z1 = crate::linalg::sub(&big_z, 0, 0, 2 * n + m, 2 * n);
    (&wt * m1, &wt * z1)
}

/// The Schur method (Laub 1979, for pencils Van Dooren 1981): `X = U₂U₁⁻¹` from an
/// orthonormal basis `[U₁; U₂]` of the stable deflating subspace of the deflated pencil
/// ([`deflated_pencil`]), the leading n columns of Z in its ordered complex generalised
/// Schur form ([`GeneralisedSchur`]). Unlike eigenvectors, Schur vectors span the
/// subspace when stable eigenvalues are multiple and defective — the 0 eigenvalues of a
/// preview plant's shift register. Returns X and σ_min(U₁).
pub(super) fn schur_solution(
    a: &Matrix,
    b: &Matrix,
    q: &Matrix,
    r: &Matrix,
    l: &Matrix,
) -> Result<(Matrix, f64), SubspaceFailure> {
    let n = a.nrows();
    let (mr, zr) = deflated_pencil(a, b, q, r, l);
    let mut schur = GeneralisedSchur::new(&mr, &zr).map_err(|e| SubspaceFailure::Qz(e.to_string()))?;
    let closest_modulus = (0..2 * n)
        .map(|i| schur.pair(i))
        .filter(|(s, t)| t.norm() > INFINITE_TOLERANCE * s.norm())
        .map(|(s, t)| s.norm() / t.norm())
        .min_by(|x, y| (x - 1.0).abs().total_cmp(&(y - 1.0).abs()))
        .unwrap_or(f64::INFINITY);
    if (closest_modulus - 1.0).abs() < UNIT_CIRCLE_TOLERANCE {
        return Err(SubspaceFailure::UnitCircle { closest_modulus });
    }
    let stable = schur.reorder(|s, t| s.norm() < t.norm());
    if stable != n {
        return Err(SubspaceFailure::WrongDimension { stable, n, closest_modulus });
    }
    let u1 = schur.z.subrows(0, n).subcols(0, n).to_owned();
    let u2 = schur.z.subrows(n, n).subcols(0, n).to_owned();
    let sigma_min = u1.singular_values().ok().and_then(|s| s.iter().copied().reduce(f64::min)).unwrap_or(0.0);
    if !(sigma_min > DISCONJUGATE_TOLERANCE) {
        return Err(SubspaceFailure::NotDisconjugate { sigma_min });
    }
    // X U₁ = U₂, i.e. U₁ᵀXᵀ = U₂ᵀ.
    let xt = u1.transpose().partial_piv_lu().solve(u2.transpose());
    let mut x = Matrix::from_fn(n, n, |i, j| xt[(j, i)].re);
    crate::linalg::symmetrize(&mut x);
    Ok((x, sigma_min))
}
