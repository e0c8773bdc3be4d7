//! cargo-fuzz target: the object reader must return, never panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(s) = std::str::from_utf8(data) else {
        return;
    };
    // `bspline:FILE` reads a file: the bspline target covers its contents.
    if !s.contains("bspline") {
        let _ = modrob_grasp::planar::spec::Object::parse(s);
    }
});
