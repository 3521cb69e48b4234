//! The H∞ full-information preview controller at a level γ, and the optimal level
//! (Algorithm 6.1 iterated over γ, bracketed from below by γ_low of Lemma 7.5), with
//! the point-set failures of §7.3 stepped around.
//!
//! Feasibility is monotone in γ (a controller achieving γ achieves every larger level),
//! so the search bisects between an infeasible lower end, starting at γ_low, and a
//! feasible upper end, until they are within [`GAMMA_RELATIVE_TOLERANCE`]. A level at which
//! a reduction step or the reduced DARE is singular (Failure::Singular) gives no verdict:
//! the level is moved aside by a small relative amount and tried again; every such level
//! is recorded in the result. The returned controller is always one computed at a level
//! that passed every check of Lemma 6.9.

use super::bounds::{GammaLow, gamma_low};
use super::full_information::{Existence, Failure, PreviewData, existence, gain};
use super::reduction::Recursion;
use crate::error::{Error, Result};
use crate::preview::PreviewProblem;
use crate::regulator::FullInformationGain;

/// The search stops when (γ_feasible − γ_infeasible) ≤ this × γ_feasible (0.01 %).
pub const GAMMA_RELATIVE_TOLERANCE: f64 = 1e-4;

/// Relative offsets tried in turn when a level hits a point-set failure (§7.3).
const ASIDE: [f64; 6] = [1e-7, -1e-7, 1e-6, -1e-6, 1e-5, -1e-5];

/// Doublings of the upper end before giving up.
const MAX_DOUBLINGS: usize = 80;

/// A level at which the reduction was singular and that the search stepped around.
#[derive(Debug, Clone, PartialEq)]
pub struct PointSetFailure {
    pub gamma: f64,
    pub detail: String,
}

/// The full-information controller at one level.
#[derive(Debug, Clone)]
pub struct FullInformationDesign {
    /// The level the design was computed at: ‖T[η_r; w]→z‖∞ < γ.
    pub gamma: f64,
    pub existence: Existence,
    /// u = fx·[x_g; x_p; x_r] + fw·[η_r; w], eq. (6.5).
    pub gain: FullInformationGain,
    /// Levels stepped around before this one was reached.
    pub stepped_around: Vec<PointSetFailure>,
}

/// The optimal full-information design.
#[derive(Debug, Clone)]
pub struct OptimalFullInformation {
    /// The design at the smallest feasible level found.
    pub design: FullInformationDesign,
    /// The largest level found infeasible (or γ_low): γ_opt ∈ [lower, design.gamma].
    pub lower: f64,
    /// γ_low of Lemma 7.5.
    pub gamma_low: GammaLow,
    /// Existence tests run (point-set retries included).
    pub trials: usize,
    /// Every level the search stepped around (§7.3).
    pub stepped_around: Vec<PointSetFailure>,
}

/// One existence test at γ (or beside it when γ is on the point set).
struct Trial {
    gamma: f64,
    outcome: std::result::Result<(Recursion, Existence), Failure>,
}

/// The existence test of Lemma 6.9 at `gamma`, stepping aside on point-set failures.
fn trial(data: &PreviewData, gamma: f64, log: &mut Vec<PointSetFailure>, trials: &mut usize) -> Result<Trial> {
    let mut level = gamma;
    let mut offsets = ASIDE.iter();
    loop {
        *trials += 1;
        let mut rec = Recursion::new(&data.parts, data.sizes, level);
        match existence(data, &mut rec, data.n)? {
            Ok(e) => return Ok(Trial { gamma: level, outcome: Ok((rec, e)) }),
            Err(f) if f.is_singular() => {
                log.push(PointSetFailure { gamma: level, detail: f.to_string() });
                match offsets.next() {
                    Some(d) => level = gamma * (1.0 + d),
                    None => return Ok(Trial { gamma, outcome: Err(f) }),
                }
            }
            Err(f) => return Ok(Trial { gamma: level, outcome: Err(f) }),
        }
    }
}

/// The design from a feasible trial.
fn design(data: &PreviewData, t: Trial, log: &[PointSetFailure]) -> Result<FullInformationDesign> {
    let (rec, e) = t.outcome.map_err(|f| Error::numerical("H∞ full-information design", f.to_string()))?;
    let gain = gain(data, &rec, &e, data.n)?;
    Ok(FullInformationDesign { gamma: t.gamma, existence: e, gain, stepped_around: log.to_vec() })
}

/// The H∞ full-information preview controller at level `gamma` (Algorithm 6.1). When
/// γ is not achievable the error is [`Error::GammaTooLow`] with the optimal level.
pub fn hinf_full_information(problem: &PreviewProblem, gamma: f64) -> Result<FullInformationDesign> {
    if !(gamma.is_finite() && gamma > 0.0) {
        return Err(Error::input("gamma", format!("γ = {gamma} is not a positive number"), "give a level γ > 0, or null for the optimum"));
    }
    let data = PreviewData::new(problem)?;
    let (mut log, mut trials) = (Vec::new(), 0);
    let t = trial(&data, gamma, &mut log, &mut trials)?;
    match &t.outcome {
        Ok(_) => design(&data, t, &log),
        Err(why) => {
            let detail = why.to_string();
            let achievable = optimal_for(&data)?.design.gamma;
            Err(Error::GammaTooLow { gamma, achievable: Some(achievable), detail })
        }
    }
}

/// The H∞-optimal full-information preview controller, γ_opt to a relative
/// [`GAMMA_RELATIVE_TOLERANCE`].
pub fn optimal_hinf_full_information(problem: &PreviewProblem) -> Result<OptimalFullInformation> {
    optimal_for(&PreviewData::new(problem)?)
}

fn optimal_for(data: &PreviewData) -> Result<OptimalFullInformation> {
    let low = gamma_low(data)?;
    let (mut log, mut trials) = (Vec::new(), 0);
    let mut lo = low.gamma;
    // First just above γ_low: with long preview and no w the optimum is often there
    // (Conjecture 7.1), and then one trial settles it to 1e-6.
    let mut hi = if lo > 0.0 { lo * (1.0 + 1e-6) } else { 1.0 };
    let mut best = loop {
        let t = trial(data, hi, &mut log, &mut trials)?;
        if t.outcome.is_ok() {
            break t;
        }
        if trials > MAX_DOUBLINGS {
            return Err(Error::numerical(
                "H∞ γ search",
                format!("no feasible γ up to {hi:.3e}; the problem data may be badly scaled"),
            ));
        }
        lo = lo.max(hi);
        hi = if lo > 0.0 { 2.0 * lo } else { 2.0 * hi };
    };
    hi = best.gamma;
    while hi - lo > GAMMA_RELATIVE_TOLERANCE * hi {
        let mid = if lo > 0.0 && hi > 4.0 * lo { (lo * hi).sqrt() } else if lo > 0.0 { 0.5 * (lo + hi) } else { 0.25 * hi };
        let t = trial(data, mid, &mut log, &mut trials)?;
        if t.outcome.is_ok() {
            hi = t.gamma;
            best = t;
        } else {
            lo = lo.max(t.gamma);
        }
        if hi <= f64::MIN_POSITIVE {
            break;
        }
    }
    let design = design(data, best, &log)?;
    Ok(OptimalFullInformation { design, lower: lo, gamma_low: low, trials, stepped_around: log })
}
