//! The power-steering test rig of thesis chapter 10 and Appendix B.2: a linear model of
//! the rig, its existing rotary PID loop, and the two preview designs of §10.2 (track-rod
//! force control) and §10.3 (rotary preview pre-processor), run at 1 kHz over synthetic
//! "standard test data".
//!
//! | module | holds |
//! |---|---|
//! | [`parameters`] | Table 10.2 with the Table 10.3 replacements, each with its source and unit |
//! | [`model`] | the sixteen equations of App. B.2 as M q̈ + D q̇ + K q = F τ, and a state space with named inputs and outputs |
//! | [`pid`] | the existing rotary PID-with-feedforward loop at 1 ms and the closed loop Gc |
//! | [`test_data`] | the seeded synthetic standard test data (20 Hz held to 1 kHz, curb strikes at 57 s and 64 s) |
//! | [`force_control`] | §10.2: the H2 output-feedback preview design of Fig. 10.6, N = 25 |
//! | [`preprocessor`] | §10.3: the H2 preview pre-processor of Fig. 10.11, N = 25 |
//! | [`ripple`] | the ±10 % position-dependent force-current gain of the linear motors (Fig. 10.9) |
//! | [`simulation`] | the 1 kHz runs (open loop, closed loop, pre-processed; with and without ripple) and their Table 10.5 / 10.7 metrics |
//! | [`scenario`] | the runs of `preview scenario rig-force` and `rig-preprocessor`, and the page presets |

pub mod force_control;
pub mod model;
pub mod parameters;
pub mod pid;
pub mod preprocessor;
pub mod ripple;
pub mod scenario;
pub mod simulation;
pub mod test_data;

pub use model::{RigModel, Signal};
pub use parameters::RigParameters;
pub use pid::{RotaryPid, closed_loop};

use crate::design::{Design, DesignWeights, Information, Inputs, Method, Norm, Outputs, Plant, Weight};
use crate::error::{Error, Result};
use crate::h2::{self, H2Design, PreviewController};
use crate::linalg::to_rows;
use crate::lti::{StateSpace, TransferFunction};
use crate::preview::Channels;

/// A rig preview design as the `preview synth` JSON of docs/cli.md (so the page and the
/// command line synthesise exactly what the scenarios run).
#[derive(Debug, Clone)]
pub struct PreviewSetup {
    pub design: Design,
}

/// A synthesised rig design: the H2 result and its low-order controller K̄ (4.42).
#[derive(Debug, Clone)]
pub struct Synthesised {
    pub h2: H2Design,
    pub controller: PreviewController,
}

impl PreviewSetup {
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
        };
        Ok(PreviewSetup { design })
    }

    /// The efficient H2 synthesis (thesis ch. 4) of the design, with K̄.
    pub fn synthesize(&self) -> Result<Synthesised> {
        let problem = self.design.to_problem()?;
        let h2 = h2::synthesize(&problem, h2::Information::Output)?;
        let controller = h2
            .output_feedback
            .as_ref()
            .map(|of| of.controller.clone())
            .expect("output-information synthesis returns a controller");
        Ok(Synthesised { h2, controller })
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
    TransferFunction::parse(text, Some(pid::SAMPLE_TIME))?.to_state_space()
}
