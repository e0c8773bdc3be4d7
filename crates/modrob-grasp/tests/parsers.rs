//! Every reader of the grasp crate against damaged and arbitrary input: the shipped
//! fixtures cut at a random place with random text spliced in, and free text. A
//! reader must answer `Ok` or a clear `Err`, never panic; what it accepts must build
//! (grasps, surfaces, objects) without panicking either.

use modrob_grasp::planar::spec::Object;
use modrob_grasp::planar::BSpline;
use modrob_grasp::spatial::{BottleGraspInput, GraspInput, SphericalProduct};
use proptest::prelude::*;

const GRASP: &str = include_str!("../../../fixtures/grasps/zq-example1-mu03.json");
const BOTTLE: &str = include_str!("../../../fixtures/grasps/zq-example2-three-fingers-bottle.json");
const SURFACE: &str = include_str!("../../../fixtures/grasps/surface-peanut.json");
const BSPLINE: &str = include_str!("../../../fixtures/objects/bean8.toml");

/// `text` with the bytes from `cut` on (clamped to a character boundary) replaced by
/// `insert` followed by the rest after `skip` more characters.
fn splice(text: &str, cut: usize, skip: usize, insert: &str) -> String {
    let mut at = cut.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    let mut end = (at + skip).min(text.len());
    while !text.is_char_boundary(end) {
        end += 1;
    }
    format!("{}{}{}", &text[..at], insert, &text[end..])
}

/// JSON-ish noise: digits, signs, exponents, brackets, keys' punctuation.
const JSON_NOISE: &str = "[\\[\\]{}:,.0-9eE+\"a-z -]{0,10}";
/// TOML-ish noise.
const TOML_NOISE: &str = "[\\[\\]{}=,.0-9eE+\"a-z\\n -]{0,10}";

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn grasp_json_never_panics(cut in 0usize..2000, skip in 0usize..6, insert in JSON_NOISE) {
        let text = splice(GRASP, cut, skip, &insert);
        if let Ok(input) = GraspInput::from_json(&text) {
            let _ = input.to_grasp();
        }
    }

    #[test]
    fn bottle_json_never_panics(cut in 0usize..1200, skip in 0usize..6, insert in JSON_NOISE) {
        let text = splice(BOTTLE, cut, skip, &insert);
        if let Ok(input) = BottleGraspInput::from_json(&text) {
            let _ = input.to_grasp();
        }
    }

    #[test]
    fn surface_json_never_panics(cut in 0usize..600, skip in 0usize..6, insert in JSON_NOISE) {
        let text = splice(SURFACE, cut, skip, &insert);
        if let Ok(surface) = SphericalProduct::from_json(&text) {
            let _ = surface.point(0.3, 0.7);
        }
    }

    #[test]
    fn bspline_toml_never_panics(cut in 0usize..800, skip in 0usize..6, insert in TOML_NOISE) {
        let _ = BSpline::from_toml(&splice(BSPLINE, cut, skip, &insert));
    }

    #[test]
    fn readers_never_panic_on_free_text(text in "\\PC{0,120}") {
        let _ = GraspInput::from_json(&text).map(|g| g.to_grasp());
        let _ = BottleGraspInput::from_json(&text).map(|g| g.to_grasp());
        let _ = SphericalProduct::from_json(&text);
        let _ = BSpline::from_toml(&text);
    }

    #[test]
    fn object_specs_never_panic(kind in "(disk|ellipse|bspline|box)?", sep in ":?", args in "[0-9eE.,+ -]{0,12}|nan|inf|-inf") {
        let _ = Object::parse(&format!("{kind}{sep}{args}"));
    }
}
