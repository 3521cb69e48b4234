//! The current design's charts with what the page compares it against: pinned designs
//! overlaid in their own colours ([`palette::pin`]) — each pin's step response at its own
//! N, its Bode magnitudes, its γ%,imp curve and its preview gains — and the step
//! requirements' forbidden regions shaded on the step chart.

use plotters::coord::Shift;
use plotters::prelude::*;
use serde::Deserialize;

use super::bode::{BodeData, db_range};
use super::lines::{Band, Line, Panel, draw_panels};
use super::{Style, gauge, palette, preview_gains, step_response};
use preview_core::view::figures::SETTLING_BAND;
use preview_core::view::requirements::Requirements;
use preview_core::view::{StepResponse, View};

/// A pinned design: the name it is shown under and its view.
#[derive(Debug, Clone, Deserialize)]
pub struct Pinned {
    pub label: String,
    pub view: View,
}

/// What is drawn over the current design's charts.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default)]
pub struct Overlay {
    pub pins: Vec<Pinned>,
    pub requirements: Requirements,
}

/// The charts that take an overlay.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Chart {
    Step,
    Bode,
    Gauge,
    PreviewGains,
}

impl Chart {
    /// The chart the page names "step", "bode", "gauge" or "previewGains".
    pub fn named(name: &str) -> Option<Chart> {
        match name {
            "step" => Some(Chart::Step),
            "bode" => Some(Chart::Bode),
            "gauge" => Some(Chart::Gauge),
            "previewGains" => Some(Chart::PreviewGains),
            _ => None,
        }
    }
}

/// The step response of a view at its own N (the first one if it has none there).
pub fn own_step(view: &View) -> Option<&StepResponse> {
    view.steps.iter().find(|s| s.preview == view.preview).or(view.steps.first())
}

/// The forbidden regions of `r` on the output panel (about the final value `level`) and
/// on the control panel: above the overshoot bound from the step on, outside the 2 %
/// band after the settling time, beyond ±|u| bound.
pub fn bands(r: &Requirements, level: f64) -> (Vec<Band>, Vec<Band>) {
    let inf = f64::INFINITY;
    let mut output = Vec::new();
    if let Some(o) = r.overshoot_percent {
        output.push(Band::forbidden(0.0..inf, level + level.abs() * o / 100.0..inf));
    }
    if let Some(t) = r.settling_time {
        let band = SETTLING_BAND * level.abs();
        output.push(Band::forbidden(t..inf, level + band..inf));
        output.push(Band::forbidden(t..inf, -inf..level - band));
    }
    let control = r
        .peak_control
        .map(|u| vec![Band::forbidden(-inf..inf, u..inf), Band::forbidden(-inf..inf, -inf..-u)])
        .unwrap_or_default();
    (output, control)
}

/// The step chart's panels: the current design's responses, each pin's at its own N, and
/// the requirement bands about the current response's final value.
pub fn step_panels<'a>(view: &'a View, overlay: &'a Overlay) -> Vec<Panel<'a>> {
    let mut panels = step_response::panels(view);
    for (i, pin) in overlay.pins.iter().enumerate() {
        let Some(s) = own_step(&pin.view) else { continue };
        let line = |y: &'a [f64]| Line {
            label: pin.label.clone(),
            x: s.t.as_slice(),
            y,
            colour: palette::pin(i),
            faint: false,
        };
        panels[0].lines.push(line(s.output.as_slice()));
        panels[1].lines.push(line(s.control.as_slice()));
    }
    let level = own_step(view).and_then(|s| s.output.as_slice().last().copied()).filter(|v| v.is_finite() && *v != 0.0);
    let (output, control) = bands(&overlay.requirements, level.unwrap_or(1.0));
    panels[0].bands = output;
    panels[1].bands = control;
    panels
}

/// The Bode chart with the pins' magnitudes, on an axis that holds them all.
fn draw_bode<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    view: &View,
    overlay: &Overlay,
    style: Style,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let current = BodeData::of(view);
    let pinned: Vec<BodeData> = overlay.pins.iter().map(|p| BodeData::of(&p.view)).collect();
    let mut panels = current.panels();
    for (i, (pin, data)) in overlay.pins.iter().zip(&pinned).enumerate() {
        for (panel, y) in panels.iter_mut().zip([data.error_db.as_slice(), data.control_db.as_slice()]) {
            let (label, x, colour) = (pin.label.clone(), data.log_omega.as_slice(), palette::pin(i));
            panel.lines.push(Line { label, x, y, colour, faint: false });
        }
    }
    for panel in &mut panels {
        if panel.lines.len() > 1 {
            panel.lines[0].label = "current".into();
        }
        let all: Vec<f64> = panel.lines.iter().flat_map(|l| l.y.iter().copied()).collect();
        panel.y_range = Some(db_range(&all));
    }
    draw_panels(area, &panels, style)
}

/// The pins' γ%,imp curves.
fn gauge_lines(overlay: &Overlay) -> Vec<Line<'_>> {
    let mut lines = Vec::new();
    for (i, pin) in overlay.pins.iter().enumerate() {
        let curve = &pin.view.gamma_imp_curve;
        let (x, y) = (curve.preview.as_slice(), curve.percent.as_slice());
        lines.push(Line { label: pin.label.clone(), x, y, colour: palette::pin(i), faint: false });
    }
    lines
}

/// The preview-gain panel with each pin's lines (named by the pin, and by the channel
/// when the pin has several).
pub fn gains_panel<'a>(view: &'a View, overlay: &'a Overlay) -> Panel<'a> {
    let mut panel = preview_gains::panel(view);
    for (i, pin) in overlay.pins.iter().enumerate() {
        let g = &pin.view.preview_gains;
        for l in &g.lines {
            let label = if g.lines.len() == 1 { pin.label.clone() } else { format!("{}: {}", pin.label, l.label) };
            let colour = palette::pin(i);
            panel.lines.push(Line { label, x: g.ahead.as_slice(), y: l.gains.as_slice(), colour, faint: false });
        }
    }
    panel
}

/// Draws `chart` of `view` with `overlay` filling `area`.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: Chart,
    view: &View,
    overlay: &Overlay,
    style: Style,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    match chart {
        Chart::Step => draw_panels(area, &step_panels(view, overlay), style),
        Chart::Bode => draw_bode(area, view, overlay, style),
        Chart::Gauge => gauge::draw_with(area, view, gauge_lines(overlay), style),
        Chart::PreviewGains => draw_panels(area, &[gains_panel(view, overlay)], style),
    }
}
