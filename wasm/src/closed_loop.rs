//! The closed loop of the (unweighted) plant G of a design and its controller K̄ fed by
//! `[y; r(k−N); …; r(k)]`, in time (sample by sample, with the shift register of r as a
//! ring buffer, so a step costs O(n² + N·lr·(m + nK)) and nothing N-sized squared) and in
//! frequency (the delay line is z^−k exactly, never a state).
//!
//! Signals (docs/formulation.md): the plant receives `r_d(k) = r(k−N)` while the controller already
//! has `r(k)`. The measurement may depend on u directly (D22 ≠ 0, e.g. a Tustin plant);
//! the algebraic loop is solved exactly: u = (I − D_Ky·D22)⁻¹(…).

use faer::linalg::solvers::Solve;
use preview_core::design::Design;
use preview_core::error::{Error, Result};
use preview_core::linalg::{Lu, Matrix, c64, eye, sub, vstack, zeros};
use preview_core::lti::StateSpace;
use preview_core::setup::SetupKind;

use crate::control::Synthesis;

/// Which signal of the loop the page plots as "the output".
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputSignal {
    /// Tracking setups: zg = r_d − e (Fig. 8.2), w = 0.
    Tracked,
    /// Otherwise: the first regulated output before weighting (e for a disturbance setup).
    FirstRegulated,
}

impl OutputSignal {
    pub fn of(design: &Design) -> Self {
        if design.setup_kind() == Some(SetupKind::Tracking) {
            OutputSignal::Tracked
        } else {
            OutputSignal::FirstRegulated
        }
    }

    /// The label of the signal on the page.
    pub fn label(self) -> &'static str {
        match self {
            OutputSignal::Tracked => "zg",
            OutputSignal::FirstRegulated => "z₁",
        }
    }
}

/// The unweighted plant of a design (inputs `[r, w, u]`, outputs `[z, y]`).
pub fn plant(design: &Design) -> Result<StateSpace> {
    let rows = |r: &Vec<Vec<f64>>, nr: usize, nc: usize| {
        if r.is_empty() { zeros(nr, nc) } else { Matrix::from_fn(nr, nc, |i, j| r[i][j]) }
    };
    let p = &design.plant;
    let ch = design.channels();
    let (n, m, q) = (p.a.len(), ch.r + ch.w + ch.u, ch.z + ch.y);
    StateSpace::named("plant", rows(&p.a, n, n), rows(&p.b, n, m), rows(&p.c, q, n), rows(&p.d, q, m), design.domain())
}

/// One sample of the loop.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// r_d(k) = r(k − N), what the plant receives.
    pub r_delayed: Vec<f64>,
    /// The regulated output z before weighting.
    pub z: Vec<f64>,
    pub u: Vec<f64>,
}

/// The closed loop running in time. Every matrix is stored row-major and every product
/// is written into a buffer made once, so a step allocates only its [`Sample`].
#[derive(Debug, Clone)]
pub struct ClosedLoop {
    /// Plant: state x, r_d and u to x⁺ and to [z; y].
    a: RowMajor,
    b_r: RowMajor,
    b_u: RowMajor,
    c: RowMajor,
    d_r: RowMajor,
    d_u: RowMajor,
    /// Controller: ξ and y to ξ⁺ and u.
    ak: RowMajor,
    bk_y: RowMajor,
    ck: RowMajor,
    dk_y: RowMajor,
    /// [B_K; D_K] on the window [r(k−N); …; r(k)]: nK + m rows, (N + 1)·lr columns.
    window_gain: RowMajor,
    /// (I − D_Ky·D22)⁻¹.
    loop_inverse: RowMajor,
    nz: usize,
    lr: usize,
    preview: usize,
    /// The last N values of r, stored twice so the window is one slice.
    ring: Vec<f64>,
    head: usize,
    x: Vec<f64>,
    xi: Vec<f64>,
    scratch: Scratch,
}

/// Work buffers of one step.
#[derive(Debug, Clone)]
struct Scratch {
    window: Vec<f64>,
    out: Vec<f64>,
    pre_u: Vec<f64>,
    u: Vec<f64>,
    x_next: Vec<f64>,
    xi_next: Vec<f64>,
}

/// A matrix stored by rows, applied to slices.
#[derive(Debug, Clone)]
struct RowMajor {
    cols: usize,
    data: Vec<f64>,
}

impl RowMajor {
    fn new(m: &Matrix) -> Self {
        RowMajor {
            cols: m.ncols(),
            data: (0..m.nrows()).flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)])).collect(),
        }
    }

    /// `out += M·x`.
    fn apply(&self, x: &[f64], out: &mut [f64]) {
        if self.cols == 0 {
            return;
        }
        for (o, row) in out.iter_mut().zip(self.data.chunks_exact(self.cols)) {
            *o += row.iter().zip(x).map(|(a, b)| a * b).sum::<f64>();
        }
    }
}

impl ClosedLoop {
    /// The loop of `design`'s plant and the synthesised controller, at rest.
    pub fn new(design: &Design, k: &Synthesis) -> Result<Self> {
        let ch = design.channels();
        let g = plant(design)?;
        let (n, nz, q, m, lr) = (g.order(), ch.z, ch.y, ch.u, ch.r);
        // Plant inputs [r, w, u]: w = 0 in the page's responses.
        let (b_r, b_u) = (sub(&g.b, 0, 0, n, lr), sub(&g.b, 0, lr + ch.w, n, m));
        let (d_r, d_u) = (sub(&g.d, 0, 0, nz + q, lr), sub(&g.d, 0, lr + ch.w, nz + q, m));
        let kc = &k.controller;
        let (nk, width) = (kc.order(), kc.inputs() - k.q);
        let dk_y = sub(&kc.d, 0, 0, m, k.q);
        let d22 = sub(&d_u, nz, 0, q, m);
        let loop_inverse = Lu::new(&(eye(m) - &dk_y * &d22), "I − D_K·D22 (the loop through the plant's D22)")
            .map_err(|_| {
                Error::input("plant.D", "the feedback loop through D22 is ill-posed", "make y not depend directly on u")
            })?
            .inverse();
        let window_gain = vstack(&[&sub(&kc.b, 0, k.q, nk, width), &sub(&kc.d, 0, k.q, m, width)]);
        let zeros_of = |len: usize| vec![0.0; len];
        Ok(ClosedLoop {
            a: RowMajor::new(&g.a),
            b_r: RowMajor::new(&b_r),
            b_u: RowMajor::new(&b_u),
            c: RowMajor::new(&g.c),
            d_r: RowMajor::new(&d_r),
            d_u: RowMajor::new(&d_u),
            ak: RowMajor::new(&kc.a),
            bk_y: RowMajor::new(&sub(&kc.b, 0, 0, nk, k.q)),
            ck: RowMajor::new(&kc.c),
            dk_y: RowMajor::new(&dk_y),
            window_gain: RowMajor::new(&window_gain),
            loop_inverse: RowMajor::new(&loop_inverse),
            nz,
            lr: k.lr,
            preview: k.preview,
            ring: zeros_of(2 * k.preview * k.lr),
            head: 0,
            x: zeros_of(n),
            xi: zeros_of(nk),
            scratch: Scratch {
                window: zeros_of(nk + m),
                out: zeros_of(nz + q),
                pre_u: zeros_of(m),
                u: zeros_of(m),
                x_next: zeros_of(n),
                xi_next: zeros_of(nk),
            },
        })
    }

    /// Back to rest.
    pub fn reset(&mut self) {
        self.x.fill(0.0);
        self.xi.fill(0.0);
        self.ring.fill(0.0);
        self.head = 0;
    }

    /// One sample with the newest previewed value `r_new` = r(k) (lr values).
    pub fn step(&mut self, r_new: &[f64]) -> Sample {
        let (lr, n, nz) = (self.lr, self.preview, self.nz);
        let start = self.head * lr;
        let past = &self.ring[start..start + n * lr];
        let r_d = if n == 0 { r_new } else { &past[..lr] };
        let s = &mut self.scratch;
        // [B_K; D_K]·[r(k−N); …; r(k)], the window split into its past and r(k).
        let w = &self.window_gain;
        for (o, row) in s.window.iter_mut().zip(w.data.chunks_exact(w.cols.max(1))) {
            let (old, new) = row.split_at(n * lr);
            *o = old.iter().zip(past).map(|(a, b)| a * b).sum::<f64>()
                + new.iter().zip(r_new).map(|(a, b)| a * b).sum::<f64>();
        }
        let nk = self.xi.len();
        let (bk_v, dk_v) = s.window.split_at(nk);
        // The plant's outputs without u, then u from the loop equation, then with u.
        s.out.fill(0.0);
        self.c.apply(&self.x, &mut s.out);
        self.d_r.apply(r_d, &mut s.out);
        s.pre_u.copy_from_slice(dk_v);
        self.ck.apply(&self.xi, &mut s.pre_u);
        self.dk_y.apply(&s.out[nz..], &mut s.pre_u);
        s.u.fill(0.0);
        self.loop_inverse.apply(&s.pre_u, &mut s.u);
        self.d_u.apply(&s.u, &mut s.out);
        s.xi_next.copy_from_slice(bk_v);
        self.ak.apply(&self.xi, &mut s.xi_next);
        self.bk_y.apply(&s.out[nz..], &mut s.xi_next);
        s.x_next.fill(0.0);
        self.a.apply(&self.x, &mut s.x_next);
        self.b_r.apply(r_d, &mut s.x_next);
        self.b_u.apply(&s.u, &mut s.x_next);
        let sample = Sample { r_delayed: r_d.to_vec(), z: s.out[..nz].to_vec(), u: s.u.clone() };
        std::mem::swap(&mut self.x, &mut s.x_next);
        std::mem::swap(&mut self.xi, &mut s.xi_next);
        if n > 0 {
            self.ring[start..start + lr].copy_from_slice(r_new);
            self.ring[start + n * lr..start + (n + 1) * lr].copy_from_slice(r_new);
            self.head = (self.head + 1) % n;
        }
        sample
    }
}

/// K̄(z) split as `(K_y(z), K_r(z))`, with the window's blocks collected first,
/// `K_r(z) = C(zI − A)⁻¹B_r(z) + D_r(z)`, `B_r(z) = Σ_j B_j z^−(N−j)` (likewise D_r), so
/// one ω costs O(N·lr·(nK + m)) and a solve of order nK.
fn controller_at(k: &Synthesis, z: c64) -> Result<(faer::Mat<c64>, faer::Mat<c64>)> {
    let kc = &k.controller;
    let (nk, m, q, lr, n) = (kc.order(), kc.outputs(), k.q, k.lr, k.preview);
    let complex = |m: &Matrix| faer::Mat::<c64>::from_fn(m.nrows(), m.ncols(), |i, j| c64::new(m[(i, j)], 0.0));
    // [B; D] on the window, collected: Σ_j [B_j; D_j] z^−(N−j).
    let mut bd_r = faer::Mat::<c64>::zeros(nk + m, lr);
    let z_inv = c64::new(1.0, 0.0) / z;
    let mut power = c64::new(1.0, 0.0); // z^−(N−j), from j = N down
    for j in (0..=n).rev() {
        for col in 0..lr {
            for row in 0..nk + m {
                let entry = if row < nk { kc.b[(row, q + j * lr + col)] } else { kc.d[(row - nk, q + j * lr + col)] };
                bd_r[(row, col)] += power * entry;
            }
        }
        power *= z_inv;
    }
    let pencil = faer::Mat::<c64>::from_fn(nk, nk, |i, j| if i == j { z } else { c64::new(0.0, 0.0) }) - complex(&kc.a);
    let rhs = faer::Mat::<c64>::from_fn(
        nk,
        q + lr,
        |i, j| {
            if j < q { c64::new(kc.b[(i, j)], 0.0) } else { bd_r[(i, j - q)] }
        },
    );
    let x = pencil.partial_piv_lu().solve(&rhs);
    let cx = complex(&kc.c) * &x;
    let k_y = faer::Mat::<c64>::from_fn(m, q, |i, j| cx[(i, j)] + kc.d[(i, j)]);
    let k_r = faer::Mat::<c64>::from_fn(m, lr, |i, j| cx[(i, q + j)] + bd_r[(nk + i, j)]);
    if k_y.as_ref().is_all_finite() && k_r.as_ref().is_all_finite() {
        Ok((k_y, k_r))
    } else {
        Err(Error::numerical("the controller's frequency response", format!("z = {z} is a pole of K̄")))
    }
}

/// The closed-loop responses from the first previewed channel r₁(k) (as the controller
/// receives it) to the first regulated output e and to the first control u, at the
/// frequencies `omega` (rad/s): with d = z^−N,
/// `T_u = (I − K_y G_yu)⁻¹(K_y G_yr d + K_r)`, `T_z = G_zr d + G_zu T_u`, where
/// `K_r(z) = Σ_j K_j(z) z^−(N−j)` collects the window's blocks.
pub fn frequency_response(design: &Design, k: &Synthesis, omega: &[f64]) -> Result<Vec<(c64, c64)>> {
    let ch = design.channels();
    let g = plant(design)?;
    let (q, lr, n) = (k.q, k.lr, k.preview);
    let plant_response = g.frequency_response(omega)?;
    omega
        .iter()
        .zip(plant_response)
        .map(|(&w, gz)| {
            let z = g.frequency_point(w);
            let delay = z.powi(-(n as i32));
            let gblock = |r0: usize, nr: usize, c0: usize, nc: usize| gz.as_ref().submatrix(r0, c0, nr, nc).to_owned();
            let (g_zr, g_zu) = (gblock(0, ch.z, 0, lr), gblock(0, ch.z, lr + ch.w, ch.u));
            let (g_yr, g_yu) = (gblock(ch.z, q, 0, lr), gblock(ch.z, q, lr + ch.w, ch.u));
            let (k_y, k_r) = controller_at(k, z)?;
            let lhs = faer::Mat::<c64>::identity(ch.u, ch.u) - &k_y * &g_yu;
            let rhs = faer::Scale(delay) * (&k_y * &g_yr) + &k_r;
            let t_u = lhs.partial_piv_lu().solve(&rhs);
            let t_z = faer::Scale(delay) * &g_zr + &g_zu * &t_u;
            let (e, u) = (t_z[(0, 0)], t_u[(0, 0)]);
            if e.re.is_finite() && e.im.is_finite() && u.re.is_finite() && u.im.is_finite() {
                Ok((e, u))
            } else {
                Err(Error::numerical("the closed-loop frequency response", format!("not finite at ω = {w} rad/s")))
            }
        })
        .collect()
}
