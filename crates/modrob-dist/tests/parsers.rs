//! Property tests of the two readers: timely's hosts file and the resume file.
//! What is written reads back; any bytes are refused with a line, never a panic.

use modrob_dist::resume::{header, parse, range_line};
use modrob_dist::{parse_hosts, DistError, RangeSummary};
use modrob_task::search::summary::{Summary, SummaryShape};
use modrob_task::space::Configuration;
use proptest::prelude::*;
use std::path::Path;

/// The summary of a range of `len` configurations from rank `start`, with Ψ drawn
/// from `seed` (positive, finite).
fn range_summary(start: u64, len: u64, seed: u64) -> RangeSummary {
    let all: Vec<(Configuration, f64)> = (start..start + len)
        .map(|i| {
            let c = Configuration {
                tree: (i % 3) as usize,
                patterns: vec![i as usize, 7],
            };
            (c, f64::from_bits(seed.wrapping_mul(i + 1) >> 2))
        })
        .collect();
    RangeSummary {
        summary: Summary::of(
            SummaryShape { top: 2, bins: 4 },
            all.iter().map(|(c, v)| (c, *v)),
        ),
        undecided: seed % (len + 1),
    }
}

fn host() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("localhost".to_string()),
        "[a-z][a-z0-9-]{0,12}(\\.[a-z]{2,5})?",
        (0u8..=255, 0u8..=255).prop_map(|(a, b)| format!("10.0.{a}.{b}")),
    ]
}

proptest! {
    #[test]
    fn written_hosts_read_back(hosts in prop::collection::vec((host(), 1u16..=65535), 1..8),
                               extra in 0usize..3, blanks in any::<bool>()) {
        // Distinct ports make distinct addresses.
        let mut seen = std::collections::HashSet::new();
        let hosts: Vec<String> = hosts
            .into_iter()
            .filter(|(_, p)| seen.insert(*p))
            .map(|(h, p)| format!("{h}:{p}"))
            .collect();
        let pad = if blanks { "  " } else { "" };
        let mut text: String = hosts.iter().map(|h| format!("{pad}{h}{pad}\n")).collect();
        for i in 0..extra {
            text += &format!("ignored line {i}\n");
        }
        let got = parse_hosts(&text, hosts.len(), "h.txt").unwrap();
        prop_assert_eq!(got, hosts);
    }

    #[test]
    fn any_hosts_text_is_read_or_refused_with_its_line(text in "\\PC{0,200}", n in 1usize..6) {
        match parse_hosts(&text, n, "h.txt") {
            Ok(hosts) => prop_assert_eq!(hosts.len(), n),
            Err(DistError::Hosts { file, line, message }) => {
                prop_assert_eq!(file, "h.txt");
                prop_assert!(line <= n);
                prop_assert!(!message.is_empty());
            }
            Err(e) => prop_assert!(false, "unexpected error {e}"),
        }
    }

    #[test]
    fn written_resume_files_read_back(range in 1u64..20, units in 0u64..200, keep in prop::collection::vec(any::<bool>(), 0..200),
                                      seed in any::<u64>()) {
        let ranges = units.div_ceil(range);
        let mut text = header("run A", range);
        let mut expected = std::collections::BTreeMap::new();
        for r in 0..ranges {
            if !keep.get(r as usize).copied().unwrap_or(false) {
                continue;
            }
            let len = (r * range + range).min(units) - r * range;
            let item = range_summary(r * range, len, seed);
            text += &range_line(r, &item).unwrap();
            expected.insert(r, item);
        }
        let got = parse::<RangeSummary>(&text, "run A", range, units, Path::new("f")).unwrap();
        prop_assert_eq!(got.ranges, expected);
        prop_assert!(!got.dropped_partial_line);
    }

    #[test]
    fn any_resume_text_is_read_or_refused_with_its_line(body in "\\PC{0,300}", cut in 0usize..400) {
        let mut text = header("run A", 4) + &range_line(0, &range_summary(0, 4, 1)).unwrap() + &body;
        text.truncate(text.char_indices().map(|(i, _)| i).find(|&i| i >= cut).unwrap_or(text.len()));
        match parse::<RangeSummary>(&text, "run A", 4, 20, Path::new("f")) {
            Ok(r) => prop_assert!(r.ranges.len() <= 5),
            Err(DistError::Resume { line, message, .. }) => {
                prop_assert!(line >= 1 && line <= text.lines().count().max(1));
                prop_assert!(!message.is_empty());
            }
            Err(e) => prop_assert!(false, "unexpected error {e}"),
        }
    }
}

#[test]
fn bad_hosts_name_the_line_and_the_fault() {
    let cases = [
        ("a:1\n\n", 2, 2, "empty"),
        ("a:1\nb\n", 2, 2, "no port"),
        ("a:1\nb:0\n", 2, 2, "port `0`"),
        ("a:1\nb:99999\n", 2, 2, "port `99999`"),
        ("a:1\na:1\n", 2, 2, "process 0's address"),
        ("a:1 b:2\n", 1, 1, "blanks"),
        (":5\n", 1, 1, "no host"),
        ("a:1\n", 2, 0, "1 addresses for 2 processes"),
    ];
    for (text, n, line, words) in cases {
        match parse_hosts(text, n, "h.txt") {
            Err(DistError::Hosts {
                line: l, message, ..
            }) => {
                assert_eq!(l, line, "{text:?}: {message}");
                assert!(message.contains(words), "{text:?}: {message}");
            }
            other => panic!("{text:?}: {other:?}"),
        }
    }
}

#[test]
fn bad_resume_lines_are_refused_by_line() {
    let h = header("run A", 4);
    let ok = range_line(1, &range_summary(4, 4, 3)).unwrap();
    let cases = [
        (
            "{\"modrob_resume\":1,\"run\":\"run A\",\"range\":4}\n".to_string(),
            1,
            "version 1",
        ),
        (h.clone() + &ok + &ok, 3, "a second time"),
        (
            h.clone() + &range_line(9, &range_summary(36, 4, 3)).unwrap(),
            2,
            "beyond the space",
        ),
        (
            h.clone() + &range_line(1, &range_summary(4, 3, 3)).unwrap(),
            2,
            "has 3 results",
        ),
        (h.clone() + "\n" + &ok, 2, "empty line"),
        (h.clone() + "[1, 2]\n", 2, "not a completed range"),
        ("hello\n".to_string(), 1, "not the header"),
    ];
    for (text, line, words) in cases {
        match parse::<RangeSummary>(&text, "run A", 4, 20, Path::new("f")) {
            Err(DistError::Resume {
                line: l, message, ..
            }) => {
                assert_eq!(l, line, "{text:?}: {message}");
                assert!(message.contains(words), "{text:?}: {message}");
            }
            other => panic!("{text:?}: {other:?}"),
        }
    }
}
