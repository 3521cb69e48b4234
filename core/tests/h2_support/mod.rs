//! Shared test support for the efficient H2 tests: random preview problems, the
//! augmented plant P of DESIGN §1 and the brute-force H2 generalised regulator on it
//! (thesis §4.2.1, §4.3.1, Zhou et al.), which is the oracle the efficient results are
//! checked against.

#![allow(dead_code)]

use preview_core::linalg::{Lu, Matrix, block, eye, hstack, spectral_radius, sub, transpose, vstack, zeros};
use preview_core::lti::{StateSpace, TimeDomain};
use preview_core::preview::{Channels, PreviewProblem};
use preview_core::riccati::Dare;

/// xorshift64* — deterministic, dependency-free.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform in [-1, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
    /// Uniform integer in lo..=hi.
    pub fn int(&mut self, lo: usize, hi: usize) -> usize {
        lo + (self.next_u64() % (hi - lo + 1) as u64) as usize
    }
    pub fn matrix(&mut self, r: usize, c: usize) -> Matrix {
        Matrix::from_fn(r, c, |_, _| self.uniform())
    }
    /// A random square matrix scaled to spectral radius `rho`.
    pub fn with_radius(&mut self, n: usize, rho: f64) -> Matrix {
        loop {
            let a = self.matrix(n, n);
            let r = spectral_radius(&a).unwrap();
            if r > 1e-3 {
                return faer::Scale(rho / r) * &a;
            }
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
    pub fn random(rng: &mut Rng, measured: bool) -> Self {
        // z has more channels than u: with D12 square, Q − L'R⁻¹L = 0 and the riccati
        // module's doubling iteration cannot leave X = 0 when G has unstable zeros (a
        // known solver limitation reported to the riccati branch).
        let u = rng.int(1, 2);
        let z = rng.int(u + 1, 3);
        // Likewise w has more channels than y (D21gw not square).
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
pub fn random_problem(rng: &mut Rng, s: Shape, n: usize) -> PreviewProblem {
    let Channels { r, w, u, z, y } = s.ch;
    let rho = if s.unstable { 1.1 + 0.3 * rng.uniform().abs() } else { 0.2 + 0.7 * rng.uniform().abs() };
    let a = rng.with_radius(s.ng, rho);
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
pub fn random_outer(rng: &mut Rng, lr: usize, nr: usize) -> StateSpace {
    loop {
        let mut dr = faer::Scale(0.3) * &rng.matrix(lr, lr);
        for i in 0..lr {
            dr[(i, i)] += 1.0;
        }
        if nr == 0 {
            return StateSpace::gain(dr, disc());
        }
        let rho = 0.3 + 0.6 * rng.uniform().abs();
        let ar = rng.with_radius(nr, rho);
        let br = rng.matrix(nr, lr);
        let cr = faer::Scale(0.5) * &rng.matrix(lr, nr);
        let zeros_m = &ar - &br * Lu::new(&dr, "Dr").unwrap().solve(&cr);
        if spectral_radius(&zeros_m).unwrap() < 0.95 {
            return StateSpace::new(ar, br, cr, dr, disc()).unwrap();
        }
    }
}

/// The augmented generalised plant P of DESIGN §1 (state [x_g; x_p; x_r], exogenous
/// input [η_r; w], measurement [y; r(k)]).
pub struct Augmented {
    pub a: Matrix,
    pub b1: Matrix,
    pub b2: Matrix,
    pub c1: Matrix,
    pub d11: Matrix,
    pub d12: Matrix,
    pub c2: Matrix,
    pub d21: Matrix,
    pub d22: Matrix,
}

pub fn augmented(pr: &PreviewProblem) -> Augmented {
    let p = pr.partitions();
    let (ng, lr, n) = (p.ag.nrows(), pr.channels.r, pr.preview);
    let wr = &pr.wr;
    let nr = wr.order();
    let np = n * lr;
    let (lw, m) = (pr.channels.w, pr.channels.u);
    // x_d = [x_p; x_r]: r_d = Cd1 x_d + Dd1 η.
    let (ad, bd, cd1, dd1, cd2) = if n == 0 {
        (wr.a.clone(), wr.b.clone(), wr.c.clone(), wr.d.clone(), wr.c.clone())
    } else {
        let ap = Matrix::from_fn(np, np, |i, j| if j == i + lr { 1.0 } else { 0.0 });
        let bp = Matrix::from_fn(np, lr, |i, j| if i == np - lr + j { 1.0 } else { 0.0 });
        let cp = Matrix::from_fn(lr, np, |i, j| if i == j { 1.0 } else { 0.0 });
        let ad = block(&[&[&ap, &(&bp * &wr.c)], &[&zeros(nr, np), &wr.a]]);
        let bd = vstack(&[&(&bp * &wr.d), &wr.b]);
        (ad, bd, hstack(&[&cp, &zeros(lr, nr)]), zeros(lr, lr), hstack(&[&zeros(lr, np), &wr.c]))
    };
    let nd = ad.nrows();
    Augmented {
        a: block(&[&[&p.ag, &(&p.b1gr * &cd1)], &[&zeros(nd, ng), &ad]]),
        b1: block(&[&[&(&p.b1gr * &dd1), &p.b1gw], &[&bd, &zeros(nd, lw)]]),
        b2: vstack(&[&p.b2g, &zeros(nd, m)]),
        c1: hstack(&[&p.c1g, &(&p.d11gr * &cd1)]),
        d11: hstack(&[&(&p.d11gr * &dd1), &p.d11gw]),
        d12: p.d12.clone(),
        c2: block(&[&[&p.c2g, &(&p.d21gr * &cd1)], &[&zeros(lr, ng), &cd2]]),
        d21: block(&[&[&(&p.d21gr * &dd1), &p.d21gw], &[&wr.d, &zeros(lr, lw)]]),
        d22: vstack(&[&p.d22g, &zeros(lr, m)]),
    }
}

fn tr(m: &Matrix) -> f64 {
    (0..m.nrows()).map(|i| m[(i, i)]).sum()
}

/// Brute-force full information: X of (4.4), F2, F0 and the optimal norm.
pub struct BruteFi {
    pub x: Matrix,
    pub r_bar: Matrix,
    pub f2: Matrix,
    pub f0: Matrix,
    pub norm: f64,
}

pub fn brute_fi(p: &Augmented) -> BruteFi {
    let q = transpose(&p.c1) * &p.c1;
    let r = transpose(&p.d12) * &p.d12;
    let l = transpose(&p.d12) * &p.c1;
    let sol = Dare { a: &p.a, b: &p.b2, q: &q, r: &r, l: &l }.solve("brute-force FI DARE (4.4)").unwrap();
    let lu = Lu::new(&sol.r_bar, "R̄").unwrap();
    let f2 = -sol.gain;
    let f0 = -lu.solve(&(transpose(&p.b2) * &sol.x * &p.b1 + transpose(&p.d12) * &p.d11));
    let d = &p.d11 + &p.d12 * &f0;
    let b = &p.b1 + &p.b2 * &f0;
    let norm = (tr(&(transpose(&d) * &d)) + tr(&(transpose(&b) * &sol.x * &b))).sqrt();
    BruteFi { x: sol.x, r_bar: sol.r_bar, f2, f0, norm }
}

/// Brute-force output feedback: the full-order controller (4.33)–(4.37) (with the D22
/// loop shift) and the optimal norm.
pub struct BruteOf {
    pub y: Matrix,
    pub k: StateSpace,
    pub norm: f64,
}

pub fn brute_of(p: &Augmented, fi: &BruteFi) -> BruteOf {
    let (at, ct) = (transpose(&p.a), transpose(&p.c2));
    let q = &p.b1 * transpose(&p.b1);
    let r = &p.d21 * transpose(&p.d21);
    let l = &p.d21 * transpose(&p.b1);
    let sol = Dare { a: &at, b: &ct, q: &q, r: &r, l: &l }.solve("brute-force estimation DARE (4.32)").unwrap();
    let y = sol.x;
    let l2 = -transpose(&sol.gain);
    let l0 = Lu::new(&sol.r_bar, "S̄").unwrap().solve_right(&(&fi.f2 * &y * &ct + &fi.f0 * transpose(&p.d21)));
    let mut ak = &p.a + &p.b2 * &fi.f2 + &l2 * &p.c2 - &p.b2 * &l0 * &p.c2;
    let mut bk = -(&l2 - &p.b2 * &l0);
    let mut ck = &fi.f2 - &l0 * &p.c2;
    let mut dk = l0.clone();
    // u = CK x + DK (y − D22 u).
    let m = ck.nrows();
    let lu = Lu::new(&(eye(m) + &dk * &p.d22), "I + DK D22").unwrap();
    ck = lu.solve(&ck);
    dk = lu.solve(&dk);
    ak = &ak - &bk * &p.d22 * &ck;
    bk = &bk - &bk * &p.d22 * &dk;
    let e1 = &l0 * &p.d21 - &fi.f0;
    let e2 = &l0 * &p.c2 - &fi.f2;
    let extra = tr(&(&fi.r_bar * (&e1 * transpose(&e1) + &e2 * &y * transpose(&e2))));
    let norm = (fi.norm * fi.norm + extra).sqrt();
    BruteOf { y, k: StateSpace { a: ak, b: bk, c: ck, d: dk, domain: disc() }, norm }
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
