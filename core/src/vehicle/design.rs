//! The full-information H2 preview controller for Σt (§9.7, eqs. 9.11–9.18) and its
//! gain schedule over forward speed (§9.9.3).
//!
//! The gains come from the efficient synthesis of chapter 4 ([`crate::h2`]): one
//! ng-sized DARE (9.18) and the sum for the preview gains, so N = 300 costs little more
//! than N = 0. With Wr = I and no disturbance w the control is
//! δu = F_g x_g + F_p δx_pt + F_r δr_t (9.11), x_g = [δx_b; δψ; δp_t], F_g = [F_b F_ψ F_e].

use super::VehicleModel;
use super::linearise::{SigmaT, TrackingWeights};
use crate::error::{Error, Result};
use crate::h2;
use crate::linalg::convert::to_dmatrix;
use crate::linalg::spectral_radius;
use crate::preview::Information;
use nalgebra::DMatrix;

/// The gains of one design point: u = F_g x_g + F_p x_p + F_r r (all in Σt co-ordinates).
#[derive(Debug, Clone, PartialEq)]
pub struct Gains {
    /// F_g (m × ng), eq. (9.11).
    pub fg: DMatrix<f64>,
    /// F_p (m × 2N), eq. (9.12): block j multiplies δr_t(k − N + j).
    pub fp: DMatrix<f64>,
    /// F_r (m × 2), eq. (9.13).
    pub fr: DMatrix<f64>,
}

/// One design point of the schedule.
#[derive(Debug, Clone)]
pub struct PointDesign {
    /// The trim forward speed v̄_f (m/s).
    pub speed: f64,
    pub sigma: SigmaT,
    pub gains: Gains,
    /// The optimal H2 cost ‖T_{δr_t → z}‖₂.
    pub norm: f64,
    /// ρ(A_g + B_2g F_g): below 1 when the design stabilises Σt (the delay line is
    /// nilpotent, so this is the whole closed loop's spectral radius).
    pub closed_loop_radius: f64,
}

/// Synthesises the §9.7 controller at the straight-running trim of `speed`.
pub fn design_point<M: VehicleModel + ?Sized>(
    model: &M,
    speed: f64,
    weights: &TrackingWeights,
    ts: f64,
    preview: usize,
) -> Result<PointDesign> {
    let trim = model.straight_trim(speed)?;
    let sigma = SigmaT::new(model, &trim, ts)?;
    let design = h2::synthesise(&sigma.preview_problem(weights, preview)?, Information::Full)?;
    let fi = &design.full_information;
    let closed = &sigma.a_g + &sigma.b_2g * &fi.f2g;
    let closed_loop_radius = spectral_radius(&closed)?;
    let gains = Gains { fg: to_dmatrix(&fi.f2g), fp: to_dmatrix(&fi.f2p), fr: to_dmatrix(&fi.f0r) };
    Ok(PointDesign { speed, sigma, gains, norm: design.norm, closed_loop_radius })
}

/// Gains at the design speeds V_f and their interpolation (§9.9.3).
#[derive(Debug, Clone)]
pub struct GainSchedule {
    pub points: Vec<PointDesign>,
    pub weights: TrackingWeights,
    pub ts: f64,
    pub preview: usize,
}

/// The design speeds of §9.9.3: V_f = {0.1, 1, 2, …, 10} m/s.
pub fn thesis_speeds() -> Vec<f64> {
    std::iter::once(0.1).chain((1..=10).map(f64::from)).collect()
}

impl GainSchedule {
    /// One design per speed (strictly increasing, at least one).
    pub fn new<M: VehicleModel + ?Sized>(
        model: &M,
        speeds: &[f64],
        weights: &TrackingWeights,
        ts: f64,
        preview: usize,
    ) -> Result<Self> {
        if speeds.is_empty() || speeds.windows(2).any(|p| p[1].partial_cmp(&p[0]) != Some(std::cmp::Ordering::Greater))
        {
            return Err(Error::input(
                "schedule speeds",
                format!("{speeds:?} is not a strictly increasing, non-empty list"),
                "list the design speeds in increasing order, e.g. [0.1, 1, 2, …, 10]",
            ));
        }
        let points =
            speeds.iter().map(|&v| design_point(model, v, weights, ts, preview)).collect::<Result<Vec<_>>>()?;
        Ok(GainSchedule { points, weights: weights.clone(), ts, preview })
    }

    /// The schedule of §9.9.3: V_f = {0.1, 1, …, 10}, Ts = 0.02 s, N = 300 (6 s of
    /// preview), with the given weights ([`TrackingWeights::bicycle`] for the scenarios).
    pub fn thesis<M: VehicleModel + ?Sized>(model: &M, weights: &TrackingWeights) -> Result<Self> {
        Self::new(model, &thesis_speeds(), weights, 0.02, 300)
    }

    /// The design speed the schedule uses for a measured v_f: v_f clamped to the
    /// scheduled range.
    pub fn design_speed(&self, speed: f64) -> f64 {
        let (lo, hi) = (self.points[0].speed, self.points[self.points.len() - 1].speed);
        if speed.is_nan() { lo } else { speed.clamp(lo, hi) }
    }

    /// Writes K_FI(v_f) = α K_FI,i + (1 − α) K_FI,i+1, α = (V_f,i+1 − v_f)/(V_f,i+1 − V_f,i),
    /// for V_f,i ≤ v_f ≤ V_f,i+1 (§9.9.3) into `out`, with v_f = [`Self::design_speed`].
    pub fn interpolate_into(&self, speed: f64, out: &mut Gains) {
        let v = self.design_speed(speed);
        let n = self.points.len();
        let i = self.points.partition_point(|p| p.speed <= v).saturating_sub(1).min(n.saturating_sub(2));
        let (a, b) = (&self.points[i], &self.points[(i + 1).min(n - 1)]);
        let alpha = if b.speed > a.speed { (b.speed - v) / (b.speed - a.speed) } else { 1.0 };
        for (o, (x, y)) in [
            (&mut out.fg, (&a.gains.fg, &b.gains.fg)),
            (&mut out.fp, (&a.gains.fp, &b.gains.fp)),
            (&mut out.fr, (&a.gains.fr, &b.gains.fr)),
        ] {
            o.zip_zip_apply(x, y, |o, x, y| *o = alpha * x + (1.0 - alpha) * y);
        }
    }

    /// K_FI at `speed`, allocated (see [`Self::interpolate_into`]).
    pub fn gains_at(&self, speed: f64) -> Gains {
        let mut out = self.points[0].gains.clone();
        self.interpolate_into(speed, &mut out);
        out
    }
}
