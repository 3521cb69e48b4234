//! The H∞ full-information preview controller at a level γ, and the optimal level
//! (Algorithm 6.1 iterated over γ, bracketed from below by γ_low of Lemma 7.5), with
//! the point-set failures of §7.3 stepped around.
//!
//! Feasibility is monotone in γ (a controller achieving γ achieves every larger level),
//! so the search shrinks a bracket between an infeasible lower end, starting at γ_low,
//! and a feasible upper end, until they are within [`GAMMA_RELATIVE_TOLERANCE`]. For
//! output feedback it takes secant steps on the coupling margin γ² − ρ(Xgg·Yg), which
//! crosses zero at γ_opt when the coupling condition decides (a safeguard bisects when
//! they stall); full information bisects. A level at which
//! a reduction step or the reduced DARE is singular (Failure::Singular) gives no verdict:
//! the level is moved aside by a small relative amount and tried again; every such level
//! is recorded in the result. The returned controller is always one computed at a level
//! that passed every check of Lemma 6.9.

use super::bounds::{GammaLow, gamma_low};
use super::full_information::{Existence, Failure, PreviewData, existence, gain, reduced_report};
use super::output_feedback::{
    OutputFeedbackExistence, check_output_feedback_assumptions, low_order_controller, output_feedback_existence,
};
use super::reduction::Recursion;
use crate::error::{Error, Result};
use crate::lti::StateSpace;
use crate::preview::PreviewProblem;
use crate::regulator::{FullInformationGain, decided_trial, validate_gamma};
use crate::riccati::SolutionReport;

/// The search stops when (γ_feasible − γ_infeasible) ≤ this × γ_feasible (0.01 %).
pub const GAMMA_RELATIVE_TOLERANCE: f64 = 1e-4;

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
    /// The reduced DARE (6.59) at this level: diagnostics and condition estimate.
    pub riccati: Vec<SolutionReport>,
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

/// The outcome of one existence test: the level it was decided at and its verdict.
type Trial<T> = (f64, std::result::Result<T, Failure>);

/// A γ search's bookkeeping.
struct Log {
    trials: usize,
    stepped_around: Vec<PointSetFailure>,
}

/// The existence test `test` at `gamma`, stepping aside on point-set and solver
/// failures ([`decided_trial`]), each recorded in the log.
fn trial<T>(
    gamma: f64,
    test: &mut impl FnMut(f64) -> Result<std::result::Result<T, Failure>>,
    log: &mut Log,
) -> Result<Trial<T>> {
    let mut counted = |g| {
        log.trials += 1;
        test(g)
    };
    decided_trial(gamma, &mut counted, Failure::is_singular, |level, f: &Failure| {
        log.stepped_around.push(PointSetFailure { gamma: level, detail: f.to_string() })
    })
}

/// A trial's margin: a quantity continuous in γ across the feasibility boundary,
/// positive where the level is feasible and negative where it is not, or `None` when
/// the test gave none (the search then bisects).
type Margin<T> = fn(f64, &std::result::Result<T, Failure>) -> Option<f64>;

/// No margin: plain bisection.
fn no_margin<T>(_: f64, _: &std::result::Result<T, Failure>) -> Option<f64> {
    None
}

/// A tested level and its margin.
#[derive(Debug, Clone, Copy)]
struct Point {
    gamma: f64,
    margin: f64,
}

/// Keeps the level `gamma` with its margin, if the verdict has one.
fn record<T>(points: &mut Vec<Point>, margin: Margin<T>, gamma: f64, verdict: &std::result::Result<T, Failure>) {
    if let Some(m) = margin(gamma, verdict).filter(|m| m.is_finite()) {
        points.push(Point { gamma, margin: m });
    }
}

/// The next level to try inside (lo, hi), from the root of the secant through the last
/// two points with a margin: when the root lies within the tolerance of one end, the
/// level that closes the bracket if the root is right; otherwise the root moved by
/// 0.4·tolerance towards the far end (so that an accurate root closes the bracket in
/// two trials). `None` when there is no usable secant.
fn secant_level(points: &[Point], lo: f64, hi: f64) -> Option<f64> {
    let [.., p, q] = points else { return None };
    let root = q.gamma - q.margin * (q.gamma - p.gamma) / (q.margin - p.margin);
    if !(root > lo && root < hi) {
        return None;
    }
    let close = 0.9 * GAMMA_RELATIVE_TOLERANCE;
    let step = 0.4 * GAMMA_RELATIVE_TOLERANCE * root;
    let level = if root > hi * (1.0 - close) {
        hi * (1.0 - close)
    } else if root < lo * (1.0 + close) {
        lo * (1.0 + close)
    } else if hi - root > root - lo {
        root + step
    } else {
        root - step
    };
    Some(if level > lo && level < hi { level } else { root })
}

/// The level halfway between lo and hi (geometrically when they are far apart).
fn bisection_level(lo: f64, hi: f64) -> f64 {
    if lo > 0.0 && hi > 4.0 * lo {
        (lo * hi).sqrt()
    } else if lo > 0.0 {
        0.5 * (lo + hi)
    } else {
        0.25 * hi
    }
}

/// The smallest feasible level to [`GAMMA_RELATIVE_TOLERANCE`], searching up from the
/// lower bound `low`: `(γ, design, lower end, log)`. Feasibility is monotone in γ, so
/// the bracket [infeasible, feasible] only shrinks. Where the test gives a margin,
/// secant steps on it (safeguarded: after two trials that did not halve the bracket,
/// one bisection) find γ_opt in a few trials; otherwise it bisects.
fn search<T>(
    low: f64,
    mut test: impl FnMut(f64) -> Result<std::result::Result<T, Failure>>,
    margin: Margin<T>,
) -> Result<(f64, T, f64, Log)> {
    let mut log = Log { trials: 0, stepped_around: Vec::new() };
    let mut points = Vec::new();
    let mut lo = low;
    // First just above γ_low: with long preview and no w the optimum is often there
    // (Conjecture 7.1), and then one trial settles it to 1e-6.
    let mut hi = if lo > 0.0 { lo * (1.0 + 1e-6) } else { 1.0 };
    let (mut gamma, mut best) = loop {
        let (g, verdict) = trial(hi, &mut test, &mut log)?;
        record(&mut points, margin, g, &verdict);
        match verdict {
            Ok(t) => break (g, t),
            Err(why) if log.trials > MAX_DOUBLINGS => {
                return Err(Error::numerical(
                    "H∞ γ search",
                    format!("no feasible γ up to {g:.3e} ({why}); the problem data may be badly scaled"),
                ));
            }
            Err(_) => {
                lo = lo.max(g);
                hi = if lo > 0.0 { 2.0 * lo } else { 2.0 * hi };
            }
        }
    };
    let mut slow = 0;
    while gamma - lo > GAMMA_RELATIVE_TOLERANCE * gamma && gamma > f64::MIN_POSITIVE {
        let width = gamma - lo;
        let level = (slow < 2)
            .then(|| secant_level(&points, lo, gamma))
            .flatten()
            .unwrap_or_else(|| bisection_level(lo, gamma));
        let (g, verdict) = trial(level, &mut test, &mut log)?;
        record(&mut points, margin, g, &verdict);
        match verdict {
            Ok(t) => {
                gamma = g;
                best = t;
            }
            Err(_) => lo = lo.max(g),
        }
        slow = if gamma - lo > 0.5 * width { slow + 1 } else { 0 };
    }
    Ok((gamma, best, lo, log))
}

/// The full-information existence test at γ, keeping the recursion for the gain.
fn full_information_test(
    data: &PreviewData,
) -> impl FnMut(f64) -> Result<std::result::Result<(Recursion, Existence), Failure>> + '_ {
    move |gamma| {
        let mut rec = Recursion::new(&data.parts, data.sizes, gamma);
        Ok(existence(data, &mut rec, data.n)?.map(|e| (rec, e)))
    }
}

/// The full-information design from a feasible test.
fn full_information_design(
    data: &PreviewData,
    gamma: f64,
    (rec, e): (Recursion, Existence),
    log: &Log,
) -> Result<FullInformationDesign> {
    let gain = gain(data, &rec, &e)?;
    let riccati = vec![reduced_report(data, &rec, &e)];
    Ok(FullInformationDesign { gamma, existence: e, gain, stepped_around: log.stepped_around.clone(), riccati })
}

/// The H∞ full-information preview controller at level `gamma` (Algorithm 6.1). When
/// γ is not achievable the error is [`Error::GammaTooLow`] with the optimal level.
pub fn hinf_full_information(problem: &PreviewProblem, gamma: f64) -> Result<FullInformationDesign> {
    validate_gamma(gamma)?;
    let data = PreviewData::new(problem)?;
    let mut log = Log { trials: 0, stepped_around: Vec::new() };
    match trial(gamma, &mut full_information_test(&data), &mut log)? {
        (g, Ok(found)) => full_information_design(&data, g, found, &log),
        (_, Err(why)) => {
            let achievable = optimal_full_information_for(&data)?.design.gamma;
            Err(Error::GammaTooLow { gamma, achievable: Some(achievable), detail: why.to_string() })
        }
    }
}

/// The H∞-optimal full-information preview controller, γ_opt to a relative
/// [`GAMMA_RELATIVE_TOLERANCE`].
pub fn optimal_hinf_full_information(problem: &PreviewProblem) -> Result<OptimalFullInformation> {
    optimal_full_information_for(&PreviewData::new(problem)?)
}

fn optimal_full_information_for(data: &PreviewData) -> Result<OptimalFullInformation> {
    let low = gamma_low(data)?;
    let (gamma, found, lower, log) = search(low.gamma, full_information_test(data), no_margin)?;
    let design = full_information_design(data, gamma, found, &log)?;
    Ok(OptimalFullInformation { design, lower, gamma_low: low, trials: log.trials, stepped_around: log.stepped_around })
}

/// The low-order output-feedback controller at one level.
#[derive(Debug, Clone)]
pub struct OutputFeedbackDesign {
    /// The level the design was computed at: ‖T[η_r; w]→z‖∞ < γ.
    pub gamma: f64,
    pub existence: OutputFeedbackExistence,
    /// K̄ of (6.79): state [x̂_g; x̂_r], inputs `[y; r(k−N); …; r(k)]`, output u.
    pub controller: StateSpace,
    /// Levels stepped around before this one was reached.
    pub stepped_around: Vec<PointSetFailure>,
    /// The reduced DARE (6.59) and the estimation DARE (6.76) at this level:
    /// diagnostics and condition estimates.
    pub riccati: Vec<SolutionReport>,
}

/// The optimal output-feedback design.
#[derive(Debug, Clone)]
pub struct OptimalOutputFeedback {
    pub design: OutputFeedbackDesign,
    /// The largest level found infeasible (or γ_low): γ_opt ∈ [lower, design.gamma].
    pub lower: f64,
    /// γ_low of Lemma 7.5 (a bound for full information, hence for output feedback).
    pub gamma_low: GammaLow,
    pub trials: usize,
    pub stepped_around: Vec<PointSetFailure>,
}

/// The output-feedback existence test (Algorithm 6.2) at γ, keeping the recursion.
fn output_feedback_test(
    data: &PreviewData,
) -> impl FnMut(f64) -> Result<std::result::Result<(Recursion, OutputFeedbackExistence), Failure>> + '_ {
    move |gamma| {
        let mut rec = Recursion::new(&data.parts, data.sizes, gamma);
        Ok(output_feedback_existence(data, &mut rec, data.n)?.map(|e| (rec, e)))
    }
}

/// The coupling margin γ² − ρ(Xgg·Yg) of Algorithm 6.2, step 5, wherever Xgg and Yg
/// exist: it increases with γ (Xgg and Yg grow as γ falls), crosses zero where the
/// coupling condition decides feasibility, and is close to linear in γ there (ρ varies
/// slowly next to γ²).
fn coupling_margin(
    gamma: f64,
    verdict: &std::result::Result<(Recursion, OutputFeedbackExistence), Failure>,
) -> Option<f64> {
    match verdict {
        Ok((_, e)) => Some(gamma * gamma - e.spectral_radius_xy),
        Err(Failure::Coupling { spectral_radius, gamma_squared }) => Some(gamma_squared - spectral_radius),
        Err(_) => None,
    }
}

fn output_feedback_design(
    problem: &PreviewProblem,
    data: &PreviewData,
    gamma: f64,
    (rec, e): (Recursion, OutputFeedbackExistence),
    log: &Log,
) -> Result<OutputFeedbackDesign> {
    let controller = low_order_controller(problem, data, &rec, &e)?;
    let riccati = vec![reduced_report(data, &rec, &e.full_information), e.estimation.report()];
    Ok(OutputFeedbackDesign { gamma, existence: e, controller, stepped_around: log.stepped_around.clone(), riccati })
}

/// The checked data of an output-feedback problem ((A1)–(A6)).
fn output_feedback_data(problem: &PreviewProblem) -> Result<PreviewData> {
    let data = PreviewData::new(problem)?;
    check_output_feedback_assumptions(problem, &data)?;
    Ok(data)
}

/// The low-order H∞ output-feedback preview controller at level `gamma`
/// (Algorithm 6.2, (6.79)). When γ is not achievable the error is
/// [`Error::GammaTooLow`] with the optimal level.
pub fn hinf_output_feedback(problem: &PreviewProblem, gamma: f64) -> Result<OutputFeedbackDesign> {
    validate_gamma(gamma)?;
    let data = output_feedback_data(problem)?;
    let mut log = Log { trials: 0, stepped_around: Vec::new() };
    match trial(gamma, &mut output_feedback_test(&data), &mut log)? {
        (g, Ok(found)) => output_feedback_design(problem, &data, g, found, &log),
        (_, Err(why)) => {
            let achievable = optimal_output_feedback_for(problem, &data)?.design.gamma;
            Err(Error::GammaTooLow { gamma, achievable: Some(achievable), detail: why.to_string() })
        }
    }
}

/// The H∞-optimal low-order output-feedback preview controller, γ_opt to a relative
/// [`GAMMA_RELATIVE_TOLERANCE`].
pub fn optimal_hinf_output_feedback(problem: &PreviewProblem) -> Result<OptimalOutputFeedback> {
    optimal_output_feedback_for(problem, &output_feedback_data(problem)?)
}

fn optimal_output_feedback_for(problem: &PreviewProblem, data: &PreviewData) -> Result<OptimalOutputFeedback> {
    let low = gamma_low(data)?;
    let (gamma, found, lower, log) = search(low.gamma, output_feedback_test(data), coupling_margin)?;
    let design = output_feedback_design(problem, data, gamma, found, &log)?;
    Ok(OptimalOutputFeedback { design, lower, gamma_low: low, trials: log.trials, stepped_around: log.stepped_around })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A synthetic existence test: feasible above `opt`, singular (point-set failure)
    /// inside `hole`.
    fn synthetic(opt: f64, hole: (f64, f64)) -> impl FnMut(f64) -> Result<std::result::Result<f64, Failure>> {
        move |g| {
            Ok(if g > hole.0 && g < hole.1 {
                Err(Failure::Singular { detail: format!("synthetic point-set failure at {g}") })
            } else if g >= opt {
                Ok(g)
            } else {
                Err(Failure::NotFeasible { max_eigenvalue: opt - g })
            })
        }
    }

    /// γ² − root²: a margin of the synthetic test, shaped like the coupling margin, with
    /// its zero at `root`.
    fn margin_at<const ROOT_TENTHS: u32>(g: f64, _: &std::result::Result<f64, Failure>) -> Option<f64> {
        Some(g * g - (f64::from(ROOT_TENTHS) / 10.0).powi(2))
    }

    #[test]
    fn secant_steps_on_a_margin_need_far_fewer_trials_than_bisection() {
        let (_, _, _, bisection) = search(0.5, synthetic(3.7, (0.0, 0.0)), no_margin).unwrap();
        let (gamma, _, lower, secant) = search(0.5, synthetic(3.7, (0.0, 0.0)), margin_at::<37>).unwrap();
        assert!(gamma >= 3.7 && lower < 3.7 && gamma - lower <= GAMMA_RELATIVE_TOLERANCE * gamma);
        assert!(
            2 * secant.trials <= bisection.trials,
            "{} trials with the margin, {} bisecting",
            secant.trials,
            bisection.trials
        );
    }

    #[test]
    fn a_misleading_margin_still_finds_the_optimum() {
        // The margin's zero (2.0) is not the optimum (3.7): the bisection safeguard wins.
        let (gamma, _, lower, _) = search(0.5, synthetic(3.7, (0.0, 0.0)), margin_at::<20>).unwrap();
        assert!(gamma >= 3.7 && lower < 3.7 && gamma - lower <= GAMMA_RELATIVE_TOLERANCE * gamma);
    }

    #[test]
    fn search_brackets_the_optimum_to_the_tolerance() {
        let (gamma, found, lower, log) = search(0.5, synthetic(3.7, (0.0, 0.0)), no_margin).unwrap();
        assert!(gamma >= 3.7 && gamma - lower <= GAMMA_RELATIVE_TOLERANCE * gamma && lower < 3.7);
        assert_eq!(found, gamma);
        assert!(log.stepped_around.is_empty());
    }

    #[test]
    fn point_set_failures_are_stepped_around_and_recorded() {
        // The first trial, just above γ_low = 2, is on the point set; the level beside it
        // is feasible.
        let low = 2.0;
        let first = low * (1.0 + 1e-6);
        let hole = (first * (1.0 - 1e-9), first * (1.0 + 1e-9));
        let (gamma, _, _, log) = search(low, synthetic(1.0, hole), no_margin).unwrap();
        assert_eq!(log.stepped_around.len(), 1);
        assert_eq!(log.stepped_around[0].gamma, first);
        assert!(gamma > hole.1 || gamma < hole.0, "returned γ {gamma} lies on the point set");
    }

    #[test]
    fn a_level_without_verdict_is_never_returned() {
        // Everything near 3 is singular; the optimum 2.5 lies in the hole.
        let (gamma, found, _, log) = search(1.0, synthetic(2.5, (2.4, 3.2)), no_margin).unwrap();
        assert!(gamma >= 3.2 && found == gamma, "γ {gamma}");
        assert!(!log.stepped_around.is_empty());
    }
}
