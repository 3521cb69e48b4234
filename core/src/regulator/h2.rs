//! H2-optimal generalised regulators: full information (thesis §4.2.1) and output
//! feedback (thesis §4.3.1), after Zhou, Doyle & Glover (1996), discrete time.

use super::assumptions::{FULL_INFORMATION_ASSUMPTIONS, OUTPUT_FEEDBACK_ASSUMPTIONS, check_balanced_assumptions};
use super::connect::absorb_d22;
use super::{FullInformationGain, GeneralisedPlant, estimator_in_original};
use crate::error::{Error, Result};
use crate::linalg::balance::{congruence_down, congruence_up, unscale_rows};
use crate::linalg::{Lu, Matrix, transpose};
use crate::lti::StateSpace;
use crate::riccati::{Dare, SolutionReport};

/// The name of the control DARE (4.4) in errors and reports.
const H2_CONTROL_DARE: &str = "H2 control DARE (4.4)";
/// The name of the estimation DARE (4.32) in errors and reports.
const H2_ESTIMATION_DARE: &str = "H2 estimation DARE (4.32)";

/// The H2-optimal full-information controller of thesis §4.2.1.
#[derive(Debug, Clone)]
pub struct H2FullInformation {
    /// u = F2 x + F0 w: F2 of eq. (4.2) and F0 of eq. (4.7).
    pub gain: FullInformationGain,
    /// The stabilising solution X ≥ 0 of the control DARE (4.4).
    pub x: Matrix,
    /// R̄ = D12'D12 + B2'XB2, eq. (4.1).
    pub r_bar: Matrix,
    /// The optimal ‖Fl(P_FI, K_FI)‖₂ (§4.2.1, after eq. (4.7)).
    pub norm: f64,
    /// The control DARE's diagnostics and condition estimate (on the balanced plant).
    pub riccati: SolutionReport,
}

/// The H2-optimal full-information controller (thesis §4.2.1) for the FI variant of
/// `p` (only A, B1, B2, C1, D11, D12 are used). Checks (A1)–(A3).
///
/// X solves the control DARE (4.4), `X = D(A, B2, C1'C1, D12'D12, D12'C1; X)`, i.e.
/// `X = A'XA − F2'R̄F2 + C1'C1` with R̄ = D12'D12 + B2'XB2 (4.1) and
/// F2 = −R̄⁻¹(B2'XA + D12'C1) (4.2). The feedthrough gain F0 = −R̄⁻¹(B2'XB1 + D12'D11)
/// (4.7) minimises the w-to-z cost one step ahead, and the optimal norm is
/// `‖Fl(P_FI, K_FI)‖₂² = Tr{(D11 + D12F0)'(D11 + D12F0) + (B1 + B2F0)'X(B1 + B2F0)}`.
pub fn h2_full_information(p: &GeneralisedPlant) -> Result<H2FullInformation> {
    let (balanced, d) = p.balanced();
    check_balanced_assumptions(&balanced, &FULL_INFORMATION_ASSUMPTIONS)?;
    Ok(full_information_unchecked(&balanced)?.in_original(&d))
}

impl H2FullInformation {
    /// The design for the balanced coordinates of [`GeneralisedPlant::balanced`]
    /// (scaling `d`) as one for P's own: F_x·D⁻¹ and D⁻¹XD⁻¹ (R̄ and the norm do not
    /// change).
    fn in_original(self, d: &[f64]) -> Self {
        H2FullInformation { gain: self.gain.in_original(d), x: congruence_down(&self.x, d), ..self }
    }
}

/// [`h2_full_information`] once the assumptions are known to hold.
fn full_information_unchecked(p: &GeneralisedPlant) -> Result<H2FullInformation> {
    let (a, b1, b2, c1, d11, d12) = (p.a(), p.b1(), p.b2(), p.c1(), p.d11(), p.d12());
    let q = c1.transpose() * &c1;
    let r = d12.transpose() * &d12;
    let l = d12.transpose() * &c1;
    let dare = Dare { a: &a, b: &b2, q: &q, r: &r, l: &l };
    let sol = dare.solve(H2_CONTROL_DARE)?;
    let riccati = dare.report(H2_CONTROL_DARE, &sol);
    let fx = -&sol.gain;
    let r_bar_lu = Lu::new(&sol.r_bar, "R̄ = D12'D12 + B2'XB2 (4.1)")?;
    let fw = -r_bar_lu.solve(&(b2.transpose() * &sol.x * &b1 + d12.transpose() * &d11));
    let dz = &d11 + &d12 * &fw;
    let bw = &b1 + &b2 * &fw;
    let norm_sq = trace(&(dz.transpose() * &dz)) + trace(&(bw.transpose() * &sol.x * &bw));
    Ok(H2FullInformation {
        gain: FullInformationGain { fx, fw },
        x: sol.x,
        r_bar: sol.r_bar,
        norm: non_negative_sqrt(norm_sq, "H2 full-information norm")?,
        riccati,
    })
}

/// The H2-optimal output-feedback controller of thesis §4.3.1.
#[derive(Debug, Clone)]
pub struct H2OutputFeedback {
    /// K mapping y → u with u = K y (closed loop Fl(P, K)), eqs. (4.33)–(4.37), with D22
    /// restored when it is non-zero.
    pub controller: StateSpace,
    /// The full-information part (F2, F0, X).
    pub full_information: H2FullInformation,
    /// The stabilising solution Y ≥ 0 of the estimation DARE (4.32).
    pub y: Matrix,
    /// L2 = −(AYC2' + B1D21')S̄⁻¹.
    pub l2: Matrix,
    /// L0 = (F2YC2' + F0D21')S̄⁻¹.
    pub l0: Matrix,
    /// The optimal ‖Fl(P, K)‖₂ (§4.3.1, after eq. (4.37)).
    pub norm: f64,
    /// The estimation DARE's diagnostics and condition estimate (on the balanced plant).
    pub estimation_riccati: SolutionReport,
}

/// The H2-optimal output-feedback controller (thesis §4.3.1, Zhou et al. 1996). Checks
/// (A1)–(A6).
///
/// Y solves the estimation DARE (4.32), `Y = AYA' − L2 S̄ L2' + B1B1'` with
/// S̄ = D21D21' + C2YC2' and L2 = −(AYC2' + B1D21')S̄⁻¹: the dual DARE
/// `D(A', C2', B1B1', D21D21', D21B1'; Y)`, whose gain is −L2'. With
/// L0 = (F2YC2' + F0D21')S̄⁻¹ the controller for D22 = 0 is (4.34)–(4.37):
/// `A_K = A + B2F2 + L2C2 − B2L0C2`, `B_K = −(L2 − B2L0)`, `C_K = F2 − L0C2`,
/// `D_K = L0`; a non-zero D22 is restored by the loop transformation
/// K = K0(I + D22 K0)⁻¹ (the closed loop, and so the norm, is unchanged). The optimal norm is
/// `‖Fl(P, K)‖₂² = ‖Fl(P_FI, K_FI)‖₂² + Tr{R̄[(L0D21 − F0)(L0D21 − F0)' + (L0C2 − F2)Y(L0C2 − F2)']}`.
pub fn h2_output_feedback(p: &GeneralisedPlant) -> Result<H2OutputFeedback> {
    let (balanced, d) = p.balanced();
    check_balanced_assumptions(&balanced, &OUTPUT_FEEDBACK_ASSUMPTIONS)?;
    Ok(output_feedback_unchecked(&balanced)?.in_original(&d))
}

impl H2OutputFeedback {
    /// The design for the balanced coordinates of [`GeneralisedPlant::balanced`]
    /// (scaling `d`) as one for P's own: the controller's estimate of x̃ becomes one of
    /// x, Y = DỸD and L2 = D·L̃2 (L0 and the norm do not change).
    fn in_original(self, d: &[f64]) -> Self {
        H2OutputFeedback {
            controller: estimator_in_original(self.controller, d),
            full_information: self.full_information.in_original(d),
            y: congruence_up(&self.y, d),
            l2: unscale_rows(&self.l2, d),
            ..self
        }
    }
}

/// [`h2_output_feedback`] once the assumptions are known to hold.
fn output_feedback_unchecked(p: &GeneralisedPlant) -> Result<H2OutputFeedback> {
    let fi = full_information_unchecked(p)?;
    let (a, b1, b2, c2, d21) = (p.a(), p.b1(), p.b2(), p.c2(), p.d21());
    let (at, c2t) = (transpose(&a), transpose(&c2));
    let q = &b1 * b1.transpose();
    let r = &d21 * d21.transpose();
    let l = &d21 * b1.transpose();
    let dare = Dare { a: &at, b: &c2t, q: &q, r: &r, l: &l };
    let est = dare.solve(H2_ESTIMATION_DARE)?;
    let estimation_riccati = dare.report(H2_ESTIMATION_DARE, &est);
    let y = est.x;
    let l2 = -transpose(&est.gain);
    let (f2, f0) = (&fi.gain.fx, &fi.gain.fw);
    let s_bar = Lu::new(&est.r_bar, "S̄ = D21D21' + C2YC2' (4.32)")?;
    let l0 = s_bar.solve_right(&(f2 * &y * &c2t + f0 * d21.transpose()));
    let ak = &a + &b2 * f2 + &l2 * &c2 - &b2 * &l0 * &c2;
    let bk = -(&l2 - &b2 * &l0);
    let ck = f2 - &l0 * &c2;
    let k0 = StateSpace::named("H2 controller", ak, bk, ck, l0.clone(), p.domain())?;
    let controller = absorb_d22(k0, &p.d22())?;
    let e0 = &l0 * &d21 - f0;
    let e2 = &l0 * &c2 - f2;
    let extra = trace(&(&fi.r_bar * (&e0 * e0.transpose() + &e2 * &y * e2.transpose())));
    let norm = non_negative_sqrt(fi.norm * fi.norm + extra, "H2 output-feedback norm")?;
    Ok(H2OutputFeedback { controller, full_information: fi, y, l2, l0, norm, estimation_riccati })
}

/// The trace of a square matrix.
fn trace(m: &Matrix) -> f64 {
    (0..m.nrows()).map(|i| m[(i, i)]).sum()
}

/// √v for a squared norm that rounding may have pushed slightly below zero.
fn non_negative_sqrt(v: f64, what: &str) -> Result<f64> {
    if !v.is_finite() {
        return Err(Error::numerical(what, format!("the squared norm is {v}")));
    }
    Ok(v.max(0.0).sqrt())
}
