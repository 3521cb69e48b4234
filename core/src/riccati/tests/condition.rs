//! The condition estimate against sensitivities measured by perturbing the data.

use super::Data;
use crate::linalg::{Matrix, from_row_slice, singular_values};
use crate::random::SplitMix64;

fn scalar(v: f64) -> Matrix {
    from_row_slice(1, 1, &[v])
}

fn norm_2(m: &Matrix) -> f64 {
    singular_values(m).unwrap()[0]
}

/// For a scalar equation the estimate is the exact relative condition number
/// Σₚ |∂x/∂p|·|p| / x over p = a, b, q, r, l, here from central differences of the
/// solver's x (relative step 1e-6: truncation error ~1e-12, rounding ~1e-10).
#[test]
fn scalar_estimate_is_the_condition_number() {
    let cases = [
        (2.0, 1.0, 1.0, 1.0, 0.0),
        (0.5, 1.0, 1.0, 1.0, 0.3),
        (-3.0, 0.5, 2.0, 0.1, 0.3),
        (0.999, 1e-2, 1e-4, 1.0, 0.0),
        (1.2, 3.0, 5.0, -0.5, -1.0),
    ];
    for (a, b, q, r, l) in cases {
        let p = [a, b, q, r, l];
        let x_at = |p: [f64; 5]| {
            let data = Data { a: scalar(p[0]), b: scalar(p[1]), q: scalar(p[2]), r: scalar(p[3]), l: scalar(p[4]) };
            data.solve().x[(0, 0)]
        };
        let x = x_at(p);
        let measured: f64 = (0..5)
            .filter(|&i| p[i] != 0.0)
            .map(|i| {
                let h = 1e-6 * p[i].abs();
                let (mut up, mut down) = (p, p);
                up[i] += h;
                down[i] -= h;
                ((x_at(up) - x_at(down)) / (2.0 * h)).abs() * p[i].abs()
            })
            .sum::<f64>()
            / x.abs();
        let data = Data { a: scalar(a), b: scalar(b), q: scalar(q), r: scalar(r), l: scalar(l) };
        let kappa = data.dare().condition_estimate(&data.solve()).unwrap();
        assert!((kappa - measured).abs() < 1e-4 * measured, "case {p:?}: estimate {kappa} vs measured {measured}");
    }
}

/// A closed-loop pole near the unit circle makes the solution sensitive: x = a²x + q −
/// (abx)²/(1 + b²x) with a = 1 and q → 0 has x ≈ √q/b and a closed-loop pole 1 − b√q.
#[test]
fn estimate_grows_as_the_closed_loop_nears_the_unit_circle() {
    let kappa = |q: f64| {
        let data = Data { a: scalar(1.0), b: scalar(1.0), q: scalar(q), r: scalar(1.0), l: scalar(0.0) };
        data.dare().condition_estimate(&data.solve()).unwrap()
    };
    let (loose, tight) = (kappa(1e-2), kappa(1e-6));
    assert!(tight > 50.0 * loose, "κ(q = 1e-6) = {tight} vs κ(q = 1e-2) = {loose}");
}

/// Matrix equations: along random perturbation directions of relative size ε in every
/// datum, the measured ‖δX‖/‖X‖ stays below κ·ε (to second order in ε).
#[test]
fn estimate_bounds_the_measured_sensitivity() {
    let mut rng = SplitMix64::new(41);
    let eps = 1e-7;
    for case in 0..20 {
        let (n, m) = (rng.int(1, 4), rng.int(1, 3));
        let b = rng.matrix(n, m);
        let c = rng.matrix(n, n);
        let data = Data {
            a: rng.matrix(n, n) * 1.2,
            q: c.transpose() * &c,
            r: Matrix::identity(m, m) + b.transpose() * &b,
            l: rng.matrix(m, n) * 0.1,
            b,
        };
        let sol = data.solve();
        let kappa = data.dare().condition_estimate(&sol).unwrap();
        let x_norm = norm_2(&sol.x);
        let mut step = |m: &Matrix| {
            let d = Matrix::from_fn(m.nrows(), m.ncols(), |_, _| rng.uniform(-1.0, 1.0));
            let size = eps * norm_2(m) / norm_2(&d);
            m + d * size
        };
        for _ in 0..5 {
            let perturbed = Data {
                a: step(&data.a),
                b: step(&data.b),
                q: {
                    let q = step(&data.q);
                    (&q + q.transpose()) * 0.5
                },
                r: {
                    let r = step(&data.r);
                    (&r + r.transpose()) * 0.5
                },
                l: step(&data.l),
            };
            let change = norm_2(&(&perturbed.solve().x - &sol.x)) / x_norm / eps;
            assert!(change <= kappa * (1.0 + 1e-3), "case {case}: ‖δX‖/‖X‖/ε = {change} above κ = {kappa}");
        }
    }
}
