//! `modrob dynamics`: the inverse dynamics of an AIM over a catalog whose link types
//! carry masses, or of an assembly of a module database, through
//! `modrob_kinematics::dynamics` — the joint forces τ of the recursive Newton–Euler
//! algorithm for `--q`, `--qd`, `--qdd` under `--gravity`, the gravity torques g(q)
//! and the joint-space inertia matrix M(q). Joints are in the order of `fk`,
//! `jacobian` and `ik` (AIM columns, a C joint's rotation then translation; an
//! assembly's `moduleOrder`, then each module's joints).

use crate::common::{emit, print_json};
use crate::kin::{rows, RobotArgs};
use modrob_kinematics::dynamics::{crba, generalized_gravity, rnea, DynamicsData, DynamicsModel};
use nalgebra::Vector3;

/// `modrob dynamics`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Joint positions, comma separated, in the order of fk (zeros when omitted).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub q: Vec<f64>,
    /// Joint velocities (zeros when omitted).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub qd: Vec<f64>,
    /// Joint accelerations (zeros when omitted).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub qdd: Vec<f64>,
    /// Gravity gx,gy,gz in the world frame (the base link's; an assembly's basePose frame).
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        default_value = "0,0,-9.81"
    )]
    pub gravity: Vec<f64>,
}

/// The dynamics model of `--aim` (with `--catalog` a TOML catalog with masses) or of
/// `--assembly` (with `--catalog modules.json`).
fn load(r: &RobotArgs) -> Result<DynamicsModel, String> {
    if r.assembly.is_some() {
        let (db, _, model) = crate::modules::load(r)?;
        DynamicsModel::from_assembly(&model, &db).map_err(|e| e.to_string())
    } else {
        let (catalog, model) = crate::kin::load(r)?;
        DynamicsModel::from_model(&model, &catalog).map_err(|e| e.to_string())
    }
}

/// `values`, or zeros when empty; refused (naming `flag`) when of the wrong length.
fn vector(flag: &str, values: &[f64], n: usize) -> Result<Vec<f64>, String> {
    match values.len() {
        0 => Ok(vec![0.0; n]),
        k if k == n => Ok(values.to_vec()),
        k => Err(format!(
            "{flag}: {k} values given, but the robot has {n} degrees of freedom (joints in the order of fk, jacobian and ik; a C joint takes two)"
        )),
    }
}

/// `modrob dynamics --aim F [--catalog C] | --catalog modules.json --assembly a.json
/// --q Q --qd QD --qdd QDD [--gravity gx,gy,gz] [--json]`: prints
/// `{"tau", "gravity", "mass_matrix", "limit_violations"}` (JSON; each violation
/// `{"joint", "kind": "position"|"velocity"|"torque", "value", "limit"}`, also warned
/// on stderr) or the same as text.
pub fn run(args: &Args) -> Result<(), String> {
    let model = load(&args.robot)?;
    let n = model.dof();
    let q = vector("--q", &args.q, n)?;
    let qd = vector("--qd", &args.qd, n)?;
    let qdd = vector("--qdd", &args.qdd, n)?;
    let g = match args.gravity[..] {
        [x, y, z] => Vector3::new(x, y, z),
        _ => {
            return Err(format!(
                "--gravity needs gx,gy,gz: {} values given",
                args.gravity.len()
            ))
        }
    };
    let mut data = DynamicsData::new(&model);
    let tau = rnea(&model, &mut data, &q, &qd, &qdd, &g)
        .map_err(|e| e.to_string())?
        .to_vec();
    let gravity = generalized_gravity(&model, &mut data, &q, &g)
        .map_err(|e| e.to_string())?
        .to_vec();
    let m = crba(&model, &mut data, &q).map_err(|e| e.to_string())?;
    let mass_matrix: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| m[(i, j)] + 0.0).collect())
        .collect();
    // #22 item 2: positions, speeds and joint forces outside the joints' limits, each
    // with a warning on stderr.
    let violations: Vec<serde_json::Value> = model
        .limit_violations(&q, &qd, &tau)
        .into_iter()
        .map(|v| {
            eprintln!(
                "warning: joint {}: {} {} is beyond its limit {}",
                v.variable + 1,
                v.kind,
                v.value,
                v.limit
            );
            serde_json::json!({"joint": v.variable + 1, "kind": v.kind, "value": v.value, "limit": v.limit})
        })
        .collect();
    if args.robot.common.json {
        return print_json(
            &serde_json::json!({"tau": tau, "gravity": gravity, "mass_matrix": mass_matrix, "limit_violations": violations}),
        );
    }
    let line = |v: &[f64]| rows(&[v]);
    emit(&format!(
        "joint forces τ (RNEA):\n{}\ngravity torques g(q):\n{}\nmass matrix M(q) (CRBA):\n{}",
        line(&tau),
        line(&gravity),
        rows(&mass_matrix)
    ))
}
