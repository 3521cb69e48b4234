//! Drawing a chart into an HTML canvas with `plotters-canvas`, sharp on HiDPI screens.
//!
//! The canvas keeps its CSS size (set by the page's style sheet); its backing store is
//! resized to that size times `devicePixelRatio`, and the chart is drawn with every size
//! multiplied by the same ratio (otherwise plotters-canvas draws blurry on HiDPI screens).
//!
//! Text is measured with the canvas' own `measureText` ([`Canvas`]): plotters' web font
//! code measures each label by adding a `<span>` to the page and reading its
//! `offsetHeight`, which makes the browser lay out the whole page once per label.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters_backend::{BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind};
use plotters_canvas::CanvasBackend;
use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

use crate::charts::Style;

/// `plotters-canvas`' backend with text measured by the canvas (module documentation).
pub struct Canvas {
    backend: CanvasBackend,
    context: CanvasRenderingContext2d,
}

impl Canvas {
    /// The backend of `canvas`, or None if it has no 2-D context.
    pub fn new(canvas: &HtmlCanvasElement) -> Option<Canvas> {
        let context = canvas.get_context("2d").ok()??.dyn_into::<CanvasRenderingContext2d>().ok()?;
        Some(Canvas { backend: CanvasBackend::with_canvas_object(canvas.clone())?, context })
    }
}

type Failure = DrawingErrorKind<<CanvasBackend as DrawingBackend>::ErrorType>;

impl DrawingBackend for Canvas {
    type ErrorType = <CanvasBackend as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.backend.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), Failure> {
        self.backend.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), Failure> {
        self.backend.present()
    }

    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Result<(), Failure> {
        self.backend.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(&mut self, from: BackendCoord, to: BackendCoord, style: &S) -> Result<(), Failure> {
        self.backend.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), Failure> {
        self.backend.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), Failure> {
        self.backend.draw_path(path, style)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), Failure> {
        self.backend.fill_polygon(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), Failure> {
        self.backend.draw_circle(center, radius, style, fill)
    }

    fn draw_text<S: BackendTextStyle>(&mut self, text: &str, style: &S, pos: BackendCoord) -> Result<(), Failure> {
        self.backend.draw_text(text, style, pos)
    }

    /// The width `measureText` gives, and the height of the font's line box (its ascent
    /// and descent), in the font `draw_text` sets, both rounded to whole pixels as the
    /// page's layout would.
    fn estimate_text_size<S: BackendTextStyle>(&self, text: &str, style: &S) -> Result<(u32, u32), Failure> {
        self.context.set_font(&format!("{} {}px {}", style.style().as_str(), style.size(), style.family().as_str()));
        let metrics = self
            .context
            .measure_text(text)
            .map_err(|e| DrawingErrorKind::FontError(format!("measureText failed: {e:?}").into()))?;
        let height = metrics.font_bounding_box_ascent() + metrics.font_bounding_box_descent();
        Ok((metrics.width().round() as u32, height.round() as u32))
    }
}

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
        &DrawingArea<Canvas, Shift>,
        Style,
    ) -> Result<(), DrawingAreaErrorKind<<Canvas as DrawingBackend>::ErrorType>>,
{
    let style = fit_to_device_pixels(canvas);
    let backend = Canvas::new(canvas).ok_or_else(|| format!("canvas #{} has no 2-D drawing context", canvas.id()))?;
    chart(&backend.into_drawing_area(), style).map_err(|e| format!("drawing into canvas #{} failed: {e}", canvas.id()))
}
