//! Charts drawn with plotters on any [`DrawingBackend`]: `plotters-canvas` in the page,
//! plotters' SVG backend in the native tests.
//!
//! Every chart takes a [`Style`] so that one drawing routine serves a HiDPI canvas (sizes
//! multiplied by `devicePixelRatio`) and a plain SVG (scale 1) alike.

pub mod bicycle;
pub mod bicycle_eigenvalues;
pub mod bode;
pub mod compare;
pub mod gauge;
pub mod legend;
pub mod lines;
pub mod pole_zero;
pub mod preview_gains;
pub mod simulation;
pub mod step_response;

use plotters::style::RGBColor;

/// Device-independent sizes of the chart furniture, multiplied by `scale` (the canvas'
/// `devicePixelRatio`) when drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Style {
    /// Device pixels per CSS pixel.
    pub scale: f64,
}

impl Style {
    /// Sizes for a backend with `scale` device pixels per CSS pixel. A scale that is not a
    /// positive finite number (a browser can report 0 while a canvas is hidden) falls back
    /// to 1.
    pub fn new(scale: f64) -> Self {
        let scale = if scale.is_finite() && scale > 0.0 { scale } else { 1.0 };
        Style { scale }
    }

    /// `css_px` CSS pixels in device pixels, at least one.
    pub fn px(&self, css_px: f64) -> u32 {
        (css_px * self.scale).round().max(1.0) as u32
    }

    /// A font size of `css_px` CSS pixels in device pixels.
    pub fn font(&self, css_px: f64) -> f64 {
        css_px * self.scale
    }
}

impl Default for Style {
    fn default() -> Self {
        Style::new(1.0)
    }
}

/// The palette shared by the charts (colour-blind safe: Okabe–Ito).
pub mod palette {
    use super::RGBColor;

    /// Poles (vermilion).
    pub const POLE: RGBColor = RGBColor(213, 94, 0);
    /// Zeros (blue).
    pub const ZERO: RGBColor = RGBColor(0, 114, 178);
    /// Stability boundaries: the unit circle, the imaginary axis.
    pub const BOUNDARY: RGBColor = RGBColor(90, 90, 90);
    /// The coordinate axes through the origin.
    pub const AXIS: RGBColor = RGBColor(170, 170, 170);
    /// Text and the plot frame.
    pub const INK: RGBColor = RGBColor(30, 30, 30);
    /// Lines of a chart in turn (one per preview length, signal, …).
    pub const SERIES: [RGBColor; 6] = [
        RGBColor(0, 114, 178),
        RGBColor(213, 94, 0),
        RGBColor(0, 158, 115),
        RGBColor(204, 121, 167),
        RGBColor(230, 159, 0),
        RGBColor(86, 180, 233),
    ];
    /// A requirement's forbidden region (a light vermilion).
    pub const BAND: RGBColor = RGBColor(250, 218, 200);
    /// The reference a response follows.
    pub const REFERENCE: RGBColor = RGBColor(120, 120, 120);

    /// The colour of line `i`.
    pub fn series(i: usize) -> RGBColor {
        SERIES[i % SERIES.len()]
    }

    /// Pinned designs in turn, apart from [`SERIES`] (the page's swatches, www/compare.js,
    /// repeat them).
    pub const PINS: [RGBColor; 4] =
        [RGBColor(170, 20, 60), RGBColor(117, 112, 179), RGBColor(140, 81, 10), RGBColor(102, 102, 0)];

    /// The colour of pinned design `i`.
    pub fn pin(i: usize) -> RGBColor {
        PINS[i % PINS.len()]
    }
}
