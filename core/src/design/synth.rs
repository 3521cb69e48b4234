//! `preview synth`: from a [`Design`] to its [`SynthesisResult`] (docs/cli.md).
//!
//! `"method": "efficient"` prints the [`Synthesis`] of [`super::pipeline`] (the page
//! and the rig run the same one). `"method": "brute-force"` assembles the augmented plant P of docs/formulation.md and runs the
//! generalised regulator of [`crate::regulator`] on it (thesis §4.2.1, §4.3.1, §6.2.1,
//! §6.3.1). The efficient route runs the H2 synthesis of chapter 4 ([`crate::h2`]:
//! plant-sized Riccati equations, the low-order controller K̄ of (4.42) and the cost
//! analysis of §4.5) and the H∞ synthesis of chapters 6–7 ([`crate::hinf`]: the recursive
//! reduction of Algorithm 6.1, Algorithm 6.2 with the low-order K̄ of (6.79), γ_low of
//! Lemma 7.5 and the optimal-γ search that steps around point-set failures, §7.3).
//! A design with noisy preview (`setup.preview_noise` > 0) is always brute force: the
//! full-order H2 controller of [`super::noisy`].

use super::check::{ControlLaw, HinfCheck, check_hinf};
use super::noisy;
use super::pipeline::{HinfLevels, Levels, Synthesis};
use super::units::IoScaling;
use super::{
    Controller, Design, H2Summary, HinfSummary, Method, Norm, PointSetLevel, RiccatiSummary, SignalBlock,
    SynthesisResult,
};
use crate::error::{Result, short};
use crate::hinf;
use crate::linalg::Matrix;
use crate::lti::StateSpace;
use crate::preview::{AugmentedDims, Information, PreviewProblem};
use crate::regulator::{
    GAMMA_RELATIVE_TOLERANCE, GeneralisedPlant, HinfFullInformation, HinfOutputFeedback, h2_full_information,
    h2_output_feedback, hinf_full_information, hinf_output_feedback, optimal_hinf_full_information,
    optimal_hinf_output_feedback,
};

/// Synthesises the controller a design asks for. `clock` returns the time in seconds
/// from any fixed origin (e.g. `std::time::Instant` natively, `performance.now()/1000`
/// in a browser); the result's `seconds` is the time the synthesis took by it.
pub fn synthesise(design: &Design, clock: &dyn Fn() -> f64) -> Result<SynthesisResult> {
    let start = clock();
    let problem = design.to_problem()?;
    // The method-specific routes leave `seconds` at 0; it is set here, once, for all.
    let mut result = match design.method {
        Method::Efficient => efficient(design, &problem),
        Method::BruteForce => brute_force(design, &problem),
    }?;
    result.seconds = clock() - start;
    result.check_finite()?;
    Ok(result)
}

/// The regulator's plant for `problem` (full-information variant when asked).
/// The augmented plant of `problem` in the working units of its controls and
/// measurements, with those units (a brute-force controller is brought back by them).
fn regulator_plant(problem: &PreviewProblem) -> Result<(GeneralisedPlant, AugmentedDims, IoScaling)> {
    let units = IoScaling::of(problem);
    let p = units.apply(problem).augmented()?;
    Ok((p.generalised_plant()?, p.dims, units))
}

/// The block sizes of the augmented plant of `problem` (docs/formulation.md), without forming it.
fn preview_dims(problem: &PreviewProblem) -> AugmentedDims {
    let ch = problem.channels;
    AugmentedDims {
        ng: problem.g.order(),
        np: problem.preview * ch.r,
        nr: problem.wr.order(),
        eta_r: ch.r,
        w: ch.w,
        u: ch.u,
        z: ch.z,
        y: ch.y,
    }
}

/// The input blocks of a full-information gain: `[x_g; x_p; x_r; η_r; w]`.
fn full_information_inputs(d: &AugmentedDims) -> Vec<SignalBlock> {
    vec![
        SignalBlock::new("x_g", d.ng),
        SignalBlock::new("x_p", d.np),
        SignalBlock::new("x_r", d.nr),
        SignalBlock::new("eta_r", d.eta_r),
        SignalBlock::new("w", d.w),
    ]
}

/// The input blocks `[x_g; x_p; x_r; η_r; w]` of `problem`'s full-information gain.
pub fn full_information_blocks(problem: &PreviewProblem) -> Vec<SignalBlock> {
    full_information_inputs(&preview_dims(problem))
}

/// The input blocks of the full-order output-feedback controller: `[y; r(k)]`.
fn output_feedback_inputs(d: &AugmentedDims) -> Vec<SignalBlock> {
    vec![SignalBlock::new("y", d.y), SignalBlock::new("r(k)", d.eta_r)]
}

/// The input blocks of the low-order controller K̄ of (4.42): `[y; r(k−N); …; r(k)]`.
fn low_order_inputs(problem: &PreviewProblem) -> Vec<SignalBlock> {
    let ch = problem.channels;
    vec![SignalBlock::new("y", ch.y), SignalBlock::new("r(k-N);...;r(k)", (problem.preview + 1) * ch.r)]
}

/// The efficient synthesis (chapters 4–7) as the command line prints it: the
/// [`Synthesis`] of the design projected onto its JSON.
fn efficient(design: &Design, problem: &PreviewProblem) -> Result<SynthesisResult> {
    let s = Synthesis::of_problem(design, problem, Levels::AsAsked)?;
    let kbar = s.controller.state_space();
    let (controller, law) = match &s.full_information_gain {
        Some(gain) => {
            (Controller::full_information(gain, full_information_blocks(problem)), ControlLaw::FullInformation(gain))
        }
        None => (Controller::output_feedback(&kbar, low_order_inputs(problem)), ControlLaw::LowOrder(&kbar)),
    };
    let riccati = s.riccati.iter().map(RiccatiSummary::from).collect();
    Ok(match (&s.hinf, &s.analysis) {
        (Some(levels), _) => {
            let check = check_hinf(problem, design.information, levels, &law)?;
            hinf_result(design, levels, controller, riccati, check)
        }
        (None, analysis) => SynthesisResult {
            closed_loop_norm: s.closed_loop_norm,
            h2: analysis.as_ref().map(|a| H2Summary {
                zero_preview: a.zero_preview_norm(),
                infinite_preview: Some(a.infinite_preview_norm()),
                gamma_imp_percent: Some(a.gamma_imp_percent(problem.preview)),
            }),
            hinf: None,
            controller,
            riccati,
            seconds: 0.0,
            notes: Vec::new(),
        },
    })
}

/// The result of an efficient H∞ synthesis, with notes on the search and on every level
/// stepped around (§7.3).
fn hinf_result(
    design: &Design,
    levels: &HinfLevels,
    controller: Controller,
    riccati: Vec<RiccatiSummary>,
    check: HinfCheck,
) -> SynthesisResult {
    let gamma = levels.gamma;
    let mut notes = Vec::new();
    if let Some(opt) = levels.optimum.filter(|_| design.gamma.is_none()) {
        notes.push(format!(
            "gamma is the smallest level found feasible by bisection up from gamma_low (thesis Lemma 7.5), to a relative {:e}: the optimum lies in [{}, {}]; the controller achieves gamma",
            hinf::GAMMA_RELATIVE_TOLERANCE,
            short(opt.lower),
            short(gamma),
        ));
    }
    if let Some(asked) = design.gamma.filter(|&g| g != gamma) {
        notes.push(format!(
            "gamma = {} is a point-set failure of the reduction (thesis §7.3); the controller is the central one at the level {} beside it",
            short(asked),
            short(gamma)
        ));
    }
    if !levels.stepped_around.is_empty() {
        notes.push(format!(
            "{} level(s) of gamma gave no verdict because a reduction step or the reduced Riccati equation was singular there (thesis §7.3); they were stepped around and are listed in hinf.point_set_failures",
            levels.stepped_around.len()
        ));
    }
    notes.extend(check.notes);
    SynthesisResult {
        closed_loop_norm: gamma,
        h2: None,
        hinf: Some(HinfSummary {
            gamma,
            gamma_low: Some(levels.gamma_low),
            lower: levels.optimum.map(|o| o.lower),
            checked_norm: check.closed_loop_norm,
            lower_confirmed: check.lower_confirmed,
            point_set_failures: levels
                .stepped_around
                .iter()
                .map(|f| PointSetLevel { gamma: f.gamma, detail: f.detail.clone() })
                .collect(),
        }),
        controller,
        riccati,
        seconds: 0.0,
        notes,
    }
}

fn brute_force(design: &Design, problem: &PreviewProblem) -> Result<SynthesisResult> {
    if design.noisy_preview() {
        return noisy_h2(design, problem);
    }
    let (p, dims, units) = regulator_plant(problem)?;
    match design.norm {
        Norm::H2 => brute_force_h2(design, &p, &dims, &units),
        Norm::Hinf => brute_force_hinf(design, &p, &dims, &units),
    }
}

/// The optimal H2 norm and controller for `p` with the design's information, and the
/// summaries of the Riccati equations solved for them.
fn h2_solve(
    p: &GeneralisedPlant,
    dims: &AugmentedDims,
    units: &IoScaling,
    information: Information,
) -> Result<(f64, Controller, Vec<RiccatiSummary>)> {
    Ok(match information {
        Information::Full => {
            let fi = h2_full_information(p)?;
            let riccati = vec![RiccatiSummary::from(&fi.riccati)];
            let gain = units.restore_gain(&fi.gain.matrix());
            (fi.norm, Controller::full_information(&gain, full_information_inputs(dims)), riccati)
        }
        Information::Output => {
            let of = h2_output_feedback(p)?;
            let riccati =
                vec![RiccatiSummary::from(&of.full_information.riccati), RiccatiSummary::from(&of.estimation_riccati)];
            let controller = units.restore_controller(&of.controller);
            (of.norm, Controller::output_feedback(&controller, output_feedback_inputs(dims)), riccati)
        }
    })
}

/// The summaries of an H∞ output-feedback design's two equations.
fn hinf_output_feedback_riccati(of: &HinfOutputFeedback) -> Vec<RiccatiSummary> {
    vec![RiccatiSummary::from(&of.full_information.riccati), RiccatiSummary::from(&of.filter_riccati)]
}

/// H2 at N and, by a second brute-force solve, at N = 0.
fn brute_force_h2(
    design: &Design,
    p: &GeneralisedPlant,
    dims: &AugmentedDims,
    units: &IoScaling,
) -> Result<SynthesisResult> {
    let (norm, controller, riccati) = h2_solve(p, dims, units, design.information)?;
    let zero_preview = if design.preview == 0 {
        norm
    } else {
        let (p0, dims0, units0) = regulator_plant(&design.to_problem_with_preview(0)?)?;
        h2_solve(&p0, &dims0, &units0, design.information)?.0
    };
    Ok(SynthesisResult {
        closed_loop_norm: norm,
        h2: Some(H2Summary { zero_preview, infinite_preview: None, gamma_imp_percent: None }),
        hinf: None,
        controller,
        riccati,
        seconds: 0.0,
        notes: vec![
            "h2.infinite_preview and h2.gamma_imp_percent are null: they come from the low-order analysis of thesis §4.5 (eqs. 4.48, 4.49), which \"method\": \"brute-force\" does not run".to_string(),
        ],
    })
}

/// Noisy preview ([`super::noisy`]): the full-order H2 controller on `[y; r(k) + σ·n(k)]`
/// at N and, by a second brute-force solve with the same σ, the cost at N = 0.
fn noisy_h2(design: &Design, problem: &PreviewProblem) -> Result<SynthesisResult> {
    let sigma = design.preview_noise;
    let solved = noisy::solve(problem, sigma)?;
    let zero_preview = if design.preview == 0 { solved.norm } else { noisy::cost(design, 0, sigma)? };
    let order = solved.controller.order();
    let inputs = vec![SignalBlock::new("y", problem.channels.y), SignalBlock::new("r(k)+σn(k)", problem.channels.r)];
    Ok(SynthesisResult {
        closed_loop_norm: solved.norm,
        h2: Some(H2Summary { zero_preview, infinite_preview: None, gamma_imp_percent: None }),
        hinf: None,
        controller: Controller::output_feedback(&solved.controller, inputs),
        riccati: solved.riccati.iter().map(RiccatiSummary::from).collect(),
        seconds: 0.0,
        notes: vec![
            noisy::describe(sigma, order),
            "closed_loop_norm is ‖T[η_r; w; n]→z‖₂ with the preview noise n among the inputs; h2.zero_preview is the same cost at N = 0 with the same σ; h2.infinite_preview and h2.gamma_imp_percent are null: the low-order analysis of thesis §4.5 assumes exact preview".to_string(),
        ],
    })
}

/// H∞ at the design's γ, or at the optimum found by bisection.
fn brute_force_hinf(
    design: &Design,
    p: &GeneralisedPlant,
    dims: &AugmentedDims,
    units: &IoScaling,
) -> Result<SynthesisResult> {
    let fi_riccati = |fi: &HinfFullInformation| vec![RiccatiSummary::from(&fi.riccati)];
    // The controllers in the user's units, as the JSON gives them.
    let full_information =
        |gain: &Matrix| Controller::full_information(&units.restore_gain(gain), full_information_inputs(dims));
    let output_feedback =
        |k: &StateSpace| Controller::output_feedback(&units.restore_controller(k), output_feedback_inputs(dims));
    // The optimum's bracket and certified closed-loop norm (GammaOptimum) come with a search.
    let (gamma, controller, riccati, optimum) = match (design.gamma, design.information) {
        (Some(g), Information::Full) => {
            let fi = hinf_full_information(p, g)?.map_err(|why| why.into_error(g))?;
            (g, full_information(&fi.gain.matrix()), fi_riccati(&fi), None)
        }
        (Some(g), Information::Output) => {
            let of = hinf_output_feedback(p, g)?.map_err(|why| why.into_error(g))?;
            let riccati = hinf_output_feedback_riccati(&of);
            (g, output_feedback(&of.controller), riccati, None)
        }
        (None, Information::Full) => {
            let opt = optimal_hinf_full_information(p)?;
            (
                opt.gamma,
                full_information(&opt.design.gain.matrix()),
                fi_riccati(&opt.design),
                Some((opt.lower, opt.closed_loop_norm)),
            )
        }
        (None, Information::Output) => {
            let opt = optimal_hinf_output_feedback(p)?;
            let riccati = hinf_output_feedback_riccati(&opt.design);
            (opt.gamma, output_feedback(&opt.design.controller), riccati, Some((opt.lower, opt.closed_loop_norm)))
        }
    };
    let mut notes = vec![
        "hinf.gamma_low is null: γ_low of thesis Lemma 7.5 comes from the efficient analysis, which \"method\": \"brute-force\" does not run".to_string(),
    ];
    if design.gamma.is_none() {
        notes.push(format!(
            "gamma is the optimal level found by bisection, to a relative {GAMMA_RELATIVE_TOLERANCE:e}; the controller achieves it"
        ));
    }
    Ok(SynthesisResult {
        closed_loop_norm: gamma,
        h2: None,
        hinf: Some(HinfSummary {
            gamma,
            gamma_low: None,
            lower: optimum.map(|(lower, _)| lower),
            checked_norm: optimum.map(|(_, norm)| norm),
            lower_confirmed: None,
            point_set_failures: Vec::new(),
        }),
        controller,
        riccati,
        seconds: 0.0,
        notes,
    })
}
