//! Timed stacked IK (5.3, `solve_ik_many`) of the two many-joint robots of
//! `modrob_aim::shapes` — the 18-DOF hexapod's six foot positions at once and the
//! 60-DOF snake's end-link pose — for the side-by-side run against Pinocchio's
//! Jacobians with a numpy least-squares step (`benches/reference/ik_many_pinocchio.sh`,
//! which calls this in the same script run and hands the targets written here to
//! Pinocchio).
//!
//! Targets: forward kinematics at `CASES` seeded random postures (half the joint
//! ranges); every solve starts from the zero posture with no restart, tolerance
//! `1e-6`. Measured: the median over `ROUNDS` rounds of the mean wall time per solve,
//! the iterations per solve, and so the time per iteration (one forward kinematics,
//! the stacked Jacobian, one factorisation of its blocks and a solve).
//!
//! Run: `cargo run --release -p modrob-benches --example ik_many_side_by_side [-- OUT.json]`.
//! Prints (and writes to OUT.json) one JSON object.

use modrob_aim::{shapes, Catalog};
use modrob_benches::kin::samples;
use modrob_kinematics::{forward_kinematics, solve_ik_many, Data, IkOptions, IkTarget, Model};
use std::hint::black_box;

const ROUNDS: usize = 5;
const CASES: usize = 50;

/// One robot's run: its targets (per case, per end link) and its figures.
fn run_robot(
    name: &str,
    model: &Model,
    ends: &[usize],
    pose: bool,
) -> Result<serde_json::Value, String> {
    let mut data = Data::new(model);
    let ranges: Vec<(f64, f64)> = model
        .variable_ranges()
        .iter()
        .map(|&(lo, hi)| (0.5 * lo, 0.5 * hi))
        .collect();
    let mut cases = Vec::new();
    for q in samples(&ranges, CASES, 3) {
        forward_kinematics(model, &mut data, &q).map_err(|e| e.to_string())?;
        let t: Vec<(usize, IkTarget)> = ends
            .iter()
            .map(|&e| {
                let g = data.poses[e];
                (
                    e,
                    if pose {
                        IkTarget::Pose(g)
                    } else {
                        IkTarget::Position(g.translation.vector)
                    },
                )
            })
            .collect();
        cases.push(t);
    }
    let options = IkOptions {
        restarts: 0,
        ..IkOptions::default()
    };
    let zero = vec![0.0; model.dof()];
    let (mut iterations, mut converged) = (0usize, 0usize);
    for t in &cases {
        let s =
            solve_ik_many(model, &mut data, t, Some(&zero), &options).map_err(|e| e.to_string())?;
        iterations += s.iterations;
        converged += usize::from(s.converged);
    }
    let ns = modrob_benches::kin::median_ns(ROUNDS, cases.len(), |i| {
        let s = solve_ik_many(
            model,
            &mut data,
            black_box(&cases[i]),
            Some(&zero),
            &options,
        );
        black_box(s.map(|s| s.residual).unwrap_or(0.0));
    });
    let mean_it = iterations as f64 / cases.len() as f64;
    let targets: Vec<Vec<serde_json::Value>> = cases
        .iter()
        .map(|t| {
            t.iter()
                .map(|(e, target)| match target {
                    IkTarget::Position(p) => serde_json::json!({"link": e + 1, "position": [p.x, p.y, p.z]}),
                    IkTarget::Pose(g) => serde_json::json!({"link": e + 1, "pose": modrob_kinematics::se3::homogeneous_rows(g)}),
                })
                .collect()
        })
        .collect();
    Ok(serde_json::json!({
        "robot": name,
        "dof": model.dof(),
        "end_links": ends.iter().map(|e| e + 1).collect::<Vec<_>>(),
        "cases": cases.len(),
        "converged": converged,
        "iterations_per_solve": mean_it,
        "ns_per_solve": ns,
        "ns_per_iteration": ns / mean_it.max(1.0),
        "targets": targets,
    }))
}

fn run() -> Result<(), String> {
    let catalog = Catalog::thesis();
    let hexapod = Model::new(
        &shapes::legged(6, 3).map_err(|e| e.to_string())?,
        &catalog,
        0,
    )
    .map_err(|e| e.to_string())?;
    let snake = Model::new(&shapes::snake(60).map_err(|e| e.to_string())?, &catalog, 0)
        .map_err(|e| e.to_string())?;
    let robots = vec![
        run_robot(
            "fixtures/aims/hexapod-18.aim",
            &hexapod,
            &hexapod.end_links(),
            false,
        )?,
        run_robot("fixtures/aims/snake-60.aim", &snake, &[60], true)?,
    ];
    let out = serde_json::json!({"tolerance": IkOptions::default().tolerance, "robots": robots});
    let text = serde_json::to_string(&out).map_err(|e| e.to_string())?;
    if let Some(path) = std::env::args().nth(1) {
        std::fs::write(&path, &text).map_err(|e| format!("{path}: {e}"))?;
    }
    for r in &robots {
        println!(
            "{}: {} DOF, {}/{} converged, {:.1} iterations, {:.1} µs per solve, {:.2} µs per iteration",
            r["robot"].as_str().unwrap_or(""),
            r["dof"],
            r["converged"],
            r["cases"],
            r["iterations_per_solve"].as_f64().unwrap_or(0.0),
            r["ns_per_solve"].as_f64().unwrap_or(0.0) / 1e3,
            r["ns_per_iteration"].as_f64().unwrap_or(0.0) / 1e3
        );
    }
    Ok(())
}

fn main() {
    if let Err(e) = run() {
        eprintln!("ik_many_side_by_side: {e}");
        std::process::exit(1);
    }
}
