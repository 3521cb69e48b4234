//! The low-order H2 preview controller (Lemma 4.9, eq. 4.42; §4.4 for feedforward) and
//! its runnable form (Fig. 4.1: an IIR part of order ng + nr and an FIR part of N taps).
//!
//! The controller is held in observer form. Its state is ξ = [x̂g; x̂r]; the shift
//! register x_p = [r(k−N); …; r(k−1)] is not a state of K̄ but part of its input
//! r̄ = [r(k−N); …; r(k)]. The FIR part computes v = F2p x_p once per step; the IIR part
//! is a small system driven by ζ = [y; r(k−N); r(k); v]:
//!
//! ```text
//! η̂   = Dr⁻¹(r(k) − Cr x̂r)
//! e_y = y − C2g x̂g − D21gr r(k−N) − D22g u
//! u   = F2g x̂g + F2r x̂r + v + F0r η̂ + L0y e_y
//! x̂g⁺ = Ag x̂g + B1gr r(k−N) + B2g u − L2g e_y
//! x̂r⁺ = Ar x̂r + Br η̂
//! ```
//!
//! which is (4.33)–(4.37) with Y = diag(Yg, 0), L2 = diag(L2g, −Bd Dr⁻¹) and
//! L0 = [L0y, F0r Dr⁻¹] (Lemmas 4.8, 4.9). Multiplying it out gives the blocks AKgg, AKgp,
//! AKgr, BKgy, BKgr, CKg, CKp, CKr of (4.41)–(4.42); [`PreviewController::state_space`]
//! returns K̄ in exactly that form. For N = 0, r(k−N) = r(k).

use super::OuterWeight;
use super::estimator::Estimator;
use super::full_information::FullInformation;
use crate::error::{Error, Result};
use crate::linalg::{Lu, Matrix, dot, eye, hstack, rank_factor, row_major, sub, vstack, zeros};
use crate::lti::{StateSpace, TimeDomain};
use crate::preview::PlantPartitions;

/// Singular values of a state-space K̄'s window below this fraction of the largest are
/// dropped by [`PreviewController::from_state_space`]: 1e-12 is far below the accuracy
/// of the synthesis that computed the window (rounding in its products already leaves
/// exact zeros at up to ~1e-13), and it changes the controller's response by at most that
/// fraction of its largest preview gain.
pub const WINDOW_RANK_TOLERANCE: f64 = 1e-12;

/// The state-feedback gains K̄ is built from (Corollary 4.3, or the blocks of an H∞
/// full-information gain).
struct StateGains<'a> {
    f2g: &'a Matrix,
    f2p: &'a Matrix,
    f2r: &'a Matrix,
    f0r: &'a Matrix,
    preview: usize,
}

/// The low-order preview controller K̄ of (4.42) in the compact form described in the
/// module documentation.
#[derive(Debug, Clone)]
pub struct PreviewController {
    /// State matrix of the IIR part ((ng + nr) square).
    pub a: Matrix,
    /// Input matrix on ζ = [y; r(k−N); r(k); v].
    pub b: Matrix,
    /// Output matrix of u.
    pub c: Matrix,
    /// Feedthrough from ζ to u.
    pub d: Matrix,
    /// The FIR taps (h × N·lr), v = Σ_j F_j r(k − N + j): F2p (h = m) for the designs
    /// of Lemma 4.9 and full information, the window's columns factored at their rank
    /// for a K̄ given as a state space ([`PreviewController::from_state_space`]).
    pub fir: Matrix,
    /// Number of measurements q.
    pub measurements: usize,
    /// Dimension lr of the previewed signal.
    pub previewed: usize,
    /// Preview length N.
    pub preview: usize,
    /// Sample time of the plant.
    pub domain: TimeDomain,
}

impl PreviewController {
    /// Builds K̄ from the full-information gains, the estimator and L0y; the plant's
    /// D22g is removed by the usual loop shift (u = (I + L0y D22g)⁻¹ …).
    pub fn new(
        fi: &FullInformation,
        est: &Estimator,
        l0y: &Matrix,
        p: &PlantPartitions,
        wr: &OuterWeight,
        domain: TimeDomain,
    ) -> Result<Self> {
        let gains = StateGains { f2g: &fi.f2g, f2p: &fi.f2p, f2r: &fi.f2r, f0r: &fi.f0r, preview: fi.preview };
        Self::observer(&gains, &est.l2g, l0y, p, wr, domain)
    }

    /// A full-information gain u = F·[x_g; x_p; x_r; η_r; w] (H2 of Corollary 4.3, H∞ of
    /// Algorithm 6.1) as a runnable K̄ with the same inputs `[y; r(k−N); …; r(k)]`: the
    /// gain acts on a copy of the weighted plant and of Wr, which reproduces x_g and x_r
    /// exactly when w = 0 (x_p is the shift register itself). This is the observer form
    /// above with L2g = 0 and L0y = 0 (y is an input that K̄ does not use), and w = 0.
    pub fn full_information(
        gain: &Matrix,
        preview: usize,
        p: &PlantPartitions,
        wr: &OuterWeight,
        domain: TimeDomain,
    ) -> Result<Self> {
        let (ng, nr, lr, q, m) = (p.ag.nrows(), wr.order(), p.b1gr.ncols(), p.c2g.nrows(), p.b2g.ncols());
        let np = preview * lr;
        let cols = |c0: usize, w: usize| sub(gain, 0, c0, m, w);
        let (f2g, f2p, f2r, f0r) = (cols(0, ng), cols(ng, np), cols(ng + np, nr), cols(ng + np + nr, lr));
        let gains = StateGains { f2g: &f2g, f2p: &f2p, f2r: &f2r, f0r: &f0r, preview };
        Self::observer(&gains, &zeros(ng, q), &zeros(m, q), p, wr, domain)
    }

    /// A K̄ given as a state space on `[y; r(k−N); …; r(k)]` (q measurements, lr
    /// previewed channels, preview N), in the compact form: r(k−N) and r(k) enter ζ
    /// directly, and the columns W = [B_w; D_w] on r(k−N+1) … r(k−1) are factored at
    /// their numerical rank ρ, W = L·F ([`rank_factor`]), so that the FIR part computes
    /// v = F·x_p (ρ rows) and L feeds v to ξ and u.
    ///
    /// ρ is the fewest rows any realisation on this ring buffer can have: a change of ξ's
    /// coordinates keeps W's rank. For the H∞ central controller (6.79) the window acts
    /// only through the worst-case disturbance ∇⁻¹L∇ and the control row L̄2 of (6.75), so
    /// ρ ≤ min(n_K + m, lr + lw + m); it is m when the preview reaches ξ only through u.
    /// `state_space` of the result is `k` again up to the singular values dropped (below
    /// [`WINDOW_RANK_TOLERANCE`] of the largest) and rounding.
    pub fn from_state_space(k: &StateSpace, q: usize, lr: usize, preview: usize) -> Result<Self> {
        let (nk, m, np) = (k.order(), k.outputs(), preview * lr);
        // Tap 0, r(k−N), has its own slot in ζ (none when N = 0: x_p is empty).
        let first = if np > 0 { lr } else { 0 };
        let rows = |mat: &Matrix, c0: usize, nc: usize| sub(mat, 0, c0, mat.nrows(), nc);
        let window = vstack(&[&rows(&k.b, q + first, np - first), &rows(&k.d, q + first, np - first)]);
        let (left, right) = rank_factor(&window, WINDOW_RANK_TOLERANCE)?;
        let rank = right.nrows();
        let zeta = |mat: &Matrix, v: Matrix| {
            let r_old = if first > 0 { rows(mat, q, lr) } else { zeros(mat.nrows(), lr) };
            hstack(&[&rows(mat, 0, q), &r_old, &rows(mat, q + np, lr), &v])
        };
        Ok(PreviewController {
            a: k.a.clone(),
            b: zeta(&k.b, sub(&left, 0, 0, nk, rank)),
            c: k.c.clone(),
            d: zeta(&k.d, sub(&left, nk, 0, m, rank)),
            fir: hstack(&[&zeros(rank, first), &right]),
            measurements: q,
            previewed: lr,
            preview,
            domain: k.domain,
        })
    }

    /// The observer form of the module documentation for the state gains `f`, the
    /// estimator gain `l2g` and `l0y`.
    fn observer(
        f: &StateGains,
        l2g: &Matrix,
        l0y: &Matrix,
        p: &PlantPartitions,
        wr: &OuterWeight,
        domain: TimeDomain,
    ) -> Result<Self> {
        let (ng, nr) = (p.ag.nrows(), wr.order());
        let (q, lr, m) = (p.c2g.nrows(), p.b1gr.ncols(), p.b2g.ncols());
        // η̂ = Dr⁻¹ r(k) − Dr⁻¹Cr x̂r, as rows on ξ and on ζ.
        let eta_x = hstack(&[&zeros(lr, ng), &-(&wr.dr_inv * &wr.cr)]);
        let eta_z = hstack(&[&zeros(lr, q), &zeros(lr, lr), &wr.dr_inv, &zeros(lr, m)]);
        // e_y (without the D22g u term, which the loop shift below adds).
        let ey_x = hstack(&[&-&p.c2g, &zeros(q, nr)]);
        let ey_z = hstack(&[&eye(q), &-&p.d21gr, &zeros(q, lr), &zeros(q, m)]);
        let u_x = hstack(&[f.f2g, f.f2r]) + f.f0r * &eta_x + l0y * &ey_x;
        let u_z = hstack(&[&zeros(m, q), &zeros(m, lr), &zeros(m, lr), &eye(m)]) + f.f0r * &eta_z + l0y * &ey_z;
        let xg_x = hstack(&[&p.ag, &zeros(ng, nr)]) + &p.b2g * &u_x - l2g * &ey_x;
        let xg_z = hstack(&[&zeros(ng, q), &p.b1gr, &zeros(ng, lr), &zeros(ng, m)]) + &p.b2g * &u_z - l2g * &ey_z;
        let xr_x = hstack(&[&zeros(nr, ng), &wr.ar]) + &wr.br * &eta_x;
        let xr_z = &wr.br * &eta_z;
        let mut k = PreviewController {
            a: vstack(&[&xg_x, &xr_x]),
            b: vstack(&[&xg_z, &xr_z]),
            c: u_x,
            d: u_z,
            fir: f.f2p.clone(),
            measurements: q,
            previewed: lr,
            preview: f.preview,
            domain,
        };
        k.shift_loop(&p.d22g)?;
        Ok(k)
    }

    /// Closes the D22 loop: the controller above is designed for ỹ = y − D22 u; with
    /// M = (I + Dy D22)⁻¹ it becomes u = M(Cξ + Dζ), ξ⁺ = Aξ + Bζ − By D22 u.
    fn shift_loop(&mut self, d22: &Matrix) -> Result<()> {
        if self.measurements == 0 || crate::linalg::max_abs(d22) == 0.0 {
            return Ok(());
        }
        let (q, m) = (self.measurements, self.c.nrows());
        let by = sub(&self.b, 0, 0, self.b.nrows(), q);
        let dy = sub(&self.d, 0, 0, m, q);
        let lu = Lu::new(&(eye(m) + &dy * d22), "I + L0y·D22g (the controller loop through D22)").map_err(|_| {
            Error::input(
                "plant.D (y ← u block, D22)",
                "the loop through D22 is ill-posed: I + L0y·D22 is singular",
                "make the measurement y not depend directly on u (set D22 to zero) or change it slightly",
            )
        })?;
        self.c = lu.solve(&self.c);
        self.d = lu.solve(&self.d);
        let byd = &by * d22;
        self.a = &self.a - &byd * &self.c;
        self.b = &self.b - &byd * &self.d;
        Ok(())
    }

    /// The order ng + nr of the IIR part.
    pub fn order(&self) -> usize {
        self.a.nrows()
    }

    /// K̄ of (4.42) as a state-space system with inputs [y; r(k−N); …; r(k)] and output u.
    pub fn state_space(&self) -> StateSpace {
        let (q, lr, n) = (self.measurements, self.previewed, self.preview);
        let expand = |mat: &Matrix| {
            let rows = mat.nrows();
            let col = |c0: usize, w: usize| sub(mat, 0, c0, rows, w);
            let (y, r_old, r_new) = (col(0, q), col(q, lr), col(q + lr, lr));
            let v = col(q + 2 * lr, mat.ncols() - q - 2 * lr);
            let mut taps = hstack(&[&(&v * &self.fir), &zeros(rows, lr)]);
            for (tap, blk) in [(0, &r_old), (n, &r_new)] {
                let mut dst = taps.as_mut().submatrix_mut(0, tap * lr, rows, lr);
                dst += blk.as_ref();
            }
            hstack(&[&y, &taps])
        };
        StateSpace { a: self.a.clone(), b: expand(&self.b), c: self.c.clone(), d: expand(&self.d), domain: self.domain }
    }

    /// A runnable instance with zero initial state.
    pub fn runtime(&self) -> ControllerRuntime {
        ControllerRuntime::new(self)
    }
}

/// The controller as a running object (Fig. 4.1): IIR state ξ plus a ring buffer holding
/// r(k−N) … r(k−1). [`ControllerRuntime::step`] allocates nothing and costs
/// O(n_K·(n_K + q + 2lr + h) + N·lr·h) for an IIR part of order n_K and h FIR rows
/// (h = m for the H2 designs).
///
/// The ring buffer is stored twice over (slot s and s + N hold the same sample), so the
/// window r(k−N) … r(k−1) is always one contiguous slice and the FIR part is h dot
/// products of length N·lr.
#[derive(Debug, Clone)]
pub struct ControllerRuntime {
    n_state: usize,
    n_zeta: usize,
    m: usize,
    q: usize,
    lr: usize,
    taps: usize,
    /// [A, B; C, D] row-major, (nξ + m) × (nξ + nζ).
    abcd: Vec<f64>,
    /// The FIR taps row-major (h × N·lr).
    fir: Vec<f64>,
    /// 2·N·lr values: the window starts at `head·lr`.
    ring: Vec<f64>,
    head: usize,
    /// [ξ; ζ] scratch.
    xz: Vec<f64>,
    next: Vec<f64>,
}

impl ControllerRuntime {
    fn new(k: &PreviewController) -> Self {
        let (n_state, m) = (k.a.nrows(), k.c.nrows());
        let n_zeta = k.b.ncols();
        let abcd = row_major(&vstack(&[&hstack(&[&k.a, &k.b]), &hstack(&[&k.c, &k.d])]));
        let (lr, taps) = (k.previewed, k.preview);
        ControllerRuntime {
            n_state,
            n_zeta,
            m,
            q: k.measurements,
            lr,
            taps,
            abcd,
            fir: row_major(&k.fir),
            ring: vec![0.0; 2 * taps * lr],
            head: 0,
            xz: vec![0.0; n_state + n_zeta],
            next: vec![0.0; n_state + m],
        }
    }

    /// Returns to the zero initial state (IIR state and shift register).
    pub fn reset(&mut self) {
        self.ring.fill(0.0);
        self.xz.fill(0.0);
        self.head = 0;
    }

    /// One sample: reads the measurement `y` (q values) and the newest previewed value
    /// `r_newest` = r(k) (lr values), writes the control u(k) into `u` (m values) and
    /// advances the state. No allocation.
    pub fn step(&mut self, y: &[f64], r_newest: &[f64], u: &mut [f64]) -> Result<()> {
        let (q, lr, m, ns) = (self.q, self.lr, self.m, self.n_state);
        for (name, got, want) in [("y", y.len(), q), ("r", r_newest.len(), lr), ("u", u.len(), m)] {
            if got != want {
                return Err(Error::dimension(
                    format!("controller step: {name}"),
                    format!("{want} values"),
                    format!("{got} values"),
                    "pass one value per channel",
                ));
            }
        }
        let np = self.taps * lr;
        let window = &self.ring[self.head * lr..self.head * lr + np];
        // ζ = [y; r(k−N); r(k); v] after ξ in `xz`.
        let (zy, rest) = self.xz[ns..].split_at_mut(q);
        zy.copy_from_slice(y);
        let (z_old, rest) = rest.split_at_mut(lr);
        let (z_new, z_v) = rest.split_at_mut(lr);
        z_new.copy_from_slice(r_newest);
        z_old.copy_from_slice(if self.taps == 0 { r_newest } else { &window[..lr] });
        for (a, va) in z_v.iter_mut().enumerate() {
            *va = dot(&self.fir[a * np..(a + 1) * np], window);
        }
        let cols = ns + self.n_zeta;
        for (i, out) in self.next.iter_mut().enumerate() {
            *out = dot(&self.abcd[i * cols..(i + 1) * cols], &self.xz);
        }
        u.copy_from_slice(&self.next[ns..]);
        self.xz[..ns].copy_from_slice(&self.next[..ns]);
        if self.taps > 0 {
            let (h, n) = (self.head * lr, np);
            self.ring[h..h + lr].copy_from_slice(r_newest);
            self.ring[h + n..h + n + lr].copy_from_slice(r_newest);
            self.head = (self.head + 1) % self.taps;
        }
        Ok(())
    }
}
