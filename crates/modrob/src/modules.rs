//! `fk`, `jacobian`, `ik`, `urdf` with `--catalog modules.json --assembly a.json`: the
//! kinematics of an assembly of real modules (a CoBRA/Timor module database) through
//! `modrob_kinematics::assembly`. Joint values follow `moduleOrder`, then each
//! module's joints in file order; the world frame is the one `basePose` is given in.

use crate::common::{emit, print_json, read_input};
use crate::kin::{rows, AnglesArgs, IkArgs, RobotArgs, UrdfArgs};
use modrob_aim::cobra::Assembly;
use modrob_aim::ModuleDb;
use modrob_kinematics::assembly::{AssemblyModel, NodeKind};
use modrob_kinematics::se3::homogeneous_rows;

/// The database, the assembly read against it and its model.
pub(crate) fn load(r: &RobotArgs) -> Result<(ModuleDb, Assembly, AssemblyModel), String> {
    let db = r.common.load_module_db()?;
    let path = r.assembly.as_ref().ok_or("--assembly FILE is needed")?;
    let text = read_input(path)?;
    let assembly = Assembly::from_json_str(&text, &path.display().to_string(), &db)
        .map_err(|e| e.to_string())?;
    if !assembly.module_set.is_empty() && !db.name.is_empty() && assembly.module_set != db.name {
        eprintln!(
            "warning: {}: moduleSet `{}` but the database is `{}`",
            path.display(),
            assembly.module_set,
            db.name
        );
    }
    let model = AssemblyModel::new(&db, &assembly)?;
    Ok((db, assembly, model))
}

/// `--angles`, or zeros when none are given.
fn angles(model: &AssemblyModel, given: &[f64]) -> Vec<f64> {
    if given.is_empty() {
        vec![0.0; model.dof()]
    } else {
        given.to_vec()
    }
}

/// `modrob fk --catalog modules.json --assembly a.json --angles …`: every body's pose
/// in the world frame and the TCP's.
pub fn run_fk(args: &AnglesArgs) -> Result<(), String> {
    if args.end.is_some() {
        return Err("--end is for AIMs; an assembly's end is its TCP".into());
    }
    let (db, _, model) = load(&args.robot)?;
    let q = angles(&model, &args.angles);
    let poses = model.forward(&q)?;
    let bodies: Vec<(String, String, [[f64; 4]; 4])> = model
        .nodes
        .iter()
        .zip(&poses)
        .filter_map(|(n, g)| match n.kind {
            NodeKind::Body { module, body } => Some((module, body, g)),
            _ => None,
        })
        .map(|(m, b, g)| {
            let module = &db.modules[model.module_of(m)];
            (
                format!("{m}"),
                module.bodies[b].id.clone(),
                homogeneous_rows(g),
            )
        })
        .collect();
    let tcp = homogeneous_rows(&poses[model.tcp]);
    if args.robot.common.json {
        let bodies: Vec<serde_json::Value> = bodies
            .iter()
            .map(|(m, b, t)| {
                serde_json::json!({"module": m.parse::<usize>().unwrap_or(0), "body": b, "transform": t})
            })
            .collect();
        print_json(&serde_json::json!({"bodies": bodies, "tcp": tcp}))
    } else {
        for (m, b, t) in &bodies {
            let id = &model.modules[m.parse::<usize>().unwrap_or(0)];
            emit(&format!("module {m} (`{id}`), body `{b}`:\n{}", rows(t)))?;
        }
        emit(&format!("TCP:\n{}", rows(&tcp)))
    }
}

/// `modrob jacobian --catalog modules.json --assembly a.json`: the spatial Jacobian
/// of the TCP (rows `(v, w)`, (5.7)).
pub fn run_jacobian(args: &AnglesArgs) -> Result<(), String> {
    if args.end.is_some() {
        return Err("--end is for AIMs; an assembly's end is its TCP".into());
    }
    let (_, _, model) = load(&args.robot)?;
    let q = angles(&model, &args.angles);
    let j = model.spatial_jacobian(&q)?;
    let s: Vec<Vec<f64>> = (0..6)
        .map(|r| (0..model.dof()).map(|c| j[(r, c)] + 0.0).collect())
        .collect();
    if args.robot.common.json {
        print_json(&serde_json::json!({"spatial": s}))
    } else {
        emit(&format!("spatial Jacobian of the TCP:\n{}", rows(&s)))
    }
}

/// `modrob ik --catalog modules.json --assembly a.json --target x,y,z`: joint values
/// within the limits that put the TCP's origin at the target.
pub fn run_ik(args: &IkArgs) -> Result<(), String> {
    if args.end.is_some() {
        return Err("--end is for AIMs; an assembly's end is its TCP".into());
    }
    if args.target.len() != 3 {
        return Err(format!(
            "--target needs x,y,z: {} values given",
            args.target.len()
        ));
    }
    let (_, _, model) = load(&args.robot)?;
    let target = nalgebra::Vector3::new(args.target[0], args.target[1], args.target[2]);
    let restarts = modrob_kinematics::tolerance::IK_RESTARTS;
    let iterations = 10 * modrob_kinematics::tolerance::IK_MAX_ITERATIONS;
    let s = model.solve_position_ik(&target, args.seed, restarts, iterations)?;
    crate::kin::report_ik(
        args.robot.common.json,
        (&s.angles, s.converged, s.residual),
        (s.iterations, s.starts),
    )?;
    if s.converged {
        Ok(())
    } else {
        Err(format!(
            "the IK did not reach the target within the joint limits from {} starts (residual {:.3e}); it may be out of reach",
            s.starts, s.residual
        ))
    }
}

/// `modrob urdf --catalog modules.json --assembly a.json`: the assembly's URDF with
/// masses, inertias, geometry and limits.
pub fn run_urdf(args: &UrdfArgs) -> Result<(), String> {
    let (db, assembly, model) = load(&args.robot)?;
    let name = args
        .robot
        .assembly
        .as_deref()
        .and_then(|p| p.file_stem())
        .and_then(|s| s.to_str())
        .unwrap_or("robot");
    let text = modrob_kinematics::assembly::to_urdf(&db, &assembly, &model, name)?;
    match &args.output {
        Some(p) => std::fs::write(p, text).map_err(|e| format!("{}: {e}", p.display())),
        None => emit(text.trim_end()),
    }
}
