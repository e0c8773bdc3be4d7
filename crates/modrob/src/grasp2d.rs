//! `modrob grasp planar | antipodal | regions`: planar grasps (thesis 7.1–7.4).

use crate::common::{emit, picture_format, print_json, write_picture};
use modrob_draw::grasp;
use modrob_grasp::planar::{
    critical_points, fc_grasp_id, AntipodalOptions, ModeSlice, Object, PlanarCurve, RegionGrid2,
};
use serde_json::json;
use std::fmt::Write as _;
use std::path::PathBuf;

/// The size of every planar grasp picture, in pixels.
const SIZE: (u32, u32) = (800, 800);

/// The object and friction flags every planar subcommand takes.
#[derive(clap::Args, Debug, Clone)]
pub struct ObjectArgs {
    /// The object: `disk:R`, `ellipse:A,B` or `bspline:FILE.toml`.
    #[arg(long, value_name = "SPEC")]
    pub object: String,
    /// The friction coefficient μ (> 0).
    #[arg(long, allow_hyphen_values = true)]
    pub mu: f64,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

impl ObjectArgs {
    fn load(&self) -> Result<Object, String> {
        Object::parse(&self.object).map_err(|e| e.to_string())
    }
}

/// Flags of `modrob grasp planar`.
#[derive(clap::Args, Debug, Clone)]
pub struct PlanarArgs {
    #[command(flatten)]
    pub object: ObjectArgs,
    /// The contact parameters u₁,u₂,… (comma-separated, in the curve's domain).
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        required = true
    )]
    pub contacts: Vec<f64>,
}

/// Flags of `modrob grasp antipodal`.
#[derive(clap::Args, Debug, Clone)]
pub struct AntipodalArgs {
    #[command(flatten)]
    pub object: ObjectArgs,
    /// Spring constant κ of the grasping energy (7.17).
    #[arg(long, default_value_t = 1.0)]
    pub kappa: f64,
    /// Multistart points per axis of C₂.
    #[arg(long, default_value_t = 24)]
    pub starts: usize,
    /// Also draw the object with its antipodal grasps (Fig. 7.5) to FILE.png|svg.
    #[arg(short = 'o', long, value_name = "FILE")]
    pub output: Option<PathBuf>,
}

/// Flags of `modrob grasp regions`.
#[derive(clap::Args, Debug, Clone)]
pub struct RegionsArgs {
    #[command(flatten)]
    pub object: ObjectArgs,
    /// 2: FC-regions of C₂ (Figs. 7.6, 7.10); 3: a θ₃-slice of C₃ (Fig. 7.12).
    #[arg(long, value_parser = clap::value_parser!(u8).range(2..=3))]
    pub fingers: u8,
    /// The fixed third contact of the C₃ slice (default: the start of the domain).
    #[arg(long, allow_hyphen_values = true)]
    pub slice: Option<f64>,
    /// Grid cells per axis.
    #[arg(long, default_value_t = 240)]
    pub grid: usize,
    /// The picture to write: FILE.png or FILE.svg.
    #[arg(short = 'o', long, value_name = "FILE")]
    pub output: PathBuf,
}

/// Prints a report built as lines that each end in a newline.
fn emit_lines(text: &str) -> Result<(), String> {
    emit(text.strip_suffix('\n').unwrap_or(text))
}

/// `modrob grasp planar`: ForceClosure (7.31) and FCGRASPID (7.4.3.2), fingers 1-based.
pub fn run_planar(args: &PlanarArgs) -> Result<(), String> {
    let object = args.object.load()?;
    let sets = fc_grasp_id(&object, &args.contacts, args.object.mu).map_err(|e| e.to_string())?;
    let sets: Vec<Vec<usize>> = sets
        .into_iter()
        .map(|s| s.into_iter().map(|i| i + 1).collect())
        .collect();
    if args.object.json {
        return print_json(&json!({ "force_closure": !sets.is_empty(), "fc_sets": sets }));
    }
    let mut o = String::new();
    if sets.is_empty() {
        o.push_str("not force closure\n");
    } else {
        o.push_str("force closure\n");
        for s in &sets {
            let names: Vec<String> = s.iter().map(usize::to_string).collect();
            let _ = writeln!(
                o,
                "  FC-{} contact: fingers {{{}}}",
                s.len(),
                names.join(", ")
            );
        }
    }
    emit_lines(&o)
}

/// `modrob grasp antipodal`: critical points of the grasping energy (Prop. 7.6, 7.22).
pub fn run_antipodal(args: &AntipodalArgs) -> Result<(), String> {
    let object = args.object.load()?;
    let opts = AntipodalOptions {
        kappa: args.kappa,
        starts_per_axis: args.starts,
        ..AntipodalOptions::default()
    };
    if let Some(path) = &args.output {
        picture_format(path)?;
    }
    let report = critical_points(&object, args.object.mu, &opts).map_err(|e| e.to_string())?;
    if let Some(path) = &args.output {
        let title = format!(
            "antipodal grasps, {}, mu = {}",
            args.object.object, args.object.mu
        );
        write_picture(&grasp::antipodal(&object, &report, &title, SIZE), path)?;
    }
    if args.object.json {
        return print_json(&serde_json::to_value(&report).map_err(|e| e.to_string())?);
    }
    let mut o = String::new();
    let _ = writeln!(
        o,
        "{:<10} {:>9} {:>9}   {:>19}   {:>19}  {:>10}  antipodal",
        "kind", "u1", "u2", "p(u1)", "p(u2)", "E"
    );
    for (i, c) in report.critical_points.iter().enumerate() {
        let tag = if Some(i) == report.global_max {
            " (global max)"
        } else {
            ""
        };
        let _ = writeln!(
            o,
            "{:<10} {:>9.4} {:>9.4}   ({:>8.4}, {:>8.4})   ({:>8.4}, {:>8.4})  {:>10.5}  {}{}",
            format!("{:?}", c.kind).to_lowercase(),
            c.q[0],
            c.q[1],
            c.points[0][0],
            c.points[0][1],
            c.points[1][0],
            c.points[1][1],
            c.energy,
            if c.antipodal { "yes" } else { "no" },
            tag
        );
    }
    let _ = writeln!(
        o,
        "{} local searches; tunnelling visited {} maxima",
        report.local_searches,
        report.tunnelling_path.len()
    );
    emit_lines(&o)
}

/// `modrob grasp regions`: pictures of the FC-regions of C₂ or a slice of C₃.
pub fn run_regions(args: &RegionsArgs) -> Result<(), String> {
    picture_format(&args.output)?;
    let object = args.object.load()?;
    let mu = args.object.mu;
    let spec = &args.object.object;
    let e = |e: modrob_grasp::planar::PlanarError| e.to_string();
    let summary = if args.fingers == 2 {
        if args.slice.is_some() {
            return Err("--slice applies to --fingers 3 only".into());
        }
        let grid = RegionGrid2::compute(&object, mu, args.grid).map_err(e)?;
        let title = format!("FC-regions of C2: {spec}, mu = {mu}");
        let picture =
            grasp::c2_regions(&object, mu, &grid, &title, SIZE).map_err(|e| e.to_string())?;
        write_picture(&picture, &args.output)?;
        let (s, x) = grid.shares();
        json!({ "picture": args.output, "squeezing_share": s, "expanding_share": x })
    } else {
        let u3 = args.slice.unwrap_or(object.domain().0);
        object
            .check_contact(3, u3)
            .map_err(|e| format!("--slice {u3}: {e}"))?;
        let slice = ModeSlice::compute(&object, mu, u3, args.grid).map_err(e)?;
        let title = format!("C3 slice u3 = {u3}: {spec}, mu = {mu}");
        write_picture(
            &grasp::c3_slice(&object, &slice, &title, SIZE),
            &args.output,
        )?;
        let shares = slice.shares();
        json!({ "picture": args.output, "slice": u3, "shares": shares })
    };
    if args.object.json {
        return print_json(&summary);
    }
    let mut o = format!("wrote {}\n", args.output.display());
    if let Some(map) = summary.as_object() {
        for (k, v) in map.iter().filter(|(k, _)| *k != "picture") {
            let _ = writeln!(o, "  {k}: {v}");
        }
    }
    emit_lines(&o)
}
