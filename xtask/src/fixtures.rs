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
//! - `fixtures/aims/hexapod-18.aim`, `fixtures/aims/snake-60.aim`: the many-joint
//!   robots of `modrob_aim::shapes` (the stacked IK's benchmark and its reference
//!   script `benches/reference/ik_many_pinocchio.sh`).
//!
//! - `fixtures/modules/timor-reference.json` (Liu counts and assembly poses from
//!   Timor-python and Pinocchio), by `benches/reference/timor_modules.py`, where a
//!   scratch Timor venv is at hand (`TIMOR_VENV`, default `/tmp/timorvenv`, built by
//!   `../shared/tools/timor-venv.sh`); without one it is skipped, and said so. The script
//!   is deterministic (its random choices seeded, PYTHONHASHSEED=0, connections
//!   sorted), so `--check` regenerates it into a scratch file and compares bytes.
//!
//! - `fixtures/dynamics/pinocchio-reference.json` (RNEA, CRBA and generalized gravity
//!   of random AIM trees and assemblies from Pinocchio), by
//!   `benches/reference/dynamics_pinocchio.py` over the URDFs of a debug `modrob`
//!   built here, where the scratch venv `benches/reference/.venv` (made by
//!   `benches/reference/venv.sh`; or `PINOCCHIO_VENV`) imports Pinocchio; without
//!   one it is skipped, and said so. The script is seeded: `--check` regenerates it
//!   into a scratch file and compares, where the venv is at hand.
//!
//! - `fixtures/collision/coal-reference.json` (self-collision verdicts of Pinocchio +
//!   coal on 1,000 seeded postures of six robots, with an independent verdict where
//!   coal and modrob differ), by `benches/reference/collide_coal.py`, the same way.
//!
//! The two module databases under
//! `fixtures/modules/` are Timor-python's, copied with their licence; the
//! assemblies `improv-6dof.json` and `primitives-3dof.json` under
//! `fixtures/modules/assemblies/` are cases of that reference file, and
//! `improv-upright.json` is `improv-6dof.json` on an upright base.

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
    let shape = |path: &'static str, what: &str, aim: Result<modrob_aim::Aim, _>| Fixture {
        path,
        content: match aim {
            Ok(a) => format!("# {what}, written by `cargo xtask fixtures`; do not edit.\n{a}\n"),
            Err(e) => panic!("{path}: {e}"),
        },
    };
    vec![
        Fixture {
            path: "fixtures/catalogs/thesis.toml",
            content: format!(
                "# The built-in thesis catalog (modrob_aim::Catalog::thesis), written by `cargo xtask fixtures`; do not edit.\n{}",
                modrob_aim::Catalog::thesis().to_toml()
            ),
        },
        shape(
            "fixtures/aims/hexapod-18.aim",
            "A hexapod of 18 R joints (modrob_aim::shapes::legged(6, 3))",
            modrob_aim::shapes::legged(6, 3),
        ),
        shape(
            "fixtures/aims/snake-60.aim",
            "A snake of 60 R joints (modrob_aim::shapes::snake(60))",
            modrob_aim::shapes::snake(60),
        ),
    ]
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

/// The Pinocchio-derived dynamics reference (relative to the workspace root).
/// A fixture written by a script of the Pinocchio venv, called as
/// `python SCRIPT ROOT OUT MODROB` over a debug `modrob` built here.
struct PinocchioFixture {
    /// Path relative to the workspace root.
    path: &'static str,
    /// The script under `benches/reference/`.
    script: &'static str,
}

const PINOCCHIO_FIXTURES: &[PinocchioFixture] = &[
    PinocchioFixture {
        path: "fixtures/dynamics/pinocchio-reference.json",
        script: "dynamics_pinocchio.py",
    },
    PinocchioFixture {
        path: "fixtures/collision/coal-reference.json",
        script: "collide_coal.py",
    },
];

/// The Python of the Pinocchio venv (`PINOCCHIO_VENV`, default
/// `benches/reference/.venv`) if it imports `pinocchio`.
fn pinocchio_python(root: &Path) -> Option<std::path::PathBuf> {
    let venv = std::env::var_os("PINOCCHIO_VENV")
        .map_or_else(|| root.join("benches/reference/.venv"), Into::into);
    let python = venv.join("bin/python");
    let ok = std::process::Command::new(&python)
        .args(["-c", "import pinocchio"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    ok.then_some(python)
}

/// Builds the debug `modrob` the Pinocchio scripts call; its path.
fn debug_modrob(root: &Path) -> Result<std::path::PathBuf, String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let built = std::process::Command::new(&cargo)
        .args(["build", "-q", "-p", "modrob", "--bin", "modrob"])
        .current_dir(root)
        .status()
        .map_err(|e| format!("cargo build: {e}"))?;
    if !built.success() {
        return Err(format!("cargo build -p modrob failed ({built})"));
    }
    let target =
        std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), Into::into);
    Ok(target.join("debug/modrob"))
}

/// Regenerates `f` into `out`.
fn pinocchio_fixture(
    root: &Path,
    python: &Path,
    modrob: &Path,
    f: &PinocchioFixture,
    out: &Path,
) -> Result<(), String> {
    let status = std::process::Command::new(python)
        .arg(root.join("benches/reference").join(f.script))
        .arg(root)
        .arg(out)
        .arg(modrob)
        .status()
        .map_err(|e| format!("{}: {e}", f.script))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{} failed ({status})", f.script))
    }
}

/// Regenerates or checks every [`PINOCCHIO_FIXTURES`] entry where the Pinocchio venv
/// is at hand (the scripts are seeded: a check regenerates into a scratch file and
/// compares bytes); pushes onto `stale` what a check finds different. `Err` when a
/// script fails.
fn pinocchio_fixtures(root: &Path, check: bool, stale: &mut Vec<String>) -> Result<(), String> {
    let Some(python) = pinocchio_python(root) else {
        for f in PINOCCHIO_FIXTURES {
            println!(
                "xtask fixtures{}: {} skipped (no Pinocchio venv; make one with `bash benches/reference/venv.sh` or set PINOCCHIO_VENV)",
                if check { " --check" } else { "" },
                f.path
            );
        }
        return Ok(());
    };
    let modrob = debug_modrob(root)?;
    for f in PINOCCHIO_FIXTURES {
        let path = root.join(f.path);
        if !check {
            pinocchio_fixture(root, &python, &modrob, f, &path)
                .map_err(|e| format!("{}: {e}", f.path))?;
            println!("wrote {}", f.path);
            continue;
        }
        let scratch = std::env::temp_dir().join(format!(
            "modrob-{}-{}.json",
            f.script.trim_end_matches(".py"),
            std::process::id()
        ));
        pinocchio_fixture(root, &python, &modrob, f, &scratch)
            .map_err(|e| format!("{}: {e}", f.path))?;
        let fresh = std::fs::read_to_string(&scratch).map_err(|e| e.to_string())?;
        let _ = std::fs::remove_file(&scratch);
        match std::fs::read_to_string(&path) {
            Ok(old) if old == fresh => println!("xtask fixtures --check: {} up to date", f.path),
            Ok(_) => stale.push(format!(
                "{} differs from what {} computes",
                f.path, f.script
            )),
            Err(e) => stale.push(format!("{}: {e}", f.path)),
        }
    }
    Ok(())
}

/// Writes every generated fixture (or, with `check`, compares it with what is committed).
pub fn run(root: &Path, check: bool) -> ExitCode {
    let mut stale = Vec::new();
    if let Err(e) = pinocchio_fixtures(root, check, &mut stale) {
        eprintln!("xtask fixtures: {e}");
        return ExitCode::FAILURE;
    }
    // the Timor-derived reference numbers, where Timor-python is at hand: the
    // script is deterministic (seeded, PYTHONHASHSEED=0, sorted connections), so a
    // regenerated file equals the committed one byte for byte
    let target = if check {
        std::env::temp_dir().join(format!(
            "modrob-timor-reference-{}.json",
            std::process::id()
        ))
    } else {
        root.join(TIMOR_FIXTURE)
    };
    match timor_fixture(root, &target) {
        Ok(false) => println!(
            "xtask fixtures{}: {TIMOR_FIXTURE} skipped (no Timor venv; build one with ../shared/tools/timor-venv.sh or set TIMOR_VENV)",
            if check { " --check" } else { "" }
        ),
        Ok(true) if check => {
            let fresh = std::fs::read(&target);
            let _ = std::fs::remove_file(&target);
            match (fresh, std::fs::read(root.join(TIMOR_FIXTURE))) {
                (Ok(a), Ok(b)) if a == b => {
                    println!("xtask fixtures --check: {TIMOR_FIXTURE} regenerated by Timor-python: the same")
                }
                (Ok(_), Ok(_)) => stale.push(format!(
                    "{TIMOR_FIXTURE} differs from what benches/reference/timor_modules.py writes"
                )),
                (Err(e), _) | (_, Err(e)) => stale.push(format!("{TIMOR_FIXTURE}: {e}")),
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
