//! Reading chart geometry back out of plotters' SVG output (shared by the `*_svg` tests).

use plotters::style::RGBColor;

pub fn colour(c: RGBColor) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

/// The value of `name="…"` in one SVG tag.
pub fn attr(tag: &str, name: &str) -> Option<String> {
    let start = tag.find(&format!(" {name}=\""))? + name.len() + 3;
    Some(tag[start..].split('"').next()?.to_string())
}

pub fn num(tag: &str, name: &str) -> f64 {
    attr(tag, name).and_then(|v| v.parse().ok()).unwrap_or_else(|| panic!("no {name} in {tag}"))
}

/// Every `<kind …/>` tag stroked in `stroke`.
pub fn tags<'a>(svg: &'a str, kind: &str, stroke: RGBColor) -> Vec<&'a str> {
    let open = format!("<{kind} ");
    svg.match_indices(&open)
        .map(|(i, _)| &svg[i..i + svg[i..].find("/>").expect("closed tag")])
        .filter(|t| attr(t, "stroke").as_deref() == Some(colour(stroke).as_str()))
        .collect()
}

pub fn polyline_points(tag: &str) -> Vec<(f64, f64)> {
    attr(tag, "points")
        .expect("points")
        .split_whitespace()
        .map(|p| {
            let (x, y) = p.split_once(',').expect("x,y");
            (x.parse().expect("x"), y.parse().expect("y"))
        })
        .collect()
}

/// The contents of every `<text>` element.
pub fn texts(svg: &str) -> Vec<String> {
    svg.split("<text ")
        .skip(1)
        .filter_map(|t| Some(t.split_once('>')?.1.split_once("</text>")?.0.trim().to_string()))
        .collect()
}

/// Every `<kind …/>` tag filled with `fill`.
pub fn filled<'a>(svg: &'a str, kind: &str, fill: RGBColor) -> Vec<&'a str> {
    let open = format!("<{kind} ");
    svg.match_indices(&open)
        .map(|(i, _)| &svg[i..i + svg[i..].find("/>").expect("closed tag")])
        .filter(|t| attr(t, "fill").as_deref() == Some(colour(fill).as_str()))
        .collect()
}
