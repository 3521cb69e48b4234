//! The bicycle preset's animation frame (thesis §9.9.4, Figs. 9.9–9.11): a top view of
//! the planned path with the closed-loop track so far and the bicycle drawn at time t
//! (an outline oriented by its yaw ψ), beside the roll and steer angle traces with a
//! cursor at t.
//!
//! The data is the preset's recorded run ([`BicycleRun`], `www/presets/bicycle-chicane.json`):
//! the planned path (`plan.x`, `plan.y`) and the trajectory sampled at Ts
//! (`trajectory.t`, `x`, `y`, `psi`, `roll`, `steer`, angles in radians), with
//! `metrics.roll_limit_deg` marking ±φ_max on the roll trace.
//! Drawing is a pure function of that data and t, so the page animates by calling it
//! with a moving t and the native tests read the geometry back out of an SVG.

use std::ops::Range;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use preview_core::presets::{BicycleRun, Pose};

use super::{Style, palette};

/// Margin around each panel, CSS pixels.
const MARGIN: f64 = 10.0;
/// Label areas of the panels, CSS pixels.
const X_LABEL_AREA: f64 = 34.0;
const Y_LABEL_AREA: f64 = 48.0;
/// Share of the width given to the top view.
const TOP_VIEW_SHARE: f64 = 0.6;
/// Blank space around the path in the top view, as a fraction of its extent.
const PADDING: f64 = 0.08;
/// Length of the drawn bicycle outline, CSS pixels (at least the true wheelbase).
const BIKE_LENGTH: f64 = 26.0;
/// The bicycle's true wheelbase (Table C.1), m: the outline is never drawn shorter.
const WHEELBASE: f64 = 1.02;

/// Colours of this chart: the shared [`palette`] (Okabe–Ito).
pub mod colours {
    use super::palette::{BOUNDARY, REFERENCE, SERIES};
    use plotters::style::RGBColor;
    /// The planned path (grey, as a reference).
    pub const PATH: RGBColor = REFERENCE;
    /// The closed-loop track up to t (blue).
    pub const TRACK: RGBColor = SERIES[0];
    /// The bicycle outline (vermilion).
    pub const BIKE: RGBColor = SERIES[1];
    /// The roll trace (bluish green).
    pub const ROLL: RGBColor = SERIES[2];
    /// The steer trace (reddish purple).
    pub const STEER: RGBColor = SERIES[3];
    /// The ±φ_max lines (orange).
    pub const LIMIT: RGBColor = SERIES[4];
    /// The time cursor (dark grey, apart from the ink of the axes and the outline).
    pub const CURSOR: RGBColor = BOUNDARY;
}

/// The top view's window: the planned path and the track with [`PADDING`], with equal
/// metres per pixel on both axes for a plot `width` × `height` pixels in size.
pub fn top_view(run: &BicycleRun, width: u32, height: u32) -> (Range<f64>, Range<f64>) {
    let extent = |a: &[f64], b: &[f64]| {
        a.iter().chain(b).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| (lo.min(x), hi.max(x)))
    };
    let ((x0, x1), (y0, y1)) = (extent(&run.plan.x, &run.trajectory.x), extent(&run.plan.y, &run.trajectory.y));
    let (w, h) = (f64::from(width.max(1)), f64::from(height.max(1)));
    let per_pixel = (1.0 + 2.0 * PADDING) * f64::max((x1 - x0).max(1.0) / w, (y1 - y0).max(1.0) / h);
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let (hx, hy) = (per_pixel * w / 2.0, per_pixel * h / 2.0);
    (cx - hx..cx + hx, cy - hy..cy + hy)
}

/// The bicycle outline at `pose`, `length` metres long: a pointed hull whose nose
/// points along ψ (the rear contact p at the tail, as p is the rear contact).
pub fn outline(pose: &Pose, length: f64) -> Vec<(f64, f64)> {
    let (s, c) = pose.psi.sin_cos();
    let half = 0.18 * length;
    // Body-frame points (forward, left), tail to nose and back.
    let hull = [(0.0, half), (0.75 * length, half), (length, 0.0), (0.75 * length, -half), (0.0, -half)];
    hull.iter().map(|&(f, l)| (pose.x + f * c - l * s, pose.y + f * s + l * c)).collect()
}

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws the frame at time `t` (s) of `run` (checked with [`BicycleRun::validate`])
/// filling `area`: the top view on the left, roll above steer on the right.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    run: &BicycleRun,
    t: f64,
    style: Style,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    area.fill(&WHITE)?;
    let width = area.dim_in_pixel().0;
    let (left, right) = area.split_horizontally((f64::from(width) * TOP_VIEW_SHARE).round() as u32);
    let (upper, lower) = right.split_vertically(right.dim_in_pixel().1 / 2);
    let pose = run.pose(t);
    draw_top_view(&left, run, &pose, style)?;
    let limit = run.metrics.roll_limit_deg;
    draw_trace(
        &upper,
        run,
        &pose,
        Trace {
            name: "roll φ (°)",
            values: &run.trajectory.roll,
            now: pose.roll,
            colour: colours::ROLL,
            limit: Some(limit),
        },
        style,
    )?;
    draw_trace(
        &lower,
        run,
        &pose,
        Trace {
            name: "steer δ (°)",
            values: &run.trajectory.steer,
            now: pose.steer,
            colour: colours::STEER,
            limit: None,
        },
        style,
    )?;
    area.present()
}

/// A text style of `size` CSS pixels.
fn text(style: Style, size: f64) -> TextStyle<'static> {
    ("sans-serif", style.font(size)).into_font().color(&palette::INK)
}

/// An empty chart with a light mesh, its axes described.
fn frame<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    x: Range<f64>,
    y: Range<f64>,
    desc: (&str, &str),
    style: Style,
) -> Result<Chart<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    let mut chart = ChartBuilder::on(area)
        .margin(style.px(MARGIN))
        .x_label_area_size(style.px(X_LABEL_AREA))
        .y_label_area_size(style.px(Y_LABEL_AREA))
        .build_cartesian_2d(x, y)?;
    chart
        .configure_mesh()
        .light_line_style(RGBColor(240, 240, 240))
        .bold_line_style(RGBColor(225, 225, 225))
        .axis_style(ShapeStyle::from(&palette::INK).stroke_width(style.px(1.0)))
        .label_style(text(style, 11.0))
        .axis_desc_style(text(style, 12.0))
        .x_desc(desc.0)
        .y_desc(desc.1)
        .x_labels(6)
        .y_labels(5)
        .draw()?;
    Ok(chart)
}

/// The planned path, the track up to the pose and the bicycle outline, to scale.
fn draw_top_view<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    run: &BicycleRun,
    pose: &Pose,
    style: Style,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (w, h) = area.dim_in_pixel();
    let chrome = 2 * style.px(MARGIN);
    let plot = (w.saturating_sub(chrome + style.px(Y_LABEL_AREA)), h.saturating_sub(chrome + style.px(X_LABEL_AREA)));
    let (xr, yr) = top_view(run, plot.0, plot.1);
    let metres_per_px = (xr.end - xr.start) / f64::from(plot.0.max(1));
    let mut chart = frame(area, xr, yr, ("X (m)", "Y (m)"), style)?;
    let path: Vec<(f64, f64)> = run.plan.x.iter().copied().zip(run.plan.y.iter().copied()).collect();
    chart.draw_series(std::iter::once(PathElement::new(
        path,
        ShapeStyle::from(&colours::PATH).stroke_width(style.px(3.0)),
    )))?;
    let tr = &run.trajectory;
    let done = tr.t.partition_point(|&ti| ti <= pose.t);
    let track: Vec<(f64, f64)> =
        (0..done).map(|k| (tr.x[k], tr.y[k])).chain(std::iter::once((pose.x, pose.y))).collect();
    chart.draw_series(std::iter::once(PathElement::new(
        track,
        ShapeStyle::from(&colours::TRACK).stroke_width(style.px(1.5)),
    )))?;
    let length = (BIKE_LENGTH * style.scale * metres_per_px).max(WHEELBASE);
    let hull = outline(pose, length);
    let mut edge = hull.clone();
    edge.push(hull[0]);
    chart.draw_series(std::iter::once(Polygon::new(hull, colours::BIKE.filled())))?;
    chart.draw_series(std::iter::once(PathElement::new(
        edge,
        ShapeStyle::from(&palette::INK).stroke_width(style.px(1.0)),
    )))?;
    let label = format!("t = {:.2} s", pose.t);
    area.draw(&Text::new(
        label,
        (style.px(MARGIN + Y_LABEL_AREA + 6.0) as i32, style.px(MARGIN + 4.0) as i32),
        text(style, 13.0),
    ))?;
    Ok(())
}

/// One angle trace (radians in, degrees drawn).
struct Trace<'a> {
    name: &'a str,
    values: &'a [f64],
    now: f64,
    colour: RGBColor,
    /// ±limit lines (degrees).
    limit: Option<f64>,
}

/// A trace over the whole run with a vertical cursor and a dot at the pose's time.
fn draw_trace<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    run: &BicycleRun,
    pose: &Pose,
    trace: Trace<'_>,
    style: Style,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let degrees: Vec<f64> = trace.values.iter().map(|v| v.to_degrees()).collect();
    let top = degrees.iter().fold(trace.limit.unwrap_or(1.0), |m, v| m.max(v.abs())) * 1.1;
    let span = run.span();
    let mut chart = frame(area, span.clone(), -top..top, ("t (s)", trace.name), style)?;
    if let Some(limit) = trace.limit {
        let dashed = ShapeStyle::from(&colours::LIMIT).stroke_width(style.px(1.0));
        for level in [limit, -limit] {
            chart
                .draw_series(std::iter::once(PathElement::new(vec![(span.start, level), (span.end, level)], dashed)))?;
        }
    }
    let line = run.trajectory.t.iter().copied().zip(degrees.iter().copied());
    chart.draw_series(LineSeries::new(line, ShapeStyle::from(&trace.colour).stroke_width(style.px(1.5))))?;
    let cursor = vec![(pose.t, -top), (pose.t, top)];
    chart.draw_series(std::iter::once(PathElement::new(
        cursor,
        ShapeStyle::from(&colours::CURSOR).stroke_width(style.px(1.0)),
    )))?;
    chart.draw_series(std::iter::once(Circle::new(
        (pose.t, trace.now.to_degrees()),
        style.px(4.0),
        colours::CURSOR.filled(),
    )))?;
    Ok(())
}
