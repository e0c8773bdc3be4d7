//! The one font of every picture: DejaVu Sans Mono (bundled, `assets/`, under its
//! own free licence), so no system font is needed.
//!
//! Text is laid out by the font's advance width, the same for every glyph of a
//! monospaced font: a label's box, a legend's width and a centred caption come out
//! the same in the SVG (which names the family, with `monospace` as the fallback)
//! and in the PNG (whose glyphs are the font's own outlines, filled by tiny-skia).

use crate::error::DrawError;

/// The bundled TrueType file.
const DATA: &[u8] = include_bytes!("../assets/DejaVuSansMono.ttf");

/// The `font-family` every SVG names.
pub const FAMILY: &str = "DejaVu Sans Mono, monospace";

/// The advance of every glyph in ems: 1233 of 2048 font units.
pub const ADVANCE: f64 = 1233.0 / 2048.0;

/// The width in pixels of `text` set `size` pixels high (the font size, one em).
///
/// ```
/// assert!((modrob_draw::font::text_width("max", 10.0) - 18.06).abs() < 0.01);
/// ```
pub fn text_width(text: &str, size: f64) -> f64 {
    text.chars().count() as f64 * ADVANCE * size
}

/// The parsed font.
pub(crate) fn face() -> Result<ttf_parser::Face<'static>, DrawError> {
    ttf_parser::Face::parse(DATA, 0)
        .map_err(|e| DrawError::Encode(format!("the bundled font cannot be read: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_printable_glyph_has_the_one_advance() {
        let f = face().unwrap();
        let em = f64::from(f.units_per_em());
        for c in (' '..='~').chain("ΨμΦ₁₂₃θ×–→".chars()) {
            let g = f.glyph_index(c).unwrap_or_else(|| panic!("no glyph {c}"));
            let a = f64::from(f.glyph_hor_advance(g).unwrap()) / em;
            assert!((a - ADVANCE).abs() < 1e-9, "{c}: {a}");
        }
    }
}
