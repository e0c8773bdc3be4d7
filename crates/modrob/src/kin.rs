//! `modrob fk`, `modrob jacobian`, `modrob ik`, `modrob urdf`, `modrob mjcf`: the kinematics of an
//! AIM file (thesis Chapter 5) through modrob-kinematics. Links are numbered from 1
//! as in the thesis; the base link's frame is the world frame.

use crate::common::{emit, print_json, CommonArgs};
use modrob_aim::{Aim, Catalog};
use modrob_kinematics::{
    end_link_jacobian, forward_kinematics, se3::homogeneous_rows, solve_ik, spatial_jacobian,
    to_mjcf, to_urdf, Data, IkOptions, IkTarget, Model,
};
use std::path::PathBuf;

/// The robot: an AIM file, its base link and the catalog — or an assembly of a
/// module database.
#[derive(clap::Args, Debug)]
pub struct RobotArgs {
    /// AIM in the thesis' text form (rows of ports and a link type, a last row of joint types).
    #[arg(long, value_name = "FILE", required_unless_present = "assembly")]
    pub aim: Option<PathBuf>,
    /// CoBRA/Timor assembly JSON (moduleOrder, moduleConnection, baseConnection,
    /// basePose) over the module database given by --catalog modules.json; joints in
    /// the order of moduleOrder.
    #[arg(long, value_name = "FILE", conflicts_with = "aim")]
    pub assembly: Option<PathBuf>,
    /// Base link, 1-based (default 1).
    #[arg(long, default_value_t = 1)]
    pub base: usize,
    #[command(flatten)]
    pub common: CommonArgs,
}

/// `modrob fk` / `modrob jacobian`.
#[derive(clap::Args, Debug)]
pub struct AnglesArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Joint values in AIM column order, comma separated (a C joint takes two).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub angles: Vec<f64>,
    /// End link for the Jacobian, 1-based (default: the last link).
    #[arg(long)]
    pub end: Option<usize>,
}

/// `modrob ik`.
#[derive(clap::Args, Debug)]
pub struct IkArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Target x,y,z of the end link's origin, in the base frame.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub target: Vec<f64>,
    /// End link, 1-based (default: the last link).
    #[arg(long)]
    pub end: Option<usize>,
    /// Seed of the random restarts.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}

/// `modrob urdf` and `modrob mjcf`.
#[derive(clap::Args, Debug)]
pub struct UrdfArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Output file (stdout when omitted).
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
}

/// The catalog, the AIM read from `--aim` and the 0-based base link.
pub(crate) fn read_aim(r: &RobotArgs) -> Result<(Catalog, Aim, usize), String> {
    let catalog = r.common.load_catalog()?;
    let path = r.aim.as_ref().ok_or("--aim FILE is needed")?;
    let text = crate::common::read_input(path)?;
    let aim = Aim::parse(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    let base = r.base.checked_sub(1).ok_or("--base counts links from 1")?;
    Ok((catalog, aim, base))
}

/// The catalog and the kinematic model of `--aim` (`--base`, `--catalog`).
pub(crate) fn load(r: &RobotArgs) -> Result<(Catalog, Model), String> {
    let (catalog, aim, base) = read_aim(r)?;
    let model = Model::new(&aim, &catalog, base).map_err(|e| e.to_string())?;
    Ok((catalog, model))
}

fn end_link(model: &Model, end: Option<usize>) -> Result<usize, String> {
    match end {
        Some(0) => Err("--end counts links from 1".into()),
        Some(e) => Ok(e - 1),
        None => model
            .end_links()
            .last()
            .copied()
            .ok_or_else(|| "the robot has no link besides the base".into()),
    }
}

/// A matrix given by rows as right-aligned text, four decimals.
pub(crate) fn rows<R: AsRef<[f64]>>(m: &[R]) -> String {
    m.iter()
        .map(|r| {
            r.as_ref()
                .iter()
                .map(|x| format!("{x:>9.4}"))
                .collect::<Vec<_>>()
                .join(" ")
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// `modrob fk --aim FILE --angles a,b,c`: every link's pose in the base frame.
pub fn run_fk(args: &AnglesArgs) -> Result<(), String> {
    if args.robot.assembly.is_some() {
        return crate::modules::run_fk(args);
    }
    let (_, model) = load(&args.robot)?;
    if let Some(e) = args.end {
        return Err(format!(
            "--end {e}: fk prints every link's pose; --end is for jacobian and ik"
        ));
    }
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &args.angles).map_err(|e| e.to_string())?;
    let violations = limit_violations(&model, &args.angles);
    if args.robot.common.json {
        let links: Vec<serde_json::Value> = data
            .poses
            .iter()
            .enumerate()
            .map(|(i, p)| serde_json::json!({"link": i + 1, "transform": homogeneous_rows(p)}))
            .collect();
        print_json(&serde_json::json!({ "links": links, "limit_violations": violations }))
    } else {
        for (i, p) in data.poses.iter().enumerate() {
            emit(&format!(
                "link v{} ({}):\n{}",
                i + 1,
                model.link_types()[i],
                rows(&homogeneous_rows(p))
            ))?;
        }
        Ok(())
    }
}

/// The joint values of `q` outside the position limits of the catalog's joint types,
/// each with a warning on stderr: JSON `{"joint", "variable", "type", "value", "lower",
/// "upper"}` (`joint` the 1-based AIM column, `variable` the 1-based place in
/// `--angles`).
fn limit_violations(model: &Model, q: &[f64]) -> Vec<serde_json::Value> {
    model
        .limit_violations(q)
        .into_iter()
        .map(|(v, x, lo, hi)| {
            let d = model
                .dyads()
                .iter()
                .find(|d| (d.first_variable..d.first_variable + d.motions.len()).contains(&v));
            let (joint, name) = d.map_or((0, ""), |d| (d.joint + 1, d.joint_type.as_str()));
            eprintln!(
                "warning: joint {joint} (`{name}`, angle {}) at {x} is outside its limits [{lo}, {hi}]",
                v + 1
            );
            serde_json::json!({"joint": joint, "variable": v + 1, "type": name, "value": x, "lower": lo, "upper": hi})
        })
        .collect()
}

/// `modrob jacobian --aim FILE --angles …`: the spatial (5.26) and end-link (5.71)
/// Jacobians of the end link.
pub fn run_jacobian(args: &AnglesArgs) -> Result<(), String> {
    if args.robot.assembly.is_some() {
        return crate::modules::run_jacobian(args);
    }
    let (_, model) = load(&args.robot)?;
    let end = end_link(&model, args.end)?;
    let mut data = Data::new(&model);
    let js = spatial_jacobian(&model, &mut data, &args.angles, end)
        .map_err(|e| e.to_string())?
        .clone();
    let je = end_link_jacobian(&model, &mut data, &args.angles, end)
        .map_err(|e| e.to_string())?
        .into_owned();
    let to_rows = |m: &dyn Fn(usize, usize) -> f64, r: usize| -> Vec<Vec<f64>> {
        (0..r)
            .map(|i| (0..model.dof()).map(|j| m(i, j) + 0.0).collect())
            .collect()
    };
    let s = to_rows(&|i, j| js[(i, j)], 6);
    let e = to_rows(&|i, j| je[(i, j)], 3);
    if args.robot.common.json {
        print_json(&serde_json::json!({"end_link": e, "spatial": s, "link": end + 1}))
    } else {
        emit(&format!(
            "spatial Jacobian (5.26) of link v{}:\n{}\nend-link Jacobian (5.71):\n{}",
            end + 1,
            rows(&s),
            rows(&e)
        ))
    }
}

/// `modrob ik --aim FILE --target x,y,z`: the NIK of 5.3 for the end link's origin.
pub fn run_ik(args: &IkArgs) -> Result<(), String> {
    if args.robot.assembly.is_some() {
        return crate::modules::run_ik(args);
    }
    let (_, model) = load(&args.robot)?;
    if args.target.len() != 3 {
        return Err(format!(
            "--target needs x,y,z: {} values given",
            args.target.len()
        ));
    }
    let end = end_link(&model, args.end)?;
    let mut data = Data::new(&model);
    let target = IkTarget::Position(nalgebra::Vector3::new(
        args.target[0],
        args.target[1],
        args.target[2],
    ));
    let opts = IkOptions {
        seed: args.seed,
        ..IkOptions::default()
    };
    let s = solve_ik(&model, &mut data, end, &target, None, &opts).map_err(|e| e.to_string())?;
    report_ik(
        args.robot.common.json,
        (&s.angles, s.converged, s.residual),
        (s.iterations, s.starts),
    )?;
    if s.converged {
        Ok(())
    } else {
        Err(format!(
            "the NIK did not reach the target within {} iterations from {} starts (residual {:.3e}); it may be out of reach",
            opts.max_iterations,
            s.starts,
            s.residual
        ))
    }
}

/// Prints an IK answer — JSON `{"angles", "converged", "residual", "iterations"}` or a
/// line of text — for `modrob ik` on an AIM or an assembly.
pub(crate) fn report_ik(
    json: bool,
    (angles, converged, residual): (&[f64], bool, f64),
    (iterations, starts): (usize, usize),
) -> Result<(), String> {
    if json {
        return print_json(
            &serde_json::json!({"angles": angles, "converged": converged, "residual": residual, "iterations": iterations}),
        );
    }
    emit(&format!(
        "{} after {iterations} iterations ({starts} starts): residual {residual:.3e}\nangles: {}",
        if converged {
            "converged"
        } else {
            "did not converge"
        },
        angles
            .iter()
            .map(|x| format!("{x:.6}"))
            .collect::<Vec<_>>()
            .join(",")
    ))
}

/// `modrob urdf --aim FILE [-o robot.urdf]`.
pub fn run_urdf(args: &UrdfArgs) -> Result<(), String> {
    if args.robot.assembly.is_some() {
        return crate::modules::run_urdf(args);
    }
    export(args, |model, catalog, name| {
        to_urdf(model, catalog, name).map_err(|e| e.to_string())
    })
}

/// `modrob mjcf --aim FILE [-o robot.xml]`: the MuJoCo MJCF of the robot.
pub fn run_mjcf(args: &UrdfArgs) -> Result<(), String> {
    if args.robot.assembly.is_some() {
        return Err("mjcf takes --aim; the MJCF of a module-database assembly (its bodies, masses and meshes) is not written yet: use `modrob urdf --assembly`, which MuJoCo also loads".into());
    }
    export(args, |model, catalog, name| {
        Ok(to_mjcf(model, catalog, name))
    })
}

/// A robot file written by `write` (named after the AIM file) to `-o` or stdout.
fn export(
    args: &UrdfArgs,
    write: impl Fn(&Model, &Catalog, &str) -> Result<String, String>,
) -> Result<(), String> {
    let (catalog, model) = load(&args.robot)?;
    let name = args
        .robot
        .aim
        .as_deref()
        .and_then(|p| p.file_stem())
        .and_then(|s| s.to_str())
        .unwrap_or("robot");
    let text = write(&model, &catalog, name)?;
    match &args.output {
        Some(p) => std::fs::write(p, text).map_err(|e| format!("{}: {e}", p.display())),
        None => emit(text.trim_end()),
    }
}
