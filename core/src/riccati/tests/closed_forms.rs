//! DAREs whose stabilising solution is known in closed form.

use super::{Data, relative_error};
use crate::linalg::{Matrix, eye, from_row_slice, max_abs, zeros};

fn scalar(v: f64) -> Matrix {
    from_row_slice(1, 1, &[v])
}

/// The roots of αx² + βx + γ = 0 (real by construction of the cases).
fn quadratic_roots(alpha: f64, beta: f64, gamma: f64) -> [f64; 2] {
    let disc = (beta * beta - 4.0 * alpha * gamma).sqrt();
    // The numerically stable pair of formulas.
    let t = -0.5 * (beta + beta.signum() * disc);
    [t / alpha, gamma / t]
}

/// Scalar H2 form, x = a²x + q − (l + abx)²/(r + b²x). Clearing the denominator:
/// b²x² + ((1 − a²)r − qb² + 2abl)x + (l² − qr) = 0; the stabilising root is the one with
/// |a − b(l + abx)/(r + b²x)| < 1.
#[test]
fn scalar_h2_matches_quadratic_formula() {
    let cases = [
        (2.0, 1.0, 1.0, 1.0, 0.0),
        (0.5, 1.0, 1.0, 1.0, 0.0),
        (1.0, 1.0, 1.0, 1.0, 0.0),
        (-3.0, 0.5, 2.0, 0.1, 0.3),
        (1.5, 2.0, 0.0, 1.0, 0.0),
        (0.999, 1e-4, 1e-8, 1.0, 0.0),
        (1.2, 3.0, 1e6, 1e-6, -1.0),
    ];
    for (a, b, q, r, l) in cases {
        let closed_loop = |x: f64| a - b * (l + a * b * x) / (r + b * b * x);
        let roots = quadratic_roots(b * b, (1.0 - a * a) * r - q * b * b + 2.0 * a * b * l, l * l - q * r);
        let exact = roots.into_iter().find(|&x| closed_loop(x).abs() < 1.0).expect("a stabilising root");
        let data = Data { a: scalar(a), b: scalar(b), q: scalar(q), r: scalar(r), l: scalar(l) };
        let sol = data.solve();
        let x = sol.x[(0, 0)];
        assert!((x - exact).abs() <= 1e-12 * exact.abs().max(1e-300), "case {:?}: {x} vs {exact}", (a, b, q, r, l));
        assert!((sol.diagnostics.spectral_radius - closed_loop(exact).abs()).abs() < 1e-10);
        assert!(sol.diagnostics.relative_residual < 1e-14, "{:?}", sol.diagnostics);
    }
}

/// Scalar state, two inputs, R = diag(−γ², r₂) indefinite, L = 0 (an H∞ FI problem with
/// one disturbance and one control). With s = BR⁻¹B' = b₂²/r₂ − b₁²/γ², the push-through
/// identity gives L̄'R̄⁻¹L̄ = a²x²s/(1 + xs), so x = a²x/(1 + xs) + q, i.e.
/// sx² + (1 − a² − qs)x − q = 0, stabilising root |a/(1 + xs)| < 1. Then
/// ∇ = R̄₁ − R̄₂'R̄₃⁻¹R̄₂ = −γ² + b₁²x − (b₁b₂x)²/(r₂ + b₂²x).
#[test]
fn scalar_indefinite_matches_quadratic_formula_and_nabla() {
    // (a, q, b1, b2, r2, γ): s > 0 (γ large), s < 0 (γ small), and an unstable a.
    let cases = [(0.5, 1.0, 1.0, 1.0, 1.0, 5.0), (0.5, 1.0, 1.0, 1.0, 1.0, 0.9), (1.1, 2.0, 0.5, 1.0, 0.5, 3.0)];
    for (a, q, b1, b2, r2, gamma) in cases {
        let s = b2 * b2 / r2 - b1 * b1 / (gamma * gamma);
        let roots = quadratic_roots(s, 1.0 - a * a - q * s, -q);
        let exact = roots.into_iter().find(|&x| (a / (1.0 + x * s)).abs() < 1.0).expect("a stabilising root");
        let data = Data {
            a: scalar(a),
            b: from_row_slice(1, 2, &[b1, b2]),
            q: scalar(q),
            r: from_row_slice(2, 2, &[-gamma * gamma, 0.0, 0.0, r2]),
            l: zeros(2, 1),
        };
        let sol = data.solve();
        let x = sol.x[(0, 0)];
        assert!((x - exact).abs() <= 1e-12 * exact.abs(), "case {:?}: {x} vs {exact}", (a, q, b1, b2, r2, gamma));
        let nabla = -gamma * gamma + b1 * b1 * x - (b1 * b2 * x).powi(2) / (r2 + b2 * b2 * x);
        let computed = sol.nabla(1).unwrap()[(0, 0)];
        assert!((computed - nabla).abs() <= 1e-12 * nabla.abs(), "∇ {computed} vs {nabla}");
        assert_eq!(sol.ensure_feasible(1, "test").is_ok(), nabla < 0.0);
    }
}

/// The upper shift A (ones on the super-diagonal: x_i(k+1) = x_{i+1}(k), the delay line Φ
/// of docs/formulation.md), B = e_n, R = r — the shift-register family of DAREX (Benner, Laub and
/// Mehrmann 1995). From time 0 the states leave through x₁ one per step whatever u
/// does, and u(k) enters x_n, so u only adds cost and u = 0 is optimal:
/// - Q = e₁e₁' (C = e₁'): the cost is Σᵢ xᵢ(0)² + Σ_k (1 + r)u(k)², so X = I;
/// - Q = I: xᵢ(0) is counted i times (at positions i, i−1, …, 1), so X = diag(1, …, n).
///
/// Either way L̄ = B'XA = (row n of XA) = 0, R̄ = r + X_nn and Ac = A is nilpotent. This
/// holds for r < 0 too (R indefinite) as long as R̄ ≠ 0.
#[test]
fn shift_register_family() {
    // n = 300 (a long delay line) for three of the eight combinations, to keep the test short.
    for n in [1, 2, 7, 40, 300] {
        let a = Matrix::from_fn(n, n, |i, j| if j == i + 1 { 1.0 } else { 0.0 });
        let b = Matrix::from_fn(n, 1, |i, _| if i + 1 == n { 1.0 } else { 0.0 });
        let e1 = Matrix::from_fn(n, n, |i, j| if i == 0 && j == 0 { 1.0 } else { 0.0 });
        let ramp = Matrix::from_fn(n, n, |i, j| if i == j { (i + 1) as f64 } else { 0.0 });
        for (k, r) in [1.0, -0.5, 1e-6, 1e6].into_iter().enumerate() {
            for (q, exact) in [(&e1, eye(n)), (&eye(n), ramp.clone())] {
                if n == 300 && k > 0 && (k > 1 || exact == ramp) {
                    continue;
                }
                let data = Data { a: a.clone(), b: b.clone(), q: q.clone(), r: scalar(r), l: zeros(1, n) };
                let sol = data.solve();
                assert!(relative_error(&sol.x, &exact) < 1e-14, "n {n} r {r}: {:e}", relative_error(&sol.x, &exact));
                assert!(max_abs(&sol.gain) < 1e-14 && sol.diagnostics.spectral_radius < 1e-6, "{:?}", sol.diagnostics);
                assert!(sol.diagnostics.iterations <= 10, "n {n}: {} doubling steps", sol.diagnostics.iterations);
            }
        }
    }
}

/// A = [4 3; −9/2 −7/2], B = [1; −1], Q = cc' with c' = [3 2], R = 1 (DAREX example 1).
/// c'A = c' (A has the eigenvalue 1) and c'B = 1, so X = p·cc' gives A'XA = X,
/// B'XB = p, L̄ = pc', and the DARE reduces to 1 = p²/(1 + p): p = (1 + √5)/2. The closed
/// loop has eigenvalues 1/(1 + p) and −1/2.
#[test]
fn darex_example_with_unit_eigenvalue() {
    let a = from_row_slice(2, 2, &[4.0, 3.0, -4.5, -3.5]);
    let b = from_row_slice(2, 1, &[1.0, -1.0]);
    let c = from_row_slice(2, 1, &[3.0, 2.0]);
    let q = &c * c.transpose();
    let data = Data { a, b, q: q.clone(), r: scalar(1.0), l: zeros(1, 2) };
    let sol = data.solve();
    let p = 0.5 * (1.0 + 5f64.sqrt());
    assert!(relative_error(&sol.x, &(faer::Scale(p) * &q)) < 1e-13, "{:?}", sol.x);
    assert!((sol.diagnostics.spectral_radius - 0.5).abs() < 1e-12);
}

/// Close to the unit circle: a = 1, b = 1, r = 1, q = ε. The quadratic gives
/// x = (ε + √(ε² + 4ε))/2 ≈ √ε and the closed-loop pole 1/(1 + x) ≈ 1 − √ε, so doubling
/// needs ~log₂(1/√ε) steps. The answer is accurate to what the conditioning allows: the
/// residual q − x²/(1 + x) is evaluated as the difference of terms of size x, so x is
/// determined only to ε_mach·x/(2x) absolute, i.e. ~ε_mach/(2√ε) relative.
#[test]
fn integrator_with_tiny_weight_near_the_unit_circle() {
    for eps in [1e-6, 1e-12, 1e-18] {
        let data = Data { a: scalar(1.0), b: scalar(1.0), q: scalar(eps), r: scalar(1.0), l: zeros(1, 1) };
        let sol = data.solve();
        let exact = 0.5 * (eps + (eps * eps + 4.0 * eps).sqrt());
        let x = sol.x[(0, 0)];
        let bound = 1e-15 / eps.sqrt();
        assert!((x - exact).abs() < bound * exact, "ε {eps:e}: {x} vs {exact}");
        assert!((sol.diagnostics.spectral_radius - 1.0 / (1.0 + exact)).abs() < 1e-15);
        assert!(sol.diagnostics.iterations as f64 >= 0.5 * (1.0 / eps).log2() - 2.0, "{:?}", sol.diagnostics);
    }
}

/// R = 0 (singular, no doubling possible): a = 2, b = q = 1 gives
/// R̄ = x, L̄ = 2x and x = 4x + 1 − (2x)²/x = 1, with the dead-beat gain 2 (closed loop 0),
/// found through the stable deflating subspace of (6.6).
#[test]
fn singular_r_uses_the_pencil() {
    let data = Data { a: scalar(2.0), b: scalar(1.0), q: scalar(1.0), r: scalar(0.0), l: zeros(1, 1) };
    let sol = data.solve();
    assert_eq!(sol.diagnostics.method, super::super::DareMethod::Schur);
    assert!((sol.x[(0, 0)] - 1.0).abs() < 1e-12 && (sol.gain[(0, 0)] - 2.0).abs() < 1e-12, "{:?}", sol.x);
    assert!(sol.diagnostics.spectral_radius < 1e-12);
}

/// No state weight on a mixed plant: A = diag(2, 0.5, 3), B = I, Q = 0, R = I, L = 0.
/// The modes decouple into scalar DAREs x = a²x − a²x²/(1 + x), i.e. x² + (1 − a²)x = 0,
/// whose stabilising root is x = a² − 1 for |a| > 1 (closed loop 1/a) and x = 0 for
/// |a| < 1. With H = Q − L'R⁻¹L = 0, plain doubling stays at the non-stabilising X = 0;
/// the regularised start must recover X = diag(3, 0, 8). (This is the estimation DARE of
/// every preview problem with a square, invertible D21 and an unstable plant.)
#[test]
fn undetectable_zero_weight_recovers_the_stabilising_solution() {
    let a = from_row_slice(3, 3, &[2.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 3.0]);
    let data = Data { a, b: eye(3), q: zeros(3, 3), r: eye(3), l: zeros(3, 3) };
    let sol = data.solve();
    let exact = from_row_slice(3, 3, &[3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 8.0]);
    assert!(max_abs(&(&sol.x - &exact)) < 1e-10, "{:?}", sol.x);
    assert!(sol.diagnostics.spectral_radius < 1.0);
}
