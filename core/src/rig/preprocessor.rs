//! The rotary-motor preview pre-processor (thesis §10.3, Fig. 10.11, Table 10.6): a
//! feedforward H2 preview controller K (§4.4: no measurement y) that turns the previewed
//! steering demand r into a modified demand r̃ for the existing PID loop Gc, so that the
//! rotary angle follows Φr.
//!
//! ```text
//! inputs  [r (1): demanded angle (rad);  u (1): r̃, the demand fed to Gc]
//! z1 = We·(Φr − θs)      We = 1e3 (§10.3.2)
//! z2 = IMotorrot         the rotary motor current (A), unweighted (Table 10.6)
//! ```
//!
//! Wr = 1 (with N = 25 "the choice of Wr has no impact on the control", Corollary 4.10).
//! The linear motors are not part of the design; in the runs they are driven open loop
//! from the force demands and act on the rotary loop as disturbances (the curb strikes).

use super::design::RigDesign;
use super::model::{RigModel, Signal};
use super::pid::{RotaryPid, SAMPLE_TIME, closed_loop};
use crate::error::Result;
use crate::linalg::sub;
use crate::lti::StateSpace;
use crate::preview::Channels;
use crate::setups::{Preprocessing, scalar_gain};

/// The preview length of §10.3.2.
pub const PREVIEW: usize = 25;
/// The angle-error weight We of §10.3.2 (per rad).
pub const ERROR_WEIGHT: f64 = 1e3;
/// The outputs of Gc used here.
pub const GC_OUTPUTS: [Signal; 2] = [Signal::RotaryAngle, Signal::RotaryCurrent];
/// Signal sizes of the pre-processor problem (feedforward: no y, no w).
pub const CHANNELS: Channels = Channels { r: 1, w: 0, u: 1, z: 2, y: 0 };

/// Gc of the pre-processor problem: inputs [IMotorl, IMotorr, θd], outputs [θs, IMotorrot].
pub fn rotary_closed_loop() -> Result<StateSpace> {
    closed_loop(&RigModel::thesis(), &RotaryPid::thesis(), &GC_OUTPUTS, SAMPLE_TIME)
}

/// The §10.3 problem as an instance of the general pre-processing setup: Gc from the
/// demand θd to [θs, IMotorrot], θs tracked with We = 1e3, the current costed with
/// weight 1, the demand itself not costed, Wr = 1.
pub fn preprocessing(gc: &StateSpace) -> Preprocessing {
    let demand = StateSpace { b: sub(&gc.b, 0, 2, gc.order(), 1), d: sub(&gc.d, 0, 2, gc.outputs(), 1), ..gc.clone() };
    let domain = gc.domain;
    Preprocessing {
        gc: demand,
        tracked: 1,
        we: scalar_gain(ERROR_WEIGHT, 1, domain),
        wc: scalar_gain(1.0, 1, domain),
        wu: None,
        wr: scalar_gain(1.0, 1, domain),
    }
}

/// The unweighted plant of Fig. 10.11 from Gc: inputs [r, r̃], outputs [r − θs; IMotorrot].
pub fn generalised_plant(gc: &StateSpace) -> Result<StateSpace> {
    Ok(preprocessing(gc).generalised("rig pre-processor")?.plant)
}

/// The §10.3 design: Gc, Wz = diag(We, 1), Wr = 1, N = 25, H2 feedforward.
pub fn design() -> Result<RigDesign> {
    let s = preprocessing(&rotary_closed_loop()?).generalised("rig pre-processor")?;
    let wr = s.weights.wr.unwrap_or_else(|| scalar_gain(1.0, 1, s.plant.domain));
    RigDesign::new(&s.plant, s.channels, s.weights.wz, None, wr, PREVIEW)
}
