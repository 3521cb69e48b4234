//! The noisy-preview block of the view (`setup.preview_noise` σ > 0,
//! [`crate::design::noisy`]): what the design is (the brute-force full-order H2
//! controller on `[y; r(k) + σ·n(k)]`, thesis §4.3.1, §11.2) and how the benefit of
//! preview, J(0) − J(N), falls as the noise grows, on a grid of multiples of the design's
//! σ at the design's N.

use crate::design::{Design, Levels, Method, Synthesis, noisy};
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// The multiples of the design's σ the benefit is shown for.
pub const SIGMA_MULTIPLES: [f64; 5] = [0.0, 0.1, 0.3, 1.0, 3.0];

/// The largest augmented order ng + N·lr + nr for which the benefit is computed. Of
/// the ten costs, J(0) is of order ng + nr, σ = 0 is the efficient design and J(N) at
/// the design's own σ is the design: three brute-force solves of this order remain,
/// each about 3 ms at the preset's order 11 and 12 ms at order 21 natively on the dev
/// build, the table 20–40 ms in the page at order 11 (docs/setups.md), so larger orders
/// would hold up every edit.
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

/// What the page shows for a noisy-preview design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct NoisyPreview {
    pub sigma: f64,
    /// The order of the full-order controller, ng + N·lr + nr.
    pub controller_order: usize,
    /// The benefit of preview at [`SIGMA_MULTIPLES`] of σ; empty when the order is above
    /// [`MAX_BENEFIT_ORDER`].
    pub benefit: Vec<BenefitPoint>,
    /// The time computing `benefit` took, ms.
    pub benefit_ms: f64,
}

/// The block of `design` whose synthesis `main` has the norm J(N) at its own σ, `None`
/// without preview noise; a note joins `notes` when the benefit is too costly to
/// compute on every edit. `clock_ms` reads a clock in milliseconds.
pub fn noisy_preview(
    design: &Design,
    main: &Synthesis,
    notes: &mut Vec<String>,
    clock_ms: &dyn Fn() -> f64,
) -> Result<Option<NoisyPreview>> {
    if !design.noisy_preview() {
        return Ok(None);
    }
    let (sigma, order) = (design.preview_noise, main.controller.order());
    notes.push(noisy::describe(sigma, order));
    notes.push("its poles are all the full-order controller's, and the step responses and Play run it with n = 0; the zeros and the preview gains are not shown: it reads no window of preview taps, its preview acts through its state".into());
    let start = clock_ms();
    let benefit = if order <= MAX_BENEFIT_ORDER {
        SIGMA_MULTIPLES.iter().map(|&f| point(design, main, f * sigma)).collect::<Result<_>>()?
    } else {
        notes.push(format!(
            "the benefit of preview against σ is not shown: it takes brute-force solves of order {order} on every edit, shown up to order {MAX_BENEFIT_ORDER}"
        ));
        Vec::new()
    };
    Ok(Some(NoisyPreview { sigma, controller_order: order, benefit, benefit_ms: clock_ms() - start }))
}

/// J(0) and J(N) of `design` with preview noise `sigma`: without noise both from the
/// efficient design (its §4.5 analysis gives J(0)), at the design's σ J(N) from `main`.
fn point(design: &Design, main: &Synthesis, sigma: f64) -> Result<BenefitPoint> {
    let (zero_preview_norm, norm) = if sigma == 0.0 {
        let exact = Design { preview_noise: 0.0, method: Method::Efficient, ..design.clone() };
        let s = Synthesis::of(&exact, Levels::AsAsked)?;
        let analysis = s.analysis.as_ref().ok_or_else(|| {
            Error::numerical("the benefit of preview", "the efficient H2 design came without its §4.5 analysis")
        })?;
        (analysis.zero_preview_norm(), s.closed_loop_norm)
    } else {
        let norm = if sigma == design.preview_noise {
            main.closed_loop_norm
        } else {
            noisy::cost(design, design.preview, sigma)?
        };
        (noisy::cost(design, 0, sigma)?, norm)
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
