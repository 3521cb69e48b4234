//! The closed loop's frequency response through the structure of K̄: the delay line is
//! z^−k exactly (never a state) and the FIR taps are summed by Goertzel's recurrence, so one
//! frequency costs O(N·lr·h) for the taps and a Hessenberg solve of the loop's minimal
//! realisation (at most G's order plus K̄'s IIR order, ng + nk), never anything of
//! order N.

use super::closed_loop::plant;
use crate::design::Design;
use crate::error::{Error, Result};
use crate::h2::PreviewController;
use crate::linalg::{Matrix, c64, eye, hstack, sub, vstack, zeros};
use crate::lti::{StateSpace, lft};

/// The staircase tolerance of the loop's minimal realisation (relative to ‖[A B]‖_F).
const MINIMAL_TOLERANCE: f64 = 1e-10;

/// The FIR taps of K̄ on the first previewed channel r₁, laid out for [`FirTaps::response`]:
/// tap j's column of h values, one after the other (the frequency response is of r₁
/// alone, so the other channels' columns are never summed).
#[derive(Debug, Clone)]
pub struct FirTaps {
    h: usize,
    n: usize,
    columns: Vec<f64>,
}

impl FirTaps {
    pub fn new(k: &PreviewController) -> Self {
        let (h, lr, n) = (k.fir.nrows(), k.previewed, k.preview);
        let columns = (0..n).flat_map(|j| (0..h).map(move |row| k.fir[(row, j * lr)])).collect();
        FirTaps { h, n, columns }
    }

    /// V(e^{jθ}) = Σ_j F_j e^{−jθ(N−j)} on r₁ at each angle of `thetas` (h values an
    /// angle, one angle after the other). With w = e^{−jθ}, V = w·P(w),
    /// P(w) = Σ_j F_j w^{N−1−j}: P by Goertzel's second-order recurrence
    /// s_j = F_j + 2 cos θ·s_{j−1} − s_{j−2}, P = s_{N−1} − w̄·s_{N−2}, in Reinsch's
    /// form ([`Angle`]), which stays accurate near θ = 0 and θ = π where the plain
    /// recurrence loses digits (Stoer and Bulirsch, Introduction to Numerical Analysis,
    /// §2.3.3). Real arithmetic, two multiply-adds a tap and row, against four
    /// multiplications for Horner's rule in w; [`LANES`] angles run side by side, since
    /// each recurrence is a chain of dependent operations.
    pub fn response(&self, thetas: &[f64]) -> Vec<c64> {
        let h = self.h;
        let mut out = Vec::with_capacity(thetas.len() * h);
        let (mut s, mut d) = (vec![0.0; LANES * h], vec![0.0; LANES * h]);
        for block in thetas.chunks(LANES) {
            let angles: Vec<Angle> = block.iter().map(|&theta| Angle::new(theta)).collect();
            s.fill(0.0);
            d.fill(0.0);
            for tap in self.columns.chunks_exact(h.max(1)).take(self.n) {
                for (l, angle) in angles.iter().enumerate() {
                    for (i, &f) in tap.iter().enumerate() {
                        let (s, d) = (&mut s[l * h + i], &mut d[l * h + i]);
                        *d = f + angle.k * *s + angle.sign * *d;
                        *s = *d + angle.sign * *s;
                    }
                }
            }
            for (l, angle) in angles.iter().enumerate() {
                out.extend((0..h).map(|i| angle.finish(s[l * h + i], d[l * h + i])));
            }
        }
        out
    }
}

/// Angles [`FirTaps::response`] sums side by side.
const LANES: usize = 4;

/// One angle of Reinsch's recurrence. Near θ = 0 (cos θ ≥ 0) it carries
/// d_j = s_j − s_{j−1}: d_j = F_j − 4 sin²(θ/2)·s_{j−1} + d_{j−1}, s_j = s_{j−1} + d_j;
/// near θ = π, d_j = s_j + s_{j−1}: d_j = F_j + 4 cos²(θ/2)·s_{j−1} − d_{j−1},
/// s_j = d_j − s_{j−1}. Both are d ← F + k·s + σ·d, s ← d + σ·s with σ = ±1.
struct Angle {
    k: f64,
    sign: f64,
    /// e^{−jθ}.
    w: c64,
}

impl Angle {
    fn new(theta: f64) -> Self {
        let (sin, cos) = (-theta).sin_cos();
        let half = 0.5 * theta;
        if cos >= 0.0 {
            Angle { k: -4.0 * half.sin().powi(2), sign: 1.0, w: c64::new(cos, sin) }
        } else {
            Angle { k: 4.0 * half.cos().powi(2), sign: -1.0, w: c64::new(cos, sin) }
        }
    }

    /// w·P from the last s and d: with s_{N−2} = σ(s − d),
    /// P = s − w̄·σ(s − d) = s·(1 − σ cos θ) + σ cos θ·d + j σ sin(−θ)·(s − d), where
    /// 1 − σ cos θ = −σk/2 (2 sin²(θ/2) or 2 cos²(θ/2), without cancellation).
    fn finish(&self, s: f64, d: f64) -> c64 {
        let (cos, sin, sign) = (self.w.re, self.w.im, self.sign);
        self.w * c64::new(s * (-sign * self.k / 2.0) + sign * cos * d, sign * sin * (s - d))
    }
}

/// The loop of G and K̄'s IIR part as one state space, state `[x; ξ]`, from the
/// controller's inputs other than y on the first channel, `[r₁(k−N); r₁(k); v]` (1, 1,
/// h; the plant receives r(k−N)), to `[e; u₁]` (the first regulated output and the first
/// control): the LTI toolkit's lower LFT of K̄'s IIR part around G extended by u and
/// those inputs as outputs, cut to these inputs and outputs and made minimal. Its poles are the closed loop's
/// controllable and observable ones, so its frequency response stays accurate where G's
/// poles lie on the unit circle (an integrator, the cart-table's triple pole at z = 1),
/// which the open-loop formula `T_z = G_zr·z⁻ᴺ + G_zu·T_u` loses to cancellation; so do
/// modes the loop cannot move (the ZMP servo's loop keeps four poles at exactly z = 1
/// that no input reaches), which the staircase removes.
fn loop_realisation(design: &Design, k: &PreviewController) -> Result<StateSpace> {
    let ch = design.channels();
    let g = plant(design)?;
    let (n, nz, q, m, lr, h) = (g.order(), ch.z, ch.y, ch.u, ch.r, k.fir.nrows());
    let b_r = sub(&g.b, 0, 0, n, lr);
    let b_u = sub(&g.b, 0, lr + ch.w, n, m);
    let (c_z, c_y) = (sub(&g.c, 0, 0, nz, n), sub(&g.c, nz, 0, q, n));
    let d = |r0: usize, nr: usize, c0: usize, nc: usize| sub(&g.d, r0, c0, nr, nc);
    let (d_zr, d_zu, d_yr, d_yu) = (d(0, nz, 0, lr), d(0, nz, lr + ch.w, m), d(nz, q, 0, lr), d(nz, q, lr + ch.w, m));
    let inputs = 2 * lr + h;
    let b = hstack(&[&b_r, &zeros(n, lr + h), &b_u]);
    let c = vstack(&[&c_z, &zeros(m, n), &c_y, &zeros(inputs, n)]);
    let d = vstack(&[
        &hstack(&[&d_zr, &zeros(nz, lr + h), &d_zu]),
        &hstack(&[&zeros(m, inputs), &eye(m)]),
        &hstack(&[&d_yr, &zeros(q, lr + h), &d_yu]),
        &hstack(&[&eye(inputs), &zeros(inputs, m)]),
    ]);
    let extended = StateSpace::named("plant with its loop signals", g.a.clone(), b, c, d, g.domain)?;
    let iir = StateSpace::named("controller", k.a.clone(), k.b.clone(), k.c.clone(), k.d.clone(), g.domain)?;
    let closed = lft(&extended, &iir, q + inputs, m)?;
    // Only what the chart shows, e and u₁ from r₁(k−N), r₁(k) and v: two outputs, so
    // the minimal realisation keeps fewer states and each frequency solves for two
    // right-hand sides (the LTI toolkit evaluates it through its dual).
    let (rows, columns): ([usize; 2], Vec<usize>) = ([0, nz], [0, lr].into_iter().chain(2 * lr..inputs).collect());
    let of_columns = |x: &Matrix| Matrix::from_fn(x.nrows(), columns.len(), |i, j| x[(i, columns[j])]);
    let of_rows = |x: &Matrix| Matrix::from_fn(rows.len(), x.ncols(), |i, j| x[(rows[i], j)]);
    StateSpace::named(
        "the loop from r₁ to e and u₁",
        closed.a.clone(),
        of_columns(&closed.b),
        of_rows(&closed.c),
        of_rows(&of_columns(&closed.d)),
        g.domain,
    )?
    .minimal(MINIMAL_TOLERANCE)
}

/// The closed-loop responses from the first previewed channel r₁(k) (as the controller
/// receives it) to the first regulated output e and to the first control u, at the
/// frequencies `omega` (rad/s): with d = z^−N and V(z) the taps' response, the
/// [`loop_realisation`]'s response `T_L(z)` (the LTI toolkit's Hessenberg evaluation,
/// O(n²) per frequency) on the input weights of r₁,
/// `T = T_L,old·d + T_L,new + T_L,v·V(z)`.
pub fn frequency_response(design: &Design, k: &PreviewController, omega: &[f64]) -> Result<Vec<(c64, c64)>> {
    let (n, h) = (k.preview, k.fir.nrows());
    let cl = loop_realisation(design, k)?;
    let points: Vec<c64> = omega.iter().map(|&w| cl.frequency_point(w)).collect();
    let taps = FirTaps::new(k).response(&points.iter().map(|z| z.arg()).collect::<Vec<_>>());
    omega
        .iter()
        .zip(&points)
        .zip((0..omega.len()).map(|i| &taps[i * h..(i + 1) * h]))
        .zip(cl.frequency_response(omega)?)
        .map(|(((&w, z), v), t)| {
            let delay = z.powi(-(n as i32));
            let of_r1 = |row: usize| -> c64 {
                let fir: c64 = (0..h).map(|i| v[i] * t[(row, 2 + i)]).sum();
                delay * t[(row, 0)] + t[(row, 1)] + fir
            };
            let (e, u) = (of_r1(0), of_r1(1));
            if e.re.is_finite() && e.im.is_finite() && u.re.is_finite() && u.im.is_finite() {
                Ok((e, u))
            } else {
                Err(Error::numerical("the closed-loop frequency response", format!("not finite at ω = {w} rad/s")))
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::SplitMix64;

    /// V(e^{jθ}) term by term, each power of e^{−jθ} from its own angle.
    fn direct(taps: &FirTaps, theta: f64) -> Vec<c64> {
        (0..taps.h)
            .map(|row| {
                (0..taps.n).map(|j| c64::from_polar(taps.columns[j * taps.h + row], -theta * (taps.n - j) as f64)).sum()
            })
            .collect()
    }

    #[test]
    fn the_taps_response_is_the_direct_sum_near_dc_near_nyquist_and_between() {
        let (h, n) = (3, 1000);
        let mut rng = SplitMix64::new(20261218);
        let columns = (0..h * n).map(|_| rng.unit() - 0.5).collect();
        let taps = FirTaps { h, n, columns };
        let pi = std::f64::consts::PI;
        let thetas = [3e-4 * pi, 1e-2, 0.7, pi / 2.0, 2.9, pi * (1.0 - 1e-4), pi];
        let fast = taps.response(&thetas);
        assert_eq!(fast.len(), thetas.len() * h);
        for (&theta, fast) in thetas.iter().zip(fast.chunks_exact(h)) {
            let exact = direct(&taps, theta);
            let scale: f64 = exact.iter().map(|v| v.norm()).fold(1.0, f64::max);
            for (f, e) in fast.iter().zip(&exact) {
                assert!((f - e).norm() < 1e-13 * scale * n as f64, "θ = {theta}: {f} against {e}");
            }
        }
        assert_eq!(FirTaps { h: 2, n: 0, columns: vec![] }.response(&[0.3]), vec![c64::new(0.0, 0.0); 2]);
    }
}
