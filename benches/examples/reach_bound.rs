//! The exhaustive ACEF over all 4802 distinct 5-DOF configurations of Table 4.3 ×
//! the 6 points of Table 6.2 (Example 6.6's task), with the NIK workspace check
//! (6.4.1) alone and with the reach bound ruling points out first
//! (`modrob_task::reach`): the times, how many configurations the bound rules out,
//! and a check that every configuration's Ψ (Def. 6.5) is the same both ways.
//!
//! Run: `cargo run --release -p modrob-benches --example reach_bound [DOF]` (default 5).

use modrob_aim::Catalog;
use modrob_task::acef::{Acef, WorkspaceCheck};
use modrob_task::preference::Preference;
use modrob_task::search::exhaustive_all;
use modrob_task::space::{Problem, Structure};
use modrob_task::task::{Criterion, TaskSpec};
use std::time::Instant;

fn main() -> Result<(), String> {
    let dof: usize = std::env::args()
        .nth(1)
        .map_or(Ok(5), |s| s.parse())
        .map_err(|e| format!("DOF: {e}"))?;
    let catalog = Catalog::thesis();
    let mut results = Vec::new();
    for reach_bound in [false, true] {
        let check = WorkspaceCheck {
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
        let ruled_out = if reach_bound {
            let mut n = 0;
            for c in problem.configurations() {
                let aim = problem.aim(&c).map_err(|e| e.to_string())?;
                let e = problem.acef().evaluate(&aim).map_err(|e| e.to_string())?;
                n += usize::from(e.points.iter().any(|p| p.ruled_out));
            }
            format!(", {n} configurations ruled out by the bound")
        } else {
            String::new()
        };
        println!(
            "{dof}-DOF, reach bound {reach_bound}: {} configurations, {} with Ψ > 0, exhaustive ACEF {seconds:.3} s{ruled_out}",
            all.len(),
            all.iter().filter(|x| x.1 > 0.0).count()
        );
        results.push(all);
    }
    if results[0] != results[1] {
        return Err("Ψ differs with and without the reach bound".into());
    }
    println!("every configuration's Ψ is the same with and without the reach bound");
    Ok(())
}
