//! Drawing a chart into an HTML canvas with `plotters-canvas`, sharp on HiDPI screens.
//!
//! The canvas keeps its CSS size (set by the page's style sheet); its backing store is
//! resized to that size times `devicePixelRatio`, and the chart is drawn with every size
//! multiplied by the same ratio (otherwise plotters-canvas draws blurry on HiDPI screens).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters_canvas::CanvasBackend;
use web_sys::HtmlCanvasElement;

use crate::charts::Style;

/// Resizes the backing store of `canvas` to its CSS box in device pixels and returns the
/// [`Style`] to draw with. A canvas that is not laid out (CSS size 0) keeps its size.
pub fn fit_to_device_pixels(canvas: &HtmlCanvasElement) -> Style {
    let ratio = web_sys::window().map_or(1.0, |w| w.device_pixel_ratio());
    let style = Style::new(ratio);
    let (css_w, css_h) = (canvas.client_width(), canvas.client_height());
    if css_w > 0 && css_h > 0 {
        let device = |css: i32| (f64::from(css) * style.scale).round() as u32;
        let (w, h) = (device(css_w), device(css_h));
        // Assigning the size clears the canvas, so only do it when the size changes.
        if canvas.width() != w || canvas.height() != h {
            canvas.set_width(w);
            canvas.set_height(h);
        }
    }
    style
}

/// Draws into `canvas` with `chart`, at device resolution. Failures (no 2-D context,
/// a drawing error) come back as a message.
pub fn draw<F>(canvas: &HtmlCanvasElement, chart: F) -> Result<(), String>
where
    F: FnOnce(
        &DrawingArea<CanvasBackend, Shift>,
        Style,
    ) -> Result<(), DrawingAreaErrorKind<<CanvasBackend as DrawingBackend>::ErrorType>>,
{
    let style = fit_to_device_pixels(canvas);
    let backend = CanvasBackend::with_canvas_object(canvas.clone())
        .ok_or_else(|| format!("canvas #{} has no 2-D drawing context", canvas.id()))?;
    chart(&backend.into_drawing_area(), style).map_err(|e| format!("drawing into canvas #{} failed: {e}", canvas.id()))
}
