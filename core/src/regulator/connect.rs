//! The closed loop Fl(P, K) of the generalised regulator, and the loop transformation
//! that restores D22 ≠ 0 in a controller designed for D22 = 0. Both are the LTI
//! toolkit's interconnections ([`crate::lti::lft`], [`crate::lti::feedback`]) applied to
//! the regulator's partitions.

use super::{FullInformationGain, GeneralisedPlant};
use crate::error::Result;
use crate::linalg::{Matrix, max_abs};
use crate::lti::{FeedbackSign, StateSpace, feedback, lft};

/// The closed loop Fl(P, K) = P11 + P12 K (I − P22 K)⁻¹ P21 (thesis, Notation) for
/// u = K y, with state ordered [x; ξ] (plant, then controller).
///
/// Fails when K's inputs and outputs do not match y and u, when K's sample time differs
/// from P's, or when I − D_K D22 is singular (the loop is not well posed).
pub fn closed_loop(p: &GeneralisedPlant, k: &StateSpace) -> Result<StateSpace> {
    lft(p.system(), k, p.ny(), p.nu())
}

/// The full-information closed loop Fl(P_FI, K) for the static law u = F_x x + F_w w
/// (thesis §4.2.1, §6.2.1): `x⁺ = (A + B2 F_x) x + (B1 + B2 F_w) w`,
/// `z = (C1 + D12 F_x) x + (D11 + D12 F_w) w`.
pub fn closed_loop_full_information(p: &GeneralisedPlant, gain: &FullInformationGain) -> Result<StateSpace> {
    closed_loop(&p.full_information(), &gain.as_controller(p.domain()))
}

/// The controller for the plant with its D22 restored, from `k0` designed for D22 = 0.
///
/// The D22 = 0 plant measures ỹ = y − D22 u, so the controller is u = K0(y − D22 u): the
/// negative feedback of K0 around the static gain D22, K = K0 (I + D22 K0)⁻¹. Fails when
/// I + D22 D_K0 is singular.
pub(crate) fn absorb_d22(k0: StateSpace, d22: &Matrix) -> Result<StateSpace> {
    if max_abs(d22) == 0.0 {
        return Ok(k0);
    }
    let domain = k0.domain;
    feedback(&k0, &StateSpace::gain(d22.clone(), domain), FeedbackSign::Negative)
}
