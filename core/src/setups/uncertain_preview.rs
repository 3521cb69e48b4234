//! Disturbance rejection with uncertain preview (thesis §1.4.2, Fig. 1.8).
//!
//! G maps `[d; u]` to zg (its first ld inputs are the disturbance d). The controller
//! previews r̃ = Wr·η, an approximate version of d; the disturbance that reaches G is
//!
//! ```text
//! d = Φr̃ − µ,   µ = Wµ·w_µ      the correction, not previewed
//! e = zg,   z = [We·e; Wu·u],   y = [zg + Dv·v;  µ (when the correction is measured)]
//! ```
//!
//! With `correction_measured` the disturbance is known approximately in advance and
//! exactly at the last moment: µ(k) is measured when d(k) arrives. This is Fig. 1.5
//! with r = r̃ and w = [w_µ; v], so the controller knows its delay line exactly and the
//! efficient syntheses apply; a larger Wµ makes less of the disturbance previewable.
//!
//! The thesis notes that Fig. 1.8 is not the "natural" problem in which noise is added to
//! the previewed signal at the controller's input. There the controller measures
//! `r(k) + σ·n(k)`, its delay line holds values it never saw exactly, and the preview
//! states must be estimated: no plant-sized reduction is known (thesis §11.2), and
//! [`noisy_preview_plant`] states that problem for the brute-force regulator.

use super::wiring::{Junctions, rows, wire};
use super::{GeneralisedSetup, ensure_discrete, ensure_rows, ensure_square};
use crate::error::{Error, Result};
use crate::linalg::{Matrix, eye, hstack, sub, zeros};
use crate::lti::{StateSpace, append};
use crate::preview::{Channels, PreviewProblem, Weights};
use crate::regulator::GeneralisedPlant;

/// The uncertain-preview problem of Fig. 1.8 (module documentation).
#[derive(Debug, Clone)]
pub struct UncertainPreview {
    /// The discrete plant, `[d; u]` → zg.
    pub g: StateSpace,
    /// ld, the number of G's first inputs that are the disturbance d.
    pub previewed_inputs: usize,
    /// We, on e = zg (p × p).
    pub we: StateSpace,
    /// Wu, on u (m × m).
    pub wu: StateSpace,
    /// Wr, shaping the previewed r̃ (ld × ld).
    pub wr: StateSpace,
    /// Wµ, shaping the correction µ (ld × ld).
    pub wmu: StateSpace,
    /// Dv (p × lv): how the measurement noise v enters y.
    pub measurement_noise: Matrix,
    /// Whether the controller measures zg + Dv·v.
    pub measured: bool,
    /// Whether the controller measures the correction µ at the last moment.
    pub correction_measured: bool,
}

impl UncertainPreview {
    fn controls(&self) -> usize {
        self.g.inputs().saturating_sub(self.previewed_inputs)
    }

    fn check(&self, field: &str) -> Result<()> {
        let (p, ld) = (self.g.outputs(), self.previewed_inputs);
        ensure_discrete(&self.g, &format!("{field}.G"))?;
        if ld == 0 || ld >= self.g.inputs() {
            return Err(Error::input(
                format!("{field}.previewed_inputs"),
                format!("is {ld} but G has {} inputs", self.g.inputs()),
                "G's inputs are [d; u]: name how many are the disturbance d (at least 1, leaving at least one control)",
            ));
        }
        ensure_square(&self.we, &format!("{field}.We"), p, "one channel per output of G")?;
        ensure_square(&self.wu, &format!("{field}.Wu"), self.controls(), "one channel per control")?;
        ensure_square(&self.wr, &format!("{field}.Wr"), ld, "one channel per disturbance input")?;
        ensure_square(&self.wmu, &format!("{field}.Wmu"), ld, "one channel per disturbance input")?;
        ensure_rows(&self.measurement_noise, &format!("{field}.noise"), p, "output of G")
    }

    /// The generalised plant of Fig. 1.8: inputs `[r̃, w_µ, v, u]`, outputs
    /// `[e; u; y]` before weighting (state `[x_g; x_µ]`).
    pub fn generalised(&self, field: &str) -> Result<GeneralisedSetup> {
        self.check(field)?;
        let (p, ld, m) = (self.g.outputs(), self.previewed_inputs, self.controls());
        let lv = self.measurement_noise.ncols();
        let dv = &self.measurement_noise;
        let parts = append(&[&self.g, &self.wmu])?;
        let nu = 2 * ld + lv + m;
        // s_in = [d; u; w_µ], s_out = [zg; µ], ν = [r̃, w_µ, v, u]; d = r̃ − µ.
        let junctions = Junctions {
            h: rows(&[
                &[&eye(ld), &zeros(ld, ld + lv + m)],
                &[&zeros(m, 2 * ld + lv), &eye(m)],
                &[&zeros(ld, ld), &eye(ld), &zeros(ld, lv + m)],
            ]),
            f: rows(&[&[&zeros(ld, p), &-&eye(ld)], &[&zeros(m + ld, p + ld)]]),
            l: vstack_rows(&[
                (zeros(p, nu), true),
                (hstack(&[&zeros(m, 2 * ld + lv), &eye(m)]), true),
                (hstack(&[&zeros(p, 2 * ld), dv, &zeros(p, m)]), self.measured),
                (zeros(ld, nu), self.correction_measured),
            ]),
            j: vstack_rows(&[
                (hstack(&[&eye(p), &zeros(p, ld)]), true),
                (zeros(m, p + ld), true),
                (hstack(&[&eye(p), &zeros(p, ld)]), self.measured),
                (hstack(&[&zeros(ld, p), &eye(ld)]), self.correction_measured),
            ]),
        };
        let plant = wire(&parts, &junctions)?;
        let q = p * usize::from(self.measured) + ld * usize::from(self.correction_measured);
        let channels = Channels { r: ld, w: ld + lv, u: m, z: p + m, y: q };
        let weights = Weights { wz: Some(append(&[&self.we, &self.wu])?), wr: Some(self.wr.clone()), ww: None };
        Ok(GeneralisedSetup { plant, channels, weights })
    }
}

/// The row blocks whose flag is set, stacked.
fn vstack_rows(rows: &[(Matrix, bool)]) -> Matrix {
    let kept: Vec<&Matrix> = rows.iter().filter(|(_, keep)| *keep).map(|(m, _)| m).collect();
    crate::linalg::vstack(&kept)
}

/// The augmented plant of `problem` (P of docs/formulation.md, order ng + N·lr + nr) with noise
/// `sigma·n` on its measurement of the newest previewed value: the controller measures
/// `[y; r(k) + σ·n(k)]` instead of `[y; r(k)]`, and n (lr, white or worst case) is a
/// new exogenous input after w. For σ > 0 the delay line must be estimated, so only the
/// brute-force regulator solves it; σ = 0 is the preview problem itself.
pub fn noisy_preview_plant(problem: &PreviewProblem, sigma: f64) -> Result<GeneralisedPlant> {
    if !(sigma.is_finite() && sigma >= 0.0) {
        return Err(Error::input(
            "preview noise",
            format!("{} is not a non-negative number", crate::error::short(sigma)),
            "give σ ≥ 0",
        ));
    }
    let p = problem.augmented()?.generalised_plant()?;
    let sys = p.system();
    let (n, nw, nu, nz, ny) = (p.order(), p.nw(), p.nu(), p.nz(), p.ny());
    let lr = problem.channels.r;
    let noise = rows(&[&[&zeros(nz + ny - lr, lr)], &[&(faer::Scale(sigma) * eye(lr))]]);
    let b = hstack(&[&sub(&sys.b, 0, 0, n, nw), &zeros(n, lr), &sub(&sys.b, 0, nw, n, nu)]);
    let d = hstack(&[&sub(&sys.d, 0, 0, nz + ny, nw), &noise, &sub(&sys.d, 0, nw, nz + ny, nu)]);
    let noisy = StateSpace::named("noisy preview plant", sys.a.clone(), b, sys.c.clone(), d, sys.domain)?;
    GeneralisedPlant::new(noisy, nw + lr, nu, nz, ny)
}
