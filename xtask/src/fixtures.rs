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
//! - `fixtures/modules/timor-reference.json` (Liu counts and assembly poses from
//!   Timor-python and Pinocchio), by `benches/reference/timor_modules.py`, where a
//!   scratch Timor venv is at hand (`TIMOR_VENV`, default `/tmp/timorvenv`, built by
//!   `../shared/tools/timor-venv.sh`); without one (CI) it is skipped, and said so.
//!
//! The two module databases under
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

/// The Timor-derived reference fixture (relative to the workspace root).
const TIMOR_FIXTURE: &str = "fixtures/modules/timor-reference.json";

/// The Python of a scratch Timor venv (`TIMOR_VENV`, default `/tmp/timorvenv`) that
/// imports `timor`, if there is one.
fn timor_python() -> Option<std::path::PathBuf> {
    let venv = std::env::var_os("TIMOR_VENV").unwrap_or_else(|| "/tmp/timorvenv".into());
    let python = Path::new(&venv).join("bin/python");
    let ok = std::process::Command::new(&python)
        .args(["-c", "import timor"])
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    ok.then_some(python)
}

/// Regenerates [`TIMOR_FIXTURE`] with Timor-python into `out`; `Ok(false)` when no
/// Timor venv is at hand.
fn timor_fixture(root: &Path, out: &Path) -> Result<bool, String> {
    let Some(python) = timor_python() else {
        return Ok(false);
    };
    let status = std::process::Command::new(python)
        .arg(root.join("benches/reference/timor_modules.py"))
        .arg(root)
        .arg(out)
        .status()
        .map_err(|e| format!("timor_modules.py: {e}"))?;
    if status.success() {
        Ok(true)
    } else {
        Err(format!("timor_modules.py failed ({status})"))
    }
}

/// Writes every generated fixture (or, with `check`, compares it with what is committed).
pub fn run(root: &Path, check: bool) -> ExitCode {
    let mut stale = Vec::new();
    // the Timor-derived reference numbers, where Timor-python is at hand
    let committed = root.join(TIMOR_FIXTURE);
    let target = if check {
        std::env::temp_dir().join(format!(
            "modrob-timor-reference-{}.json",
            std::process::id()
        ))
    } else {
        committed.clone()
    };
    match timor_fixture(root, &target) {
        Ok(false) => println!(
            "xtask fixtures: {TIMOR_FIXTURE} skipped (no Timor venv; build one with ../shared/tools/timor-venv.sh or set TIMOR_VENV)"
        ),
        Ok(true) if check => {
            let same = std::fs::read(&target).ok() == std::fs::read(&committed).ok();
            let _ = std::fs::remove_file(&target);
            if same {
                println!("xtask fixtures --check: {TIMOR_FIXTURE} up to date (Timor-python)");
            } else {
                stale.push(format!("{TIMOR_FIXTURE} differs from what Timor-python computes"));
            }
        }
        Ok(true) => println!("wrote {TIMOR_FIXTURE}"),
        Err(e) => {
            eprintln!("xtask fixtures: {TIMOR_FIXTURE}: {e}");
            return ExitCode::FAILURE;
        }
    }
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
