//! PNG output: a [`Picture`] rasterised by tiny-skia (anti-aliased paths), text
//! filled from the outlines of the bundled font ([`crate::font`]), so no system
//! font or graphics library is needed.

use crate::colour::{Rgb, PAPER};
use crate::error::DrawError;
use crate::font;
use crate::picture::{Anchor, Item, Picture, Text, BASELINE};
use tiny_skia::{FillRule, Paint, PathBuilder, Pixmap, Stroke, Transform};

fn paint(c: Rgb) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color_rgba8(c.0, c.1, c.2, 255);
    p.anti_alias = true;
    p
}

fn stroke(width: f64) -> Stroke {
    Stroke {
        width: width as f32,
        line_join: tiny_skia::LineJoin::Round,
        line_cap: tiny_skia::LineCap::Round,
        ..Stroke::default()
    }
}

/// Glyph outlines in font units, turned into tiny-skia path commands at a pen
/// position and scale (font y up, picture y down).
struct Outline<'p> {
    path: &'p mut PathBuilder,
    x: f32,
    y: f32,
    scale: f32,
}

impl ttf_parser::OutlineBuilder for Outline<'_> {
    fn move_to(&mut self, x: f32, y: f32) {
        self.path
            .move_to(self.x + x * self.scale, self.y - y * self.scale);
    }
    fn line_to(&mut self, x: f32, y: f32) {
        self.path
            .line_to(self.x + x * self.scale, self.y - y * self.scale);
    }
    fn quad_to(&mut self, x1: f32, y1: f32, x: f32, y: f32) {
        self.path.quad_to(
            self.x + x1 * self.scale,
            self.y - y1 * self.scale,
            self.x + x * self.scale,
            self.y - y * self.scale,
        );
    }
    fn curve_to(&mut self, x1: f32, y1: f32, x2: f32, y2: f32, x: f32, y: f32) {
        self.path.cubic_to(
            self.x + x1 * self.scale,
            self.y - y1 * self.scale,
            self.x + x2 * self.scale,
            self.y - y2 * self.scale,
            self.x + x * self.scale,
            self.y - y * self.scale,
        );
    }
    fn close(&mut self) {
        self.path.close();
    }
}

/// Fills the glyphs of `t` from the font's outlines, laid out as the SVG lays
/// them out: one advance per character, the baseline [`BASELINE`] ems below the
/// anchor, turned about the anchor when vertical.
fn draw_text(pixmap: &mut Pixmap, face: &ttf_parser::Face<'_>, t: &Text) {
    let width = font::text_width(&t.text, t.size);
    let x0 = match t.anchor {
        Anchor::Start => t.at.0,
        Anchor::Middle => t.at.0 - width / 2.0,
        Anchor::End => t.at.0 - width,
    };
    let baseline = t.at.1 + t.size * BASELINE;
    let scale = (t.size / f64::from(face.units_per_em())) as f32;
    let missing = face.glyph_index('?');
    let mut pb = PathBuilder::new();
    for (k, c) in t.text.chars().enumerate() {
        let Some(g) = face.glyph_index(c).or(missing) else {
            continue;
        };
        let mut outline = Outline {
            path: &mut pb,
            x: (x0 + k as f64 * font::ADVANCE * t.size) as f32,
            y: baseline as f32,
            scale,
        };
        face.outline_glyph(g, &mut outline);
    }
    let turn = if t.vertical {
        Transform::from_rotate_at(-90.0, t.at.0 as f32, t.at.1 as f32)
    } else {
        Transform::identity()
    };
    if let Some(path) = pb.finish() {
        pixmap.fill_path(&path, &paint(t.fill), FillRule::Winding, turn, None);
    }
}

/// Fills `path` with `fill`, then outlines it with `outline` when `width > 0`.
fn fill_and_stroke(
    pixmap: &mut Pixmap,
    path: &tiny_skia::Path,
    fill: Rgb,
    outline: Rgb,
    width: f64,
) {
    pixmap.fill_path(
        path,
        &paint(fill),
        FillRule::Winding,
        Transform::identity(),
        None,
    );
    if width > 0.0 {
        pixmap.stroke_path(
            path,
            &paint(outline),
            &stroke(width),
            Transform::identity(),
            None,
        );
    }
}

fn draw(pixmap: &mut Pixmap, face: &ttf_parser::Face<'_>, item: &Item) {
    match item {
        Item::Polygon {
            points,
            fill,
            stroke: s,
            stroke_width,
        } => {
            let mut pb = PathBuilder::new();
            for (k, (x, y)) in points.iter().enumerate() {
                if k == 0 {
                    pb.move_to(*x as f32, *y as f32);
                } else {
                    pb.line_to(*x as f32, *y as f32);
                }
            }
            pb.close();
            if let Some(path) = pb.finish() {
                fill_and_stroke(pixmap, &path, *fill, *s, *stroke_width);
            }
        }
        Item::Line {
            from,
            to,
            stroke: s,
            width,
        } => {
            let mut pb = PathBuilder::new();
            pb.move_to(from.0 as f32, from.1 as f32);
            pb.line_to(to.0 as f32, to.1 as f32);
            if let Some(path) = pb.finish() {
                pixmap.stroke_path(
                    &path,
                    &paint(*s),
                    &stroke(*width),
                    Transform::identity(),
                    None,
                );
            }
        }
        Item::Polyline {
            points,
            stroke: s,
            width,
            dashed,
        } => {
            let mut pb = PathBuilder::new();
            for (k, (x, y)) in points.iter().enumerate() {
                if k == 0 {
                    pb.move_to(*x as f32, *y as f32);
                } else {
                    pb.line_to(*x as f32, *y as f32);
                }
            }
            if let Some(path) = pb.finish() {
                let mut st = stroke(*width);
                if *dashed {
                    st.dash = tiny_skia::StrokeDash::new(vec![6.0, 4.0], 0.0);
                    st.line_cap = tiny_skia::LineCap::Butt;
                }
                pixmap.stroke_path(&path, &paint(*s), &st, Transform::identity(), None);
            }
        }
        Item::Circle {
            centre,
            radius,
            fill,
            stroke: s,
            stroke_width,
        } => {
            if let Some(path) =
                PathBuilder::from_circle(centre.0 as f32, centre.1 as f32, *radius as f32)
            {
                fill_and_stroke(pixmap, &path, *fill, *s, *stroke_width);
            }
        }
        Item::Text(t) => draw_text(pixmap, face, t),
        Item::Group { items, .. } => {
            for i in items {
                draw(pixmap, face, i);
            }
        }
    }
}

/// The PNG bytes of `picture`.
pub fn png(picture: &Picture) -> Result<Vec<u8>, DrawError> {
    let mut pixmap = Pixmap::new(picture.width, picture.height).ok_or(DrawError::Size {
        width: picture.width,
        height: picture.height,
    })?;
    pixmap.fill(tiny_skia::Color::from_rgba8(PAPER.0, PAPER.1, PAPER.2, 255));
    let face = font::face()?;
    for i in &picture.items {
        draw(&mut pixmap, &face, i);
    }
    pixmap
        .encode_png()
        .map_err(|e| DrawError::Encode(e.to_string()))
}
