//! Shared test support for the efficient H2 tests: random preview problems, and the
//! brute-force H2 generalised regulator (thesis §4.2.1, §4.3.1; the `regulator` module)
//! on the augmented plant P of docs/formulation.md (the `preview` module): the oracle the
//! efficient results are checked against.

use preview_core::linalg::{Lu, Matrix, spectral_radius, sub, zeros};
use preview_core::lti::{StateSpace, TimeDomain};
use preview_core::preview::{AugmentedPlant, Channels, PreviewProblem};
use preview_core::random::SplitMix64;
use preview_core::regulator::{GeneralizedPlant, h2_full_information, h2_output_feedback};

/// A random n×n matrix scaled to spectral radius `rho`.
pub fn with_radius(rng: &mut SplitMix64, n: usize, rho: f64) -> Matrix {
    loop {
        let a = rng.matrix(n, n);
        let r = spectral_radius(&a).unwrap();
        if r > 1e-3 {
            return faer::Scale(rho / r) * &a;
        }
    }
}

pub fn disc() -> TimeDomain {
    TimeDomain::Discrete { ts: 0.01 }
}

/// Options for a random problem.
#[derive(Debug, Clone, Copy)]
pub struct Shape {
    pub ng: usize,
    pub nr: usize,
    pub ch: Channels,
    pub unstable: bool,
    pub d22: bool,
}

impl Shape {
    pub fn random(rng: &mut SplitMix64, measured: bool) -> Self {
        // z has more channels than u: with D12 square (Q − L'R⁻¹L = 0) the riccati
        // module's solver fails on the brute-force DARE (4.4) of the augmented plant
        // ("pencil not disconjugate"), although the efficient ng-sized one solves.
        let u = rng.int(1, 2);
        let z = rng.int(u + 1, 3);
        // Likewise w has more channels than y (D21gw not square), for the DARE (4.32).
        let y = if measured { rng.int(1, 2) } else { 0 };
        let w = if measured { rng.int(y + 1, 3) } else { rng.int(0, 2) };
        let ch = Channels { r: rng.int(1, 3), w, u, z, y };
        Shape {
            ng: rng.int(1, 4),
            nr: if rng.int(0, 1) == 1 { rng.int(1, 2) } else { 0 },
            ch,
            unstable: measured && rng.int(0, 1) == 1,
            d22: measured && rng.int(0, 2) == 0,
        }
    }
}

/// A random discrete preview problem of the given shape.
pub fn random_problem(rng: &mut SplitMix64, s: Shape, n: usize) -> PreviewProblem {
    let Channels { r, w, u, z, y } = s.ch;
    let rho =
        if s.unstable { 1.1 + 0.3 * rng.uniform(-1.0, 1.0).abs() } else { 0.2 + 0.7 * rng.uniform(-1.0, 1.0).abs() };
    let a = with_radius(rng, s.ng, rho);
    let b = rng.matrix(s.ng, r + w + u);
    let c = rng.matrix(z + y, s.ng);
    let mut d = rng.matrix(z + y, r + w + u);
    // D12 full column rank and D21gw full row rank, comfortably.
    for i in 0..u {
        d[(i, r + w + i)] += 2.0;
    }
    for i in 0..y {
        d[(z + i, r + i)] += 2.0;
    }
    if !s.d22 {
        for i in 0..y {
            for j in 0..u {
                d[(z + i, r + w + j)] = 0.0;
            }
        }
    }
    let g = StateSpace::new(a, b, c, d, disc()).unwrap();
    PreviewProblem { g, channels: s.ch, wr: random_outer(rng, r, s.nr), preview: n }
}

/// A random outer (stable, minimum-phase, invertible D) lr × lr weight of order nr.
pub fn random_outer(rng: &mut SplitMix64, lr: usize, nr: usize) -> StateSpace {
    loop {
        let mut dr = faer::Scale(0.3) * &rng.matrix(lr, lr);
        for i in 0..lr {
            dr[(i, i)] += 1.0;
        }
        if nr == 0 {
            return StateSpace::gain(dr, disc());
        }
        let rho = 0.3 + 0.6 * rng.uniform(-1.0, 1.0).abs();
        let ar = with_radius(rng, nr, rho);
        let br = rng.matrix(nr, lr);
        let cr = faer::Scale(0.5) * &rng.matrix(lr, nr);
        let zeros_m = &ar - &br * Lu::new(&dr, "Dr").unwrap().solve(&cr);
        if spectral_radius(&zeros_m).unwrap() < 0.95 {
            return StateSpace::new(ar, br, cr, dr, disc()).unwrap();
        }
    }
}

/// The augmented generalised plant P of docs/formulation.md, assembled by the `preview` module.
pub fn augmented(pr: &PreviewProblem) -> AugmentedPlant {
    pr.augmented().unwrap()
}

fn regulator_plant(p: &AugmentedPlant) -> GeneralizedPlant {
    GeneralizedPlant::from_blocks(
        p.a.clone(),
        p.b1.clone(),
        p.b2.clone(),
        p.c1.clone(),
        p.c2.clone(),
        p.d11.clone(),
        p.d12.clone(),
        p.d21.clone(),
        p.d22.clone(),
        p.domain,
    )
    .unwrap()
}

/// Brute-force full information on P (the `regulator` module): X of (4.4), F2, F0 and
/// the optimal norm.
pub struct BruteFi {
    pub x: Matrix,
    pub f2: Matrix,
    pub f0: Matrix,
    pub norm: f64,
}

pub fn brute_fi(p: &AugmentedPlant) -> BruteFi {
    let fi = h2_full_information(&regulator_plant(p)).unwrap();
    BruteFi { x: fi.x, f2: fi.gain.fx, f0: fi.gain.fw, norm: fi.norm }
}

/// Brute-force output feedback on P (the `regulator` module): the full-order
/// controller (4.33)–(4.37) with inputs [y; r(k)], Y of (4.32) and the optimal norm.
pub struct BruteOf {
    pub y: Matrix,
    pub k: StateSpace,
    pub norm: f64,
}

pub fn brute_of(p: &AugmentedPlant) -> BruteOf {
    let of = h2_output_feedback(&regulator_plant(p)).unwrap();
    BruteOf { y: of.y, k: of.controller, norm: of.norm }
}

/// Simulates x⁺ = Ax + Bu, y = Cx + Du from zero on the input columns `u` (one column
/// per sample), returning the output columns.
pub fn simulate(sys: &StateSpace, u: &Matrix) -> Matrix {
    let mut x = zeros(sys.order(), 1);
    let mut out = zeros(sys.outputs(), u.ncols());
    for k in 0..u.ncols() {
        let uk = sub(u, 0, k, u.nrows(), 1);
        let yk = &sys.c * &x + &sys.d * &uk;
        out.as_mut().submatrix_mut(0, k, sys.outputs(), 1).copy_from(yk.as_ref());
        x = &sys.a * &x + &sys.b * &uk;
    }
    out
}

/// Relative difference ‖a − b‖_F / max(‖b‖_F, tiny).
pub fn rel(a: &Matrix, b: &Matrix) -> f64 {
    (a - b).norm_l2() / b.norm_l2().max(1e-300)
}

pub fn rel_f(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// Tustin (bilinear) discretisation of a continuous (A, B, C, D) at sample time `ts`:
/// with M = (I − A·ts/2)⁻¹, Ad = M(I + A·ts/2), Bd = M·B·ts, Cd = C·M,
/// Dd = D + C·M·B·ts/2, so that Hd(z) = Hc(2/ts·(z − 1)/(z + 1)).
pub fn tustin(a: &Matrix, b: &Matrix, c: &Matrix, d: &Matrix, ts: f64) -> StateSpace {
    let n = a.nrows();
    let half = faer::Scale(ts / 2.0) * a;
    let m = Lu::new(&(preview_core::linalg::eye(n) - &half), "I − A·Ts/2").unwrap().inverse();
    let ad = &m * (preview_core::linalg::eye(n) + &half);
    let bd = faer::Scale(ts) * (&m * b);
    let cd = c * &m;
    let dd = d + faer::Scale(ts / 2.0) * (c * &m * b);
    StateSpace::new(ad, bd, cd, dd, TimeDomain::Discrete { ts }).unwrap()
}

/// A SISO continuous transfer function num/den (highest power first, deg num < deg den)
/// in controllable canonical form.
pub fn canonical(num: &[f64], den: &[f64]) -> (Matrix, Matrix, Matrix, Matrix) {
    let n = den.len() - 1;
    let lead = den[0];
    let a =
        Matrix::from_fn(n, n, |i, j| if i + 1 < n { if j == i + 1 { 1.0 } else { 0.0 } } else { -den[n - j] / lead });
    let b = Matrix::from_fn(n, 1, |i, _| if i + 1 == n { 1.0 } else { 0.0 });
    let mut padded = vec![0.0; n + 1 - num.len()];
    padded.extend_from_slice(num);
    let c = Matrix::from_fn(1, n, |_, j| padded[n - j] / lead);
    (a, b, c, zeros(1, 1))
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

/// The chapter 8 example plant (8.1): Tustin of 101/(s(s² + 2s + 101)) at Ts = 0.001.
pub fn chapter8_plant() -> StateSpace {
    let (a, b, c, d) = canonical(&[101.0], &[1.0, 2.0, 101.0, 0.0]);
    tustin(&a, &b, &c, &d, 0.001)
}

/// The toolbox demo plant (App. B.1): Tustin of 100/((s − cp)(s − cp̄)), cp = 1 + 10j, at
/// Ts = 0.002.
pub fn toolbox_demo_plant() -> StateSpace {
    let (a, b, c, d) = canonical(&[100.0], &[1.0, -2.0, 101.0]);
    tustin(&a, &b, &c, &d, 0.002)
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

/// K̄ of (4.42) (inputs [y; r(k−N); …; r(k)]) as a controller on [y; r(k)]: its shift
/// register r(k−N) … r(k−1) becomes N·lr extra states.
pub fn with_shift_register(kbar: &StateSpace, q: usize, lr: usize, n: usize) -> StateSpace {
    let (nk, np) = (kbar.order(), n * lr);
    let col = |mat: &Matrix, c0: usize, w: usize| sub(mat, 0, c0, mat.nrows(), w);
    let (by, bp, bnew) = (col(&kbar.b, 0, q), col(&kbar.b, q, np), col(&kbar.b, q + np, lr));
    let (dy, dp, dnew) = (col(&kbar.d, 0, q), col(&kbar.d, q, np), col(&kbar.d, q + np, lr));
    let ap = Matrix::from_fn(np, np, |i, j| if j == i + lr { 1.0 } else { 0.0 });
    let bpr = Matrix::from_fn(np, lr, |i, j| if i + lr == np + j { 1.0 } else { 0.0 });
    use preview_core::linalg::{block, hstack};
    let a = block(&[&[&kbar.a, &bp], &[&zeros(np, nk), &ap]]);
    let b = block(&[&[&by, &bnew], &[&zeros(np, q), &bpr]]);
    let c = hstack(&[&kbar.c, &dp]);
    let d = hstack(&[&dy, &dnew]);
    StateSpace::new(a, b, c, d, kbar.domain).unwrap()
}

/// The H2 norm of a stable discrete system, √Tr(D'D + B'WoB) with Wo = A'WoA + C'C.
pub fn h2_norm(sys: &StateSpace) -> f64 {
    use preview_core::linalg::transpose;
    assert!(spectral_radius(&sys.a).unwrap() < 1.0, "closed loop unstable");
    let wo = preview_core::riccati::solve_stein(&sys.a, &(transpose(&sys.c) * &sys.c), "Wo").unwrap().x;
    let t = transpose(&sys.d) * &sys.d + transpose(&sys.b) * wo * &sys.b;
    (0..t.nrows()).map(|i| t[(i, i)]).sum::<f64>().sqrt()
}

/// ‖Fl(P, K)‖₂ for the efficient output-feedback design of `pr`, evaluated on the closed
/// loop of the augmented plant (independent of both estimation DAREs).
pub fn closed_loop_norm(pr: &PreviewProblem, kbar: &StateSpace) -> f64 {
    let k = with_shift_register(kbar, pr.channels.y, pr.channels.r, pr.preview);
    let p = augmented(pr).generalized_plant().unwrap();
    h2_norm(&preview_core::regulator::closed_loop(&p, &k).unwrap())
}
