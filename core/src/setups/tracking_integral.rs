//! Preview tracking with integral action (thesis §1.4.1, Fig. 1.7; with output feedback
//! Fig. 8.9).
//!
//! G maps the control u (m) to zg (p), which follows the delayed reference Φr. The
//! tracking error and its discrete integral I/(z − 1) are both regulated:
//!
//! ```text
//! e     = Φr − (zg + Do·w_o)            w_o: an output disturbance
//! x_i⁺  = x_i + e                       the integrator, x_i = Σ_{j<k} e(j)
//! z     = [We1·e; We2·x_i; Wu·u]
//! y     = [x_i; zg + Do·w_o] + Wn·v     v: measurement noise, Wn (2p × lv) may be non-square
//! ```
//!
//! so w = [w_o; v] enters in two places. The integrated error is measured (§8.2: with
//! output feedback the integrator state must be detectable). Because K must stabilise
//! the integrator, x_i stays bounded for every bounded input, so e → 0 for constant
//! references and constant disturbances; the ratio of We1 to We2 sets the strength of
//! the integral action (a PI analogy). The structure is Fig. 1.5's, so the efficient
//! syntheses apply.

use super::wiring::{Junctions, rows, wire};
use super::{GeneralisedSetup, ensure_discrete, ensure_rows, ensure_square};
use crate::error::Result;
use crate::linalg::{Matrix, eye, sub, zeros};
use crate::lti::{StateSpace, append};
use crate::preview::{Channels, Weights};

/// A tracking problem with integral action (module documentation).
#[derive(Debug, Clone)]
pub struct TrackingIntegral {
    /// The discrete plant, u → zg.
    pub g: StateSpace,
    /// We1, on e (p × p).
    pub we: StateSpace,
    /// We2, on the integrated error (p × p).
    pub we2: StateSpace,
    /// Wu, on u (m × m).
    pub wu: StateSpace,
    /// Wr, shaping the reference (p × p).
    pub wr: StateSpace,
    /// Do (p × lo): how the output disturbance w_o enters zg.
    pub output_disturbance: Matrix,
    /// Wn (2p × lv): how the measurement noise v enters y = [x_i; zg + Do·w_o].
    pub measurement_noise: Matrix,
    /// Whether the controller measures y; `false` leaves a full-information problem.
    pub measured: bool,
}

impl TrackingIntegral {
    fn check(&self, field: &str) -> Result<()> {
        let (p, m) = (self.g.outputs(), self.g.inputs());
        ensure_discrete(&self.g, &format!("{field}.G"))?;
        ensure_square(&self.we, &format!("{field}.We"), p, "one channel per output of G")?;
        ensure_square(&self.we2, &format!("{field}.We2"), p, "one channel per output of G")?;
        ensure_square(&self.wu, &format!("{field}.Wu"), m, "one channel per control")?;
        ensure_square(&self.wr, &format!("{field}.Wr"), p, "one channel per output of G")?;
        ensure_rows(&self.output_disturbance, &format!("{field}.disturbance"), p, "output of G")?;
        ensure_rows(&self.measurement_noise, &format!("{field}.noise"), 2 * p, "measurement [x_i; zg]")
    }

    /// The generalised plant of Fig. 1.7: inputs `[r, w_o, v, u]`, outputs
    /// `[e; x_i; u; y]` before weighting (state `[x_g; x_i]`).
    pub fn generalised(&self, field: &str) -> Result<GeneralisedSetup> {
        self.check(field)?;
        let (p, m) = (self.g.outputs(), self.g.inputs());
        let (lo, lv) = (self.output_disturbance.ncols(), self.measurement_noise.ncols());
        let q = if self.measured { 2 * p } else { 0 };
        let d_o = &self.output_disturbance;
        let integrator = StateSpace::named("integrator", eye(p), eye(p), eye(p), zeros(p, p), self.g.domain)?;
        let parts = append(&[&self.g, &integrator])?;
        let (i, o) = (eye(p), zeros(p, p));
        let wn = &self.measurement_noise;
        let (wn_i, wn_g) = (sub(wn, 0, 0, p, lv), sub(wn, p, 0, p, lv));
        // s_in = [u; e], s_out = [zg; x_i], ν = [r, w_o, v, u].
        let junctions = Junctions {
            h: rows(&[&[&zeros(m, p + lo + lv), &eye(m)], &[&i, &-d_o, &zeros(p, lv + m)]]),
            f: rows(&[&[&zeros(m, 2 * p)], &[&-&i, &o]]),
            l: sub(
                &rows(&[
                    &[&i, &-d_o, &zeros(p, lv + m)],
                    &[&zeros(p, p + lo + lv + m)],
                    &[&zeros(m, p + lo + lv), &eye(m)],
                    &[&zeros(p, p + lo), &wn_i, &zeros(p, m)],
                    &[&zeros(p, p), d_o, &wn_g, &zeros(p, m)],
                ]),
                0,
                0,
                2 * p + m + q,
                p + lo + lv + m,
            ),
            j: sub(
                &rows(&[&[&-&i, &o], &[&o, &i], &[&zeros(m, 2 * p)], &[&o, &i], &[&i, &o]]),
                0,
                0,
                2 * p + m + q,
                2 * p,
            ),
        };
        let plant = wire(&parts, &junctions)?;
        let channels = Channels { r: p, w: lo + lv, u: m, z: 2 * p + m, y: q };
        let weights =
            Weights { wz: Some(append(&[&self.we, &self.we2, &self.wu])?), wr: Some(self.wr.clone()), ww: None };
        Ok(GeneralisedSetup { plant, channels, weights })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::{from_row_slice, to_rows};
    use crate::lti::TimeDomain;
    use crate::setups::scalar_gain;

    const TS: TimeDomain = TimeDomain::Discrete { ts: 0.1 };

    /// x⁺ = 0.5x + u, zg = x, with Do = 2 and Wn = [0.1; 0.2]: the matrices written out by
    /// hand from the equations of the module documentation.
    #[test]
    fn plant_matches_the_hand_derivation() {
        let one = |v: f64| from_row_slice(1, 1, &[v]);
        let g = StateSpace::new(one(0.5), one(1.0), one(1.0), one(0.0), TS).unwrap();
        let setup = TrackingIntegral {
            g,
            we: scalar_gain(1.0, 1, TS),
            we2: scalar_gain(1.0, 1, TS),
            wu: scalar_gain(1.0, 1, TS),
            wr: scalar_gain(1.0, 1, TS),
            output_disturbance: one(2.0),
            measurement_noise: from_row_slice(2, 1, &[0.1, 0.2]),
            measured: true,
        };
        let s = setup.generalised("setup").unwrap();
        assert_eq!(s.channels, Channels { r: 1, w: 2, u: 1, z: 3, y: 2 });
        let p = &s.plant;
        // x_g⁺ = 0.5 x_g + u; x_i⁺ = x_i + r − x_g − 2 w_o.
        assert_eq!(to_rows(p.a.as_ref()), vec![vec![0.5, 0.0], vec![-1.0, 1.0]]);
        assert_eq!(to_rows(p.b.as_ref()), vec![vec![0.0, 0.0, 0.0, 1.0], vec![1.0, -2.0, 0.0, 0.0]]);
        // [e; x_i; u; x_i + 0.1v; x_g + 2 w_o + 0.2 v].
        assert_eq!(
            to_rows(p.c.as_ref()),
            vec![vec![-1.0, 0.0], vec![0.0, 1.0], vec![0.0, 0.0], vec![0.0, 1.0], vec![1.0, 0.0]]
        );
        assert_eq!(
            to_rows(p.d.as_ref()),
            vec![
                vec![1.0, -2.0, 0.0, 0.0],
                vec![0.0, 0.0, 0.0, 0.0],
                vec![0.0, 0.0, 0.0, 1.0],
                vec![0.0, 0.0, 0.1, 0.0],
                vec![0.0, 2.0, 0.2, 0.0]
            ]
        );
        let err = TrackingIntegral { measurement_noise: one(1.0), ..setup }.generalised("setup").unwrap_err();
        assert!(err.to_string().starts_with("setup.noise"), "{err}");
    }
}
