//! Mixed sensitivity with preview (thesis §1.4.4; the text of that section is among the
//! missing pages, so this is the standard S/KS/T formulation, e.g. Skogestad and
//! Postlethwaite 2005 §3.8 and §9.3, with the reference previewed).
//!
//! The feedback loop measures `y = G u + d` (d an output disturbance, the exogenous w)
//! and follows the delayed reference:
//!
//! ```text
//! e  = Φr − (G u + d)         from d: −S;  from r: S·Φ in the feedback part
//! z  = [WS·e; WKS·u; WT·G u]  from d: −WS·S, −WKS·KS, −WT·T
//! y  = G u + d
//! ```
//!
//! so the closed loop from d to z is the stacked, weighted S, KS and T of the feedback
//! loop, and the previewed reference adds the tracking path. It is the tracking setup
//! with `Do = I` and the complementary-sensitivity output G u appended; H2 and H∞ both
//! use the efficient syntheses.

use super::tracking::{Role, Tracking};
use super::{GeneralisedSetup, ensure_square};
use crate::error::Result;
use crate::linalg::{block, eye, sub, zeros};
use crate::lti::{StateSpace, append};
use crate::preview::{Channels, Weights};

/// The mixed-sensitivity problem (module documentation).
#[derive(Debug, Clone)]
pub struct MixedSensitivity {
    /// The discrete plant, u → y (p outputs).
    pub g: StateSpace,
    /// WS, on the error e (the sensitivity S), p × p (`"We"` in the design JSON).
    pub ws: StateSpace,
    /// WKS, on u (KS), m × m (`"Wu"` in the design JSON).
    pub wks: StateSpace,
    /// WT, on G u (the complementary sensitivity T), p × p; `None` leaves T unweighted
    /// and out of z.
    pub wt: Option<StateSpace>,
    /// Wr, shaping the reference (p × p).
    pub wr: StateSpace,
}

impl MixedSensitivity {
    /// The generalised plant: inputs `[r, d, u]`, outputs `[e; u; G u; y]` (G u only with
    /// WT) before the weight `Wz = diag(WS, WKS, WT)`.
    pub fn generalised(&self, field: &str) -> Result<GeneralisedSetup> {
        let p = self.g.outputs();
        let tracking = Tracking {
            role: Role::Tracking,
            g: self.g.clone(),
            previewed_inputs: 0,
            we: self.ws.clone(),
            wu: self.wks.clone(),
            wr: self.wr.clone(),
            output_disturbance: eye(p),
            measurement_noise: zeros(p, 0),
            measured: true,
        };
        let base = tracking.generalised(field)?;
        let Some(wt) = &self.wt else { return Ok(base) };
        ensure_square(wt, &format!("{field}.WT"), p, "one channel per output of G")?;
        let ch = base.channels;
        let s = &base.plant;
        let (n, ins, zu) = (s.order(), s.inputs(), ch.z);
        // G u = y − d: the measurement row without the disturbance columns.
        let (cy, mut dy) = (sub(&s.c, zu, 0, p, n), sub(&s.d, zu, 0, p, ins));
        dy.as_mut().submatrix_mut(0, ch.r, p, p).fill(0.0);
        let plant = StateSpace::named(
            "mixed-sensitivity plant",
            s.a.clone(),
            s.b.clone(),
            block(&[&[&sub(&s.c, 0, 0, zu, n)], &[&cy], &[&sub(&s.c, zu, 0, p, n)]]),
            block(&[&[&sub(&s.d, 0, 0, zu, ins)], &[&dy], &[&sub(&s.d, zu, 0, p, ins)]]),
            s.domain,
        )?;
        let wz = append(&[&self.ws, &self.wks, wt])?;
        let channels = Channels { z: ch.z + p, ..ch };
        Ok(GeneralisedSetup { plant, channels, weights: Weights { wz: Some(wz), ..base.weights } })
    }
}
