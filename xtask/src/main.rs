//! `cargo xtask`: modrob's task runner.
//!
//! - `cargo xtask thesis` regenerates `docs/thesis/` from what the code computes,
//!   each reproduced table beside the value the seed prints, misprints marked.
//! - `cargo xtask thesis --check` regenerates in memory and exits non-zero when a
//!   committed page differs from what the code computes now.

mod thesis;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

const USAGE: &str = "usage: cargo xtask thesis [--check]";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("thesis") => {
            let check = match args.get(1).map(String::as_str) {
                None => false,
                Some("--check") => true,
                Some(other) => {
                    eprintln!("xtask thesis: unknown flag `{other}`\n{USAGE}");
                    return ExitCode::from(2);
                }
            };
            thesis::run(&workspace_root(), check)
        }
        Some(other) => {
            eprintln!("xtask: unknown task `{other}`\n{USAGE}");
            ExitCode::from(2)
        }
        None => {
            eprintln!("{USAGE}");
            ExitCode::from(2)
        }
    }
}
