//! cargo-fuzz target: the resume file reader (`modrob_dist::resume::parse`), for the
//! exhaustive search's range summaries and the enumeration's block tallies, must
//! return, never panic; what it accepts is ranges of the space.
#![no_main]
use libfuzzer_sys::fuzz_target;
use modrob_dist::enumerate::BlockTally;
use modrob_dist::resume::parse;
use modrob_dist::RangeSummary;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(s) = std::str::from_utf8(data) else {
        return;
    };
    let file = Path::new("fuzz.resume");
    if let Ok(r) = parse::<RangeSummary>(s, "fuzz", 4, 10, file) {
        assert!(r.ranges.keys().all(|&k| k < 3));
    }
    if let Ok(r) = parse::<Vec<BlockTally>>(s, "fuzz", 4, 10, file) {
        assert!(r.ranges.keys().all(|&k| k < 3));
    }
});
