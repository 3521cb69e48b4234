//! The closed-loop simulation trace: the plant's reference and the output (and a second
//! output, e.g. the walk's centre of mass) above, the control below, over time.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::lines::{Line, Panel, draw_panels};
use super::{Style, palette};
use preview_core::view::simulation::Trace;

/// The two panels of a trace.
pub fn panels(trace: &Trace) -> Vec<Panel<'_>> {
    let t = trace.t.as_slice();
    let labels = trace.labels.clone().unwrap_or_default();
    let panel = |title: &str, y_desc: &str, lines| Panel::linear(title, "time (s)", y_desc, lines);
    let mut upper = vec![
        Line { label: labels.reference.clone(), x: t, y: trace.r.as_slice(), colour: palette::REFERENCE, faint: true },
        Line { label: labels.output.clone(), x: t, y: trace.z.as_slice(), colour: palette::series(0), faint: false },
    ];
    // A second output (the walk's centre of mass), when the trace has one.
    if !trace.extra.is_empty() {
        upper.push(Line {
            label: labels.extra.clone(),
            x: t,
            y: trace.extra.as_slice(),
            colour: palette::series(2),
            faint: false,
        });
    }
    vec![
        panel(&labels.title, &labels.output, upper),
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
