//! `cargo xtask`: modrob's task runner.
//!
//! - `cargo xtask thesis` regenerates `docs/thesis/` from what the code computes,
//!   each reproduced table beside the value the seed prints, misprints marked.
//! - `cargo xtask thesis --check` regenerates in memory and exits non-zero when a
//!   committed page differs from what the code computes now.
//! - `cargo xtask fixtures [--check]` does the same for the generated files under
//!   `fixtures/` ([`fixtures`]).
//! - `cargo xtask bench [--quick] [--side-by-side] [AREA...]` runs the benchmarks and
//!   writes the tables of `docs/benchmarks.md` ([`mod@bench`]).

mod bench;
mod fixtures;
mod thesis;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

const USAGE: &str = "usage: cargo xtask thesis [--check]
       cargo xtask fixtures [--check]
       cargo xtask bench [--quick] [--side-by-side] [AREA...]";

/// Reads the single optional `--check` flag of `thesis` and `fixtures`.
fn check_flag(task: &str, rest: &[String]) -> Result<bool, ExitCode> {
    match rest {
        [] => Ok(false),
        [flag] if flag == "--check" => Ok(true),
        [other, ..] => {
            let what = if other.starts_with('-') {
                "flag"
            } else {
                "argument"
            };
            eprintln!("xtask {task}: unknown {what} `{other}`\n{USAGE}");
            Err(ExitCode::from(2))
        }
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("thesis") => match check_flag("thesis", &args[1..]) {
            Ok(check) => thesis::run(&workspace_root(), check),
            Err(code) => code,
        },
        Some("fixtures") => match check_flag("fixtures", &args[1..]) {
            Ok(check) => fixtures::run(&workspace_root(), check),
            Err(code) => code,
        },
        Some("bench") => bench::run(&workspace_root(), &args[1..]),
        Some("help" | "--help" | "-h") => {
            println!("{USAGE}\n\n{}", bench::USAGE);
            ExitCode::SUCCESS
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
