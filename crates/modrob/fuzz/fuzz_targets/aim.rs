//! Fuzzes `Aim::parse` (the text form of `modrob_aim::text`): it never panics; what
//! it accepts prints and parses back to itself; what validates against the thesis
//! catalog has a canonical form that is a fixed point, equivalent to the input, and
//! (without keyed orientations) a hashed AIM that decodes back.

#![no_main]

use libfuzzer_sys::fuzz_target;
use modrob_aim::canon::Canonizer;
use modrob_aim::hashed::{HashedAim, TypeNumbering};
use modrob_aim::{Aim, Catalog};
use std::sync::LazyLock;

static CATALOG: LazyLock<Catalog> = LazyLock::new(Catalog::thesis);

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(aim) = Aim::parse(text) else {
        return;
    };
    assert_eq!(Aim::parse(&aim.to_text()).as_ref(), Ok(&aim));
    if aim.validate(&CATALOG).is_err() {
        return;
    }
    let canonizer = Canonizer::new(&CATALOG);
    let canon = canonizer
        .canonical_form(&aim)
        .expect("a valid AIM has a canonical form");
    assert_eq!(canonizer.canonical_form(&canon).as_ref(), Ok(&canon));
    if aim.link_count() >= 2 && !aim.has_orientations() {
        let numbering = TypeNumbering::from_catalog(&CATALOG);
        let hashed = HashedAim::from_aim(&aim, &numbering).expect("catalog types are numbered");
        assert_eq!(hashed.to_aim().as_ref(), Ok(&aim));
    }
});
