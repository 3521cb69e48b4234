//! The general preview problem of thesis Fig. 1.5 / eq. (3.1) (stated in docs/formulation.md).
//!
//! A [`PreviewProblem`] holds the weighted plant G (inputs `[r, w, u]`, outputs `[z, y]`,
//! with Wz and Ww already absorbed), the outer previewed-signal weight Wr and the preview
//! length N. The brute-force route assembles the augmented generalised plant P of order
//! ng + N·lr + nr from it; the efficient routes of chapters 4 and 6 work on the partitions
//! of G and Wr directly and never form P.

mod assemble;
mod weights;

pub(crate) use assemble::shift_register;
pub use assemble::{AugmentedDims, AugmentedPlant, MAX_BRUTE_FORCE_ORDER};
pub use weights::{Weights, absorb, check_outer};

use crate::error::{Error, Result, short};
use crate::linalg::balance::unscale_columns;
use crate::linalg::{Matrix, ensure_finite, eye, sub};
use crate::lti::{StateSpace, TimeDomain};
use crate::regulator::GeneralisedPlant;

/// What the controller measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Information {
    /// The state [x_g; x_p; x_r] and the exogenous input [η_r; w] (thesis §4.2, §6.2).
    #[serde(rename = "full")]
    Full,
    /// The measurement y and the previewed signal r(k) (§4.3, §6.3); with no y (q = 0)
    /// this is the feedforward problem of §4.4.
    #[serde(rename = "output")]
    Output,
}

/// Signal dimensions of the preview problem (docs/formulation.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Channels {
    /// Previewable input r (lr).
    pub r: usize,
    /// Non-previewable input w (lw).
    pub w: usize,
    /// Control u (m).
    pub u: usize,
    /// Regulated output z (p).
    pub z: usize,
    /// Measurement y (q); 0 for a feedforward (§4.4, §6.4) or full-information problem.
    pub y: usize,
}

impl Channels {
    /// Checks that r, u and z are not empty: a preview problem needs a previewable input,
    /// a control and a regulated output.
    pub fn validate(&self) -> Result<()> {
        for (size, field, what) in [
            (self.r, "plant.inputs.r", "a previewable input r"),
            (self.u, "plant.inputs.u", "a control input u"),
            (self.z, "plant.outputs.z", "a regulated output z"),
        ] {
            if size == 0 {
                return Err(Error::input(
                    field,
                    format!("is 0, but a preview problem needs {what}"),
                    format!("set {field} to at least 1"),
                ));
            }
        }
        Ok(())
    }
}

/// The preview problem: weighted plant, Wr and N.
#[derive(Debug, Clone)]
pub struct PreviewProblem {
    /// G with Wz and Ww absorbed: inputs `[r, w, u]`, outputs `[z, y]`, discrete.
    pub g: StateSpace,
    pub channels: Channels,
    /// The outer weight Wr (lr × lr): r = Wr·η_r.
    pub wr: StateSpace,
    /// The preview length N ≥ 0.
    pub preview: usize,
    /// The unit the design counts η_r in, a power of two: the design's Wr is
    /// `eta_unit`·[`PreviewProblem::wr`], so its closed loop from η_r is `eta_unit` times
    /// this problem's. 1 unless the design's Wr lay outside the range the syntheses
    /// multiply in (docs/robustness.md): the efficient H2 synthesis separates its cost
    /// by it, the efficient H∞ synthesis counts w in it too
    /// ([`PreviewProblem::in_one_exogenous_unit`]), the brute force refuses it
    /// ([`PreviewProblem::require_unit_eta`]).
    pub eta_unit: f64,
}

/// The partitions of G named as in eq. (3.1).
#[derive(Debug, Clone)]
pub struct PlantPartitions {
    pub ag: Matrix,
    pub b1gr: Matrix,
    pub b1gw: Matrix,
    pub b2g: Matrix,
    pub c1g: Matrix,
    pub d11gr: Matrix,
    pub d11gw: Matrix,
    pub d12: Matrix,
    pub c2g: Matrix,
    pub d21gr: Matrix,
    pub d21gw: Matrix,
    pub d22g: Matrix,
}

impl PlantPartitions {
    /// G as a generalised plant with `w` as its only exogenous input (inputs `[w, u]`,
    /// outputs `[z, y]`): the plant on which (A1g)–(A6g) are checked (§4.2.2, §6.3.2).
    pub fn disturbance_plant(&self, domain: TimeDomain) -> Result<GeneralisedPlant> {
        GeneralisedPlant::from_blocks(
            self.ag.clone(),
            self.b1gw.clone(),
            self.b2g.clone(),
            self.c1g.clone(),
            self.c2g.clone(),
            self.d11gw.clone(),
            self.d12.clone(),
            self.d21gw.clone(),
            self.d22g.clone(),
            domain,
        )
    }
}

impl PreviewProblem {
    /// A preview problem from an already weighted plant `g` (inputs `[r, w, u]`, outputs
    /// `[z, y]`), the outer weight `wr` and the preview length N, after checking that `g`
    /// is discrete with finite entries, its dimensions match `channels`, r, u and z are
    /// not empty, and Wr is `lr × lr` and outer ([`check_outer`]).
    pub fn new(g: StateSpace, channels: Channels, wr: StateSpace, preview: usize) -> Result<Self> {
        check_plant(&g, channels)?;
        check_outer(&wr, channels.r, g.domain)?;
        Ok(PreviewProblem { g, channels, wr, preview, eta_unit: 1.0 })
    }

    /// An error naming `weights.Wr` when η_r is counted in another unit than the
    /// design's, for the syntheses (`what`) that cannot take it: the brute force carries
    /// Wr in its augmented plant, and the H∞ synthesis takes w in the same unit
    /// ([`PreviewProblem::in_one_exogenous_unit`]).
    pub fn require_unit_eta(&self, what: &str) -> Result<()> {
        if self.eta_unit == 1.0 {
            return Ok(());
        }
        Err(Error::input(
            "weights.Wr",
            format!(
                "its largest entry is about 2^{} in size, outside the range {what} multiplies in (1e-75 to 1e75): only the efficient syntheses rescale Wr exactly",
                self.eta_unit.log2()
            ),
            "express r in units that keep Wr's entries between 1e-75 and 1e75, or use \"method\": \"efficient\"",
        ))
    }

    /// The problem with w counted in the unit of η_r as well: G's w columns divided by
    /// [`PreviewProblem::eta_unit`], which becomes 1. With every exogenous input in one
    /// unit, the closed loop of any controller is the design's divided by it, so H∞
    /// levels scale exactly (the H∞ worst case weighs r against w, so η_r alone cannot be
    /// rescaled as in the H2 cost). The same problem when the unit is 1; an error naming
    /// `weights.Wr` when a w entry would fall below the normal doubles (2.2e-308) or
    /// above `largest`, the largest entry the synthesis multiplies.
    pub fn in_one_exogenous_unit(&self, largest: f64) -> Result<Self> {
        let unit = self.eta_unit;
        if unit == 1.0 {
            return Ok(self.clone());
        }
        let w = self.channels.r..self.channels.r + self.channels.w;
        let units: Vec<f64> = (0..self.g.b.ncols()).map(|j| if w.contains(&j) { unit } else { 1.0 }).collect();
        let lost = [&self.g.b, &self.g.d].into_iter().any(|m| {
            let outside = |x: f64| x != 0.0 && !(x.is_normal() && x.abs() <= largest);
            w.clone().any(|j| (0..m.nrows()).any(|i| outside(m[(i, j)] / unit)))
        });
        if lost {
            return Err(Error::input(
                "weights.Wr",
                format!(
                    "its largest entry is about 2^{} in size: the H∞ worst case weighs r against w, so w is counted in Wr's unit too, and there w's entries would lie outside the range the synthesis multiplies in (2.2e-308 to {})",
                    unit.log2(),
                    short(largest)
                ),
                "express r and w in units closer to each other, or design for \"norm\": \"h2\", whose cost separates r from w",
            ));
        }
        let g = StateSpace {
            b: unscale_columns(&self.g.b, &units),
            d: unscale_columns(&self.g.d, &units),
            ..self.g.clone()
        };
        Ok(PreviewProblem { g, eta_unit: 1.0, ..self.clone() })
    }

    /// A preview problem from the unweighted plant and its [`Weights`]: Wz and Ww are
    /// absorbed into G ([`absorb`]); a missing Wr is the identity.
    pub fn weighted(g: StateSpace, channels: Channels, weights: &Weights, preview: usize) -> Result<Self> {
        check_plant(&g, channels)?;
        let g = absorb(&g, channels, weights.wz.as_ref(), weights.ww.as_ref())?;
        let wr = weights.wr.clone().unwrap_or_else(|| StateSpace::gain(eye(channels.r), g.domain));
        Self::new(g, channels, wr, preview)
    }

    /// The partitions of G, eq. (3.1).
    pub fn partitions(&self) -> PlantPartitions {
        let Channels { r, w, u, z, y } = self.channels;
        let g = &self.g;
        let n = g.order();
        PlantPartitions {
            ag: g.a.clone(),
            b1gr: sub(&g.b, 0, 0, n, r),
            b1gw: sub(&g.b, 0, r, n, w),
            b2g: sub(&g.b, 0, r + w, n, u),
            c1g: sub(&g.c, 0, 0, z, n),
            d11gr: sub(&g.d, 0, 0, z, r),
            d11gw: sub(&g.d, 0, r, z, w),
            d12: sub(&g.d, 0, r + w, z, u),
            c2g: sub(&g.c, z, 0, y, n),
            d21gr: sub(&g.d, z, 0, y, r),
            d21gw: sub(&g.d, z, r, y, w),
            d22g: sub(&g.d, z, r + w, y, u),
        }
    }
}

/// The checks on the plant shared by [`PreviewProblem::new`] and
/// [`PreviewProblem::weighted`].
fn check_plant(g: &StateSpace, channels: Channels) -> Result<()> {
    let Channels { r, w, u, z, y } = channels;
    if !g.domain.is_discrete() {
        return Err(Error::input(
            "plant",
            "the plant is continuous-time",
            "discretise it first (zero-order hold or Tustin) and give its sample time Ts",
        ));
    }
    for (m, field) in [(&g.a, "plant.A"), (&g.b, "plant.B"), (&g.c, "plant.C"), (&g.d, "plant.D")] {
        ensure_finite(m, field)?;
    }
    channels.validate()?;
    if g.inputs() != r + w + u {
        return Err(Error::dimension(
            "plant.inputs",
            format!("r + w + u = {} columns of B and D", r + w + u),
            format!("{} columns", g.inputs()),
            "make plant.inputs {r, w, u} add up to the number of columns of B and D, ordered [r, w, u]",
        ));
    }
    if g.outputs() != z + y {
        return Err(Error::dimension(
            "plant.outputs",
            format!("z + y = {} rows of C and D", z + y),
            format!("{} rows", g.outputs()),
            "make plant.outputs {z, y} add up to the number of rows of C and D, ordered [z, y]",
        ));
    }
    Ok(())
}
