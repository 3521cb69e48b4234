//! A footstep plan as the ZMP reference of a walk (Kajita et al. 2003, Fig. 6): the ZMP
//! stands between the feet, then rests on each support foot in turn, and stands again
//! between the feet at the end.

use serde::{Deserialize, Serialize};

/// Steps of `stride_m` forward, alternately `width_m` to the left and right, one every
/// `period_s`, after and before standing still.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FootstepPlan {
    /// Forward distance between successive support feet (m).
    pub stride_m: f64,
    /// Sideways distance of each support foot from the walking line (m).
    pub width_m: f64,
    /// Time on each support foot (s).
    pub period_s: f64,
    /// Number of support phases.
    pub steps: usize,
    /// Standing time before the first step and after the last (s).
    pub stand_s: f64,
}

impl FootstepPlan {
    /// Six steps of 0.3 m forward and ±0.1 m sideways every 0.8 s, with 0.8 s standing
    /// before and 2.4 s after (time for the centre of mass to settle).
    pub fn kajita() -> Self {
        FootstepPlan { stride_m: 0.3, width_m: 0.1, period_s: 0.8, steps: 6, stand_s: 0.8 }
    }

    /// The time the walk is simulated for: standing, the steps, then three standing
    /// times to settle.
    pub fn duration_s(&self) -> f64 {
        4.0 * self.stand_s + self.steps as f64 * self.period_s
    }

    /// An error naming the field unless every time is positive and every distance finite.
    pub fn validate(&self, field: &str) -> crate::Result<()> {
        let times = [(self.period_s, "period_s"), (self.stand_s, "stand_s")];
        if let Some((v, key)) = times.into_iter().find(|(v, _)| !(v.is_finite() && *v > 0.0)) {
            return Err(crate::Error::input(
                format!("{field}.{key}"),
                format!("is {v}"),
                "give a positive time in seconds",
            ));
        }
        let lengths = [(self.stride_m, "stride_m"), (self.width_m, "width_m")];
        if let Some((v, key)) = lengths.into_iter().find(|(v, _)| !v.is_finite()) {
            return Err(crate::Error::input(format!("{field}.{key}"), format!("is {v}"), "give a distance in metres"));
        }
        if self.steps > 100 {
            return Err(crate::Error::input(
                format!("{field}.steps"),
                format!("is {}", self.steps),
                "walk at most 100 steps",
            ));
        }
        Ok(())
    }

    /// The ZMP reference [forward, sideways] (m) at time `t` (s): the origin while
    /// standing at the start, support foot i at [i·stride, ±width] (left first), and the
    /// last foot's forward position on the walking line at the end.
    pub fn zmp(&self, t: f64) -> [f64; 2] {
        if t < self.stand_s || self.steps == 0 {
            return [0.0, 0.0];
        }
        let phase = ((t - self.stand_s) / self.period_s).floor() as usize;
        if phase >= self.steps {
            return [(self.steps - 1) as f64 * self.stride_m, 0.0];
        }
        let side = if phase % 2 == 0 { 1.0 } else { -1.0 };
        [phase as f64 * self.stride_m, side * self.width_m]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_plan_stands_steps_alternately_and_stands_again() {
        let plan = FootstepPlan::kajita();
        assert_eq!(plan.zmp(0.0), [0.0, 0.0]);
        assert_eq!(plan.zmp(0.9), [0.0, 0.1]);
        assert_eq!(plan.zmp(1.7), [0.3, -0.1]);
        assert_eq!(plan.zmp(2.5), [0.6, 0.1]);
        assert_eq!(plan.zmp(0.8 + 6.0 * 0.8 + 0.01), [1.5, 0.0]);
        assert!((plan.duration_s() - 8.0).abs() < 1e-12);
    }
}
