//! The one scene every picture of modrob is: polygons, lines, polylines, circles
//! and text in pixel coordinates (y down), in painting order, grouped by the part
//! they draw. Robots, graphs, charts and grasp pictures all build a [`Picture`];
//! nothing else reaches a file. [`Picture::to_svg`] (one writer) and
//! [`Picture::to_png`] (tiny-skia) write it, text in the one bundled font
//! ([`crate::font`]); both are deterministic byte for byte. [`Picture::write`]
//! chooses the format by the file's extension ([`Format::of`]).

use crate::colour::{Rgb, INK, PAPER};
use crate::error::DrawError;
use std::fmt::Write as _;
use std::path::Path;

/// How text is placed relative to its anchor point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anchor {
    /// The anchor is the start of the text.
    Start,
    /// The anchor is the middle of the text.
    Middle,
    /// The anchor is the end of the text.
    End,
}

/// A line of text; its anchor is on the baseline's vertical middle of the glyphs.
#[derive(Clone, Debug, PartialEq)]
pub struct Text {
    /// Anchor point.
    pub at: (f64, f64),
    /// The text.
    pub text: String,
    /// Glyph height in pixels.
    pub size: f64,
    /// Colour.
    pub fill: Rgb,
    /// Where the anchor is.
    pub anchor: Anchor,
    /// Read from bottom to top (turned a quarter turn anticlockwise about the
    /// anchor), as the title of a y axis.
    pub vertical: bool,
}

impl Text {
    /// Horizontal text in `fill`, `size` pixels high, anchored at `at`.
    pub fn new(
        at: (f64, f64),
        text: impl Into<String>,
        size: f64,
        fill: Rgb,
        anchor: Anchor,
    ) -> Self {
        Text {
            at,
            text: text.into(),
            size,
            fill,
            anchor,
            vertical: false,
        }
    }
}

/// One thing drawn.
#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    /// A filled polygon with an outline.
    Polygon {
        /// Corners in pixels.
        points: Vec<(f64, f64)>,
        /// Fill colour.
        fill: Rgb,
        /// Outline colour.
        stroke: Rgb,
        /// Outline width in pixels.
        stroke_width: f64,
    },
    /// A straight line.
    Line {
        /// Start.
        from: (f64, f64),
        /// End.
        to: (f64, f64),
        /// Colour.
        stroke: Rgb,
        /// Width in pixels.
        width: f64,
    },
    /// An open polyline (a curve, a chart's series).
    Polyline {
        /// Points in pixels.
        points: Vec<(f64, f64)>,
        /// Colour.
        stroke: Rgb,
        /// Width in pixels.
        width: f64,
        /// Dashed (6 on, 4 off) instead of solid.
        dashed: bool,
    },
    /// A filled circle with an outline.
    Circle {
        /// Centre.
        centre: (f64, f64),
        /// Radius in pixels.
        radius: f64,
        /// Fill colour.
        fill: Rgb,
        /// Outline colour.
        stroke: Rgb,
        /// Outline width in pixels.
        stroke_width: f64,
    },
    /// A line of text.
    Text(Text),
    /// Items that draw one part (a link, a joint, an edge of a graph).
    Group {
        /// The SVG class, e.g. `link`, `joint revolute`, `base`.
        class: String,
        /// A tooltip, e.g. `e1: R (revolute), v1 port 1 – v2 port 6`.
        title: String,
        /// The items.
        items: Vec<Item>,
    },
}

/// A picture of `width × height` pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct Picture {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Items in painting order (later items cover earlier ones).
    pub items: Vec<Item>,
}

/// Where the baseline is below a text's anchor, in ems (the anchor is the
/// vertical middle of the glyphs).
pub(crate) const BASELINE: f64 = 0.35;

/// A picture file's format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// `.svg`: the SVG document of [`Picture::to_svg`].
    Svg,
    /// `.png`: the image of [`Picture::to_png`].
    Png,
}

impl Format {
    /// The format named by `path`'s extension (`.svg` or `.png`, any case), or an
    /// error naming the path.
    pub fn of(path: &Path) -> Result<Format, DrawError> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("svg") => Ok(Format::Svg),
            Some("png") => Ok(Format::Png),
            _ => Err(DrawError::Format {
                path: path.display().to_string(),
            }),
        }
    }

    /// `svg` or `png`.
    pub fn name(self) -> &'static str {
        match self {
            Format::Svg => "svg",
            Format::Png => "png",
        }
    }
}

/// A number as the SVG prints it: at most one decimal, no `-0`, no trailing `.0`.
pub fn num(x: f64) -> String {
    let r = (x * 10.0).round() / 10.0;
    let r = if r == 0.0 { 0.0 } else { r };
    if r.fract() == 0.0 {
        format!("{}", r as i64)
    } else {
        format!("{r:.1}")
    }
}

/// `text` with `&`, `<`, `>` and `"` escaped for XML.
pub fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn svg_item(out: &mut String, item: &Item, depth: usize) {
    let pad = " ".repeat(depth);
    match item {
        Item::Polygon {
            points,
            fill,
            stroke,
            stroke_width,
        } => {
            let pts: Vec<String> = points
                .iter()
                .map(|(x, y)| format!("{},{}", num(*x), num(*y)))
                .collect();
            let _ = writeln!(
                out,
                "{pad}<polygon points=\"{}\" fill=\"{}\" stroke=\"{}\" stroke-width=\"{}\"/>",
                pts.join(" "),
                fill.hex(),
                stroke.hex(),
                num(*stroke_width)
            );
        }
        Item::Line {
            from,
            to,
            stroke,
            width,
        } => {
            let _ = writeln!(
                out,
                "{pad}<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"{}\"/>",
                num(from.0),
                num(from.1),
                num(to.0),
                num(to.1),
                stroke.hex(),
                num(*width)
            );
        }
        Item::Polyline {
            points,
            stroke,
            width,
            dashed,
        } => {
            let pts: Vec<String> = points
                .iter()
                .map(|(x, y)| format!("{},{}", num(*x), num(*y)))
                .collect();
            let dash = if *dashed {
                " stroke-dasharray=\"6 4\""
            } else {
                ""
            };
            let _ = writeln!(
                out,
                "{pad}<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\"{dash}/>",
                pts.join(" "),
                stroke.hex(),
                num(*width)
            );
        }
        Item::Circle {
            centre,
            radius,
            fill,
            stroke,
            stroke_width,
        } => {
            let _ = writeln!(
                out,
                "{pad}<circle cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"{}\" stroke=\"{}\" stroke-width=\"{}\"/>",
                num(centre.0),
                num(centre.1),
                num(*radius),
                fill.hex(),
                stroke.hex(),
                num(*stroke_width)
            );
        }
        Item::Text(t) => {
            let a = match t.anchor {
                Anchor::Start => "",
                Anchor::Middle => " text-anchor=\"middle\"",
                Anchor::End => " text-anchor=\"end\"",
            };
            let turn = if t.vertical {
                format!(" transform=\"rotate(-90 {} {})\"", num(t.at.0), num(t.at.1))
            } else {
                String::new()
            };
            // The anchor is the glyphs' vertical middle; SVG's y is the baseline.
            let _ = writeln!(
                out,
                "{pad}<text x=\"{}\" y=\"{}\" font-size=\"{}\" fill=\"{}\"{a}{turn}>{}</text>",
                num(t.at.0),
                num(t.at.1 + t.size * BASELINE),
                num(t.size),
                t.fill.hex(),
                escape(&t.text)
            );
        }
        Item::Group {
            class,
            title,
            items,
        } => {
            let _ = writeln!(out, "{pad}<g class=\"{}\">", escape(class));
            if !title.is_empty() {
                let _ = writeln!(out, "{pad} <title>{}</title>", escape(title));
            }
            for i in items {
                svg_item(out, i, depth + 1);
            }
            let _ = writeln!(out, "{pad}</g>");
        }
    }
}

impl Picture {
    /// The picture as a standalone SVG document (white background, text in the
    /// bundled font's family, [`crate::font::FAMILY`]).
    pub fn to_svg(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"{f}\" stroke-linejoin=\"round\">",
            w = self.width,
            h = self.height,
            f = crate::font::FAMILY
        );
        let _ = writeln!(
            out,
            "<rect class=\"paper\" width=\"{}\" height=\"{}\" fill=\"{}\"/>",
            self.width,
            self.height,
            PAPER.hex()
        );
        for i in &self.items {
            svg_item(&mut out, i, 0);
        }
        out.push_str("</svg>\n");
        out
    }

    /// Every item, groups opened, in painting order.
    pub fn flat_items(&self) -> Vec<&Item> {
        fn walk<'a>(items: &'a [Item], out: &mut Vec<&'a Item>) {
            for i in items {
                match i {
                    Item::Group { items, .. } => walk(items, out),
                    other => out.push(other),
                }
            }
        }
        let mut out = Vec::new();
        walk(&self.items, &mut out);
        out
    }

    /// The picture as a PNG image, rasterised with anti-aliasing by tiny-skia; text
    /// from the outlines of the bundled font (no system font). Characters the font
    /// lacks are drawn as `?`.
    pub fn to_png(&self) -> Result<Vec<u8>, DrawError> {
        crate::raster::png(self)
    }

    /// The picture in `format`, as the bytes of a file.
    pub fn encode(&self, format: Format) -> Result<Vec<u8>, DrawError> {
        match format {
            Format::Svg => Ok(self.to_svg().into_bytes()),
            Format::Png => self.to_png(),
        }
    }

    /// Writes the picture to `path` in the format its extension names
    /// ([`Format::of`]); returns the format.
    pub fn write(&self, path: &Path) -> Result<Format, DrawError> {
        let format = Format::of(path)?;
        std::fs::write(path, self.encode(format)?).map_err(|e| DrawError::io(path, &e))?;
        Ok(format)
    }

    /// Draws `text` of height `size` with `INK` at `at`, centred: a helper for
    /// captions.
    pub fn caption(at: (f64, f64), text: &str, size: f64) -> Item {
        Item::Text(Text::new(at, text, size, INK, Anchor::Middle))
    }
}

impl Item {
    /// The item moved by `(dx, dy)` pixels.
    pub fn translated(&self, dx: f64, dy: f64) -> Item {
        let mut moved = self.clone();
        moved.translate(dx, dy);
        moved
    }

    /// Moves every point of the item by `(dx, dy)` pixels; sizes stay.
    fn translate(&mut self, dx: f64, dy: f64) {
        let m = |p: &mut (f64, f64)| *p = (p.0 + dx, p.1 + dy);
        match self {
            Item::Polygon { points, .. } => points.iter_mut().for_each(m),
            Item::Line { from, to, .. } => {
                m(from);
                m(to);
            }
            Item::Polyline { points, .. } => points.iter_mut().for_each(m),
            Item::Circle { centre, .. } => m(centre),
            Item::Text(t) => m(&mut t.at),
            Item::Group { items, .. } => {
                for i in items {
                    i.translate(dx, dy);
                }
            }
        }
    }
}

/// A sheet of pictures in a grid of `columns` (as the thesis' multi-robot
/// figures), each cell as large as the largest picture, with an optional title on
/// top. Each picture becomes a group of class `cell`.
pub fn sheet(pictures: &[Picture], columns: usize, title: Option<&str>) -> Picture {
    let columns = columns.max(1).min(pictures.len().max(1));
    let cw = pictures.iter().map(|p| p.width).max().unwrap_or(1);
    let ch = pictures.iter().map(|p| p.height).max().unwrap_or(1);
    let top = if title.is_some() { 28 } else { 0 };
    let rows = pictures.len().div_ceil(columns).max(1) as u32;
    let mut items = Vec::with_capacity(pictures.len() + 1);
    if let Some(t) = title {
        items.push(Picture::caption(
            (f64::from(cw * columns as u32) / 2.0, 14.0),
            t,
            14.0,
        ));
    }
    for (k, p) in pictures.iter().enumerate() {
        let (col, row) = ((k % columns) as u32, (k / columns) as u32);
        let (dx, dy) = (f64::from(col * cw), f64::from(top + row * ch));
        items.push(Item::Group {
            class: "cell".into(),
            title: String::new(),
            items: p.items.iter().map(|i| i.translated(dx, dy)).collect(),
        });
    }
    Picture {
        width: cw * columns as u32,
        height: top + ch * rows,
        items,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short_and_stable() {
        assert_eq!(num(1.0), "1");
        assert_eq!(num(-0.04), "0");
        assert_eq!(num(2.25), "2.3");
        assert_eq!(num(-3.5), "-3.5");
        assert_eq!(escape("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
    }
}
