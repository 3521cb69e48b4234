//! Robust preview tracking (thesis §1.4.3, Fig. 1.9).
//!
//! The nominal plant G = M⁻¹N is given by its normalised left coprime factors
//! (M M~ + N N~ = I, computed here, not typed) and the true plant is
//! `Gp = (M + ΔM)⁻¹(N + ΔN)`. Then `M y = N u + w` with `w = [ΔM ΔN]·[−y; u]`, so
//!
//! ```text
//! y = G u + M⁻¹ w           (one realisation of order ng: M⁻¹ = (A, K·L, C, L))
//! e = Φr − y,   z = [ρ·e; y; u]
//! ```
//!
//! and the controller measures y (and previews r). An H∞ design with
//! `‖T[η_r; w]→z‖∞ < γ` also gives `‖T w→[y; u]‖∞ < γ`, so by the small-gain theorem the
//! loop stays stable for every stable perturbation with `‖[ΔM ΔN]‖∞ < γ⁻¹`: γ⁻¹ is the
//! robustness margin (the normalised coprime-factor stability margin of McFarlane and
//! Glover when ρ = 0 and there is no preview), and ρ trades it against tracking.
//!
//! The factors come from the innovations form of `y = G ν + v` with unit white ν and v:
//! the filtering DARE `Y = AYA' + BB' − M̄S̄⁻¹M̄'`, `M̄ = BD' + AYC'`,
//! `S̄ = I + DD' + CYC'`, its gain K = M̄S̄⁻¹ and `S̄ = L L'` give
//! `M⁻¹ = (A, K L, C, L)`, `M = (A − KC, K, −L⁻¹C, L⁻¹)`, `N = (A − KC, B − KD, L⁻¹C, L⁻¹D)`
//! (the discrete-time normalised coprime factorisation, e.g. Green and Limebeer 1995 §4 and
//! Walker 1990): `M⁻¹M⁻~ = G G~ + I`.

use super::wiring::rows;
use super::{GeneralisedSetup, ensure_discrete, ensure_square, scalar_gain};
use crate::error::{Error, Result};
use crate::linalg::{Matrix, eye, inverse, transpose, zeros};
use crate::lti::{StateSpace, append};
use crate::preview::{Channels, Weights};
use crate::riccati::FilteringDare;

/// The robust preview tracking problem (module documentation).
#[derive(Debug, Clone)]
pub struct RobustTracking {
    /// The discrete nominal plant, u → y.
    pub g: StateSpace,
    /// ρ ≥ 0, the weight of the tracking error against the robustness channels.
    pub rho: f64,
    /// Wr, shaping the reference (p × p).
    pub wr: StateSpace,
}

/// The normalised left coprime factors of G (module documentation).
#[derive(Debug, Clone)]
pub struct CoprimeFactors {
    pub m: StateSpace,
    pub n: StateSpace,
    /// M⁻¹ on the states of G: `(A, K L, C, L)`.
    pub m_inverse: StateSpace,
}

/// The normalised left coprime factorisation G = M⁻¹N (module documentation).
pub fn normalised_left_coprime(g: &StateSpace) -> Result<CoprimeFactors> {
    ensure_discrete(g, "robust-tracking G")?;
    let p = g.outputs();
    let q = &g.b * transpose(&g.b);
    let s = eye(p) + &g.d * transpose(&g.d);
    let cross = &g.b * transpose(&g.d);
    let dare = FilteringDare { a: &g.a, c: &g.c, q: &q, s: &s, m: &cross }.solve("coprime-factor filtering DARE")?;
    let l = lower_cholesky(&dare.s_bar)?;
    let l_inv = inverse(&l, "L (S̄ = LL')")?;
    let k = &dare.gain;
    let ak = &g.a - k * &g.c;
    let domain = g.domain;
    let m = StateSpace::named("M", ak.clone(), k.clone(), -(&l_inv * &g.c), l_inv.clone(), domain)?;
    let big_n = StateSpace::named("N", ak, &g.b - k * &g.d, &l_inv * &g.c, &l_inv * &g.d, domain)?;
    let m_inverse = StateSpace::named("M⁻¹", g.a.clone(), k * &l, g.c.clone(), l.clone(), domain)?;
    Ok(CoprimeFactors { m, n: big_n, m_inverse })
}

/// L with L L' = `s` (symmetric positive definite).
fn lower_cholesky(s: &Matrix) -> Result<Matrix> {
    let llt = s
        .llt(faer::Side::Lower)
        .map_err(|_| Error::numerical("coprime factorisation", "S̄ = I + DD' + CYC' is not positive definite"))?;
    Ok(llt.L().to_owned())
}

impl RobustTracking {
    /// The generalised plant of Fig. 1.9: inputs `[r, w, u]`, outputs `[e; y; u; y]`
    /// (the last block measured), before the weight `Wz = diag(ρ, I, I)`.
    pub fn generalised(&self, field: &str) -> Result<GeneralisedSetup> {
        let g = &self.g;
        ensure_discrete(g, &format!("{field}.G"))?;
        let (n, p, m) = (g.order(), g.outputs(), g.inputs());
        if !(self.rho.is_finite() && self.rho >= 0.0) {
            return Err(Error::input(
                format!("{field}.rho"),
                format!("{} is not a non-negative number", crate::error::short(self.rho)),
                "give the tracking weight ρ ≥ 0, e.g. 1",
            ));
        }
        ensure_square(&self.wr, &format!("{field}.Wr"), p, "one channel per output of G")?;
        let f = normalised_left_coprime(g)?;
        let (kl, l) = (&f.m_inverse.b, &f.m_inverse.d);
        let (i, o) = (eye(p), zeros(p, p));
        let b = rows(&[&[&zeros(n, p), kl, &g.b]]);
        let c = rows(&[&[&-&g.c], &[&g.c], &[&zeros(m, n)], &[&g.c]]);
        let d = rows(&[&[&i, &-l, &-&g.d], &[&o, l, &g.d], &[&zeros(m, 2 * p), &eye(m)], &[&o, l, &g.d]]);
        let plant = StateSpace::named("robust tracking plant", g.a.clone(), b, c, d, g.domain)?;
        let channels = Channels { r: p, w: p, u: m, z: 2 * p + m, y: p };
        let domain = g.domain;
        let wz = append(&[&scalar_gain(self.rho, p, domain), &scalar_gain(1.0, p + m, domain)])?;
        Ok(GeneralisedSetup { plant, channels, weights: Weights { wz: Some(wz), wr: Some(self.wr.clone()), ww: None } })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::{c64, from_row_slice};
    use crate::lti::TimeDomain;

    /// M M~ + N N~ = I and M⁻¹N = G on the unit circle, for a plant with feedthrough.
    #[test]
    fn factors_are_normalised_and_recover_g() {
        let g = StateSpace::new(
            from_row_slice(2, 2, &[1.1, 0.2, -0.3, 0.7]),
            from_row_slice(2, 1, &[1.0, 0.5]),
            from_row_slice(1, 2, &[1.0, -2.0]),
            from_row_slice(1, 1, &[0.3]),
            TimeDomain::Discrete { ts: 0.1 },
        )
        .unwrap();
        let f = normalised_left_coprime(&g).unwrap();
        assert!(f.m.is_stable().unwrap() && f.n.is_stable().unwrap());
        for k in 0..50 {
            let z = c64::from_polar(1.0, 0.063 * k as f64);
            let (m, n, gz) =
                (f.m.evaluate(z).unwrap()[(0, 0)], f.n.evaluate(z).unwrap()[(0, 0)], g.evaluate(z).unwrap()[(0, 0)]);
            assert!((m.norm_sqr() + n.norm_sqr() - 1.0).abs() < 1e-12, "|M|² + |N|² at {z}");
            assert!((n / m - gz).norm() < 1e-10 * gz.norm().max(1.0), "M⁻¹N ≠ G at {z}");
            let m_inv = f.m_inverse.evaluate(z).unwrap()[(0, 0)];
            assert!((m_inv * m - 1.0).norm() < 1e-10, "M⁻¹·M ≠ 1 at {z}");
        }
    }
}
