//! cargo-fuzz target: the surface reader must return, never panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(s) = std::str::from_utf8(data) else {
        return;
    };
    let _ = modrob_grasp::spatial::SphericalProduct::from_json(s);
});
