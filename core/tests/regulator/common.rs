//! Shared helpers: independent norms of a state space, deterministic random plants and
//! the thesis' §1.2 SISO preview example as a generalised plant.

use faer::Scale;
use preview_core::linalg::{
    block, eye, from_row_slice, hstack, singular_values, solve, spectral_radius, vstack, zeros,
};
use preview_core::lti::{StateSpace, TimeDomain};
use preview_core::random::SplitMix64;
use preview_core::regulator::GeneralisedPlant;

pub const TS: TimeDomain = TimeDomain::Discrete { ts: 1.0 };

/// σ̄(G(e^{jθ})), with the complex solve done in real form:
/// `[cI − A, −sI; sI, cI − A]·[Xr; Xi] = [B; 0]`, G = C Xr + D + j C Xi.
pub fn gain_at(g: &StateSpace, theta: f64) -> f64 {
    let n = g.order();
    let (c, s) = (theta.cos(), theta.sin());
    let re = Scale(c) * eye(n) - &g.a;
    let im = Scale(s) * eye(n);
    let m = block(&[&[&re, &(Scale(-1.0) * &im)], &[&im, &re]]);
    let rhs = vstack(&[&g.b, &zeros(n, g.inputs())]);
    let x = solve(&m, &rhs, "e^jθ I − A").unwrap();
    let xr = preview_core::linalg::sub(&x, 0, 0, n, g.inputs());
    let xi = preview_core::linalg::sub(&x, n, 0, n, g.inputs());
    let gr = &g.c * xr + &g.d;
    let gi = &g.c * xi;
    let real_form = block(&[&[&gr, &(Scale(-1.0) * &gi)], &[&gi, &gr]]);
    singular_values(&real_form).unwrap()[0]
}

/// The largest gain over `points` frequencies in [0, π] — a lower estimate of ‖G‖∞.
pub fn peak_gain(g: &StateSpace, points: usize) -> f64 {
    assert!(spectral_radius(&g.a).unwrap() < 1.0, "closed loop is not stable");
    (0..=points).map(|i| gain_at(g, std::f64::consts::PI * i as f64 / points as f64)).fold(0.0, f64::max)
}

/// Channel counts and order of a random plant.
#[derive(Clone, Copy, Debug)]
pub struct Dims {
    pub n: usize,
    pub nw: usize,
    pub nu: usize,
    pub nz: usize,
    pub ny: usize,
}

/// A random plant meeting (A1)–(A6) generically: A with spectral radius `radius`
/// (unstable when above 1), D12 = [random; I] (full column rank), D21 = [random, I]
/// (full row rank), D22 zero or random.
pub fn random_plant(rng: &mut SplitMix64, dims: Dims, radius: f64, with_d22: bool) -> GeneralisedPlant {
    let Dims { n, nw, nu, nz, ny } = dims;
    assert!(nz > nu && nw > ny);
    let a0 = rng.matrix(n, n);
    let a = Scale(radius / spectral_radius(&a0).unwrap()) * &a0;
    let d12 = vstack(&[&rng.matrix(nz - nu, nu), &eye(nu)]);
    let d21 = hstack(&[&rng.matrix(ny, nw - ny), &eye(ny)]);
    // Drawn either way, so that the two variants share every other block.
    let d22 = Scale(if with_d22 { 1.0 } else { 0.0 }) * rng.matrix(ny, nu);
    GeneralisedPlant::from_blocks(
        a,
        rng.matrix(n, nw),
        rng.matrix(n, nu),
        rng.matrix(nz, n),
        rng.matrix(ny, n),
        Scale(0.5) * rng.matrix(nz, nw),
        d12,
        d21,
        d22,
        TS,
    )
    .unwrap()
}

/// The thesis' §1.2 example (Fig. 1.1) as a generalised plant: G(Z) = (Z − cz)/(Z − 0.5)
/// (realised as x_g⁺ = 0.5x_g + u, G = (0.5 − cz)x_g + u), Φ = Z^−N as a shift register
/// x_p, w = r, z = [G u − Φ r; ε u], y = r (the controller sees the previewed reference).
/// With ε → 0: ‖E‖₂,opt = √(cz² − 1)/cz^(N+1) and γ_opt = cz^−N.
pub fn siso_preview(cz: f64, preview: usize, eps: f64) -> GeneralisedPlant {
    let n = 1 + preview;
    let mut a = zeros(n, n);
    a[(0, 0)] = 0.5;
    for i in 1..preview {
        a[(i, i + 1)] = 1.0;
    }
    let mut b1 = zeros(n, 1);
    let mut c1 = zeros(2, n);
    c1[(0, 0)] = 0.5 - cz;
    let mut d11 = zeros(2, 1);
    if preview == 0 {
        d11[(0, 0)] = -1.0;
    } else {
        b1[(preview, 0)] = 1.0;
        c1[(0, 1)] = -1.0;
    }
    let mut b2 = zeros(n, 1);
    b2[(0, 0)] = 1.0;
    GeneralisedPlant::from_blocks(
        a,
        b1,
        b2,
        c1,
        zeros(1, n),
        d11,
        from_row_slice(2, 1, &[1.0, eps]),
        from_row_slice(1, 1, &[1.0]),
        zeros(1, 1),
        TS,
    )
    .unwrap()
}
