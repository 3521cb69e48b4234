//! The efficient output-feedback H2 preview controller (thesis §4.3.2–4.3.3) and the
//! feedforward controller (§4.4).
//!
//! Lemma 4.8: the estimation DARE (4.32) of the augmented plant has the solution
//! Y = diag(Yg, 0) with Yg from the ng-sized DARE (4.38), because the controller knows
//! the shift register and reconstructs η_r and x_r exactly through Wr⁻¹. With no
//! measurement y (feedforward, Lemma 4.12) the same holds with Yg the open-loop state
//! covariance of w, which exists when Ag is stable; the estimator gains L2g and L0y are
//! then empty and the controller runs a copy of G.

use super::controller::PreviewController;
use super::full_information::{ControlRiccati, FullInformation};
use super::{OuterWeight, trace};
use crate::error::{Assumption, Error, Result};
use crate::linalg::{Lu, Matrix, spectral_radius, transpose, zeros};
use crate::lti::TimeDomain;
use crate::preview::PlantPartitions;
use crate::riccati::{Dare, solve_stein};

/// The plant-sized estimator of Lemma 4.8.
#[derive(Debug, Clone)]
pub struct Estimator {
    /// Yg, the stabilising solution of (4.38) (open-loop covariance when q = 0).
    pub yg: Matrix,
    /// S̄g = D21gw D21gw' + C2g Yg C2g' (q × q).
    pub s_bar_g: Matrix,
    /// L2g = −(Ag Yg C2g' + B1gw D21gw') S̄g⁻¹ (ng × q).
    pub l2g: Matrix,
}

impl Estimator {
    /// Solves the estimation problem of G: the DARE (4.38) when there is a measurement,
    /// the Lyapunov equation Yg = Ag Yg Ag' + B1gw B1gw' when there is none (§4.4).
    pub fn solve(p: &PlantPartitions) -> Result<Self> {
        let (ng, q) = (p.ag.nrows(), p.c2g.nrows());
        let bbt = &p.b1gw * transpose(&p.b1gw);
        if q == 0 {
            let rho = spectral_radius(&p.ag)?;
            if rho >= 1.0 {
                return Err(Error::Assumption {
                    assumption: Assumption::A4,
                    detail: format!(
                        "with no measurement y (feedforward, Lemma 4.12) the plant G must be stable, but it has a pole of modulus {rho:.6}"
                    ),
                });
            }
            let yg = solve_stein(&transpose(&p.ag), &bbt, "open-loop covariance of w (feedforward, §4.4)")?.x;
            return Ok(Estimator { yg, s_bar_g: zeros(0, 0), l2g: zeros(ng, 0) });
        }
        let d21t = transpose(&p.d21gw);
        let (at, ct) = (transpose(&p.ag), transpose(&p.c2g));
        let r = &p.d21gw * &d21t;
        let l = &p.d21gw * transpose(&p.b1gw);
        let dare = Dare { a: &at, b: &ct, q: &bbt, r: &r, l: &l };
        let sol = dare.solve(
            "H2 estimation DARE (4.38) of the plant G (it needs (A4g) (Ag, C2g) detectable and (A6g) no zeros from w to y on the unit circle)",
        )?;
        Ok(Estimator { yg: sol.x, s_bar_g: sol.r_bar, l2g: -transpose(&sol.gain) })
    }
}

/// The output-feedback (or, with q = 0, feedforward) H2-optimal preview design.
#[derive(Debug, Clone)]
pub struct OutputFeedback {
    pub estimator: Estimator,
    /// L0y = (F2g Yg C2g' + F0w D21gw') S̄g⁻¹ (Lemma 4.9).
    pub l0y: Matrix,
    /// The low-order controller K̄ of (4.42).
    pub controller: PreviewController,
}

impl OutputFeedback {
    /// Lemma 4.8 and Lemma 4.9 from the full-information gains.
    pub fn new(fi: &FullInformation, p: &PlantPartitions, wr: &OuterWeight, domain: TimeDomain) -> Result<Self> {
        Self::with_estimator(fi, Estimator::solve(p)?, p, wr, domain)
    }

    /// Lemma 4.9 with the estimator of Lemma 4.8 already solved (it does not depend on N).
    pub fn with_estimator(
        fi: &FullInformation,
        estimator: Estimator,
        p: &PlantPartitions,
        wr: &OuterWeight,
        domain: TimeDomain,
    ) -> Result<Self> {
        let l0y = l0y(&fi.f2g, &fi.f0w, &estimator, p)?;
        let controller = PreviewController::new(fi, &estimator, &l0y, p, wr, domain)?;
        Ok(OutputFeedback { estimator, l0y, controller })
    }

    /// γ²wf of [`OutputFeedback::estimation_cost`] from the estimator alone (F2g and F0w
    /// do not depend on N).
    pub fn estimation_cost_of(est: &Estimator, ctl: &ControlRiccati, p: &PlantPartitions) -> Result<f64> {
        let l0y = l0y(&ctl.f2g, &ctl.f0w, est, p)?;
        Ok(estimation_cost(&l0y, est, ctl, p))
    }

    /// γ²wf = Tr{R̄[(L0y D21gw − F0w)(L0y D21gw − F0w)' + (L0y C2g − F2g) Yg (L0y C2g −
    /// F2g)']} (§4.5): the cost of not measuring w, added to the full-information cost.
    pub fn estimation_cost(&self, ctl: &ControlRiccati, p: &PlantPartitions) -> f64 {
        estimation_cost(&self.l0y, &self.estimator, ctl, p)
    }
}

/// L0y = (F2g Yg C2g' + F0w D21gw') S̄g⁻¹ (Lemma 4.9); empty without a measurement.
fn l0y(f2g: &Matrix, f0w: &Matrix, est: &Estimator, p: &PlantPartitions) -> Result<Matrix> {
    if p.c2g.nrows() == 0 {
        return Ok(zeros(p.b2g.ncols(), 0));
    }
    let rhs = f2g * &est.yg * transpose(&p.c2g) + f0w * transpose(&p.d21gw);
    Ok(Lu::new(&est.s_bar_g, "S̄g = D21gw D21gw' + C2g Yg C2g'")?.solve_right(&rhs))
}

/// γ²wf (§4.5) for the estimator `est` with the output gain `l0y`.
fn estimation_cost(l0y: &Matrix, est: &Estimator, ctl: &ControlRiccati, p: &PlantPartitions) -> f64 {
    let a = l0y * &p.d21gw - &ctl.f0w;
    let b = l0y * &p.c2g - &ctl.f2g;
    let inner = &a * transpose(&a) + &b * &est.yg * transpose(&b);
    trace(&(&ctl.r_bar * inner))
}
