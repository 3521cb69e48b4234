//! Noisy preview: the `uncertain-preview` setup with `"preview_noise": σ > 0`, where the
//! controller measures `[y; r(k) + σ·n(k)]` (thesis §1.4.2, the "natural" problem beside
//! Fig. 1.8). Its delay line holds values it never saw exactly, so the preview states
//! must be estimated: no plant-sized reduction is known (thesis §8.1, §11.2) and the
//! design is the brute-force H2 output-feedback regulator (§4.3.1) on
//! [`noisy_preview_plant`], a controller of the augmented order ng + N·lr + nr.
//!
//! This module reads σ, refuses the combinations it does not apply to, and solves it.

use super::parse::number;
use super::units::IoScaling;
use super::{Design, Method, Norm};
use crate::error::{Assumption, Error, Result, short};
use crate::lti::StateSpace;
use crate::preview::{Information, MAX_BRUTE_FORCE_ORDER, PreviewProblem};
use crate::regulator::{check_assumption, h2_output_feedback};
use crate::riccati::SolutionReport;
use crate::setups::noisy_preview_plant;
use serde_json::Value;

/// The JSON path of σ.
pub const FIELD: &str = "setup.preview_noise";

/// σ of the setup object `setup` (0 when absent or when the design has no setup): a
/// finite number ≥ 0. The key is accepted by the `uncertain-preview` kind alone.
pub(super) fn read(setup: Option<&Value>) -> Result<f64> {
    let Some(v) = setup.and_then(|s| s.get("preview_noise")).filter(|v| !v.is_null()) else { return Ok(0.0) };
    let sigma = number(v, FIELD)?;
    if sigma < 0.0 {
        return Err(Error::input(
            FIELD,
            format!("{} is negative: σ is the standard deviation of the noise on the measured preview", short(sigma)),
            "give σ ≥ 0 (0: the controller measures r(k) exactly)",
        ));
    }
    Ok(sigma)
}

/// The method of a design with preview noise `sigma`: brute force when σ > 0 (the
/// default then), the design's `method` otherwise. `method` is the design's
/// `"method"` key as given.
pub(super) fn method(sigma: f64, given: Option<Method>) -> Result<Method> {
    match (sigma > 0.0, given) {
        (false, given) => Ok(given.unwrap_or(Method::Efficient)),
        (true, Some(Method::Efficient)) => Err(Error::input(
            "method",
            format!(
                "\"efficient\" does not apply with {FIELD} = {}: the efficient syntheses rest on the controller knowing its delay line r(k−N) … r(k) exactly (thesis §4.3, Lemma 4.9), and with noise on the measured preview it must estimate it; no plant-sized reduction of that estimate is known (thesis §11.2)",
                short(sigma)
            ),
            "use \"method\": \"brute-force\" or leave \"method\" out (noisy preview is always solved by brute force), or set preview_noise to 0",
        )),
        (true, _) => Ok(Method::BruteForce),
    }
}

/// Refuses the norms and information structures noisy preview is not solved for.
pub(super) fn check(sigma: f64, norm: Norm, information: Information) -> Result<()> {
    if sigma == 0.0 {
        return Ok(());
    }
    if norm == Norm::Hinf {
        return Err(Error::input(
            "norm",
            format!(
                "\"hinf\" is not supported with {FIELD} = {}: noisy preview is solved only by the brute-force H2 output-feedback regulator",
                short(sigma)
            ),
            "use \"norm\": \"h2\", or set preview_noise to 0 for an H∞ design with exact preview",
        ));
    }
    if information == Information::Full {
        return Err(Error::input(
            "information",
            format!("\"full\" measures the delay line exactly, so {FIELD} = {} would have no effect", short(sigma)),
            "use \"information\": \"output\" (the controller measures [y; r(k) + σ·n(k)]), or set preview_noise to 0",
        ));
    }
    Ok(())
}

/// The brute-force H2 design on the noisy preview plant.
#[derive(Debug, Clone)]
pub struct NoisyDesign {
    /// The optimal ‖T[η_r; w; n]→z‖₂.
    pub norm: f64,
    /// The full-order controller from `[y; r(k) + σ·n(k)]` to u, in the user's units.
    pub controller: StateSpace,
    /// The control and estimation DAREs of §4.3.1 on the augmented plant.
    pub riccati: Vec<SolutionReport>,
}

/// Refuses a preview whose augmented order exceeds the brute-force limit, naming N and
/// the largest N that fits.
fn check_order(problem: &PreviewProblem) -> Result<()> {
    let order = problem.augmented_order();
    if order <= MAX_BRUTE_FORCE_ORDER {
        return Ok(());
    }
    let fixed = problem.g.order() + problem.wr.order();
    let largest = MAX_BRUTE_FORCE_ORDER.saturating_sub(fixed) / problem.channels.r.max(1);
    Err(Error::input(
        "preview",
        format!(
            "N = {} with {FIELD} > 0 gives a controller of order ng + N·lr + nr = {order}, above the brute-force limit {MAX_BRUTE_FORCE_ORDER} (noisy preview has no efficient synthesis)",
            problem.preview
        ),
        format!("lower N to at most {largest}, or set preview_noise to 0 for the efficient synthesis"),
    ))
}

/// The brute-force H2 design of `problem` with preview noise `sigma`, solved in the
/// working units of the controls and measurements (σ·n enters r(k), which they leave
/// as it is).
pub fn solve(problem: &PreviewProblem, sigma: f64) -> Result<NoisyDesign> {
    check_order(problem)?;
    let units = IoScaling::of(problem);
    let working = units.apply(problem);
    let of = h2_output_feedback(&noisy_preview_plant(&working, sigma)?).map_err(|e| too_noisy(e, &working, sigma))?;
    Ok(NoisyDesign {
        norm: of.norm,
        controller: units.restore_controller(&of.controller),
        riccati: vec![of.full_information.riccati, of.estimation_riccati],
    })
}

/// A failure of (A5) D21 D21' > 0 that the exact preview (σ = 0) does not have, named
/// as σ's: the rank of D21 is judged relative to its largest entry, so a σ far above the
/// other noise on the measurements makes that noise read as zero.
fn too_noisy(e: Error, problem: &PreviewProblem, sigma: f64) -> Error {
    if !matches!(e, Error::Assumption { assumption: Assumption::A5, .. }) {
        return e;
    }
    let exact = noisy_preview_plant(problem, 0.0).and_then(|p| check_assumption(&p, Assumption::A5));
    if exact.is_err() {
        return e;
    }
    Error::input(
        FIELD,
        format!(
            "σ = {} is so large next to the other noise on the measurements that D21 D21' reads as singular ((A5): its rank is judged relative to its largest entry)",
            short(sigma)
        ),
        "give a smaller σ, within a few orders of magnitude of the noise on y (at such noise the preview is worth next to nothing)",
    )
}

/// The optimal cost of `design`'s problem at preview length `n` with preview noise
/// `sigma` (the design's own σ or another).
pub fn cost(design: &Design, n: usize, sigma: f64) -> Result<f64> {
    Ok(solve(&design.to_problem_with_preview(n)?, sigma)?.norm)
}

/// A one-line statement of what a noisy-preview design is, for notes.
pub fn describe(sigma: f64, order: usize) -> String {
    format!(
        "noisy preview (setup.preview_noise σ = {}): the controller measures [y; r(k) + σ·n(k)] and must estimate its delay line, so no low-order K̄ is known (thesis §11.2); it is the brute-force H2 output-feedback controller of order ng + N·lr + nr = {order} (thesis §4.3.1), with no shift register",
        short(sigma)
    )
}
