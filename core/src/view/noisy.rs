//! The noisy-preview block of the view (`setup.preview_noise` σ > 0,
//! [`crate::design::noisy`]): what the design is (the brute-force full-order H2
//! controller on `[y; r(k) + σ·n(k)]`, thesis §4.3.1, §11.2), and apart from the view
//! how the benefit of preview, J(0) − J(N), falls as the noise grows, on a grid of
//! multiples of the design's σ at the design's N.

use crate::design::{Design, Levels, Method, Synthesis, noisy};
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// The multiples of the design's σ the benefit is shown for.
pub const SIGMA_MULTIPLES: [f64; 5] = [0.0, 0.1, 0.3, 1.0, 3.0];

/// The largest augmented order ng + N·lr + nr for which the benefit is computed. Of
/// the ten costs, J(0) is of order ng + nr and σ = 0 is the efficient design: four
/// brute-force solves of this order remain, each about 3 ms at the preset's order 11 and
/// 12 ms at order 21 natively on the dev build (docs/setups.md). The page computes the
/// table after it has drawn the view, in the bench's worker, so it holds up no edit;
/// the limit keeps it within a fraction of a second.
pub const MAX_BENEFIT_ORDER: usize = 24;

/// The benefit of preview at one σ.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct BenefitPoint {
    pub sigma: f64,
    /// J(0): the optimal cost without preview, with this σ.
    pub zero_preview_norm: f64,
    /// J(N) at the design's N, with this σ.
    pub norm: f64,
    /// J(0) − J(N).
    pub benefit: f64,
    /// The share of J(0) preview removes, 100·(1 − J(N)/J(0)) (0 when J(0) = 0).
    pub percent: f64,
}

/// What the page shows for a noisy-preview design with its view. The benefit table is
/// computed apart ([`benefit`]): its brute-force solves would hold up every edit, so the
/// page asks for it once the view is drawn.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct NoisyPreview {
    pub sigma: f64,
    /// The order of the full-order controller, ng + N·lr + nr.
    pub controller_order: usize,
    /// Whether [`benefit`] computes the table for this design (the order is at most
    /// [`MAX_BENEFIT_ORDER`]).
    pub benefit_shown: bool,
}

/// The benefit of preview at [`SIGMA_MULTIPLES`] of a design's σ.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct Benefit {
    pub points: Vec<BenefitPoint>,
    /// The time computing it took, ms.
    pub ms: f64,
}

/// The block of `design` whose synthesis `main` is the full-order controller, `None`
/// without preview noise; a note joins `notes` when the benefit is too costly to compute.
pub fn noisy_preview(design: &Design, main: &Synthesis, notes: &mut Vec<String>) -> Option<NoisyPreview> {
    if !design.noisy_preview() {
        return None;
    }
    let (sigma, order) = (design.preview_noise, main.controller.order());
    notes.push(noisy::describe(sigma, order));
    notes.push("its poles are all the full-order controller's, and the step responses and Play run it with n = 0; the zeros and the preview gains are not shown: it reads no window of preview taps, its preview acts through its state".into());
    let benefit_shown = order <= MAX_BENEFIT_ORDER;
    if !benefit_shown {
        notes.push(too_costly(order));
    }
    Some(NoisyPreview { sigma, controller_order: order, benefit_shown })
}

/// Why the benefit is not computed at augmented order `order`.
fn too_costly(order: usize) -> String {
    format!(
        "the benefit of preview against σ is not shown: it takes brute-force solves of order {order}, shown up to order {MAX_BENEFIT_ORDER}"
    )
}

/// The benefit of preview J(0) − J(N) of a noisy-preview `design` at its N for
/// [`SIGMA_MULTIPLES`] of its σ: four brute-force solves at the augmented order and five
/// at ng + nr, and the efficient design for σ = 0. `clock_ms` reads a clock in
/// milliseconds. An error naming `setup.preview_noise` without preview noise, and naming
/// `preview` above [`MAX_BENEFIT_ORDER`].
pub fn benefit(design: &Design, clock_ms: &dyn Fn() -> f64) -> Result<Benefit> {
    if !design.noisy_preview() {
        return Err(Error::input(
            noisy::FIELD,
            "is 0 or absent, so the design has exact preview and no benefit table against σ",
            "give σ > 0 on the uncertain-preview setup",
        ));
    }
    let order = design.to_problem()?.augmented_order();
    if order > MAX_BENEFIT_ORDER {
        return Err(Error::input("preview", too_costly(order), "lower N"));
    }
    let start = clock_ms();
    let points = SIGMA_MULTIPLES.iter().map(|&f| point(design, f * design.preview_noise)).collect::<Result<_>>()?;
    Ok(Benefit { points, ms: clock_ms() - start })
}

/// J(0) and J(N) of `design` with preview noise `sigma`; without noise both from the
/// efficient design (its §4.5 analysis gives J(0)).
fn point(design: &Design, sigma: f64) -> Result<BenefitPoint> {
    let (zero_preview_norm, norm) = if sigma == 0.0 {
        let exact = Design { preview_noise: 0.0, method: Method::Efficient, ..design.clone() };
        let s = Synthesis::of(&exact, Levels::AsAsked)?;
        let analysis = s.analysis.as_ref().ok_or_else(|| {
            Error::numerical("the benefit of preview", "the efficient H2 design came without its §4.5 analysis")
        })?;
        (analysis.zero_preview_norm(), s.closed_loop_norm)
    } else {
        (noisy::cost(design, 0, sigma)?, noisy::cost(design, design.preview, sigma)?)
    };
    Ok(BenefitPoint {
        sigma,
        zero_preview_norm,
        norm,
        benefit: zero_preview_norm - norm,
        // A problem with no cost to remove (J(0) = 0) has nothing for preview to remove.
        percent: if zero_preview_norm > 0.0 { 100.0 * (1.0 - norm / zero_preview_norm) } else { 0.0 },
    })
}
