//! The pole-zero chart drawn natively through plotters' SVG backend, checked by reading
//! the geometry back out of the SVG: the unit circle must be a circle about the origin,
//! and every × and ○ must sit where its root is, in the circle's own units.
#![cfg(not(target_arch = "wasm32"))]

use plotters::prelude::*;
use plotters_svg::SVGBackend;
use preview_core::linalg::c64;
use preview_core::lti::TransferFunction;
use preview_wasm::charts::pole_zero::{self, PoleZeroMap};
use preview_wasm::charts::{Style, palette};

mod support;
use support::svg::{attr, num, polyline_points, tags, texts};

const SIZE: (u32, u32) = (640, 480);

fn draw_svg(map: &PoleZeroMap, style: Style) -> String {
    let mut out = String::new();
    {
        let area = SVGBackend::with_string(&mut out, SIZE).into_drawing_area();
        pole_zero::draw(&area, map, style).expect("drawing succeeds");
    }
    out
}

/// Centres of the × markers: each is two crossing `<line>`s sharing a midpoint.
fn cross_centres(svg: &str) -> Vec<(f64, f64)> {
    let lines = tags(svg, "line", palette::POLE);
    assert_eq!(lines.len() % 2, 0, "a cross is two lines");
    lines
        .chunks(2)
        .map(|pair| {
            let mid = |t: &str| ((num(t, "x1") + num(t, "x2")) / 2.0, (num(t, "y1") + num(t, "y2")) / 2.0);
            let (a, b) = (mid(pair[0]), mid(pair[1]));
            assert_eq!(a, b, "the two strokes of a cross share their centre");
            a
        })
        .collect()
}

fn circle_centres(svg: &str, stroke: RGBColor) -> Vec<(f64, f64)> {
    tags(svg, "circle", stroke).iter().map(|t| (num(t, "cx"), num(t, "cy"))).collect()
}

/// Pixel → complex plane, given the origin's pixel and the pixels per unit.
fn to_plane((x, y): (f64, f64), origin: (f64, f64), scale: f64) -> c64 {
    c64::new((x - origin.0) / scale, (origin.1 - y) / scale)
}

/// The legend's frame: the one rectangle outlined in the axis colour.
fn legend_box(svg: &str) -> (f64, f64, f64, f64) {
    let frames = tags(svg, "rect", palette::AXIS);
    assert_eq!(frames.len(), 1, "one legend frame");
    let t = frames[0];
    (num(t, "x"), num(t, "y"), num(t, "x") + num(t, "width"), num(t, "y") + num(t, "height"))
}

/// Every root has a marker at its place; the one marker left over is the legend's.
fn assert_markers_at(svg: &str, found: &[(f64, f64)], roots: &[c64], origin: (f64, f64), scale: f64) {
    // Markers are drawn at whole pixels: allow about a pixel in each direction.
    let tol = 1.5 / scale;
    let mut left: Vec<(f64, f64)> = found.to_vec();
    for root in roots {
        let at = left.iter().position(|&p| (to_plane(p, origin, scale) - root).norm() < tol);
        let at = at.unwrap_or_else(|| panic!("no marker at {root} among {found:?}"));
        left.remove(at);
    }
    let (x0, y0, x1, y1) = legend_box(svg);
    assert_eq!(left.len(), 1, "exactly one marker besides the roots', the legend's: {left:?}");
    let (x, y) = left[0];
    assert!(x0 < x && x < x1 && y0 < y && y < y1, "{left:?} is not inside the legend {:?}", (x0, y0, x1, y1));
}

fn map_of(text: &str, ts: Option<f64>) -> PoleZeroMap {
    let tf = TransferFunction::parse(text, ts).unwrap_or_else(|e| panic!("{text}: {e}"));
    PoleZeroMap::of(&tf).expect("roots")
}

fn assert_labels(svg: &str, labels: &[&str]) {
    let found = texts(svg);
    for label in labels {
        assert!(found.iter().any(|t| t == label), "no label {label:?} among {found:?}");
    }
}

#[test]
fn discrete_map_has_a_round_unit_circle_and_markers_at_the_roots() {
    let map = map_of("(z-0.5)/(z^2-1.2z+0.5)", Some(0.1));
    let svg = draw_svg(&map, Style::default());

    let circles = tags(&svg, "polyline", palette::BOUNDARY);
    assert_eq!(circles.len(), 1, "one unit circle");
    let points = polyline_points(circles[0]);
    assert!(points.len() > 100);
    let n = points.len() as f64;
    let centre = (points.iter().map(|p| p.0).sum::<f64>() / n, points.iter().map(|p| p.1).sum::<f64>() / n);
    let radii: Vec<f64> = points.iter().map(|p| (p.0 - centre.0).hypot(p.1 - centre.1)).collect();
    let (rmin, rmax) = radii.iter().fold((f64::MAX, 0.0f64), |(lo, hi), &r| (lo.min(r), hi.max(r)));
    // Equal scales on both axes: a circle, not an ellipse (to pixel rounding).
    assert!(rmax - rmin <= 2.0, "radius varies from {rmin} to {rmax}");
    let scale = (rmin + rmax) / 2.0;
    assert!(scale > 50.0, "the unit circle is drawn large enough ({scale} px)");

    // The axes cross at the circle's centre.
    let axes = tags(&svg, "polyline", palette::AXIS);
    assert_eq!(axes.len(), 2, "real and imaginary axes");
    let real = polyline_points(axes[0]);
    let imaginary = polyline_points(axes[1]);
    assert!((real[0].1 - centre.1).abs() <= 1.0 && (imaginary[0].0 - centre.0).abs() <= 1.0);
    let origin = (imaginary[0].0, real[0].1);

    assert_markers_at(&svg, &cross_centres(&svg), &map.poles, origin, scale);
    assert_markers_at(&svg, &circle_centres(&svg, palette::ZERO), &map.zeros, origin, scale);
    assert_labels(&svg, &["Re(z)", "Im(z)", "pole (2)", "zero (1)"]);
}

#[test]
fn continuous_map_marks_the_imaginary_axis_and_keeps_equal_scales() {
    // Poles −2 ± 2j, zero at +1.
    let map = map_of("(s-1)/(s^2+4s+8)", None);
    let svg = draw_svg(&map, Style::default());
    assert!(tags(&svg, "polyline", palette::BOUNDARY).len() == 1, "the imaginary axis is the boundary");
    let boundary = polyline_points(tags(&svg, "polyline", palette::BOUNDARY)[0]);
    assert!(boundary.iter().all(|p| p.0 == boundary[0].0), "the boundary is vertical: {boundary:?}");
    let axes = tags(&svg, "polyline", palette::AXIS);
    assert_eq!(axes.len(), 1, "only the real axis besides the boundary");
    let origin = (boundary[0].0, polyline_points(axes[0])[0].1);

    // The zero at 1 fixes the real-axis scale; the poles at ±2j must agree with it.
    let zeros = circle_centres(&svg, palette::ZERO);
    let zero = zeros.iter().find(|p| (p.1 - origin.1).abs() <= 1.0 && p.0 > origin.0).expect("zero on the real axis");
    let scale = zero.0 - origin.0;
    assert_markers_at(&svg, &cross_centres(&svg), &map.poles, origin, scale);
    assert_markers_at(&svg, &zeros, &map.zeros, origin, scale);
    assert_labels(&svg, &["Re(s)", "Im(s)", "pole (2)", "zero (1)"]);
}

#[test]
fn repeated_roots_share_one_marker_with_their_count() {
    let map = map_of("(z+0.5)/(z-0.5)^3", Some(1.0));
    assert_eq!(map.poles.len(), 3);
    let svg = draw_svg(&map, Style::default());
    // One × at 0.5 besides the legend's, with the count "3" just above right of it;
    // the single zero at −0.5 has no count beside it.
    let crosses = cross_centres(&svg);
    assert_eq!(crosses.len(), 2);
    let (x0, _, _, _) = legend_box(&svg);
    let pole = *crosses.iter().find(|p| p.0 < x0).expect("the pole's ×, left of the legend");
    let zero = circle_centres(&svg, palette::ZERO)[0];
    let near = |at: (f64, f64)| -> Vec<String> {
        svg.split("<text ")
            .skip(1)
            .filter(|t| {
                let tag = format!(" {t}");
                let (x, y) = (num(&tag, "x"), num(&tag, "y"));
                x > at.0 && x - at.0 < 20.0 && at.1 - y > 0.0 && at.1 - y < 30.0
            })
            .filter_map(|t| Some(t.split_once('>')?.1.split_once("</text>")?.0.trim().to_string()))
            .collect()
    };
    assert_eq!(near(pole), vec!["3".to_string()]);
    assert_eq!(near(zero), Vec::<String>::new());
    assert_labels(&svg, &["pole (3)", "zero (1)"]);
}

#[test]
fn hidpi_scale_multiplies_the_furniture_not_the_geometry() {
    let map = map_of("(z-0.5)/(z^2-1.2z+0.5)", Some(0.1));
    let width = |style: Style| {
        let svg = draw_svg(&map, style);
        num(tags(&svg, "line", palette::POLE)[0], "stroke-width")
    };
    assert_eq!(width(Style::new(2.0)), 2.0 * width(Style::new(1.0)));
    let sizes = |svg: &str| -> Vec<f64> {
        svg.split("<text ").skip(1).filter_map(|t| attr(&format!(" {t}"), "font-size")?.parse().ok()).collect()
    };
    let (one, two) = (sizes(&draw_svg(&map, Style::new(1.0))), sizes(&draw_svg(&map, Style::new(2.0))));
    assert!(!one.is_empty() && one.len() == two.len());
    assert!(one.iter().zip(&two).all(|(a, b)| (b - 2.0 * a).abs() < 1e-9), "{one:?} vs {two:?}");
}
