//! The closed loop of the (unweighted) plant G of a design and its runnable controller K̄
//! (the compact form of [`PreviewController`]: an IIR part on ζ = `[y; r(k−N); r(k); v]`
//! and the FIR taps v = Σ_j F_j r(k−N+j)), run sample by sample with the shift register
//! of r as a ring buffer: a step costs O(n² + N·lr·h) (h the FIR's rows, m for H2) and
//! nothing N-sized squared.
//!
//! Signals: the plant receives `r_d(k) = r(k−N)` while the controller already has
//! `r(k)`. The measurement may depend on u directly (D22 ≠ 0, e.g. a Tustin plant); the
//! algebraic loop is solved exactly: u = (I − D_Ky·D22)⁻¹(…).

use crate::design::Design;
use crate::error::{Error, Result};
use crate::h2::PreviewController;
use crate::linalg::{Lu, Matrix, dot, eye, row_major, sub, zeros};
use crate::lti::StateSpace;
use crate::setups::SetupKind;

/// Which signal of the loop the page plots as "the output".
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputSignal {
    /// Tracking setups: zg = r_d − e (Fig. 8.2), w = 0.
    Tracked,
    /// The servo setup ([`crate::setups::servo`]): the loop's previewed input is the
    /// reference's increment Δr_d and its first regulated output the error e = zg − r_d.
    /// The loop is linear and time-invariant, so when it is fed a sequence ρ as Δr_d, the
    /// sequence Δρ(k) = ρ(k) − ρ(k−1) would give the error e(k) − e(k−1): with r_d = ρ,
    /// the tracked output is zg(k) = ρ(k) + e(k) − e(k−1), and the plant's control is the
    /// loop's Δu(k) itself (the sum of its differences). Reading a run this way shows
    /// the response to the reference ρ.
    TrackedFromIncrements,
    /// Otherwise: the first regulated output before weighting (e for a disturbance setup).
    FirstRegulated,
}

impl OutputSignal {
    pub fn of(design: &Design) -> Self {
        match design.setup_kind() {
            Some(SetupKind::Servo) => OutputSignal::TrackedFromIncrements,
            Some(k) if k.tracks_reference() => OutputSignal::Tracked,
            _ => OutputSignal::FirstRegulated,
        }
    }

    /// The label of the signal on the page.
    pub fn label(self) -> &'static str {
        match self {
            OutputSignal::Tracked | OutputSignal::TrackedFromIncrements => "zg",
            OutputSignal::FirstRegulated => "z₁",
        }
    }

    /// The plotted value of a sample `s`, whose previous sample's first regulated output
    /// was `previous_z1` (0 before the first sample of a run from rest).
    pub fn value(self, s: &Sample, previous_z1: f64) -> f64 {
        self.value_of(&s.r_delayed, &s.z, previous_z1)
    }

    /// [`Self::value`] of a sample with r(k − N) = `r_delayed` and z = `z`.
    pub fn value_of(self, r_delayed: &[f64], z: &[f64], previous_z1: f64) -> f64 {
        match self {
            OutputSignal::Tracked => r_delayed[0] - z[0],
            OutputSignal::TrackedFromIncrements => r_delayed[0] + z[0] - previous_z1,
            OutputSignal::FirstRegulated => z[0],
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

/// A matrix stored by rows, applied to slices.
#[derive(Debug, Clone)]
pub(crate) struct RowMajor {
    pub(crate) cols: usize,
    pub(crate) data: Vec<f64>,
}

impl RowMajor {
    pub(crate) fn new(m: &Matrix) -> Self {
        RowMajor { cols: m.ncols(), data: row_major(m) }
    }

    /// `out += M·x`, each row by [`dot`].
    pub(crate) fn apply(&self, x: &[f64], out: &mut [f64]) {
        if self.cols == 0 {
            return;
        }
        for (o, row) in out.iter_mut().zip(self.data.chunks_exact(self.cols)) {
            *o += dot(row, &x[..self.cols]);
        }
    }
}

/// The plant and the IIR part of K̄, and one step of the loop given the controller's
/// inputs other than y: `r(k−N)`, `r(k)` and the FIR output v. [`ClosedLoop`] feeds it
/// from a ring buffer; the step responses feed it from running sums of the taps.
#[derive(Debug, Clone)]
pub(crate) struct LoopCore {
    /// Plant: state x, r_d and u to x⁺ and to [z; y].
    a: RowMajor,
    b_r: RowMajor,
    b_u: RowMajor,
    c: RowMajor,
    d_r: RowMajor,
    d_u: RowMajor,
    /// Controller: ξ and ζ = [y; r(k−N); r(k); v] to ξ⁺ and u.
    ak: RowMajor,
    bk: RowMajor,
    ck: RowMajor,
    dk: RowMajor,
    /// (I − D_Ky·D22)⁻¹.
    loop_inverse: RowMajor,
    nz: usize,
    q: usize,
    lr: usize,
    x: Vec<f64>,
    xi: Vec<f64>,
    scratch: Scratch,
}

/// Work buffers of one step.
#[derive(Debug, Clone)]
struct Scratch {
    out: Vec<f64>,
    zeta: Vec<f64>,
    pre_u: Vec<f64>,
    u: Vec<f64>,
    x_next: Vec<f64>,
    xi_next: Vec<f64>,
}

impl LoopCore {
    pub(crate) fn new(design: &Design, k: &PreviewController) -> Result<Self> {
        let ch = design.channels();
        let g = plant(design)?;
        let (n, nz, q, m, lr) = (g.order(), ch.z, ch.y, ch.u, ch.r);
        if (k.measurements, k.previewed, k.c.nrows()) != (q, lr, m) {
            return Err(Error::dimension(
                "controller",
                format!("q = {q}, lr = {lr}, m = {m} (the design's channels)"),
                format!("q = {}, lr = {}, m = {}", k.measurements, k.previewed, k.c.nrows()),
                "synthesise the controller for this design",
            ));
        }
        // Plant inputs [r, w, u]: w = 0 in the page's responses.
        let (b_r, b_u) = (sub(&g.b, 0, 0, n, lr), sub(&g.b, 0, lr + ch.w, n, m));
        let (d_r, d_u) = (sub(&g.d, 0, 0, nz + q, lr), sub(&g.d, 0, lr + ch.w, nz + q, m));
        let nk = k.order();
        let dk_y = sub(&k.d, 0, 0, m, q);
        let d22 = sub(&d_u, nz, 0, q, m);
        let loop_inverse = Lu::new(&(eye(m) - &dk_y * &d22), "I − D_K·D22 (the loop through the plant's D22)")
            .map_err(|_| {
                Error::input("plant.D", "the feedback loop through D22 is ill-posed", "make y not depend directly on u")
            })?
            .inverse();
        let zeros_of = |len: usize| vec![0.0; len];
        Ok(LoopCore {
            a: RowMajor::new(&g.a),
            b_r: RowMajor::new(&b_r),
            b_u: RowMajor::new(&b_u),
            c: RowMajor::new(&g.c),
            d_r: RowMajor::new(&d_r),
            d_u: RowMajor::new(&d_u),
            ak: RowMajor::new(&k.a),
            bk: RowMajor::new(&k.b),
            ck: RowMajor::new(&k.c),
            dk: RowMajor::new(&k.d),
            loop_inverse: RowMajor::new(&loop_inverse),
            nz,
            q,
            lr,
            x: zeros_of(n),
            xi: zeros_of(nk),
            scratch: Scratch {
                out: zeros_of(nz + q),
                zeta: zeros_of(k.b.ncols()),
                pre_u: zeros_of(m),
                u: zeros_of(m),
                x_next: zeros_of(n),
                xi_next: zeros_of(nk),
            },
        })
    }

    /// Back to rest.
    pub(crate) fn reset(&mut self) {
        self.x.fill(0.0);
        self.xi.fill(0.0);
    }

    /// One sample: the plant receives `r_old` = r(k−N); the controller `r_old`, `r_new`
    /// = r(k) and the FIR output `v`. Its z and u are [`Self::z`] and [`Self::u`] until
    /// the next step; nothing is allocated.
    pub(crate) fn step(&mut self, r_old: &[f64], r_new: &[f64], v: &[f64]) {
        let (q, lr, nz) = (self.q, self.lr, self.nz);
        let s = &mut self.scratch;
        // The plant's outputs without u, then u from the loop equation, then with u.
        s.out.fill(0.0);
        self.c.apply(&self.x, &mut s.out);
        self.d_r.apply(r_old, &mut s.out);
        // ζ with y before its D22·u part: D_Ky·D22·u is in the loop inverse.
        s.zeta[..q].copy_from_slice(&s.out[nz..]);
        s.zeta[q..q + lr].copy_from_slice(r_old);
        s.zeta[q + lr..q + 2 * lr].copy_from_slice(r_new);
        s.zeta[q + 2 * lr..].copy_from_slice(v);
        s.pre_u.fill(0.0);
        self.ck.apply(&self.xi, &mut s.pre_u);
        self.dk.apply(&s.zeta, &mut s.pre_u);
        s.u.fill(0.0);
        self.loop_inverse.apply(&s.pre_u, &mut s.u);
        self.d_u.apply(&s.u, &mut s.out);
        s.zeta[..q].copy_from_slice(&s.out[nz..]);
        s.xi_next.fill(0.0);
        self.ak.apply(&self.xi, &mut s.xi_next);
        self.bk.apply(&s.zeta, &mut s.xi_next);
        s.x_next.fill(0.0);
        self.a.apply(&self.x, &mut s.x_next);
        self.b_r.apply(r_old, &mut s.x_next);
        self.b_u.apply(&s.u, &mut s.x_next);
        std::mem::swap(&mut self.x, &mut s.x_next);
        std::mem::swap(&mut self.xi, &mut s.xi_next);
    }

    /// The regulated output z (before weighting) of the last step.
    pub(crate) fn z(&self) -> &[f64] {
        &self.scratch.out[..self.nz]
    }

    /// The control u of the last step.
    pub(crate) fn u(&self) -> &[f64] {
        &self.scratch.u
    }
}

/// The closed loop running in time. Every matrix is stored row-major and every product
/// is written into a buffer made once, so a step allocates only its [`Sample`].
#[derive(Debug, Clone)]
pub struct ClosedLoop {
    core: LoopCore,
    /// The FIR taps F (h × N·lr), row-major.
    fir: RowMajor,
    lr: usize,
    preview: usize,
    /// The last N values of r, stored twice so the window is one slice.
    ring: Vec<f64>,
    head: usize,
    v: Vec<f64>,
}

impl ClosedLoop {
    /// The loop of `design`'s plant and the synthesised controller, at rest.
    pub fn new(design: &Design, k: &PreviewController) -> Result<Self> {
        Ok(ClosedLoop {
            core: LoopCore::new(design, k)?,
            fir: RowMajor::new(&k.fir),
            lr: k.previewed,
            preview: k.preview,
            ring: vec![0.0; 2 * k.preview * k.previewed],
            head: 0,
            v: vec![0.0; k.fir.nrows()],
        })
    }

    /// Back to rest.
    pub fn reset(&mut self) {
        self.core.reset();
        self.ring.fill(0.0);
        self.head = 0;
    }

    /// One sample with the newest previewed value `r_new` = r(k) (lr values).
    pub fn step(&mut self, r_new: &[f64]) -> Sample {
        let (lr, n) = (self.lr, self.preview);
        let start = self.head * lr;
        let window = &self.ring[start..start + n * lr];
        self.v.fill(0.0);
        self.fir.apply(window, &mut self.v);
        let r_old = if n == 0 { r_new } else { &window[..lr] };
        self.core.step(r_old, r_new, &self.v);
        let sample = Sample { r_delayed: r_old.to_vec(), z: self.core.z().to_vec(), u: self.core.u().to_vec() };
        if n > 0 {
            self.ring[start..start + lr].copy_from_slice(r_new);
            self.ring[start + n * lr..start + (n + 1) * lr].copy_from_slice(r_new);
            self.head = (self.head + 1) % n;
        }
        sample
    }
}
