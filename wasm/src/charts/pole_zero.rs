//! The pole-zero map: poles as ×, zeros as ○, with the stability boundary of the domain
//! (the unit circle for a discrete system, the imaginary axis for a continuous one) and
//! the same scale on both axes, so that the unit circle is drawn as a circle.

use std::ops::Range;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use preview_core::Result;
use preview_core::linalg::c64;
use preview_core::lti::{TimeDomain, TransferFunction};

use super::legend::{self, Swatch};
use super::lines::tick;
use super::{Style, palette};

/// Margin around the chart, in CSS pixels.
const MARGIN: f64 = 12.0;
/// Height of the area below the plot that holds the real-axis tick labels and title.
const X_LABEL_AREA: f64 = 42.0;
/// Width of the area left of the plot that holds the imaginary-axis labels and title.
const Y_LABEL_AREA: f64 = 58.0;
/// Fraction of blank space added around the furthest root or boundary point.
const PADDING: f64 = 0.15;
/// Roots closer than this (CSS pixels on screen) share one marker with a count beside it.
const MERGE_DISTANCE: f64 = 2.0;
/// Half the width of a marker, CSS pixels.
const MARKER: f64 = 6.0;
/// Points on the drawn unit circle.
const CIRCLE_POINTS: usize = 721;

/// The poles and zeros of a system and the domain they live in.
#[derive(Debug, Clone, PartialEq)]
pub struct PoleZeroMap {
    pub poles: Vec<c64>,
    pub zeros: Vec<c64>,
    pub domain: TimeDomain,
}

impl PoleZeroMap {
    /// The poles and (finite) zeros of a transfer function.
    pub fn of(tf: &TransferFunction) -> Result<Self> {
        Ok(PoleZeroMap { poles: tf.poles()?, zeros: tf.zeros()?, domain: tf.domain })
    }

    /// The name of the complex variable: `z` (discrete) or `s` (continuous).
    pub fn variable(&self) -> char {
        if self.domain.is_discrete() { 'z' } else { 's' }
    }

    /// All finite roots, poles then zeros.
    fn roots(&self) -> impl Iterator<Item = &c64> {
        self.poles.iter().chain(&self.zeros).filter(|r| r.re.is_finite() && r.im.is_finite())
    }
}

/// The visible rectangle of the complex plane.
#[derive(Debug, Clone, PartialEq)]
pub struct Viewport {
    pub re: Range<f64>,
    pub im: Range<f64>,
}

impl Viewport {
    /// The smallest window, symmetric about the real axis, that shows every root and the
    /// stability boundary with [`PADDING`] to spare, with equal units per pixel on both
    /// axes for a plot `width` × `height` pixels in size.
    pub fn fit(map: &PoleZeroMap, width: u32, height: u32) -> Viewport {
        // The boundary's extent: the unit circle, or the origin on the imaginary axis.
        let (mut lo, mut hi, mut top) = if map.domain.is_discrete() { (-1.0, 1.0, 1.0) } else { (0.0, 0.0, 0.0) };
        for r in map.roots() {
            lo = f64::min(lo, r.re);
            hi = f64::max(hi, r.re);
            top = f64::max(top, r.im.abs());
        }
        let (centre, mut half_re, mut half_im) = ((lo + hi) / 2.0, (hi - lo) / 2.0, top);
        if half_re == 0.0 && half_im == 0.0 {
            // Only the origin to show (e.g. 1/s): a unit window around it.
            (half_re, half_im) = (1.0, 1.0);
        }
        let (w, h) = (f64::from(width.max(1)), f64::from(height.max(1)));
        let per_pixel = (1.0 + PADDING) * f64::max(2.0 * half_re / w, 2.0 * half_im / h);
        let (half_re, half_im) = (per_pixel * w / 2.0, per_pixel * h / 2.0);
        Viewport { re: centre - half_re..centre + half_re, im: -half_im..half_im }
    }

    /// Complex-plane units per pixel along the real axis of a plot `width` pixels wide.
    fn per_pixel(&self, width: u32) -> f64 {
        (self.re.end - self.re.start) / f64::from(width.max(1))
    }
}

/// Roots within `distance` of each other, grouped: each group's first root and its size.
fn group(roots: &[c64], distance: f64) -> Vec<(c64, usize)> {
    let mut groups: Vec<(c64, usize)> = Vec::new();
    for r in roots.iter().filter(|r| r.re.is_finite() && r.im.is_finite()) {
        match groups.iter_mut().find(|(g, _)| (*g - *r).norm() <= distance) {
            Some((_, count)) => *count += 1,
            None => groups.push((*r, 1)),
        }
    }
    groups
}

/// Draws the pole-zero map of `map` filling `area`.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    map: &PoleZeroMap,
    style: Style,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (width, height) = area.dim_in_pixel();
    let (margin, x_labels, y_labels) = (style.px(MARGIN), style.px(X_LABEL_AREA), style.px(Y_LABEL_AREA));
    let plot_w = width.saturating_sub(2 * margin + y_labels);
    let plot_h = height.saturating_sub(2 * margin + x_labels);
    let view = Viewport::fit(map, plot_w, plot_h);

    area.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(area)
        .margin(margin)
        .x_label_area_size(x_labels)
        .y_label_area_size(y_labels)
        .build_cartesian_2d(view.re.clone(), view.im.clone())?;

    let text = |size: f64| ("sans-serif", style.font(size)).into_font().color(&palette::INK);
    let var = map.variable();
    let (x_desc, y_desc) = (format!("Re({var})"), format!("Im({var})"));
    chart
        .configure_mesh()
        .light_line_style(RGBColor(238, 238, 238))
        .bold_line_style(RGBColor(222, 222, 222))
        .axis_style(ShapeStyle::from(&palette::INK).stroke_width(style.px(1.0)))
        .label_style(text(12.0))
        .axis_desc_style(text(14.0))
        .x_label_formatter(&|v: &f64| tick(*v, view.re.end - view.re.start))
        .y_label_formatter(&|v: &f64| tick(*v, view.im.end - view.im.start))
        .x_desc(x_desc)
        .y_desc(y_desc)
        .draw()?;

    draw_axes_and_boundary(&mut chart, map.domain, &view, style)?;

    let merge = MERGE_DISTANCE * style.scale * view.per_pixel(plot_w);
    let marker = style.px(MARKER) as i32;
    let pole_style = ShapeStyle::from(&palette::POLE).stroke_width(style.px(2.0));
    let zero_style = ShapeStyle::from(&palette::ZERO).stroke_width(style.px(2.0));
    let poles = group(&map.poles, merge);
    let zeros = group(&map.zeros, merge);

    chart.draw_series(poles.iter().map(|(p, _)| Cross::new((p.re, p.im), marker, pole_style)))?;
    chart.draw_series(zeros.iter().map(|(z, _)| Circle::new((z.re, z.im), marker, zero_style)))?;
    let counts = poles.iter().chain(&zeros).filter(|(_, n)| *n > 1);
    chart.draw_series(counts.map(|(r, n)| {
        let offset = (marker + style.px(2.0) as i32, -marker - style.px(10.0) as i32);
        EmptyElement::at((r.re, r.im)) + Text::new(format!("{n}"), offset, text(12.0))
    }))?;

    let entries = [
        (format!("pole ({})", map.poles.len()), Swatch::Cross(pole_style, marker)),
        (format!("zero ({})", map.zeros.len()), Swatch::Circle(zero_style, marker)),
    ];
    legend::draw(&chart.plotting_area().strip_coord_spec(), &entries, &text(12.0), 6.0, style)?;
    area.present()
}

/// The real and imaginary axes through the origin, and the domain's stability boundary:
/// the unit circle |z| = 1, or the imaginary axis Re(s) = 0 drawn heavier.
fn draw_axes_and_boundary<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    domain: TimeDomain,
    view: &Viewport,
    style: Style,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let thin = ShapeStyle::from(&palette::AXIS).stroke_width(style.px(1.0));
    let boundary = ShapeStyle::from(&palette::BOUNDARY).stroke_width(style.px(1.5));
    let real_axis = vec![(view.re.start, 0.0), (view.re.end, 0.0)];
    let imaginary_axis = vec![(0.0, view.im.start), (0.0, view.im.end)];
    chart.draw_series(std::iter::once(PathElement::new(real_axis, thin)))?;
    match domain {
        TimeDomain::Discrete { .. } => {
            chart.draw_series(std::iter::once(PathElement::new(imaginary_axis, thin)))?;
            let circle = (0..CIRCLE_POINTS).map(|k| {
                let theta = std::f64::consts::TAU * k as f64 / (CIRCLE_POINTS - 1) as f64;
                (theta.cos(), theta.sin())
            });
            chart.draw_series(std::iter::once(PathElement::new(circle.collect::<Vec<_>>(), boundary)))?;
        }
        TimeDomain::Continuous => {
            chart.draw_series(std::iter::once(PathElement::new(imaginary_axis, boundary)))?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map(poles: &[(f64, f64)], zeros: &[(f64, f64)], domain: TimeDomain) -> PoleZeroMap {
        let c = |v: &[(f64, f64)]| v.iter().map(|&(re, im)| c64::new(re, im)).collect();
        PoleZeroMap { poles: c(poles), zeros: c(zeros), domain }
    }

    fn contains(view: &Viewport, r: (f64, f64)) -> bool {
        view.re.contains(&r.0) && view.im.contains(&r.1)
    }

    #[test]
    fn discrete_view_holds_the_unit_circle_and_every_root_with_equal_scales() {
        let m = map(&[(0.6, 0.37), (0.6, -0.37), (-2.5, 0.0)], &[(0.5, 0.0)], TimeDomain::Discrete { ts: 0.1 });
        let v = Viewport::fit(&m, 600, 300);
        for r in [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0), (-2.5, 0.0), (0.6, 0.37)] {
            assert!(contains(&v, r), "{r:?} outside {v:?}");
        }
        let per_px_re = (v.re.end - v.re.start) / 600.0;
        let per_px_im = (v.im.end - v.im.start) / 300.0;
        assert!((per_px_re - per_px_im).abs() < 1e-12 * per_px_re);
        assert_eq!(v.im.start, -v.im.end);
    }

    #[test]
    fn continuous_view_holds_the_imaginary_axis_and_is_tight() {
        let m = map(&[(0.0, 0.0), (-1.0, 10.0), (-1.0, -10.0)], &[], TimeDomain::Continuous);
        let v = Viewport::fit(&m, 400, 400);
        assert!(contains(&v, (0.0, 10.0)) && contains(&v, (-1.0, -10.0)));
        // The imaginary extent decides the scale: 10 plus the padding, no more.
        assert!((v.im.end - 10.0 * (1.0 + PADDING)).abs() < 1e-12);
    }

    #[test]
    fn lone_root_at_the_origin_gets_a_unit_window() {
        let m = map(&[(0.0, 0.0)], &[], TimeDomain::Continuous);
        let v = Viewport::fit(&m, 100, 100);
        assert!(v.re.end > 1.0 && v.re.start < -1.0 && v.im.end > 1.0);
    }

    #[test]
    fn nearby_roots_share_a_marker_distant_ones_do_not() {
        let roots = [c64::new(1.0, 0.0), c64::new(1.0 + 1e-9, 0.0), c64::new(1.0, -1e-9), c64::new(0.5, 0.0)];
        assert_eq!(group(&roots, 1e-6), vec![(roots[0], 3), (roots[3], 1)]);
        assert_eq!(group(&roots, 1e-12).len(), 4);
    }
}
