//! The example plants of the thesis and their pieces, built independently of the
//! library's realisation and discretisation code: controllable canonical forms, the exact
//! Tustin discretisation, the chapter 8 plant (8.1), the toolbox demo plant (App. B.1),
//! the tracking plant of Fig. 8.2 and first-order weights.

use preview_core::linalg::{Lu, Matrix, eye, zeros};
use preview_core::lti::{StateSpace, TimeDomain};
use preview_core::preview::Channels;

/// A SISO continuous transfer function num/den (highest power first, deg num < deg den)
/// in controllable canonical form.
pub fn canonical(num: &[f64], den: &[f64]) -> StateSpace {
    let n = den.len() - 1;
    let lead = den[0];
    let a =
        Matrix::from_fn(n, n, |i, j| if i + 1 < n { if j == i + 1 { 1.0 } else { 0.0 } } else { -den[n - j] / lead });
    let b = Matrix::from_fn(n, 1, |i, _| if i + 1 == n { 1.0 } else { 0.0 });
    let mut padded = vec![0.0; n + 1 - num.len()];
    padded.extend_from_slice(num);
    let c = Matrix::from_fn(1, n, |_, j| padded[n - j] / lead);
    StateSpace::new(a, b, c, zeros(1, 1), TimeDomain::Continuous).expect("a finite realisation")
}

/// The bilinear (Tustin) discretisation, s = (2/T)(z − 1)/(z + 1), of a continuous state
/// space, exactly: with M = (I − A·T/2)⁻¹,
/// `Ad = M(I + A·T/2)`, `Bd = M·B·T`, `Cd = C·M`, `Dd = D + C·M·B·T/2`,
/// whose transfer function is H_c((2/T)(z − 1)/(z + 1)) identically.
pub fn tustin(s: &StateSpace, ts: f64) -> StateSpace {
    let n = s.order();
    let half = faer::Scale(ts / 2.0) * &s.a;
    let m = Lu::new(&(eye(n) - &half), "I − A·T/2").expect("no pole at s = 2/T").inverse();
    let a = &m * (eye(n) + &half);
    let b = faer::Scale(ts) * (&m * &s.b);
    let c = &s.c * &m;
    let d = &s.d + faer::Scale(ts / 2.0) * (&c * &s.b);
    StateSpace::new(a, b, c, d, TimeDomain::Discrete { ts }).expect("finite discretisation")
}

/// The continuous plant 101/(s(s² + 2s + 101)) of (8.1) in controllable canonical form.
pub fn chapter8_continuous() -> StateSpace {
    canonical(&[101.0], &[1.0, 2.0, 101.0, 0.0])
}

/// The chapter 8 example plant (8.1): Tustin of 101/(s(s² + 2s + 101)) at Ts = 0.001.
pub fn chapter8_plant() -> StateSpace {
    tustin(&chapter8_continuous(), 0.001)
}

/// The toolbox demo plant (App. B.1): Tustin of 100/((s − cp)(s − cp̄)), cp = 1 + 10j, at
/// Ts = 0.002.
pub fn toolbox_demo_plant() -> StateSpace {
    tustin(&canonical(&[100.0], &[1.0, -2.0, 101.0]), 0.002)
}

/// The preview tracking plant of thesis Fig. 8.2 / B.2 before weighting, built around
/// the discrete SISO plant `gp` (input u, output zg): inputs [r, w, u], outputs
/// z = [r_d − (zg + dist·w₁); u] and, when `measured`, y = zg + dist·w₁ + w₀ with
/// w = [w₀, w₁]; without measurement and `dist = 0`, w is empty.
pub fn tracking_plant(gp: &StateSpace, dist: f64, measured: bool) -> (StateSpace, Channels) {
    let ng = gp.order();
    let (c, d) = (&gp.c, &gp.d);
    let lw = if measured { 2 } else { 0 };
    let q = usize::from(measured);
    let mut b = zeros(ng, 1 + lw + 1);
    b.as_mut().submatrix_mut(0, 1 + lw, ng, 1).copy_from(gp.b.as_ref());
    let mut cg = zeros(2 + q, ng);
    let mut dg = zeros(2 + q, 1 + lw + 1);
    for j in 0..ng {
        cg[(0, j)] = -c[(0, j)];
        if measured {
            cg[(2, j)] = c[(0, j)];
        }
    }
    dg[(0, 0)] = 1.0;
    dg[(0, 1 + lw)] = -d[(0, 0)];
    dg[(1, 1 + lw)] = 1.0;
    if measured {
        dg[(0, 2)] = -dist;
        dg[(2, 1)] = 1.0;
        dg[(2, 2)] = dist;
        dg[(2, 1 + lw)] = d[(0, 0)];
    }
    let g = StateSpace::new(gp.a.clone(), b, cg, dg, gp.domain).unwrap();
    (g, Channels { r: 1, w: lw, u: 1, z: 2, y: q })
}

/// A first-order discrete weight c/(z − a)·b + d.
pub fn first_order(a: f64, b: f64, c: f64, d: f64, ts: f64) -> StateSpace {
    let m = |v: f64| Matrix::from_fn(1, 1, |_, _| v);
    StateSpace::new(m(a), m(b), m(c), m(d), TimeDomain::Discrete { ts }).unwrap()
}

/// diag(first, 1).
pub fn with_unit(first: &StateSpace) -> StateSpace {
    let n = first.order();
    let mut b = zeros(n, 2);
    b.as_mut().submatrix_mut(0, 0, n, 1).copy_from(first.b.as_ref());
    let mut c = zeros(2, n);
    c.as_mut().submatrix_mut(0, 0, 1, n).copy_from(first.c.as_ref());
    let mut d = zeros(2, 2);
    d[(0, 0)] = first.d[(0, 0)];
    d[(1, 1)] = 1.0;
    StateSpace::new(first.a.clone(), b, c, d, first.domain).unwrap()
}
