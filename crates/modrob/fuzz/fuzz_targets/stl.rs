//! cargo-fuzz target: the STL mesh reader (binary and ASCII) must return a mesh or
//! an error naming the file, never panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Err(e) = modrob_draw::mesh::parse_stl(data, "fuzz.stl") {
        assert!(e.to_string().starts_with("fuzz.stl: "));
    }
});
