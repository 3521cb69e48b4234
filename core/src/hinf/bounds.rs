//! γ_low, the plant-sized lower bound on the achievable full-information H∞ level
//! (thesis §7.2, Lemma 7.5).
//!
//! Lemma 7.5: a stabilising X of (6.1) needs the extended symplectic pencil (6.6) to be
//! dichotomic, and by Lemma 7.4 its non-zero eigenvalues do not depend on N, so the
//! plant-sized pencil decides. Its unit-circle eigenvalues e^{jθ} are the points where
//! the Popov function Π = G'G − diag(γ²I, 0) of the plant `[η_r, w, u] → z` is singular,
//! i.e. (under (A2)–(A3)) where γ is a singular value of `(I − P_u)·G_d(e^{jθ})`, with
//! G_d = [G_r·Wr, G_w], G_u the control column and P_u the orthogonal projector onto the
//! range of G_u(e^{jθ}) (the delay z^−N is unitary on the circle and drops out). Since the
//! feasible set of γ is an interval [γ_opt, ∞), every γ above γ_opt is dichotomic, so
//!
//! ```text
//! γ_low = sup_θ σ̄((I − P_u(θ)) G_d(θ)) ≤ γ_opt,
//! ```
//!
//! the infimal γ above which the pencil stays dichotomic. (Independently of the pencil,
//! each value σ̄((I − P_u)G_d(e^{jθ})) bounds γ_opt: any closed loop is G_d + G_u·Q at
//! each frequency.) We compute the supremum by the level-set iteration of Boyd and
//! Balakrishnan: at a level γ the unit-circle eigenvalues of the pencil at γ are the
//! frequencies where a singular value crosses γ; evaluating at the midpoints raises γ,
//! until the pencil has none left. Every value is an evaluation at some frequency, so the
//! result is a lower bound even if the iteration stops early.

use super::full_information::PreviewData;
use super::reduction::{DareData, ZeroPreviewPlant};
use crate::error::{Error, Result};
use crate::linalg::{Matrix, block, c64, eye, generalised_eigenvalues, zeros};
use faer::Mat;

/// Frequencies of the initial grid on (0, π].
const GRID: usize = 64;
/// Level-set iterations at most.
const MAX_ITERATIONS: usize = 40;
/// An eigenvalue is on the unit circle when its modulus is within this of 1.
const CIRCLE_TOLERANCE: f64 = 1e-6;

/// The bound and where it is attained.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GammaLow {
    /// γ_low (Lemma 7.5).
    pub gamma: f64,
    /// The frequency θ (rad/sample, in [0, π]) of the supremum.
    pub theta: f64,
}

/// γ_low of Lemma 7.5 for the full-information preview problem.
pub fn gamma_low(data: &PreviewData) -> Result<GammaLow> {
    let plant = ZeroPreviewPlant::new(&data.parts, &data.wr, data.sizes);
    let l = data.sizes.lr + data.sizes.lw;
    let mut best = GammaLow { gamma: 0.0, theta: 0.0 };
    for k in 1..=GRID {
        best = better(best, &plant, l, std::f64::consts::PI * k as f64 / GRID as f64);
    }
    for _ in 0..MAX_ITERATIONS {
        let level = best.gamma * (1.0 + 1e-9) + f64::MIN_POSITIVE;
        let mut angles = crossing_angles(&plant.dare(data.sizes, level), best.gamma)?;
        if angles.is_empty() {
            break;
        }
        angles.extend([0.0, std::f64::consts::PI]);
        angles.sort_by(f64::total_cmp);
        let before = best.gamma;
        let midpoints: Vec<f64> = angles.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
        for theta in angles.iter().chain(midpoints.iter()) {
            best = better(best, &plant, l, *theta);
        }
        if best.gamma <= before * (1.0 + 1e-12) {
            break;
        }
    }
    Ok(best)
}

/// `best` or the value at θ, whichever is larger.
fn better(best: GammaLow, plant: &ZeroPreviewPlant, l: usize, theta: f64) -> GammaLow {
    match residual_gain(plant, l, theta) {
        Some(g) if g > best.gamma => GammaLow { gamma: g, theta },
        _ => best,
    }
}

/// σ̄((I − P_u)G_d(e^{jθ})), or `None` at a pole of the plant.
fn residual_gain(plant: &ZeroPreviewPlant, l: usize, theta: f64) -> Option<f64> {
    if l == 0 {
        return Some(0.0);
    }
    let n = plant.a.nrows();
    let z = c64::new(theta.cos(), theta.sin());
    let cplx = |m: &Matrix| Mat::from_fn(m.nrows(), m.ncols(), |i, j| c64::new(m[(i, j)], 0.0));
    let pencil = Mat::from_fn(n, n, |i, j| if i == j { z } else { c64::new(0.0, 0.0) }) - cplx(&plant.a);
    let g = cplx(&plant.c1) * solve_complex(&pencil, &cplx(&plant.b))? + cplx(&plant.d1);
    let (p, k) = (g.nrows(), g.ncols());
    let gd = g.as_ref().submatrix(0, 0, p, l).to_owned();
    let gu = g.as_ref().submatrix(0, l, p, k - l).to_owned();
    let gram = gu.adjoint() * &gu;
    let x = solve_complex(&gram, &(gu.adjoint() * &gd))?;
    let res = &gd - &gu * x;
    let s = res.singular_values().ok()?;
    let top = s.iter().copied().fold(0.0, f64::max);
    top.is_finite().then_some(top)
}

/// `a⁻¹ b` for complex matrices, `None` when `a` is singular to working precision.
fn solve_complex(a: &Mat<c64>, b: &Mat<c64>) -> Option<Mat<c64>> {
    use faer::linalg::solvers::Solve;
    let lu = a.partial_piv_lu();
    let u = lu.U();
    let n = a.nrows();
    let (lo, hi) = (0..n).map(|i| u[(i, i)].norm()).fold((f64::INFINITY, 0.0f64), |(l, h), p| (l.min(p), h.max(p)));
    (n == 0 || lo > hi * n as f64 * f64::EPSILON).then(|| lu.solve(b))
}

/// The angles θ ∈ [0, π] of the unit-circle eigenvalues of the extended symplectic
/// pencil (6.6) `M − λZ` of `d`, where M = [A, 0, B; Q, −I, L'; L, 0, R] and
/// Z = [I, 0, 0; 0, −A', 0; 0, −B', 0]. `gamma` names the level in errors.
fn crossing_angles(d: &DareData, gamma: f64) -> Result<Vec<f64>> {
    let (n, k) = (d.a.nrows(), d.b.ncols());
    let m = block(&[
        &[&d.a, &zeros(n, n), &d.b],
        &[&d.q, &(-eye(n)), &d.l.transpose().to_owned()],
        &[&d.l, &zeros(k, n), &d.r],
    ]);
    let z = block(&[
        &[&eye(n), &zeros(n, n), &zeros(n, k)],
        &[&zeros(n, n), &(-d.a.transpose().to_owned()), &zeros(n, k)],
        &[&zeros(k, n), &(-d.b.transpose().to_owned()), &zeros(k, k)],
    ]);
    let eigs = generalised_eigenvalues(&m, &z)
        .map_err(|e| Error::numerical(format!("γ_low pencil (7.13) at γ = {gamma:.6e}"), e.to_string()))?;
    Ok(eigs
        .iter()
        .filter_map(|e| e.finite(1e-12))
        .filter(|l| (l.norm() - 1.0).abs() < CIRCLE_TOLERANCE && l.im >= 0.0)
        .map(|l| l.im.atan2(l.re))
        .collect())
}
