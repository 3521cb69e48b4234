//! A reproducible synthetic stand-in for the rig's "standard test data" (§10.1.1: track-rod
//! forces and steering angles recorded at Jerez, sampled at 20 Hz; not public, docs/formulation.md).
//!
//! The generator is seeded and uses its own pseudo-random numbers (SplitMix64), so a seed
//! always gives the same data on every platform up to the last bits of `sin`. What it
//! imitates, from Figs. 10.3–10.5 and 10.10:
//! - the steering demand: a band-limited lap-like signal (components 0.02–1.5 Hz with a
//!   spectrum falling as 1/f), scaled to peak at ±95°, within the ±100° of Fig. 10.5;
//! - the track-rod forces: mostly the tyres' aligning load, following the steering angle
//!   with a short lag (peaks near ±4 kN on the sharpest corners), plus independent
//!   band-limited road load on each side (0.1–8 Hz, up to ±800 N: the bumps and
//!   vibration that give the recorded 20 Hz data its large high-frequency content) — shaped like
//!   Figs. 10.3–10.4;
//! - two curb strikes, at t = 57 s and t = 64 s (§10.1.5): decaying 9 Hz oscillations of
//!   ±3 kN on the struck side (left at 57 s, right at 64 s) and half that on the other,
//!   which the 20 Hz sampling turns into the large, cornered features of Fig. 10.10;
//! - a run that starts and ends at rest: every signal fades in over the first 2 s and out
//!   over the last 2 s (raised cosine), as a recording from a standing car would;
//! - 20 Hz samples, held to the 1 kHz control rate ([`TestData::held`]), 90 s long.

use crate::error::{Error, Result};
use crate::random::SplitMix64;
use std::f64::consts::PI;

/// The rate of the recorded data (Hz).
pub const DATA_RATE_HZ: f64 = 20.0;
/// The seed of [`TestData::standard`] (below 2⁵³, so it survives a trip through JSON in a browser).
pub const STANDARD_SEED: u64 = 0x2008_1057;
/// The length of [`TestData::standard`] (s).
pub const STANDARD_DURATION: f64 = 90.0;
/// The curb strikes (s), §10.1.5.
pub const CURB_STRIKES: [f64; 2] = [57.0, 64.0];

/// A band-limited signal: a sum of sinusoids with log-spaced frequencies in
/// [f_lo, f_hi] Hz, amplitudes ∝ f^(−slope) with a ±30 % random spread, random phases.
struct Multisine {
    components: Vec<(f64, f64, f64)>,
}

impl Multisine {
    fn new(rng: &mut SplitMix64, f_lo: f64, f_hi: f64, count: usize, slope: f64) -> Self {
        let components = (0..count)
            .map(|i| {
                let f = f_lo * (f_hi / f_lo).powf(i as f64 / (count - 1) as f64);
                let amplitude = f.powf(-slope) * (0.7 + 0.6 * rng.unit());
                (f, amplitude, 2.0 * PI * rng.unit())
            })
            .collect();
        Multisine { components }
    }

    fn at(&self, t: f64) -> f64 {
        self.components.iter().map(|&(f, a, phase)| a * (2.0 * PI * f * t + phase).sin()).sum()
    }
}

/// The test data at 20 Hz: steering demand (deg) and left and right track-rod force
/// demands (N).
#[derive(Debug, Clone, PartialEq)]
pub struct TestData {
    pub seed: u64,
    /// Steering (rotary motor) angle demand, deg, one sample per 1/20 s.
    pub steering_deg: Vec<f64>,
    /// Left track-rod force demand, N.
    pub left_force: Vec<f64>,
    /// Right track-rod force demand, N.
    pub right_force: Vec<f64>,
}

/// The test data held to a faster rate: one value per control sample.
#[derive(Debug, Clone, PartialEq)]
pub struct HeldData {
    pub ts: f64,
    pub steering_rad: Vec<f64>,
    pub left_force: Vec<f64>,
    pub right_force: Vec<f64>,
}

impl TestData {
    /// The standard data set: [`STANDARD_SEED`], [`STANDARD_DURATION`] s.
    pub fn standard() -> Self {
        Self::generate(STANDARD_SEED, STANDARD_DURATION).expect("the standard duration is valid")
    }

    /// Data of `duration` seconds (at least 1 s, at most one hour) from `seed`.
    pub fn generate(seed: u64, duration: f64) -> Result<Self> {
        if !(duration.is_finite() && (1.0..=3600.0).contains(&duration)) {
            return Err(Error::input(
                "test data duration",
                format!("{duration} s is outside 1 s … 3600 s"),
                "give a duration in seconds between 1 and 3600 (the standard data is 90 s)",
            ));
        }
        let mut rng = SplitMix64::new(seed);
        let steer = Multisine::new(&mut rng, 0.02, 1.5, 40, 1.0);
        let road_left = Multisine::new(&mut rng, 0.1, 8.0, 60, 0.5);
        let road_right = Multisine::new(&mut rng, 0.1, 8.0, 60, 0.5);
        let samples = (duration * DATA_RATE_HZ).round() as usize;
        let times: Vec<f64> = (0..samples).map(|i| i as f64 / DATA_RATE_HZ).collect();
        let fade = |t: f64| fade(t, duration);
        let raw_steer: Vec<f64> = times.iter().map(|&t| fade(t) * steer.at(t)).collect();
        let steer_scale = 95.0 / peak(&raw_steer);
        let steering_deg: Vec<f64> = raw_steer.iter().map(|v| v * steer_scale).collect();
        // Aligning load lags the steering by 0.1 s (two samples); 40 N per degree.
        let aligning = |i: usize| 40.0 * steering_deg[i.saturating_sub(2)];
        let road = |m: &Multisine, t: f64| fade(t) * m.at(t);
        let road_scale = 800.0 / peak(&times.iter().map(|&t| road(&road_left, t)).collect::<Vec<_>>());
        let force =
            |i: usize, m: &Multisine, side: usize| aligning(i) + road_scale * road(m, times[i]) + curb(times[i], side);
        let left_force = (0..samples).map(|i| force(i, &road_left, 0)).collect();
        let right_force = (0..samples).map(|i| force(i, &road_right, 1)).collect();
        Ok(TestData { seed, steering_deg, left_force, right_force })
    }

    /// Duration in seconds.
    pub fn duration(&self) -> f64 {
        self.steering_deg.len() as f64 / DATA_RATE_HZ
    }

    /// The data held (zero-order) to sample time `ts` (e.g. 1 ms): sample k holds the
    /// 20 Hz value taken at or before t = k·ts; the steering angle is converted to rad.
    /// `extra` samples are appended holding the last value (the preview window at the end).
    pub fn held(&self, ts: f64, extra: usize) -> HeldData {
        let n = (self.duration() / ts).round() as usize;
        let last = self.steering_deg.len() - 1;
        let index = |k: usize| ((k as f64 * ts * DATA_RATE_HZ + 1e-9).floor() as usize).min(last);
        let hold = |v: &[f64], scale: f64| (0..n + extra).map(|k| scale * v[index(k)]).collect();
        HeldData {
            ts,
            steering_rad: hold(&self.steering_deg, PI / 180.0),
            left_force: hold(&self.left_force, 1.0),
            right_force: hold(&self.right_force, 1.0),
        }
    }
}

/// The raised-cosine fade-in over [0, 2] s and fade-out over the last 2 s of `duration`.
fn fade(t: f64, duration: f64) -> f64 {
    let edge = t.min(duration - t).max(0.0) / 2.0;
    if edge >= 1.0 { 1.0 } else { 0.5 - 0.5 * (PI * edge).cos() }
}

/// A curb strike on `side` (0 left, 1 right): a decaying 9 Hz oscillation, ±3 kN on the
/// struck side and half on the other.
fn curb(t: f64, side: usize) -> f64 {
    CURB_STRIKES
        .iter()
        .enumerate()
        .map(|(strike, &t0)| {
            let dt = t - t0;
            if !(0.0..1.0).contains(&dt) {
                return 0.0;
            }
            let amplitude = if strike == side { 3000.0 } else { 1500.0 };
            amplitude * (-dt / 0.25).exp() * (2.0 * PI * 9.0 * dt).sin()
        })
        .sum()
}

/// max |v|.
pub fn peak(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}
