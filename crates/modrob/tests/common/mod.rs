//! What every CLI test needs: run the built `modrob` binary, read its JSON, and
//! the flags of the thesis' enumeration examples.
// Each test binary uses its own part of this module.
#![allow(dead_code)]

use std::process::Command;

/// Runs `modrob args…`; returns (success, stdout, stderr).
pub fn modrob(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_modrob"))
        .args(args)
        .output()
        .expect("runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Runs `modrob args…`, which must succeed, and parses what it prints as JSON.
pub fn json(args: &[&str]) -> serde_json::Value {
    let (ok, out, err) = modrob(args);
    assert!(ok, "{args:?} failed: {err}");
    serde_json::from_str(&out).expect("valid JSON")
}

/// `enumerate --links links --joints joints` over serial robots on the fixed base
/// FB with different end links (the space of Example 4.18), then `rest`.
pub fn enumerate_serial_fb<'a>(links: &'a str, joints: &'a str, rest: &[&'a str]) -> Vec<&'a str> {
    let mut args = vec![
        "enumerate",
        "--links",
        links,
        "--joints",
        joints,
        "--base",
        "FB",
        "--topology",
        "serial",
        "--rule",
        "different-ends",
    ];
    args.extend_from_slice(rest);
    args
}
