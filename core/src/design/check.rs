//! Independent checks of an efficient H∞ result, for `preview synth`: the efficient
//! syntheses decide feasibility by the existence conditions of Lemma 6.9 alone, in O(N);
//! on a problem small enough for the brute force, two checks that share none of their
//! code confirm the answer.
//!
//! - **The level.** The returned controller closed around the augmented plant P
//!   (`regulator::closed_loop`, a code path of its own) must have ‖Fl(P, K)‖∞ ≤ γ, by the
//!   LTI toolkit's boundary-eigenvalue iteration to [`CERTIFICATE_TOLERANCE`]. When it
//!   is above γ the result says so plainly, with the relative excess: the controller
//!   achieves the checked norm, not γ (the cross-check finds no such design; the note is
//!   there so that a wrong controller can never pass as right). A closed loop whose norm
//!   cannot be taken (unstable) is an error: that controller is never returned.
//! - **The bracket.** The lower end of an optimal search, the last level the existence
//!   tests refused, must be refused by the brute-force regulator on P as well (or lie at
//!   γ_low, below which Lemma 7.5 refuses every level). Otherwise the result says that
//!   γ_opt is only known to lie in [γ_low, γ].
//!
//! The checks cost O(n³) in the augmented order n, so they run up to
//! [`CHECK_MAX_ORDER`]; above it, and for a Wr the brute force cannot carry
//! ([`PreviewProblem::eta_unit`]), a note says that they did not.

use super::pipeline::HinfLevels;
use crate::error::{Error, Result, short};
use crate::linalg::{Matrix, eye, sub, vstack, zeros};
use crate::lti::{StateSpace, append, series};
use crate::preview::{Information, PreviewProblem, shift_register};
use crate::regulator::{
    CERTIFICATE_TOLERANCE, FullInformationGain, GeneralisedPlant, Infeasibility, closed_loop,
    closed_loop_full_information, hinf_full_information, hinf_output_feedback,
};

/// The largest augmented order ng + N·lr + nr checked: the output-feedback closed loop
/// then has order up to about twice this, and the checks take about 0.1 s in a release
/// build (they grow as n³).
pub const CHECK_MAX_ORDER: usize = 40;

/// What the checks found.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HinfCheck {
    /// ‖Fl(P, K)‖∞ of the returned controller; `None` when not checked.
    pub closed_loop_norm: Option<f64>,
    /// Whether the bracket's lower end is refused by the brute force too (or is γ_low);
    /// `None` when no search ran or it was not checked.
    pub lower_confirmed: Option<bool>,
    /// What a user should read with the numbers: why a check did not run or did not
    /// confirm.
    pub notes: Vec<String>,
}

/// The checks of an efficient H∞ result: `law` is the full-information gain on
/// `[x_g; x_p; x_r; η_r; w]` or K̄ of (6.79) on `[y; r(k−N); …; r(k)]`.
pub fn check_hinf(
    problem: &PreviewProblem,
    information: Information,
    levels: &HinfLevels,
    law: &ControlLaw<'_>,
) -> Result<HinfCheck> {
    if problem.eta_unit != 1.0 {
        return Ok(HinfCheck {
            notes: vec![format!(
                "hinf.checked_norm and hinf.lower_confirmed are null: Wr's entries lie outside the range the brute-force checks multiply in, so the existence conditions of thesis Lemma 6.9 decided alone, on the problem with r and w counted in the unit 2^{} (whose levels are the design's divided by it, exactly)",
                problem.eta_unit.log2()
            )],
            ..HinfCheck::default()
        });
    }
    let order = problem.augmented_order();
    if order > CHECK_MAX_ORDER {
        let bracket = levels.optimum.map_or(String::new(), |o| {
            format!(
                ", so the optimum lies in [{}, {}] only as far as they are right, and certainly in [{}, {}]",
                short(o.lower),
                short(levels.gamma),
                short(levels.gamma_low),
                short(levels.gamma)
            )
        });
        return Ok(HinfCheck {
            notes: vec![format!(
                "hinf.checked_norm and hinf.lower_confirmed are null: the augmented order {order} is above {CHECK_MAX_ORDER}, where the independent checks (the closed loop's H∞ norm, the brute force at the bracket's lower end) would cost O(n³); the existence conditions of thesis Lemma 6.9 decided alone{bracket}"
            )],
            ..HinfCheck::default()
        });
    }
    let p = problem.augmented()?.generalised_plant()?;
    let norm = checked_norm(&p, problem, law, levels.gamma)?;
    let mut check = HinfCheck { closed_loop_norm: Some(norm), ..HinfCheck::default() };
    if norm > levels.gamma * (1.0 + CERTIFICATE_TOLERANCE) {
        check.notes.push(format!(
            "hinf.checked_norm {} is above gamma by a relative {:.1e}: the controller achieves checked_norm, not gamma",
            short(norm),
            norm / levels.gamma - 1.0
        ));
    }
    if let Some(optimum) = levels.optimum {
        let (confirmed, note) = confirm_lower(&p, information, optimum.lower, levels);
        check.lower_confirmed = Some(confirmed);
        check.notes.extend(note);
    }
    Ok(check)
}

/// The control law of an efficient result, as [`check_hinf`] takes it.
pub enum ControlLaw<'a> {
    /// The gain on `[x_g; x_p; x_r; η_r; w]`.
    FullInformation(&'a Matrix),
    /// K̄ of (6.79) on `[y; r(k−N); …; r(k)]`.
    LowOrder(&'a StateSpace),
}

/// ‖Fl(P, K)‖∞; an error when it cannot be taken (an unstable closed loop).
fn checked_norm(p: &GeneralisedPlant, problem: &PreviewProblem, law: &ControlLaw<'_>, gamma: f64) -> Result<f64> {
    let closed = match law {
        ControlLaw::FullInformation(gain) => {
            let n = p.a().nrows();
            let fx = sub(gain, 0, 0, gain.nrows(), n);
            let fw = sub(gain, 0, n, gain.nrows(), gain.ncols() - n);
            closed_loop_full_information(p, &FullInformationGain { fx, fw })?
        }
        ControlLaw::LowOrder(kbar) => closed_loop(p, &with_shift_register(kbar, problem)?)?,
    };
    closed.hinf_norm(CERTIFICATE_TOLERANCE).map(|n| n.value).map_err(|e| {
        Error::numerical(
            "efficient H∞ synthesis",
            format!(
                "the controller the existence tests accept at γ = {gamma:.9e} gives a closed loop around the augmented plant whose H∞ norm cannot be taken ({e}); it is not returned"
            ),
        )
    })
}

/// K̄ on `[y; r(k−N); …; r(k)]` as a controller on `[y; r(k)]`: its N-step register of
/// r becomes N·lr states ahead of it (the delay line of docs/formulation.md).
fn with_shift_register(kbar: &StateSpace, problem: &PreviewProblem) -> Result<StateSpace> {
    let (ch, n) = (problem.channels, problem.preview);
    let domain = kbar.domain;
    let reference = if n == 0 {
        StateSpace::gain(eye(ch.r), domain)
    } else {
        let (ap, bp, _) = shift_register(n, ch.r);
        let np = n * ch.r;
        let c = vstack(&[&eye(np), &zeros(ch.r, np)]);
        let d = vstack(&[&zeros(np, ch.r), &eye(ch.r)]);
        StateSpace::new(ap, bp, c, d, domain)?
    };
    series(&append(&[&StateSpace::gain(eye(ch.y), domain), &reference])?, kbar)
}

/// Whether the brute force refuses `lower` too, and a note when it does not.
fn confirm_lower(
    p: &GeneralisedPlant,
    information: Information,
    lower: f64,
    levels: &HinfLevels,
) -> (bool, Option<String>) {
    if lower <= levels.gamma_low {
        return (true, None);
    }
    let verdict = match information {
        Information::Full => hinf_full_information(p, lower).map(|v| v.map(|_| ())),
        Information::Output => hinf_output_feedback(p, lower).map(|v| v.map(|_| ())),
    };
    match unconfirmed_because(verdict) {
        None => (true, None),
        Some(why) => {
            let note = format!(
                "hinf.lower_confirmed is false: the search's lower end {} was not confirmed, {why}; the optimum is only known to lie in [{}, {}]",
                short(lower),
                short(levels.gamma_low),
                short(levels.gamma)
            );
            (false, Some(note))
        }
    }
}

/// Why the brute force's answer at the lower end does not confirm it: `None` for a
/// verdict of infeasibility; a level found feasible, a solver failure that decides
/// nothing (e.g. a Riccati equation solved too inaccurately) or an error otherwise.
fn unconfirmed_because(verdict: Result<std::result::Result<(), Infeasibility>>) -> Option<String> {
    match verdict {
        Ok(Err(infeasible)) if infeasible.is_verdict() => None,
        Ok(Ok(())) => Some("the brute force finds it feasible".to_string()),
        Ok(Err(undecided)) => Some(format!("the brute force gives no verdict there ({undecided})")),
        Err(e) => Some(format!("the brute force fails there ({e})")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::{Design, Levels, Synthesis};
    use serde_json::json;

    /// The §1.2 SISO example as an efficient optimal H∞ design.
    fn siso(information: &str, preview: usize) -> (Design, PreviewProblem, Synthesis) {
        let design = Design::from_value(&json!({
            "Ts": 1.0,
            "plant": {"A": [[0.5]], "B": [[0.0, 1.0]], "C": [[0.55], [0.0]], "D": [[1.0, -1.0], [0.0, 1e-5]],
                      "inputs": {"r": 1, "w": 0, "u": 1}, "outputs": {"z": 2, "y": 0}},
            "preview": preview, "norm": "hinf", "information": information, "method": "efficient"
        }))
        .unwrap();
        let problem = design.to_problem().unwrap();
        let s = Synthesis::of_problem(&design, &problem, Levels::AsAsked).unwrap();
        (design, problem, s)
    }

    #[test]
    fn both_checks_pass_on_the_synthesis_own_answer() {
        for information in [Information::Full, Information::Output] {
            let name = if information == Information::Full { "full" } else { "output" };
            let (_, problem, s) = siso(name, 3);
            let levels = s.hinf.as_ref().unwrap();
            let kbar = s.controller.state_space();
            let law = match &s.full_information_gain {
                Some(gain) => ControlLaw::FullInformation(gain),
                None => ControlLaw::LowOrder(&kbar),
            };
            let check = check_hinf(&problem, information, levels, &law).unwrap();
            let norm = check.closed_loop_norm.unwrap();
            let lower = levels.optimum.unwrap().lower;
            assert!(lower <= norm && norm <= levels.gamma, "{name}: {lower} ≤ {norm} ≤ {}", levels.gamma);
            assert_eq!(check.lower_confirmed, Some(true), "{name}: {:?}", check.notes);
            assert!(check.notes.is_empty());
        }
    }

    #[test]
    fn a_controller_above_its_level_is_reported_with_its_excess() {
        let (_, problem, s) = siso("full", 3);
        let gain = s.full_information_gain.as_ref().unwrap();
        let law = ControlLaw::FullInformation(gain);
        let mut levels = s.hinf.clone().unwrap();
        let norm = check_hinf(&problem, Information::Full, &levels, &law).unwrap().closed_loop_norm.unwrap();
        levels.gamma = norm;
        assert!(check_hinf(&problem, Information::Full, &levels, &law).unwrap().notes.is_empty());
        levels.gamma = norm / (1.0 + 1e-6);
        let check = check_hinf(&problem, Information::Full, &levels, &law).unwrap();
        assert!(check.notes.iter().any(|n| n.contains("above gamma by a relative 1.0e-6")), "{:?}", check.notes);
        // The open loop (no control) is far above the level.
        let open_loop = zeros(gain.nrows(), gain.ncols());
        let check = check_hinf(&problem, Information::Full, &levels, &ControlLaw::FullInformation(&open_loop)).unwrap();
        assert!(check.closed_loop_norm.unwrap() > 1.01 * levels.gamma, "{:?}", check.closed_loop_norm);
        assert!(check.notes.iter().any(|n| n.contains("achieves checked_norm, not gamma")));
    }

    #[test]
    fn an_unstable_closed_loop_is_refused() {
        let (_, problem, s) = siso("full", 3);
        let gain = s.full_information_gain.as_ref().unwrap();
        // u = 3·x_g makes x_g⁺ = 0.5·x_g + u unstable.
        let unstable = Matrix::from_fn(gain.nrows(), gain.ncols(), |_, j| if j == 0 { 3.0 } else { 0.0 });
        let law = ControlLaw::FullInformation(&unstable);
        let err = check_hinf(&problem, Information::Full, s.hinf.as_ref().unwrap(), &law).unwrap_err().to_string();
        assert!(err.contains("it is not returned"), "{err}");
    }

    #[test]
    fn several_previewed_signals_go_through_the_shift_register() {
        let mut v: serde_json::Value =
            serde_json::from_str(include_str!("../../../tests/data/designs/h2_of_ng4_lr3_n100.json")).unwrap();
        v["preview"] = json!(3);
        v["norm"] = json!("hinf");
        v["method"] = json!("efficient");
        let design = Design::from_value(&v).unwrap();
        let problem = design.to_problem().unwrap();
        assert_eq!(problem.channels.r, 3);
        let s = Synthesis::of_problem(&design, &problem, Levels::AsAsked).unwrap();
        let kbar = s.controller.state_space();
        let levels = s.hinf.as_ref().unwrap();
        let check = check_hinf(&problem, Information::Output, levels, &ControlLaw::LowOrder(&kbar)).unwrap();
        assert!(check.closed_loop_norm.unwrap() <= levels.gamma * (1.0 + CERTIFICATE_TOLERANCE));
        assert_eq!(check.lower_confirmed, Some(true), "{:?}", check.notes);
    }

    #[test]
    fn a_lower_end_the_brute_force_accepts_is_not_confirmed() {
        let (_, problem, s) = siso("full", 3);
        let mut levels = s.hinf.clone().unwrap();
        // Claim that a level well above the optimum was found infeasible.
        levels.optimum.as_mut().unwrap().lower = 1.5 * levels.gamma;
        let gain = s.full_information_gain.as_ref().unwrap();
        let check = check_hinf(&problem, Information::Full, &levels, &ControlLaw::FullInformation(gain)).unwrap();
        assert_eq!(check.lower_confirmed, Some(false));
        assert!(check.notes.iter().any(|n| n.contains("finds it feasible") && n.contains("only known to lie in")));
    }

    #[test]
    fn only_a_verdict_of_infeasibility_confirms_the_lower_end() {
        use crate::error::RiccatiFailure;
        let decided = Infeasibility::ControlRiccati(RiccatiFailure::UnitCircleEigenvalues { closest_modulus: 1.0 });
        assert_eq!(unconfirmed_because(Ok(Err(decided))), None);
        let undecided = Infeasibility::ControlRiccati(RiccatiFailure::Inaccurate { relative_residual: 1e-6 });
        let why = unconfirmed_because(Ok(Err(undecided))).unwrap();
        assert!(why.contains("gives no verdict there"), "{why}");
        assert!(unconfirmed_because(Ok(Ok(()))).unwrap().contains("finds it feasible"));
        let failed = Err(Error::numerical("the brute force", "a test failure"));
        assert!(unconfirmed_because(failed).unwrap().contains("fails there"));
    }

    #[test]
    fn problems_above_the_order_limit_are_not_checked_and_say_so() {
        let (_, problem, s) = siso("full", CHECK_MAX_ORDER);
        let gain = s.full_information_gain.as_ref().unwrap();
        let check =
            check_hinf(&problem, Information::Full, s.hinf.as_ref().unwrap(), &ControlLaw::FullInformation(gain))
                .unwrap();
        assert_eq!((check.closed_loop_norm, check.lower_confirmed), (None, None));
        assert!(check.notes[0].contains(&format!("order {} is above {CHECK_MAX_ORDER}", CHECK_MAX_ORDER + 1)));
        let levels = s.hinf.as_ref().unwrap();
        let (lower, gamma, low) = (levels.optimum.unwrap().lower, levels.gamma, levels.gamma_low);
        let (lower, gamma, low) = (short(lower), short(gamma), short(low));
        let bracket =
            format!("lies in [{lower}, {gamma}] only as far as they are right, and certainly in [{low}, {gamma}]");
        assert!(check.notes[0].contains(&bracket), "{}", check.notes[0]);
        // At the limit itself the checks run.
        let (_, problem, s) = siso("full", CHECK_MAX_ORDER - 1);
        let gain = s.full_information_gain.as_ref().unwrap();
        let check =
            check_hinf(&problem, Information::Full, s.hinf.as_ref().unwrap(), &ControlLaw::FullInformation(gain))
                .unwrap();
        assert!(check.closed_loop_norm.is_some());
    }
}
