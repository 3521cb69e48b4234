//! Efficient H2 preview synthesis (thesis chapters 4 and 5).
//!
//! Everything here works on the partitions of G and Wr of a [`PreviewProblem`]
//! (eq. 3.1, docs/formulation.md) and never forms a matrix whose size grows with the preview
//! length N: the only Riccati equations are plant-sized (ng), the Stein equation of the
//! delay line is the sum (4.21), and the gains on the shift register are produced one
//! block at a time. Memory is O(N·lr·(ng + m)).
//!
//! | file | items | thesis |
//! |---|---|---|
//! | `full_information.rs` | [`ControlRiccati`], [`FullInformation`] | Lemmas 4.1–4.2, Corollary 4.3 |
//! | `estimator.rs` | [`Estimator`] | Lemma 4.8: the estimation DARE (4.38); with no y the open-loop covariance of w (§4.4, Lemma 4.12) |
//! | `output_feedback.rs` | [`OutputFeedback`] | Lemma 4.9 and the estimation cost of §4.5 |
//! | `controller.rs` | [`PreviewController`], [`ControllerRuntime`] | the low-order K̄ of (4.42) and its runnable form (IIR part of order ng + nr, ring-buffer FIR part, Fig. 4.1) |
//! | `analysis.rs` | [`PreviewAnalysis`] | the cost against N, its limits N = 0 and N → ∞, γ%,imp (§4.5, eqs. 4.48–4.49 with the square root, docs/formulation.md) |
//! | [`recursion`] | | the recursion (5.4) and the receding-horizon sequence Λ of (5.7), an O(N³) oracle for tests |

mod analysis;
mod controller;
mod estimator;
mod full_information;
mod output_feedback;
pub mod recursion;
mod sylvester;

pub use analysis::PreviewAnalysis;
pub use controller::{ControllerRuntime, PreviewController, WINDOW_RANK_TOLERANCE};
pub use estimator::Estimator;
pub use full_information::{ControlRiccati, FullInformation};
pub use output_feedback::OutputFeedback;

use crate::error::{Assumption, Result};
use crate::linalg::{Lu, Matrix};
use crate::lti::TimeDomain;
use crate::preview::{Information, PlantPartitions, PreviewProblem, check_outer};
use crate::regulator::{FULL_INFORMATION_ASSUMPTIONS, OUTPUT_FEEDBACK_ASSUMPTIONS, check_assumptions};

/// The result of an efficient H2 synthesis.
#[derive(Debug, Clone)]
pub struct H2Design {
    /// The optimal closed-loop norm ‖T[η_r; w]→z‖₂ for the problem's N.
    pub norm: f64,
    /// The cost analysis of §4.5 (norm at N = 0, N → ∞, γ%,imp).
    pub analysis: PreviewAnalysis,
    /// The full-information gains (always computed; the output-feedback controller is
    /// built from them).
    pub full_information: FullInformation,
    /// The output-feedback (or feedforward) design; `None` for full information.
    pub output_feedback: Option<OutputFeedback>,
}

impl H2Design {
    /// γ%,imp for the problem's N (docs/formulation.md).
    pub fn gamma_imp_percent(&self) -> f64 {
        self.analysis.gamma_imp_percent(self.full_information.preview)
    }
}

/// Synthesises the H2-optimal preview controller of `problem` for the given information
/// structure without forming the augmented plant: one ng-sized control DARE (4.8), the
/// sum (4.21), and for output feedback one ng-sized estimation DARE (4.38).
pub fn synthesise(problem: &PreviewProblem, information: Information) -> Result<H2Design> {
    PlantSolution::solve(problem, information)?.design(problem.preview)
}

/// Everything of an H2 synthesis that does not depend on the preview length N: the
/// checked partitions, Wr, the control DARE (4.8), the estimator of (4.38) (output
/// feedback) and the cost analysis of §4.5. [`PlantSolution::design`] then gives the
/// design for any N in O(N) (Corollary 4.3, Lemma 4.9), so moving N re-solves nothing.
#[derive(Debug, Clone)]
pub struct PlantSolution {
    pub parts: PlantPartitions,
    pub wr: OuterWeight,
    pub control: ControlRiccati,
    /// The estimator (output feedback only).
    pub estimator: Option<Estimator>,
    pub analysis: PreviewAnalysis,
    domain: TimeDomain,
}

impl PlantSolution {
    /// Solves the plant-sized equations of `problem` (its N is not used).
    pub fn solve(problem: &PreviewProblem, information: Information) -> Result<Self> {
        let parts = checked_partitions(problem, information)?;
        let wr = OuterWeight::new(problem)?;
        let control = ControlRiccati::solve(&parts)?;
        let fi_cost = control.w_cost_full_information(&parts);
        let (estimator, w_cost) = match information {
            Information::Full => (None, fi_cost),
            Information::Output => {
                let est = Estimator::solve(&parts)?;
                let cost = fi_cost + OutputFeedback::estimation_cost_of(&est, &control, &parts)?;
                (Some(est), cost)
            }
        };
        let analysis = PreviewAnalysis::new(&control, &parts, &wr, w_cost, problem.eta_unit)?;
        Ok(PlantSolution { parts, wr, control, estimator, analysis, domain: problem.g.domain })
    }

    /// The design at preview length `n`: the gains of Corollary 4.3 and, for output
    /// feedback, K̄ of Lemma 4.9, from the plant-sized solutions.
    pub fn design(&self, n: usize) -> Result<H2Design> {
        let fi = FullInformation::new(&self.control, &self.parts, &self.wr, n)?;
        let output_feedback = self
            .estimator
            .as_ref()
            .map(|est| OutputFeedback::with_estimator(&fi, est.clone(), &self.parts, &self.wr, self.domain))
            .transpose()?;
        let norm = self.analysis.norm(n);
        Ok(H2Design { norm, analysis: self.analysis.clone(), full_information: fi, output_feedback })
    }

    /// The time domain of the plant.
    pub fn domain(&self) -> TimeDomain {
        self.domain
    }
}

/// The realisation (Ar, Br, Cr, Dr) of the outer weight Wr, with Dr⁻¹ (Lemma 4.8 uses
/// its invertibility; the controller reconstructs η_r = Dr⁻¹(r − Cr x_r)).
#[derive(Debug, Clone)]
pub struct OuterWeight {
    pub ar: Matrix,
    pub br: Matrix,
    pub cr: Matrix,
    pub dr: Matrix,
    pub dr_inv: Matrix,
}

impl OuterWeight {
    /// Reads Wr from the problem after checking that it is outer ([`check_outer`]).
    pub fn new(problem: &PreviewProblem) -> Result<Self> {
        let wr = &problem.wr;
        check_outer(wr, problem.channels.r, problem.g.domain)?;
        let dr_inv = Lu::new(&wr.d, "weights.Wr.D")?.inverse();
        Ok(OuterWeight { ar: wr.a.clone(), br: wr.b.clone(), cr: wr.c.clone(), dr: wr.d.clone(), dr_inv })
    }

    /// The order nr of Wr.
    pub fn order(&self) -> usize {
        self.ar.nrows()
    }
}

/// The partitions of G after the checks of [`PreviewProblem::new`] (discrete, finite,
/// dimensions, outer Wr) and the plant-level assumptions the efficient route needs:
/// (A1g)–(A3g) for the control DARE (4.8) and, with output feedback and a measurement,
/// (A4g)–(A6g) for the estimation DARE (4.38) (§4.2.2, proof of Lemma 4.8). They are
/// checked on G with w as its disturbance; the failing one is named in the error.
pub(crate) fn checked_partitions(problem: &PreviewProblem, information: Information) -> Result<PlantPartitions> {
    PreviewProblem::new(problem.g.clone(), problem.channels, problem.wr.clone(), problem.preview)?;
    let p = problem.partitions();
    let g = p.disturbance_plant(problem.g.domain)?;
    let measured = information == Information::Output && problem.channels.y > 0;
    let list: &[Assumption] = if measured { &OUTPUT_FEEDBACK_ASSUMPTIONS } else { &FULL_INFORMATION_ASSUMPTIONS };
    check_assumptions(&g, list)?;
    Ok(p)
}

/// Tr(m) of a square matrix.
pub(crate) fn trace(m: &Matrix) -> f64 {
    (0..m.nrows()).map(|i| m[(i, i)]).sum()
}
