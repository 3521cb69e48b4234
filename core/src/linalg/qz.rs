//! The ordered complex generalised Schur form of a real pencil `a − λb`.
//!
//! `a = Q S Zᴴ`, `b = Q T Zᴴ` with `S`, `T` upper triangular and `Q`, `Z` unitary (faer's
//! complex QZ), and a reordering that moves chosen eigenvalues `sᵢᵢ/tᵢᵢ` to the top left,
//! so that the leading columns of `Z` span the right deflating subspace of the chosen
//! eigenvalues — the basis the Schur method of Riccati equations needs (Laub 1979; Van
//! Dooren 1981). Complex arithmetic keeps every diagonal block 1×1, so a reordering is a
//! sequence of swaps of adjacent 1×1 blocks, each one pair of Givens rotations (the
//! direct swap of Kågström 1993 in its 1×1 case, as in LAPACK's `ztgex2`). A real pencil's
//! deflating subspace for a conjugation-closed set of eigenvalues is real, so callers take
//! real parts of what they compute from it.

use super::{Matrix, c64};
use crate::error::{Error, Result};
use faer::Mat;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::ComputeEigenvectors;
use faer::linalg::gevd::{gen_hessenberg, qz_cplx};

/// The complex generalised Schur form `(S, T)` of a pencil with its unitary factors.
#[derive(Debug, Clone)]
pub struct GeneralisedSchur {
    pub s: Mat<c64>,
    pub t: Mat<c64>,
    /// Left factor: `a = Q S Zᴴ`.
    pub q: Mat<c64>,
    /// Right factor: its leading columns span the deflating subspace of the leading
    /// eigenvalues.
    pub z: Mat<c64>,
}

impl GeneralisedSchur {
    /// The generalised Schur form of the real pencil `a − λb` (square, same size, finite).
    ///
    /// faer's QZ runs on its unblocked sweep (the blocked sweep with aggressive early
    /// deflation can run for minutes on pencils with many infinite eigenvalues, see
    /// [`super::generalised_eigenvalues`]); a result that is not finite and triangular is
    /// reported as a failure.
    pub fn new(a: &Matrix, b: &Matrix) -> Result<Self> {
        let (s, t, factors) = triangularise(a, b, true)?;
        let (q, z) = factors.expect("factors were asked for");
        Ok(GeneralisedSchur { s, t, q, z })
    }

    /// The size of the pencil.
    pub fn size(&self) -> usize {
        self.s.nrows()
    }

    /// The eigenvalue pair `(sᵢᵢ, tᵢᵢ)` at position `i` (eigenvalue `sᵢᵢ/tᵢᵢ`).
    pub fn pair(&self, i: usize) -> (c64, c64) {
        (self.s[(i, i)], self.t[(i, i)])
    }

    /// Moves every eigenvalue for which `select(s, t)` holds to the leading positions
    /// (keeping their relative order) and returns how many there are.
    pub fn reorder(&mut self, select: impl Fn(c64, c64) -> bool) -> usize {
        let mut leading = 0;
        for k in 0..self.size() {
            let (s, t) = self.pair(k);
            if select(s, t) {
                for j in (leading..k).rev() {
                    self.swap(j);
                }
                leading += 1;
            }
        }
        leading
    }

    /// Swaps the eigenvalues at positions `j` and `j + 1`.
    ///
    /// With λ₂ = (s₂₂, t₂₂), the vector `z = [g; −f]/ν`, `f = s₂₂t₁₁ − t₂₂s₁₁`,
    /// `g = s₂₂t₁₂ − t₂₂s₁₂`, solves `(t₂₂S − s₂₂T)z = 0` on the 2×2 block: it is λ₂'s right
    /// eigenvector. The rotation with first column `z` brings it to the front; `S z` and
    /// `T z` are then parallel, and the left rotation mapping the larger of them onto
    /// `e₁` restores the triangular form with λ₂ first.
    fn swap(&mut self, j: usize) {
        let n = self.size();
        let (s11, s12, s22) = (self.s[(j, j)], self.s[(j, j + 1)], self.s[(j + 1, j + 1)]);
        let (t11, t12, t22) = (self.t[(j, j)], self.t[(j, j + 1)], self.t[(j + 1, j + 1)]);
        let f = s22 * t11 - t22 * s11;
        let g = s22 * t12 - t22 * s12;
        let nu = (f.norm_sqr() + g.norm_sqr()).sqrt();
        if nu == 0.0 {
            return;
        }
        // Right rotation [[g, f̄], [−f, ḡ]]/ν on columns j, j+1.
        let (zr11, zr12, zr21, zr22) = (g / nu, f.conj() / nu, -f / nu, g.conj() / nu);
        let rotate_columns = |m: &mut Mat<c64>, rows: usize| {
            for i in 0..rows {
                let (x, y) = (m[(i, j)], m[(i, j + 1)]);
                m[(i, j)] = x * zr11 + y * zr21;
                m[(i, j + 1)] = x * zr12 + y * zr22;
            }
        };
        rotate_columns(&mut self.s, j + 2);
        rotate_columns(&mut self.t, j + 2);
        rotate_columns(&mut self.z, n);
        let (sv, tv) = ((self.s[(j, j)], self.s[(j + 1, j)]), (self.t[(j, j)], self.t[(j + 1, j)]));
        let size = |v: (c64, c64)| (v.0.norm_sqr() + v.1.norm_sqr()).sqrt();
        let (v, mu) = if size(sv) >= size(tv) { (sv, size(sv)) } else { (tv, size(tv)) };
        if mu == 0.0 {
            return;
        }
        // Left rotation Qr = [[v₁, −v̄₂], [v₂, v̄₁]]/μ: rows j, j+1 become Qrᴴ·rows.
        let (q11, q12, q21, q22) = (v.0 / mu, -v.1.conj() / mu, v.1 / mu, v.0.conj() / mu);
        let rotate_rows = |m: &mut Mat<c64>| {
            for c in j..n {
                let (x, y) = (m[(j, c)], m[(j + 1, c)]);
                m[(j, c)] = q11.conj() * x + q21.conj() * y;
                m[(j + 1, c)] = q12.conj() * x + q22.conj() * y;
            }
        };
        rotate_rows(&mut self.s);
        rotate_rows(&mut self.t);
        for i in 0..n {
            let (x, y) = (self.q[(i, j)], self.q[(i, j + 1)]);
            self.q[(i, j)] = x * q11 + y * q21;
            self.q[(i, j + 1)] = x * q12 + y * q22;
        }
        self.s[(j + 1, j)] = c64::new(0.0, 0.0);
        self.t[(j + 1, j)] = c64::new(0.0, 0.0);
    }
}

/// The eigenvalue pairs `(sᵢᵢ, tᵢᵢ)` of the real pencil `a − λb` (square, same size,
/// finite) by the complex QZ of [`GeneralisedSchur::new`], without its unitary factors.
pub fn eigenvalue_pairs(a: &Matrix, b: &Matrix) -> Result<Vec<(c64, c64)>> {
    let (s, t, _) = triangularise(a, b, false)?;
    Ok((0..s.nrows()).map(|i| (s[(i, i)], t[(i, i)])).collect())
}

/// Triangular `(S, T)` with `a = Q S Zᴴ`, `b = Q T Zᴴ`, and `(Q, Z)` when `factors`:
/// `b = Q₀R` first (the QZ algorithm starts from a triangular b), then faer's
/// generalised Hessenberg reduction and complex QZ sweep, checked to have converged.
#[allow(clippy::type_complexity)]
fn triangularise(a: &Matrix, b: &Matrix, factors: bool) -> Result<(Mat<c64>, Mat<c64>, Option<(Mat<c64>, Mat<c64>)>)> {
    let n = a.nrows();
    if !super::is_finite(a) || !super::is_finite(b) {
        return Err(Error::NonFinite { what: "pencil passed to the complex QZ".into() });
    }
    let to_complex = |m: &Matrix| Mat::<c64>::from_fn(m.nrows(), m.ncols(), |i, j| c64::new(m[(i, j)], 0.0));
    let qr = b.qr();
    let q0 = qr.compute_Q();
    let r = qr.R().to_owned();
    let mut s = to_complex(&(q0.transpose() * a));
    let mut t = Mat::<c64>::from_fn(n, n, |i, j| if i <= j { c64::new(r[(i, j)], 0.0) } else { c64::new(0.0, 0.0) });
    let mut unitary = factors.then(|| (to_complex(&q0), Mat::<c64>::identity(n, n)));
    let par = faer::Par::Seq;
    let mut hess: faer::Spec<gen_hessenberg::GeneralizedHessenbergParams, c64> = Default::default();
    hess.config.block_size = 1;
    let mut schur: faer::Spec<faer::linalg::gevd::GeneralizedSchurParams, c64> = Default::default();
    schur.config.blocking_threshold = usize::MAX;
    let scratch = gen_hessenberg::generalized_hessenberg_scratch::<c64>(n, hess.config)
        .or(qz_cplx::hessenberg_to_qz_scratch::<c64>(n, par, schur.config));
    let mut buffer = MemBuffer::new(scratch);
    let stack = MemStack::new(&mut buffer);
    let (q, z) = match unitary.as_mut() {
        Some((q, z)) => (Some(q.as_mut()), Some(z.as_mut())),
        None => (None, None),
    };
    gen_hessenberg::generalized_hessenberg(s.as_mut(), t.as_mut(), q, z, par, stack, hess.config);
    let (q, z) = match unitary.as_mut() {
        Some((q, z)) => (Some(q.as_mut()), Some(z.as_mut())),
        None => (None, None),
    };
    let (mut alpha, mut beta) = (faer::Col::<c64>::zeros(n), faer::Col::<c64>::zeros(n));
    let eigenvectors = if factors { ComputeEigenvectors::Yes } else { ComputeEigenvectors::No };
    qz_cplx::hessenberg_to_qz(
        s.as_mut(),
        t.as_mut(),
        q,
        z,
        alpha.as_mut(),
        beta.as_mut(),
        eigenvectors,
        par,
        schur.config,
        stack,
    );
    let scale = s.norm_max() + t.norm_max();
    let below = || (0..n).flat_map(|j| (j + 1..n).map(move |i| (i, j)));
    let triangular = below().all(|(i, j)| s[(i, j)].norm() <= 1e-12 * scale && t[(i, j)].norm() <= 1e-12 * scale);
    let finite = s.is_all_finite()
        && t.is_all_finite()
        && unitary.as_ref().is_none_or(|(q, z)| q.is_all_finite() && z.is_all_finite());
    if !(finite && triangular) {
        return Err(Error::numerical("complex QZ", "the generalised Schur iteration did not converge"));
    }
    for (i, j) in below() {
        s[(i, j)] = c64::new(0.0, 0.0);
        t[(i, j)] = c64::new(0.0, 0.0);
    }
    Ok((s, t, unitary))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::{eye, from_row_slice};
    use crate::random::SplitMix64;

    fn to_complex(m: &Matrix) -> Mat<c64> {
        Mat::<c64>::from_fn(m.nrows(), m.ncols(), |i, j| c64::new(m[(i, j)], 0.0))
    }

    /// max |a − Q S Zᴴ| + max |b − Q T Zᴴ| and the unitarity defects of Q and Z.
    fn defects(a: &Matrix, b: &Matrix, g: &GeneralisedSchur) -> f64 {
        let n = a.nrows();
        let zh = g.z.adjoint().to_owned();
        let ra = &to_complex(a) - &g.q * &g.s * &zh;
        let rb = &to_complex(b) - &g.q * &g.t * &zh;
        let id = Mat::<c64>::identity(n, n);
        let uq = g.q.adjoint() * &g.q - &id;
        let uz = &zh * &g.z - &id;
        [ra, rb, uq, uz].iter().map(|m| m.norm_max()).fold(0.0, f64::max)
    }

    fn random(rng: &mut SplitMix64, n: usize) -> Matrix {
        Matrix::from_fn(n, n, |_, _| rng.unit() * 2.0 - 1.0)
    }

    #[test]
    fn schur_form_reproduces_the_pencil() {
        let mut rng = SplitMix64::new(11);
        for n in [1, 2, 5, 12, 30] {
            let (a, b) = (random(&mut rng, n), random(&mut rng, n));
            let g = GeneralisedSchur::new(&a, &b).unwrap();
            assert!(defects(&a, &b, &g) < 1e-12 * n as f64, "n = {n}: {}", defects(&a, &b, &g));
        }
    }

    /// Reordering keeps the factorisation, moves exactly the selected eigenvalues to the
    /// front and keeps the spectrum; checked on random pencils with a singular `b`
    /// (infinite eigenvalues) and on a pencil with a defective zero eigenvalue.
    #[test]
    fn reordering_moves_the_selected_eigenvalues_to_the_front() {
        let mut rng = SplitMix64::new(12);
        let inside = |s: c64, t: c64| s.norm() < t.norm();
        for n in [2, 3, 8, 20] {
            let a = random(&mut rng, n);
            let mut b = random(&mut rng, n);
            for i in 0..n {
                b[(i, 0)] = 0.0;
            }
            let mut g = GeneralisedSchur::new(&a, &b).unwrap();
            let before: Vec<(c64, c64)> = (0..n).map(|i| g.pair(i)).collect();
            let count = before.iter().filter(|&&(s, t)| inside(s, t)).count();
            assert_eq!(g.reorder(inside), count);
            assert!(defects(&a, &b, &g) < 1e-11 * n as f64, "n = {n}: {}", defects(&a, &b, &g));
            for i in 0..n {
                let (s, t) = g.pair(i);
                assert_eq!(inside(s, t), i < count, "n = {n}, position {i}");
            }
            // Each eigenvalue (as a point on the Riemann sphere) survives the swaps.
            for &(s0, t0) in &before {
                let found = (0..n).any(|i| {
                    let (s, t) = g.pair(i);
                    (s * t0 - t * s0).norm() <= 1e-9 * (s.norm() + t.norm()) * (s0.norm() + t0.norm())
                });
                assert!(found, "n = {n}: eigenvalue {s0}/{t0} lost");
            }
        }
        // A 3×3 Jordan block at 0 beside eigenvalues 2 and 0.5: the stable subspace is
        // the Jordan chain plus e₄, which eigenvectors alone cannot span.
        let mut a = zeros5();
        a[(0, 1)] = 1.0;
        a[(1, 2)] = 1.0;
        a[(3, 3)] = 0.5;
        a[(4, 4)] = 2.0;
        let b = eye(5);
        let q = random(&mut rng, 5).qr().compute_Q();
        let (a, b) = (&q * &a * q.transpose(), &q * &b * q.transpose());
        let mut g = GeneralisedSchur::new(&a, &b).unwrap();
        assert_eq!(g.reorder(inside), 4);
        let zh = g.z.adjoint().to_owned();
        // The last column of Z is orthogonal to the stable subspace q·[e₁..e₄].
        let expected = to_complex(&q).col(4).to_owned();
        let last = g.z.col(4).to_owned();
        let overlap = (expected.adjoint() * &last).norm();
        assert!((overlap - 1.0).abs() < 1e-7, "overlap {overlap}");
        assert!(defects(&a, &b, &g) < 1e-12, "{}", zh.norm_max());
    }

    fn zeros5() -> Matrix {
        from_row_slice(5, 5, &[0.0; 25])
    }
}
