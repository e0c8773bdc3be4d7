//! `modrob aim show|canon|equiv` end to end: the thesis' examples and bad input.

use std::path::PathBuf;

mod common;
use common::modrob;

/// Writes `text` to a fresh file in the temp directory.
fn file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("modrob-cli-aim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write");
    p
}

const EAIM_4_6: &str = "10 5 1 L\n0 1 0 B\n9 0 0 L\n0 0 2 B\nC C R 0\n";

#[test]
fn show_example_4_6() {
    let f = file("e46.aim", EAIM_4_6);
    let f = f.to_str().unwrap();
    let (ok, out, err) = modrob(&[
        "aim",
        "show",
        f,
        "--hashed",
        "--link-types",
        "L,B",
        "--joint-types",
        "R,C,P,H",
    ]);
    assert!(ok, "{err}");
    assert!(
        out.contains("82 42  8\n 0 11  0\n74  0  0\n 0  0 17"),
        "{out}"
    );
    assert!(
        out.contains("{{(1, 1), (1, 2), (1, 3)}, {(2, 2)}, {(3, 1)}, {(4, 3)}}"),
        "{out}"
    );
    let (ok, out, err) = modrob(&[
        "aim",
        "show",
        f,
        "--json",
        "--link-types",
        "L,B",
        "--joint-types",
        "R,C,P,H",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(v["links"], serde_json::json!(["L", "B", "L", "B"]));
    assert_eq!(v["joints"], serde_json::json!(["C", "C", "R"]));
    assert_eq!(
        v["matrix"],
        serde_json::json!([[10, 5, 1], [0, 1, 0], [9, 0, 0], [0, 0, 2]])
    );
    assert_eq!(
        v["hashed"],
        serde_json::json!([[82, 42, 8], [0, 11, 0], [74, 0, 0], [0, 0, 17]])
    );
}

#[test]
fn canon_and_equiv_example_4_7() {
    let a = file("ga.aim", "10 5 1 L\n0 2 0 L\n9 0 0 L\n0 0 4 L\nR R R 0\n");
    let d = file("gd.aim", "10 1 5 L\n0 4 0 L\n9 0 0 L\n0 0 2 L\nR R R 0\n");
    let e = file("ge.aim", "10 5 2 L\n0 2 0 L\n9 0 0 L\n0 0 4 L\nR R R 0\n");
    let (a, d, e) = (
        a.to_str().unwrap(),
        d.to_str().unwrap(),
        e.to_str().unwrap(),
    );
    let (ok, out, _) = modrob(&["aim", "equiv", a, d]);
    assert!(ok);
    assert_eq!(out.trim(), "equivalent");
    let (ok, out, _) = modrob(&["aim", "equiv", a, e, "--json"]);
    assert!(ok, "exit 0 when not equivalent");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(v["equivalent"], false);
    let (ok_a, ca, _) = modrob(&["aim", "canon", a]);
    let (ok_d, cd, _) = modrob(&["aim", "canon", d]);
    assert!(ok_a && ok_d);
    assert_eq!(ca, cd);
    // The canonical form is an AIM that reads back as itself.
    let c = file("canon.aim", &ca);
    let (ok, cc, _) = modrob(&["aim", "canon", c.to_str().unwrap()]);
    assert!(ok);
    assert_eq!(cc, ca);
}

#[test]
fn bad_input_exits_non_zero_with_the_place() {
    for (text, expected) in [
        ("", "empty"),
        ("1 0 FB\n1 L\nR R 0", "row 2 (line 2): 2 entries"),
        ("1 FB\n11 L\nR 0", "row 2, column 1: port 11 does not exist"),
        ("1 1 FB\n2 0 L\n0 3 L\nR R 0", "row 1: port 1 is used"),
        ("1 0 3 L\n2 1 0 L\n0 2 4 L\nR R R 0", "closes a cycle"),
    ] {
        let f = file("bad.aim", text);
        let (ok, _, err) = modrob(&["aim", "show", f.to_str().unwrap()]);
        assert!(!ok, "{text:?}");
        assert!(err.contains(expected), "{text:?}: {err}");
    }
    let (ok, _, err) = modrob(&["aim", "equiv", "/nonexistent/a.aim", "/nonexistent/b.aim"]);
    assert!(!ok);
    assert!(err.contains("cannot read"), "{err}");
}
