//! Preview pre-processing (thesis §1.4.5; the design of §10.3, Fig. 10.11).
//!
//! An existing closed loop Gc (a plant with its feedback controller, e.g. a PID) takes a
//! demand u (m) and has outputs `[zt; zc]`: the first lr follow the demand, the rest are
//! costed (currents, forces). A feedforward preview controller K turns the previewed
//! reference r into the demand u fed to Gc, so that zt follows Φr:
//!
//! ```text
//! e = Φr − zt,   z = [We·e; Wc·zc; Wu·u (when Wu is given)]
//! ```
//!
//! with no measurement (the feedforward problem of §4.4 / §6.4): the existing loop is
//! left as it is, and K only reshapes its demand. Gc must be stable. The efficient
//! syntheses apply.

use super::wiring::rows;
use super::{GeneralisedSetup, ensure_discrete, ensure_square};
use crate::error::{Error, Result};
use crate::linalg::{eye, sub, zeros};
use crate::lti::{StateSpace, append};
use crate::preview::{Channels, Weights};

/// The pre-processing problem (module documentation).
#[derive(Debug, Clone)]
pub struct Preprocessing {
    /// The discrete closed loop, demand u → `[zt; zc]`.
    pub gc: StateSpace,
    /// lr, the number of Gc's first outputs that follow the reference.
    pub tracked: usize,
    /// We, on e (lr × lr).
    pub we: StateSpace,
    /// Wc, on the costed outputs zc.
    pub wc: StateSpace,
    /// Wu, on the demand u, when it is costed.
    pub wu: Option<StateSpace>,
    /// Wr, shaping the reference (lr × lr).
    pub wr: StateSpace,
}

impl Preprocessing {
    fn check(&self, field: &str) -> Result<()> {
        ensure_discrete(&self.gc, &format!("{field}.G"))?;
        let (lr, outs) = (self.tracked, self.gc.outputs());
        if lr == 0 || lr > outs {
            return Err(Error::input(
                format!("{field}.tracked"),
                format!("is {lr} but the closed loop G has {outs} outputs"),
                "name how many of G's first outputs follow the reference (at least 1)",
            ));
        }
        ensure_square(&self.we, &format!("{field}.We"), lr, "one channel per tracked output")?;
        ensure_square(&self.wc, &format!("{field}.Wc"), outs - lr, "one channel per costed output")?;
        if let Some(wu) = &self.wu {
            ensure_square(wu, &format!("{field}.Wu"), self.gc.inputs(), "one channel per demand")?;
        }
        ensure_square(&self.wr, &format!("{field}.Wr"), lr, "one channel per tracked output")
    }

    /// The generalised plant of Fig. 10.11: inputs `[r, u]`, outputs `[e; zc; u]` (u only
    /// with Wu), no measurement.
    pub fn generalised(&self, field: &str) -> Result<GeneralisedSetup> {
        self.check(field)?;
        let gc = &self.gc;
        let (n, m, lr) = (gc.order(), gc.inputs(), self.tracked);
        let pc = gc.outputs() - lr;
        let with_u = self.wu.is_some();
        let (ct, cc) = (sub(&gc.c, 0, 0, lr, n), sub(&gc.c, lr, 0, pc, n));
        let (dt, dc) = (sub(&gc.d, 0, 0, lr, m), sub(&gc.d, lr, 0, pc, m));
        let mu = if with_u { m } else { 0 };
        let plant = StateSpace::named(
            "pre-processing plant",
            gc.a.clone(),
            rows(&[&[&zeros(n, lr), &gc.b]]),
            rows(&[&[&-&ct], &[&cc], &[&zeros(mu, n)]]),
            rows(&[&[&eye(lr), &-&dt], &[&zeros(pc, lr), &dc], &[&zeros(mu, lr), &sub(&eye(m), 0, 0, mu, m)]]),
            gc.domain,
        )?;
        let channels = Channels { r: lr, w: 0, u: m, z: lr + pc + mu, y: 0 };
        let mut weights = vec![&self.we, &self.wc];
        weights.extend(self.wu.as_ref());
        let wz = append(&weights)?;
        Ok(GeneralisedSetup { plant, channels, weights: Weights { wz: Some(wz), wr: Some(self.wr.clone()), ww: None } })
    }
}
