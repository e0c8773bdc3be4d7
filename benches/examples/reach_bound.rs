//! The exhaustive ACEF over all 4802 distinct 5-DOF configurations of Table 4.3 ×
//! the 6 points of Table 6.2 (Example 6.6's task), with the NIK workspace check
//! (6.4.1) alone (`prune = false`, `reach_bound = false`: the thesis' ACEF), with
//! the default pruning of Ψ (`modrob_task::acef::WorkspaceCheck::prune`: the reach
//! bound's cheap tests before the NIK, its branch and bound after a failed first
//! start) and with the reach bound's full budget before the NIK (`reach_bound =
//! true`): the times, how Ψ was decided, and a check that every configuration's Ψ
//! (Def. 6.5) is the same, bit for bit, in every mode.
//!
//! Run: `cargo run --release -p modrob-benches --example reach_bound [DOF] [--no-full]`
//! (default 5; `--no-full` leaves out the slow full-budget mode).

use modrob_aim::Catalog;
use modrob_task::acef::{Acef, PsiTrace, WorkspaceCheck};
use modrob_task::preference::Preference;
use modrob_task::search::exhaustive_all;
use modrob_task::space::{Problem, Structure};
use modrob_task::task::{Criterion, TaskSpec};
use std::collections::BTreeMap;
use std::time::Instant;

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let full = !args.iter().any(|a| a == "--no-full");
    let dof: usize = args
        .iter()
        .find(|a| !a.starts_with("--"))
        .map_or(Ok(5), |s| s.parse())
        .map_err(|e| format!("DOF: {e}"))?;
    let catalog = Catalog::thesis();
    let mut modes = vec![
        ("NIK alone", false, false),
        ("pruned (default)", true, false),
    ];
    if full {
        modes.push(("reach bound before the NIK", false, true));
    }
    let mut results = Vec::new();
    for (name, prune, reach_bound) in modes {
        let check = WorkspaceCheck {
            prune,
            reach_bound,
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
        let mut traces: BTreeMap<String, usize> = BTreeMap::new();
        for c in problem.configurations() {
            let aim = problem.aim(&c).map_err(|e| e.to_string())?;
            let (_, trace) = problem.acef().psi_traced(&aim).map_err(|e| e.to_string())?;
            let key = match trace {
                PsiTrace::Unpreferred => "Φ = 0",
                PsiTrace::Reached => "all points reached",
                PsiTrace::Proved {
                    after_first_start: false,
                } => "proved out of reach before the NIK",
                PsiTrace::Proved {
                    after_first_start: true,
                } => "proved out of reach after the NIK's first start",
                PsiTrace::Missed => "missed by the NIK",
            };
            *traces.entry(key.into()).or_default() += 1;
        }
        println!(
            "{dof}-DOF, {name}: {} configurations, {} with Ψ > 0, exhaustive ACEF {seconds:.3} s; {traces:?}",
            all.len(),
            all.iter().filter(|x| x.1 > 0.0).count()
        );
        results.push(all);
    }
    for r in &results[1..] {
        let same = r.len() == results[0].len()
            && r.iter()
                .zip(&results[0])
                .all(|(a, b)| a.0 == b.0 && a.1.to_bits() == b.1.to_bits());
        if !same {
            return Err("Ψ differs between the modes".into());
        }
    }
    println!(
        "every configuration's Ψ is the same, bit for bit, in all {} modes",
        results.len()
    );
    Ok(())
}
