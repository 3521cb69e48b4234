//! The preview gains (the classic curve of Katayama 1985 and Kajita 2003): the
//! controller's gain on the reference j samples ahead, one line per previewed channel
//! and control ([`preview_core::view::preview_gains`]).

use plotters::coord::Shift;
use plotters::prelude::*;

use super::lines::{Line, Panel, draw_panels};
use super::{Style, palette};
use preview_core::view::View;

/// The chart's one panel.
pub fn panel(view: &View) -> Panel<'_> {
    let g = &view.preview_gains;
    let lines = g
        .lines
        .iter()
        .enumerate()
        .map(|(i, l)| Line {
            label: l.label.clone(),
            x: g.ahead.as_slice(),
            y: l.gains.as_slice(),
            colour: palette::series(i),
            faint: false,
        })
        .collect();
    let title = if view.noisy_preview.is_some() {
        "Preview gains: none (noisy preview)".to_string()
    } else if g.ahead.as_slice().is_empty() {
        "Preview gains: none at N = 0".to_string()
    } else {
        format!("Preview gains on r(k − N + j), N = {}", view.preview)
    };
    Panel::linear(title, "samples ahead j", "gain", lines)
}

/// Draws the preview gains of `view` filling `area`.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    view: &View,
    style: Style,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    draw_panels(area, &[panel(view)], style)
}
