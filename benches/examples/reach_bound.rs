//! The exhaustive ACEF over all distinct 5-DOF configurations of Table 4.3 (4802)
//! × the 6 points of Table 6.2 (Example 6.6's task), with the decided workspace
//! check (6.4.1) and the best IK branch (the defaults), with and without the reach
//! bound (`WorkspaceCheck::prune`): the times, how every task point was decided
//! (reached, proved unreachable, undecided), and a check that every
//! configuration's Ψ (Def. 6.5) is the same, bit for bit, with and without the
//! bound. With `OUT`, every configuration's Ψ is also written to that file as the
//! bits of its `f64` (one a line, in the order of the space), so that two builds
//! can be compared (`cmp old.txt new.txt`: the same Ψ, bit for bit).
//!
//! Run: `cargo run --release -p modrob-benches --example reach_bound [DOF] [first|best|worst] [decided|thesis-cap] [OUT]`
//! (default 5, best, decided, no file).

use modrob_aim::Catalog;
use modrob_task::acef::{Acef, Branch, CheckMode, WorkspaceCheck};
use modrob_task::preference::Preference;
use modrob_task::search::exhaustive_all;
use modrob_task::space::{Problem, Structure};
use modrob_task::task::{Criterion, TaskSpec};
use std::collections::BTreeMap;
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
    let out = args.get(3);
    let catalog = Catalog::thesis();
    let mut results = Vec::new();
    for (name, prune) in [("reach bound (default)", true), ("NIK alone", false)] {
        let check = WorkspaceCheck {
            prune,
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
        let mut statuses: BTreeMap<&str, usize> = BTreeMap::new();
        if prune {
            for c in problem.configurations() {
                let aim = problem.aim(&c).map_err(|e| e.to_string())?;
                let e = problem.acef().evaluate(&aim).map_err(|e| e.to_string())?;
                for p in &e.points {
                    *statuses.entry(p.status.name()).or_default() += 1;
                }
            }
        }
        println!(
            "{dof}-DOF, {}, branch {}, {name}: {} configurations, {} with Ψ > 0, exhaustive ACEF {seconds:.3} s; {} evaluations undecided; points (every point of every configuration): {statuses:?}",
            mode.name(),
            branch.name(),
            all.len(),
            all.iter().filter(|x| x.1 > 0.0).count(),
            problem.acef().undecided_evaluations(),
        );
        if let (Some(out), true) = (out, prune) {
            let mut text = String::new();
            for (_, psi) in &all {
                let _ = writeln!(text, "{:016x}", psi.to_bits());
            }
            std::fs::write(out, text).map_err(|e| format!("{out}: {e}"))?;
            println!("Ψ bits in {out}");
        }
        results.push(all);
    }
    let same = results[0].len() == results[1].len()
        && results[0]
            .iter()
            .zip(&results[1])
            .all(|(a, b)| a.0 == b.0 && a.1.to_bits() == b.1.to_bits());
    if !same {
        return Err("Ψ differs with and without the reach bound".into());
    }
    println!("every configuration's Ψ is the same, bit for bit, with and without the reach bound");
    Ok(())
}
