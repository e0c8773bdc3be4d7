//! `modrob optimize [--task FILE] [--search exhaustive|ga|sa|nsga2] [--seed N]`:
//! a task-optimal assembly configuration (thesis Chapter 6). With no arguments it
//! solves Example 6.6: Table 6.2's points, a 3-DOF fixed-base serial R robot of
//! prisms, `no-collinear` + `different-ends`, manipulability.

use crate::common::{emit, print_json, CommonArgs};
use modrob_task::escalate::escalate_observed;
use modrob_task::search::{GenerationStats, Observer, Quiet, SearchOutcome};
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
    /// Write the average and maximum fitness per generation (as Fig. 6.10) to this SVG file.
    #[arg(long, value_name = "FILE.svg")]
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
    #[command(flatten)]
    pub common: CommonArgs,
}

/// Runs `modrob optimize`.
pub fn run(args: &Args) -> Result<(), String> {
    let catalog = args.common.load_catalog()?;
    if let Some(p) = &args.plot {
        if p.extension().is_none_or(|x| x != "svg") {
            return Err(format!(
                "--plot {}: the fitness plot is written as SVG; name the file *.svg",
                p.display()
            ));
        }
    }
    let (mut file, name) = crate::evaluate::load_task(args.task.as_ref())?;
    file.with_search(args.search.as_deref(), args.seed)
        .map_err(|e| e.to_string())?;
    let strategy = file.search.strategy();
    let show = args.progress || (std::io::stderr().is_terminal() && !args.common.json);
    let bar = crate::progress::Bar::new(format!("{} on {name}", file.search.name()));
    let observer: &dyn Observer = if show { &bar } else { &Quiet };
    let start = std::time::Instant::now();
    let problem = Problem::new(
        file.acef(&catalog).map_err(|e| e.to_string())?,
        &file.structure,
    )
    .map_err(|e| e.to_string())?;
    let space = problem.configurations().len();
    let outcome: SearchOutcome = strategy
        .run_observed(&problem, observer)
        .map_err(|e| e.to_string())?;
    let solved = outcome.best.as_ref().is_some_and(|b| b.fitness > 0.0);
    let dof: usize = file.structure.inventory.joints.len();
    let escalation = match file.max_dof {
        Some(max) if !solved && max > dof => Some(
            escalate_observed(
                || file.acef(&catalog),
                &file.structure,
                max,
                strategy.as_ref(),
                observer,
                |d| bar.set_label(format!("{} on {name}, {d} DOF", file.search.name())),
            )
            .map_err(|e| e.to_string())?,
        ),
        _ => None,
    };
    let seconds = start.elapsed().as_secs_f64();
    if show {
        bar.finish();
    }
    if let Some(path) = &args.plot {
        std::fs::write(
            path,
            svg(&outcome.history, &format!("{} on {name}", outcome.search)),
        )
        .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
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
    let (best, evaluations, search) = match escalation.as_ref().and_then(|e| e.steps.last()) {
        Some(step) if step.best.as_ref().is_some_and(|b| b.fitness > 0.0) => (
            step.best.clone(),
            outcome.evaluations
                + escalation
                    .as_ref()
                    .map_or(0, |e| e.steps.iter().skip(1).map(|s| s.evaluations).sum()),
            outcome.search,
        ),
        _ => (outcome.best.clone(), outcome.evaluations, outcome.search),
    };
    let check = &file.check;
    let undecided = problem.acef().undecided_evaluations();
    let base = file.structure.inventory.base.clone().unwrap_or_default();
    let base_port = file
        .structure
        .inventory
        .mounting_port(&catalog)
        .map_err(|e| e.to_string())?
        .map_or(1, |p| p + 1);
    if args.common.json {
        let v = json!({
            "best": best.as_ref().map(|b| json!({"aim": b.aim, "fitness": b.fitness})),
            "evaluations": evaluations,
            "search": search,
            "task": name,
            "criterion": file.criterion.name(),
            "space": space,
            "seconds": seconds,
            "final_best": outcome.final_best.as_ref().map(|b| json!({"aim": b.aim, "fitness": b.fitness})),
            "history": outcome.history,
            "front": outcome.front.iter().map(|(c, v)| json!({"configuration": c, "objectives": v})).collect::<Vec<_>>(),
            "escalation": escalation,
            "workspace_check": {"mode": check.mode.name(), "branch": check.branch.name()},
            "base_port": base_port,
            "undecided_evaluations": undecided,
        });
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
        "workspace check: {}, branch {} (6.4.1)",
        check.mode.name(),
        check.branch.name()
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

/// The average and maximum fitness per generation as an SVG line chart (Fig. 6.10).
pub fn svg(history: &[GenerationStats], title: &str) -> String {
    let (w, h, m) = (640.0, 400.0, 60.0);
    let gmax = history.last().map_or(1, |s| s.generation.max(1)) as f64;
    let ymax = history.iter().map(|s| s.maximum).fold(0.0, f64::max);
    let ymax = if ymax > 0.0 { ymax * 1.1 } else { 1.0 };
    let x = |g: usize| m + (w - 2.0 * m) * g as f64 / gmax;
    let y = |v: f64| h - m - (h - 2.0 * m) * v / ymax;
    let line = |f: &dyn Fn(&GenerationStats) -> f64| -> String {
        history
            .iter()
            .map(|s| format!("{:.1},{:.1}", x(s.generation), y(f(s))))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let esc = |s: &str| {
        s.replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;")
    };
    let mut out = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"sans-serif\" font-size=\"12\">\n\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n\
         <text x=\"{}\" y=\"24\" text-anchor=\"middle\" font-size=\"14\">Average and maximum fitness per generation: {}</text>\n\
         <line x1=\"{m}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"black\"/>\n<line x1=\"{m}\" y1=\"{m}\" x2=\"{m}\" y2=\"{}\" stroke=\"black\"/>\n",
        w / 2.0, esc(title), h - m, w - m, h - m, h - m
    );
    for k in 0..=4 {
        let v = ymax * f64::from(k) / 4.0;
        out += &format!(
            "<text x=\"{}\" y=\"{:.1}\" text-anchor=\"end\">{v:.2}</text>\n",
            m - 6.0,
            y(v) + 4.0
        );
    }
    let step = (gmax as usize).div_ceil(10).max(1);
    for s in history.iter().filter(|s| s.generation % step == 0) {
        out += &format!(
            "<text x=\"{:.1}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n",
            x(s.generation),
            h - m + 16.0,
            s.generation
        );
    }
    out += &format!(
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">generation</text>\n",
        w / 2.0,
        h - 16.0
    );
    out += &format!("<text x=\"16\" y=\"{}\" transform=\"rotate(-90 16 {})\" text-anchor=\"middle\">fitness Ψ</text>\n", h / 2.0, h / 2.0);
    out += &format!(
        "<polyline fill=\"none\" stroke=\"#c0392b\" stroke-width=\"2\" points=\"{}\"/>\n",
        line(&|s| s.maximum)
    );
    out += &format!("<polyline fill=\"none\" stroke=\"#2471a3\" stroke-width=\"2\" stroke-dasharray=\"6 4\" points=\"{}\"/>\n", line(&|s| s.average));
    out += &format!(
        "<text x=\"{}\" y=\"{}\" fill=\"#c0392b\">maximum</text>\n<text x=\"{}\" y=\"{}\" fill=\"#2471a3\">average</text>\n</svg>\n",
        w - m - 80.0, m + 14.0, w - m - 80.0, m + 30.0
    );
    out
}
