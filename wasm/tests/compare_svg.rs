//! The compare overlays drawn natively through plotters' SVG backend: two pinned designs
//! (the ch8 integral preset at two other N) on the step, Bode, γ%,imp and preview-gain
//! charts, each in its own colour with its name in the legend, and the requirement bands
//! shaded on the step chart.
#![cfg(not(target_arch = "wasm32"))]

use plotters::prelude::*;
use plotters_svg::SVGBackend;
use preview_core::view::View;
use preview_core::view::requirements::Requirements;
use preview_wasm::charts::compare::{Chart, Overlay, Pinned, draw};
use preview_wasm::charts::{Style, palette};

mod support;
use support::presets::{read, view_of};
use support::svg::{filled, polyline_points, tags, texts};

fn render(chart: Chart, view: &View, overlay: &Overlay) -> String {
    let mut out = String::new();
    {
        let area = SVGBackend::with_string(&mut out, (800, 600)).into_drawing_area();
        draw(&area, chart, view, overlay, Style::default()).unwrap();
    }
    out
}

/// The preset's view at preview length `n` (its own N's step response only).
fn at(n: usize) -> View {
    let mut preset = read("ch8_we_integral.json");
    preset["design"]["preview"] = n.into();
    preset["steps"] = serde_json::json!([n]);
    view_of(&preset)
}

fn overlay(requirements: Requirements) -> Overlay {
    let pins = [(10, "short"), (100, "long")]
        .into_iter()
        .map(|(n, label)| Pinned { label: label.into(), view: at(n) })
        .collect();
    Overlay { pins, requirements }
}

#[test]
fn each_pin_is_drawn_in_its_colour_on_every_compared_chart() {
    let current = view_of(&read("ch8_we_integral.json"));
    let o = overlay(Requirements::default());
    for chart in [Chart::Step, Chart::Bode, Chart::Gauge, Chart::PreviewGains] {
        let out = render(chart, &current, &o);
        for (i, pin) in o.pins.iter().enumerate() {
            let drawn = tags(&out, "polyline", palette::pin(i)).iter().filter(|t| polyline_points(t).len() > 5).count();
            let panels = if matches!(chart, Chart::Step | Chart::Bode) { 2 } else { 1 };
            assert_eq!(drawn, panels, "{chart:?}: {} drawn {drawn} times", pin.label);
            assert!(texts(&out).iter().any(|t| t == &pin.label), "{chart:?}: {} in the legend", pin.label);
        }
    }
    assert!(filled(&render(Chart::Step, &current, &o), "rect", palette::BAND).is_empty(), "no bands without bounds");
}

#[test]
fn requirements_shade_their_forbidden_regions_on_the_step_chart() {
    let current = view_of(&read("ch8_we_integral.json"));
    let r = Requirements { overshoot_percent: Some(5.0), settling_time: Some(2.0), peak_control: Some(50.0) };
    let out = render(Chart::Step, &current, &overlay(r));
    // Above the overshoot bound, outside the 2 % band after 2 s (two), beyond ±|u| (two).
    assert_eq!(filled(&out, "rect", palette::BAND).len(), 5);
}
