//! Step responses of the output and the control, one line per preview length, on the
//! time axis of the plant's reference (t = 0 when r(k − N) steps; the controller acts
//! earlier by as much as it previews), like the thesis' Fig. 8.3–8.6. For robust preview
//! tracking each line's label also gives its N's robustness margin 1/γ.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::lines::{Line, Panel, draw_panels};
use super::{Style, palette};
use preview_core::view::View;

/// The two panels (output above, control below) of `view`'s step responses.
pub fn panels(view: &View) -> Vec<Panel<'_>> {
    let mut output: Vec<Line> = Vec::new();
    if let Some(first) = view.steps.first() {
        output.push(Line {
            label: "reference".into(),
            x: first.t.as_slice(),
            y: first.reference.as_slice(),
            colour: palette::REFERENCE,
            faint: true,
        });
    }
    let mut control = Vec::new();
    for (i, s) in view.steps.iter().enumerate() {
        let label = match view.robustness_margin {
            // Robust tracking: each N's margin beside its tracking.
            Some(_) => format!("N = {}, 1/γ = {:.3}", s.preview, 1.0 / s.closed_loop_norm),
            None => format!("N = {}", s.preview),
        };
        let colour = palette::series(i);
        output.push(Line { label: label.clone(), x: s.t.as_slice(), y: s.output.as_slice(), colour, faint: false });
        control.push(Line { label, x: s.t.as_slice(), y: s.control.as_slice(), colour, faint: false });
    }
    let panel = |title: String, y_desc: &str, lines| {
        Panel::linear(title, "time after the step reaches the plant (s)", y_desc, lines)
    };
    vec![
        panel(format!("Step response: output {}", view.output_label), &view.output_label, output),
        panel("Control u".into(), "u", control),
    ]
}

/// Draws the step responses of `view` filling `area`.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    view: &View,
    style: Style,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    draw_panels(area, &panels(view), style)
}
