//! The bicycle's eigenvalues against speed drawn natively through plotters' SVG backend
//! and read back: the self-stable shade lies between the weave- and capsize-speed marks,
//! the weave's real part crosses zero at the weave mark and the capsize mode's at the
//! capsize mark, the weave grows below its speed, and the design-speed discs sit at their
//! speeds, filled for the designs the run blends.
#![cfg(not(target_arch = "wasm32"))]

use plotters::prelude::*;
use plotters_svg::SVGBackend;
use preview_core::bicycle::ParameterSet;
use preview_core::bicycle::stability::{EigenvalueSweep, eigenvalue_sweep};
use preview_core::vehicle::design::thesis_speeds;
use preview_wasm::charts::bicycle_eigenvalues::{self, RunSpeeds, colours};
use preview_wasm::charts::{Style, palette};

mod support;
use support::svg::{attr, filled, num, polyline_points, tags};

const SIZE: (u32, u32) = (1000, 500);

fn svg(sweep: &EigenvalueSweep, run: &RunSpeeds) -> String {
    let mut out = String::new();
    {
        let area = SVGBackend::with_string(&mut out, SIZE).into_drawing_area();
        bicycle_eigenvalues::draw(&area, sweep, run, Style::default()).expect("drawing succeeds");
    }
    out
}

/// The y of polyline `points` at x, linear between its points.
fn y_at(points: &[(f64, f64)], x: f64) -> f64 {
    let i = points.windows(2).position(|w| w[0].0 <= x && x <= w[1].0).expect("x within the line");
    let ((x0, y0), (x1, y1)) = (points[i], points[i + 1]);
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

#[test]
fn the_chart_puts_modes_marks_and_design_speeds_where_their_values_say() {
    let sweep = eigenvalue_sweep(ParameterSet::Thesis, 10.0, 201).unwrap();
    let design_speeds = thesis_speeds();
    let run = RunSpeeds { speeds: 5.9..10.0, design_speeds: &design_speeds };
    let out = svg(&sweep, &run);

    // The two marks: vertical lines; pixels per m/s from them.
    let marks: Vec<f64> = tags(&out, "polyline", palette::BOUNDARY)
        .iter()
        .map(|t| polyline_points(t))
        .filter(|p| p.len() == 2 && p[0].0 == p[1].0)
        .map(|p| p[0].0)
        .collect();
    assert_eq!(marks.len(), 2, "{marks:?}");
    let scale = (marks[1] - marks[0]) / (sweep.capsize_speed - sweep.weave_speed);
    let px = |v: f64| marks[0] + (v - sweep.weave_speed) * scale;
    // The marks are whole pixels: read far from them, positions hold to 0.05 m/s.
    let slack = 0.05 * scale;

    // The self-stable shade spans the marks (the larger of its two rects; the other is
    // the legend's swatch).
    let shade = filled(&out, "rect", colours::STABLE)
        .into_iter()
        .max_by(|a, b| num(a, "height").total_cmp(&num(b, "height")))
        .expect("a shade");
    assert!((num(shade, "x") - marks[0]).abs() <= 1.0, "{shade}");
    assert!((num(shade, "x") + num(shade, "width") - marks[1]).abs() <= 1.0, "{shade}");

    // Zero on the eigenvalue axis is where the weave crosses the weave mark; the capsize
    // mode crosses it at the capsize mark. Pixel y grows downwards.
    let weave: Vec<Vec<(f64, f64)>> = tags(&out, "polyline", colours::WEAVE)
        .iter()
        .filter(|t| attr(t, "opacity").as_deref() == Some("1"))
        .map(|t| polyline_points(t))
        .filter(|p| p.len() > 100)
        .collect();
    assert_eq!(weave.len(), 2, "the weave pair's two real parts");
    let zero = y_at(&weave[0], marks[0]);
    let capsize = tags(&out, "polyline", colours::CAPSIZE).iter().map(|t| polyline_points(t)).max_by_key(|p| p.len());
    let capsize = capsize.expect("the capsize line");
    assert!((y_at(&capsize, marks[1]) - zero).abs() < 1.5, "capsize crosses zero at its mark");
    for line in &weave {
        assert!(y_at(line, px(2.0)) < zero - 10.0, "the weave grows at 2 m/s");
        assert!(y_at(line, px(5.0)) > zero + 5.0, "the weave is damped at 5 m/s");
    }
    assert!(y_at(&capsize, px(8.0)) < zero, "capsize grows at 8 m/s");

    // The design speeds: a disc or ring at each V_f, discs for 5…10 m/s, which the run's
    // 5.9–10 m/s blends; one of each again in the legend.
    let at_speeds = |tags: Vec<&str>| {
        let mut x: Vec<f64> = tags.iter().map(|t| num(t, "cx")).filter(|&x| x <= px(10.0) + slack).collect();
        x.sort_by(f64::total_cmp);
        x
    };
    let discs = at_speeds(filled(&out, "circle", colours::DESIGN));
    let expected: Vec<f64> = [5.0, 6.0, 7.0, 8.0, 9.0, 10.0].iter().map(|&v| px(v)).collect();
    assert_eq!(discs.len(), expected.len(), "{discs:?}");
    for (got, want) in discs.iter().zip(&expected) {
        assert!((got - want).abs() <= slack, "disc at {got}, V_f at {want}");
    }
    let rings = at_speeds(tags(&out, "circle", colours::DESIGN));
    assert_eq!(rings.len(), 5, "rings at 0.1, 1, …, 4 m/s: {rings:?}");
}

#[test]
fn the_designs_a_run_blends_bracket_its_speeds() {
    let v = thesis_speeds();
    let used = |speeds| RunSpeeds { speeds, design_speeds: &v }.used_design_speeds();
    assert_eq!(used(5.9..10.0), (vec![5.0, 6.0, 7.0, 8.0, 9.0, 10.0], vec![0.1, 1.0, 2.0, 3.0, 4.0]));
    assert_eq!(used(6.0..6.5).0, vec![6.0, 7.0]);
    assert_eq!(used(0.0..12.0).1, Vec::<f64>::new());
}
