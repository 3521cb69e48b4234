//! The recursive reduction of the full-information H∞ DARE (6.1) of the preview plant
//! (thesis §6.2.2, Lemmas 6.3–6.7, Theorem 6.8), on plant-sized partitions only.
//!
//! At step j the reduced DARE has the state `[h; t]`: a *head* h = [ξ; p_{j+1}] of size
//! ng + lr (ξ ∈ R^ng a combination of x_g and r(k−N) … r(k−N+j−1), p_{j+1} = r(k−N+j))
//! and a tail t = [p_{j+2}; …; p_N; x_r] that is still the untouched shift register and
//! Wr. By (6.52)–(6.55) only the head data `Â, B̂, Q̂, L̂, R̂` (the [`Head`]) differ from
//! the original plant, and they do not depend on N. Each step finds a kernel vector of
//! the extended symplectic pencil's M (Lemma 6.6, eq. 6.30) in the head, builds
//! Ĥ (6.38) and moves to the next head (6.39)–(6.44).
//!
//! Our [`Head`] keeps the control and non-previewable inputs `[w, u]` only: by (6.52)
//! the previewable input η_r meets the head only at the last step (through Dr into
//! p_N), so the recursion itself is independent of N and of Wr. The last application of
//! (6.45)–(6.49) equals the head after N steps with its p-part replaced by
//! r(k) = Cr x_r + Dr η_r (its Ât = [ÂT̂1, E·Cr] and B̂ = [E·Dr, B̂] are those of
//! (6.39)–(6.44) times diag(I, Cr) and [0; Dr]), so the reduced DARE of order ng + nr
//! comes from that head alone ([`Recursion::final_dare`]); for N = 0 it is the DARE of
//! the plant with r = Wr·η_r.
//!
//! The kernel (6.30) is computed without inverting R̂ (which may be singular at isolated
//! γ, §7.3): its basis comes from a complete QR factorisation of the transposed
//! (ng + lw + m) × (ng + lr + lw + m) matrix `[Â_g, B̂_g; L̂, R̂]` (the p_{j+1} rows of
//! `[Â, B̂]` vanish, (6.29)), and T̂2 from a QR factorisation Z_t = T̂2·R_t of its head
//! part. By Lemma 6.3 that part has full column rank whenever (6.1) has a solution; when
//! its smallest singular value (bounded below by 1/‖R_t⁻¹‖_F, within a factor √lr) is
//! below [`KERNEL_CONDITION_LIMIT`] the step is reported as singular.
//!
//! The per-step work runs on `nalgebra` matrices in a workspace allocated once per
//! recursion (measured several times faster than `faer` at these sizes), with the
//! structure of (6.39)–(6.44) used: Ât = [ÂT̂1, E] = diag(Â_g T̂1, I), and
//! Ĥ = T̂2V̂' + V̂T̂2' − T̂2(T̂2'V̂)T̂2' (6.38 with T̂1T̂1' = I − T̂2T̂2').

use crate::error::{Error, Result};
use crate::linalg::convert::{from_nalgebra, to_dmatrix};
use crate::linalg::householder::{apply_q, qr_in_place};
use crate::linalg::{Matrix, block, block_diag, eye, hstack, sub, transpose, zeros};
use crate::preview::PlantPartitions;
use crate::riccati::Dare;
use faer::Scale;
use nalgebra::{DMatrix, DMatrixView};

/// A reduction step is singular when the head part of the kernel basis (orthonormal
/// columns, so its singular values lie in [0, 1]) has a singular value below this (by
/// the bound 1/‖R_t⁻¹‖_F): the Ŵ of (6.34) would then be amplified by more than its
/// inverse (§7.3).
pub const KERNEL_CONDITION_LIMIT: f64 = 1e-7;

/// β̂g (6.72) is a product of blocks of orthonormal matrices, so it is at most 1 and
/// usually decays geometrically with j. Once its largest entry is below this, it is set
/// to zero: its remaining contributions to Ψgg and Xgg (6.73) are below 1e-300 of those
/// of the first steps, and carrying it on would compute with subnormal numbers, which
/// are many times slower (long preview, N ≳ 1000).
const BETA_FLUSH: f64 = 1e-150;

/// Sizes of the preview problem that the reduction needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Sizes {
    pub ng: usize,
    pub lr: usize,
    pub lw: usize,
    pub m: usize,
}

impl Sizes {
    /// Head size ng + lr.
    pub fn head(&self) -> usize {
        self.ng + self.lr
    }
    /// `[w, u]` inputs lw + m.
    pub fn wu(&self) -> usize {
        self.lw + self.m
    }
}

/// Why a reduction step could not be taken.
#[derive(Debug, Clone, PartialEq)]
pub struct SingularStep {
    /// The step index j (0-based).
    pub step: usize,
    /// The smallest singular value of the kernel's head part.
    pub conditioning: f64,
}

impl std::fmt::Display for SingularStep {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "at this level γ the reduction of preview step {} is numerically singular, so the level gets no verdict (Lemma 6.7: kernel head conditioning {:.3e} < {:.1e})",
            self.step, self.conditioning, KERNEL_CONDITION_LIMIT
        )
    }
}

/// A plant-sized block of the recursion.
type Block = DMatrix<f64>;

/// The head partitions `(Â, B̂, Q̂, L̂, R̂)` of the step-j DARE data (6.52)–(6.53),
/// restricted to the inputs `[w, u]`. The p_{j+1} rows of Â and B̂ are zero (6.29), so
/// only their ξ rows are kept.
#[derive(Debug, Clone)]
pub struct Head {
    /// The ξ rows of Â: ng × (ng + lr).
    pub a: Block,
    /// The ξ rows of B̂: ng × (lw + m).
    pub b: Block,
    /// Q̂ (ng+lr)×(ng+lr).
    pub q: Block,
    /// L̂ (lw+m)×(ng+lr).
    pub l: Block,
    /// R̂ (lw+m)×(lw+m).
    pub r: Block,
}

impl Head {
    /// The initial head (j = 0) from the plant partitions (Lemma 6.5): h = [x_g; r(k−N)],
    /// `Â = [Ag, B1gr; 0, 0]`, `B̂ = [B1gw, B2g; 0, 0]`, `Q̂ = C'C`, `L̂ = D'C`,
    /// `R̂ = D'D − diag(γ²I, 0)` with `C = [C1g, D11gr]`, `D = [D11gw, D12]`.
    pub fn initial(p: &PlantPartitions, s: Sizes, gamma: f64) -> Self {
        let c = hstack(&[&p.c1g, &p.d11gr]);
        let d = hstack(&[&p.d11gw, &p.d12]);
        Head {
            a: to_dmatrix(&hstack(&[&p.ag, &p.b1gr])),
            b: to_dmatrix(&hstack(&[&p.b1gw, &p.b2g])),
            q: to_dmatrix(&(c.transpose() * &c)),
            l: to_dmatrix(&(d.transpose() * &c)),
            r: to_dmatrix(&(d.transpose() * &d - gamma_block(s.lw, s.m, gamma))),
        }
    }

    /// The reduced DARE (6.59) of order ng + nr on the state [ξ; x_r] with inputs
    /// `[η_r, w, u]`: this head with p = Cr x_r + Dr η_r (see the module documentation).
    /// With Â = [Aξ, Ap], Q̂ = [Qξξ, Qξp; Qpξ, Qpp], L̂ = [Lξ, Lp]:
    /// `A = [Aξ, Ap Cr; 0, Ar]`, `B = [Ap Dr, B̂; Br, 0]`,
    /// `Q = [Qξξ, Qξp Cr; Cr'Qpξ, Cr'Qpp Cr]`, `L = [Dr'Qpξ, Dr'Qpp Cr; Lξ, Lp Cr]`,
    /// `R = [Dr'Qpp Dr − γ²I, Dr'Lp'; Lp Dr, R̂]`.
    pub fn substitute_reference(&self, wr: &WeightData, s: Sizes, gamma: f64) -> DareData {
        let (ng, lr, nwu) = (s.ng, s.lr, s.wu());
        let nr = wr.a.nrows();
        let (a, q, l) = (from_nalgebra(&self.a), from_nalgebra(&self.q), from_nalgebra(&self.l));
        let (a_xi, a_p) = (sub(&a, 0, 0, ng, ng), sub(&a, 0, ng, ng, lr));
        let (q_xx, q_xp) = (sub(&q, 0, 0, ng, ng), sub(&q, 0, ng, ng, lr));
        let (q_px, q_pp) = (sub(&q, ng, 0, lr, ng), sub(&q, ng, ng, lr, lr));
        let (l_xi, l_p) = (sub(&l, 0, 0, nwu, ng), sub(&l, 0, ng, nwu, lr));
        let (cr, dr) = (&wr.c, &wr.d);
        let (crt, drt) = (transpose(cr), transpose(dr));
        DareData {
            a: block(&[&[&a_xi, &(&a_p * cr)], &[&zeros(nr, ng), &wr.a]]),
            b: block(&[&[&(&a_p * dr), &from_nalgebra(&self.b)], &[&wr.b, &zeros(nr, nwu)]]),
            q: block(&[&[&q_xx, &(&q_xp * cr)], &[&(&crt * &q_px), &(&crt * &q_pp * cr)]]),
            l: block(&[&[&(&drt * &q_px), &(&drt * &q_pp * cr)], &[&l_xi, &(&l_p * cr)]]),
            r: block(&[
                &[&(&drt * &q_pp * dr - Scale(gamma * gamma) * eye(lr)), &(&drt * transpose(&l_p))],
                &[&(&l_p * dr), &from_nalgebra(&self.r)],
            ]),
        }
    }
}

/// diag(γ²I_k, 0_m).
pub fn gamma_block(k: usize, m: usize, gamma: f64) -> Matrix {
    block_diag(&[&(Scale(gamma * gamma) * eye(k)), &zeros(m, m)])
}

/// What one step leaves behind for the gain (Lemma 6.7, (6.34)–(6.35)): T̂2, T̂1 and Ŵ.
#[derive(Debug, Clone, Copy)]
pub struct StepRecord<'a> {
    /// T̂2 (ng+lr)×lr, orthonormal, (6.35).
    pub t2: DMatrixView<'a, f64>,
    /// T̂1 (ng+lr)×ng, the orthonormal complement of T̂2.
    pub t1: DMatrixView<'a, f64>,
    /// Ŵ (lw+m)×lr, (6.34).
    pub w: DMatrixView<'a, f64>,
}

/// The temporaries of one reduction step, allocated once per recursion.
#[derive(Debug, Clone)]
struct Workspace {
    /// `[Â_g, B̂_g; L̂, R̂]'` (nh+k)×(ng+k), then its QR factors.
    wide_t: Block,
    diag_wide: Vec<f64>,
    /// The kernel basis `[Z_t; Z_w]` (nh+k)×lr.
    kernel: Block,
    /// Z_t, then its QR factors.
    zt: Block,
    diag_zt: Vec<f64>,
    /// R_t and R_t⁻¹ (lr×lr).
    rt: Block,
    rt_inv: Block,
    /// [T̂2, T̂1] (nh×nh).
    qt: Block,
    /// Ŵ (k×lr).
    w: Block,
    /// V̂ = Q̂T̂2 + L̂'Ŵ, then V̂ − ½T̂2(T̂2'V̂) (nh×lr).
    v: Block,
    /// T̂2'V̂ (lr×lr).
    s: Block,
    /// T̂2' (lr×nh).
    t2t: Block,
    /// (V̂ − ½T̂2T̂2'V̂)·T̂2' (nh×nh).
    g: Block,
    /// Ĥ (nh×nh).
    h: Block,
    /// F = Â_g T̂1 (ng×ng), Ĥ_ξξ F, Ĥ_ξξ B̂_g, Q̂T̂1, Ĥ_ξξ β', and the next β'.
    f: Block,
    hf: Block,
    hb: Block,
    qt1: Block,
    hbeta: Block,
    beta_next: Block,
}

impl Workspace {
    fn new(s: Sizes) -> Self {
        let (ng, lr, k, nh) = (s.ng, s.lr, s.wu(), s.head());
        let z = Block::zeros;
        Workspace {
            wide_t: z(nh + k, ng + k),
            diag_wide: vec![0.0; ng + k],
            kernel: z(nh + k, lr),
            zt: z(nh, lr),
            diag_zt: vec![0.0; lr],
            rt: z(lr, lr),
            rt_inv: z(lr, lr),
            qt: z(nh, nh),
            w: z(k, lr),
            v: z(nh, lr),
            s: z(lr, lr),
            t2t: z(lr, nh),
            g: z(nh, nh),
            h: z(nh, nh),
            f: z(ng, ng),
            hf: z(ng, ng),
            hb: z(ng, k),
            qt1: z(nh, ng),
            hbeta: z(ng, ng),
            beta_next: z(ng, ng),
        }
    }
}

/// Entries of a head block below this times the largest entry of the same block of the
/// initial head (the plant's own scale) are set to zero. Some head entries decay
/// geometrically with j (B̂⁺ = T̂1ξ'B̂_g, like β̂g); below this they no longer change any
/// product by more than 1e-134 of its rounding error, but carried on they reach
/// subnormal numbers, on which floating-point arithmetic is many times slower (long
/// preview, N ≳ 1000).
const NEGLIGIBLE: f64 = 1e-150;

/// Sets the entries of `m` below `tiny` to zero.
fn flush_below(m: &mut Block, tiny: f64) {
    m.apply(|x| {
        if x.abs() < tiny {
            *x = 0.0;
        }
    });
}

/// `m ← (m + m')/2` for a square nalgebra block.
fn symmetrize_block(m: &mut Block) {
    let n = m.nrows();
    for j in 0..n {
        for i in j + 1..n {
            let v = 0.5 * (m[(i, j)] + m[(j, i)]);
            m[(i, j)] = v;
            m[(j, i)] = v;
        }
    }
}

/// The N-independent recursion at one γ (Lemmas 6.7, 6.10, 6.12): the head after the
/// steps taken so far, β̂g and Ψgg (6.71)–(6.72) there, and for every step the record
/// the gain needs (T̂1, T̂2, Ŵ). Extending it to a longer N continues where it stopped
/// (Algorithm 6.1, remark after step 7); memory O(N·(ng+lr)²).
#[derive(Debug, Clone)]
pub struct Recursion {
    pub sizes: Sizes,
    pub gamma: f64,
    initial: Head,
    /// [`NEGLIGIBLE`] times the largest entry of each block of the initial head (a, b,
    /// q, l, r).
    negligible: [f64; 5],
    head: Head,
    next: Head,
    /// β̂g(j)' (ng×ng); β̂g(0) = I.
    beta_t: Block,
    /// Ψgg(j) (ng×ng); Ψgg(0) = 0.
    psi: Block,
    /// Per step: [T̂2, T̂1] (nh×nh) then Ŵ (k×lr), column-major.
    records: Vec<f64>,
    len: usize,
    work: Workspace,
}

impl Recursion {
    /// The recursion started at the plant (j = 0), no steps taken yet.
    pub fn new(p: &PlantPartitions, sizes: Sizes, gamma: f64) -> Self {
        let initial = Head::initial(p, sizes, gamma);
        let ng = sizes.ng;
        let h = &initial;
        let negligible = [&h.a, &h.b, &h.q, &h.l, &h.r].map(|m| NEGLIGIBLE * m.amax());
        Recursion {
            sizes,
            gamma,
            negligible,
            head: initial.clone(),
            next: initial.clone(),
            initial,
            beta_t: Block::identity(ng, ng),
            psi: Block::zeros(ng, ng),
            records: Vec::new(),
            len: 0,
            work: Workspace::new(sizes),
        }
    }

    /// Number of steps taken.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether no step has been taken.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Brings the recursion to exactly `n` steps (N = n needs n steps): continues from
    /// the current length, or starts again when `n` is shorter.
    pub fn extend_to(&mut self, n: usize) -> std::result::Result<(), SingularStep> {
        if n < self.len {
            self.restart();
        }
        self.records.reserve((n - self.len) * self.record_len());
        while self.len < n {
            self.step()?;
        }
        Ok(())
    }

    fn restart(&mut self) {
        self.head.clone_from(&self.initial);
        self.beta_t.fill_with_identity();
        self.psi.fill(0.0);
        self.records.clear();
        self.len = 0;
    }

    fn record_len(&self) -> usize {
        let s = self.sizes;
        s.head() * s.head() + s.wu() * s.lr
    }

    /// The record of step `j` (< [`Recursion::len`]).
    pub fn record(&self, j: usize) -> StepRecord<'_> {
        let s = self.sizes;
        let (nh, lr, k) = (s.head(), s.lr, s.wu());
        let at = &self.records[j * self.record_len()..(j + 1) * self.record_len()];
        StepRecord {
            t2: DMatrixView::from_slice(&at[..nh * lr], nh, lr),
            t1: DMatrixView::from_slice(&at[nh * lr..nh * nh], nh, s.ng),
            w: DMatrixView::from_slice(&at[nh * nh..], k, lr),
        }
    }

    /// The reduced DARE (6.59) at the current length N (Theorem 6.8).
    pub fn final_dare(&self, wr: &WeightData) -> DareData {
        self.head.substitute_reference(wr, self.sizes, self.gamma)
    }

    /// β̂g(N) (6.72).
    pub fn beta_g(&self) -> Matrix {
        from_nalgebra(&self.beta_t.transpose())
    }

    /// Ψgg(N) (6.71)–(6.72).
    pub fn psi_gg(&self) -> Matrix {
        from_nalgebra(&self.psi)
    }

    /// One reduction step (Lemma 6.7): the kernel [T̂2; Ŵ] of (6.30)/(6.34)–(6.35),
    /// Ĥ (6.38), the next head (6.39)–(6.44), β̂g and Ψgg (6.71)–(6.72).
    fn step(&mut self) -> std::result::Result<(), SingularStep> {
        let s = self.sizes;
        let (ng, lr, k, nh) = (s.ng, s.lr, s.wu(), s.head());
        let (hd, w) = (&self.head, &mut self.work);
        // The kernel of [Â_g, B̂_g; L̂, R̂]: the last lr columns of the complete Q of its
        // transpose are orthogonal to its row space, whatever its rank.
        w.wide_t.view_mut((0, 0), (nh, ng)).tr_copy_from(&hd.a);
        w.wide_t.view_mut((nh, 0), (k, ng)).tr_copy_from(&hd.b);
        w.wide_t.view_mut((0, ng), (nh, k)).tr_copy_from(&hd.l);
        w.wide_t.view_mut((nh, ng), (k, k)).tr_copy_from(&hd.r);
        qr_in_place(&mut w.wide_t, &mut w.diag_wide);
        w.kernel.fill(0.0);
        for i in 0..lr {
            w.kernel[(ng + k + i, i)] = 1.0;
        }
        apply_q(&w.wide_t, &mut w.kernel);
        // Z_t = T̂2·R_t; [T̂2, T̂1] is the complete Q; Ŵ = Z_w R_t⁻¹ (6.34).
        w.zt.copy_from(&w.kernel.rows(0, nh));
        qr_in_place(&mut w.zt, &mut w.diag_zt);
        w.qt.fill_with_identity();
        apply_q(&w.zt, &mut w.qt);
        w.rt.copy_from(&w.zt.rows(0, lr));
        w.rt.fill_lower_triangle(0.0, 1);
        for (i, d) in w.diag_zt.iter().enumerate() {
            w.rt[(i, i)] = *d;
        }
        w.rt_inv.fill_with_identity();
        let invertible = w.rt.solve_upper_triangular_mut(&mut w.rt_inv);
        let conditioning = if invertible { 1.0 / w.rt_inv.norm() } else { 0.0 };
        if !(conditioning >= KERNEL_CONDITION_LIMIT) {
            return Err(SingularStep { step: self.len, conditioning });
        }
        w.w.gemm(1.0, &w.kernel.rows(nh, k), &w.rt_inv, 0.0);
        let (t2, t1) = (w.qt.columns(0, lr), w.qt.columns(lr, ng));
        // V̂ = Q̂T̂2 + L̂'Ŵ (6.37); Ĥ = UT̂2' + T̂2U' with U = V̂ − ½T̂2(T̂2'V̂) (6.38).
        w.v.gemm(1.0, &hd.q, &t2, 0.0);
        w.v.gemm_tr(1.0, &hd.l, &w.w, 1.0);
        w.s.gemm_tr(1.0, &t2, &w.v, 0.0);
        w.v.gemm(-0.5, &t2, &w.s, 1.0);
        w.t2t.tr_copy_from(&t2);
        w.g.gemm(1.0, &w.v, &w.t2t, 0.0);
        for j in 0..nh {
            for i in 0..nh {
                w.h[(i, j)] = w.g[(i, j)] + w.g[(j, i)];
            }
        }
        self.records.extend_from_slice(w.qt.as_slice());
        self.records.extend_from_slice(w.w.as_slice());
        // The next head (6.39)–(6.44) with Ât = diag(F, I), F = Â_g T̂1:
        // Â⁺ = [T̂1ξ'F, T̂1p'], B̂⁺ = T̂1ξ'B̂_g, Q̂⁺ = [T̂1'Q̂T̂1 + F'ĤξξF, F'Ĥξp; ĤpξF, Ĥpp],
        // L̂⁺ = [L̂T̂1 + B̂_g'ĤξξF, B̂_g'Ĥξp], R̂⁺ = R̂ + B̂_g'ĤξξB̂_g.
        let (t1x, t1p) = (t1.rows(0, ng), t1.rows(ng, lr));
        let (hxx, hxp, hpp) = (w.h.view((0, 0), (ng, ng)), w.h.view((0, ng), (ng, lr)), w.h.view((ng, ng), (lr, lr)));
        let nx = &mut self.next;
        w.f.gemm(1.0, &hd.a, &t1, 0.0);
        nx.a.columns_mut(0, ng).gemm_tr(1.0, &t1x, &w.f, 0.0);
        nx.a.columns_mut(ng, lr).tr_copy_from(&t1p);
        nx.b.gemm_tr(1.0, &t1x, &hd.b, 0.0);
        w.hf.gemm(1.0, &hxx, &w.f, 0.0);
        w.qt1.gemm(1.0, &hd.q, &t1, 0.0);
        let mut q_xx = nx.q.view_mut((0, 0), (ng, ng));
        q_xx.gemm_tr(1.0, &t1, &w.qt1, 0.0);
        q_xx.gemm_tr(1.0, &w.f, &w.hf, 1.0);
        nx.q.view_mut((0, ng), (ng, lr)).gemm_tr(1.0, &w.f, &hxp, 0.0);
        nx.q.view_mut((ng, 0), (lr, ng)).gemm_tr(1.0, &hxp, &w.f, 0.0);
        nx.q.view_mut((ng, ng), (lr, lr)).copy_from(&hpp);
        symmetrize_block(&mut nx.q);
        let mut l_xi = nx.l.columns_mut(0, ng);
        l_xi.gemm(1.0, &hd.l, &t1, 0.0);
        l_xi.gemm_tr(1.0, &hd.b, &w.hf, 1.0);
        nx.l.columns_mut(ng, lr).gemm_tr(1.0, &hd.b, &hxp, 0.0);
        w.hb.gemm(1.0, &hxx, &hd.b, 0.0);
        nx.r.copy_from(&hd.r);
        nx.r.gemm_tr(1.0, &hd.b, &w.hb, 1.0);
        symmetrize_block(&mut nx.r);
        for (m, tiny) in [&mut nx.a, &mut nx.b, &mut nx.q, &mut nx.l, &mut nx.r].into_iter().zip(self.negligible) {
            flush_below(m, tiny);
        }
        // Ψgg(j+1) = Ψgg(j) + β̂g Ĥξξ β̂g', β̂g(j+1) = β̂g(j) T̂1ξ (6.71)–(6.72).
        w.hbeta.gemm(1.0, &hxx, &self.beta_t, 0.0);
        self.psi.gemm_tr(1.0, &self.beta_t, &w.hbeta, 1.0);
        symmetrize_block(&mut self.psi);
        w.beta_next.gemm_tr(1.0, &t1x, &self.beta_t, 0.0);
        if w.beta_next.amax() < BETA_FLUSH {
            w.beta_next.fill(0.0);
        }
        std::mem::swap(&mut self.beta_t, &mut w.beta_next);
        std::mem::swap(&mut self.head, &mut self.next);
        self.len += 1;
        Ok(())
    }
}

/// The outer weight's realisation `(Ar, Br, Cr, Dr)`.
#[derive(Debug, Clone)]
pub struct WeightData {
    pub a: Matrix,
    pub b: Matrix,
    pub c: Matrix,
    pub d: Matrix,
}

/// The DARE data `(A, B, Q, R, L)` of order ng + nr, inputs `[η_r, w, u]`.
#[derive(Debug, Clone)]
pub struct DareData {
    pub a: Matrix,
    pub b: Matrix,
    pub q: Matrix,
    pub r: Matrix,
    pub l: Matrix,
}

impl DareData {
    /// The equation these data define.
    pub fn dare(&self) -> Dare<'_> {
        Dare { a: &self.a, b: &self.b, q: &self.q, r: &self.r, l: &self.l }
    }
}

/// The plant of the preview problem for N = 0 (no shift register; r reaches G through
/// Wr): state [x_g; x_r], inputs `[η_r, w, u]`, output z,
/// `A = [Ag, B1gr Cr; 0, Ar]`, `B = [B1gr Dr, B1gw, B2g; Br, 0, 0]`,
/// `C1 = [C1g, D11gr Cr]`, `D1 = [D11gr Dr, D11gw, D12]`.
#[derive(Debug, Clone)]
pub struct ZeroPreviewPlant {
    pub a: Matrix,
    pub b: Matrix,
    pub c1: Matrix,
    pub d1: Matrix,
}

impl ZeroPreviewPlant {
    pub fn new(p: &PlantPartitions, wr: &WeightData, s: Sizes) -> Self {
        let (ng, nr) = (s.ng, wr.a.nrows());
        let a = block(&[&[&p.ag, &(&p.b1gr * &wr.c)], &[&zeros(nr, ng), &wr.a]]);
        let b = block(&[&[&(&p.b1gr * &wr.d), &p.b1gw, &p.b2g], &[&wr.b, &zeros(nr, s.lw), &zeros(nr, s.m)]]);
        let c1 = hstack(&[&p.c1g, &(&p.d11gr * &wr.c)]);
        let d1 = hstack(&[&(&p.d11gr * &wr.d), &p.d11gw, &p.d12]);
        ZeroPreviewPlant { a, b, c1, d1 }
    }

    /// The data of the full-information DARE (6.1) of this plant at level γ:
    /// `Q = C1'C1`, `L = D1'C1`, `R = D1'D1 − diag(γ²I, 0)`.
    pub fn dare(&self, s: Sizes, gamma: f64) -> DareData {
        let q = self.c1.transpose() * &self.c1;
        let l = self.d1.transpose() * &self.c1;
        let r = self.d1.transpose() * &self.d1 - gamma_block(s.lr + s.lw, s.m, gamma);
        DareData { a: self.a.clone(), b: self.b.clone(), q, r, l }
    }
}

/// Checks that Wr's realisation is finite and square where the reduction needs it.
pub fn weight_data(wr: &crate::lti::StateSpace) -> Result<WeightData> {
    if wr.inputs() != wr.outputs() {
        return Err(Error::input("weights.Wr", "Wr is not square", "give Wr with as many inputs as outputs (lr)"));
    }
    Ok(WeightData { a: wr.a.clone(), b: wr.b.clone(), c: wr.c.clone(), d: wr.d.clone() })
}
