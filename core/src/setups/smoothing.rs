//! Fixed-lag smoothing as the dual of a preview problem (thesis §1.4.6; that section is
//! among the missing pages, and §1.2 only states the duality, so this is the standard
//! construction, e.g. Kailath, Sayed and Hassibi 2000 ch. 10 for the smoother and the
//! transposition of the generalised regulator for the duality).
//!
//! A signal model G with white (H2) or worst-case (H∞) input w has outputs `[s; y0]`;
//! the measurement is `y = y0 + Nv·v`. A causal filter F gives ŝ(k) from y(0), …, y(k)
//! as an estimate of s(k − N), the signal N samples late. The error map
//!
//! ```text
//! E = [Φ·Gs − F·Gy,  −F·Nv]   (from [w; v] to s(k−N) − ŝ(k))
//! ```
//!
//! has the norms of its transpose `E' = [Gs'·Φ − Gy'·F'; −Nv'·F']`, which is a preview
//! control problem: the previewed input r (dim s) enters the transposed model
//! `G' = (A', [Cs', Cy'], B', [Ds', Dy'])` delayed by N, the control u = F'·r (dim y)
//! drives it, and `z = [Gs'·Φr − Gy'·u; Nv'·u]` (signs absorbed into u). The controller
//! knows r ahead and the plant state it drives, so the efficient full-information
//! preview synthesis solves it; its optimal H2 norm squared is the smoother's error
//! variance (the trace of its steady-state error covariance with unit-intensity w and
//! v), and the H∞ norm its worst-case error gain.

use super::{GeneralisedSetup, ensure_discrete, ensure_rows};
use crate::error::{Error, Result};
use crate::linalg::{block, sub, transpose, zeros};
use crate::lti::StateSpace;
use crate::preview::{Channels, Weights};

/// The fixed-lag smoothing problem (module documentation).
#[derive(Debug, Clone)]
pub struct Smoothing {
    /// The discrete signal model, w → `[s; y0]`.
    pub g: StateSpace,
    /// The number of G's first outputs that are the estimated signal s.
    pub estimated: usize,
    /// Nv (dim y × lv): how the measurement noise v enters y = y0 + Nv·v.
    pub noise: crate::linalg::Matrix,
}

impl Smoothing {
    /// The dual preview problem (module documentation): inputs `[r, u]` (dim s, dim y),
    /// outputs `z = [B'x' + Ds'r_d + Dy'u; Nv'u]`, no w and no measurement.
    pub fn generalised(&self, field: &str) -> Result<GeneralisedSetup> {
        let g = &self.g;
        ensure_discrete(g, &format!("{field}.G"))?;
        let (ls, outs, lw) = (self.estimated, g.outputs(), g.inputs());
        if ls == 0 || ls >= outs {
            return Err(Error::input(
                format!("{field}.estimated"),
                format!("is {ls} but G has {outs} outputs"),
                "G's outputs are [s; y]: name how many are the estimated signal s (at least 1, leaving at least one measurement)",
            ));
        }
        let q = outs - ls;
        ensure_rows(&self.noise, &format!("{field}.noise"), q, "measurement")?;
        let n = g.order();
        let lv = self.noise.ncols();
        let (ds, dy) = (sub(&g.d, 0, 0, ls, lw), sub(&g.d, ls, 0, q, lw));
        let plant = StateSpace::named(
            "smoothing dual plant",
            transpose(&g.a),
            transpose(&g.c),
            block(&[&[&transpose(&g.b)], &[&zeros(lv, n)]]),
            block(&[&[&transpose(&ds), &transpose(&dy)], &[&zeros(lv, ls), &transpose(&self.noise)]]),
            g.domain,
        )?;
        let channels = Channels { r: ls, w: 0, u: q, z: lw + lv, y: 0 };
        Ok(GeneralisedSetup { plant, channels, weights: Weights::default() })
    }
}
