//! PNG output: a [`Picture`] rasterised by tiny-skia (anti-aliased paths), text
//! in the public-domain 8×8 bitmap font of `font8x8`, so no system font or
//! graphics library is needed.

use crate::colour::{Rgb, PAPER};
use crate::error::DrawError;
use crate::picture::{Anchor, Item, Picture, Text};
use font8x8::UnicodeFonts;
use tiny_skia::{FillRule, Paint, PathBuilder, Pixmap, Rect, Stroke, Transform};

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

/// The glyph rows of `c` (bit 0 is the leftmost pixel), `?` for a missing glyph.
fn glyph(c: char) -> [u8; 8] {
    font8x8::BASIC_FONTS
        .get(c)
        .or_else(|| font8x8::BASIC_FONTS.get('?'))
        .unwrap_or([0xff; 8])
}

/// The width in pixels of `text` drawn `size` pixels high (8×8 cells, 7/8 advance).
pub fn text_width(text: &str, size: f64) -> f64 {
    text.chars().count() as f64 * size * 0.875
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

fn draw(pixmap: &mut Pixmap, item: &Item) {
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
        Item::Text(Text {
            at,
            text,
            size,
            fill,
            anchor,
        }) => {
            // Whole pixels per font pixel keep the bitmap glyphs crisp.
            let cell = (size / 8.0).round().max(1.0);
            let w = text_width(text, cell * 8.0);
            let x0 = match anchor {
                Anchor::Start => at.0,
                Anchor::Middle => at.0 - w / 2.0,
            }
            .round();
            let y0 = (at.1 - cell * 4.0).round();
            let p = paint(*fill);
            for (k, c) in text.chars().enumerate() {
                let rows = glyph(c);
                let gx = x0 + k as f64 * cell * 7.0;
                for (r, bits) in rows.iter().enumerate() {
                    for col in 0..8 {
                        if bits >> col & 1 == 1 {
                            if let Some(rect) = Rect::from_xywh(
                                (gx + col as f64 * cell) as f32,
                                (y0 + r as f64 * cell) as f32,
                                cell as f32,
                                cell as f32,
                            ) {
                                pixmap.fill_rect(rect, &p, Transform::identity(), None);
                            }
                        }
                    }
                }
            }
        }
        Item::Group { items, .. } => {
            for i in items {
                draw(pixmap, i);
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
    for i in &picture.items {
        draw(&mut pixmap, i);
    }
    pixmap
        .encode_png()
        .map_err(|e| DrawError::Encode(e.to_string()))
}
