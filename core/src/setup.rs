//! High-level preview problem setups: a plant G and its weights arranged into the
//! generalised plant of docs/formulation.md, so that a user states the control problem, not the
//! partitioned state-space matrices.
//!
//! Two structures are provided, both with the non-previewable input
//! `w = [w_o; v]` (an output disturbance on zg and measurement noise on y, either may be
//! empty), the regulated output `z = [We·e; Wu·u]` and the measurement `y = zg + Do·w_o +
//! Dv·v` (or no measurement at all, the feedforward problem of §4.4):
//!
//! - **Tracking** (thesis ch. 8, Fig. 8.1/8.2; App. B, Fig. B.2): G maps u to zg and zg
//!   must follow the delayed reference, `e = Φr − (zg + Do·w_o)`, so lr = dim zg.
//!   With `We = 1000`, `Wu = 1`, `Wr = 1` and G of (8.1) this is the Table 8.1 problem.
//! - **Disturbance rejection** (thesis Fig. 1.5, the toolbox's DistRejPrevSys): G maps
//!   `[r; u]` to zg, its first lr inputs being the previewed disturbance (for a state-space
//!   G the columns of B and D they occupy are the disturbance's input matrices), and
//!   `e = zg + Do·w_o` is to be kept small.
//!
//! The result is the plant with inputs `[r, w, u]` and outputs `[e; u; y]` before weighting,
//! its [`Channels`], and the [`Weights`] `Wz = diag(We, Wu)`, `Wr`, from which
//! [`PreviewProblem::weighted`] builds the problem.

use crate::error::{Error, Result};
use crate::linalg::{Matrix, block, eye, sub, zeros};
use crate::lti::{StateSpace, TimeDomain, append};
use crate::preview::{Channels, PreviewProblem, Weights};

/// Which of the two structures of the module documentation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SetupKind {
    /// `e = Φr − zg` (Fig. 8.1/8.2).
    Tracking,
    /// r is a previewed disturbance entering G; `e = zg`.
    Disturbance,
}

/// A tracking or disturbance-rejection problem stated by its plant and weights.
#[derive(Debug, Clone)]
pub struct Setup {
    pub kind: SetupKind,
    /// The discrete plant: inputs `u` (tracking) or `[r; u]` (disturbance), outputs zg.
    pub g: StateSpace,
    /// Disturbance rejection: how many of G's inputs are the previewed disturbance r
    /// (the first ones). Ignored for tracking, where lr = dim zg.
    pub previewed_inputs: usize,
    /// The error weight We (dim zg square).
    pub we: StateSpace,
    /// The control weight Wu (dim u square).
    pub wu: StateSpace,
    /// The outer weight Wr on the previewed signal (lr square).
    pub wr: StateSpace,
    /// Do (dim zg × lo): how the output disturbance w_o enters zg (and hence e and y).
    pub output_disturbance: Matrix,
    /// Dv (dim zg × lv): how the measurement noise v enters y.
    pub measurement_noise: Matrix,
    /// Whether the controller measures y = zg + …; `false` is the feedforward problem.
    pub measured: bool,
}

/// The generalised plant a [`Setup`] describes, before weighting.
#[derive(Debug, Clone)]
pub struct GeneralisedSetup {
    /// Inputs `[r, w_o, v, u]`, outputs `[e; u; y]`.
    pub plant: StateSpace,
    pub channels: Channels,
    /// `Wz = diag(We, Wu)`, `Wr`; no Ww (w is shaped by Do and Dv).
    pub weights: Weights,
}

impl Setup {
    /// The number lr of previewed channels.
    pub fn previewed(&self) -> usize {
        match self.kind {
            SetupKind::Tracking => self.g.outputs(),
            SetupKind::Disturbance => self.previewed_inputs,
        }
    }

    /// The number m of controls.
    pub fn controls(&self) -> usize {
        match self.kind {
            SetupKind::Tracking => self.g.inputs(),
            SetupKind::Disturbance => self.g.inputs().saturating_sub(self.previewed_inputs),
        }
    }

    /// Checks the sizes of every part against G; `field` names the setup in errors.
    fn check(&self, field: &str) -> Result<()> {
        let p = self.g.outputs();
        if !self.g.domain.is_discrete() {
            return Err(Error::input(
                format!("{field}.G"),
                "is continuous",
                "discretise it first (give a discretisation method)",
            ));
        }
        if self.kind == SetupKind::Disturbance && self.previewed_inputs >= self.g.inputs() {
            return Err(Error::input(
                format!("{field}.previewed_inputs"),
                format!("is {} but G has only {} inputs", self.previewed_inputs, self.g.inputs()),
                "G's inputs are [r; u]: leave at least one input for the control u",
            ));
        }
        if self.kind == SetupKind::Disturbance && self.previewed_inputs == 0 {
            return Err(Error::input(
                format!("{field}.previewed_inputs"),
                "is 0",
                "name how many of G's first inputs are the previewed disturbance (at least 1)",
            ));
        }
        let square = |w: &StateSpace, name: &str, n: usize, role: &str| {
            if w.inputs() == n && w.outputs() == n {
                Ok(())
            } else {
                Err(Error::dimension(
                    format!("{field}.{name}"),
                    format!("{n}×{n} ({role})"),
                    format!("{}×{}", w.outputs(), w.inputs()),
                    format!("give {name} {n} inputs and {n} outputs, or one transfer function for every channel"),
                ))
            }
        };
        square(&self.we, "We", p, "one channel per output of G")?;
        square(&self.wu, "Wu", self.controls(), "one channel per control")?;
        square(&self.wr, "Wr", self.previewed(), "one channel per previewed signal")?;
        for (m, name) in [(&self.output_disturbance, "disturbance"), (&self.measurement_noise, "noise")] {
            if m.nrows() != p {
                return Err(Error::dimension(
                    format!("{field}.{name}"),
                    format!("{p} rows (one per output of G)"),
                    format!("{} rows", m.nrows()),
                    "give one row per output of G, or a number for the same gain on every output",
                ));
            }
        }
        Ok(())
    }

    /// The generalised plant (module documentation); `field` (e.g. `"setup"`) names the
    /// setup in errors.
    pub fn generalised(&self, field: &str) -> Result<GeneralisedSetup> {
        self.check(field)?;
        let g = &self.g;
        let (n, p, m) = (g.order(), g.outputs(), self.controls());
        let lr = self.previewed();
        let (lo, lv) = (self.output_disturbance.ncols(), self.measurement_noise.ncols());
        let q = if self.measured { p } else { 0 };
        let ld = g.inputs() - m; // the previewed columns of G (0 for tracking)
        let (bd, bu) = (sub(&g.b, 0, 0, n, ld), sub(&g.b, 0, ld, n, m));
        let (dd, du) = (sub(&g.d, 0, 0, p, ld), sub(&g.d, 0, ld, p, m));
        let d_o = &self.output_disturbance;
        let dv = &self.measurement_noise;
        // zg as a row block on [x | r, w_o, v, u].
        let (zg_r, b_r) = match self.kind {
            SetupKind::Tracking => (zeros(p, lr), zeros(n, lr)),
            SetupKind::Disturbance => (dd, bd),
        };
        let zg_d = block(&[&[&zg_r, d_o, &zeros(p, lv), &du]]);
        let (e_c, e_d) = match self.kind {
            SetupKind::Tracking => (-&g.c, block(&[&[&eye(p), &zeros(p, lo + lv + m)]]) - &zg_d),
            SetupKind::Disturbance => (g.c.clone(), zg_d.clone()),
        };
        let u_d = block(&[&[&zeros(m, lr + lo + lv), &eye(m)]]);
        let y_c = sub(&g.c, 0, 0, q, n);
        let y_d = sub(&(&zg_d + &block(&[&[&zeros(p, lr + lo), dv, &zeros(p, m)]])), 0, 0, q, lr + lo + lv + m);
        let plant = StateSpace::named(
            "setup plant",
            g.a.clone(),
            block(&[&[&b_r, &zeros(n, lo + lv), &bu]]),
            block(&[&[&e_c], &[&zeros(m, n)], &[&y_c]]),
            block(&[&[&e_d], &[&u_d], &[&y_d]]),
            g.domain,
        )?;
        let channels = Channels { r: lr, w: lo + lv, u: m, z: p + m, y: q };
        let weights = Weights { wz: Some(append(&[&self.we, &self.wu])?), wr: Some(self.wr.clone()), ww: None };
        Ok(GeneralisedSetup { plant, channels, weights })
    }

    /// The preview problem with preview length `preview`.
    pub fn problem(&self, field: &str, preview: usize) -> Result<PreviewProblem> {
        let s = self.generalised(field)?;
        PreviewProblem::weighted(s.plant, s.channels, &s.weights, preview)
    }
}

/// `k·I` (n × n) as a static system in `domain`.
pub fn scalar_gain(k: f64, n: usize, domain: TimeDomain) -> StateSpace {
    StateSpace::gain(faer::Scale(k) * eye(n), domain)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::from_row_slice;

    const TS: TimeDomain = TimeDomain::Discrete { ts: 0.1 };

    /// x⁺ = 0.5x + u, zg = x: a first-order lag.
    fn lag() -> StateSpace {
        StateSpace::new(
            from_row_slice(1, 1, &[0.5]),
            from_row_slice(1, 1, &[1.0]),
            from_row_slice(1, 1, &[1.0]),
            from_row_slice(1, 1, &[0.0]),
            TS,
        )
        .unwrap()
    }

    fn tracking(g: StateSpace) -> Setup {
        Setup {
            kind: SetupKind::Tracking,
            g,
            previewed_inputs: 0,
            we: scalar_gain(10.0, 1, TS),
            wu: scalar_gain(1.0, 1, TS),
            wr: scalar_gain(1.0, 1, TS),
            output_disturbance: from_row_slice(1, 1, &[2.0]),
            measurement_noise: from_row_slice(1, 1, &[0.5]),
            measured: true,
        }
    }

    /// The tracking plant's matrices, written out by hand from e = r − zg − 2w_o,
    /// y = zg + 2w_o + 0.5v, inputs [r, w_o, v, u].
    #[test]
    fn tracking_plant_matches_the_hand_derivation() {
        let s = tracking(lag()).generalised("setup").unwrap();
        assert_eq!(s.channels, Channels { r: 1, w: 2, u: 1, z: 2, y: 1 });
        let p = &s.plant;
        assert_eq!(crate::linalg::to_rows(p.b.as_ref()), vec![vec![0.0, 0.0, 0.0, 1.0]]);
        assert_eq!(crate::linalg::to_rows(p.c.as_ref()), vec![vec![-1.0], vec![0.0], vec![1.0]]);
        assert_eq!(
            crate::linalg::to_rows(p.d.as_ref()),
            vec![vec![1.0, -2.0, 0.0, 0.0], vec![0.0, 0.0, 0.0, 1.0], vec![0.0, 2.0, 0.5, 0.0]]
        );
    }

    /// Disturbance rejection: G = [Gd, Gu] with inputs [r; u]; e = zg, and without a
    /// measurement there is no y.
    #[test]
    fn disturbance_plant_routes_the_previewed_inputs_through_g() {
        let g = StateSpace::new(
            from_row_slice(1, 1, &[0.5]),
            from_row_slice(1, 2, &[3.0, 1.0]),
            from_row_slice(1, 1, &[1.0]),
            from_row_slice(1, 2, &[0.25, 0.0]),
            TS,
        )
        .unwrap();
        let setup = Setup {
            kind: SetupKind::Disturbance,
            previewed_inputs: 1,
            output_disturbance: zeros(1, 0),
            measurement_noise: zeros(1, 0),
            measured: false,
            ..tracking(g)
        };
        let s = setup.generalised("setup").unwrap();
        assert_eq!(s.channels, Channels { r: 1, w: 0, u: 1, z: 2, y: 0 });
        assert_eq!(crate::linalg::to_rows(s.plant.b.as_ref()), vec![vec![3.0, 1.0]]);
        assert_eq!(crate::linalg::to_rows(s.plant.d.as_ref()), vec![vec![0.25, 0.0], vec![0.0, 1.0]]);
        let problem = setup.problem("setup", 4).unwrap();
        assert_eq!((problem.preview, problem.channels.r, problem.g.order()), (4, 1, 1), "static weights add no states");
        let err = Setup { previewed_inputs: 2, ..setup }.generalised("setup").unwrap_err().to_string();
        assert!(err.starts_with("setup.previewed_inputs"), "{err}");
    }

    #[test]
    fn weights_of_the_wrong_size_name_their_field() {
        let setup = Setup { we: scalar_gain(1.0, 2, TS), ..tracking(lag()) };
        let err = setup.generalised("setup").unwrap_err().to_string();
        assert!(err.starts_with("setup.We"), "{err}");
    }
}
