//! The closed loop's frequency response through the structure of K̄: the delay line is
//! z^−k exactly (never a state) and the FIR taps are summed by Horner's rule, so one
//! frequency costs O(N·lr·h) for the taps and a solve of K̄'s IIR order (ng + nr), never
//! anything of order N.

use faer::linalg::solvers::Solve;

use super::closed_loop::plant;
use crate::design::Design;
use crate::error::{Error, Result};
use crate::h2::PreviewController;
use crate::linalg::{Matrix, c64};

type CMat = faer::Mat<c64>;

fn complex(m: &Matrix) -> CMat {
    CMat::from_fn(m.nrows(), m.ncols(), |i, j| c64::new(m[(i, j)], 0.0))
}

/// The FIR taps of K̄ laid out for Horner's rule: tap j's (h × lr) block, column-major,
/// one after the other.
#[derive(Debug, Clone)]
pub struct Taps {
    h: usize,
    lr: usize,
    n: usize,
    blocks: Vec<f64>,
}

impl Taps {
    pub fn new(k: &PreviewController) -> Self {
        let (h, lr, n) = (k.fir.nrows(), k.previewed, k.preview);
        let mut blocks = Vec::with_capacity(h * lr * n);
        for j in 0..n {
            for col in 0..lr {
                blocks.extend((0..h).map(|row| k.fir[(row, j * lr + col)]));
            }
        }
        Taps { h, lr, n, blocks }
    }

    /// V(z) = Σ_j F_j z^−(N−j) (h × lr, column-major) by Horner's rule in w = z⁻¹:
    /// acc ← (acc + F_j)·w for j = 0 … N − 1.
    pub fn at(&self, w: c64) -> Vec<c64> {
        let size = self.h * self.lr;
        let mut acc = vec![c64::new(0.0, 0.0); size];
        for tap in self.blocks.chunks_exact(size.max(1)).take(self.n) {
            for (a, &f) in acc.iter_mut().zip(tap) {
                *a = (*a + f) * w;
            }
        }
        acc
    }
}

/// K̄(z) split as `(K_y(z), K_r(z))`: with ζ = [y; r(k−N); r(k); v],
/// `K_r(z) = C(zI − A)⁻¹B_R(z) + D_R(z)`, `B_R = B_old z^−N + B_new + B_v V(z)` (likewise
/// D_R; for N = 0, r(k−N) = r(k)).
pub fn controller_at(k: &PreviewController, taps: &Taps, z: c64) -> Result<(CMat, CMat)> {
    let (nk, m, q, lr, n) = (k.order(), k.c.nrows(), k.measurements, k.previewed, k.preview);
    let h = k.fir.nrows();
    let w = c64::new(1.0, 0.0) / z;
    let v = taps.at(w);
    let delay = w.powi(n as i32);
    // [B; D] on r: B_old·z^−N + B_new + B_v·V.
    let bd = |row: usize, col: usize| if row < nk { k.b[(row, col)] } else { k.d[(row - nk, col)] };
    let bd_r = CMat::from_fn(nk + m, lr, |row, c| {
        let fir: c64 = (0..h).map(|i| v[c * h + i] * bd(row, q + 2 * lr + i)).sum();
        delay * bd(row, q + c) + bd(row, q + lr + c) + fir
    });
    let pencil = CMat::from_fn(nk, nk, |i, j| if i == j { z } else { c64::new(0.0, 0.0) }) - complex(&k.a);
    let rhs = CMat::from_fn(nk, q + lr, |i, j| if j < q { c64::new(k.b[(i, j)], 0.0) } else { bd_r[(i, j - q)] });
    let x = pencil.partial_piv_lu().solve(&rhs);
    let cx = complex(&k.c) * &x;
    let k_y = CMat::from_fn(m, q, |i, j| cx[(i, j)] + k.d[(i, j)]);
    let k_r = CMat::from_fn(m, lr, |i, j| cx[(i, q + j)] + bd_r[(nk + i, j)]);
    if k_y.as_ref().is_all_finite() && k_r.as_ref().is_all_finite() {
        Ok((k_y, k_r))
    } else {
        Err(Error::numerical("the controller's frequency response", format!("z = {z} is a pole of K̄")))
    }
}

/// The closed-loop responses from the first previewed channel r₁(k) (as the controller
/// receives it) to the first regulated output e and to the first control u, at the
/// frequencies `omega` (rad/s): with d = z^−N,
/// `T_u = (I − K_y G_yu)⁻¹(K_y G_yr d + K_r)`, `T_z = G_zr d + G_zu T_u`.
pub fn frequency_response(design: &Design, k: &PreviewController, omega: &[f64]) -> Result<Vec<(c64, c64)>> {
    let ch = design.channels();
    let g = plant(design)?;
    let (q, lr, n) = (k.measurements, k.previewed, k.preview);
    let taps = Taps::new(k);
    let plant_response = g.frequency_response(omega)?;
    omega
        .iter()
        .zip(plant_response)
        .map(|(&w, gz)| {
            let z = g.frequency_point(w);
            let delay = z.powi(-(n as i32));
            let gblock = |r0: usize, nr: usize, c0: usize, nc: usize| gz.as_ref().submatrix(r0, c0, nr, nc).to_owned();
            let (g_zr, g_zu) = (gblock(0, ch.z, 0, lr), gblock(0, ch.z, lr + ch.w, ch.u));
            let (g_yr, g_yu) = (gblock(ch.z, q, 0, lr), gblock(ch.z, q, lr + ch.w, ch.u));
            let (k_y, k_r) = controller_at(k, &taps, z)?;
            let lhs = CMat::identity(ch.u, ch.u) - &k_y * &g_yu;
            let rhs = faer::Scale(delay) * (&k_y * &g_yr) + &k_r;
            let t_u = lhs.partial_piv_lu().solve(&rhs);
            let t_z = faer::Scale(delay) * &g_zr + &g_zu * &t_u;
            let (e, u) = (t_z[(0, 0)], t_u[(0, 0)]);
            if e.re.is_finite() && e.im.is_finite() && u.re.is_finite() && u.im.is_finite() {
                Ok((e, u))
            } else {
                Err(Error::numerical("the closed-loop frequency response", format!("not finite at ω = {w} rad/s")))
            }
        })
        .collect()
}
