//! A rig design in the form every front end reads: the `preview synth` design JSON of an
//! H2 output-feedback preview problem at the rig's 1 ms, and its efficient synthesis
//! (thesis ch. 4) with the low-order controller K̄ of (4.42).

use super::pid::SAMPLE_TIME;
use crate::design::{Design, DesignWeights, Inputs, Levels, Method, Norm, Outputs, Plant, Synthesis, Weight};
use crate::error::{Error, Result};
use crate::h2::PreviewController;
use crate::linalg::to_rows;
use crate::lti::{StateSpace, TransferFunction};
use crate::preview::Channels;
use crate::preview::Information;

/// A rig preview design as the `preview synth` design JSON (docs/cli.md), so that the page
/// and the command line synthesise exactly what the rig runs run.
#[derive(Debug, Clone)]
pub struct RigDesign {
    pub design: Design,
}

/// A synthesised rig design: its H2 norm, γ%,imp and low-order controller K̄ (4.42).
#[derive(Debug, Clone)]
pub struct Synthesised {
    pub h2_norm: f64,
    pub gamma_imp_percent: f64,
    pub controller: PreviewController,
}

impl RigDesign {
    /// An H2 output-feedback design of the unweighted plant `g` (inputs [r, w, u],
    /// outputs [z, y]) with Wz, Ww, Wr and N.
    pub fn new(
        g: &StateSpace,
        channels: Channels,
        wz: Option<StateSpace>,
        ww: Option<StateSpace>,
        wr: StateSpace,
        preview: usize,
    ) -> Result<Self> {
        let ts = g.domain.sample_time().ok_or_else(|| {
            Error::input("rig design plant", "is continuous-time", "discretise the rig model at 1 ms first")
        })?;
        let plant = Plant {
            a: to_rows(g.a.as_ref()),
            b: to_rows(g.b.as_ref()),
            c: to_rows(g.c.as_ref()),
            d: to_rows(g.d.as_ref()),
            inputs: Inputs { r: channels.r, w: channels.w, u: channels.u },
            outputs: Outputs { z: channels.z, y: channels.y },
        };
        let weights = DesignWeights { wz: wz.as_ref().map(weight), wr: Some(weight(&wr)), ww: ww.as_ref().map(weight) };
        let design = Design {
            ts,
            plant,
            weights,
            preview,
            norm: Norm::H2,
            information: Information::Output,
            gamma: None,
            method: Method::Efficient,
            setup: None,
            preview_noise: 0.0,
        };
        Ok(RigDesign { design })
    }

    /// The efficient H2 synthesis (thesis ch. 4) of the design, with K̄: the design
    /// pipeline's [`Synthesis`] (the page and `preview synth` run the same).
    pub fn synthesise(&self) -> Result<Synthesised> {
        let s = Synthesis::of(&self.design, Levels::AsAsked)?;
        let analysis = s
            .analysis
            .as_ref()
            .ok_or_else(|| Error::numerical("the rig design", "an H2 synthesis returned no cost analysis (§4.5)"))?;
        let gamma_imp_percent = analysis.gamma_imp_percent(self.design.preview);
        Ok(Synthesised { h2_norm: s.closed_loop_norm, gamma_imp_percent, controller: s.controller })
    }
}

/// A weight in the design JSON: a gain matrix, or `{A, B, C, D}`.
fn weight(w: &StateSpace) -> Weight {
    if w.order() == 0 {
        Weight::Gain(to_rows(w.d.as_ref()))
    } else {
        Weight::StateSpace {
            a: to_rows(w.a.as_ref()),
            b: to_rows(w.b.as_ref()),
            c: to_rows(w.c.as_ref()),
            d: to_rows(w.d.as_ref()),
        }
    }
}

/// A printed z-domain filter at Ts = 1 ms as a state space.
pub(crate) fn transfer_function(text: &str) -> Result<StateSpace> {
    TransferFunction::parse(text, Some(SAMPLE_TIME))?.to_state_space()
}
