//! Requirements on the unit step response (overshoot ≤, settling time ≤, peak |u| ≤),
//! shaded on the page's step chart, and the smallest preview length N whose step
//! response meets them all, found as the gauge finds the N for 99 % γ%,imp: by trying
//! N = 0, 1, 2, … in turn, so that N − 1 is known not to meet them.

use serde::{Deserialize, Serialize};

use super::Session;
use super::closed_loop::OutputSignal;
use super::figures::StepFigures;
use super::step::step_runs;
use crate::design::Design;
use crate::error::{Error, Result};

/// The longest preview the search tries.
pub const MAX_SEARCHED_PREVIEW: usize = 2000;

/// Upper bounds on a step response's figures ([`StepFigures`]); a bound left out is not
/// required.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct Requirements {
    /// Overshoot ≤ this, % of the final value.
    #[serde(default)]
    pub overshoot_percent: Option<f64>,
    /// Settling time (2 %) ≤ this, s.
    #[serde(default)]
    pub settling_time: Option<f64>,
    /// Peak |u| ≤ this.
    #[serde(default)]
    pub peak_control: Option<f64>,
}

/// What the search found: the smallest N meeting the requirements (none up to `limit`)
/// and that N's figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct RequirementSearch {
    pub preview: Option<usize>,
    pub limit: usize,
    pub figures: Option<StepFigures>,
}

impl Requirements {
    /// An error naming the bound unless every given bound is a finite number ≥ 0.
    pub fn validate(&self) -> Result<()> {
        let bounds = [
            (self.overshoot_percent, "overshootPercent", "an overshoot in % (e.g. 5)"),
            (self.settling_time, "settlingTime", "a settling time in seconds"),
            (self.peak_control, "peakControl", "a bound on |u| (e.g. 10)"),
        ];
        for (value, key, what) in bounds {
            if let Some(v) = value.filter(|v| !(v.is_finite() && *v >= 0.0)) {
                return Err(Error::input(
                    format!("requirements.{key}"),
                    format!("is {v}, not a number ≥ 0"),
                    format!("give {what}, or leave it empty"),
                ));
            }
        }
        Ok(())
    }

    /// Whether no bound is given.
    pub fn is_empty(&self) -> bool {
        self.overshoot_percent.is_none() && self.settling_time.is_none() && self.peak_control.is_none()
    }

    /// Whether `f` meets every given bound (a response without the figure, e.g. one that
    /// never settles, does not).
    pub fn met_by(&self, f: &StepFigures) -> bool {
        let within = |bound: Option<f64>, value: Option<f64>| bound.is_none_or(|b| value.is_some_and(|v| v <= b));
        within(self.overshoot_percent, f.overshoot_percent)
            && within(self.settling_time, f.settling_time)
            && within(self.peak_control, Some(f.peak_control))
    }
}

impl Session {
    /// The smallest N ≤ `limit` whose unit step response (of the design at that N, as the
    /// step chart draws it) meets `requirements`.
    pub fn smallest_preview_meeting(
        &mut self,
        design: &Design,
        requirements: &Requirements,
        limit: usize,
    ) -> Result<RequirementSearch> {
        requirements.validate()?;
        if requirements.is_empty() {
            return Err(Error::input(
                "requirements",
                "gives no bound",
                "give an overshoot, settling time or |u| bound",
            ));
        }
        if limit > MAX_SEARCHED_PREVIEW {
            return Err(Error::input(
                "limit",
                format!("is {limit}"),
                format!("search at most N = {MAX_SEARCHED_PREVIEW}"),
            ));
        }
        let output = OutputSignal::of(design);
        for n in 0..=limit {
            let k = self.synthesis_for_step(design, n)?;
            let run = step_runs(design, &[&*k], output)?.remove(0);
            let figures = run.figures();
            if requirements.met_by(&figures) {
                return Ok(RequirementSearch { preview: Some(n), limit, figures: Some(figures) });
            }
        }
        Ok(RequirementSearch { preview: None, limit, figures: None })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figures(overshoot: f64, settling: Option<f64>, peak: f64) -> StepFigures {
        StepFigures {
            rise_time: Some(1.0),
            overshoot_percent: Some(overshoot),
            settling_time: settling,
            steady_state_error: 0.0,
            peak_control: peak,
            anticipation_samples: 0,
        }
    }

    #[test]
    fn each_bound_is_checked_and_a_missing_figure_fails() {
        let r = Requirements { overshoot_percent: Some(5.0), settling_time: Some(2.0), peak_control: Some(10.0) };
        assert!(r.met_by(&figures(5.0, Some(2.0), 10.0)));
        assert!(!r.met_by(&figures(5.1, Some(2.0), 10.0)));
        assert!(!r.met_by(&figures(5.0, Some(2.1), 10.0)));
        assert!(!r.met_by(&figures(5.0, None, 10.0)));
        assert!(!r.met_by(&figures(5.0, Some(2.0), 10.5)));
        assert!(Requirements::default().met_by(&figures(50.0, None, 1e9)));
    }

    /// The toolbox demonstration preset (H2 output feedback): preview shortens its
    /// settling and lowers its overshoot and, from N ≈ 6 on, its peak control.
    fn demo() -> Design {
        let text =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../www/presets/toolbox_demo.json")).unwrap();
        let preset = crate::presets::Preset::from_json(&text).unwrap();
        Design::from_value(&preset.design).unwrap()
    }

    /// The figures of the design's step response at preview `n` as the page's view
    /// computes them, in a session of its own.
    fn figures_at(design: &Design, n: usize) -> StepFigures {
        let at = Design { preview: n, ..design.clone() };
        crate::view::compute(&at, &[n], &|| 0.0).unwrap().steps[0].figures
    }

    /// For each kind of bound, and all three, set at the figures of N = 11: the search finds
    /// an N ≤ 11 that meets them while N − 1 does not, and reports that N's figures.
    #[test]
    fn the_smallest_preview_meets_each_bound_and_the_one_before_does_not() {
        let design = demo();
        let at11 = figures_at(&design, 11);
        let bounds = [
            Requirements { overshoot_percent: at11.overshoot_percent, ..Requirements::default() },
            Requirements { settling_time: at11.settling_time, ..Requirements::default() },
            Requirements { peak_control: Some(at11.peak_control), ..Requirements::default() },
            Requirements {
                overshoot_percent: at11.overshoot_percent,
                settling_time: at11.settling_time,
                peak_control: Some(at11.peak_control),
            },
        ];
        for r in bounds {
            let found = Session::default().smallest_preview_meeting(&design, &r, 20).unwrap();
            let n = found.preview.unwrap_or_else(|| panic!("{r:?}: none found, though N = 11 meets it"));
            assert!((1..=11).contains(&n), "{r:?}: N = {n}, while N = 0 should fail and N = 11 meets it");
            let f = figures_at(&design, n);
            assert!(r.met_by(&f), "{r:?}: N = {n} does not meet it: {f:?}");
            assert_eq!(found.figures, Some(f), "{r:?}: the reported figures are not N = {n}'s");
            let before = figures_at(&design, n - 1);
            assert!(!r.met_by(&before), "{r:?}: N = {} meets it already: {before:?}", n - 1);
        }
    }

    /// A bound no N meets (|u| ≤ 0 while the loop follows a step) gives no N, with the limit.
    #[test]
    fn a_bound_no_preview_meets_gives_none_up_to_the_limit() {
        let r = Requirements { peak_control: Some(0.0), ..Requirements::default() };
        let found = Session::default().smallest_preview_meeting(&demo(), &r, 5).unwrap();
        assert_eq!(found, RequirementSearch { preview: None, limit: 5, figures: None });
        let e = Session::default().smallest_preview_meeting(&demo(), &Requirements::default(), 5).unwrap_err();
        assert!(e.to_string().contains("requirements"), "{e}");
    }

    #[test]
    fn bad_bounds_name_their_field() {
        let r = Requirements { settling_time: Some(-1.0), ..Requirements::default() };
        let e = r.validate().unwrap_err().to_string();
        assert!(e.contains("requirements.settlingTime"), "{e}");
        assert!(Requirements { peak_control: Some(f64::NAN), ..Requirements::default() }.validate().is_err());
    }
}
