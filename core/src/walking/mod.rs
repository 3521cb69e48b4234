//! ZMP preview control of a walking robot's centre of mass (Kajita et al. 2003) with the
//! servo formulation of Katayama et al. (1985), set up in the thesis' framework: the
//! cart-table model ([`cart_table()`]) in the `servo` setup ([`crate::setups::Servo`]), the
//! full-information H2 preview controller of Corollary 4.3 written in its summed form,
//! and a walk over a footstep plan ([`FootstepPlan`], [`walk()`]). `preview scenario
//! zmp-walking` prints [`ZmpWalking::to_json`] of [`ZmpWalking::kajita`].

mod cart_table;
mod footsteps;
mod walk;

pub use cart_table::cart_table;
pub use footsteps::FootstepPlan;
pub use walk::{WalkTrace, walk};

use crate::error::{Error, Result};
use crate::h2;
use crate::linalg::to_rows;
use crate::lti::StateSpace;
use crate::preview::Information;
use crate::setups::{Servo, ServoGains, scalar_gain};
use serde_json::{Value, json};

/// The parameters of a ZMP preview design and its walk.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZmpWalking {
    /// The centre of mass height z_c (m).
    pub com_height: f64,
    /// g (m/s²).
    pub gravity: f64,
    /// The sample time T (s).
    pub ts: f64,
    /// The preview length N (samples).
    pub preview: usize,
    /// Qe, the weight on the squared ZMP error.
    pub qe: f64,
    /// R, the weight on the squared jerk increment.
    pub r: f64,
    /// The walk.
    pub plan: FootstepPlan,
}

/// A designed and walked ZMP controller.
#[derive(Debug, Clone)]
pub struct ZmpRun {
    pub model: StateSpace,
    pub gains: ServoGains,
    pub trace: WalkTrace,
}

impl ZmpWalking {
    /// Kajita et al. (2003): T = 5 ms, z_c = 0.814 m, g = 9.8 m/s², Qe = 1, Qx = 0,
    /// R = 10⁻⁶, 1.6 s of preview (N = 320), over [`FootstepPlan::kajita`].
    pub fn kajita() -> Self {
        ZmpWalking {
            com_height: 0.814,
            gravity: 9.8,
            ts: 0.005,
            preview: 320,
            qe: 1.0,
            r: 1e-6,
            plan: FootstepPlan::kajita(),
        }
    }

    /// The servo setup: the cart-table model with We = √Qe, Wu = √R and Δx unweighted.
    pub fn servo(&self) -> Result<Servo> {
        for (value, field) in [(self.qe, "qe"), (self.r, "r")] {
            if !(value.is_finite() && value > 0.0) {
                return Err(Error::input(
                    field,
                    format!("is {value}, not a positive number"),
                    "give a positive weight",
                ));
            }
        }
        let g = cart_table(self.com_height, self.gravity, self.ts)?;
        let domain = g.domain;
        Ok(Servo { g, we: scalar_gain(self.qe.sqrt(), 1, domain), wx: None, wu: scalar_gain(self.r.sqrt(), 1, domain) })
    }

    /// The summed-form gains Gi, Gx, Gp(1…N) of the H2-optimal full-information controller.
    pub fn gains(&self) -> Result<ServoGains> {
        let problem = self.servo()?.generalised("zmp")?.problem(self.preview)?;
        let design = h2::synthesise(&problem, Information::Full)?;
        ServoGains::from_full_information(&design.full_information, 1)
    }

    /// Designs the controller and walks the plan.
    pub fn run(&self) -> Result<ZmpRun> {
        let gains = self.gains()?;
        let model = cart_table(self.com_height, self.gravity, self.ts)?;
        let trace = walk(&model, &gains, &self.plan);
        Ok(ZmpRun { model, gains, trace })
    }

    /// The design's gains and the walk's ZMP errors as JSON.
    pub fn to_json(&self) -> Result<Value> {
        let run = self.run()?;
        let g = &run.gains;
        let preview_gains: Vec<f64> = g.preview.iter().map(|m| m[(0, 0)]).collect();
        Ok(json!({
            "ts_s": self.ts,
            "com_height_m": self.com_height,
            "gravity_m_s2": self.gravity,
            "preview": self.preview,
            "qe": self.qe,
            "r": self.r,
            "plan": self.plan,
            "integral_gain": g.integral[(0, 0)],
            "state_gain": to_rows(g.state.as_ref())[0],
            "preview_gains": preview_gains,
            "max_zmp_error_m": run.trace.max_zmp_error(),
            "rms_zmp_error_m": run.trace.rms_zmp_error(),
        }))
    }
}
