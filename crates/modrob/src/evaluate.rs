//! `modrob evaluate --aim FILE [--task FILE]`: one configuration's ACEF (Def. 6.5)
//! in detail — Φ (6.3), μ (6.1), Ψ, and at every task point whether it is reached,
//! the TEC of every IK branch found and the posture of the chosen one.

use crate::common::{emit, print_json, read_input, CommonArgs};
use modrob_aim::Aim;
use modrob_task::acef::PointStatus;
use modrob_task::spec::TaskFile;
use serde_json::json;
use std::path::PathBuf;

/// Arguments of `modrob evaluate`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// AIM in the thesis' text form (`-` for standard input), base in row 1.
    #[arg(long, value_name = "FILE")]
    pub aim: PathBuf,
    /// Task file (TOML; see fixtures/tasks/example-6.6.toml); Example 6.6 when omitted.
    #[arg(long, value_name = "FILE")]
    pub task: Option<PathBuf>,
    #[command(flatten)]
    pub common: CommonArgs,
}

/// The task file named by `--task`, or Example 6.6, with its name.
pub fn load_task(task: Option<&PathBuf>) -> Result<(TaskFile, String), String> {
    match task {
        None => Ok((
            TaskFile::example_6_6(),
            "Example 6.6 (Table 6.2)".to_string(),
        )),
        Some(p) => {
            let name = p.display().to_string();
            let file = TaskFile::parse(&read_input(p)?, &name).map_err(|e| e.to_string())?;
            Ok((file, name))
        }
    }
}

/// Runs `modrob evaluate`.
pub fn run(args: &Args) -> Result<(), String> {
    let catalog = args.common.load_catalog()?;
    let (file, name) = load_task(args.task.as_ref())?;
    let text = read_input(&args.aim)?;
    let where_ = args.aim.display();
    let aim = Aim::parse(&text).map_err(|e| format!("{where_}: {e}"))?;
    aim.validate(&catalog)
        .map_err(|e| format!("{where_}: {e}"))?;
    let acef = file.acef(&catalog).map_err(|e| e.to_string())?;
    let e = acef.evaluate(&aim).map_err(|e| format!("{where_}: {e}"))?;
    let check = acef.workspace_check();
    let points = file.task.points();
    let ratio = |i: usize| e.torque_ratios.get(i).copied().flatten();
    if args.common.json {
        let mut v = json!({
            "task": name,
            "criterion": file.criterion.name(),
            "mode": check.mode.name(),
            "branch": check.branch.name(),
            "phi": e.phi,
            "mu": e.mu,
            "psi": e.psi,
            "points": e.points.iter().zip(points).enumerate().map(|(i, (p, t))| {
                let mut o = json!({
                    "point": t.coordinates(),
                    "status": p.status.name(),
                    "tec": p.measures.map(|_| p.value),
                    "angles": p.angles,
                    "branches": p.branches,
                });
                if !e.torque_ratios.is_empty() {
                    o["torque_ratio"] = json!(ratio(i));
                }
                o
            }).collect::<Vec<_>>(),
        });
        if !e.torque_ratios.is_empty() {
            v["torque_ratio"] = json!(e.worst_torque_ratio());
        }
        return print_json(&v);
    }
    emit(&format!(
        "task: {name}; criterion {}; workspace check {}, branch {}{}",
        file.criterion.name(),
        check.mode.name(),
        check.branch.name(),
        check.requirements()
    ))?;
    emit(&format!("Φ = {} (6.3)", e.phi))?;
    if e.phi == 0 {
        emit("a joint pattern breaks the MAP, so Ψ = 0 and no task point is checked")?;
    }
    for (i, (p, t)) in e.points.iter().zip(points).enumerate() {
        let c: Vec<String> = t.coordinates().iter().map(|x| format!("{x}")).collect();
        let head = format!("point {} ({}): {}", i + 1, c.join(", "), p.status.name());
        if p.status != PointStatus::Reached {
            emit(&head)?;
            continue;
        }
        let tecs: Vec<String> = p.branches.iter().map(|b| format!("{:.4}", b.tec)).collect();
        let q: Vec<String> = p.angles.iter().map(|x| format!("{x:.6}")).collect();
        let torque = ratio(i).map_or(String::new(), |r| format!("; torque ratio {r:.4}"));
        emit(&format!(
            "{head}, μ_{} = {:.4}; {} branch(es), TEC {}; posture {}{torque}",
            i + 1,
            p.value,
            p.branches.len(),
            tecs.join(", "),
            q.join(",")
        ))?;
    }
    if let Some(r) = e.worst_torque_ratio() {
        emit(&format!(
            "worst torque ratio max |τ|/τ_max = {r:.4} over the reached points (torque margin {:.4})",
            1.0 - r
        ))?;
    }
    emit(&format!("μ = {:.4} (6.1)\nΨ = {:.4} (6.5)", e.mu, e.psi))?;
    if e.undecided() {
        emit("Ψ = 0 because a point is undecided: neither reached nor proved out of reach")?;
    }
    Ok(())
}
