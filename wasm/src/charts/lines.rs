//! Panels of line plots stacked top to bottom, sharing one look: the step responses,
//! the Bode magnitudes, the γ%,imp curve, the simulation trace and the bicycle's
//! eigenvalues against speed are all drawn by [`draw_panels`].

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
/// CSS pixels of plot width per x tick label (narrow panels get fewer labels).
const PX_PER_X_LABEL: f64 = 48.0;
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
/// region, a speed range); infinite ends reach the panel's edges.
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    pub x: Range<f64>,
    pub y: Range<f64>,
    pub colour: RGBColor,
    /// The legend's entry (none if empty).
    pub label: String,
}

impl Band {
    /// A requirement's forbidden region, in [`palette::BAND`], unlabelled.
    pub fn forbidden(x: Range<f64>, y: Range<f64>) -> Self {
        Band { x, y, colour: palette::BAND, label: String::new() }
    }
}

/// Circles at data points (a schedule's design points), drawn over the lines.
#[derive(Debug, Clone)]
pub struct Markers<'a> {
    /// The legend's entry (none if empty).
    pub label: String,
    pub x: &'a [f64],
    pub y: &'a [f64],
    pub colour: RGBColor,
    /// Filled discs, else rings.
    pub filled: bool,
}

/// Where a panel's legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LegendPlace {
    /// In the plot's upper right corner.
    Inside,
    /// Beside the plot on the right, so that it covers no data; below it when that
    /// would leave the plot less than two thirds of the width.
    Outside,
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
    /// Point markers, drawn over the lines.
    pub markers: Vec<Markers<'a>>,
    /// A fixed y range instead of the data's.
    pub y_range: Option<Range<f64>>,
    pub legend: LegendPlace,
}

impl<'a> Panel<'a> {
    /// A panel with a linear x axis, no marks, bands or markers, the data's y range and
    /// the legend inside.
    pub fn linear(title: impl Into<String>, x_desc: &str, y_desc: &str, lines: Vec<Line<'a>>) -> Self {
        Panel {
            title: title.into(),
            x_desc: x_desc.into(),
            y_desc: y_desc.into(),
            x_scale: XScale::Linear,
            lines,
            marks: Vec::new(),
            bands: Vec::new(),
            markers: Vec::new(),
            y_range: None,
            legend: LegendPlace::Inside,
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

/// How many tick labels fit along `length` device pixels of axis at one per `per_label`
/// CSS pixels ([`PX_PER_Y_LABEL`], [`PX_PER_X_LABEL`]): between 2 and `most`.
fn label_count(length: u32, per_label: f64, most: usize, style: Style) -> usize {
    ((f64::from(length) / (per_label * style.scale)) as usize).clamp(2, most)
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

/// The parts of the polyline `points` inside the band `y` of y values: a line that leaves
/// it ends at the edge, where it crosses, and starts again where it comes back (plotters
/// would draw a point outside on the edge, as if the line ran along it).
pub fn clip_to(points: Vec<(f64, f64)>, y: &Range<f64>) -> Vec<Vec<(f64, f64)>> {
    let inside = |p: &(f64, f64)| y.contains(&p.1) || p.1 == y.end;
    // The edge beyond which a point outside lies, and where segment p–q meets an edge.
    let edge = |p: &(f64, f64)| if p.1 > y.end { y.end } else { y.start };
    let at = |p: (f64, f64), q: (f64, f64), e: f64| (p.0 + (q.0 - p.0) * (e - p.1) / (q.1 - p.1), e);
    let mut runs = Vec::new();
    let mut run: Vec<(f64, f64)> = Vec::new();
    for (i, &q) in points.iter().enumerate() {
        let Some(p) = i.checked_sub(1).map(|j| points[j]) else {
            if inside(&q) {
                run.push(q);
            }
            continue;
        };
        match (inside(&p), inside(&q)) {
            (true, true) => run.push(q),
            (false, true) => run.extend([at(p, q, edge(&p)), q]),
            (true, false) => {
                run.push(at(p, q, edge(&q)));
                runs.push(std::mem::take(&mut run));
            }
            (false, false) if edge(&p) != edge(&q) => runs.push(vec![at(p, q, edge(&p)), at(p, q, edge(&q))]),
            (false, false) => {}
        }
    }
    if !run.is_empty() {
        runs.push(run);
    }
    runs
}

/// The text row of each mark label spanning `spans` (pixels, start to end) in turn: the
/// first row in which it keeps `gap` from every label already there, so that labels of
/// marks close together stack instead of overprinting.
pub fn label_rows(spans: &[(i32, i32)], gap: i32) -> Vec<usize> {
    let mut rows: Vec<Vec<(i32, i32)>> = Vec::new();
    spans
        .iter()
        .map(|&(start, end)| {
            let clear = |row: &Vec<(i32, i32)>| row.iter().all(|&(a, b)| end + gap <= a || b + gap <= start);
            let row = rows.iter().position(clear).unwrap_or(rows.len());
            if row == rows.len() {
                rows.push(Vec::new());
            }
            rows[row].push((start, end));
            row
        })
        .collect()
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

/// A panel's text in `size` CSS pixels.
fn text(style: Style, size: f64) -> TextStyle<'static> {
    ("sans-serif", style.font(size)).into_font().color(&palette::INK)
}

/// The stroke of a line: thinner and lighter when faint.
fn stroke(line: &Line, style: Style) -> ShapeStyle {
    let width = style.px(if line.faint { 1.0 } else { 1.8 });
    let colour = if line.faint { line.colour.mix(0.6) } else { line.colour.to_rgba() };
    ShapeStyle::from(colour).stroke_width(width)
}

/// The style and radius (pixels) of a marker.
fn marker(markers: &Markers, style: Style) -> (ShapeStyle, i32) {
    let shape = ShapeStyle::from(&markers.colour).stroke_width(style.px(1.5));
    (if markers.filled { shape.filled() } else { shape }, style.px(4.0) as i32)
}

/// The legend's entries of a panel: its labelled lines, bands and markers, in that order.
fn legend_entries(panel: &Panel, style: Style) -> Vec<(String, Swatch)> {
    let lines = panel.lines.iter().map(|l| (l.label.clone(), Swatch::Line(stroke(l, style))));
    let bands = panel.bands.iter().map(|b| (b.label.clone(), Swatch::Fill(b.colour)));
    let markers = panel.markers.iter().map(|m| {
        let (shape, size) = marker(m, style);
        (m.label.clone(), Swatch::Circle(shape, size))
    });
    lines.chain(bands).chain(markers).filter(|(label, _)| !label.is_empty()).collect()
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    style: Style,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let entries = legend_entries(panel, style);
    let font = text(style, 11.0);
    match panel.legend {
        LegendPlace::Inside => {
            let plot = draw_plot(area, panel, style)?;
            legend::draw(&plot, &entries, &font, 4.0, style)
        }
        LegendPlace::Outside => {
            let labels: Vec<&str> = entries.iter().map(|(label, _)| label.as_str()).collect();
            let (width, height) = legend::size(area, &labels, &font, style)?;
            let (area_width, area_height) = area.dim_in_pixel();
            let (plot, key) = if 3 * width <= area_width {
                area.split_horizontally(area_width.saturating_sub(width + style.px(MARGIN)))
            } else {
                area.split_vertically(area_height.saturating_sub(height + 2 * style.px(MARGIN)))
            };
            draw_plot(&plot, panel, style)?;
            legend::draw(&key, &entries, &font, MARGIN, style)
        }
    }
}

/// Draws the panel's axes, bands, marks, lines and markers; returns the plotting area.
fn draw_plot<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    style: Style,
) -> Result<DrawingArea<DB, Shift>, DrawingAreaErrorKind<DB::ErrorType>> {
    let xs = || panel.lines.iter().flat_map(|l| l.x.iter().copied());
    let x_range = range(xs(), 0.0);
    let y_range =
        panel.y_range.clone().unwrap_or_else(|| range(panel.lines.iter().flat_map(|l| l.y.iter().copied()), PADDING));
    let text = |size: f64| text(style, size);
    let mut chart = ChartBuilder::on(area)
        .margin(style.px(MARGIN))
        .caption(&panel.title, text(14.0))
        .x_label_area_size(style.px(X_LABEL_AREA))
        .y_label_area_size(style.px(Y_LABEL_AREA))
        .build_cartesian_2d(x_range.clone(), y_range.clone())?;
    let log = panel.x_scale == XScale::Log10;
    // On a log axis only the decades are labelled (10^k with k whole).
    let (x_span, y_span) = (x_range.end - x_range.start, y_range.end - y_range.start);
    let (plot_width, plot_height) = chart.plotting_area().dim_in_pixel();
    // At most plotters' default of 11 along x, so that wide panels keep their ticks.
    let (x_labels, y_labels) =
        (label_count(plot_width, PX_PER_X_LABEL, 11, style), label_count(plot_height, PX_PER_Y_LABEL, 10, style));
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
        .x_labels(x_labels)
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
        chart.draw_series(std::iter::once(Rectangle::new([a, b], band.colour.filled())))?;
    }
    let (inset, line_height) = (style.px(3.0) as i32, style.px(14.0) as i32);
    let mut spans = Vec::with_capacity(panel.marks.len());
    for (x, label) in &panel.marks {
        let start = chart.backend_coord(&(*x, y_range.end)).0 + inset;
        spans.push((start, start + area.estimate_text_size(label, &text(11.0))?.0 as i32));
    }
    for ((x, label), row) in panel.marks.iter().zip(label_rows(&spans, inset)) {
        let mark = ShapeStyle::from(&palette::BOUNDARY).stroke_width(style.px(1.0));
        let at = vec![(*x, y_range.start), (*x, y_range.end)];
        chart.draw_series(std::iter::once(PathElement::new(at, mark)))?;
        let offset = (inset, style.px(4.0) as i32 + row as i32 * line_height);
        chart.draw_series(std::iter::once(
            EmptyElement::at((*x, y_range.end)) + Text::new(label.clone(), offset, text(11.0)),
        ))?;
    }
    for line in &panel.lines {
        let points = line.x.iter().zip(line.y).filter(|(x, y)| x.is_finite() && y.is_finite()).map(|(x, y)| (*x, *y));
        for run in clip_to(thin_to_pixels(points, &x_range, plot_width), &y_range) {
            chart.draw_series(LineSeries::new(run, stroke(line, style)))?;
        }
    }
    for markers in &panel.markers {
        let (shape, size) = marker(markers, style);
        let points = markers.x.iter().zip(markers.y).map(|(x, y)| Circle::new((*x, *y), size, shape));
        chart.draw_series(points)?;
    }
    Ok(chart.plotting_area().strip_coord_spec())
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
    fn short_panels_get_fewer_y_labels_and_narrow_ones_fewer_x_labels() {
        let (css, hidpi) = (Style { scale: 1.0 }, Style { scale: 2.0 });
        let y = |height, style| label_count(height, PX_PER_Y_LABEL, 10, style);
        let x = |width, style| label_count(width, PX_PER_X_LABEL, 11, style);
        assert_eq!(y(20, css), 2);
        assert_eq!(y(60, css), 3);
        assert_eq!(y(120, css), 7);
        assert_eq!(y(240, hidpi), 7);
        assert_eq!(y(2000, css), 10);
        assert_eq!(x(300, css), 6);
        assert_eq!(x(600, hidpi), 6);
        assert_eq!(x(900, css), 11);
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
    fn lines_leaving_the_y_range_end_at_its_edge() {
        let line = vec![(0.0, 0.0), (1.0, 2.0), (2.0, 4.0), (3.0, 2.0), (4.0, -4.0), (5.0, 0.0)];
        assert_eq!(
            clip_to(line, &(-2.0..3.0)),
            vec![
                vec![(0.0, 0.0), (1.0, 2.0), (1.5, 3.0)],
                vec![(2.5, 3.0), (3.0, 2.0), (3.6666666666666665, -2.0)],
                vec![(4.5, -2.0), (5.0, 0.0)]
            ]
        );
        assert_eq!(clip_to(vec![(0.0, 5.0), (1.0, 6.0)], &(0.0..1.0)), Vec::<Vec<(f64, f64)>>::new());
        // Straight through the band in one segment.
        assert_eq!(clip_to(vec![(0.0, -1.0), (1.0, 3.0)], &(0.0..2.0)), vec![vec![(0.25, 0.0), (0.75, 2.0)]]);
        assert_eq!(clip_to(vec![(0.0, 1.0)], &(0.0..1.0)), vec![vec![(0.0, 1.0)]]);
    }

    #[test]
    fn close_mark_labels_stack() {
        assert_eq!(label_rows(&[(0, 50), (60, 100)], 3), vec![0, 0]);
        assert_eq!(label_rows(&[(0, 50), (40, 100), (120, 150), (45, 60)], 3), vec![0, 1, 0, 2]);
        assert_eq!(label_rows(&[(100, 150), (0, 60)], 3), vec![0, 0]);
        assert!(label_rows(&[], 3).is_empty());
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
