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
        let estimator = Estimator::solve(p)?;
        let l0y = if p.c2g.nrows() == 0 {
            zeros(p.b2g.ncols(), 0)
        } else {
            let rhs = &fi.f2g * &estimator.yg * transpose(&p.c2g) + &fi.f0w * transpose(&p.d21gw);
            Lu::new(&estimator.s_bar_g, "S̄g = D21gw D21gw' + C2g Yg C2g'")?.solve_right(&rhs)
        };
        let controller = PreviewController::new(fi, &estimator, &l0y, p, wr, domain)?;
        Ok(OutputFeedback { estimator, l0y, controller })
    }

    /// γ²wf = Tr{R̄[(L0y D21gw − F0w)(L0y D21gw − F0w)' + (L0y C2g − F2g) Yg (L0y C2g −
    /// F2g)']} (§4.5): the cost of not measuring w, added to the full-information cost.
    pub fn estimation_cost(&self, ctl: &ControlRiccati, p: &PlantPartitions) -> f64 {
        let a = &self.l0y * &p.d21gw - &ctl.f0w;
        let b = &self.l0y * &p.c2g - &ctl.f2g;
        let inner = &a * transpose(&a) + &b * &self.estimator.yg * transpose(&b);
        trace(&(&ctl.r_bar * inner))
    }
}
