//! Body and TCP poses of random assemblies of both shipped module databases at random
//! joint positions equal Timor-python's (Pinocchio's) to 1e-9. The reference poses in
//! `fixtures/modules/timor-reference.json` were computed by
//! `bash benches/reference/timor_modules.sh` (Timor-python 1.1.1, Pinocchio 2.7.0).

use modrob_aim::cobra::Assembly;
use modrob_aim::ModuleDb;
use modrob_kinematics::assembly::{AssemblyModel, NodeKind};
use modrob_kinematics::se3::Pose;
use std::path::Path;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn matrix(v: &serde_json::Value) -> [[f64; 4]; 4] {
    let mut m = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            m[i][j] = v[i][j].as_f64().unwrap();
        }
    }
    m
}

fn gap(g: &Pose, m: &[[f64; 4]; 4]) -> f64 {
    let r = g.rotation.matrix();
    let t = g.translation.vector;
    let mut worst = 0.0f64;
    for i in 0..3 {
        for j in 0..3 {
            worst = worst.max((r[(i, j)] - m[i][j]).abs());
        }
        worst = worst.max((t[i] - m[i][3]).abs());
    }
    worst
}

#[test]
fn body_poses_equal_timors() {
    let text =
        std::fs::read_to_string(root().join("fixtures/modules/timor-reference.json")).unwrap();
    let doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    let mut compared = 0;
    for (k, case) in doc["assemblies"].as_array().unwrap().iter().enumerate() {
        let name = case["db"].as_str().unwrap();
        let db = ModuleDb::from_file(&root().join(format!("fixtures/modules/{name}/modules.json")))
            .unwrap();
        let assembly = Assembly::from_json_str(&case["assembly"].to_string(), "case", &db)
            .unwrap_or_else(|e| panic!("case {k}: {e}"));
        let model = AssemblyModel::new(&db, &assembly).unwrap();
        // Timor's variables, named (module instance, joint ID), into modrob's order
        let mut q = vec![f64::NAN; model.dof()];
        for (joint, x) in case["joints"]
            .as_array()
            .unwrap()
            .iter()
            .zip(case["q"].as_array().unwrap())
        {
            let m = joint[0].as_u64().unwrap() as usize;
            let id = joint[1].as_str().unwrap();
            let v = model
                .variables
                .iter()
                .position(|&(mi, ji, _, _)| {
                    mi == m && db.modules[model.module_of(mi)].joints[ji].id == id
                })
                .unwrap();
            q[v] = x.as_f64().unwrap();
        }
        let poses = model.forward(&q).unwrap();
        for b in case["bodies"].as_array().unwrap() {
            let m = b["module"].as_u64().unwrap() as usize;
            let body = b["body"].as_str().unwrap();
            let module = &db.modules[model.module_of(m)];
            let bi = module.bodies.iter().position(|x| x.id == body).unwrap();
            let node = model
                .nodes
                .iter()
                .position(|n| {
                    n.kind
                        == NodeKind::Body {
                            module: m,
                            body: bi,
                        }
                })
                .unwrap();
            let d = gap(&poses[node], &matrix(&b["transform"]));
            assert!(d < 1e-9, "case {k}: module {m} body {body}: {d:e}");
            compared += 1;
        }
        let d = gap(&poses[model.tcp], &matrix(&case["tcp"]));
        assert!(d < 1e-9, "case {k}: TCP {d:e}");
    }
    assert!(compared > 100, "{compared} bodies compared");
}

/// The URDF of every reference assembly reads back with `urdf-rs`: one link per body
/// (plus `world` and one per joint frame), one moving joint per variable with the
/// database's limits, masses and meshes carried.
#[test]
fn urdf_reads_back_with_bodies_joints_and_limits() {
    let text =
        std::fs::read_to_string(root().join("fixtures/modules/timor-reference.json")).unwrap();
    let doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    for case in doc["assemblies"].as_array().unwrap() {
        let name = case["db"].as_str().unwrap();
        let db = ModuleDb::from_file(&root().join(format!("fixtures/modules/{name}/modules.json")))
            .unwrap();
        let assembly = Assembly::from_json_str(&case["assembly"].to_string(), "case", &db).unwrap();
        let model = AssemblyModel::new(&db, &assembly).unwrap();
        let urdf = modrob_kinematics::assembly::to_urdf(&db, &assembly, &model, "r").unwrap();
        let robot = urdf_rs::read_from_string(&urdf).unwrap();
        let bodies = case["bodies"].as_array().unwrap().len();
        assert_eq!(robot.links.len(), 1 + bodies + model.dof());
        let moving: Vec<_> = robot
            .joints
            .iter()
            .filter(|j| j.joint_type != urdf_rs::JointType::Fixed)
            .collect();
        assert_eq!(moving.len(), model.dof());
        for (j, &(_, _, lo, hi)) in moving.iter().zip(&model.variables) {
            assert_eq!((j.limit.lower, j.limit.upper), (lo, hi));
        }
        let mass: f64 = robot.links.iter().map(|l| l.inertial.mass.value).sum();
        let want: f64 = assembly
            .modules
            .iter()
            .map(|id| db.module(id).unwrap().mass())
            .sum();
        assert!((mass - want).abs() < 1e-12);
    }
}
