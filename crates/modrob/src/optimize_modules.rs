//! `modrob optimize --catalog modules.json --task T.toml`: the task-optimal robot
//! over a CoBRA/Timor module database (issue #20, item 6; `modrob_task::modules`).
//! The output has the shape of `modrob optimize` over a catalog, with the best
//! robot as its module chain and CoBRA assembly JSON instead of an AIM, and
//! `--best-assembly FILE` writes that assembly for `fk`, `ik`, `urdf` and `draw`.

use crate::common::{emit, picture_format, print_json, write_picture};
use crate::optimize::Args;
use modrob_aim::cobra::to_json_text;
use modrob_aim::Catalog;
use modrob_draw::search::fitness_curve;
use modrob_task::acef::Evaluation;
use modrob_task::modules::{exhaustive, point_tally};
use modrob_task::search::{Observer, Quiet};
use serde_json::json;
use std::io::IsTerminal;

/// Runs `modrob optimize` over a module database.
pub fn run(args: &Args) -> Result<(), String> {
    if args.gallery.is_some() || args.dist.sharded() {
        return Err("--gallery, --workers, --processes and --resume take a catalog of the thesis' kind; a module database's candidates are searched on one process".into());
    }
    if let Some(p) = &args.plot {
        picture_format(p).map_err(|e| format!("--plot {e}"))?;
    }
    let db = args.common.load_module_db()?;
    let Some(task) = args.task.as_ref() else {
        return Err("--task FILE is needed with --catalog modules.json: the task points and the modules to choose from (see fixtures/tasks/improv-points.toml)".into());
    };
    let (mut file, name) = crate::evaluate::load_task(Some(task))?;
    file.with_search(args.search.as_deref(), args.seed)
        .map_err(|e| e.to_string())?;
    let err = |e: modrob_task::TaskError| format!("{name}: {e}");
    let structure = file.module_structure().map_err(err)?.clone();
    // The ACEF reads a catalog only for AIMs; a module database's robots do not.
    let catalog = Catalog::thesis();
    let acef = file.module_acef(&catalog).map_err(err)?;
    let start = std::time::Instant::now();
    let space = structure.candidates(&db).map_err(err)?;
    let show = args.progress || (std::io::stderr().is_terminal() && !args.common.json);
    let bar = crate::progress::Bar::new(format!("exhaustive on {name}"));
    let observer: &dyn Observer = if show { &bar } else { &Quiet };
    let outcome = exhaustive(&acef, &db, &space, observer).map_err(err)?;
    if show {
        bar.finish();
    }
    let solved = outcome.best.filter(|b| b.1 > 0.0);
    // The best robot in detail (its posture at every point), or, when none reaches
    // every point, which points no candidate reaches.
    let (detail, tally) = match solved {
        Some((i, _)) => {
            let robot = acef.module_robot(&db, &space.assemblies[i]).map_err(err)?;
            (Some(acef.evaluate_robot(&robot).map_err(err)?), Vec::new())
        }
        None => (None, point_tally(&acef, &db, &space).map_err(err)?),
    };
    let seconds = start.elapsed().as_secs_f64();
    let undecided = acef.undecided_evaluations();
    if let Some(path) = &args.plot {
        write_picture(
            &fitness_curve(&outcome.history, &format!("exhaustive on {name}")),
            path,
        )?;
    }
    let best_assembly = solved.map(|(i, _)| {
        let mut a = space.assemblies[i].clone();
        a.base_pose = file.base_pose;
        a
    });
    if let (Some(path), Some(a)) = (&args.best_assembly, &best_assembly) {
        std::fs::write(path, to_json_text(&a.to_json()) + "\n")
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    }
    let check = &file.check;
    let best_json = match (solved, &best_assembly, &detail) {
        (Some((_, psi)), Some(a), Some(e)) => {
            let mut b = json!({
                "modules": a.modules,
                "assembly": a.to_json(),
                "fitness": psi,
                "points": e.points,
            });
            if !e.torque_ratios.is_empty() {
                b["torque_ratios"] = json!(e.torque_ratios);
                b["torque_ratio"] = json!(e.worst_torque_ratio());
            }
            b
        }
        _ => serde_json::Value::Null,
    };
    if args.common.json {
        let v = json!({
            "best": best_json,
            "evaluations": outcome.evaluations,
            "search": "exhaustive",
            "task": name,
            "criterion": file.criterion.name(),
            "space": space.assemblies.len(),
            "liu": u64::try_from(space.liu).map_or_else(|_| json!(space.liu.to_string()), |n| json!(n)),
            "module_set": db.name,
            "seconds": seconds,
            "final_best": best_json,
            "history": outcome.history,
            "front": [],
            "escalation": null,
            "workspace_check": {"mode": check.mode.name(), "branch": check.branch.name()},
            "undecided_evaluations": undecided,
            "point_tally": tally.iter().map(|t| json!({"reached": t[0], "unreachable": t[1], "undecided": t[2]})).collect::<Vec<_>>(),
        });
        return print_json(&v);
    }
    emit(&format!(
        "task: {name}; {} points; criterion {}",
        file.task.points().len(),
        file.criterion.name()
    ))?;
    let r = &structure.rules;
    emit(&format!(
        "space: {} distinct robots (up to module symmetry) of {} assemblies by Liu's rules over `{}` ({}–{} DOF, {}–{} links between joints)",
        space.assemblies.len(),
        space.liu,
        db.name,
        r.min_dof,
        r.max_dof,
        r.min_links_between_joints,
        r.max_links_between_joints
    ))?;
    emit(&format!(
        "workspace check: {}, branch {} (6.4.1); joints within their limits{}",
        check.mode.name(),
        check.branch.name(),
        check.requirements()
    ))?;
    if undecided > 0 {
        emit(&format!(
            "{undecided} evaluations left a task point undecided (neither reached nor proved out of reach) and scored 0"
        ))?;
    }
    emit(&format!(
        "search: exhaustive; {} ACEF evaluations; {seconds:.3} s",
        outcome.evaluations
    ))?;
    match (solved, &best_assembly, &detail) {
        (Some((_, psi)), Some(a), Some(e)) => {
            let names: Vec<String> = a
                .modules
                .iter()
                .map(|id| {
                    db.module(id)
                        .map_or(id.clone(), |m| format!("{id} ({})", m.header.name))
                })
                .collect();
            emit(&format!(
                "best Ψ = {psi:.4}\nmodules: {}",
                names.join(" → ")
            ))?;
            emit_postures(e)?;
            if let Some(path) = &args.best_assembly {
                emit(&format!("assembly written to {}", path.display()))?;
            }
        }
        _ => {
            emit("no assembly reaches every task point (Ψ = 0 everywhere)")?;
            let n = space.assemblies.len();
            for (i, t) in tally.iter().enumerate() {
                let verdict = if t[1] as usize == n {
                    format!("out of reach of every assembly ({n}, proved)")
                } else {
                    format!(
                        "reached by {}, proved out of reach of {}, undecided for {} of {n} assemblies",
                        t[0], t[1], t[2]
                    )
                };
                emit(&format!("  point {}: {verdict}", i + 1))?;
            }
        }
    }
    Ok(())
}

/// The best robot's joint values at each task point.
fn emit_postures(e: &Evaluation) -> Result<(), String> {
    for (i, p) in e.points.iter().enumerate() {
        let q: Vec<String> = p.angles.iter().map(|x| format!("{x:.6}")).collect();
        let torque = match e.torque_ratios.get(i).copied().flatten() {
            Some(r) => format!("; torque ratio {r:.4}"),
            None => String::new(),
        };
        emit(&format!(
            "  point {}: μ = {:.4} at {}{torque}",
            i + 1,
            p.value,
            q.join(",")
        ))?;
    }
    Ok(())
}
