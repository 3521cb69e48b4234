//! Generalised eigenvalues of real pencils `a − λb`: the complex QZ of [`super::qz`],
//! made conjugation-symmetric, with faer's real QZ as the fallback.

use super::{Matrix, c64, qz};
use crate::error::{Error, Result};

/// A generalised eigenvalue α/β of a pencil, kept as the pair so that infinite
/// eigenvalues (β = 0) are representable.
#[derive(Debug, Clone, Copy)]
pub struct PencilEigenvalue {
    pub alpha: c64,
    pub beta: c64,
}

impl PencilEigenvalue {
    /// α/β when finite relative to `tol` (|β| > tol·|α|), else `None` (infinite).
    pub fn finite(&self, tol: f64) -> Option<c64> {
        (self.beta.norm() > tol * self.alpha.norm()).then(|| self.alpha / self.beta)
    }
}

/// The generalised eigenvalues of the pencil `a − λ b` (square, same size, finite).
///
/// First by the complex QZ of [`qz::GeneralisedSchur`] (eigenvalues only), checked to
/// have converged to triangular form, and made conjugation-symmetric
/// ([`real_pencil_eigenvalues`]). faer 0.24.4's real QZ is not the first choice: on the
/// extended symplectic pencil of a closed loop with a delay line it returned α = β = 0
/// for 44 of 46 eigenvalues of a regular pencil, without an error, and the H∞ norm
/// missed its peak (LAPACK's QZ and the complex QZ agree on that pencil). It is the
/// fallback when the complex QZ does not converge, which happens on singular pencils
/// (det(a − λb) ≡ 0: the H∞-norm pencil of a closed loop in the static-problem oracle
/// tests is one), where the real QZ still returns eigenvalues.
pub fn generalised_eigenvalues(a: &Matrix, b: &Matrix) -> Result<Vec<PencilEigenvalue>> {
    match qz::eigenvalue_pairs(a, b) {
        Ok(pairs) => Ok(real_pencil_eigenvalues(pairs)),
        Err(Error::NonFinite { what }) => Err(Error::NonFinite { what }),
        Err(_) => real_qz_eigenvalues(a, b),
    }
}

/// The eigenvalue pairs of a real pencil computed in complex arithmetic, made exactly
/// conjugation-symmetric. Each pair is scaled to |α|² + |β|² = 1 with β ≥ 0 real; a pair
/// off the real axis is matched with the nearest unmatched pair on the other side when
/// the two are nearer each other's conjugate than the real axis (the pair becomes the
/// upper member and its exact conjugate, in that order); what is left unmatched is real
/// up to rounding and has its imaginary part dropped.
fn real_pencil_eigenvalues(pairs: Vec<(c64, c64)>) -> Vec<PencilEigenvalue> {
    let unit: Vec<PencilEigenvalue> = pairs
        .into_iter()
        .map(|(alpha, beta)| {
            let size = (alpha.norm_sqr() + beta.norm_sqr()).sqrt();
            let phase = if beta.norm() > 0.0 {
                beta.conj() / beta.norm()
            } else {
                alpha.conj() / alpha.norm().max(f64::MIN_POSITIVE)
            };
            let scale = if size > 0.0 { phase / size } else { c64::new(1.0, 0.0) };
            PencilEigenvalue { alpha: alpha * scale, beta: c64::new((beta * scale).re, 0.0) }
        })
        .collect();
    let mut used = vec![false; unit.len()];
    let mut out = Vec::with_capacity(unit.len());
    for i in 0..unit.len() {
        if used[i] {
            continue;
        }
        used[i] = true;
        let e = unit[i];
        let mirror = PencilEigenvalue { alpha: e.alpha.conj(), beta: e.beta };
        let distance = |f: &PencilEigenvalue| (f.alpha - mirror.alpha).norm() + (f.beta - mirror.beta).norm();
        let partner = (0..unit.len())
            .filter(|&j| !used[j] && unit[j].alpha.im * e.alpha.im < 0.0)
            .min_by(|&j, &k| distance(&unit[j]).total_cmp(&distance(&unit[k])))
            .filter(|&j| distance(&unit[j]) < e.alpha.im.abs() + unit[j].alpha.im.abs());
        match partner {
            Some(j) => {
                used[j] = true;
                let upper = if e.alpha.im > 0.0 { e } else { unit[j] };
                out.push(upper);
                out.push(PencilEigenvalue { alpha: upper.alpha.conj(), beta: upper.beta });
            }
            None => out.push(PencilEigenvalue { alpha: c64::new(e.alpha.re, 0.0), beta: e.beta }),
        }
    }
    out
}

/// QZ parameters that keep faer on its unblocked small-bulge sweep. faer 0.24.4's
/// blocked sweep with aggressive early deflation can run for many minutes on pencils
/// with many infinite eigenvalues — the extended symplectic pencils (6.6) of long delay
/// lines — whereas the unblocked sweep gives up after 30·n iterations with an error.
fn unblocked_qz() -> faer::Spec<faer::linalg::gevd::GevdParams, f64> {
    let mut params: faer::Spec<faer::linalg::gevd::GevdParams, f64> = Default::default();
    params.config.schur.blocking_threshold = usize::MAX;
    params
}

/// The eigenvalues by faer's real QZ. Eigenvalues only: faer 0.24.4's eigenvector
/// back-substitution panics on 1×1 pencils (its scratch space is sized too small).
fn real_qz_eigenvalues(a: &Matrix, b: &Matrix) -> Result<Vec<PencilEigenvalue>> {
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::linalg::{evd::ComputeEigenvectors, gevd};
    let n = a.nrows();
    let par = faer::get_global_parallelism();
    let (mut re, mut im, mut beta) =
        (faer::diag::Diag::<f64>::zeros(n), faer::diag::Diag::<f64>::zeros(n), faer::diag::Diag::<f64>::zeros(n));
    let no = ComputeEigenvectors::No;
    let mut buffer = MemBuffer::new(gevd::gevd_scratch::<f64>(n, no, no, par, unblocked_qz()));
    let (mut a, mut b) = (a.clone(), b.clone());
    gevd::gevd_real(
        a.as_mut(),
        b.as_mut(),
        re.as_mut(),
        im.as_mut(),
        beta.as_mut(),
        None,
        None,
        par,
        MemStack::new(&mut buffer),
        unblocked_qz(),
    )
    .map_err(|e| Error::numerical("QZ (generalised eigenvalues)", format!("{e:?}")))?;
    // A complex pair occupies (j, j+1) with im[j] > 0. faer's QZ keeps entry j consistent
    // but may scale alpha[j+1] and beta[j+1] differently (its 2×2 deflation), so the
    // partner is taken as the conjugate of entry j, as faer's own `GeneralizedEigen` does.
    let (re, im, beta) = (re.column_vector(), im.column_vector(), beta.column_vector());
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let j = out.len();
        let first = PencilEigenvalue { alpha: c64::new(re[j], im[j]), beta: c64::new(beta[j], 0.0) };
        out.push(first);
        if im[j] != 0.0 && j + 1 < n {
            out.push(PencilEigenvalue { alpha: first.alpha.conj(), beta: first.beta });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::{eye, from_row_slice};

    #[test]
    fn pencil_with_infinite_eigenvalue() {
        let a = eye(2);
        let b = from_row_slice(2, 2, &[1.0, 0.0, 0.0, 0.0]);
        let ev = generalised_eigenvalues(&a, &b).unwrap();
        let finite: Vec<_> = ev.iter().filter_map(|e| e.finite(1e-12)).collect();
        assert_eq!(finite.len(), 1);
        assert!((finite[0].re - 1.0).abs() < 1e-14);
    }

    #[test]
    fn complex_pencil_eigenvalues_come_in_conjugate_pairs() {
        // det([0 −2; 1 0] − λ[2 0.5; 0 1]) = 2λ² + 0.5λ + 2, plus a real eigenvalue 3.
        let a = from_row_slice(3, 3, &[0.0, -2.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 3.0]);
        let b = from_row_slice(3, 3, &[2.0, 0.5, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]);
        let mut ev: Vec<c64> =
            generalised_eigenvalues(&a, &b).unwrap().iter().map(|e| e.finite(1e-12).unwrap()).collect();
        ev.sort_by(|x, y| x.im.total_cmp(&y.im));
        let disc = (0.25f64 - 16.0).abs().sqrt();
        assert!((ev[0] - c64::new(-0.125, -disc / 4.0)).norm() < 1e-14, "{ev:?}");
        assert!((ev[2] - c64::new(-0.125, disc / 4.0)).norm() < 1e-14, "{ev:?}");
        assert!((ev[1] - c64::new(3.0, 0.0)).norm() < 1e-14, "{ev:?}");
    }

    #[test]
    fn a_real_pencil_gives_exact_conjugates_and_exactly_real_eigenvalues() {
        // Complex-QZ output in any order and phase: a pair whose lower member comes
        // first, rounding in both members, a real eigenvalue off the axis by rounding,
        // an infinite one, a singular pencil's 0/0.
        let (i, one) = (c64::new(0.0, 1.0), c64::new(1.0, 0.0));
        let phase = c64::new(0.6, 0.8);
        let pairs = vec![
            ((c64::new(0.3, -0.4) + 1e-16) * phase, phase),
            (c64::new(2.0, 3e-17) * i, i),
            (c64::new(0.3, 0.4 + 2e-16), one),
            (c64::new(-5.0, 0.0), c64::new(0.0, 0.0)),
            (c64::new(0.0, 0.0), c64::new(0.0, 0.0)),
        ];
        let ev = real_pencil_eigenvalues(pairs);
        assert_eq!(ev.len(), 5);
        let upper = ev[0].finite(1e-12).unwrap();
        assert!((upper - c64::new(0.3, 0.4)).norm() < 1e-15 && upper.im > 0.0, "{ev:?}");
        assert_eq!(ev[1].alpha, ev[0].alpha.conj());
        assert_eq!(ev[1].beta, ev[0].beta);
        let real = ev[2].finite(1e-12).unwrap();
        assert_eq!(real.im, 0.0);
        assert!((real.re - 2.0).abs() < 1e-15);
        // The infinite one scaled to exactly (1, 0), without a 0/0 in its phase.
        assert_eq!((ev[3].alpha, ev[3].beta), (c64::new(1.0, 0.0), c64::new(0.0, 0.0)));
        assert!(ev[3].finite(1e-12).is_none());
        // A singular pencil's 0/0 stays 0/0, not NaN.
        assert_eq!((ev[4].alpha, ev[4].beta), (c64::new(0.0, 0.0), c64::new(0.0, 0.0)));
    }

    #[test]
    fn finiteness_is_relative_and_a_vanishing_pair_is_not_finite() {
        // The same eigenvalue 0.5 and the same infinite one at every scale of (α, β).
        for scale in [1e-20, 1.0, 1e20] {
            let half = PencilEigenvalue { alpha: c64::new(0.5 * scale, 0.0), beta: c64::new(scale, 0.0) };
            assert_eq!(half.finite(1e-12), Some(c64::new(0.5, 0.0)), "scale {scale}");
            let huge = PencilEigenvalue { alpha: c64::new(scale, 0.0), beta: c64::new(1e-14 * scale, 0.0) };
            assert_eq!(huge.finite(1e-12), None, "scale {scale}");
        }
        // α = β = 0 (a singular pencil's): no eigenvalue, and never 0/0 = NaN.
        let vanishing = PencilEigenvalue { alpha: c64::new(0.0, 0.0), beta: c64::new(0.0, 0.0) };
        assert_eq!(vanishing.finite(1e-12), None);
    }

    #[test]
    fn an_empty_pencil_has_no_eigenvalues() {
        assert!(generalised_eigenvalues(&Matrix::zeros(0, 0), &Matrix::zeros(0, 0)).unwrap().is_empty());
    }

    #[test]
    fn one_by_one_pencil() {
        let ev = generalised_eigenvalues(&from_row_slice(1, 1, &[3.0]), &from_row_slice(1, 1, &[2.0])).unwrap();
        assert!((ev[0].finite(1e-12).unwrap().re - 1.5).abs() < 1e-15);
    }
}
