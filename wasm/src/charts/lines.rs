//! Panels of line plots stacked top to bottom, sharing one look: the step responses,
//! the Bode magnitudes, the γ%,imp curve and the simulation trace are all drawn by
//! [`draw_panels`].

use std::ops::Range;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::legend::{self, Swatch};
use super::{Style, palette};

/// Margin around each panel, CSS pixels.
const MARGIN: f64 = 10.0;
/// Height of the x-label area, CSS pixels.
const X_LABEL_AREA: f64 = 34.0;
/// Width of the y-label area, CSS pixels.
const Y_LABEL_AREA: f64 = 62.0;
/// CSS pixels of plot height per y tick label (short panels get fewer labels).
const PX_PER_Y_LABEL: f64 = 16.0;
/// Fraction of the data range added above and below.
pub const PADDING: f64 = 0.06;

/// One line of a panel.
#[derive(Debug, Clone)]
pub struct Line<'a> {
    pub label: String,
    pub x: &'a [f64],
    pub y: &'a [f64],
    pub colour: RGBColor,
    /// Drawn thinner and lighter (a reference the other lines follow).
    pub faint: bool,
}

/// A shaded rectangle of a panel in data coordinates (a requirement's forbidden
/// region); infinite ends reach the panel's edges.
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    pub x: Range<f64>,
    pub y: Range<f64>,
}

/// How the x axis is labelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum XScale {
    Linear,
    /// x holds log₁₀ of the value; ticks are labelled with the value.
    Log10,
}

/// A panel: a title, axis names and its lines; `marks` are vertical lines at x (with a
/// label), e.g. the current N on the γ%,imp curve.
#[derive(Debug, Clone)]
pub struct Panel<'a> {
    pub title: String,
    pub x_desc: String,
    pub y_desc: String,
    pub x_scale: XScale,
    pub lines: Vec<Line<'a>>,
    pub marks: Vec<(f64, String)>,
    /// Shaded regions, drawn under the lines.
    pub bands: Vec<Band>,
    /// A fixed y range instead of the data's.
    pub y_range: Option<Range<f64>>,
}

impl<'a> Panel<'a> {
    /// A panel with a linear x axis, no marks and the data's y range.
    pub fn linear(title: impl Into<String>, x_desc: &str, y_desc: &str, lines: Vec<Line<'a>>) -> Self {
        Panel {
            title: title.into(),
            x_desc: x_desc.into(),
            y_desc: y_desc.into(),
            x_scale: XScale::Linear,
            lines,
            marks: Vec::new(),
            bands: Vec::new(),
            y_range: None,
        }
    }
}

/// A tick label with at most four decimals on an axis `span` wide. A value below 1e-9 of
/// the span is the rounding residue of a tick at zero (plotters places ticks by adding
/// steps, so a zero tick can arrive as −5.6e-17) and is labelled 0.
pub fn tick(v: f64, span: f64) -> String {
    let v = if v.abs() < 1e-9 * span.abs() { 0.0 } else { v };
    if v != 0.0 && (v.abs() >= 1e5 || v.abs() < 1e-3) {
        return format!("{v:.1e}");
    }
    let text = format!("{v:.4}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" { "0".to_string() } else { text.to_string() }
}

/// How many y tick labels fit in a plot `height` device pixels tall: one per
/// [`PX_PER_Y_LABEL`], between 2 and plotters' default 10.
fn y_label_count(height: u32, style: Style) -> usize {
    ((f64::from(height) / (PX_PER_Y_LABEL * style.scale)) as usize).clamp(2, 10)
}

/// The finite range of `values`, padded, never empty.
pub fn range(values: impl Iterator<Item = f64>, pad: f64) -> Range<f64> {
    let (lo, hi) =
        values.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if !lo.is_finite() {
        return -1.0..1.0;
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(1.0) {
        let half = lo.abs().max(1.0) * 0.5;
        return lo - half..hi + half;
    }
    lo - pad * span..hi + pad * span
}

/// The points of a line sorted by x as the canvas can show them: per pixel column of a
/// plot `width` pixels wide over `x_range`, the first, lowest, highest and last point
/// (in x order). The drawn line is the same to the pixel (every extreme is kept) with at
/// most four points a column, however long the series.
pub fn thin_to_pixels(points: impl Iterator<Item = (f64, f64)>, x_range: &Range<f64>, width: u32) -> Vec<(f64, f64)> {
    let span = x_range.end - x_range.start;
    let column = |x: f64| if span > 0.0 { ((x - x_range.start) / span * f64::from(width)).floor() as i64 } else { 0 };
    let mut out = Vec::new();
    let mut bucket: Vec<(f64, f64)> = Vec::new();
    let mut current = None;
    for p in points {
        let c = column(p.0);
        if current != Some(c) {
            flush_column(&mut bucket, &mut out);
            current = Some(c);
        }
        bucket.push(p);
    }
    flush_column(&mut bucket, &mut out);
    out
}

/// Moves one pixel column's points to `out`: all of them if at most four, else the
/// first, the lowest, the highest and the last, in x order.
fn flush_column(bucket: &mut Vec<(f64, f64)>, out: &mut Vec<(f64, f64)>) {
    if bucket.len() <= 4 {
        out.append(bucket);
        return;
    }
    let by_y = |a: &(usize, &(f64, f64)), b: &(usize, &(f64, f64))| a.1.1.total_cmp(&b.1.1);
    let lo = bucket.iter().enumerate().min_by(by_y).map_or(0, |(i, _)| i);
    let hi = bucket.iter().enumerate().max_by(by_y).map_or(0, |(i, _)| i);
    let mut keep = [0, lo, hi, bucket.len() - 1];
    keep.sort_unstable();
    let mut last = None;
    for i in keep {
        if last != Some(i) {
            out.push(bucket[i]);
            last = Some(i);
        }
    }
    bucket.clear();
}

/// Draws `panels` stacked vertically in `area`.
pub fn draw_panels<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panels: &[Panel],
    style: Style,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    area.fill(&WHITE)?;
    let parts = area.split_evenly((panels.len().max(1), 1));
    for (panel, part) in panels.iter().zip(&parts) {
        draw_panel(part, panel, style)?;
    }
    area.present()
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    style: Style,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let xs = || panel.lines.iter().flat_map(|l| l.x.iter().copied());
    let x_range = range(xs(), 0.0);
    let y_range =
        panel.y_range.clone().unwrap_or_else(|| range(panel.lines.iter().flat_map(|l| l.y.iter().copied()), PADDING));
    let text = |size: f64| ("sans-serif", style.font(size)).into_font().color(&palette::INK);
    let mut chart = ChartBuilder::on(area)
        .margin(style.px(MARGIN))
        .caption(&panel.title, text(14.0))
        .x_label_area_size(style.px(X_LABEL_AREA))
        .y_label_area_size(style.px(Y_LABEL_AREA))
        .build_cartesian_2d(x_range.clone(), y_range.clone())?;
    let log = panel.x_scale == XScale::Log10;
    // On a log axis only the decades are labelled (10^k with k whole).
    let (x_span, y_span) = (x_range.end - x_range.start, y_range.end - y_range.start);
    let y_labels = y_label_count(chart.plotting_area().dim_in_pixel().1, style);
    let x_fmt = move |v: &f64| match log {
        false => tick(*v, x_span),
        true if (v - v.round()).abs() < 1e-9 => tick(10f64.powf(v.round()), 0.0),
        true => String::new(),
    };
    chart
        .configure_mesh()
        .light_line_style(RGBColor(240, 240, 240))
        .bold_line_style(RGBColor(222, 222, 222))
        .axis_style(ShapeStyle::from(&palette::INK).stroke_width(style.px(1.0)))
        .label_style(text(11.0))
        .axis_desc_style(text(12.0))
        .y_labels(y_labels)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&|v: &f64| tick(*v, y_span))
        .x_desc(panel.x_desc.as_str())
        .y_desc(panel.y_desc.as_str())
        .draw()?;
    let clamp = |v: f64, r: &Range<f64>| v.clamp(r.start, r.end);
    for band in &panel.bands {
        let corner = |x: f64, y: f64| (clamp(x, &x_range), clamp(y, &y_range));
        let (a, b) = (corner(band.x.start, band.y.start), corner(band.x.end, band.y.end));
        chart.draw_series(std::iter::once(Rectangle::new([a, b], palette::BAND.filled())))?;
    }
    for (x, label) in &panel.marks {
        let mark = ShapeStyle::from(&palette::BOUNDARY).stroke_width(style.px(1.0));
        let at = vec![(*x, y_range.start), (*x, y_range.end)];
        chart.draw_series(std::iter::once(PathElement::new(at, mark)))?;
        let offset = (style.px(3.0) as i32, style.px(4.0) as i32);
        chart.draw_series(std::iter::once(
            EmptyElement::at((*x, y_range.end)) + Text::new(label.clone(), offset, text(11.0)),
        ))?;
    }
    let plot_width = chart.plotting_area().dim_in_pixel().0;
    let mut entries = Vec::with_capacity(panel.lines.len());
    for line in &panel.lines {
        let width = style.px(if line.faint { 1.0 } else { 1.8 });
        let colour = if line.faint { line.colour.mix(0.6) } else { line.colour.to_rgba() };
        let stroke = ShapeStyle::from(colour).stroke_width(width);
        let points = line.x.iter().zip(line.y).filter(|(x, y)| x.is_finite() && y.is_finite()).map(|(x, y)| (*x, *y));
        chart.draw_series(LineSeries::new(thin_to_pixels(points, &x_range, plot_width), stroke))?;
        entries.push((line.label.clone(), Swatch::Line(stroke)));
    }
    legend::draw(&chart.plotting_area().strip_coord_spec(), &entries, &text(11.0), 4.0, style)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_are_padded_and_never_empty() {
        assert_eq!(range([1.0, 3.0].into_iter(), 0.5), 0.0..4.0);
        let flat = range([2.0, 2.0].into_iter(), 0.1);
        assert!(flat.start < 2.0 && flat.end > 2.0);
        assert_eq!(range([f64::NAN].into_iter(), 0.1), -1.0..1.0);
    }

    #[test]
    fn short_panels_get_fewer_y_labels() {
        let (css, hidpi) = (Style { scale: 1.0 }, Style { scale: 2.0 });
        assert_eq!(y_label_count(20, css), 2);
        assert_eq!(y_label_count(60, css), 3);
        assert_eq!(y_label_count(120, css), 7);
        assert_eq!(y_label_count(240, hidpi), 7);
        assert_eq!(y_label_count(2000, css), 10);
    }

    #[test]
    fn thinning_keeps_ends_and_extremes_within_four_points_a_column() {
        let x: Vec<f64> = (0..10_000).map(|i| i as f64 / 10_000.0).collect();
        let y: Vec<f64> = x.iter().map(|t| (40.0 * t).sin() + if (t - 0.5).abs() < 1e-4 { 3.0 } else { 0.0 }).collect();
        let thin = thin_to_pixels(x.iter().copied().zip(y.iter().copied()), &(0.0..1.0), 300);
        assert!(thin.len() <= 4 * 301, "{}", thin.len());
        assert_eq!(thin.first(), Some(&(x[0], y[0])));
        assert_eq!(thin.last(), Some(&(x[9999], y[9999])));
        let peak = thin.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        assert_eq!(peak, y.iter().copied().fold(f64::MIN, f64::max), "the spike survives");
        assert!(thin.windows(2).all(|w| w[0].0 < w[1].0), "in x order");
        let short = thin_to_pixels([(0.0, 1.0), (0.5, 2.0)].into_iter(), &(0.0..1.0), 300);
        assert_eq!(short, vec![(0.0, 1.0), (0.5, 2.0)]);
    }

    #[test]
    fn ticks_are_short() {
        assert_eq!(tick(0.30000000000000004, 1.0), "0.3");
        assert_eq!(tick(-0.0, 1.0), "0");
        assert_eq!(tick(-5.551115123125783e-17, 1.3), "0");
        assert_eq!(tick(2e-4, 1e-3), "2.0e-4");
        assert_eq!(tick(250000.0, 1e6), "2.5e5");
        assert_eq!(tick(12.5, 20.0), "12.5");
        assert_eq!(tick(-2.0, 3.0), "-2");
    }
}
