//! Bode magnitudes of the closed loop from the previewed signal: |T(r→e)| (the tracking
//! error, or the first regulated output) and |T(r→u)|, in dB over log ω.

use plotters::coord::Shift;
use plotters::prelude::*;

use std::ops::Range;

use super::lines::{LegendPlace, Line, PADDING, Panel, XScale, draw_panels, range};
use super::{Style, palette};
use preview_core::view::View;

/// `20·log₁₀|x|`, floored at −400 dB for exact zeros.
fn db(v: &[f64]) -> Vec<f64> {
    v.iter().map(|m| (20.0 * m.log10()).max(-400.0)).collect()
}

/// The smallest magnitude axis drawn: a flat response (the H∞-optimal |T(r→e)| is flat
/// at γ) is not blown up to fill the panel with a few thousandths of a dB.
const MIN_SPAN_DB: f64 = 20.0;

/// The padded range of `y`, widened about its middle to at least [`MIN_SPAN_DB`].
pub fn db_range(y: &[f64]) -> Range<f64> {
    let r = range(y.iter().copied(), PADDING);
    let (middle, half) = ((r.start + r.end) / 2.0, (r.end - r.start) / 2.0);
    let half = half.max(MIN_SPAN_DB / 2.0);
    middle - half..middle + half
}

/// The data of the two panels: log₁₀ ω and the magnitudes in dB.
pub struct BodeData {
    pub log_omega: Vec<f64>,
    pub error_db: Vec<f64>,
    pub control_db: Vec<f64>,
}

impl BodeData {
    pub fn of(view: &View) -> Self {
        BodeData {
            log_omega: view.bode.omega.as_slice().iter().map(|w| w.log10()).collect(),
            error_db: db(view.bode.error.as_slice()),
            control_db: db(view.bode.control.as_slice()),
        }
    }

    /// Two panels: |T(r→e)| above, |T(r→u)| below.
    pub fn panels(&self) -> Vec<Panel<'_>> {
        vec![
            panel("|T(r→e)|", &self.log_omega, &self.error_db, palette::series(0)),
            panel("|T(r→u)|", &self.log_omega, &self.control_db, palette::series(1)),
        ]
    }
}

fn panel<'a>(title: &str, x: &'a [f64], y: &'a [f64], colour: RGBColor) -> Panel<'a> {
    Panel {
        title: title.into(),
        x_desc: "ω (rad/s)".into(),
        y_desc: "dB".into(),
        x_scale: XScale::Log10,
        lines: vec![Line { label: String::new(), x, y, colour, faint: false }],
        marks: Vec::new(),
        bands: Vec::new(),
        markers: Vec::new(),
        y_range: Some(db_range(y)),
        legend: LegendPlace::Inside,
    }
}

/// Draws the Bode magnitudes of `view` filling `area`.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    view: &View,
    style: Style,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    draw_panels(area, &BodeData::of(view).panels(), style)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_flat_magnitude_gets_the_minimum_span_about_its_level() {
        let r = db_range(&[-8.478, -8.486]);
        assert!(
            (r.end - r.start - MIN_SPAN_DB).abs() < 1e-12 && ((r.start + r.end) / 2.0 + 8.482).abs() < 1e-12,
            "{r:?}"
        );
        let wide = db_range(&[-100.0, 0.0]);
        assert!(wide.start < -100.0 && wide.end > 0.0, "{wide:?}");
    }
}
