//! Every configuration's ACEF in one file, so that two builds can be compared
//! point by point: the exhaustive ACEF (Def. 6.5) over the distinct `DOF`-DOF
//! serial R robots of Table 4.3 (the `different-ends` MAP) at the points of Table
//! 6.2 or 6.3, the workspace check's defaults (decided, best branch) or the branch
//! named; `RULES` (comma-separated built-in MAP rules) in place of `different-ends`. One line per configuration in the order of the space: its index, Ψ from
//! `Acef::psi` (the search's value) and the TEC μ_i of every task point from
//! `Acef::evaluate` (0 where not reached), each printed exactly (`{:e}`, the
//! shortest text that reads back to the same `f64`). `time` alone runs only the
//! exhaustive search (`exhaustive_all`, the work of the `task_optimal` bench) and
//! prints its wall time, for CPU-time measurements (`perf stat`, `RAYON_NUM_THREADS=1`).
//!
//! `compare OLD NEW` reads two such files and prints how many point TECs and Ψ
//! differ by more than 5e-5, the largest changes up and down, and Ψ* with the least
//! configuration within `FITNESS_EQUAL` of it (the exhaustive search's tie-break).
//!
//! Run: `cargo run --release -p modrob-benches --example acef_dump DOF 6.2|6.3 [best|worst|first] [OUT|time] [RULES]`
//! or `... --example acef_dump compare OLD NEW`.

use modrob_aim::Catalog;
use modrob_task::acef::{Acef, Branch, WorkspaceCheck};
use modrob_task::preference::Preference;
use modrob_task::search::exhaustive_all;
use modrob_task::space::{Problem, Structure};
use modrob_task::task::{Criterion, TaskSpec};
use std::fmt::Write as _;
use std::time::Instant;

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("compare") {
        return match (args.get(1), args.get(2)) {
            (Some(a), Some(b)) => compare(a, b),
            _ => Err("usage: acef_dump compare OLD NEW".into()),
        };
    }
    let usage = "usage: acef_dump DOF 6.2|6.3 [best|worst|first] [OUT|time] [RULES]";
    let dof: usize = args
        .first()
        .ok_or(usage)?
        .parse()
        .map_err(|e| format!("DOF: {e}"))?;
    let task = match args.get(1).map(String::as_str) {
        Some("6.2") => TaskSpec::table_6_2(),
        Some("6.3") => TaskSpec::table_6_3(),
        _ => return Err(usage.into()),
    };
    let branch =
        Branch::parse(args.get(2).map_or("best", String::as_str)).map_err(|e| e.to_string())?;
    let out = args.get(3).map_or("time", String::as_str);
    let rules: Vec<&str> = args
        .get(4)
        .map_or("different-ends", String::as_str)
        .split(',')
        .collect();
    let catalog = Catalog::thesis();
    let check = WorkspaceCheck {
        branch,
        ..WorkspaceCheck::default()
    };
    let acef = Acef::new(
        &catalog,
        task,
        Criterion::Manipulability,
        Preference::builtin(&rules).map_err(|e| e.to_string())?,
        check,
    )
    .map_err(|e| e.to_string())?;
    let problem = Problem::new(acef, &Structure::serial_r(dof)).map_err(|e| e.to_string())?;
    let t = Instant::now();
    let all = exhaustive_all(&problem).map_err(|e| e.to_string())?;
    println!(
        "{dof}-DOF, branch {}: {} configurations, exhaustive ACEF {:.3} s",
        branch.name(),
        all.len(),
        t.elapsed().as_secs_f64()
    );
    if out == "time" {
        return Ok(());
    }
    let mut text = String::new();
    for (k, (cfg, psi)) in all.iter().enumerate() {
        let aim = problem.aim(cfg).map_err(|e| e.to_string())?;
        let e = problem.acef().evaluate(&aim).map_err(|e| e.to_string())?;
        let _ = write!(text, "{k} {psi:e}");
        for p in &e.points {
            let _ = write!(text, " {:e}", p.value);
        }
        text.push('\n');
    }
    std::fs::write(out, text).map_err(|e| format!("{out}: {e}"))?;
    println!("Ψ and every point's TEC in {out}");
    Ok(())
}

/// One dump: per configuration, Ψ and the TEC of every point.
fn read_dump(path: &str) -> Result<Vec<(f64, Vec<f64>)>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    text.lines()
        .enumerate()
        .map(|(k, line)| {
            let v: Vec<f64> = line
                .split_whitespace()
                .skip(1)
                .map(str::parse)
                .collect::<Result<_, _>>()
                .map_err(|e| format!("{path} line {}: {e}", k + 1))?;
            match v.split_first() {
                Some((psi, tecs)) => Ok((*psi, tecs.to_vec())),
                None => Err(format!("{path} line {}: no Ψ", k + 1)),
            }
        })
        .collect()
}

/// The changes beyond 5e-5 between two dumps of the same space.
fn compare(old: &str, new: &str) -> Result<(), String> {
    const BEYOND: f64 = 5e-5;
    let (a, b) = (read_dump(old)?, read_dump(new)?);
    if a.len() != b.len() {
        return Err(format!(
            "{} configurations in {old}, {} in {new}",
            a.len(),
            b.len()
        ));
    }
    // (change, configuration, point (0 for Ψ), old, new)
    let mut points: Vec<(f64, usize, usize, f64, f64)> = Vec::new();
    let mut psis = Vec::new();
    for (k, ((pa, ta), (pb, tb))) in a.iter().zip(&b).enumerate() {
        if (pa - pb).abs() > BEYOND {
            psis.push((pb - pa, k, 0, *pa, *pb));
        }
        for (i, (x, y)) in ta.iter().zip(tb).enumerate() {
            if (x - y).abs() > BEYOND {
                points.push((y - x, k, i + 1, *x, *y));
            }
        }
    }
    let reached = a
        .iter()
        .flat_map(|r| r.1.iter())
        .filter(|&&x| x > 0.0)
        .count();
    for (name, list) in [("point TECs", &mut points), ("Ψ", &mut psis)] {
        list.sort_by(|x, y| x.0.total_cmp(&y.0));
        let up = list.iter().filter(|x| x.0 > 0.0).count();
        println!(
            "{name} changed by more than {BEYOND}: {} ({up} up, {} down)",
            list.len(),
            list.len() - up
        );
        let show = |x: &(f64, usize, usize, f64, f64)| {
            let at = if x.2 > 0 {
                format!(" point {}", x.2)
            } else {
                String::new()
            };
            format!("configuration {}{at}: {:.6} -> {:.6}", x.1, x.3, x.4)
        };
        let down: Vec<String> = list
            .iter()
            .take(3)
            .filter(|x| x.0 < 0.0)
            .map(show)
            .collect();
        let up: Vec<String> = list
            .iter()
            .rev()
            .take(3)
            .filter(|x| x.0 > 0.0)
            .map(show)
            .collect();
        println!("  largest down: {}", down.join("; "));
        println!("  largest up: {}", up.join("; "));
    }
    println!(
        "{} configurations, {} points reached in {old}",
        a.len(),
        reached
    );
    for (path, d) in [(old, &a), (new, &b)] {
        let best = d.iter().map(|x| x.0).fold(0.0, f64::max);
        let tol = modrob_task::tolerance::FITNESS_EQUAL * best.abs().max(1.0);
        let k = d.iter().position(|x| best - x.0 <= tol).unwrap_or(0);
        println!("{path}: Ψ* {best:.6}, the least configuration within FITNESS_EQUAL: {k}");
    }
    Ok(())
}
