//! The efficient output-feedback H2 preview controller (thesis §4.3.2–4.3.3) and the
//! feedforward controller (§4.4).
//!
//! The plant-sized estimator of Lemma 4.8 is [`Estimator`]; here are the gain
//! L0y of Lemma 4.9 on it, the low-order controller built from both, and the cost of
//! not measuring w (§4.5). With no measurement y (feedforward, Lemma 4.12) L0y is empty
//! and the controller runs a copy of G.

use super::controller::PreviewController;
use super::estimator::Estimator;
use super::full_information::{ControlRiccati, FullInformation};
use super::{OuterWeight, trace};
use crate::error::Result;
use crate::linalg::{Lu, Matrix, transpose, zeros};
use crate::lti::TimeDomain;
use crate::preview::PlantPartitions;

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
