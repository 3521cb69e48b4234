//! `preview synth`: from a [`Design`] to its [`SynthesisResult`] (DESIGN §5).
//!
//! `"method": "brute-force"` assembles the augmented plant P of DESIGN §1 and runs the
//! generalised regulator of [`crate::regulator`] on it (thesis §4.2.1, §4.3.1, §6.2.1,
//! §6.3.1). `"method": "efficient"` (chapters 4 and 6) is not part of this build yet and
//! is refused with an error that says to use brute force.

use super::{Controller, Design, H2Summary, HinfSummary, Information, Method, Norm, SignalBlock, SynthesisResult};
use crate::error::{Error, Result};
use crate::preview::{AugmentedDims, PreviewProblem};
use crate::regulator::{
    GAMMA_RELATIVE_TOLERANCE, GeneralizedPlant, h2_full_information, h2_output_feedback, hinf_full_information,
    hinf_output_feedback, optimal_hinf_full_information, optimal_hinf_output_feedback,
};

/// Synthesises the controller a design asks for. `clock` returns the time in seconds
/// from any fixed origin (e.g. `std::time::Instant` natively, `performance.now()/1000`
/// in a browser); the result's `seconds` is the time the synthesis took by it.
pub fn synthesize(design: &Design, clock: &dyn Fn() -> f64) -> Result<SynthesisResult> {
    let start = clock();
    let problem = design.to_problem()?;
    let mut result = match design.method {
        Method::Efficient => Err(Error::input(
            "method",
            "\"efficient\" (the default) is not available in this build yet",
            "set \"method\": \"brute-force\" (practical up to an augmented order of about 1000)",
        )),
        Method::BruteForce => brute_force(design, &problem),
    }?;
    result.seconds = clock() - start;
    Ok(result)
}

/// The regulator's plant for `problem` (full-information variant when asked).
fn regulator_plant(problem: &PreviewProblem) -> Result<(GeneralizedPlant, AugmentedDims)> {
    let p = problem.augmented()?;
    Ok((p.generalized_plant()?, p.dims))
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

/// The input blocks of the full-order output-feedback controller: `[y; r(k)]`.
fn output_feedback_inputs(d: &AugmentedDims) -> Vec<SignalBlock> {
    vec![SignalBlock::new("y", d.y), SignalBlock::new("r(k)", d.eta_r)]
}

fn brute_force(design: &Design, problem: &PreviewProblem) -> Result<SynthesisResult> {
    let (p, dims) = regulator_plant(problem)?;
    match design.norm {
        Norm::H2 => brute_force_h2(design, &p, &dims),
        Norm::Hinf => brute_force_hinf(design, &p, &dims),
    }
}

/// The optimal H2 norm and controller for `p` with the design's information.
fn h2_solve(p: &GeneralizedPlant, dims: &AugmentedDims, information: Information) -> Result<(f64, Controller)> {
    Ok(match information {
        Information::Full => {
            let fi = h2_full_information(p)?;
            (fi.norm, Controller::full_information(&fi.gain.matrix(), full_information_inputs(dims)))
        }
        Information::Output => {
            let of = h2_output_feedback(p)?;
            (of.norm, Controller::output_feedback(&of.controller, output_feedback_inputs(dims)))
        }
    })
}

/// H2 at N and, by a second brute-force solve, at N = 0.
fn brute_force_h2(design: &Design, p: &GeneralizedPlant, dims: &AugmentedDims) -> Result<SynthesisResult> {
    let (norm, controller) = h2_solve(p, dims, design.information)?;
    let zero_preview = if design.preview == 0 {
        norm
    } else {
        let (p0, dims0) = regulator_plant(&design.to_problem_with_preview(0)?)?;
        h2_solve(&p0, &dims0, design.information)?.0
    };
    Ok(SynthesisResult {
        closed_loop_norm: norm,
        h2: Some(H2Summary { zero_preview, infinite_preview: None, gamma_imp_percent: None }),
        hinf: None,
        controller,
        seconds: 0.0,
        notes: vec![
            "h2.infinite_preview and h2.gamma_imp_percent are null: they come from the low-order analysis of thesis §4.5 (eqs. 4.48, 4.49), which \"method\": \"brute-force\" does not run".to_string(),
        ],
    })
}

/// H∞ at the design's γ, or at the optimum found by bisection.
fn brute_force_hinf(design: &Design, p: &GeneralizedPlant, dims: &AugmentedDims) -> Result<SynthesisResult> {
    let (gamma, controller) = match (design.gamma, design.information) {
        (Some(g), Information::Full) => {
            let fi = hinf_full_information(p, g)?.map_err(|why| why.into_error(g))?;
            (g, Controller::full_information(&fi.gain.matrix(), full_information_inputs(dims)))
        }
        (Some(g), Information::Output) => {
            let of = hinf_output_feedback(p, g)?.map_err(|why| why.into_error(g))?;
            (g, Controller::output_feedback(&of.controller, output_feedback_inputs(dims)))
        }
        (None, Information::Full) => {
            let opt = optimal_hinf_full_information(p)?;
            (opt.gamma, Controller::full_information(&opt.design.gain.matrix(), full_information_inputs(dims)))
        }
        (None, Information::Output) => {
            let opt = optimal_hinf_output_feedback(p)?;
            (opt.gamma, Controller::output_feedback(&opt.design.controller, output_feedback_inputs(dims)))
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
        hinf: Some(HinfSummary { gamma, gamma_low: None }),
        controller,
        seconds: 0.0,
        notes,
    })
}
