//! The command line end to end: the examples and bad input.

mod common;
use common::{enumerate_serial_fb, json, modrob};

#[test]
fn patterns_examples() {
    for (joints, labelled, distinct, placements) in [
        ("R,H", false, 12, 90),
        ("R,R", false, 9, 45),
        ("R,R", true, 12, 90),
    ] {
        let mut args = vec![
            "patterns", "--link", "L", "--joints", joints, "--json", "--list",
        ];
        if labelled {
            args.push("--labelled");
        }
        let v = json(&args);
        assert_eq!(v["distinct"], distinct, "{joints}");
        assert_eq!(v["placements"], placements, "{joints}");
        assert_eq!(v["labelled"], labelled);
        assert_eq!(v["link"], "L");
        let reps = v["representatives"].as_array().expect("list");
        assert_eq!(reps.len(), distinct as usize);
        assert!(reps
            .iter()
            .all(|r| r.as_array().map(|a| a.len()) == Some(2)));
    }
}

#[test]
fn group_json() {
    let v = json(&["group", "--link", "L", "--json"]);
    assert_eq!(v["order"], 8);
    assert_eq!(v["elements"].as_array().map(|a| a.len()), Some(8));
    assert_eq!(
        v["elements"][0],
        serde_json::json!([1, 2, 3, 4, 5, 6, 7, 8, 9, 10])
    );
    let terms = v["cycle_index"].as_array().expect("terms");
    let total: u64 = terms.iter().map(|t| t["count"].as_u64().unwrap_or(0)).sum();
    assert_eq!(total, 8);
    assert!(terms
        .contains(&serde_json::json!({"count": 4, "cycle_type": [0, 5, 0, 0, 0, 0, 0, 0, 0, 0]})));
    assert_eq!(json(&["group", "--link", "B", "--json"])["order"], 24);
}

#[test]
fn bad_input_fails_cleanly() {
    let dir = std::env::temp_dir().join(format!("modrob-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "[[link]]\nname = \"X\"\nports = [\n  { position = [0.0, 0.0, 0.0], normal = [2.0, 0.0, 0.0] },\n]\n").expect("write");
    let bad = bad.to_string_lossy().into_owned();
    for (args, needle) in [
        (vec!["patterns", "--link", "Q"], "unknown link type `Q`"),
        (
            vec!["patterns", "--joints", "R,Z"],
            "unknown joint type `Z`",
        ),
        (
            vec!["patterns", "--link", "B", "--joints", "R,R,R,R,R,R,R"],
            "7 joints do not fit",
        ),
        (
            vec!["group", "--catalog", &bad],
            "bad.toml:4: link `X`, port 1",
        ),
        (
            vec!["group", "--catalog", "/nonexistent/catalog.toml"],
            "cannot read /nonexistent/catalog.toml",
        ),
    ] {
        let (ok, _, err) = modrob(&args);
        assert!(!ok, "{args:?} succeeded");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn enumerate_examples() {
    let v = json(&["enumerate", "--links", "B,L,L", "--joints", "R,R", "--json"]);
    assert_eq!(v["distinct"], 30);
    let v = json(&enumerate_serial_fb(
        "L,L,L",
        "R,R,R",
        &["--count", "--kinematic-classes", "--json"],
    ));
    assert_eq!(v["distinct"], 98);
    // Example 5.14: exactly two kinematically equivalent pairs among the 98
    assert_eq!(v["kinematic_classes"], 96);
    let (ok, out, _) = modrob(&enumerate_serial_fb("L,L", "R,R", &["--list"]));
    assert!(ok);
    assert_eq!(out.split("\n\n").count(), 14);
    let (ok, _, err) = modrob(&[
        "enumerate",
        "--links",
        "L,L",
        "--joints",
        "R",
        "--rule",
        "sideways",
    ]);
    assert!(!ok && err.contains("unknown rule `sideways`"), "{err}");
    let (ok, _, err) = modrob(&["enumerate", "--links", "L,L", "--joints", "R,R"]);
    assert!(!ok && err.contains("need 1 joints"), "{err}");
}

#[test]
fn enumerate_loops_example_4_19() {
    // Example 4.19's inventory: four prisms, four R joints, as pure loops.
    let args = [
        "enumerate",
        "--links",
        "L,L,L,L",
        "--joints",
        "R,R,R,R",
        "--loops",
        "1",
    ];
    let mut count = args.to_vec();
    count.push("--json");
    let v = json(&count);
    assert_eq!(v["distinct"], 2757);
    assert_eq!(v["gruebler_spatial"], -2);
    let closing = v["assemblable"].as_u64().unwrap();
    assert_eq!(closing + v["not_assemblable"].as_u64().unwrap(), 2757);
    let mut list = count.clone();
    list.push("--list");
    let (ok, out, err) = modrob(&list);
    assert!(ok, "{err}");
    let lines: Vec<serde_json::Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 2757);
    let closed: Vec<_> = lines.iter().filter(|l| l["closes"] == true).collect();
    assert_eq!(closed.len() as u64, closing);
    // The rhombus: every prism on ports 1 and 2 of one face, a planar four-bar.
    let rhombus = lines
        .iter()
        .find(|l| {
            l["matrix"]
                == serde_json::json!([[2, 0, 0, 1], [1, 2, 0, 0], [0, 1, 2, 0], [0, 0, 1, 2]])
        })
        .unwrap();
    assert_eq!(rhombus["mobility"], 1);
    assert_eq!(rhombus["kind"], "planar");
    assert_eq!(rhombus["gruebler_planar"], 1);
    assert_eq!(rhombus["posture"].as_array().unwrap().len(), 4);
    // Every mobile loop's count differs from the spatial Grübler–Kutzbach count.
    assert_eq!(
        v["overconstrained"].as_u64().unwrap(),
        closed
            .iter()
            .filter(|l| l["mobility"].as_u64().unwrap() > 0)
            .count() as u64
    );
    // Text: one block per loop, each headed by its closure.
    let (ok, out, _) = modrob(&[
        "enumerate",
        "--links",
        "L,L",
        "--joints",
        "R,R",
        "--loops",
        "1",
        "--list",
    ]);
    assert!(ok);
    assert!(out.lines().filter(|l| l.starts_with("# loop")).count() > 0);
}
