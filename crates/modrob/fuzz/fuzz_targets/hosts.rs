//! cargo-fuzz target: timely's hosts file as `modrob_dist::parse_hosts` reads it
//! (for one to four processes) must return, never panic; what it accepts has one
//! address per process.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&n, rest)) = data.split_first() else {
        return;
    };
    let Ok(s) = std::str::from_utf8(rest) else {
        return;
    };
    let processes = 1 + usize::from(n % 4);
    if let Ok(hosts) = modrob_dist::parse_hosts(s, processes, "fuzz.txt") {
        assert_eq!(hosts.len(), processes);
    }
});
