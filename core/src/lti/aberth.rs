//! The roots of a complex polynomial by the Aberth–Ehrlich iteration (Aberth 1973;
//! Bini 1996): all d roots improved together, each by its Newton step corrected for the
//! others, z_i ← z_i − N_i / (1 − N_i Σ_{j≠i} 1/(z_i − z_j)) with N_i = p(z_i)/p'(z_i).
//! A sweep costs O(d²) and convergence is cubic for simple roots, so a degree-d
//! polynomial costs O(d²), where the eigenvalues of its companion matrix cost O(d³).

use crate::linalg::c64;

/// Sweeps before the iteration gives up.
const MAX_SWEEPS: usize = 200;

/// The roots of p(z) = Σ_j c_j z^j (ascending coefficients, c_d ≠ 0, d ≥ 1), or `None`
/// when the iteration has not converged in [`MAX_SWEEPS`] sweeps. A root has converged
/// when its last correction is below 4ε of its modulus, or when p there is at the
/// level of rounding, |p(z)| ≤ 4dε·Σ_j |c_j||z|^j (it is the exact root of a polynomial
/// within that relative distance of p; multiple roots end this way).
pub(crate) fn roots(c: &[c64]) -> Option<Vec<c64>> {
    let d = c.len().checked_sub(1).filter(|&d| d > 0)?;
    if c[d] == c64::new(0.0, 0.0) || c.iter().any(|x| !(x.re.is_finite() && x.im.is_finite())) {
        return None;
    }
    let scale = (c[0].norm() / c[d].norm()).powf(1.0 / d as f64);
    let scale = if scale.is_finite() && scale > 0.0 { scale } else { 1.0 };
    // Starting points on the circle of the roots' geometric mean modulus, turned off
    // the real axis so that a real polynomial's conjugate pairs can separate.
    let mut z: Vec<c64> = (0..d).map(|k| c64::cis(std::f64::consts::TAU * k as f64 / d as f64 + 0.4) * scale).collect();
    let mut done = vec![false; d];
    let floor = 4.0 * f64::EPSILON;
    for _ in 0..MAX_SWEEPS {
        for i in 0..d {
            if done[i] {
                continue;
            }
            let (newton, backward) = newton_step(c, z[i]);
            if backward <= floor * d as f64 {
                done[i] = true;
                continue;
            }
            let others: c64 = (0..d).filter(|&j| j != i).map(|j| (z[i] - z[j]).inv()).sum();
            let step = newton / (c64::new(1.0, 0.0) - newton * others);
            if !(step.re.is_finite() && step.im.is_finite()) {
                return None;
            }
            z[i] -= step;
            done[i] = step.norm() <= floor * z[i].norm();
        }
        if done.iter().all(|&x| x) {
            return Some(z);
        }
    }
    None
}

/// p(z)/p'(z) and |p(z)| / Σ_j |c_j||z|^j, by Horner's rule on p for |z| ≤ 1 and on
/// its reversal for |z| > 1 (so that z^d never overflows): p(z) = z^d r(1/z) gives
/// p/p' = z / (d − w r'(w)/r(w)), w = 1/z, and the same ratio of sizes.
fn newton_step(c: &[c64], z: c64) -> (c64, f64) {
    let d = c.len() - 1;
    if z.norm() <= 1.0 {
        let (p, dp, size) = horner(c.iter().rev(), z);
        (p / dp, p.norm() / size)
    } else {
        let w = z.inv();
        let (r, dr, size) = horner(c.iter(), w);
        (z / (c64::new(d as f64, 0.0) - w * dr / r), r.norm() / size)
    }
}

/// The value and derivative at `x` of the polynomial whose coefficients `highest_first`
/// gives from the highest power down, and the value at |x| of the polynomial of the
/// coefficients' moduli.
fn horner<'a>(highest_first: impl Iterator<Item = &'a c64>, x: c64) -> (c64, c64, f64) {
    let zero = c64::new(0.0, 0.0);
    let modulus = x.norm();
    highest_first.fold((zero, zero, 0.0), |(p, dp, size), &a| (p * x + a, dp * x + p, size * modulus + a.norm()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lti::test_support::assert_same_roots;

    /// Σ_j c_j z^j of the monic polynomial with roots `r`.
    fn from_roots(r: &[c64]) -> Vec<c64> {
        let mut c = vec![c64::new(1.0, 0.0)];
        for &root in r {
            let mut next = vec![c64::new(0.0, 0.0); c.len() + 1];
            for (j, &a) in c.iter().enumerate() {
                next[j + 1] += a;
                next[j] -= a * root;
            }
            c = next;
        }
        c
    }

    #[test]
    fn finds_known_roots_of_every_size() {
        // z^d − a^d: d roots evenly spaced on the circle of radius a.
        for (d, a) in [(1, 2.0), (7, 0.5), (64, 1.0), (400, 0.97), (300, 1.3)] {
            let mut c = vec![c64::new(0.0, 0.0); d + 1];
            c[0] = c64::new(-f64::powi(a, d as i32), 0.0);
            c[d] = c64::new(1.0, 0.0);
            let want: Vec<c64> = (0..d).map(|k| c64::cis(std::f64::consts::TAU * k as f64 / d as f64) * a).collect();
            assert_same_roots(&roots(&c).expect("converged"), &want, 1e-10, "roots");
        }
        // Real, complex and widely spread roots.
        let want = [
            c64::new(0.5, 0.0),
            c64::new(-0.25, 0.75),
            c64::new(-0.25, -0.75),
            c64::new(3.0, 0.0),
            c64::new(1e-3, 0.0),
            c64::new(0.0, 20.0),
        ];
        assert_same_roots(&roots(&from_roots(&want)).expect("converged"), &want, 1e-10, "roots");
    }

    /// Random real polynomials of degree 1 to 150 (committed seed): the roots are the
    /// eigenvalues of the companion matrix (`poly::roots`, faer's eigensolver).
    #[test]
    fn random_polynomials_have_the_companion_matrixs_roots() {
        let mut rng = crate::random::SplitMix64::new(0xAB_E27);
        for _ in 0..40 {
            let d = rng.int(1, 150);
            let c: Vec<f64> = (0..=d).map(|_| rng.uniform(-1.0, 1.0)).collect();
            let highest_first: Vec<f64> = c.iter().rev().copied().collect();
            let want = super::super::poly::roots(&highest_first).unwrap();
            let got = roots(&c.iter().map(|&x| c64::new(x, 0.0)).collect::<Vec<_>>()).expect("converged");
            assert_same_roots(&got, &want, 1e-7, &format!("degree {d}"));
        }
    }

    /// Roots outside the unit circle, where the Newton step runs on the reversed
    /// polynomial, to full accuracy.
    #[test]
    fn finds_roots_outside_the_unit_circle_to_full_accuracy() {
        let want =
            [c64::new(2.0, 0.0), c64::new(-3.0, 0.0), c64::new(0.0, 1.5), c64::new(0.0, -1.5), c64::new(4.0, 0.0)];
        assert_same_roots(&roots(&from_roots(&want)).expect("converged"), &want, 1e-13, "outside");
    }

    /// p/p' of z − 3 is z − 3 on both sides of the unit circle (Horner inside, the
    /// reversed polynomial outside); the iteration converges even with a wrong step
    /// outside, so the step is checked on its own.
    #[test]
    fn the_newton_step_is_p_over_p_prime_inside_and_outside() {
        let c = [c64::new(-3.0, 0.0), c64::new(1.0, 0.0)];
        for z in [c64::new(0.5, 0.25), c64::new(2.0, 0.0), c64::new(-4.0, 1.0)] {
            let (step, _) = newton_step(&c, z);
            assert!((step - (z - 3.0)).norm() < 1e-14, "at {z}: {step}");
        }
    }

    /// A root at the origin (c₀ = 0) makes the starting circle's radius 0, where every
    /// start would coincide: the unit circle is used instead.
    #[test]
    fn finds_roots_at_the_origin() {
        let c = [0.0, -0.5, 1.0].map(|x| c64::new(x, 0.0));
        let want = [c64::new(0.0, 0.0), c64::new(0.5, 0.0)];
        assert_same_roots(&roots(&c).expect("converged"), &want, 1e-14, "z(z − 0.5)");
    }

    #[test]
    fn refuses_what_is_not_a_polynomial_of_degree_one_or_more() {
        let one = c64::new(1.0, 0.0);
        assert!(roots(&[one]).is_none());
        assert!(roots(&[one, c64::new(0.0, 0.0)]).is_none());
        assert!(roots(&[c64::new(f64::NAN, 0.0), one]).is_none());
        let linear = roots(&[c64::new(-3.0, 0.0), c64::new(2.0, 0.0)]).unwrap();
        assert!((linear[0] - c64::new(1.5, 0.0)).norm() < 1e-15);
    }
}
