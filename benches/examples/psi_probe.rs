//! The exhaustive ACEF over all distinct configurations of Table 4.3 at one DOF
//! (different-ends) × the 6 points of Table 6.2, once, with one workspace check:
//! the time, and every configuration's Ψ as the bits of its `f64` (one a line, in
//! the order of the space) written to a file, so that two builds can be compared
//! (`cmp old.txt new.txt`: the same Ψ, bit for bit).
//!
//! Run: `cargo run --release -p modrob-benches --example psi_probe [DOF] [first|best|worst] [decided|thesis-cap] [OUT]`
//! (default 5, best, decided, `psi.txt`).

use modrob_aim::Catalog;
use modrob_task::acef::{Acef, Branch, CheckMode, WorkspaceCheck};
use modrob_task::preference::Preference;
use modrob_task::search::exhaustive_all;
use modrob_task::space::{Problem, Structure};
use modrob_task::task::{Criterion, TaskSpec};
use std::fmt::Write as _;
use std::time::Instant;

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let dof: usize = args
        .first()
        .map_or(Ok(5), |s| s.parse())
        .map_err(|e| format!("DOF: {e}"))?;
    let branch =
        Branch::parse(args.get(1).map_or("best", String::as_str)).map_err(|e| e.to_string())?;
    let mode = CheckMode::parse(args.get(2).map_or("decided", String::as_str))
        .map_err(|e| e.to_string())?;
    let out = args.get(3).map_or("psi.txt", String::as_str);
    let catalog = Catalog::thesis();
    let check = WorkspaceCheck {
        branch,
        mode,
        ..WorkspaceCheck::default()
    };
    let acef = Acef::new(
        &catalog,
        TaskSpec::table_6_2(),
        Criterion::Manipulability,
        Preference::builtin(&["different-ends"]).map_err(|e| e.to_string())?,
        check,
    )
    .map_err(|e| e.to_string())?;
    let problem = Problem::new(acef, &Structure::serial_r(dof)).map_err(|e| e.to_string())?;
    let t = Instant::now();
    let all = exhaustive_all(&problem).map_err(|e| e.to_string())?;
    let seconds = t.elapsed().as_secs_f64();
    let mut text = String::new();
    for (_, psi) in &all {
        let _ = writeln!(text, "{:016x}", psi.to_bits());
    }
    std::fs::write(out, text).map_err(|e| format!("{out}: {e}"))?;
    println!(
        "{dof}-DOF, {}, branch {}: {} configurations, {} with Ψ > 0, {seconds:.3} s; {} evaluations undecided; Ψ bits in {out}",
        mode.name(),
        branch.name(),
        all.len(),
        all.iter().filter(|x| x.1 > 0.0).count(),
        problem.acef().undecided_evaluations(),
    );
    Ok(())
}
