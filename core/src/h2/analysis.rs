//! The reduction in H2 norm due to preview (thesis §4.5): the optimal cost as a function
//! of N from one pass of the sum (4.48), its zero-preview value (Appendix A.3), its limit
//! N → ∞ from the ng-sized Lyapunov equation for Γ, and γ%,imp of (4.49) with the
//! radical the printed formula lost (docs/formulation.md).
//!
//! The thesis derives (4.48) for Wr = I and notes (Fig. 4.3) that a dynamic Wr may be
//! absorbed into G without changing the achievable norm. Absorbing it gives the
//! (ng + nr)-state plant Ĝ whose control DARE has Xgg in its top-left block; the
//! preview terms of (4.48) for Ĝ then only involve the top ng rows of its S, which are
//! Ŝ = S Dr + A'cg Xgr⁽⁰⁾ Br with Xgr⁽⁰⁾ the N = 0 solution of (4.22). Everything stays
//! ng-sized apart from one nr-sized Stein equation for the zero-preview cost.

use super::full_information::{ControlRiccati, FullInformation};
use super::{OuterWeight, trace};
use crate::error::Result;
use crate::linalg::{Matrix, transpose};
use crate::preview::PlantPartitions;
use crate::riccati::solve_stein;

/// The cost analysis of §4.5 for one problem, valid for every N.
#[derive(Debug, Clone)]
pub struct PreviewAnalysis {
    /// ‖Tw→z‖²₂ of the optimal closed loop (independent of N, Corollary 4.11).
    pub w_cost: f64,
    /// ‖Tη→z‖²₂ at N = 0 (the "zero preview" term of (4.48), Appendix A.3).
    pub zero_preview_cost: f64,
    /// Tr{Ŝ'ΓŜ}: the largest reduction of ‖Tη→z‖²₂ any preview length achieves.
    pub max_reduction: f64,
    /// Γ = Acg Γ A'cg + B2g R̄⁻¹ B2g'.
    pub gamma: Matrix,
    /// Ŝ (ng × lr); equal to S when Wr = I.
    pub s_hat: Matrix,
    /// The problem's unit of η_r ([`crate::preview::PreviewProblem::eta_unit`]): the
    /// costs of η_r above are in it, and the design's are `eta_unit`² times them.
    pub eta_unit: f64,
    acg_t: Matrix,
    b2g_rinv_b2gt: Matrix,
}

impl PreviewAnalysis {
    /// Builds the analysis from the plant-sized solution; `w_cost` is ‖Tw→z‖²₂ of the
    /// chosen information structure (γ²wc, plus γ²wf for output feedback), and
    /// `eta_unit` the problem's unit of η_r.
    pub fn new(
        ctl: &ControlRiccati,
        p: &PlantPartitions,
        wr: &OuterWeight,
        w_cost: f64,
        eta_unit: f64,
    ) -> Result<Self> {
        let zero = FullInformation::new(ctl, p, wr, 0)?;
        let acg_t = transpose(&ctl.acg);
        let s_hat = &ctl.s * &wr.dr + &acg_t * &zero.xgr * &wr.br;
        let b2g_rinv_b2gt = &p.b2g * &ctl.r_bar_inv_b2gt;
        let gamma = solve_stein(&acg_t, &b2g_rinv_b2gt, "Lyapunov equation for Γ (§4.5)")?.x;
        let max_reduction = trace(&(transpose(&s_hat) * &gamma * &s_hat));
        let zero_preview_cost = zero_preview_cost(ctl, p, wr, &zero)?;
        Ok(PreviewAnalysis { w_cost, zero_preview_cost, max_reduction, gamma, s_hat, eta_unit, acg_t, b2g_rinv_b2gt })
    }

    /// The terms d_j = Tr{Ŝ'Acg^j B2g R̄⁻¹ B2g' A'cg^j Ŝ} of (4.48) for j = 0 … n − 1,
    /// in one pass.
    pub fn reductions(&self, n: usize) -> Vec<f64> {
        let mut s_j = self.s_hat.clone();
        let mut out = Vec::with_capacity(n);
        for j in 0..n {
            out.push(trace(&(transpose(&s_j) * &self.b2g_rinv_b2gt * &s_j)));
            if j + 1 < n {
                s_j = &self.acg_t * &s_j;
            }
        }
        out
    }

    /// ‖Tη→z‖²₂ for preview length n, eq. (4.48), in the problem's unit of η_r.
    pub fn eta_cost(&self, n: usize) -> f64 {
        self.zero_preview_cost - self.reductions(n).iter().sum::<f64>()
    }

    /// The optimal closed-loop norm ‖T[η_r; w]→z‖₂ for preview length n.
    pub fn norm(&self, n: usize) -> f64 {
        self.total(self.eta_cost(n))
    }

    /// The optimal norm without preview (N = 0).
    pub fn zero_preview_norm(&self) -> f64 {
        self.total(self.zero_preview_cost)
    }

    /// The limit of the optimal norm as N → ∞.
    pub fn infinite_preview_norm(&self) -> f64 {
        if self.eta_unit == 1.0 {
            (self.w_cost + self.zero_preview_cost - self.max_reduction).max(0.0).sqrt()
        } else {
            self.total(self.zero_preview_cost - self.max_reduction)
        }
    }

    /// √(‖Tw→z‖²₂ + eta_unit²·`eta_cost`): the design's norm from an η_r cost in the
    /// problem's unit. The H2 cost separates (r is measured, so the optimal controller
    /// does not depend on Wr's size) and the w part is the same in every unit; in a unit
    /// other than 1 the sum is taken as a hypotenuse, which neither overflows nor
    /// underflows before the norm itself does.
    fn total(&self, eta_cost: f64) -> f64 {
        if self.eta_unit == 1.0 {
            (self.w_cost + eta_cost).max(0.0).sqrt()
        } else {
            (self.eta_unit * eta_cost.max(0.0).sqrt()).hypot(self.w_cost.max(0.0).sqrt())
        }
    }

    /// γ%,imp = 100·√(Σ_{j<n} d_j / Tr{Ŝ'ΓŜ}) (eq. 4.49 with the radical, docs/formulation.md):
    /// the percentage of the possible improvement that preview length n achieves. When
    /// preview cannot reduce the cost at all (Tr{Ŝ'ΓŜ} = 0) every n achieves 100 %.
    pub fn gamma_imp_percent(&self, n: usize) -> f64 {
        self.percent(self.reductions(n).iter().sum())
    }

    /// γ%,imp for every n = 0 … n_max, from one pass of the sums.
    pub fn gamma_imp_curve(&self, n_max: usize) -> Vec<f64> {
        let mut acc = 0.0;
        let mut out = vec![self.percent(0.0)];
        for d in self.reductions(n_max) {
            acc += d;
            out.push(self.percent(acc));
        }
        out
    }

    /// The smallest N whose γ%,imp reaches `target_percent`, searching N ≤ `max_preview`
    /// in one pass of the sums (no re-synthesis per N); `None` when no N up to
    /// `max_preview` reaches it.
    pub fn smallest_preview(&self, target_percent: f64, max_preview: usize) -> Option<usize> {
        if self.percent(0.0) >= target_percent {
            return Some(0);
        }
        let mut s_j = self.s_hat.clone();
        let mut acc = 0.0;
        for n in 1..=max_preview {
            acc += trace(&(transpose(&s_j) * &self.b2g_rinv_b2gt * &s_j));
            if self.percent(acc) >= target_percent {
                return Some(n);
            }
            s_j = &self.acg_t * &s_j;
        }
        None
    }

    fn percent(&self, reduction: f64) -> f64 {
        // The costs in the problem's unit of η_r, where the reductions are.
        let scale = self.zero_preview_cost.abs() + self.w_cost.abs() / self.eta_unit / self.eta_unit;
        if self.max_reduction <= 1e-14 * scale {
            100.0
        } else {
            100.0 * (reduction / self.max_reduction).clamp(0.0, 1.0).sqrt() + 0.0
        }
    }
}

/// ‖Tη→z‖²₂ at N = 0 (Appendix A.3, generalised to a dynamic Wr): Tr{B̂'X̂B̂ + D̂'D̂ −
/// F0r'R̄F0r} for Ĝ = G·diag(Wr, I, I), whose DARE solution X̂ = [Xgg, Xgr; Xgr', Xrr] has
/// Xgr from (4.22) and Xrr from the Lyapunov equation (4.12) with Q of (4.17), all at
/// N = 0 (where Ad = Ar and Cd1 = Cr).
fn zero_preview_cost(
    ctl: &ControlRiccati,
    p: &PlantPartitions,
    wr: &OuterWeight,
    zero: &FullInformation,
) -> Result<f64> {
    let b_cr = &p.b1gr * &wr.cr;
    let d_cr = &p.d11gr * &wr.cr;
    let xgr_ar = &zero.xgr * &wr.ar;
    let cross = transpose(&b_cr) * &xgr_ar;
    let q = transpose(&b_cr) * &ctl.xgg * &b_cr + &cross + transpose(&cross) + transpose(&d_cr) * &d_cr
        - transpose(&zero.f2r) * &ctl.r_bar * &zero.f2r;
    let xrr = solve_stein(&wr.ar, &q, "Lyapunov equation (4.12) for Xrr at N = 0")?.x;
    let b_dr = &p.b1gr * &wr.dr;
    let d_dr = &p.d11gr * &wr.dr;
    let cross_b = transpose(&b_dr) * &zero.xgr * &wr.br;
    let bxb = transpose(&b_dr) * &ctl.xgg * &b_dr + &cross_b + transpose(&cross_b) + transpose(&wr.br) * &xrr * &wr.br;
    Ok(trace(&bxb) + trace(&(transpose(&d_dr) * &d_dr)) - trace(&(transpose(&zero.f0r) * &ctl.r_bar * &zero.f0r)))
}
