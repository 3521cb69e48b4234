//! Every chart of the page drawn natively through plotters' SVG backend from the data of a
//! real design (the presets), checked by reading the drawing back: the lines are there with
//! the data's number of points, in the right places (monotone where the data are, the
//! 99 % mark on the dial), with their axes and labels.
#![cfg(not(target_arch = "wasm32"))]

use plotters::prelude::*;
use plotters_svg::SVGBackend;
use preview_core::design::Design;
use preview_core::view::View;
use preview_core::view::simulation::Run;
use preview_core::view::simulation::Simulation;
use preview_wasm::charts::{Style, bode, gauge, palette, pole_zero, simulation, step_response};

mod support;
use support::presets::{read, view_of};
use support::svg::{filled, polyline_points, tags, texts};

const SIZE: (u32, u32) = (800, 600);

fn render(draw: impl FnOnce(&DrawingArea<SVGBackend, plotters::coord::Shift>)) -> String {
    let mut out = String::new();
    {
        let area = SVGBackend::with_string(&mut out, SIZE).into_drawing_area();
        draw(&area);
    }
    out
}

fn has_text(svg: &str, wanted: &str) -> bool {
    texts(svg).iter().any(|t| t.contains(wanted))
}

/// The polylines in `colour` with more than `min_points` points.
fn lines(svg: &str, colour: RGBColor, min_points: usize) -> Vec<Vec<(f64, f64)>> {
    tags(svg, "polyline", colour).iter().map(|t| polyline_points(t)).filter(|p| p.len() > min_points).collect()
}

fn siso() -> View {
    view_of(&read("siso_hinf.json"))
}

#[test]
fn controller_pole_zero_map_has_the_unit_circle_and_every_root() {
    let v = siso();
    let map = pole_zero::PoleZeroMap {
        poles: v.poles.iter().map(|c| preview_core::linalg::c64::new(c.re, c.im)).collect(),
        zeros: v.zeros.iter().map(|c| preview_core::linalg::c64::new(c.re, c.im)).collect(),
        domain: preview_core::lti::TimeDomain::Discrete { ts: v.sample_time },
    };
    let out = render(|a| pole_zero::draw(a, &map, Style::default()).unwrap());
    let circle = lines(&out, palette::BOUNDARY, 100);
    assert_eq!(circle.len(), 1, "the unit circle");
    assert!(has_text(&out, "Re(z)") && has_text(&out, &format!("zero ({})", v.zeros.len())));
    // The N = 20 preview poles at the origin share one marker with the count beside it.
    assert!(texts(&out).iter().any(|t| t.parse::<usize>().is_ok_and(|n| n >= 20)), "{:?}", texts(&out));
}

#[test]
fn step_chart_has_one_output_and_one_control_line_per_preview_length() {
    let v = view_of(&read("ch8_we_integral.json"));
    let out = render(|a| step_response::draw(a, &v, Style::default()).unwrap());
    for (i, s) in v.steps.iter().enumerate() {
        let found = lines(&out, palette::series(i), 10);
        // Output and control panels, plus the legend's short sample line (≤ 2 points).
        assert_eq!(found.len(), 2, "N = {}: {} lines", s.preview, found.len());
        assert_eq!(found[0].len(), s.t.as_slice().len());
        assert!(has_text(&out, &format!("N = {}", s.preview)));
        // x increases with t: the polyline runs left to right.
        assert!(found[0].windows(2).all(|w| w[1].0 >= w[0].0));
    }
    assert_eq!(lines(&out, palette::REFERENCE, 10).len(), 1, "the reference");
    assert!(has_text(&out, "Control u") && has_text(&out, "zg"));
}

#[test]
fn bode_chart_has_both_magnitudes_over_log_frequency() {
    let v = view_of(&read("ch8_we1000.json"));
    let out = render(|a| bode::draw(a, &v, Style::default()).unwrap());
    let n = v.bode.omega.as_slice().len();
    for (i, title) in [(0, "|T(r→e)|"), (1, "|T(r→u)|")] {
        let found = lines(&out, palette::series(i), 10);
        assert_eq!(found.len(), 1, "{title}");
        assert_eq!(found[0].len(), n, "{title}: one point per frequency");
        // Log-spaced ω on a log axis: equal pixel steps.
        let dx: Vec<f64> = found[0].windows(2).map(|w| w[1].0 - w[0].0).collect();
        assert!(dx.iter().all(|d| (d - dx[0]).abs() <= 1.0), "{title}: uneven x steps");
        assert!(has_text(&out, title));
    }
    assert!(has_text(&out, "ω (rad/s)") && has_text(&out, "dB"));
    // At low frequency a tracking loop follows r: |T(r→e)| well below 0 dB, drawn low.
    let e = &lines(&out, palette::series(0), 10)[0];
    assert!(e[0].1 > e.iter().map(|p| p.1).fold(f64::INFINITY, f64::min), "the error rises with ω");
}

#[test]
fn gauge_fills_to_gamma_imp_and_marks_99_percent() {
    let v = view_of(&read("ch8_we1000.json"));
    let out = render(|a| gauge::draw(a, &v, Style::default()).unwrap());
    let (value, target) = gauge::captions(&v);
    assert!(has_text(&out, &value) && has_text(&out, &target), "{:?}", texts(&out));
    assert!(value.contains("76.6 %") && target.contains(&format!("N = {}", v.preview_for99.unwrap())));
    // The filled band runs from the left end to γ%,imp of the way round (76.6 % → 42°
    // from the right); each band is its outer arc and the inner arc back.
    let outer = |tag: &str| {
        let p = polyline_points(tag);
        p[..p.len() / 2].to_vec()
    };
    let track = outer(filled(&out, "polygon", RGBColor(225, 225, 225))[0]);
    let fill = outer(filled(&out, "polygon", palette::series(0))[0]);
    let (left, right) = (track[0], track[track.len() - 1]);
    let centre = ((left.0 + right.0) / 2.0, left.1);
    let end = fill[fill.len() - 1];
    let angle = (centre.1 - end.1).atan2(end.0 - centre.0).to_degrees();
    let expected = 180.0 * (1.0 - v.gamma_imp_percent.unwrap() / 100.0);
    assert!((angle - expected).abs() < 1.5, "arc ends at {angle}°, expected {expected}°");
    assert!((fill[0].0 - left.0).abs() <= 1.0, "the band starts at 0 %");
    // The γ%,imp curve below: one point per thinned N.
    let curve = lines(&out, palette::series(0), 20);
    assert!(curve.iter().any(|p| p.len() == v.gamma_imp_curve.preview.as_slice().len()));
}

#[test]
fn simulation_chart_draws_reference_output_and_control() {
    let p = read("toolbox_demo.json");
    let design = Design::from_value(&p["design"]).unwrap();
    let Simulation::Reference(spec) = Simulation::from_value(&p["simulation"]).unwrap() else {
        panic!("toolbox_demo simulates a reference")
    };
    let mut run = Run::new(&design, &spec).unwrap();
    let trace = run.advance(3000);
    let out = render(|a| simulation::draw(a, &trace, Style::default()).unwrap());
    // 3000 samples thinned to the pixel columns (at most four points each, every extreme kept).
    for (colour, what) in [(palette::series(0), "output"), (palette::series(1), "control")] {
        let drawn = lines(&out, colour, 100)[0].len();
        assert!(drawn > 100 && drawn <= 3000, "{what}: {drawn} points");
    }
    assert!(has_text(&out, "Closed-loop simulation") && has_text(&out, "time (s)"));
}

#[test]
fn charts_scale_their_furniture_for_hidpi() {
    let v = siso();
    let width = |scale: f64| {
        let out = render(|a| step_response::draw(a, &v, Style::new(scale)).unwrap());
        support::svg::num(tags(&out, "polyline", palette::series(0))[0], "stroke-width")
    };
    assert_eq!(width(2.0), 2.0 * width(1.0));
}
