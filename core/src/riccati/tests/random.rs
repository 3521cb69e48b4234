//! Hundreds of seeded random problems: constructed ones with a known stabilising
//! solution (R > 0 and R indefinite, stable and unstable A), and H2 problems checked
//! against the Schur method on the deflated pencil (6.6), an independent algorithm.

use super::{Data, relative_error, residual_floor};
use crate::linalg::{Matrix, eye, spectral_radius, symmetrize};
use crate::random::SplitMix64;
use crate::riccati::DareMethod;
use crate::riccati::pencil::schur_solution;

/// `m` scaled to spectral radius `rho`.
fn with_spectral_radius(m: Matrix, rho: f64) -> Matrix {
    let current = spectral_radius(&m).unwrap();
    faer::Scale(rho / current) * m
}

fn symmetric(rng: &mut SplitMix64, n: usize) -> Matrix {
    let mut s = rng.matrix(n, n);
    symmetrize(&mut s);
    s
}

/// A DARE built backwards from its answer. Pick X symmetric, B, R, a gain K and a stable
/// closed loop Ac; set A = Ac + BK, R̄ = R + B'XB, L = R̄K − B'XA (so L̄ = R̄K and the
/// gain R̄⁻¹L̄ is K) and Q = X − A'XA + K'R̄K (so the DARE holds). X is then a solution
/// whose closed loop A − BK = Ac is stable, i.e. the unique stabilising solution.
/// `indefinite` picks R with eigenvalues of both signs, else R > 0 and X ≥ 0.
fn constructed(rng: &mut SplitMix64, n: usize, m: usize, indefinite: bool) -> Option<(Data, Matrix)> {
    let b = rng.matrix(n, m);
    let (x, r) = if indefinite {
        let signs = Matrix::from_fn(m, m, |i, j| if i == j { if i % 2 == 0 { -2.0 } else { 2.0 } } else { 0.0 });
        (symmetric(rng, n), &signs + faer::Scale(0.3) * symmetric(rng, m))
    } else {
        let f = rng.matrix(n, n);
        let g = rng.matrix(m, m);
        (&f * f.transpose(), &g * g.transpose() + faer::Scale(0.1) * eye(m))
    };
    let r_bar = &r + b.transpose() * &x * &b;
    if crate::linalg::singular_values(&r_bar).ok()?.last().copied()? < 0.05 {
        return None;
    }
    let k = rng.matrix(m, n);
    let rho = 0.05 + 0.9 * (0.5 * (rng.uniform(-1.0, 1.0) + 1.0));
    let ac = with_spectral_radius(rng.matrix(n, n), rho);
    let a = &ac + &b * &k;
    let l = &r_bar * &k - b.transpose() * &x * &a;
    let mut q = &x - a.transpose() * &x * &a + k.transpose() * &r_bar * &k;
    symmetrize(&mut q);
    Some((Data { a, b, q, r, l }, x))
}

#[test]
fn constructed_problems_return_their_known_solution() {
    let mut rng = SplitMix64::new(2);
    let (mut solved, mut unstable_a, mut fallbacks) = (0, 0, 0);
    for seed in 0..400 {
        let (n, m) = (rng.int(1, 8), rng.int(1, 4));
        let Some((data, exact)) = constructed(&mut rng, n, m, seed % 2 == 1) else { continue };
        let sol = data.solve();
        let err = relative_error(&sol.x, &exact);
        let d = sol.diagnostics;
        assert!(err < 1e-9, "seed {seed} (n {n}, m {m}): error {err:e}, {d:?}");
        assert!(d.relative_residual < 1e-12 && d.spectral_radius < 1.0, "seed {seed}: {d:?}");
        solved += 1;
        unstable_a += usize::from(spectral_radius(&data.a).unwrap() > 1.0);
        fallbacks += usize::from(d.method == DareMethod::Schur);
    }
    assert!(solved > 300 && unstable_a > 100, "{solved} solved, {unstable_a} with unstable A");
    assert!(fallbacks < solved / 10, "{fallbacks} needed the fallback");
}

/// H2 problems (Q = C'C + εI, L = D'C, R = D'D + 0.1I, so [Q L'; L R] ≥ 0) with A of spectral radius 0.3 … 2: the doubling
/// result agrees with X = U₂U₁⁻¹ from the ordered Schur form of the deflated pencil.
#[test]
fn h2_problems_agree_with_the_schur_method() {
    let mut rng = SplitMix64::new(7);
    for seed in 0..300 {
        let n = rng.int(1, 8);
        let data = h2_problem(&mut rng, n);
        let sol = data.solve();
        assert_eq!(sol.diagnostics.method, DareMethod::Doubling, "seed {seed}");
        // Doubling converges quadratically to within rounding of X; Newton then has at
        // most one step that halves the residual in each coordinate system, and stops at
        // the first that does not instead of spending its steps on rounding noise.
        assert!(sol.diagnostics.refinement_steps <= 2, "seed {seed}: {:?}", sol.diagnostics);
        let oracle = schur_solution(&data.a, &data.b, &data.q, &data.r, &data.l).unwrap().0;
        let err = relative_error(&sol.x, &oracle);
        assert!(err < 1e-8, "seed {seed} (n {n}): differs from the Schur solution by {err:e}");
        let floor = residual_floor(&data, &sol.x);
        assert!(
            sol.diagnostics.spectral_radius < 1.0 && sol.diagnostics.relative_residual < floor.max(1e-13),
            "seed {seed} (n {n}): the residual is above 1e-13 and the rounding floor {floor:e}: {:?}",
            sol.diagnostics
        );
    }
}

/// An H2 problem of order n (Q = C'C + εI, L = D'C, R = D'D + 0.1I, so
/// [Q L'; L R] ≥ 0) with A of spectral radius 0.3 … 2.
fn h2_problem(rng: &mut SplitMix64, n: usize) -> Data {
    let (m, p) = (rng.int(1, 3), rng.int(1, 3));
    let a = with_spectral_radius(rng.matrix(n, n), 0.3 + 1.7 * 0.5 * (rng.uniform(-1.0, 1.0) + 1.0));
    let b = rng.matrix(n, m);
    let c = rng.matrix(p, n);
    let d = rng.matrix(p, m);
    Data {
        a,
        b,
        q: c.transpose() * &c + faer::Scale(1e-3) * eye(n),
        r: d.transpose() * &d + faer::Scale(0.1) * eye(m),
        l: d.transpose() * &c,
    }
}

/// The same H2 problems in states whose units spread over 1e-4…1e4 (x = T·x′ with T
/// diagonal, not powers of two: A′ = T⁻¹AT, B′ = T⁻¹B, Q′ = TQT, L′ = LT): the
/// residual in the caller's coordinates is at the rounding floor, and X is T·X̃·T of the
/// unscaled solution to within the condition number (the balancing undoes T to a factor
/// of two; `polish.rs` has an equation where it cannot).
#[test]
fn badly_scaled_h2_problems_reach_the_floor_in_the_callers_coordinates() {
    let mut rng = SplitMix64::new(13);
    for seed in 0..200 {
        let n = rng.int(3, 10);
        let data = h2_problem(&mut rng, n);
        let t: Vec<f64> = (0..n).map(|_| 10f64.powf(rng.uniform(-4.0, 4.0))).collect();
        let scaled = Data {
            a: Matrix::from_fn(n, n, |i, j| data.a[(i, j)] * t[j] / t[i]),
            b: Matrix::from_fn(n, data.b.ncols(), |i, j| data.b[(i, j)] / t[i]),
            q: Matrix::from_fn(n, n, |i, j| data.q[(i, j)] * t[i] * t[j]),
            r: data.r.clone(),
            l: Matrix::from_fn(data.l.nrows(), n, |i, j| data.l[(i, j)] * t[j]),
        };
        let sol = scaled.solve();
        let floor = residual_floor(&scaled, &sol.x);
        assert!(
            sol.diagnostics.relative_residual < floor.max(1e-13),
            "seed {seed} (n {n}): the caller's residual is above 1e-13 and the rounding floor {floor:e}: {:?}",
            sol.diagnostics
        );
        let unscaled = data.solve();
        // Both solutions are backward stable; they may differ by the condition number
        // times the rounding of the data (a few ε), here allowed 100ε.
        let kappa = data.dare().condition_estimate(&unscaled).unwrap();
        let x = unscaled.x;
        let carried = Matrix::from_fn(n, n, |i, j| x[(i, j)] * t[i] * t[j]);
        let err = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .map(|(i, j)| (sol.x[(i, j)] - carried[(i, j)]).abs() / (t[i] * t[j] * crate::linalg::max_abs(&x)))
            .fold(0.0, f64::max);
        let bound = 100.0 * kappa * f64::EPSILON;
        assert!(err < bound, "seed {seed} (n {n}): X is not TX̃T of the unscaled solution ({err:e}, κ = {kappa:e})");
    }
}

/// Filtering DAREs (6.74) of random estimation problems, Q = B₁B₁', S = D₂₁D₂₁',
/// M = B₁D₂₁': the returned Y satisfies (6.74) as written there (evaluated here from the
/// formula, not through the dual), and A − M̄S̄⁻¹C is stable.
#[test]
fn filtering_dares_satisfy_6_74() {
    let mut rng = SplitMix64::new(11);
    for seed in 0..100 {
        let (n, q, lw) = (rng.int(1, 6), rng.int(1, 3), rng.int(1, 4));
        let a = with_spectral_radius(rng.matrix(n, n), 0.3 + 1.2 * 0.5 * (rng.uniform(-1.0, 1.0) + 1.0));
        let c = rng.matrix(q, n);
        let b1 = rng.matrix(n, lw);
        let d21 = crate::linalg::hstack(&[&eye(q), &rng.matrix(q, lw)]);
        let b1 = crate::linalg::hstack(&[&crate::linalg::zeros(n, q), &b1]);
        let (qq, s, m) = (&b1 * b1.transpose(), &d21 * d21.transpose(), &b1 * d21.transpose());
        let sol = crate::riccati::FilteringDare { a: &a, c: &c, q: &qq, s: &s, m: &m }.solve("filter").unwrap();
        let y = &sol.y;
        let m_bar = &m + &a * y * c.transpose();
        let s_bar = &s + &c * y * c.transpose();
        let correction = &m_bar * crate::linalg::solve(&s_bar, &m_bar.transpose().to_owned(), "S̄").unwrap();
        let residual = &a * y * a.transpose() + &qq - correction - y;
        let scale = crate::linalg::max_abs(y).max(1.0);
        assert!(
            crate::linalg::max_abs(&residual) < 1e-11 * scale,
            "seed {seed}: residual {:e}",
            crate::linalg::max_abs(&residual)
        );
        assert!(relative_error(&sol.m_bar, &m_bar) < 1e-12 && relative_error(&(&sol.gain * &s_bar), &m_bar) < 1e-10);
        let closed = &a - &sol.gain * &c;
        assert!(relative_error(&sol.closed_loop, &closed) < 1e-12);
        assert!(spectral_radius(&closed).unwrap() < 1.0, "seed {seed}");
    }
}

/// The equation in inputs v = S·ṽ (data B·S, S'RS, S'L for diagonal S) solved and mapped
/// back by `DareSolution::with_inputs_unscaled` is the equation in v: the same X, R̄,
/// L̄, gain and closed loop.
#[test]
fn solutions_in_scaled_inputs_map_back() {
    let mut rng = SplitMix64::new(17);
    for seed in 0..50 {
        let n = rng.int(1, 6);
        let data = h2_problem(&mut rng, n);
        let m = data.b.ncols();
        let s = Matrix::from_fn(m, m, |i, j| if i == j { 10f64.powf(rng.uniform(-2.0, 2.0)) } else { 0.0 });
        let s_inv = crate::linalg::inverse(&s, "S").unwrap();
        let scaled =
            Data { a: data.a.clone(), b: &data.b * &s, q: data.q.clone(), r: &s * &data.r * &s, l: &s * &data.l };
        let direct = data.solve();
        let mapped = scaled.solve().with_inputs_unscaled(&s, &s_inv);
        for (name, got, want) in [
            ("X", &mapped.x, &direct.x),
            ("R̄", &mapped.r_bar, &direct.r_bar),
            ("L̄", &mapped.l_bar, &direct.l_bar),
            ("gain", &mapped.gain, &direct.gain),
            ("Ac", &mapped.closed_loop, &direct.closed_loop),
        ] {
            // Rounding leaves ~1e-13 here; an S not undone is off by S itself (10^±2).
            let err = relative_error(got, want);
            assert!(err < 1e-9, "seed {seed} (n {n}): {name} differs by {err:e}");
        }
    }
}
