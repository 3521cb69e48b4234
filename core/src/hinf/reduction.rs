//! The recursive reduction of the full-information H∞ DARE (6.1) of the preview plant
//! (thesis §6.2.2, Lemmas 6.3–6.7, Theorem 6.8), on plant-sized partitions only.
//!
//! At step j the reduced DARE has the state `[h; t]`: a *head* h = [ξ; p_{j+1}] of size
//! ng + lr (ξ ∈ R^ng a combination of x_g and r(k−N) … r(k−N+j−1), p_{j+1} = r(k−N+j))
//! and a tail t = [p_{j+2}; …; p_N; x_r] that is still the untouched shift register and
//! Wr. By (6.52)–(6.55) only the head data `Â, B̂, Q̂, L̂, R̂` (the [`Head`]) differ from
//! the original plant, and they do not depend on N. Each step finds a kernel vector of
//! the extended symplectic pencil's M (Lemma 6.6, eq. 6.30) in the head, builds
//! Ĥ (6.38) and moves to the next head (6.39)–(6.44). After N steps the tail is x_r
//! alone and the DARE has order ng + nr ([`Reduction::final_dare`], (6.45)–(6.49) once).
//!
//! Our [`Head`] keeps the control and non-previewable inputs `[w, u]` only: by (6.52)
//! the previewable input η_r meets the head only at the last step (through Dr into
//! p_N), so the recursion itself is independent of N and of Wr; the final step adds the
//! η_r column.
//!
//! The kernel (6.30) is computed without inverting R̂ (which may be singular at isolated
//! γ, §7.3): its basis comes from a complete QR factorisation of the transposed
//! (ng + lw + m) × (ng + lr + lw + m) matrix `[Â_g, B̂_g; L̂, R̂]` (the p_{j+1} rows of
//! `[Â, B̂]` vanish, (6.29)), and T̂2 from a QR factorisation of its head part. By
//! Lemma 6.3 that part has full column rank whenever (6.1) has a solution; when its
//! smallest singular value is below [`KERNEL_CONDITION_LIMIT`] the step is reported as
//! singular.

use crate::error::{Error, Result};
use crate::linalg::{Matrix, block, eye, hstack, singular_values, sub, symmetrize, vstack, zeros};
use crate::preview::PlantPartitions;
use faer::Scale;

/// A reduction step is singular when the head part of the kernel basis (orthonormal
/// columns, so its singular values lie in [0, 1]) has a singular value below this: the
/// Ŵ of (6.34) would then be amplified by more than its inverse (§7.3).
pub const KERNEL_CONDITION_LIMIT: f64 = 1e-7;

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

/// The head partitions `(Â, B̂, Q̂, L̂, R̂)` of the step-j DARE data (6.52)–(6.53),
/// restricted to the inputs `[w, u]`.
#[derive(Debug, Clone)]
pub struct Head {
    /// Â (ng+lr)×(ng+lr); its last lr rows are zero.
    pub a: Matrix,
    /// B̂ (ng+lr)×(lw+m); its last lr rows are zero.
    pub b: Matrix,
    /// Q̂ (ng+lr)×(ng+lr).
    pub q: Matrix,
    /// L̂ (lw+m)×(ng+lr).
    pub l: Matrix,
    /// R̂ (lw+m)×(lw+m).
    pub r: Matrix,
}

/// The kernel of one reduction step and its update matrices (Lemma 6.7, (6.34)–(6.38)).
#[derive(Debug, Clone)]
pub struct Step {
    /// T̂1 (ng+lr)×ng, the orthonormal complement of T̂2.
    pub t1: Matrix,
    /// T̂2 (ng+lr)×lr, orthonormal, (6.35).
    pub t2: Matrix,
    /// Ŵ (lw+m)×lr, (6.34).
    pub w: Matrix,
    /// Ĥ (ng+lr)×(ng+lr), (6.38).
    pub h: Matrix,
    /// The smallest singular value of the kernel basis' head part (1 is perfect).
    pub conditioning: f64,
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
            "reduction step {} of Lemma 6.7 is singular (kernel head conditioning {:.3e} < {:.1e})",
            self.step, self.conditioning, KERNEL_CONDITION_LIMIT
        )
    }
}

/// The initial head (j = 0) from the plant partitions (Lemma 6.5): h = [x_g; r(k−N)],
/// `Â = [Ag, B1gr; 0, 0]`, `B̂ = [B1gw, B2g; 0, 0]`, `Q̂ = C'C`, `L̂ = D'C`,
/// `R̂ = D'D − diag(γ²I, 0)` with `C = [C1g, D11gr]`, `D = [D11gw, D12]`.
pub fn initial_head(p: &PlantPartitions, s: Sizes, gamma: f64) -> Head {
    let (ng, lr) = (s.ng, s.lr);
    let a = block(&[&[&p.ag, &p.b1gr], &[&zeros(lr, ng), &zeros(lr, lr)]]);
    let b = vstack(&[&hstack(&[&p.b1gw, &p.b2g]), &zeros(lr, s.wu())]);
    let c = hstack(&[&p.c1g, &p.d11gr]);
    let d = hstack(&[&p.d11gw, &p.d12]);
    let q = c.transpose() * &c;
    let l = d.transpose() * &c;
    let r = d.transpose() * &d - gamma_block(s.lw, s.m, gamma);
    Head { a, b, q, l, r }
}

/// diag(γ²I_k, 0_m).
pub fn gamma_block(k: usize, m: usize, gamma: f64) -> Matrix {
    crate::linalg::block_diag(&[&(Scale(gamma * gamma) * eye(k)), &zeros(m, m)])
}

/// E = [0; I_lr] (head × lr): where p_{j+1} sits in the head.
fn e_matrix(s: Sizes) -> Matrix {
    vstack(&[&zeros(s.ng, s.lr), &eye(s.lr)])
}

/// The kernel `[T̂2; Ŵ]` of (6.30)/(6.34), T̂1, V̂ (6.37) and Ĥ (6.38) for `head`.
pub fn kernel_step(head: &Head, s: Sizes, index: usize) -> std::result::Result<Step, SingularStep> {
    let (ng, nh, nwu) = (s.ng, s.head(), s.wu());
    // The p_{j+1} rows of [Â, B̂] are zero: keep the ng + lw + m others.
    let top = hstack(&[&sub(&head.a, 0, 0, ng, nh), &sub(&head.b, 0, 0, ng, nwu)]);
    let wide = vstack(&[&top, &hstack(&[&head.l, &head.r])]);
    let rows = wide.nrows();
    // Complete QR of wide': the last lr columns of Q are orthogonal to its range, i.e.
    // in the right kernel of `wide`, whatever its rank.
    let q = wide.transpose().to_owned().qr().compute_Q();
    let kernel = sub(&q, 0, rows, nh + nwu, s.lr);
    let (zt, zw) = (sub(&kernel, 0, 0, nh, s.lr), sub(&kernel, nh, 0, nwu, s.lr));
    let conditioning = singular_values(&zt)
        .ok()
        .and_then(|v| v.last().copied())
        .unwrap_or(0.0);
    if !(conditioning >= KERNEL_CONDITION_LIMIT) {
        return Err(SingularStep {
            step: index,
            conditioning,
        });
    }
    let qr = zt.qr();
    let qt = qr.compute_Q();
    let rt = qr.thin_R().to_owned();
    let t2 = sub(&qt, 0, 0, nh, s.lr);
    let t1 = sub(&qt, 0, s.lr, nh, ng);
    // Ŵ = Zw·Rt⁻¹ (Rt upper triangular, well conditioned by the check above).
    let rt_lu =
        crate::linalg::Lu::new(&rt, "Rt in the kernel (6.34)").map_err(|_| SingularStep {
            step: index,
            conditioning,
        })?;
    let w = rt_lu.solve_right(&zw);
    let v = &head.q * &t2 + head.l.transpose() * &w;
    let mut h = &t2 * v.transpose() * &t1 * t1.transpose() + &v * t2.transpose();
    symmetrize(&mut h);
    Ok(Step {
        t1,
        t2,
        w,
        h,
        conditioning,
    })
}

/// The next head (6.39)–(6.44): with Ât = [Â T̂1, E] and T̄1 = [T̂1, 0],
/// `Â⁺ = T̄1'Ât`, `B̂⁺ = T̄1'B̂`, `Q̂⁺ = T̄1'Q̂T̄1 + Ât'ĤÂt`, `L̂⁺ = L̂T̄1 + B̂'ĤÂt`,
/// `R̂⁺ = R̂ + B̂'ĤB̂`.
pub fn next_head(head: &Head, step: &Step, s: Sizes) -> Head {
    let at = hstack(&[&(&head.a * &step.t1), &e_matrix(s)]);
    let t1bar = hstack(&[&step.t1, &zeros(s.head(), s.lr)]);
    let hat = &step.h * &at;
    let hb = &step.h * &head.b;
    let mut q = t1bar.transpose() * &head.q * &t1bar + at.transpose() * &hat;
    let mut r = &head.r + head.b.transpose() * &hb;
    symmetrize(&mut q);
    symmetrize(&mut r);
    Head {
        a: t1bar.transpose() * &at,
        b: t1bar.transpose() * &head.b,
        q,
        l: &head.l * &t1bar + head.b.transpose() * &hat,
        r,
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

/// The last (N-th) reduction from the head of step N−1 and its kernel, (6.45)–(6.49)
/// applied once: the state becomes [ξ; x_r], p_N is driven by `Cr x_r + Dr η_r`.
/// With Âtf = [Â T̂1, E Cr], T̄1 = [T̂1, 0] and B̂f = [E Dr, B̂]:
/// `A = T̄1'Âtf + diag(0, Ar)`, `B = T̄1'B̂f + [0; Br, 0]`, `Q = T̄1'Q̂T̄1 + Âtf'ĤÂtf`,
/// `L = [0; L̂T̄1] + B̂f'ĤÂtf`, `R = diag(−γ²I, R̂) + B̂f'ĤB̂f`.
pub fn final_dare(head: &Head, step: &Step, wr: &WeightData, s: Sizes, gamma: f64) -> DareData {
    let (ng, lr, nh, nr) = (s.ng, s.lr, s.head(), wr.a.nrows());
    let e = e_matrix(s);
    let atf = hstack(&[&(&head.a * &step.t1), &(&e * &wr.c)]);
    let t1bar = hstack(&[&step.t1, &zeros(nh, nr)]);
    let bf = hstack(&[&(&e * &wr.d), &head.b]);
    let hat = &step.h * &atf;
    let a = t1bar.transpose() * &atf
        + block(&[&[&zeros(ng, ng), &zeros(ng, nr)], &[&zeros(nr, ng), &wr.a]]);
    let b = t1bar.transpose() * &bf
        + vstack(&[
            &zeros(ng, lr + s.wu()),
            &hstack(&[&wr.b, &zeros(nr, s.wu())]),
        ]);
    let mut q = t1bar.transpose() * &head.q * &t1bar + atf.transpose() * &hat;
    let l = vstack(&[&zeros(lr, ng + nr), &(&head.l * &t1bar)]) + bf.transpose() * &hat;
    let r0 = crate::linalg::block_diag(&[&(Scale(-gamma * gamma) * eye(lr)), &head.r]);
    let mut r = r0 + bf.transpose() * &step.h * &bf;
    symmetrize(&mut q);
    symmetrize(&mut r);
    DareData { a, b, q, r, l }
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
        let b = block(&[
            &[&(&p.b1gr * &wr.d), &p.b1gw, &p.b2g],
            &[&wr.b, &zeros(nr, s.lw), &zeros(nr, s.m)],
        ]);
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
        DareData {
            a: self.a.clone(),
            b: self.b.clone(),
            q,
            r,
            l,
        }
    }
}

/// The N-independent recursion at one γ (Lemma 6.7, 6.10, 6.12): for every step j the
/// head, its kernel, and the Xgg ingredients β̂g(j+1) and Ψgg(j+1).
#[derive(Debug, Clone)]
pub struct Recursion {
    pub sizes: Sizes,
    pub gamma: f64,
    /// heads[j] is the head of step j.
    pub heads: Vec<Head>,
    /// steps[j] is the kernel of step j.
    pub steps: Vec<Step>,
    /// beta_g[j] = β̂g(j) (ng×ng), (6.72); beta_g[0] = I.
    pub beta_g: Vec<Matrix>,
    /// psi_gg[j] = Ψgg(j) (ng×ng), (6.71)–(6.72); psi_gg[0] = 0.
    pub psi_gg: Vec<Matrix>,
}

impl Recursion {
    /// The recursion started at the plant (j = 0), no steps taken yet.
    pub fn new(p: &PlantPartitions, sizes: Sizes, gamma: f64) -> Self {
        let ng = sizes.ng;
        Recursion {
            sizes,
            gamma,
            heads: vec![initial_head(p, sizes, gamma)],
            steps: Vec::new(),
            beta_g: vec![eye(ng)],
            psi_gg: vec![zeros(ng, ng)],
        }
    }

    /// Number of steps taken.
    pub fn len(&self) -> usize {
        self.steps.len()
    }

    /// Whether no step has been taken.
    pub fn is_empty(&self) -> bool {
        self.steps.is_empty()
    }

    /// Extends the recursion to at least `n` steps (N = n needs n steps).
    pub fn extend_to(&mut self, n: usize) -> std::result::Result<(), SingularStep> {
        let s = self.sizes;
        while self.steps.len() < n {
            let j = self.steps.len();
            let head = &self.heads[j];
            let step = kernel_step(head, s, j)?;
            let next = next_head(head, &step, s);
            let bg = &self.beta_g[j];
            let h11 = sub(&step.h, 0, 0, s.ng, s.ng);
            let mut psi = &self.psi_gg[j] + bg * &h11 * bg.transpose();
            symmetrize(&mut psi);
            let t11 = sub(&step.t1, 0, 0, s.ng, s.ng);
            self.beta_g.push(bg * &t11);
            self.psi_gg.push(psi);
            self.steps.push(step);
            self.heads.push(next);
        }
        Ok(())
    }
}

/// Checks that Wr's realisation is finite and square where the reduction needs it.
pub fn weight_data(wr: &crate::lti::StateSpace) -> Result<WeightData> {
    if wr.inputs() != wr.outputs() {
        return Err(Error::input(
            "weights.Wr",
            "Wr is not square",
            "give Wr with as many inputs as outputs (lr)",
        ));
    }
    Ok(WeightData {
        a: wr.a.clone(),
        b: wr.b.clone(),
        c: wr.c.clone(),
        d: wr.d.clone(),
    })
}
