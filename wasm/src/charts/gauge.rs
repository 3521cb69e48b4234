//! The γ%,imp gauge (eq. 4.49 with its radical, docs/formulation.md): a half-dial filled to the share
//! of the possible H2 improvement the design's N achieves, with the 99 % mark and the
//! smallest N that reaches it; below it, γ%,imp against N with the design's N marked.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::lines::{Line, Panel, draw_panels};
use super::{Style, palette};
use preview_core::view::{GAUGE_TARGET_PERCENT, View};

/// Points along the dial's arc.
const ARC_POINTS: usize = 181;
/// The dial's track colour.
const TRACK: RGBColor = RGBColor(225, 225, 225);

/// The point of the dial at `percent` (0 at the left, 100 at the right), `radius` pixels
/// from `centre`.
pub fn dial_point(centre: (i32, i32), radius: f64, percent: f64) -> (i32, i32) {
    let angle = std::f64::consts::PI * (1.0 - percent.clamp(0.0, 100.0) / 100.0);
    (centre.0 + (radius * angle.cos()).round() as i32, centre.1 - (radius * angle.sin()).round() as i32)
}

/// The points of the arc from 0 % to `to_percent`, `radius` pixels from `centre`.
fn arc(centre: (i32, i32), radius: f64, to_percent: f64) -> Vec<(i32, i32)> {
    let n = ((ARC_POINTS as f64 * to_percent / 100.0).ceil() as usize).max(2);
    (0..n).map(|i| dial_point(centre, radius, to_percent * i as f64 / (n - 1) as f64)).collect()
}

/// The band of the dial from 0 % to `to_percent`, `width` pixels wide, as a polygon (the
/// outer arc there and the inner arc back).
fn band(centre: (i32, i32), radius: f64, width: f64, to_percent: f64) -> Vec<(i32, i32)> {
    let mut points = arc(centre, radius + width / 2.0, to_percent);
    points.extend(arc(centre, radius - width / 2.0, to_percent).into_iter().rev());
    points
}

/// The texts under the dial.
pub fn captions(view: &View) -> (String, String) {
    let value = match view.gamma_imp_percent {
        Some(p) => format!("γ%,imp = {p:.1} % at N = {}", view.preview),
        // Noisy preview has no §4.5 analysis: it assumes the delay line is known exactly.
        None if view.noisy_preview.is_some() => "γ%,imp: exact preview only (§4.5)".into(),
        None => "γ%,imp is not available (the problem has no H2 solution)".into(),
    };
    let target = match (view.gamma_imp_percent, view.preview_for99) {
        (None, _) => String::new(),
        (_, Some(n)) => format!("{GAUGE_TARGET_PERCENT} % is reached at N = {n}"),
        (_, None) => format!("{GAUGE_TARGET_PERCENT} % is not reached by N = 100000"),
    };
    (value, target)
}

/// Draws the gauge of `view` filling `area`.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    view: &View,
    style: Style,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    draw_with(area, view, Vec::new(), style)
}

/// Draws the gauge of `view` with `others` (e.g. pinned designs' curves) on its γ%,imp
/// curve; the design's own curve is labelled "current" when there are others.
pub fn draw_with<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    view: &View,
    others: Vec<Line>,
    style: Style,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    area.fill(&WHITE)?;
    let (dial, curve) = area.split_vertically(area.dim_in_pixel().1 * 11 / 20);
    let (w, h) = dial.dim_in_pixel();
    let thickness = style.px(16.0);
    let radius = (f64::from(w) / 2.0 - f64::from(thickness) - f64::from(style.px(40.0)))
        .min(f64::from(h) - f64::from(style.px(64.0)))
        .max(10.0);
    let centre = ((w / 2) as i32, (f64::from(style.px(12.0)) + radius + f64::from(thickness)) as i32);
    let percent = view.gamma_imp_percent.unwrap_or(0.0);
    let width = f64::from(thickness);
    dial.draw(&Polygon::new(band(centre, radius, width, 100.0), TRACK.filled()))?;
    if view.gamma_imp_percent.is_some() {
        dial.draw(&Polygon::new(band(centre, radius, width, percent), palette::series(0).filled()))?;
    }
    let half = f64::from(thickness) * 0.9;
    let (inner, outer) = (
        dial_point(centre, radius - half, GAUGE_TARGET_PERCENT),
        dial_point(centre, radius + half, GAUGE_TARGET_PERCENT),
    );
    dial.draw(&PathElement::new(vec![inner, outer], ShapeStyle::from(&palette::INK).stroke_width(style.px(2.0))))?;
    let text = |size: f64| ("sans-serif", style.font(size)).into_font().color(&palette::INK);
    let label = dial_point(centre, radius + half + f64::from(style.px(6.0)), GAUGE_TARGET_PERCENT);
    dial.draw(&Text::new(
        format!("{GAUGE_TARGET_PERCENT} %"),
        (label.0 - style.px(14.0) as i32, label.1 - style.px(14.0) as i32),
        text(11.0),
    ))?;
    for (p, s) in [(0.0, "0 %"), (100.0, "100 %")] {
        let at = dial_point(centre, radius, p);
        dial.draw(&Text::new(s, (at.0 - style.px(14.0) as i32, at.1 + style.px(12.0) as i32), text(11.0)))?;
    }
    let (value, target) = captions(view);
    let line = style.px(20.0) as i32;
    let left = |s: &str, size: f64| centre.0 - (s.chars().count() as f64 * style.font(size) * 0.27) as i32;
    dial.draw(&Text::new(value.clone(), (left(&value, 15.0), centre.1 - line), text(15.0)))?;
    dial.draw(&Text::new(target.clone(), (left(&target, 12.0), centre.1 + style.px(4.0) as i32), text(12.0)))?;
    let x = view.gamma_imp_curve.preview.as_slice();
    let y = view.gamma_imp_curve.percent.as_slice();
    let mut marks = vec![(view.preview as f64, format!("N = {}", view.preview))];
    marks.extend(
        view.preview_for99.filter(|&n| n != view.preview).map(|n| (n as f64, format!("{GAUGE_TARGET_PERCENT} %"))),
    );
    let label = if others.is_empty() { String::new() } else { "current".into() };
    let mut lines = vec![Line { label, x, y, colour: palette::series(0), faint: false }];
    lines.extend(others);
    let panel = Panel {
        marks,
        y_range: Some(0.0..105.0),
        ..Panel::linear("γ%,imp against N", "preview N (samples)", "%", lines)
    };
    draw_panels(&curve, &[panel], style)?;
    area.present()
}
