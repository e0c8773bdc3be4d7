//! What every CLI test needs: run the built `modrob` binary.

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
