//! `modrob optimize [--task FILE] [--search exhaustive|ga|sa|nsga2] [--seed N]`:
//! a task-optimal assembly configuration (thesis Chapter 6). With no arguments it
//! solves Example 6.6: Table 6.2's points, a 3-DOF fixed-base serial R robot of
//! prisms, `no-collinear` + `different-ends`, manipulability.

use crate::common::{emit, picture_format, print_json, write_picture, CommonArgs};
use modrob_draw::search::fitness_curve;
use modrob_task::escalate::Tally;
use modrob_task::search::summary::{Summary, SummaryShape};
use modrob_task::search::{Observer, Quiet, Scored};
use modrob_task::space::Problem;
use serde_json::json;
use std::io::IsTerminal;
use std::path::PathBuf;

/// Arguments of `modrob optimize`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Task file (TOML; see fixtures/tasks/example-6.6.toml); Example 6.6 when omitted.
    #[arg(long, value_name = "FILE")]
    pub task: Option<PathBuf>,
    /// exhaustive, ga (the thesis' GA, 6.5), sa or nsga2; the task file's when omitted.
    #[arg(long)]
    pub search: Option<String>,
    /// Seed of the GA, SA or NSGA-II.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Write the average and maximum fitness per generation (as Fig. 6.10) to this
    /// picture: FILE.svg or FILE.png.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// Draw a progress bar on stderr even when stderr is not a terminal (it is drawn
    /// on a terminal anyway, unless --json).
    #[arg(long)]
    pub progress: bool,
    /// Write a gallery of the best configurations found, best first (DIR/index.html).
    #[arg(long, value_name = "DIR")]
    pub gallery: Option<PathBuf>,
    /// How many configurations the gallery shows.
    #[arg(long, default_value_t = 24)]
    pub gallery_top: usize,
    /// With --catalog modules.json: write the best assembly found to this file as
    /// CoBRA assembly JSON (its base at the task's base_pose), which fk, ik, urdf
    /// and draw take with --assembly.
    #[arg(long, value_name = "FILE")]
    pub best_assembly: Option<PathBuf>,
    /// The exhaustive search: also report the K best configurations (larger Ψ first,
    /// equal Ψ by the least configuration, as a gallery orders them).
    #[arg(long, value_name = "K")]
    pub top: Option<usize>,
    /// The exhaustive search: also report a histogram of Ψ in BINS bins (Ψ = 0 apart;
    /// the width the least power of two that holds the largest Ψ).
    #[arg(long, value_name = "BINS")]
    pub histogram: Option<usize>,
    #[command(flatten)]
    pub dist: crate::dist::DistArgs,
    #[command(flatten)]
    pub common: CommonArgs,
}

/// Runs `modrob optimize`.
pub fn run(args: &Args) -> Result<(), String> {
    if let Some(p) = &args.common.catalog {
        if crate::common::is_module_db(p, &crate::common::read_input(p)?) {
            return crate::optimize_modules::run(args);
        }
    }
    if args.best_assembly.is_some() {
        return Err("--best-assembly writes the best assembly of a module database: give --catalog modules.json".into());
    }
    let catalog = args.common.load_catalog()?;
    if let Some(p) = &args.plot {
        picture_format(p).map_err(|e| format!("--plot {e}"))?;
    }
    let (mut file, name) = crate::evaluate::load_task(args.task.as_ref())?;
    file.with_search(args.search.as_deref(), args.seed)
        .map_err(|e| e.to_string())?;
    let show = args.progress || (std::io::stderr().is_terminal() && !args.common.json);
    let bar = crate::progress::Bar::new(format!("{} on {name}", file.search.name()));
    let observer: &dyn Observer = if show { &bar } else { &Quiet };
    let start = std::time::Instant::now();
    let problem = Problem::new(
        file.acef(&catalog).map_err(|e| e.to_string())?,
        &file.structure,
    )
    .map_err(|e| e.to_string())?;
    let space = problem.size();
    let dof: usize = file.structure.inventory.joints.len();
    let shape = summary_shape(args)?;
    let summarised = args.top.is_some() || args.histogram.is_some();
    if summarised && file.search.name() != "exhaustive" {
        return Err(format!(
            "--top and --histogram summarise the exhaustive search; this task's search is {} (give --search exhaustive)",
            file.search.name()
        ));
    }
    let unsolved_escalation = |outcome: &modrob_task::search::SearchOutcome, why: &str| {
        let solved = outcome.best.as_ref().is_some_and(|b| b.fitness > 0.0);
        match file.max_dof.filter(|&m| !solved && m > dof) {
            Some(max) => Err(format!(
                "no configuration reaches every task point at {dof} DOF, and DOF escalation to max_dof = {max} (6.3.1) is not {why}; run it without them, or set max_dof = {dof}"
            )),
            None => Ok(()),
        }
    };
    let mut summary = None;
    let (outcome, undecided, escalation) = if args.dist.sharded() {
        if args.gallery.is_some() {
            return Err("--gallery is not available with --workers, --processes or --resume: it evaluates the whole space again on one process".into());
        }
        if file.search.name() != "exhaustive" {
            return Err(format!(
                "--workers, --processes and --resume shard the exhaustive search; this task's search is {} (give --search exhaustive)",
                file.search.name()
            ));
        }
        let bar = std::sync::Arc::new(crate::progress::Bar::new(format!("exhaustive on {name}")));
        let observer: std::sync::Arc<dyn Observer + Send + Sync> = if show {
            bar.clone()
        } else {
            std::sync::Arc::new(Quiet)
        };
        let sharded = crate::dist::exhaustive(args, shape, observer)?;
        if show {
            bar.finish();
        }
        let Some(sharded) = sharded else {
            // Another process prints the result.
            return Ok(());
        };
        unsolved_escalation(&sharded.outcome, "sharded (--workers, --processes)")?;
        summary = Some(sharded.summary);
        (sharded.outcome, sharded.undecided, None)
    } else if summarised {
        let (outcome, s) = modrob_task::search::exhaustive_summary(&problem, observer, shape)
            .map_err(|e| e.to_string())?;
        unsolved_escalation(&outcome, "summarised (--top, --histogram)")?;
        summary = Some(s);
        (outcome, problem.acef().undecided_evaluations(), None)
    } else {
        let (outcome, escalation) = file
            .search_and_escalate(&catalog, &problem, observer, |d| {
                bar.set_label(format!("{} on {name}, {d} DOF", file.search.name()))
            })
            .map_err(|e| e.to_string())?;
        let undecided = problem.acef().undecided_evaluations();
        (outcome, undecided, escalation)
    };
    let seconds = start.elapsed().as_secs_f64();
    if show {
        bar.finish();
    }
    if let Some(path) = &args.plot {
        let title = format!("{} on {name}", outcome.search);
        write_picture(&fitness_curve(&outcome.history, &title), path)?;
    }
    if let Some(dir) = &args.gallery {
        crate::gallery::optimize_gallery(
            dir,
            &problem,
            &outcome,
            &file.rules,
            &name,
            args.gallery_top,
        )?;
    }
    let Tally { best, evaluations } = Tally::of(&outcome, escalation.as_ref());
    let search = outcome.search;
    let check = &file.check;
    let base = file.structure.inventory.base.clone().unwrap_or_default();
    let base_port = file
        .structure
        .inventory
        .mounting_port(&catalog)
        .map_err(|e| e.to_string())?
        .map_or(1, |p| p + 1);
    let (top, histogram) = match &summary {
        Some(s) => summary_parts(args, &problem, s)?,
        None => (None, None),
    };
    if args.common.json {
        let mut v = json!({
            "best": best.as_ref().map(|b| json!({"aim": b.aim, "fitness": b.fitness})),
            "evaluations": evaluations,
            "search": search,
            "task": name,
            "criterion": file.criterion.name(),
            "space": crate::common::big_json(&space),
            "seconds": seconds,
            "final_best": outcome.final_best.as_ref().map(|b| json!({"aim": b.aim, "fitness": b.fitness})),
            "history": outcome.history,
            "front": outcome.front.iter().map(|(c, v)| json!({"configuration": c, "objectives": v})).collect::<Vec<_>>(),
            "escalation": escalation,
            "workspace_check": {"mode": check.mode.name(), "branch": check.branch.name()},
            "base_port": base_port,
            "undecided_evaluations": undecided,
        });
        if let Some(t) = &top {
            v["top"] = json!(t);
        }
        if let Some(h) = &histogram {
            v["histogram"] = h.clone();
        }
        return print_json(&v);
    }
    emit(&format!(
        "task: {name}; {} points; criterion {}",
        file.task.points().len(),
        file.criterion.name()
    ))?;
    emit(&format!(
        "space: {space} distinct configurations (RobotEnumerate) on {base} port {base_port}; rules: {}",
        file.rules.join(", ")
    ))?;
    emit(&format!(
        "workspace check: {}, branch {} (6.4.1){}",
        check.mode.name(),
        check.branch.name(),
        check.requirements()
    ))?;
    if undecided > 0 {
        emit(&format!(
            "{undecided} evaluations left a task point undecided (neither reached nor proved out of reach) and scored 0; `modrob evaluate` shows which points"
        ))?;
    }
    emit(&format!(
        "search: {search}; {evaluations} ACEF evaluations; {seconds:.3} s"
    ))?;
    match &best {
        Some(b) if b.fitness > 0.0 => {
            emit(&format!("best Ψ = {:.4}\n{}", b.fitness, b.aim.trim_end()))?;
        }
        _ => {
            emit("no configuration reaches every task point (Ψ = 0 everywhere)")?;
        }
    }
    if let Some(t) = &top {
        emit(&format!("top {} (larger Ψ first):", t.len()))?;
        for (i, e) in t.iter().enumerate() {
            emit(&format!(
                "  {:>3}. Ψ = {:.6}  tree {} patterns {:?}",
                i + 1,
                e.fitness,
                e.configuration.tree,
                e.configuration.patterns
            ))?;
        }
    }
    if let Some(h) = &summary
        .as_ref()
        .map(|s| &s.histogram)
        .filter(|_| histogram.is_some())
    {
        emit(&format!(
            "histogram of Ψ: {} at Ψ = 0, {} other; bins of width {}:",
            h.zero,
            h.other,
            h.width()
        ))?;
        for (i, c) in h.counts.iter().enumerate() {
            let w = h.width();
            emit(&format!(
                "  [{}, {}): {c}",
                i as f64 * w,
                (i + 1) as f64 * w
            ))?;
        }
    }
    if let Some(fb) = &outcome.final_best {
        if outcome.search == "ga" {
            emit(&format!(
                "final generation's best (the thesis' answer, 6.5.2): Ψ = {:.4}",
                fb.fitness
            ))?;
        }
    }
    if !outcome.front.is_empty() {
        emit(&format!(
            "non-dominated set ({} configurations):",
            outcome.front.len()
        ))?;
        for (c, v) in &outcome.front {
            let vs: Vec<String> = v.iter().map(|x| format!("{x:.4}")).collect();
            emit(&format!(
                "  tree {} patterns {:?}: ({})",
                c.tree,
                c.patterns,
                vs.join(", ")
            ))?;
        }
    }
    if let Some(e) = &escalation {
        emit("DOF escalation (6.3.1):")?;
        for s in &e.steps {
            emit(&format!(
                "  {} DOF: best Ψ = {:.4} ({} evaluations)",
                s.dof,
                s.best.as_ref().map_or(0.0, |b| b.fitness),
                s.evaluations
            ))?;
        }
        if let (true, Some(b)) = (e.solved, e.steps.last().and_then(|s| s.best.as_ref())) {
            emit(&format!("escalated answer:\n{}", b.aim.trim_end()))?;
        }
    }
    Ok(())
}

/// The summary `--top` and `--histogram` ask for.
fn summary_shape(args: &Args) -> Result<SummaryShape, String> {
    if args.histogram == Some(0) {
        return Err("--histogram 0: a histogram needs at least one bin".into());
    }
    SummaryShape::new(args.top.unwrap_or(0), args.histogram.unwrap_or(0))
}

/// The `--top` entries (with their AIMs) and the `--histogram` as JSON, as asked for.
fn summary_parts(
    args: &Args,
    problem: &Problem,
    s: &Summary,
) -> Result<(Option<Vec<Scored>>, Option<serde_json::Value>), String> {
    let top = match args.top {
        Some(_) => Some(
            s.top
                .entries()
                .map(|(c, v)| {
                    Ok(Scored {
                        aim: problem.aim(c).map_err(|e| e.to_string())?.to_text(),
                        configuration: c.clone(),
                        fitness: v,
                    })
                })
                .collect::<Result<Vec<_>, String>>()?,
        ),
        None => None,
    };
    let histogram = args.histogram.map(|_| {
        let h = &s.histogram;
        json!({
            "zero": h.zero,
            "other": h.other,
            "width": h.width(),
            "width_log2": h.width_log2,
            "counts": if h.counts.is_empty() { vec![0; h.bins()] } else { h.counts.clone() },
        })
    });
    Ok((top, histogram))
}
