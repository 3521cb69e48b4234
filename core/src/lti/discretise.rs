//! Continuous-to-discrete conversion: zero-order hold and the bilinear (Tustin) map.

use super::{StateSpace, TimeDomain, tf::check_sample_time};
use crate::error::{Error, Result};
use crate::linalg::convert::{from_nalgebra, to_dmatrix};
use crate::linalg::{Lu, block, ensure_finite, eye, sub, zeros};

/// How a continuous system is discretised by [`StateSpace::discretise`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DiscretisationMethod {
    /// Exact for inputs held constant over each sample: `A_d = e^{A·Ts}`,
    /// `B_d = ∫₀^Ts e^{Aτ}dτ·B`, `C`, `D` unchanged.
    ZeroOrderHold,
    /// The bilinear map `s = (2/Ts)(z − 1)/(z + 1)`.
    Tustin,
    /// The bilinear map `s = α(z − 1)/(z + 1)` with `α = ω/tan(ωTs/2)`, so that the
    /// discrete frequency response at `z = e^{jωTs}` equals the continuous one at `s = jω`
    /// for the prewarp frequency `ω` (rad/s, `0 < ω < π/Ts`).
    TustinPrewarp { frequency: f64 },
}

const FIELD: &str = "discretisation";

impl StateSpace {
    /// The discrete system with sample time `ts` obtained from this continuous one by
    /// `method`. Discretising a system that is already discrete is an error.
    pub fn discretise(&self, ts: f64, method: DiscretisationMethod) -> Result<StateSpace> {
        if let TimeDomain::Discrete { ts: current } = self.domain {
            return Err(Error::input(
                FIELD,
                format!("the system is already discrete (Ts = {current})"),
                "discretise the continuous system it came from, or give the system in s",
            ));
        }
        check_sample_time(ts)?;
        ensure_finite(&self.a, "system.A")?;
        ensure_finite(&self.b, "system.B")?;
        match method {
            DiscretisationMethod::ZeroOrderHold => self.zero_order_hold(ts),
            DiscretisationMethod::Tustin => self.bilinear(ts, 2.0 / ts),
            DiscretisationMethod::TustinPrewarp { frequency } => {
                if !(frequency.is_finite() && frequency > 0.0 && frequency * ts < std::f64::consts::PI) {
                    return Err(Error::input(
                        "prewarp frequency",
                        format!(
                            "{frequency} rad/s is not between 0 and the Nyquist frequency π/Ts = {} rad/s",
                            std::f64::consts::PI / ts
                        ),
                        "choose a positive prewarp frequency below π/Ts (usually the crossover or a notch frequency)",
                    ));
                }
                self.bilinear(ts, frequency / (frequency * ts / 2.0).tan())
            }
        }
    }

    /// `exp([A B; 0 0]·Ts) = [A_d B_d; 0 I]` (Van Loan), by nalgebra's scaling-and-squaring
    /// Padé matrix exponential.
    fn zero_order_hold(&self, ts: f64) -> Result<StateSpace> {
        let (n, m) = (self.order(), self.inputs());
        let domain = TimeDomain::Discrete { ts };
        if n == 0 {
            return Ok(StateSpace { domain, ..self.clone() });
        }
        let generator = faer::Scale(ts) * block(&[&[&self.a, &self.b], &[&zeros(m, n), &zeros(m, m)]]);
        let e = from_nalgebra(&to_dmatrix(&generator).exp());
        if !crate::linalg::is_finite(&e) {
            return Err(Error::input(
                FIELD,
                format!("e^(A·Ts) overflows at Ts = {ts}: the system grows too fast"),
                "use a smaller sample time, or stabilise the plant before discretising",
            ));
        }
        StateSpace::new(sub(&e, 0, 0, n, n), sub(&e, 0, n, n, m), self.c.clone(), self.d.clone(), domain)
    }

    /// The bilinear map `s = α(z − 1)/(z + 1)`. With `M = I − A/α`:
    /// `A_d = M⁻¹(I + A/α)`, `B_d = (2/α)M⁻¹B`, `C_d = CM⁻¹`, `D_d = D + CM⁻¹B/α`
    /// (for Tustin, `α = 2/Ts`: `B_d = Ts·M⁻¹B`, `D_d = D + (Ts/2)·CM⁻¹B`).
    fn bilinear(&self, ts: f64, alpha: f64) -> Result<StateSpace> {
        let n = self.order();
        let scaled_a = faer::Scale(1.0 / alpha) * &self.a;
        let lu = Lu::new(&(eye(n) - &scaled_a), "I - A/α").map_err(|_| {
            Error::input(
                FIELD,
                format!(
                    "A has an eigenvalue at s = {} (= 2/Ts for Tustin), where the bilinear map is singular",
                    crate::error::short(alpha)
                ),
                "change the sample time or the prewarp frequency slightly, or use the zero-order hold",
            )
        })?;
        let m_inv_b = lu.solve(&self.b);
        let c_m_inv = lu.solve_right(&self.c);
        let d = &self.d + faer::Scale(1.0 / alpha) * (&self.c * &m_inv_b);
        StateSpace::new(
            lu.solve(&(eye(n) + &scaled_a)),
            faer::Scale(2.0 / alpha) * &m_inv_b,
            c_m_inv,
            d,
            TimeDomain::Discrete { ts },
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::{c64, from_row_slice, max_abs};
    use crate::lti::TransferFunction;
    use crate::lti::test_support::{response, scalar};

    fn continuous(a: &[f64], b: &[f64], c: &[f64], d: f64, n: usize) -> StateSpace {
        StateSpace::new(
            from_row_slice(n, n, a),
            from_row_slice(n, 1, b),
            from_row_slice(1, n, c),
            scalar(d),
            TimeDomain::Continuous,
        )
        .unwrap()
    }

    #[test]
    fn zoh_first_order_lag() {
        // ẋ = −a x + a u: A_d = e^{−aT}, B_d = 1 − e^{−aT}.
        let (a, t) = (3.0, 0.2);
        let g = continuous(&[-a], &[a], &[1.0], 0.0, 1).discretise(t, DiscretisationMethod::ZeroOrderHold).unwrap();
        assert!((g.a[(0, 0)] - (-a * t).exp()).abs() < 1e-15);
        assert!((g.b[(0, 0)] - (1.0 - (-a * t).exp())).abs() < 1e-15);
        assert_eq!(g.domain, TimeDomain::Discrete { ts: t });
    }

    #[test]
    fn zoh_double_integrator_and_oscillator() {
        let t = 0.05;
        let g = continuous(&[0.0, 1.0, 0.0, 0.0], &[0.0, 1.0], &[1.0, 0.0], 0.0, 2)
            .discretise(t, DiscretisationMethod::ZeroOrderHold)
            .unwrap();
        assert!(max_abs(&(&g.a - from_row_slice(2, 2, &[1.0, t, 0.0, 1.0]))) < 1e-15);
        assert!(max_abs(&(&g.b - from_row_slice(2, 1, &[t * t / 2.0, t]))) < 1e-15);
        // ẋ = [0 w; −w 0]x + [0; 1]u: A_d is a rotation, B_d = [(1 − cos wT)/w; sin wT/w].
        let (w, t) = (40.0, 0.1);
        let g = continuous(&[0.0, w, -w, 0.0], &[0.0, 1.0], &[1.0, 0.0], 0.0, 2)
            .discretise(t, DiscretisationMethod::ZeroOrderHold)
            .unwrap();
        let (c, s) = ((w * t).cos(), (w * t).sin());
        assert!(max_abs(&(&g.a - from_row_slice(2, 2, &[c, s, -s, c]))) < 1e-13);
        assert!(max_abs(&(&g.b - from_row_slice(2, 1, &[(1.0 - c) / w, s / w]))) < 1e-14);
    }

    /// A zero-order hold is exact for steps: the discrete step response equals the
    /// continuous one, 1 − e^{−ζωt}(cos ω_d t + ζ/√(1−ζ²)·sin ω_d t), at the samples.
    #[test]
    fn zoh_step_response_is_step_invariant() {
        let (w, zeta, t) = (10.0f64, 0.3f64, 0.02);
        let gc = TransferFunction::parse(&format!("{}/(s^2 + {} s + {})", w * w, 2.0 * zeta * w, w * w), None).unwrap();
        let step = &gc
            .to_state_space()
            .unwrap()
            .discretise(t, DiscretisationMethod::ZeroOrderHold)
            .unwrap()
            .step(100)
            .unwrap()[0];
        let wd = w * (1.0 - zeta * zeta).sqrt();
        for k in 0..100 {
            let tk = k as f64 * t;
            let want =
                1.0 - (-zeta * w * tk).exp() * ((wd * tk).cos() + zeta / (1.0 - zeta * zeta).sqrt() * (wd * tk).sin());
            assert!((step.outputs[(k, 0)] - want).abs() < 1e-12, "k = {k}");
        }
    }

    #[test]
    fn tustin_first_order_matches_substitution() {
        // 1/(s + a) with s = (2/T)(z−1)/(z+1) is T(z + 1)/((2 + aT)z − (2 − aT)).
        let (a, t) = (5.0, 0.1);
        let g = continuous(&[-a], &[1.0], &[1.0], 0.0, 1).discretise(t, DiscretisationMethod::Tustin).unwrap();
        for z in [c64::new(0.3, 0.8), c64::new(-0.5, 0.1), c64::new(2.0, 0.0)] {
            let want = (z + 1.0) * t / (z * (2.0 + a * t) - (2.0 - a * t));
            assert!((response(&g, z)[(0, 0)] - want).norm() < 1e-14);
        }
    }

    /// docs/formulation.md: the chapter 8 plant is the Tustin discretisation of
    /// 101/(s(s² + 2s + 101)) at Ts = 0.001.
    #[test]
    fn tustin_of_chapter8_plant_matches_bilinear_substitution() {
        let t = 0.001;
        let gc = TransferFunction::parse("101/(s^3+2s^2+101s)", None).unwrap();
        let gd = gc.to_state_space().unwrap().discretise(t, DiscretisationMethod::Tustin).unwrap();
        for theta in [0.001, 0.01, 0.1, 1.0, 3.0] {
            let z = c64::from_polar(1.0, theta);
            let s = (z - 1.0) / (z + 1.0) * (2.0 / t);
            let (h, want) = (response(&gd, z)[(0, 0)], gc.evaluate(s));
            assert!((h - want).norm() < 1e-9 * want.norm(), "θ = {theta}: {h} vs {want}");
        }
        // The discrete poles are the bilinear images (1 + sT/2)/(1 − sT/2) of 0, −1 ± 10j.
        let poles = crate::linalg::eigenvalues(&gd.a).unwrap();
        for s in [c64::new(0.0, 0.0), c64::new(-1.0, 10.0), c64::new(-1.0, -10.0)] {
            let z = (s * (t / 2.0) + 1.0) / (-s * (t / 2.0) + 1.0);
            assert!(poles.iter().any(|p| (p - z).norm() < 1e-12), "pole {z} missing from {poles:?}");
        }
        // Thesis (8.1) prints the gain 1.26e-8 of 1.26e-8 (Z + 1)³/((Z − 1)(Z² − 1.998Z + 0.998)),
        // which is its direct feedthrough (equal degrees).
        assert!((gd.d[(0, 0)] - 1.26e-8).abs() < 0.005e-8, "D = {}", gd.d[(0, 0)]);
    }

    #[test]
    fn prewarp_matches_at_the_chosen_frequency() {
        let (t, w) = (0.1, 20.0);
        let gc = continuous(&[0.0, 1.0, -400.0, -4.0], &[0.0, 1.0], &[400.0, 0.0], 0.0, 2);
        let gd = gc.discretise(t, DiscretisationMethod::TustinPrewarp { frequency: w }).unwrap();
        let want = response(&gc, c64::new(0.0, w))[(0, 0)];
        assert!((response(&gd, c64::from_polar(1.0, w * t))[(0, 0)] - want).norm() < 1e-12 * want.norm());
        assert!(gc.discretise(t, DiscretisationMethod::TustinPrewarp { frequency: 40.0 }).is_err());
    }

    #[test]
    fn static_gains_stay_gains() {
        let g = StateSpace::gain(from_row_slice(1, 2, &[2.0, -1.0]), TimeDomain::Continuous);
        for method in [DiscretisationMethod::ZeroOrderHold, DiscretisationMethod::Tustin] {
            let d = g.discretise(0.5, method).unwrap();
            assert_eq!(d, StateSpace { domain: TimeDomain::Discrete { ts: 0.5 }, ..g.clone() });
        }
    }

    #[test]
    fn errors_are_explained() {
        let g = continuous(&[20.0], &[1.0], &[1.0], 0.0, 1);
        let e = g.discretise(0.1, DiscretisationMethod::Tustin).unwrap_err().to_string();
        assert!(e.contains("eigenvalue at s = 20"), "{e}");
        let d = g.discretise(0.1, DiscretisationMethod::ZeroOrderHold).unwrap();
        assert!(
            d.discretise(0.1, DiscretisationMethod::ZeroOrderHold)
                .unwrap_err()
                .to_string()
                .contains("already discrete")
        );
        assert!(g.discretise(-1.0, DiscretisationMethod::ZeroOrderHold).is_err());
        let fast = continuous(&[1e4], &[1.0], &[1.0], 0.0, 1);
        assert!(
            fast.discretise(1.0, DiscretisationMethod::ZeroOrderHold).unwrap_err().to_string().contains("overflows")
        );
        let huge = continuous(&[1e300], &[1e300], &[1.0], 0.0, 1);
        assert!(huge.discretise(1.0, DiscretisationMethod::ZeroOrderHold).is_err());
    }
}
