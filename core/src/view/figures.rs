//! The time-domain figures of a unit step response, the numbers a control engineer reads
//! off a step chart: rise time (10–90 %), overshoot, settling time (2 %), steady-state
//! error, the peak control and the preview's anticipation (how many samples before the
//! step the control starts to move).
//!
//! The response is sampled; crossing times are interpolated linearly between samples,
//! so a smooth response's rise and settling times are exact to O(Ts²). The final value
//! is the last sample (the step runs are continued until output and control settle).

use serde::{Deserialize, Serialize};

/// The settling band, a share of the final value.
pub const SETTLING_BAND: f64 = 0.02;
/// The control "moves" once |u| exceeds this share of its peak.
pub const MOVING_SHARE: f64 = 0.01;
/// An output whose final value is below this share of the reference's does not follow
/// the step (an error signal, or a disturbance the loop rejects): rise time, overshoot
/// and settling, which are shares of the final value, are not defined for it.
pub const TRACKING_SHARE: f64 = 1e-3;

/// The figures of one step response (module documentation); a figure that does not
/// exist for the response (e.g. the rise time of a response that never reaches 90 %) is
/// `None`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct StepFigures {
    /// Time from 10 % to 90 % of the final value (s).
    pub rise_time: Option<f64>,
    /// The largest excursion beyond the final value, % of the final value.
    pub overshoot_percent: Option<f64>,
    /// From the step to the last time the output is outside ±2 % of the final value (s).
    pub settling_time: Option<f64>,
    /// The reference's final value minus the output's.
    pub steady_state_error: f64,
    /// max |u|.
    pub peak_control: f64,
    /// Samples before the step at which |u| first exceeds 1 % of its peak (0 when the
    /// control starts at or after the step).
    pub anticipation_samples: usize,
}

/// The figures of the step response with samples at times `t` (s; the step at t = 0),
/// reference `r`, output `y` and control `u` (all the same length). The figures relative
/// to the final value are `None` for an output that does not follow the step
/// ([`TRACKING_SHARE`]).
pub fn step_figures(t: &[f64], r: &[f64], y: &[f64], u: &[f64]) -> StepFigures {
    let last = |s: &[f64]| s.last().copied().unwrap_or(0.0);
    let y_final = last(y);
    let peak_control = u.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let usable = y_final.is_finite() && y_final != 0.0 && !(y_final.abs() < TRACKING_SHARE * last(r).abs());
    let crossing = |share: f64| first_crossing(t, y, share * y_final);
    StepFigures {
        rise_time: if usable { crossing(0.9).zip(crossing(0.1)).map(|(t90, t10)| t90 - t10) } else { None },
        overshoot_percent: usable.then(|| overshoot(y, y_final)),
        settling_time: if usable { settling(t, y, y_final) } else { None },
        steady_state_error: last(r) - y_final,
        peak_control,
        anticipation_samples: anticipation(t, u, peak_control),
    }
}

/// The first time y reaches `level` (moving towards it from 0), interpolated.
fn first_crossing(t: &[f64], y: &[f64], level: f64) -> Option<f64> {
    let reached = |v: f64| if level >= 0.0 { v >= level } else { v <= level };
    let i = y.iter().position(|&v| reached(v))?;
    if i == 0 {
        return Some(t[0]);
    }
    Some(interpolate(t[i - 1], t[i], y[i - 1], y[i], level))
}

/// The time between (t0, y0) and (t1, y1) at which the line through them has value
/// `level`. The differences are taken of halves (exact), so that samples near the
/// largest doubles, of opposite signs, do not overflow to ∞/∞.
fn interpolate(t0: f64, t1: f64, y0: f64, y1: f64, level: f64) -> f64 {
    if y1 == y0 { t1 } else { t0 + (t1 - t0) * (level / 2.0 - y0 / 2.0) / (y1 / 2.0 - y0 / 2.0) }
}

/// max over the samples of (y − y_final)/y_final, in %, at least 0.
fn overshoot(y: &[f64], y_final: f64) -> f64 {
    let beyond = y.iter().map(|&v| (v - y_final) / y_final).fold(0.0, f64::max);
    100.0 * beyond
}

/// The last time |y − y_final| leaves the band ±2 %·|y_final|, interpolated to where it
/// enters the band for good; from t = 0 (0 if it never leaves after the step).
fn settling(t: &[f64], y: &[f64], y_final: f64) -> Option<f64> {
    let band = SETTLING_BAND * y_final.abs();
    let outside = |i: usize| (y[i] - y_final).abs() > band;
    let Some(i) = (0..y.len()).rev().find(|&i| outside(i)) else { return Some(0.0) };
    if i + 1 >= y.len() {
        return None;
    }
    let level = if y[i] > y_final { y_final + band } else { y_final - band };
    Some(interpolate(t[i], t[i + 1], y[i], y[i + 1], level).max(0.0))
}

/// Samples before t = 0 at which |u| first exceeds [`MOVING_SHARE`] of `peak`.
fn anticipation(t: &[f64], u: &[f64], peak: f64) -> usize {
    let Some(first) = u.iter().position(|v| v.abs() > MOVING_SHARE * peak) else { return 0 };
    let before = t.iter().filter(|&&s| s < 0.0).count();
    before.saturating_sub(first)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_crossing_between_samples_near_the_largest_doubles_is_finite() {
        // y − y0 of ±1.6e308 would overflow to ∞/∞.
        let t = interpolate(1.0, 2.0, -1.6e308, 1.6e308, 0.0);
        assert_eq!(t, 1.5);
    }

    /// Samples k·ts from −lead·ts to `end`, and a unit reference from t = 0.
    fn grid(ts: f64, lead: usize, end: f64) -> (Vec<f64>, Vec<f64>) {
        let t: Vec<f64> = (0..).map(|k| (k as f64 - lead as f64) * ts).take_while(|&s| s <= end).collect();
        let r = t.iter().map(|&s| if s >= 0.0 { 1.0 } else { 0.0 }).collect();
        (t, r)
    }

    /// y = K(1 − e^(−t/τ)): rise time ln 9·τ, settling time ln 50·τ, no overshoot,
    /// steady-state error 1 − K.
    #[test]
    fn first_order_lag_has_the_closed_form_figures() {
        let (tau, gain, ts) = (0.7, 0.8, 1e-4);
        let (t, r) = grid(ts, 0, 20.0 * tau);
        let y: Vec<f64> = t.iter().map(|&s| gain * (1.0 - (-s / tau).exp())).collect();
        let u: Vec<f64> = t.iter().map(|&s| gain * (-s / tau).exp() / tau).collect();
        let f = step_figures(&t, &r, &y, &u);
        let rise = f.rise_time.unwrap();
        assert!((rise - 9f64.ln() * tau).abs() < 1e-7, "rise {rise} vs {}", 9f64.ln() * tau);
        let settle = f.settling_time.unwrap();
        assert!((settle - 50f64.ln() * tau).abs() < 1e-4, "settling {settle} vs {}", 50f64.ln() * tau);
        assert_eq!(f.overshoot_percent, Some(0.0));
        assert!((f.steady_state_error - (1.0 - gain)).abs() < 1e-8, "{}", f.steady_state_error);
        assert!((f.peak_control - gain / tau).abs() < 1e-12);
        assert_eq!(f.anticipation_samples, 0);
    }

    /// y = 1 − e^(−ζωt)(cos ωd t + ζ/√(1−ζ²) sin ωd t): overshoot exp(−πζ/√(1−ζ²)) at
    /// the peak time π/ωd.
    #[test]
    fn second_order_overshoot_is_the_closed_form() {
        for zeta in [0.1_f64, 0.3, 0.5, 0.7] {
            let (wn, ts) = (3.0, 1e-4);
            let wd = wn * (1.0 - zeta * zeta).sqrt();
            let (t, r) = grid(ts, 0, 30.0 / (zeta * wn));
            let y: Vec<f64> = t
                .iter()
                .map(|&s| {
                    let k = zeta / (1.0 - zeta * zeta).sqrt();
                    1.0 - (-zeta * wn * s).exp() * ((wd * s).cos() + k * (wd * s).sin())
                })
                .collect();
            let f = step_figures(&t, &r, &y, &y);
            let expected = 100.0 * (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
            let got = f.overshoot_percent.unwrap();
            assert!((got - expected).abs() < 1e-5 * expected, "ζ = {zeta}: overshoot {got} % vs {expected} %");
        }
    }

    /// A control that starts 7 samples before the step (a preview's anticipation), and
    /// responses without a final value.
    #[test]
    fn anticipation_counts_samples_before_the_step() {
        let (t, r) = grid(0.1, 10, 2.0);
        let u: Vec<f64> = t.iter().map(|&s| if s >= -0.7 - 1e-9 { 1.0 } else { 0.0 }).collect();
        let f = step_figures(&t, &r, &r, &u);
        assert_eq!(f.anticipation_samples, 7);
        let zero = vec![0.0; t.len()];
        let none = step_figures(&t, &r, &zero, &zero);
        assert_eq!((none.rise_time, none.overshoot_percent, none.settling_time), (None, None, None));
        assert_eq!((none.steady_state_error, none.anticipation_samples), (1.0, 0));
    }

    /// An error-like output (a transient of −100 that dies away to 1e-5 of the unit
    /// step) has no overshoot or settling time relative to its final value; one that
    /// settles at 1 % of the reference still has them.
    #[test]
    fn an_output_that_does_not_follow_the_step_has_no_relative_figures() {
        let (t, r) = grid(0.01, 0, 10.0);
        let transient = |end: f64| -> Vec<f64> {
            t.iter().map(|&s| -100.0 * (-3.0 * s).exp() * (1.0 - (-30.0 * s).exp()) + end).collect()
        };
        let error = step_figures(&t, &r, &transient(1e-5), &r);
        assert_eq!((error.rise_time, error.overshoot_percent, error.settling_time), (None, None, None));
        assert!((error.steady_state_error - (1.0 - 1e-5)).abs() < 1e-9);
        let small = step_figures(&t, &r, &transient(1e-2), &r);
        assert!(small.overshoot_percent.is_some() && small.settling_time.is_some());
    }
}
