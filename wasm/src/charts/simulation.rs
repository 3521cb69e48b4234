//! The closed-loop simulation trace: the plant's reference and the output above, the
//! control below, over time.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::lines::{Line, Panel, draw_panels};
use super::{Style, palette};
use crate::simulation::Trace;

/// The two panels of a trace.
pub fn panels(trace: &Trace) -> Vec<Panel<'_>> {
    let t = trace.t.as_slice();
    let labels = trace.labels.clone().unwrap_or_default();
    let panel = |title: &str, y_desc: &str, lines| Panel::linear(title, "time (s)", y_desc, lines);
    vec![
        panel(
            &labels.title,
            &labels.output,
            vec![
                Line {
                    label: labels.reference.clone(),
                    x: t,
                    y: trace.r.as_slice(),
                    colour: palette::REFERENCE,
                    faint: true,
                },
                Line {
                    label: labels.output.clone(),
                    x: t,
                    y: trace.z.as_slice(),
                    colour: palette::series(0),
                    faint: false,
                },
            ],
        ),
        panel(
            "Control",
            &labels.control,
            vec![Line { label: String::new(), x: t, y: trace.u.as_slice(), colour: palette::series(1), faint: false }],
        ),
    ]
}

/// Draws `trace` filling `area`.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    trace: &Trace,
    style: Style,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    draw_panels(area, &panels(trace), style)
}
