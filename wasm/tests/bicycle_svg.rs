//! The bicycle animation frame drawn natively through plotters' SVG backend from the
//! committed preset (`www/presets/bicycle-chicane.json`), checked by reading the
//! geometry back: the planned path is drawn whole and to one scale on both axes, the
//! bicycle outline sits at the simulated position pointing along the simulated yaw, and
//! the traces' cursor moves with t in proportion.
#![cfg(not(target_arch = "wasm32"))]

use plotters::prelude::*;
use plotters_svg::SVGBackend;
use preview_core::presets::{BicycleRun, Preset, RecordedRun};
use preview_wasm::charts::Style;
use preview_wasm::charts::bicycle::{self, colours};

mod support;
use support::svg::{colour, filled, polyline_points as points, tags};

const SIZE: (u32, u32) = (960, 480);
const PRESET: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../www/presets/bicycle-chicane.json");

fn run() -> BicycleRun {
    let preset = Preset::from_json(&std::fs::read_to_string(PRESET).expect("the committed preset")).expect("a preset");
    match preset.recording {
        Some(RecordedRun::Bicycle(run)) => run,
        None => panic!("the chicane preset holds a recording"),
    }
}

fn svg(run: &BicycleRun, t: f64) -> String {
    let mut out = String::new();
    {
        let area = SVGBackend::with_string(&mut out, SIZE).into_drawing_area();
        bicycle::draw(&area, run, t, Style::default()).expect("drawing succeeds");
    }
    out
}

/// The one polyline stroked in `c`.
fn polyline(svg: &str, c: RGBColor) -> Vec<(f64, f64)> {
    let found = tags(svg, "polyline", c);
    assert_eq!(found.len(), 1, "one polyline in {}", colour(c));
    points(found[0])
}

/// The affine map from metres to pixels fitted on the planned path's ends and its
/// furthest point: (origin pixel, pixels per metre along X, along Y).
fn scale_of(run: &BicycleRun, path: &[(f64, f64)]) -> ((f64, f64), f64, f64) {
    let (px, py) = (&run.plan.x, &run.plan.y);
    let n = px.len() - 1;
    let far = (0..=n).max_by(|&a, &b| py[a].abs().total_cmp(&py[b].abs())).unwrap();
    let sx = (path[n].0 - path[0].0) / (px[n] - px[0]);
    let sy = (path[far].1 - path[0].1) / (py[far] - py[0]);
    ((path[0].0 - sx * px[0], path[0].1 - sy * py[0]), sx, sy)
}

#[test]
fn bicycle_top_view_draws_the_whole_path_to_one_scale() {
    let run = run();
    let svg = svg(&run, 5.0);
    let path = polyline(&svg, colours::PATH);
    assert_eq!(path.len(), run.plan.x.len(), "every planned point is drawn");
    let (origin, sx, sy) = scale_of(&run, &path);
    // Equal metres per pixel on both axes (y pointing up: negative pixel scale).
    assert!(sx > 3.0 && (sx + sy).abs() < 0.02 * sx, "scales {sx} and {sy} px/m");
    for (k, p) in path.iter().enumerate() {
        let expect = (origin.0 + sx * run.plan.x[k], origin.1 + sy * run.plan.y[k]);
        assert!((p.0 - expect.0).abs() < 1.5 && (p.1 - expect.1).abs() < 1.5, "point {k}: {p:?} vs {expect:?}");
    }
}

/// The filled bicycle outline: its tail (the rear contact) and nose, in pixels.
fn bike(svg: &str) -> ((f64, f64), (f64, f64)) {
    let hulls = filled(svg, "polygon", colours::BIKE);
    assert_eq!(hulls.len(), 1, "one bicycle");
    let p = points(hulls[0]);
    assert_eq!(p.len(), 5, "tail, two shoulders, nose, tail");
    (((p[0].0 + p[4].0) / 2.0, (p[0].1 + p[4].1) / 2.0), p[2])
}

#[test]
fn bicycle_is_drawn_at_its_simulated_position_pointing_along_its_yaw() {
    let run = run();
    let end = run.span().end;
    for t in [0.0, 3.3, 7.0, 9.5, 12.0, end] {
        let svg = svg(&run, t);
        let (origin, sx, sy) = scale_of(&run, &polyline(&svg, colours::PATH));
        let pose = run.pose(t);
        let (tail, nose) = bike(&svg);
        let expect = (origin.0 + sx * pose.x, origin.1 + sy * pose.y);
        assert!(
            (tail.0 - expect.0).abs() < 2.0 && (tail.1 - expect.1).abs() < 2.0,
            "t = {t}: tail {tail:?} vs {expect:?}"
        );
        // Screen y points down: the nose direction is (cos ψ, −sin ψ).
        let heading = (-(nose.1 - tail.1)).atan2(nose.0 - tail.0);
        let off = (heading - pose.psi).sin().abs();
        assert!(off < 0.08, "t = {t}: drawn heading {heading} vs ψ = {}", pose.psi);
        // The track so far ends at the bicycle.
        let track = polyline(&svg, colours::TRACK);
        let last = track[track.len() - 1];
        assert!((last.0 - tail.0).abs() < 2.0 && (last.1 - tail.1).abs() < 2.0);
    }
    // The bicycle moves: between two instants it covers the simulated distance.
    let (a, b) = (bike(&svg(&run, 2.0)).0, bike(&svg(&run, 4.0)).0);
    let (pa, pb) = (run.pose(2.0), run.pose(4.0));
    let (_, sx, _) = scale_of(&run, &polyline(&svg(&run, 2.0), colours::PATH));
    let drawn = (b.0 - a.0).hypot(b.1 - a.1) / sx;
    let true_distance = (pb.x - pa.x).hypot(pb.y - pa.y);
    assert!((drawn - true_distance).abs() < 0.5, "{drawn} m drawn, {true_distance} m simulated");
}

/// The x pixel of the cursors (one in each trace) at time t.
fn cursors(svg: &str) -> Vec<f64> {
    tags(svg, "polyline", colours::CURSOR)
        .iter()
        .map(|t| {
            let p = points(t);
            assert!(p.len() == 2 && p[0].0 == p[1].0, "a vertical cursor: {p:?}");
            p[0].0
        })
        .collect()
}

#[test]
fn bicycle_trace_cursors_move_with_t_and_traces_span_the_run() {
    let run = run();
    let end = run.span().end;
    let at = |t: f64| cursors(&svg(&run, t));
    let (c0, c1, c2) = (at(0.0), at(end / 2.0), at(end));
    assert_eq!(c0.len(), 2, "a cursor on the roll and on the steer trace");
    for k in 0..2 {
        assert!(c0[k] < c1[k] && c1[k] < c2[k], "{c0:?} {c1:?} {c2:?}");
        // Linear in t: the half-way cursor is half-way across.
        assert!((c1[k] - (c0[k] + c2[k]) / 2.0).abs() <= 1.0, "{c0:?} {c1:?} {c2:?}");
    }
    // Beyond the run the cursor stays at its end.
    assert_eq!(at(end + 10.0), c2);
    let svg = svg(&run, 1.0);
    for c in [colours::ROLL, colours::STEER] {
        let trace = polyline(&svg, c);
        assert_eq!(trace.len(), run.trajectory.t.len());
        // From the first cursor position to the last.
        assert!((trace[0].0 - c0[0]).abs() <= 1.0 || (trace[0].0 - c0[1]).abs() <= 1.0);
    }
    // The roll trace is bracketed by the ±φ_max lines, drawn level.
    let limits = tags(&svg, "polyline", colours::LIMIT);
    assert_eq!(limits.len(), 2);
    for l in limits {
        let p = points(l);
        assert_eq!(p[0].1, p[1].1);
    }
}

#[test]
fn bicycle_run_rejects_malformed_data_with_a_message() {
    let mut bad = run();
    bad.trajectory.roll.pop();
    let e = bad.validate().unwrap_err().to_string();
    assert!(e.starts_with("recording.trajectory") && e.contains("regenerate"), "{e}");
    let mut bad = run();
    bad.trajectory.t[3] = bad.trajectory.t[2];
    assert!(bad.validate().unwrap_err().to_string().contains("increase"));
    let mut bad = run();
    bad.plan.y = vec![0.0];
    assert!(bad.validate().unwrap_err().to_string().starts_with("recording.plan"));
    let mut bad = run();
    bad.metrics.roll_limit_deg = -1.0;
    assert!(bad.validate().unwrap_err().to_string().starts_with("recording.metrics.roll_limit_deg"));
    let mut bad = run();
    bad.trajectory.x[7] = f64::NAN;
    assert!(bad.validate().is_err());
}

#[test]
fn bicycle_pose_interpolates_between_samples_and_clamps() {
    let run = run();
    let tr = &run.trajectory;
    let mid = 0.5 * (tr.t[10] + tr.t[11]);
    let p = run.pose(mid);
    assert!(
        (p.x - 0.5 * (tr.x[10] + tr.x[11])).abs() < 1e-12 && (p.roll - 0.5 * (tr.roll[10] + tr.roll[11])).abs() < 1e-12
    );
    assert_eq!(run.pose(-5.0).x, tr.x[0]);
    assert_eq!(run.pose(f64::NAN).t, tr.t[0]);
    assert_eq!(run.pose(1e9).y, tr.y[tr.y.len() - 1]);
}
