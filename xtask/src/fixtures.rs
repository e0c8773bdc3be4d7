//! `cargo xtask fixtures [--check]`: regenerates every generated file under
//! `fixtures/` from its one source of truth in code, so that no generated fixture is
//! edited by hand; `--check` writes nothing and fails naming each stale file.
//!
//! Generated fixtures (everything else under `fixtures/` is typed from the seeds or
//! written by hand, and says so in its own header or `source` field):
//!
//! - `fixtures/catalogs/thesis.toml`: the built-in thesis catalog,
//!   `modrob_aim::Catalog::thesis().to_toml()`.
//!
//! Not generated here: `fixtures/modules/timor-reference.json` (Liu counts and
//! assembly poses from Timor-python and Pinocchio) is written by
//! `bash benches/reference/timor_modules.sh` in a scratch Timor venv, which CI does
//! not have; its `source` field names the command. The two module databases under
//! `fixtures/modules/` are Timor-python's, copied with their licence, and the two
//! assemblies under `fixtures/modules/assemblies/` are cases of that reference file.

use std::path::Path;
use std::process::ExitCode;

/// A generated file under `fixtures/`.
pub struct Fixture {
    /// Path relative to the workspace root.
    pub path: &'static str,
    /// Full content.
    pub content: String,
}

/// Every generated fixture.
pub fn all() -> Vec<Fixture> {
    vec![Fixture {
        path: "fixtures/catalogs/thesis.toml",
        content: format!(
            "# The built-in thesis catalog (modrob_aim::Catalog::thesis), written by `cargo xtask fixtures`; do not edit.\n{}",
            modrob_aim::Catalog::thesis().to_toml()
        ),
    }]
}

/// Writes every generated fixture (or, with `check`, compares it with what is committed).
pub fn run(root: &Path, check: bool) -> ExitCode {
    let mut stale = Vec::new();
    for f in all() {
        let path = root.join(f.path);
        if check {
            match std::fs::read_to_string(&path) {
                Ok(old) if old == f.content => {}
                Ok(_) => stale.push(format!("{} differs from what the code generates", f.path)),
                Err(e) => stale.push(format!("{}: {e}", f.path)),
            }
            continue;
        }
        let written = path
            .parent()
            .map_or(Ok(()), std::fs::create_dir_all)
            .and_then(|_| std::fs::write(&path, &f.content));
        if let Err(e) = written {
            eprintln!("xtask fixtures: cannot write {}: {e}", f.path);
            return ExitCode::FAILURE;
        }
        println!("wrote {}", f.path);
    }
    if stale.is_empty() {
        if check {
            println!(
                "xtask fixtures --check: {} generated fixtures up to date",
                all().len()
            );
        }
        return ExitCode::SUCCESS;
    }
    for s in &stale {
        eprintln!("xtask fixtures --check: {s}");
    }
    eprintln!("run `cargo xtask fixtures` and commit fixtures/");
    ExitCode::FAILURE
}
