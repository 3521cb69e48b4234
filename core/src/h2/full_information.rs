//! The efficient full-information H2 preview controller (thesis §4.2.2): Lemma 4.1
//! (decomposition of the DARE (4.4)), Lemma 4.2 (the Stein equation (4.20) by the sum
//! (4.21)) and Corollary 4.3 (the gains (4.26)–(4.29)).

use super::OuterWeight;
use super::sylvester::solve_stein_sylvester;
use super::trace;
use crate::error::Result;
use crate::linalg::{Lu, Matrix, hstack, transpose, zeros};
use crate::preview::PlantPartitions;
use crate::riccati::{Dare, SolutionReport};

/// The plant-sized part of the full-information solution, independent of N and Wr
/// (Lemma 4.1 and Remark 4.6).
#[derive(Debug, Clone)]
pub struct ControlRiccati {
    /// Xgg, the stabilising solution of the ng-sized DARE (4.8).
    pub xgg: Matrix,
    /// R̄ = B2g'XggB2g + D12'D12, eq. (4.10).
    pub r_bar: Matrix,
    /// F2g = −R̄⁻¹(B2g'XggAg + D12'C1g), eq. (4.9).
    pub f2g: Matrix,
    /// Acg = Ag + B2g F2g, eq. (4.14).
    pub acg: Matrix,
    /// S = A'cg Xgg B1gr + (C1g + D12 F2g)' D11gr, eq. (4.13) (ng × lr).
    pub s: Matrix,
    /// F2p,0 = −R̄⁻¹(B2g'XggB1gr + D12'D11gr), eq. (4.47): the gain on r(k − N).
    pub f2p0: Matrix,
    /// F0w = −R̄⁻¹(B2g'XggB1gw + D12'D11gw), eq. (4.29).
    pub f0w: Matrix,
    /// R̄⁻¹B2g' (m × ng), the factor shared by every shift-register gain.
    pub r_bar_inv_b2gt: Matrix,
    /// The solution's diagnostics and condition estimate.
    pub report: SolutionReport,
}

impl ControlRiccati {
    /// Solves the ng-sized control DARE (4.8) and forms the N-independent quantities.
    pub fn solve(p: &PlantPartitions) -> Result<Self> {
        let q = transpose(&p.c1g) * &p.c1g;
        let r = transpose(&p.d12) * &p.d12;
        let l = transpose(&p.d12) * &p.c1g;
        let dare = Dare { a: &p.ag, b: &p.b2g, q: &q, r: &r, l: &l };
        let sol = dare.solve(
            "H2 control DARE (4.8) of the plant G (it needs (A1g) (Ag, B2g) stabilisable and (A3g) no zeros from u to z on the unit circle)",
        )?;
        let report = dare.report("H2 control DARE (4.8)", &sol);
        let r_bar_lu = Lu::new(&sol.r_bar, "R̄ = D12'D12 + B2g'XggB2g (4.10)")?;
        let f2g = -sol.gain;
        let acg = sol.closed_loop;
        let xgg = sol.x;
        let closed_c1 = &p.c1g + &p.d12 * &f2g;
        let s = transpose(&acg) * &xgg * &p.b1gr + transpose(&closed_c1) * &p.d11gr;
        let b2gt = transpose(&p.b2g);
        let f2p0 = -r_bar_lu.solve(&(&b2gt * &xgg * &p.b1gr + transpose(&p.d12) * &p.d11gr));
        let f0w = -r_bar_lu.solve(&(&b2gt * &xgg * &p.b1gw + transpose(&p.d12) * &p.d11gw));
        let r_bar_inv_b2gt = r_bar_lu.solve(&b2gt);
        Ok(ControlRiccati { xgg, r_bar: sol.r_bar, f2g, acg, s, f2p0, f0w, r_bar_inv_b2gt, report })
    }

    /// γ²wc = Tr{(D11gw + D12F0w)'(D11gw + D12F0w) + (B1gw + B2gF0w)'Xgg(B1gw + B2gF0w)}:
    /// the full-information cost of w (§4.5), independent of N.
    pub fn w_cost_full_information(&self, p: &PlantPartitions) -> f64 {
        let d = &p.d11gw + &p.d12 * &self.f0w;
        let b = &p.b1gw + &p.b2g * &self.f0w;
        trace(&(transpose(&d) * &d)) + trace(&(transpose(&b) * &self.xgg * &b))
    }
}

/// The full-information H2-optimal preview gains for one N (Corollary 4.3); the control
/// is u = F2g x_g + F2p x_p + F2r x_r + F0r η_r + F0w w (Remark 4.5).
#[derive(Debug, Clone)]
pub struct FullInformation {
    /// The preview length N.
    pub preview: usize,
    /// F2g (m × ng), eq. (4.9).
    pub f2g: Matrix,
    /// F2p (m × N·lr), eq. (4.26): block j multiplies r(k − N + j).
    pub f2p: Matrix,
    /// F2r (m × nr), eq. (4.27).
    pub f2r: Matrix,
    /// F0r (m × lr), eq. (4.28).
    pub f0r: Matrix,
    /// F0w (m × lw), eq. (4.29).
    pub f0w: Matrix,
    /// Xgr (ng × nr), the solution of (4.22).
    pub xgr: Matrix,
}

impl FullInformation {
    /// Corollary 4.3 for preview length `n`. One pass over the sum (4.21): the block
    /// columns A'cg^j S of Xgp are generated and used at once, never stored. For N = 0
    /// there is no shift register and the same formulas hold with A'cg^(N−1) S replaced
    /// by the zero-preview term (r reaches G directly).
    pub fn new(ctl: &ControlRiccati, p: &PlantPartitions, wr: &OuterWeight, n: usize) -> Result<Self> {
        let lr = p.b1gr.ncols();
        let m = p.b2g.ncols();
        let acg_t = transpose(&ctl.acg);
        let mut f2p = zeros(m, n * lr);
        // `k_last` is R̄⁻¹ times the coefficient of the newest delayed sample, i.e.
        // −F2p,N: −F2p,0 for N = 0, R̄⁻¹B2g'A'cg^(N−1)S otherwise; `s_next` is A'cg^N S.
        let mut s_j = ctl.s.clone();
        let mut k_last = -&ctl.f2p0;
        if n > 0 {
            f2p.as_mut().submatrix_mut(0, 0, m, lr).copy_from(ctl.f2p0.as_ref());
            for j in 1..n {
                // Remark 4.5: F2p,j = −R̄⁻¹B2g'A'cg^(j−1)S.
                let f = -(&ctl.r_bar_inv_b2gt * &s_j);
                f2p.as_mut().submatrix_mut(0, j * lr, m, lr).copy_from(f.as_ref());
                s_j = &acg_t * &s_j;
            }
            k_last = &ctl.r_bar_inv_b2gt * &s_j;
            s_j = &acg_t * &s_j;
        }
        // (4.22): Xgr = A'cg^N S Cr + A'cg Xgr Ar.
        let xgr = solve_stein_sylvester(&acg_t, &wr.ar, &(&s_j * &wr.cr), "Stein equation (4.22) for Xgr")?;
        let g_xgr = &ctl.r_bar_inv_b2gt * &xgr;
        // (4.27) and (4.28).
        let f2r = -(&k_last * &wr.cr + &g_xgr * &wr.ar);
        let f0r = -(&k_last * &wr.dr + &g_xgr * &wr.br);
        Ok(FullInformation { preview: n, f2g: ctl.f2g.clone(), f2p, f2r, f0r, f0w: ctl.f0w.clone(), xgr })
    }

    /// The gain [F2g, F2p, F2r, F0r, F0w] acting on [x_g; x_p; x_r; η_r; w] (eq. 4.7).
    pub fn gain(&self) -> Matrix {
        hstack(&[&self.f2g, &self.f2p, &self.f2r, &self.f0r, &self.f0w])
    }
}
