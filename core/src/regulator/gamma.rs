//! The optimal H∞ level by bisection on the existence tests of §6.2.1 (full
//! information) and §6.3.1 (output feedback).
//!
//! The bracket starts at a Parrott-type lower bound: the closed loop's feedthrough
//! Fl(P, K)(∞) = D11 + D12 D̂ D21 for some D̂ (D21 = I for full information), and since the
//! H∞ norm bounds the value at Z = ∞, γ_opt ≥ min_D̂ σ̄(D11 + D12 D̂ D21) =
//! max(σ̄((I − P12)D11), σ̄(D11(I − P21))) with P12, P21 the orthogonal projectors onto
//! the range of D12 and the row space of D21 (Parrott's theorem). The upper end doubles
//! from a start until the existence test passes. Feasibility is monotone in γ, so
//! bisection then closes the bracket to [`GAMMA_RELATIVE_TOLERANCE`].
//!
//! The returned level is certified: the closed loop of the returned controller is formed
//! and its own H∞ norm (the LTI toolkit's [`crate::lti::StateSpace::hinf_norm`], a
//! different computation from the Riccati existence tests) must be below it. A
//! controller that fails that check is a solver failure, reported as such with both
//! numbers, never returned.

use super::assumptions::{
    FULL_INFORMATION_ASSUMPTIONS, OUTPUT_FEEDBACK_ASSUMPTIONS, check_assumptions, check_balanced_assumptions,
};
use super::connect::{closed_loop, closed_loop_full_information};
use super::hinf::{full_information_at, output_feedback_at};
use super::{GeneralisedPlant, HinfFullInformation, HinfOutputFeedback, Infeasibility};
use crate::error::{Error, Result};
use crate::linalg::{Lu, Matrix, max_abs, norm_fro, singular_values};
use crate::lti::StateSpace;
use std::cell::Cell;

/// The bisection stops when (γ_feasible − γ_infeasible) ≤ this × γ_feasible.
pub const GAMMA_RELATIVE_TOLERANCE: f64 = 1e-4;

/// Doublings of the upper end before giving up.
const MAX_DOUBLINGS: usize = 60;

/// Relative offsets tried in turn when a level gives no verdict (a failure of the
/// solvers, or a point-set failure of the reduction, thesis §7.3).
pub(crate) const ASIDE: [f64; 6] = [1e-7, -1e-7, 1e-6, -1e-6, 1e-5, -1e-5];

/// The existence test `test` at `gamma`, moved aside by the offsets [`ASIDE`] in turn
/// while its outcome is no verdict (`undecided`); each level without a verdict is passed
/// to `skipped`. Returns the level decided at with its outcome, or `gamma` with the
/// last failure when no level gave a verdict (the caller then takes it as infeasible,
/// the cautious reading).
pub(crate) fn decided_trial<T, F>(
    gamma: f64,
    test: &mut impl FnMut(f64) -> Result<std::result::Result<T, F>>,
    undecided: impl Fn(&F) -> bool,
    mut skipped: impl FnMut(f64, &F),
) -> Result<(f64, std::result::Result<T, F>)> {
    let mut level = gamma;
    let mut offsets = ASIDE.iter();
    loop {
        match test(level)? {
            Err(f) if undecided(&f) => {
                skipped(level, &f);
                match offsets.next() {
                    Some(d) => level = gamma * (1.0 + d),
                    None => return Ok((gamma, Err(f))),
                }
            }
            verdict => return Ok((level, verdict)),
        }
    }
}

/// The result of a γ search.
#[derive(Debug, Clone)]
pub struct GammaOptimum<T> {
    /// The smallest level found feasible: the returned design achieves ‖Fl(P, K)‖∞ < γ.
    pub gamma: f64,
    /// The largest level known infeasible (or the lower bound): γ_opt ∈ [lower, gamma].
    pub lower: f64,
    /// The design at `gamma`.
    pub design: T,
    /// The existence tests run.
    pub trials: usize,
    /// ‖Fl(P, K)‖∞ of the returned controller (relative accuracy
    /// [`CERTIFICATE_TOLERANCE`]), below `gamma`: the certificate of the level.
    pub closed_loop_norm: f64,
}

impl<T> GammaOptimum<T> {
    /// The same optimum with the design mapped by `f`.
    fn map_design<U>(self, f: impl FnOnce(T) -> U) -> GammaOptimum<U> {
        let GammaOptimum { gamma, lower, design, trials, closed_loop_norm } = self;
        GammaOptimum { gamma, lower, design: f(design), trials, closed_loop_norm }
    }
}

/// Relative tolerance of the closed-loop H∞ norm that certifies the returned level.
pub const CERTIFICATE_TOLERANCE: f64 = 1e-7;

/// The Parrott-type lower bound σ̄((I − P12)D11) on the full-information γ_opt.
pub fn gamma_lower_bound_full_information(p: &GeneralisedPlant) -> Result<f64> {
    check_assumptions(p, &FULL_INFORMATION_ASSUMPTIONS)?;
    parrott_full_information(p)
}

/// The Parrott lower bound max(σ̄((I − P12)D11), σ̄(D11(I − P21))) on the output-feedback
/// γ_opt.
pub fn gamma_lower_bound_output_feedback(p: &GeneralisedPlant) -> Result<f64> {
    check_assumptions(p, &OUTPUT_FEEDBACK_ASSUMPTIONS)?;
    parrott_output_feedback(p)
}

/// [`gamma_lower_bound_full_information`] once the assumptions are known to hold.
fn parrott_full_information(p: &GeneralisedPlant) -> Result<f64> {
    let d11 = p.d11();
    let residual = &d11 - column_projector(&p.d12())? * &d11;
    largest_singular_value(&residual)
}

/// [`gamma_lower_bound_output_feedback`] once the assumptions are known to hold.
fn parrott_output_feedback(p: &GeneralisedPlant) -> Result<f64> {
    let d11 = p.d11();
    let left = &d11 - column_projector(&p.d12())? * &d11;
    let d21t = p.d21().transpose().to_owned();
    let right = &d11 - &d11 * column_projector(&d21t)?;
    Ok(largest_singular_value(&left)?.max(largest_singular_value(&right)?))
}

/// The H∞-optimal full-information controller (thesis §6.2.1), γ_opt to a relative
/// [`GAMMA_RELATIVE_TOLERANCE`]. The search runs on P's [`GeneralisedPlant::balanced`]
/// form, so that its verdicts do not depend on P's state coordinates.
pub fn optimal_hinf_full_information(p: &GeneralisedPlant) -> Result<GammaOptimum<HinfFullInformation>> {
    let (p, d) = p.balanced();
    check_balanced_assumptions(&p, &FULL_INFORMATION_ASSUMPTIONS)?;
    let lower = parrott_full_information(&p)?;
    let certificate = |design: &HinfFullInformation| closed_loop_full_information(&p, &design.gain);
    let optimum = bisect(lower, start(&p, lower), |g| full_information_at(&p, g), certificate)?;
    Ok(optimum.map_design(|design| design.in_original(&d)))
}

/// The H∞-optimal output-feedback central controller (thesis §6.3.1), γ_opt to a
/// relative [`GAMMA_RELATIVE_TOLERANCE`], searched like
/// [`optimal_hinf_full_information`].
pub fn optimal_hinf_output_feedback(p: &GeneralisedPlant) -> Result<GammaOptimum<HinfOutputFeedback>> {
    let (p, d) = p.balanced();
    check_balanced_assumptions(&p, &OUTPUT_FEEDBACK_ASSUMPTIONS)?;
    let lower = parrott_output_feedback(&p)?;
    let certificate = |design: &HinfOutputFeedback| closed_loop(&p, &design.controller);
    let optimum = bisect(lower, start(&p, lower), |g| output_feedback_at(&p, g), certificate)?;
    Ok(optimum.map_design(|design| design.in_original(&d)))
}

/// The first trial level: above the lower bound, on the scale of the plant's data.
fn start(p: &GeneralisedPlant, lower: f64) -> f64 {
    let s = p.system();
    let scale = norm_fro(&s.c) + norm_fro(&s.d) + norm_fro(&s.b) + max_abs(&s.a);
    (2.0 * lower).max(scale).max(f64::MIN_POSITIVE.sqrt())
}

/// Bisection of the existence test `trial` between an infeasible `lower` and a first
/// level `first`, doubled until feasible; the design at the end is certified by the H∞
/// norm of its closed loop (`closed`).
fn bisect<T>(
    lower: f64,
    first: f64,
    mut trial: impl FnMut(f64) -> Result<Result<T, Infeasibility>>,
    closed: impl Fn(&T) -> Result<StateSpace>,
) -> Result<GammaOptimum<T>> {
    let trials = Cell::new(0);
    let mut counted = |g| {
        trials.set(trials.get() + 1);
        trial(g)
    };
    let mut decide = |g| decided_trial(g, &mut counted, |why: &Infeasibility| !why.is_verdict(), |_, _| {});
    let mut lo = lower;
    let mut hi = first;
    let mut doublings = 0;
    let mut design = loop {
        let (level, verdict) = decide(hi)?;
        hi = level;
        match verdict {
            Ok(d) => break d,
            Err(why) if doublings == MAX_DOUBLINGS => {
                return Err(Error::numerical(
                    "γ search",
                    format!("no feasible γ up to {hi:.3e} ({why}); the problem data may be badly scaled"),
                ));
            }
            Err(_) => {
                lo = lo.max(hi);
                hi *= 2.0;
                doublings += 1;
            }
        }
    };
    let floor = f64::EPSILON * hi;
    while hi - lo > GAMMA_RELATIVE_TOLERANCE * hi && hi > floor {
        let (mid, verdict) = decide(0.5 * (lo + hi))?;
        match verdict {
            Ok(d) => {
                design = d;
                hi = mid;
            }
            Err(_) => lo = mid,
        }
    }
    let closed_loop_norm = certify(&closed(&design)?, hi)?;
    Ok(GammaOptimum { gamma: hi, lower: lo, design, trials: trials.get(), closed_loop_norm })
}

/// ‖`closed`‖∞ when the closed loop is stable with a norm below `gamma` (to the
/// certificate's accuracy), else the solver failure, with the numbers.
fn certify(closed: &StateSpace, gamma: f64) -> Result<f64> {
    let what = "γ search certificate";
    let norm = closed.hinf_norm(CERTIFICATE_TOLERANCE).map_err(|e| {
        Error::numerical(
            what,
            format!("the controller the existence tests accept at γ = {gamma:.9e} gives a closed loop whose H∞ norm cannot be taken ({e})"),
        )
    })?;
    if norm.value > gamma * (1.0 + CERTIFICATE_TOLERANCE) {
        return Err(Error::numerical(
            what,
            format!(
                "the controller the existence tests accept at γ = {gamma:.9e} gives ‖Fl(P, K)‖∞ = {:.9e} (at ω = {:.6e}): the Riccati solutions are not accurate enough on this problem",
                norm.value, norm.frequency
            ),
        ));
    }
    Ok(norm.value)
}

/// The orthogonal projector d(d'd)⁻¹d' onto the range of `d` (full column rank).
fn column_projector(d: &Matrix) -> Result<Matrix> {
    if d.ncols() == 0 {
        return Ok(crate::linalg::zeros(d.nrows(), d.nrows()));
    }
    let dtd = Lu::new(&(d.transpose() * d), "D'D in the γ lower bound")?;
    Ok(d * dtd.solve(&d.transpose().to_owned()))
}

/// σ̄(m) (0 for an empty matrix).
fn largest_singular_value(m: &Matrix) -> Result<f64> {
    Ok(singular_values(m)?.first().copied().unwrap_or(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::RiccatiFailure;
    use crate::linalg::{from_row_slice, zeros};
    use crate::lti::TimeDomain;

    /// A test with optimum 3.7 whose solvers fail at exactly γ = 8 (the first level).
    fn test_failing_at_eight(gamma: f64) -> Result<std::result::Result<f64, Infeasibility>> {
        Ok(if gamma == 8.0 {
            Err(Infeasibility::ControlRiccati(RiccatiFailure::SolverFailed { detail: "QZ".into() }))
        } else if gamma > 3.7 {
            Ok(gamma)
        } else {
            Err(Infeasibility::ControlNotNonnegative { min_eigenvalue: -1.0 })
        })
    }

    /// The closed loop a feasible level certifies: a static gain of 3.7.
    fn static_loop(_: &f64) -> Result<StateSpace> {
        let d = from_row_slice(1, 1, &[3.7]);
        StateSpace::new(zeros(0, 0), zeros(0, 1), zeros(1, 0), d, TimeDomain::Discrete { ts: 1.0 })
    }

    /// A level at which the solvers fail is moved aside and decided there; taken as
    /// infeasible it would lift the bracket's lower end to 8, above the optimum.
    #[test]
    fn a_solver_failure_is_stepped_around_not_taken_as_infeasible() {
        let opt = bisect(1.0, 8.0, test_failing_at_eight, static_loop).unwrap();
        assert!(opt.gamma > 3.7 && opt.gamma < 3.7 * (1.0 + GAMMA_RELATIVE_TOLERANCE), "γ = {}", opt.gamma);
        assert!(opt.lower <= 3.7, "lower end {}", opt.lower);
    }

    /// Infeasibility verdicts and solver failures are told apart.
    #[test]
    fn solver_failures_are_not_verdicts() {
        let failed = Infeasibility::FilterRiccati(RiccatiFailure::SolverFailed { detail: "QZ".into() });
        let circle = Infeasibility::FilterRiccati(RiccatiFailure::UnitCircleEigenvalues { closest_modulus: 1.0 });
        assert!(!failed.is_verdict());
        assert!(circle.is_verdict());
        assert!(Infeasibility::Coupling { spectral_radius: 2.0, gamma_squared: 1.0 }.is_verdict());
    }
}
