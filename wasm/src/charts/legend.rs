//! A chart's legend, drawn here rather than by plotters' `configure_series_labels`, which
//! measures each label with the font's own layout: in a browser that adds a `<span>` to
//! the page and reads its size, a layout of the whole page per label. This one measures
//! with the backend ([`DrawingArea::estimate_text_size`], the canvas' `measureText`).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{Style, palette};

/// What stands before a label: a stroke, a pole's or zero's marker of a size in pixels,
/// or a shaded region's fill.
#[derive(Debug, Clone, Copy)]
pub enum Swatch {
    Line(ShapeStyle),
    Cross(ShapeStyle, i32),
    Circle(ShapeStyle, i32),
    Fill(RGBColor),
}

/// The measured layout of a legend: label sizes, row height and column width (pixels).
struct Layout {
    pad: i32,
    swatch: i32,
    row: i32,
    column: i32,
}

impl Layout {
    fn new<DB: DrawingBackend>(
        plot: &DrawingArea<DB, Shift>,
        labels: &[&str],
        font: &TextStyle,
        style: Style,
    ) -> Result<Self, DrawingAreaErrorKind<DB::ErrorType>> {
        let sizes = labels.iter().map(|label| plot.estimate_text_size(label, font)).collect::<Result<Vec<_>, _>>()?;
        let (pad, swatch) = (style.px(4.0) as i32, style.px(18.0) as i32);
        let row = sizes.iter().map(|s| s.1).max().unwrap_or(0) as i32 + pad;
        let column = 2 * pad + swatch + sizes.iter().map(|s| s.0).max().unwrap_or(0) as i32;
        Ok(Layout { pad, swatch, row, column })
    }
}

/// The width and height in pixels of the one-column legend of `labels`.
pub fn size<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    labels: &[&str],
    font: &TextStyle,
    style: Style,
) -> Result<(u32, u32), DrawingAreaErrorKind<DB::ErrorType>> {
    let layout = Layout::new(area, labels, font, style)?;
    Ok(((layout.pad + layout.column) as u32, (layout.pad + layout.row * labels.len() as i32) as u32))
}

/// Draws the `(label, swatch)` entries with a label in a framed box in the upper right
/// corner of `plot` (a chart's plotting area in pixels), `margin` CSS pixels inside it:
/// in one column, or in as many as it takes to fit the plot's height.
pub fn draw<DB: DrawingBackend>(
    plot: &DrawingArea<DB, Shift>,
    entries: &[(String, Swatch)],
    font: &TextStyle,
    margin: f64,
    style: Style,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let entries: Vec<_> = entries.iter().filter(|(label, _)| !label.is_empty()).collect();
    if entries.is_empty() {
        return Ok(());
    }
    let labels: Vec<&str> = entries.iter().map(|(label, _)| label.as_str()).collect();
    let Layout { pad, swatch, row, column } = Layout::new(plot, &labels, font, style)?;
    let inset = style.px(margin) as i32;
    let (plot_width, plot_height) = plot.dim_in_pixel();
    let fit = ((plot_height as i32 - 2 * inset - pad) / row).max(1) as usize;
    let rows = entries.len().min(fit);
    let columns = entries.len().div_ceil(rows) as i32;
    let (width, height) = (pad + column * columns, pad + row * rows as i32);
    let (x0, y0) = (plot_width as i32 - inset - width, inset);
    let corners = [(x0, y0), (x0 + width, y0 + height)];
    plot.draw(&Rectangle::new(corners, WHITE.mix(0.85).filled()))?;
    plot.draw(&Rectangle::new(corners, ShapeStyle::from(&palette::AXIS).stroke_width(style.px(1.0))))?;
    let label_font = font.pos(Pos::new(HPos::Left, VPos::Center));
    for (i, (label, kind)) in entries.iter().enumerate() {
        let (c, r) = ((i / rows) as i32, (i % rows) as i32);
        let y = y0 + pad / 2 + row * r + row / 2;
        let (left, middle) = (x0 + pad + column * c, x0 + pad + column * c + swatch / 2);
        match *kind {
            Swatch::Line(stroke) => plot.draw(&PathElement::new(vec![(left, y), (left + swatch, y)], stroke))?,
            Swatch::Cross(stroke, size) => plot.draw(&Cross::new((middle, y), size, stroke))?,
            Swatch::Circle(stroke, size) => plot.draw(&Circle::new((middle, y), size, stroke))?,
            Swatch::Fill(colour) => {
                let half = row / 2 - pad / 2;
                plot.draw(&Rectangle::new([(left, y - half), (left + swatch, y + half)], colour.filled()))?
            }
        }
        plot.draw(&Text::new(label.clone(), (left + swatch + pad, y), label_font.clone()))?;
    }
    Ok(())
}
