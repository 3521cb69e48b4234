//! The bicycle's linearised eigenvalues against forward speed — the figure of Meijaard
//! et al. (2007), Fig. 3 — beside the bicycle preset's animation: the real parts of the
//! rigid Whipple model's weave, capsize and castering modes (solid) and the weave's
//! frequency |Im λ| (light), the weave and capsize speeds marked, the self-stable range
//! between them shaded, and along the bottom the speeds the recorded run passes through
//! with the gain schedule's design speeds V_f (thesis §9.9.3).
//!
//! The data is [`EigenvalueSweep`] (`preview_core::bicycle::stability`); the drawing is a
//! [`Panel`] of [`draw_panels`] with its legend outside the plot, where it covers no curve.

use std::ops::Range;

use plotters::coord::Shift;
use plotters::prelude::*;
use preview_core::bicycle::stability::EigenvalueSweep;

use super::Style;
use super::lines::{Band, LegendPlace, Line, Markers, Panel, draw_panels};

/// The eigenvalue axis (1/s): Fig. 3's window, which the castering mode leaves below
/// at speed as it does there.
const Y_RANGE: Range<f64> = -10.0..10.0;
/// Height (1/s) of the strip along the bottom that shows the run's speeds.
const STRIP: f64 = 1.0;

/// Colours of this chart: the shared palette's series for the modes, light fills for
/// the speed ranges.
pub mod colours {
    use super::super::palette::{INK, SERIES};
    use plotters::style::RGBColor;
    /// The weave pair (blue).
    pub const WEAVE: RGBColor = SERIES[0];
    /// The capsize mode (vermilion).
    pub const CAPSIZE: RGBColor = SERIES[1];
    /// The castering mode (bluish green).
    pub const CASTERING: RGBColor = SERIES[2];
    /// The self-stable speed range (a light green).
    pub const STABLE: RGBColor = RGBColor(222, 241, 228);
    /// The speeds of the recorded run (a light sky blue).
    pub const RUN: RGBColor = RGBColor(204, 229, 245);
    /// The design speeds of the gain schedule.
    pub const DESIGN: RGBColor = INK;
}

/// What the bicycle preset's run adds to the figure: the range of forward speeds it
/// passes through and the design speeds V_f of its gain schedule (m/s).
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpeeds<'a> {
    pub speeds: Range<f64>,
    pub design_speeds: &'a [f64],
}

impl RunSpeeds<'_> {
    /// The design speeds whose designs the run's controller uses, and the others: K_FI(v_f)
    /// blends the two designs with V_f,i ≤ v_f ≤ V_f,i+1 (§9.9.3), so those from the last
    /// V_f at or below the run's lowest speed to the first at or above its highest.
    pub fn used_design_speeds(&self) -> (Vec<f64>, Vec<f64>) {
        let v = self.design_speeds;
        let first = v.iter().rposition(|&s| s <= self.speeds.start).unwrap_or(0);
        let last = v.iter().position(|&s| s >= self.speeds.end).unwrap_or(v.len().saturating_sub(1));
        let (mut used, mut other) = (Vec::new(), Vec::new());
        for (i, &s) in v.iter().enumerate() {
            if (first..=last).contains(&i) { used.push(s) } else { other.push(s) }
        }
        (used, other)
    }
}

/// Discs (`filled`) or rings at the design speeds `x`, on the strip's `level` (as long).
fn design_markers<'a>(label: &str, x: &'a [f64], level: &'a [f64], filled: bool) -> Markers<'a> {
    let label = if x.is_empty() { String::new() } else { label.into() };
    Markers { label, x, y: &level[..x.len()], colour: colours::DESIGN, filled }
}

/// Draws `sweep` with the `run`'s speeds filling `area`.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    sweep: &EigenvalueSweep,
    run: &RunSpeeds,
    style: Style,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let line = |label: &str, y, colour, faint| Line { label: label.into(), x: &sweep.speeds, y, colour, faint };
    let lines = vec![
        line("weave, Re λ", &sweep.weave_real[0], colours::WEAVE, false),
        line("", &sweep.weave_real[1], colours::WEAVE, false),
        line("weave, |Im λ|", &sweep.weave_imag, colours::WEAVE, true),
        line("capsize", &sweep.capsize, colours::CAPSIZE, false),
        line("castering", &sweep.castering, colours::CASTERING, false),
    ];
    let strip = Y_RANGE.start..Y_RANGE.start + STRIP;
    let bands = vec![
        Band {
            x: sweep.weave_speed..sweep.capsize_speed,
            y: -f64::INFINITY..f64::INFINITY,
            colour: colours::STABLE,
            label: format!("self-stable, {:.2}–{:.2} m/s", sweep.weave_speed, sweep.capsize_speed),
        },
        Band {
            x: run.speeds.clone(),
            y: strip.clone(),
            colour: colours::RUN,
            label: format!("speeds of the run, {:.1}–{:.1} m/s", run.speeds.start, run.speeds.end),
        },
    ];
    let (used, other) = run.used_design_speeds();
    let level = vec![(strip.start + strip.end) / 2.0; run.design_speeds.len()];
    let panel = Panel {
        marks: vec![
            (sweep.weave_speed, format!("weave {:.2}", sweep.weave_speed)),
            (sweep.capsize_speed, format!("capsize {:.2}", sweep.capsize_speed)),
        ],
        bands,
        markers: vec![
            design_markers("design speeds the run blends", &used, &level, true),
            design_markers("other design speeds", &other, &level, false),
        ],
        y_range: Some(Y_RANGE),
        legend: LegendPlace::Outside,
        ..Panel::linear(
            format!("Linearised Whipple bicycle ({} set)", sweep.parameters),
            "speed v (m/s)",
            "eigenvalue (1/s)",
            lines,
        )
    };
    draw_panels(area, &[panel], style)
}
