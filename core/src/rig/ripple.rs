//! Linear-motor force ripple (§10.1.4, Fig. 10.9): the force-current gain varies by about
//! ±10 % along the motor track. The thesis gives only the amplitude; we model it as a
//! sinusoid of the motor position with a 100 mm period (the motors travel about ±0.11 m
//! for ±100° of steering, so a run crosses a few periods, giving the slowly varying error
//! of Fig. 10.3), the right motor a quarter period out of phase with the left.
//!
//! The effective current of a motor at position x is
//! I_eff = I·(1 + a·sin(2π·x/λ + φ)), a multiplicative input perturbation (§10.2.3);
//! [`frozen_ripple_loop`] is the force loop with the gains frozen at given values, for the
//! stability check at the corners of the ±10 % box.

use super::model::check_plant;
use crate::error::Result;
use crate::h2::PreviewController;
use crate::linalg::{block, from_row_slice, hstack, sub, vstack, zeros};
use crate::lti::{StateSpace, lft};
use std::f64::consts::PI;

/// The force ripple of the two linear motors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceRipple {
    /// Relative amplitude a (0.1 for ±10 %).
    pub amplitude: f64,
    /// Period λ along the track (m).
    pub period: f64,
    /// Phase φ of [left, right] (rad).
    pub phase: [f64; 2],
}

impl ForceRipple {
    /// ±10 %, 100 mm period, quarter-period offset between the motors.
    pub fn thesis() -> Self {
        ForceRipple { amplitude: 0.1, period: 0.1, phase: [0.0, PI / 2.0] }
    }

    /// The gain factor 1 + a·sin(2πx/λ + φ) of motor `side` (0 left, 1 right) at `position` (m).
    pub fn gain(&self, side: usize, position: f64) -> f64 {
        1.0 + self.amplitude * (2.0 * PI * position / self.period + self.phase[side]).sin()
    }
}

/// The force feedback loop with the linear-motor gains frozen at `gains` (the extremes of
/// the ripple), from the rotary demand θd to [Ftl, Ftr]: Gc with its currents scaled,
/// closed by K̄'s measurement channels (previewed input at zero). Its poles show whether
/// the loop survives the multiplicative perturbation (§10.2.3).
pub fn frozen_ripple_loop(gc: &StateSpace, controller: &PreviewController, gains: [f64; 2]) -> Result<StateSpace> {
    check_plant(gc, 4, 4, "frozen-ripple loop plant")?;
    let k = controller.state_space();
    let q = controller.measurements;
    let k_y = StateSpace { b: sub(&k.b, 0, 0, k.order(), q), d: sub(&k.d, 0, 0, k.outputs(), q), ..k };
    let n = gc.order();
    let mut scale = zeros(2, 2);
    scale[(0, 0)] = gains[0];
    scale[(1, 1)] = gains[1];
    let bu = &sub(&gc.b, 0, 0, n, 2) * &scale;
    let bth = sub(&gc.b, 0, 2, n, 1);
    // P: inputs [θd; u], outputs [Ftl, Ftr; y = xl, xr, Ftl, Ftr, θd].
    let cf = sub(&gc.c, 0, 0, 2, n);
    let cx = sub(&gc.c, 2, 0, 2, n);
    let p = StateSpace::named(
        "frozen-ripple loop",
        gc.a.clone(),
        hstack(&[&bth, &bu]),
        vstack(&[&cf, &cx, &cf, &zeros(1, n)]),
        block(&[&[&zeros(6, 1), &zeros(6, 2)], &[&from_row_slice(1, 1, &[1.0]), &zeros(1, 2)]]),
        gc.domain,
    )?;
    lft(&p, &k_y, q, 2)
}
