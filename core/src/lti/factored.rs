//! A zero-pole-gain system as factored text, and the gain that holds the DC or the
//! high-frequency gain while its roots move: what lets the page's plant map move a
//! pole or zero and write the plant back as a transfer function.
//!
//! The text is `k (x − z₁)(x² − 2a x + a² + b²)/((x − p₁)…)`, one factor per real root
//! and per conjugate pair, equal factors written once with a power. Every coefficient is
//! rounded to [`DIGITS`] significant digits before it is printed: far below the
//! precision of a position on a chart, and enough to remove the rounding noise of
//! multiplying out (`0.9² + 0.1²` prints `0.82`, not `0.8200000000000001`).
//! [`TransferFunction::parse`] reads the text back to the same polynomials, up to that
//! rounding.

use super::tf::{factor, number};
use super::zpk::{CONJUGATE_TOL, real_factors};
use super::{TimeDomain, ZeroPoleGain};
use crate::error::{Error, Result};
use crate::linalg::c64;

/// Significant digits of every printed coefficient.
pub const DIGITS: usize = 15;

/// `c` rounded to [`DIGITS`] significant digits (what the factored text prints).
pub fn round_significant(c: f64) -> f64 {
    format!("{c:.*e}", DIGITS - 1).parse().unwrap_or(c)
}

/// Which gain stays fixed when roots move.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GainLock {
    /// The steady-state gain: `G(0)` (continuous) or `G(1)` (discrete).
    Dc,
    /// The gain at the highest frequency: the leading coefficient `k` (continuous, where
    /// `G(s) ≈ k·s^(m−n)` as `s → ∞`) or `G(−1)`, the gain at the Nyquist frequency
    /// (discrete).
    HighFrequency,
}

impl GainLock {
    /// The point `x₀` where the gain is held; `None` is infinity (continuous, high
    /// frequency), where the leading coefficient is held.
    fn point(self, domain: TimeDomain) -> Option<f64> {
        match (self, domain) {
            (GainLock::Dc, TimeDomain::Continuous) => Some(0.0),
            (GainLock::Dc, TimeDomain::Discrete { .. }) => Some(1.0),
            (GainLock::HighFrequency, TimeDomain::Continuous) => None,
            (GainLock::HighFrequency, TimeDomain::Discrete { .. }) => Some(-1.0),
        }
    }
}

impl ZeroPoleGain {
    /// The gain `lock` holds: `k·Π(x₀ − zᵢ)/Π(x₀ − pⱼ)` at the lock's point `x₀`, or `k`
    /// at infinity. Roots at `x₀` itself (an integrator for the DC gain) are left out,
    /// so the value is the finite gain of the rest, `lim G(x)·(x − x₀)^ν` — for
    /// `101/(s(s² + 2s + 101))` the DC lock holds 1, the velocity gain. A ν-fold root
    /// computed as eigenvalues lands on a circle of radius about ε^(1/ν) around `x₀`
    /// (the cart-table's triple pole at s = 0 at about 6e-6), so ν roots that close count
    /// as at `x₀` ([`roots_at`]).
    pub fn gain_at(&self, lock: GainLock) -> f64 {
        let Some(x0) = lock.point(self.domain) else { return self.gain };
        let x0 = c64::new(x0, 0.0);
        let product = |roots: &[c64]| {
            let at = roots_at(roots, x0);
            roots.iter().zip(at).filter(|(_, at)| !at).fold(c64::new(1.0, 0.0), |acc, (r, _)| acc * (x0 - r))
        };
        (product(&self.zeros) / product(&self.poles) * self.gain).re
    }

    /// The same zeros and poles with the gain `k` for which [`ZeroPoleGain::gain_at`]
    /// is `value`; an error when the roots make that gain non-finite.
    pub fn with_gain_at(&self, lock: GainLock, value: f64) -> Result<ZeroPoleGain> {
        let unit = ZeroPoleGain { gain: 1.0, ..self.clone() }.gain_at(lock);
        let gain = value / unit;
        if !(value.is_finite() && gain.is_finite()) {
            return Err(Error::input(
                "zero-pole-gain gain",
                format!("holding the gain {} at these roots needs a gain k = {}", crate::error::short(value), gain),
                "move the roots away from the point where the gain is held, or hold the other gain",
            ));
        }
        ZeroPoleGain::new(self.zeros.clone(), self.poles.clone(), gain, self.domain)
    }

    /// The factored text (module documentation) that [`super::TransferFunction::parse`]
    /// reads back; an error names a complex root without its conjugate partner.
    pub fn factored(&self) -> Result<String> {
        let x = if self.domain.is_discrete() { 'z' } else { 's' };
        let gain = round_significant(self.gain);
        if gain == 0.0 {
            return Ok("0".into());
        }
        let zeros = product_text(&real_factors(&self.zeros, "zeros")?, x);
        let poles = real_factors(&self.poles, "poles")?;
        let numerator = match (zeros.is_empty(), gain) {
            (true, _) => number(gain),
            (false, 1.0) => zeros.join(" "),
            (false, -1.0) => format!("-{}", zeros.join(" ")),
            (false, _) => format!("{} {}", number(gain), zeros.join(" ")),
        };
        let denominator = product_text(&poles, x);
        Ok(match denominator.len() {
            0 => numerator,
            1 => format!("{numerator}/{}", denominator[0]),
            _ => format!("{numerator}/({})", denominator.join(" ")),
        })
    }
}

/// Whether the root `r` is at the point `x0` (to the tolerance that pairs conjugates).
/// The relative perturbation whose ν-th root bounds the spread of a computed ν-fold root
/// (a thousand rounding errors).
const ROOT_PERTURBATION: f64 = 1e3 * f64::EPSILON;

/// Which of `roots` are a root at `x0`: the ν nearest, for the largest ν whose nearest
/// ν all lie within [`ROOT_PERTURBATION`]^(1/ν) of it (and at least within
/// [`CONJUGATE_TOL`]; relative to max(1, |x0|)), the spread a ν-fold root has when
/// computed ([`ZeroPoleGain::gain_at`]).
fn roots_at(roots: &[c64], x0: c64) -> Vec<bool> {
    let scale = x0.norm().max(1.0);
    let mut order: Vec<usize> = (0..roots.len()).collect();
    order.sort_by(|&i, &j| (roots[i] - x0).norm().total_cmp(&(roots[j] - x0).norm()));
    let spread = |nu: usize| ROOT_PERTURBATION.powf(1.0 / nu as f64).max(CONJUGATE_TOL) * scale;
    let within = |nu: usize| (roots[order[nu - 1]] - x0).norm() <= spread(nu);
    let nu = (1..=roots.len()).rev().find(|&nu| within(nu)).unwrap_or(0);
    let mut at = vec![false; roots.len()];
    for &i in &order[..nu] {
        at[i] = true;
    }
    at
}

/// Each distinct factor once, as `(x - 0.5)`, `x` or `(x^2 - 1.8 x + 0.82)^2`, in the
/// order of first appearance.
fn product_text(factors: &[Vec<f64>], x: char) -> Vec<String> {
    let mut distinct: Vec<(Vec<f64>, u32)> = Vec::new();
    for f in factors {
        let f: Vec<f64> = f.iter().map(|&c| round_significant(c)).collect();
        match distinct.iter_mut().find(|(g, _)| *g == f) {
            Some((_, power)) => *power += 1,
            None => distinct.push((f, 1)),
        }
    }
    distinct
        .iter()
        .map(|(f, power)| match power {
            1 => factor(f, x),
            _ => format!("{}^{power}", factor(f, x)),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lti::TransferFunction;
    use crate::random::SplitMix64;

    fn c(re: f64, im: f64) -> c64 {
        c64::new(re, im)
    }

    fn zpk(zeros: &[c64], poles: &[c64], gain: f64, domain: TimeDomain) -> ZeroPoleGain {
        ZeroPoleGain::new(zeros.to_vec(), poles.to_vec(), gain, domain).unwrap()
    }

    #[test]
    fn factored_text_reads_as_written() {
        let z = TimeDomain::Discrete { ts: 0.1 };
        let g = zpk(&[c(0.5, 0.0)], &[c(0.9, 0.1), c(0.9, -0.1), c(0.0, 0.0)], 2.0, z);
        assert_eq!(g.factored().unwrap(), "2 (z - 0.5)/((z^2 - 1.8 z + 0.82) z)");
        let s = TimeDomain::Continuous;
        let g = zpk(&[], &[c(0.0, 0.0), c(-1.0, 10.0), c(-1.0, -10.0)], 101.0, s);
        assert_eq!(g.factored().unwrap(), "101/(s (s^2 + 2 s + 101))");
        let g = zpk(&[c(-1.0, 0.0), c(-1.0, 0.0)], &[c(-2.0, 0.0)], -1.0, s);
        assert_eq!(g.factored().unwrap(), "-(s + 1)^2/(s + 2)");
        assert_eq!(zpk(&[c(3.0, 0.0)], &[], 1.0, s).factored().unwrap(), "(s - 3)");
        assert_eq!(zpk(&[], &[c(0.25, 0.0)], 1e-8, z).factored().unwrap(), "1e-8/(z - 0.25)");
        assert_eq!(zpk(&[c(1.0, 0.0)], &[c(0.5, 0.0)], 0.0, z).factored().unwrap(), "0");
        // The text parses to the polynomials the roots multiply out to.
        let g = zpk(&[c(0.5, 0.0)], &[c(0.9, 0.1), c(0.9, -0.1), c(0.0, 0.0)], 2.0, z);
        let parsed = TransferFunction::parse(&g.factored().unwrap(), Some(0.1)).unwrap();
        assert_eq!(parsed.num, vec![2.0, -1.0]);
        assert_eq!(parsed.den, vec![1.0, -1.8, 0.82, 0.0]);
    }

    /// `real` random real roots and `pairs` conjugate pairs, at least `gap` from each
    /// other and from `others`, on a 10⁻³ grid (where a drag on the page puts them),
    /// inside radius `radius`.
    fn random_roots(
        rng: &mut SplitMix64,
        (real, pairs): (usize, usize),
        radius: f64,
        gap: f64,
        others: &[c64],
    ) -> Vec<c64> {
        let mut roots: Vec<c64> = Vec::new();
        let grid = |v: f64| (v * 1e3).round() / 1e3;
        let far = |roots: &[c64], r: c64| {
            roots.iter().chain(others).all(|q| (q - r).norm() >= gap && (q - r.conj()).norm() >= gap)
        };
        while roots.len() < real + 2 * pairs {
            let re = grid(radius * (2.0 * rng.unit() - 1.0));
            let pair = roots.len() >= real;
            let im = if pair { grid(gap / 2.0 + (radius - gap / 2.0) * rng.unit()) } else { 0.0 };
            let r = c(re, im);
            if r.norm() <= radius && far(&roots, r) {
                roots.push(r);
                if pair {
                    roots.push(r.conj());
                }
            }
        }
        roots
    }

    /// The index of the root of `among` nearest to `r` and its distance.
    fn nearest(among: &[c64], r: c64) -> (usize, f64) {
        among.iter().map(|q| (q - r).norm()).enumerate().min_by(|a, b| a.1.total_cmp(&b.1)).unwrap()
    }

    #[test]
    fn random_roots_survive_text_and_back() {
        for seed in 0..300u64 {
            let mut rng = SplitMix64::new(seed);
            let discrete = seed % 2 == 0;
            let (domain, radius) =
                if discrete { (TimeDomain::Discrete { ts: 0.01 }, 1.5) } else { (TimeDomain::Continuous, 20.0) };
            let pick = |rng: &mut SplitMix64, n: usize| (rng.next_u64() % (n as u64 + 1)) as usize;
            let gap = 0.1 * radius;
            let counts = [1 + pick(&mut rng, 2), pick(&mut rng, 2), pick(&mut rng, 2), pick(&mut rng, 1)];
            let poles = random_roots(&mut rng, (counts[0], counts[1]), radius, gap, &[]);
            let zeros = random_roots(&mut rng, (counts[2], counts[3]), radius, gap, &poles);
            let (zeros, poles) = (&zeros[..], &poles[..]);
            let gain = (4.0 * rng.unit() - 2.0) * 10f64.powi((pick(&mut rng, 6) as i32) - 3);
            let g = zpk(zeros, poles, gain, domain);
            let text = g.factored().unwrap();
            let parsed =
                TransferFunction::parse(&text, Some(0.01)).unwrap_or_else(|e| panic!("seed {seed}: {text}: {e}"));
            assert_eq!(parsed.domain, domain, "seed {seed}: {text}");
            // Independently of any root finding: the text's G equals k·Π(x − zᵢ)/Π(x − pⱼ).
            // (At points beyond every root, where neither form loses digits to cancellation.)
            for x in [0.3, 2.0, 4.1].map(|theta| c64::from_polar(1.3 * radius, theta)) {
                let product = |roots: &[c64]| roots.iter().fold(c(1.0, 0.0), |acc, r| acc * (x - r));
                let direct = product(zeros) / product(poles) * gain;
                let error = (parsed.evaluate(x) - direct).norm() / direct.norm();
                assert!(error < 1e-12, "seed {seed}: {text} at {x}: {error:e}");
            }
            // And the roots come back, to 1e-12 in the z-plane. In the s-plane they are
            // eigenvalues of a companion matrix whose entries reach 10⁶ (roots out to
            // |s| = 20), so their error ε·‖companion‖ is about 1e-10 relative; a drag never
            // recomputes them, the page keeps the roots it placed.
            let tolerance = if discrete { 1e-12 } else { 1e-10 };
            let back = parsed.to_zero_pole_gain().unwrap();
            assert!((back.gain - gain).abs() <= 1e-12 * gain.abs(), "seed {seed}: gain {} vs {gain}", back.gain);
            for (given, found) in [(zeros, &back.zeros), (poles, &back.poles)] {
                assert_eq!(given.len(), found.len(), "seed {seed}: {text}");
                for &r in given {
                    let (_, distance) = nearest(found, r);
                    let allowed = tolerance * r.norm().max(1.0);
                    assert!(distance <= allowed, "seed {seed}: {r} in {text}: {distance:e} > {allowed:e}");
                }
            }
        }
    }

    #[test]
    fn locks_hold_their_gain() {
        let s = TimeDomain::Continuous;
        let g = zpk(&[], &[c(0.0, 0.0), c(-1.0, 10.0), c(-1.0, -10.0)], 101.0, s);
        assert!((g.gain_at(GainLock::Dc) - 1.0).abs() < 1e-15);
        assert_eq!(g.gain_at(GainLock::HighFrequency), 101.0);
        let moved = zpk(&[], &[c(0.0, 0.0), c(-1.5, 10.0), c(-1.5, -10.0)], 1.0, s);
        assert!((moved.with_gain_at(GainLock::Dc, 1.0).unwrap().gain - 102.25).abs() < 1e-12);
        // Discrete: G(1) and G(−1) from the polynomials, independently of the roots.
        let z = TimeDomain::Discrete { ts: 1.0 };
        let g = zpk(&[c(0.5, 0.0)], &[c(0.2, 0.3), c(0.2, -0.3)], 3.0, z);
        let tf = g.to_transfer_function().unwrap();
        assert!((g.gain_at(GainLock::Dc) - tf.evaluate(c(1.0, 0.0)).re).abs() < 1e-14);
        assert!((g.gain_at(GainLock::HighFrequency) - tf.evaluate(c(-1.0, 0.0)).re).abs() < 1e-14);
        let e = zpk(&[], &[c(1.0, 0.0)], 1.0, z).with_gain_at(GainLock::HighFrequency, f64::INFINITY).unwrap_err();
        assert!(e.to_string().contains("zero-pole-gain gain"), "{e}");
    }

    #[test]
    fn a_computed_multiple_root_at_the_lock_point_counts_as_there() {
        // The cart-table ZMP model p = (1 − (z_c/g)s²)/s³ as a chain of integrators: its
        // triple pole at s = 0 comes out of the eigenvalue solver as a cluster of radius
        // about ε^(1/3), and lim s³·G(s) = 1 is what the DC lock holds.
        let zc_g: f64 = 0.814 / 9.8;
        use crate::linalg::{Lu, Matrix, eigenvalues};
        let chain = Matrix::from_fn(3, 3, |i, j| if j == i + 1 { 1.0 } else { 0.0 });
        // In other state coordinates, as a minimal realisation leaves it.
        let t = Matrix::from_fn(3, 3, |i, j| [[1.0, 0.3, -0.7], [0.2, 1.0, 0.4], [-0.5, 0.6, 1.0]][i][j]);
        let a = Lu::new(&t, "T").unwrap().inverse() * &chain * &t;
        let poles = eigenvalues(&a).unwrap();
        assert!(poles.iter().all(|p| p.norm() > 1e-8 && p.norm() < 1e-4), "a spread cluster: {poles:?}");
        let zero = (1.0 / zc_g).sqrt();
        let g = zpk(&[c(zero, 0.0), c(-zero, 0.0)], &poles, -zc_g, TimeDomain::Continuous);
        assert!((g.gain_at(GainLock::Dc) - 1.0).abs() < 1e-9, "{}", g.gain_at(GainLock::Dc));
        // A single slow pole near the point is not an integrator, nor are three slow
        // poles spread wider than a computed triple root (a discrete pole at z = 0.9995,
        // s = −0.5 sampled at 1 ms, thrice).
        let slow = zpk(&[], &[c(-1e-5, 0.0)], 1.0, TimeDomain::Continuous);
        assert!((slow.gain_at(GainLock::Dc) - 1e5).abs() < 1e-6);
        let z = TimeDomain::Discrete { ts: 1e-3 };
        let g = zpk(&[], &[c(0.9995, 0.0); 3], 1.0, z);
        assert!((g.gain_at(GainLock::Dc) - 5e-4f64.powi(-3)).abs() <= 1e-9 * 5e-4f64.powi(-3));
        let wide = [c(2e-4, 0.0), c(-1e-4, 1.7e-4), c(-1e-4, -1.7e-4)];
        let g = zpk(&[], &wide, 1.0, TimeDomain::Continuous);
        let exact = 1.0 / wide.iter().fold(c(1.0, 0.0), |acc, p| acc * (c(0.0, 0.0) - p)).re;
        assert!((g.gain_at(GainLock::Dc) - exact).abs() <= 1e-9 * exact.abs());
    }
}
