//! Tests of the problem family of §1.4 (`preview_core::setups`), each against the
//! property its setup exists for: zero steady-state error (integral action), the benefit
//! of preview against preview noise (uncertain preview), stability under coprime-factor
//! perturbations within the reported margin (robust tracking), the weighted S, KS and T
//! of the loop (mixed sensitivity), the rig's own pre-processor (pre-processing), and an
//! independently written Kalman fixed-lag smoother (smoothing); the efficient syntheses
//! against brute force throughout, and `preview plant` round-tripping.

#[path = "../support/mod.rs"]
mod support;

mod designs;
mod mixed_sensitivity;
mod noisy_preview;
mod plant_form;
mod preprocessing;
mod robust_tracking;
mod smoothing;
mod tracking_integral;
mod uncertain_preview;
