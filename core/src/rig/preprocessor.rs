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
use crate::linalg::{Matrix, block, from_row_slice, sub, zeros};
use crate::lti::{StateSpace, TimeDomain};
use crate::preview::Channels;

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

/// The unweighted plant of Fig. 10.11 from Gc: inputs [r, r̃], outputs [r − θs; IMotorrot].
pub fn generalised_plant(gc: &StateSpace) -> Result<StateSpace> {
    let n = gc.order();
    let demand = |m: &Matrix| sub(m, 0, 2, m.nrows(), 1);
    let b = block(&[&[&zeros(n, 1), &demand(&gc.b)]]);
    let angle_c = sub(&gc.c, 0, 0, 1, n);
    let current_c = sub(&gc.c, 1, 0, 1, n);
    let c = block(&[&[&-&angle_c], &[&current_c]]);
    let dd = demand(&gc.d);
    let d = block(&[&[&from_row_slice(1, 1, &[1.0]), &-&sub(&dd, 0, 0, 1, 1)], &[&zeros(1, 1), &sub(&dd, 1, 0, 1, 1)]]);
    StateSpace::named("pre-processor plant", gc.a.clone(), b, c, d, gc.domain)
}

/// The §10.3 design: Gc, Wz = diag(We, 1), Wr = 1, N = 25, H2 feedforward.
pub fn design() -> Result<RigDesign> {
    let gc = rotary_closed_loop()?;
    let domain = TimeDomain::Discrete { ts: SAMPLE_TIME };
    let wz = StateSpace::gain(from_row_slice(2, 2, &[ERROR_WEIGHT, 0.0, 0.0, 1.0]), domain);
    let wr = StateSpace::gain(from_row_slice(1, 1, &[1.0]), domain);
    RigDesign::new(&generalised_plant(&gc)?, CHANNELS, Some(wz), None, wr, PREVIEW)
}
