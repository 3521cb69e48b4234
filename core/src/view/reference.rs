//! The reference signals of the page's closed-loop simulation (a preset's
//! `"simulation": {"kind": "reference", "reference": …, "duration_s": …}`), as a function
//! of time.
//!
//! ```text
//! {"kind": "square", "amplitude": 1, "period_s": 4}        // starts high, 50 % duty
//! {"kind": "sine", "amplitude": 1, "frequency_hz": 0.5}
//! {"kind": "steps", "times_s": [0.5, 2], "values": [1, -1]} // held from each time on, 0 before
//! {"kind": "samples", "sample_time_s": 0.05, "values": [..]} // held (zero-order), last value after
//! ```

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// A reference signal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum Reference {
    Square { amplitude: f64, period_s: f64 },
    Sine { amplitude: f64, frequency_hz: f64 },
    Steps { times_s: Vec<f64>, values: Vec<f64> },
    Samples { sample_time_s: f64, values: Vec<f64> },
}

/// A `"kind": "reference"` simulation: the reference and how long to run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceSimulation {
    pub reference: Reference,
    pub duration_s: f64,
}

fn positive(x: f64, field: &str) -> Result<()> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(Error::input(field, format!("{x} is not a positive number"), "give a positive time in seconds"))
    }
}

impl ReferenceSimulation {
    /// Checks the numbers (`simulation.…` names them).
    pub fn validate(&self) -> Result<()> {
        positive(self.duration_s, "simulation.duration_s")?;
        match &self.reference {
            Reference::Square { period_s, amplitude } => {
                positive(*period_s, "simulation.reference.period_s")?;
                finite(&[*amplitude], "simulation.reference.amplitude")
            }
            Reference::Sine { frequency_hz, amplitude } => {
                positive(*frequency_hz, "simulation.reference.frequency_hz")?;
                finite(&[*amplitude], "simulation.reference.amplitude")
            }
            Reference::Steps { times_s, values } => {
                if times_s.len() != values.len() {
                    return Err(Error::input(
                        "simulation.reference.values",
                        format!("has {} entries but times_s has {}", values.len(), times_s.len()),
                        "give one value per step time",
                    ));
                }
                finite(times_s, "simulation.reference.times_s")?;
                finite(values, "simulation.reference.values")
            }
            Reference::Samples { sample_time_s, values } => {
                positive(*sample_time_s, "simulation.reference.sample_time_s")?;
                finite(values, "simulation.reference.values")
            }
        }
    }
}

fn finite(v: &[f64], field: &str) -> Result<()> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(Error::input(field, "holds a value that is not a finite number", "give finite numbers"))
    }
}

impl Reference {
    /// The value at time `t` (seconds, t ≥ 0).
    pub fn at(&self, t: f64) -> f64 {
        match self {
            Reference::Square { amplitude, period_s } => {
                if (t / period_s).fract() < 0.5 {
                    *amplitude
                } else {
                    -amplitude
                }
            }
            Reference::Sine { amplitude, frequency_hz } => amplitude * (std::f64::consts::TAU * frequency_hz * t).sin(),
            Reference::Steps { times_s, values } => {
                times_s.iter().zip(values).rfind(|(ts, _)| **ts <= t).map_or(0.0, |(_, v)| *v)
            }
            Reference::Samples { sample_time_s, values } => {
                let i = (t / sample_time_s + 1e-9).floor() as usize;
                values.get(i.min(values.len().saturating_sub(1))).copied().unwrap_or(0.0)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_kind_has_its_shape() {
        let sq = Reference::Square { amplitude: 2.0, period_s: 4.0 };
        assert_eq!((sq.at(0.0), sq.at(1.9), sq.at(2.1), sq.at(4.1)), (2.0, 2.0, -2.0, 2.0));
        let sine = Reference::Sine { amplitude: 1.0, frequency_hz: 0.25 };
        assert!((sine.at(1.0) - 1.0).abs() < 1e-12);
        let steps = Reference::Steps { times_s: vec![1.0, 3.0], values: vec![5.0, -1.0] };
        assert_eq!((steps.at(0.5), steps.at(1.0), steps.at(2.9), steps.at(10.0)), (0.0, 5.0, 5.0, -1.0));
        let s = Reference::Samples { sample_time_s: 0.05, values: vec![1.0, 2.0, 3.0] };
        assert_eq!((s.at(0.0), s.at(0.05), s.at(0.12), s.at(9.0)), (1.0, 2.0, 3.0, 3.0));
    }

    #[test]
    fn bad_numbers_name_their_field() {
        let spec =
            ReferenceSimulation { reference: Reference::Steps { times_s: vec![1.0], values: vec![] }, duration_s: 1.0 };
        assert!(spec.validate().unwrap_err().to_string().starts_with("simulation.reference.values"));
        let spec =
            ReferenceSimulation { reference: Reference::Sine { amplitude: 1.0, frequency_hz: 1.0 }, duration_s: 0.0 };
        assert!(spec.validate().unwrap_err().to_string().starts_with("simulation.duration_s"));
    }
}
