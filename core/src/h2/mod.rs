//! Efficient H2 preview synthesis (thesis chapters 4 and 5).
//!
//! Everything here works on the partitions of G and Wr of a [`PreviewProblem`]
//! (eq. 3.1, DESIGN §1) and never forms a matrix whose size grows with the preview
//! length N: the only Riccati equations are plant-sized (ng), the Stein equation of the
//! delay line is the sum (4.21), and the gains on the shift register are produced one
//! block at a time. Memory is O(N·lr·(ng + m)).
//!
//! - [`full_information`]: Lemma 4.1, Lemma 4.2, Corollary 4.3.
//! - [`output_feedback`]: Lemma 4.8, Lemma 4.9 and the feedforward case of §4.4
//!   (no measurement y, Lemma 4.12).
//! - [`controller`]: the low-order controller K̄ of (4.42) and its runnable form
//!   (an IIR part of order ng + nr plus a ring-buffer FIR part, Fig. 4.1).
//! - [`analysis`]: the optimal cost as a function of N, its limits N = 0 and N → ∞ and
//!   γ%,imp (§4.5, eqs. 4.48–4.49 with the radical restored, DESIGN §3).
//! - [`recursion`]: the recursion (5.4) and the receding-horizon sequence Λ of (5.7), an
//!   O(N³) oracle for tests.

pub mod analysis;
pub mod controller;
pub mod full_information;
pub mod output_feedback;
pub mod recursion;
mod sylvester;

pub use analysis::PreviewAnalysis;
pub use controller::{ControllerRuntime, PreviewController};
pub use full_information::{ControlRiccati, FullInformation};
pub use output_feedback::{Estimator, OutputFeedback};

use crate::error::{Assumption, Error, Result};
use crate::linalg::{Lu, Matrix, spectral_radius, symmetric_eigenvalues, transpose};
use crate::preview::{PlantPartitions, PreviewProblem};

/// Which measurements the controller has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Information {
    /// The state [x_g; x_p; x_r] and the exogenous input [η_r; w] (§4.2).
    Full,
    /// The measurement y and the previewed signal r (§4.3); with no y (q = 0) this is
    /// the feedforward problem of §4.4.
    Output,
}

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
    /// γ%,imp for the problem's N (DESIGN §3).
    pub fn gamma_imp_percent(&self) -> f64 {
        self.analysis.gamma_imp_percent(self.full_information.preview)
    }
}

/// Synthesises the H2-optimal preview controller of `problem` for the given information
/// structure without forming the augmented plant: one ng-sized control DARE (4.8), the
/// sum (4.21), and for output feedback one ng-sized estimation DARE (4.38).
pub fn synthesize(problem: &PreviewProblem, information: Information) -> Result<H2Design> {
    let parts = checked_partitions(problem)?;
    let wr = OuterWeight::new(problem)?;
    let ctl = ControlRiccati::solve(&parts)?;
    let fi = FullInformation::new(&ctl, &parts, &wr, problem.preview)?;
    let (w_cost, output_feedback) = match information {
        Information::Full => (ctl.w_cost_full_information(&parts), None),
        Information::Output => {
            let of = OutputFeedback::new(&fi, &parts, &wr, problem.g.domain)?;
            (ctl.w_cost_full_information(&parts) + of.estimation_cost(&ctl, &parts), Some(of))
        }
    };
    let analysis = PreviewAnalysis::new(&ctl, &parts, &wr, w_cost)?;
    let norm = analysis.norm(problem.preview);
    Ok(H2Design { norm, analysis, full_information: fi, output_feedback })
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
    /// Reads Wr from the problem and checks that it is outer: square lr × lr, Dr
    /// invertible, Ar stable and Ar − Br Dr⁻¹ Cr stable (the zeros of Wr, eq. 4.40).
    pub fn new(problem: &PreviewProblem) -> Result<Self> {
        let wr = &problem.wr;
        let lr = problem.channels.r;
        if wr.inputs() != lr || wr.outputs() != lr {
            return Err(Error::NotOuter {
                detail: format!(
                    "Wr is {}×{} but the previewed signal r has {lr} channels (Wr must be {lr}×{lr})",
                    wr.outputs(),
                    wr.inputs()
                ),
            });
        }
        let dr_inv = Lu::new(&wr.d, "Wr.D")
            .map_err(|_| Error::NotOuter { detail: "its D matrix is singular".into() })?
            .inverse();
        let rho = spectral_radius(&wr.a)?;
        if rho >= 1.0 {
            return Err(Error::NotOuter { detail: format!("it is not stable (pole of modulus {rho:.6})") });
        }
        let zeros = &wr.a - &wr.b * &dr_inv * &wr.c;
        let rho_zero = spectral_radius(&zeros)?;
        if rho_zero >= 1.0 {
            return Err(Error::NotOuter {
                detail: format!("it is not minimum phase (zero of modulus {rho_zero:.6})"),
            });
        }
        Ok(OuterWeight { ar: wr.a.clone(), br: wr.b.clone(), cr: wr.c.clone(), dr: wr.d.clone(), dr_inv })
    }

    /// The order nr of Wr.
    pub fn order(&self) -> usize {
        self.ar.nrows()
    }
}

/// The partitions of G after checking the channel dimensions and (A2g) D12'D12 > 0.
pub(crate) fn checked_partitions(problem: &PreviewProblem) -> Result<PlantPartitions> {
    let ch = problem.channels;
    let g = &problem.g;
    if g.inputs() != ch.r + ch.w + ch.u || g.outputs() != ch.z + ch.y {
        return Err(Error::dimension(
            "plant",
            format!("{} inputs [r, w, u] and {} outputs [z, y]", ch.r + ch.w + ch.u, ch.z + ch.y),
            format!("{} inputs and {} outputs", g.inputs(), g.outputs()),
            "make plant.inputs and plant.outputs add up to the columns of B and the rows of C",
        ));
    }
    if ch.u == 0 {
        return Err(Error::input(
            "plant.inputs.u",
            "the plant has no control input",
            "give at least one control input u",
        ));
    }
    let parts = problem.partitions();
    ensure_positive_definite(&(transpose(&parts.d12) * &parts.d12), Assumption::A2, "D12'D12")?;
    Ok(parts)
}

/// [`Error::Assumption`] unless the symmetric matrix `m` is positive definite
/// (smallest eigenvalue above 1e-12 times the largest).
pub(crate) fn ensure_positive_definite(m: &Matrix, assumption: Assumption, what: &str) -> Result<()> {
    let ev = symmetric_eigenvalues(m)?;
    let (lo, hi) = (ev.first().copied().unwrap_or(1.0), ev.last().copied().unwrap_or(1.0));
    if lo > 1e-12 * hi.abs() && lo > 0.0 {
        Ok(())
    } else {
        Err(Error::Assumption { assumption, detail: format!("{what} is singular (smallest eigenvalue {lo:.3e})") })
    }
}

/// Tr(m) of a square matrix.
pub(crate) fn trace(m: &Matrix) -> f64 {
    (0..m.nrows()).map(|i| m[(i, i)]).sum()
}
