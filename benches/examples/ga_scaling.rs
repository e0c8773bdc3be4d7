//! Evaluations the thesis' GA (6.5.2) needs to reach the exhaustive optimum, against
//! the size of the space: fixed-base serial R robots of prisms at the six points of
//! Table 6.2 (Example 6.6), in the spaces of Table 4.3 (`different-ends`: 98, 686
//! and 4802 distinct configurations at 3, 4 and 5 DOF) and Example 6.6's own
//! (`different-ends` + `no-collinear`: 72). For each space: the exhaustive optimum
//! Ψ* (Def. 6.5), then the GA with the thesis' operators (population 6, P_cross 0.6,
//! P_mutate 0.1) over many seeds, run until the best Ψ evaluated equals Ψ* or a
//! generation cap; the table gives the success rate and the median number of
//! distinct ACEF evaluations (and generations) to reach Ψ*.
//!
//! Run: `cargo run --release -p modrob-benches --example ga_scaling [SEEDS] [MAX_GENERATIONS]`
//! (defaults 100 and 300).

use modrob_aim::Catalog;
use modrob_task::acef::{Acef, WorkspaceCheck};
use modrob_task::preference::Preference;
use modrob_task::search::{exhaustive_all, same_fitness, Ga, GaParams, Progress, Search};
use modrob_task::space::{Problem, Structure};
use modrob_task::task::{Criterion, TaskSpec};
use std::sync::Mutex;
use std::time::Instant;

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    }
}

fn main() -> Result<(), String> {
    let mut args = std::env::args().skip(1);
    let seeds: u64 = args
        .next()
        .map_or(Ok(100), |s| s.parse())
        .map_err(|e| format!("SEEDS: {e}"))?;
    let max_gen: usize = args
        .next()
        .map_or(Ok(300), |s| s.parse())
        .map_err(|e| format!("MAX_GENERATIONS: {e}"))?;
    let catalog = Catalog::thesis();
    let spaces: [(&str, usize, &[&str]); 4] = [
        (
            "3-DOF, Example 6.6 (MAP prunes)",
            3,
            &["different-ends", "no-collinear"],
        ),
        ("3-DOF, Table 4.3", 3, &["different-ends"]),
        ("4-DOF, Table 4.3", 4, &["different-ends"]),
        ("5-DOF, Table 4.3", 5, &["different-ends"]),
    ];
    println!("GA (population 6, P_cross 0.6, P_mutate 0.1) to the exhaustive optimum on Table 6.2; {seeds} seeds, at most {max_gen} generations\n");
    println!("| space | configurations | string bits | exhaustive Ψ* | exhaustive time | GA reached Ψ* | median evaluations | median generations | evaluations / space |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for (label, dof, rules) in spaces {
        let acef = Acef::new(
            &catalog,
            TaskSpec::table_6_2(),
            Criterion::Manipulability,
            Preference::builtin(rules).map_err(|e| e.to_string())?,
            WorkspaceCheck::default(),
        )
        .map_err(|e| e.to_string())?;
        let mut problem =
            Problem::new(acef, &Structure::serial_r(dof)).map_err(|e| e.to_string())?;
        let t = Instant::now();
        let all = exhaustive_all(&problem).map_err(|e| e.to_string())?;
        let seconds = t.elapsed().as_secs_f64();
        let optimum = all.iter().map(|x| x.1).fold(0.0, f64::max);
        let size = all.len();
        problem.remember(all);
        let (mut evals, mut gens) = (Vec::new(), Vec::new());
        for seed in 0..seeds {
            let hit: Mutex<Option<(u64, u64)>> = Mutex::new(None);
            let watch = |p: Progress| {
                if let Ok(mut h) = hit.lock() {
                    if h.is_none() && same_fitness(p.best, optimum) {
                        *h = Some((p.evaluations, p.done - 1));
                    }
                }
            };
            let ga = Ga(GaParams {
                generations: max_gen,
                ..GaParams::example_6_6(seed)
            });
            ga.run_observed(&problem, &watch)
                .map_err(|e| e.to_string())?;
            if let Some((e, g)) = hit.into_inner().map_err(|e| e.to_string())? {
                evals.push(e as f64);
                gens.push(g as f64);
            }
        }
        let reached = evals.len();
        let me = median(&mut evals);
        println!(
            "| {label} | {size} | {} | {optimum:.4} | {seconds:.2} s | {reached}/{seeds} | {me:.0} | {:.0} | {:.1}% |",
            problem.string_length(),
            median(&mut gens),
            100.0 * me / size as f64
        );
    }
    Ok(())
}
