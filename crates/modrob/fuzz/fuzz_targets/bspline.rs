//! cargo-fuzz target: the bspline reader must return, never panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(s) = std::str::from_utf8(data) else {
        return;
    };
    let _ = modrob_grasp::planar::BSpline::from_toml(s);
});
