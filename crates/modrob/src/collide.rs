//! `modrob collide`: self-collision and workcell collisions of an AIM's robot or an
//! assembly in a posture, through `modrob_kinematics::collision`. Bodies are named
//! as the URDF export names its links: `v1…` (AIM links) and `e1…` (AIM joints),
//! `m{i}.{module}.{body}` (assembly bodies); obstacles by their task-file names.

use crate::common::{emit, print_json, read_input};
use crate::kin::RobotArgs;
use modrob_kinematics::collision::{check, CollisionData, CollisionModel, CollisionReport};
use modrob_kinematics::{forward_kinematics, Data, Pose};
use std::path::PathBuf;

/// `modrob collide`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Joint values, comma separated, in the order of fk (zeros when omitted).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub angles: Vec<f64>,
    /// Many postures: a file (or - for stdin) with one posture a line, values
    /// separated by commas or spaces; the answer is one report per line.
    #[arg(long, value_name = "FILE", conflicts_with = "angles")]
    pub postures: Option<PathBuf>,
    /// A task file whose `[[obstacle]]` tables are checked against every body
    /// (obstacle poses in the world frame of the task: an AIM's base stands at the
    /// task's base_pose; an assembly's world is its basePose frame).
    #[arg(long, value_name = "FILE")]
    pub task: Option<PathBuf>,
    /// Instead of checking a posture: list the bodies, the pairs checked, and the
    /// joints (by their URDF names) with the ranges `--postures` samples are drawn
    /// from (position limits cut to [−π, π]), for comparisons with other tools.
    #[arg(long, conflicts_with_all = ["angles", "postures"])]
    pub list_pairs: bool,
}

/// The most postures `--postures` reads.
const MAX_POSTURES: usize = 1_000_000;

/// What the robot is, posed by one closure per posture.
enum Robot {
    Aim(modrob_kinematics::Model, Data),
    Assembly(modrob_kinematics::assembly::AssemblyModel, Data),
}

impl Robot {
    /// Every joint variable's URDF joint name and its range, cut to [−π, π].
    fn joints(&self, db: Option<&modrob_aim::ModuleDb>) -> Vec<(String, f64, f64)> {
        let pi = std::f64::consts::PI;
        match (self, db) {
            (Robot::Aim(m, _), _) => {
                let ranges = m.variable_ranges();
                let mut out = Vec::new();
                for j in 0..m.joint_count() {
                    let d = m.dyad_of_joint(j);
                    for n in 0..d.motions.len() {
                        let (lo, hi) = ranges[d.first_variable + n];
                        out.push((
                            modrob_kinematics::urdf_joint_name(j, n, d.motions.len()),
                            lo.max(-pi),
                            hi.min(pi),
                        ));
                    }
                }
                out
            }
            (Robot::Assembly(m, _), Some(db)) => m
                .variables
                .iter()
                .map(|&(i, j, lo, hi)| {
                    let module = &db.modules[m.module_of(i)];
                    (
                        format!("m{i}.{}.{}", module.id(), module.joints[j].id),
                        lo.max(-pi),
                        hi.min(pi),
                    )
                })
                .collect(),
            (Robot::Assembly(..), None) => Vec::new(),
        }
    }

    fn dof(&self) -> usize {
        match self {
            Robot::Aim(m, _) => m.dof(),
            Robot::Assembly(m, _) => m.dof(),
        }
    }

    fn pose(&mut self, q: &[f64]) -> Result<&[Pose], String> {
        match self {
            Robot::Aim(m, d) => {
                forward_kinematics(m, d, q).map_err(|e| e.to_string())?;
                Ok(&d.poses)
            }
            Robot::Assembly(m, d) => {
                m.forward_data(d, q).map_err(|e| e.to_string())?;
                Ok(&d.poses)
            }
        }
    }
}

fn postures(path: &std::path::Path, dof: usize) -> Result<Vec<Vec<f64>>, String> {
    let text = read_input(path)?;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        if out.len() == MAX_POSTURES {
            return Err(format!(
                "{}: more than {MAX_POSTURES} postures",
                path.display()
            ));
        }
        let q = line
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|s| !s.is_empty())
            .map(|s| {
                s.parse::<f64>().map_err(|_| {
                    format!("{} line {}: `{s}` is not a number", path.display(), i + 1)
                })
            })
            .collect::<Result<Vec<f64>, String>>()?;
        if q.len() != dof {
            return Err(format!(
                "{} line {}: {} values, but the robot has {dof} degrees of freedom",
                path.display(),
                i + 1,
                q.len()
            ));
        }
        out.push(q);
    }
    Ok(out)
}

fn distance_json(d: f64) -> serde_json::Value {
    if d.is_finite() {
        serde_json::json!(d)
    } else {
        serde_json::Value::Null
    }
}

fn report_json(cm: &CollisionModel, r: &CollisionReport, obstacles: bool) -> serde_json::Value {
    let names = cm.body_names();
    let pairs = |p: &[(usize, usize)]| -> Vec<[&str; 2]> {
        p.iter()
            .map(|&(a, b)| [names[a].as_str(), names[b].as_str()])
            .collect()
    };
    let mut v = serde_json::json!({
        "self_collision": r.self_collision(),
        "pairs": pairs(&r.pairs),
        "min_distance": distance_json(r.min_distance),
    });
    if obstacles {
        v["obstacle_collision"] = serde_json::json!(!r.obstacle_pairs.is_empty());
        v["obstacle_pairs"] = serde_json::json!(pairs(&r.obstacle_pairs));
        v["obstacle_min_distance"] = distance_json(r.obstacle_min_distance);
    }
    v
}

fn report_text(cm: &CollisionModel, r: &CollisionReport, obstacles: bool) -> String {
    let names = cm.body_names();
    let list = |p: &[(usize, usize)]| {
        p.iter()
            .map(|&(a, b)| format!("{}–{}", names[a], names[b]))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut s = if r.self_collision() {
        format!("self-collision: {}", list(&r.pairs))
    } else {
        "no self-collision".to_string()
    };
    s += &format!(
        " ({} pairs checked); minimum distance {:.6}",
        cm.self_pairs().len(),
        r.min_distance
    );
    if obstacles {
        if r.obstacle_pairs.is_empty() {
            s += "\nno obstacle hit";
        } else {
            s += &format!("\nobstacles hit: {}", list(&r.obstacle_pairs));
        }
        s += &format!(
            "; minimum distance to an obstacle {:.6}",
            r.obstacle_min_distance
        );
    }
    s
}

/// The collision model (with the task's obstacles) and the posed robot of `args`.
fn load(
    args: &Args,
) -> Result<(CollisionModel, Robot, bool, Option<modrob_aim::ModuleDb>), String> {
    let task = args
        .task
        .as_ref()
        .map(|p| modrob_task::spec::TaskFile::from_file(p).map_err(|e| e.to_string()))
        .transpose()?;
    let (cm, robot, base_pose, db) = if args.robot.assembly.is_some() {
        let (db, _, model) = crate::modules::load(&args.robot)?;
        let cm = CollisionModel::from_assembly(&db, &model).map_err(|e| e.to_string())?;
        let data = Data::new(&model);
        (cm, Robot::Assembly(model, data), Pose::identity(), Some(db))
    } else {
        let (catalog, aim, base) = crate::kin::read_aim(&args.robot)?;
        let model =
            modrob_kinematics::Model::new(&aim, &catalog, base).map_err(|e| e.to_string())?;
        let cm = CollisionModel::from_aim(&aim, &catalog, &model).map_err(|e| e.to_string())?;
        let data = Data::new(&model);
        let base_pose = task.as_ref().map_or_else(Pose::identity, |t| t.base_pose);
        (cm, Robot::Aim(model, data), base_pose, None)
    };
    let obstacles: Vec<_> = task
        .map(|t| t.obstacles)
        .unwrap_or_default()
        .into_iter()
        .map(|mut o| {
            // into the frame the robot is posed in
            o.geometry.pose = base_pose.inverse() * o.geometry.pose;
            o
        })
        .collect();
    let with = !obstacles.is_empty();
    let cm = cm.with_obstacles(&obstacles).map_err(|e| e.to_string())?;
    Ok((cm, robot, with, db))
}

/// `modrob collide --aim F --angles Q [--task T]` (or `--assembly`).
pub fn run(args: &Args) -> Result<(), String> {
    let (cm, mut robot, obstacles, db) = load(args)?;
    if args.list_pairs {
        let names = cm.body_names();
        let pairs: Vec<[&str; 2]> = cm
            .self_pairs()
            .iter()
            .map(|&(a, b)| [names[a].as_str(), names[b].as_str()])
            .collect();
        let joints = robot.joints(db.as_ref());
        let v = serde_json::json!({
            "bodies": &names[..cm.robot_bodies()],
            "pairs": pairs,
            "joints": joints.iter().map(|j| &j.0).collect::<Vec<_>>(),
            "ranges": joints.iter().map(|j| [j.1, j.2]).collect::<Vec<_>>(),
        });
        return if args.robot.common.json {
            print_json(&v)
        } else {
            emit(&serde_json::to_string_pretty(&v).map_err(|e| e.to_string())?)
        };
    }
    let mut cd = CollisionData::new(&cm);
    let qs = match &args.postures {
        Some(p) => postures(p, robot.dof())?,
        None if args.angles.is_empty() => vec![vec![0.0; robot.dof()]],
        None => vec![args.angles.clone()],
    };
    let mut answers = Vec::with_capacity(qs.len());
    for q in &qs {
        let frames = robot.pose(q)?;
        let r = check(&cm, &mut cd, frames).map_err(|e| e.to_string())?;
        answers.push(if args.robot.common.json {
            report_json(&cm, r, obstacles)
        } else {
            serde_json::Value::String(report_text(&cm, r, obstacles))
        });
    }
    if args.robot.common.json {
        if args.postures.is_some() {
            print_json(&serde_json::json!({ "postures": answers }))
        } else {
            print_json(&answers[0])
        }
    } else {
        let text: Vec<String> = answers
            .iter()
            .map(|a| a.as_str().unwrap_or_default().to_string())
            .collect();
        emit(&text.join("\n"))
    }
}
