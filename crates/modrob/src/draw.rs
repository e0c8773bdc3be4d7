//! `modrob draw --aim FILE [--angles …] [--view iso|front|top] -o robot.svg|robot.png`:
//! a drawing of the assembled robot in a posture (the thesis' Figs. 4.10–4.15,
//! 5.12, 5.13), or with `--graph` its kinematic graph (Figs. 3.5, 3.6, 4.9), through
//! modrob-draw; `modrob draw --catalog modules.json --assembly a.json` draws an
//! assembly of real modules with its meshes (`modrob_draw::assembly`).

use crate::common::{picture_format, print_json, write_picture};
use crate::kin::{read_aim, RobotArgs};
use modrob_draw::graph::{draw_graph, GraphOptions};
use modrob_draw::{draw_robot, DrawOptions, View};
use std::path::PathBuf;

/// Arguments of `modrob draw`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Joint values in AIM column order, comma separated (a C joint takes two);
    /// the zero posture when omitted.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub angles: Vec<f64>,
    /// iso, front or top (in the thesis' world frame: the base frame turned half a turn about x).
    #[arg(long, default_value = "iso")]
    pub view: String,
    /// Output file: .svg or .png.
    #[arg(short, long, value_name = "FILE")]
    pub output: PathBuf,
    /// Draw the kinematic graph (links as vertices, joints as edges, ports at their ends) instead.
    #[arg(long)]
    pub graph: bool,
    /// Label links v1… and joints e1….
    #[arg(long)]
    pub labels: bool,
    /// Label the ports seen on every link with their numbers.
    #[arg(long)]
    pub port_labels: bool,
    /// Width in pixels (robot drawings).
    #[arg(long, default_value_t = 640)]
    pub width: u32,
    /// Height in pixels (robot drawings).
    #[arg(long, default_value_t = 520)]
    pub height: u32,
    /// Check self-collision at --angles and draw the colliding bodies in red (as
    /// `modrob collide` finds them), naming the pairs in the caption.
    #[arg(long)]
    pub collisions: bool,
}

/// The bodies of the colliding pairs of `report` (named as the collision model
/// names them) and a caption naming the pairs.
fn colliding(
    cm: &modrob_kinematics::collision::CollisionModel,
    report: &modrob_kinematics::collision::CollisionReport,
) -> (Vec<String>, Option<String>) {
    let names = cm.body_names();
    let mut bodies: Vec<String> = Vec::new();
    for &(a, b) in &report.pairs {
        for k in [a, b] {
            if !bodies.contains(&names[k]) {
                bodies.push(names[k].clone());
            }
        }
    }
    let caption = if report.pairs.is_empty() {
        format!(
            "no self-collision (minimum distance {:.3})",
            report.min_distance
        )
    } else {
        format!(
            "colliding: {}",
            report
                .pairs
                .iter()
                .map(|&(a, b)| format!("{}–{}", names[a], names[b]))
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    (bodies, Some(caption))
}

/// Runs `modrob draw`.
pub fn run(args: &Args) -> Result<(), String> {
    let format = picture_format(&args.output)?;
    let view = View::parse(&args.view)
        .ok_or_else(|| format!("unknown view `{}`; expected iso, front or top", args.view))?;
    let picture = if args.robot.assembly.is_some() {
        if args.graph || args.labels || args.port_labels {
            return Err(
                "--graph, --labels and --port-labels are for AIMs; an assembly is drawn with its bodies' geometry".into(),
            );
        }
        let (db, _, model) = crate::modules::load(&args.robot)?;
        let q = crate::modules::angles(&model, &args.angles);
        let mut options = DrawOptions {
            view,
            width: args.width,
            height: args.height,
            ..DrawOptions::default()
        };
        if args.collisions {
            use modrob_kinematics::collision::{check, CollisionData, CollisionModel};
            let cm = CollisionModel::from_assembly(&db, &model).map_err(|e| e.to_string())?;
            let poses = model.forward(&q).map_err(|e| e.to_string())?;
            let mut cd = CollisionData::new(&cm);
            let r = check(&cm, &mut cd, &poses).map_err(|e| e.to_string())?;
            (options.colliding, options.caption) = colliding(&cm, r);
        }
        modrob_draw::assembly::draw_assembly(&db, &model, &q, &options)
            .map_err(|e| e.to_string())?
    } else {
        let (catalog, aim, base) = read_aim(&args.robot)?;
        draw_aim(args, view, &catalog, &aim, base)?
    };
    write_picture(&picture, &args.output)?;
    if args.robot.common.json {
        print_json(&serde_json::json!({
            "output": args.output.display().to_string(),
            "format": format.name(),
            "width": picture.width,
            "height": picture.height,
            "kind": if args.graph { "graph" } else if args.robot.assembly.is_some() { "assembly" } else { "robot" },
        }))
    } else {
        crate::out!(
            "wrote {} ({} × {} pixels)",
            args.output.display(),
            picture.width,
            picture.height
        )
    }
}

/// The picture of an AIM: its robot in a posture, or with `--graph` its kinematic
/// graph.
fn draw_aim(
    args: &Args,
    view: View,
    catalog: &modrob_aim::Catalog,
    aim: &modrob_aim::Aim,
    base: usize,
) -> Result<modrob_draw::Picture, String> {
    Ok(if args.graph {
        aim.validate(catalog).map_err(|e| {
            format!(
                "{}: {e}",
                args.robot
                    .aim
                    .as_deref()
                    .unwrap_or(std::path::Path::new("-"))
                    .display()
            )
        })?;
        let options = GraphOptions {
            catalog: Some(catalog.clone()),
            ..GraphOptions::default()
        };
        draw_graph(aim, base, &options).map_err(|e| e.to_string())?
    } else {
        let dof: usize = aim
            .joint_types()
            .iter()
            .map(|j| catalog.joint(j).map(|t| t.kind.dof()).unwrap_or(1))
            .sum();
        let q = if args.angles.is_empty() {
            vec![0.0; dof]
        } else {
            args.angles.clone()
        };
        let mut options = DrawOptions {
            view,
            width: args.width,
            height: args.height,
            labels: args.labels,
            port_labels: args.port_labels,
            ..DrawOptions::default()
        };
        if args.collisions {
            use modrob_kinematics::collision::{check, CollisionData, CollisionModel};
            let model =
                modrob_kinematics::Model::new(aim, catalog, base).map_err(|e| e.to_string())?;
            let cm = CollisionModel::from_aim(aim, catalog, &model).map_err(|e| e.to_string())?;
            let mut data = modrob_kinematics::Data::new(&model);
            modrob_kinematics::forward_kinematics(&model, &mut data, &q)
                .map_err(|e| e.to_string())?;
            let mut cd = CollisionData::new(&cm);
            let r = check(&cm, &mut cd, &data.poses).map_err(|e| e.to_string())?;
            (options.colliding, options.caption) = colliding(&cm, r);
        }
        draw_robot(aim, catalog, base, &q, &options).map_err(|e| e.to_string())?
    })
}
