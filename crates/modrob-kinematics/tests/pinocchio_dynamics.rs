//! RNEA, CRBA and generalized gravity equal Pinocchio's to
//! `tolerance::DYNAMICS_REFERENCE` on random trees with random masses: AIM trees
//! (several branches, C and P joints, the 6-DOF bench arm) over catalogs with random
//! masses, and random CoBRA assemblies of IMPROV and the geometric primitive modules.
//! The reference values in `fixtures/dynamics/pinocchio-reference.json` were computed
//! by `benches/reference/dynamics_pinocchio.py` (run by `cargo xtask fixtures`) from
//! the URDFs `modrob urdf` writes, mapped by joint name into modrob's joint order.

use modrob_aim::cobra::Assembly;
use modrob_aim::module::Inertia;
use modrob_aim::{Aim, Catalog, ModuleDb};
use modrob_kinematics::assembly::AssemblyModel;
use modrob_kinematics::dynamics::{crba, generalized_gravity, rnea, DynamicsData, DynamicsModel};
use modrob_kinematics::tolerance::DYNAMICS_REFERENCE;
use modrob_kinematics::Model;
use nalgebra::{Matrix3, Vector3};
use serde_json::Value;
use std::path::Path;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn inertia(v: &Value) -> Inertia {
    let rows: Vec<Vec<f64>> = v["inertia"]
        .as_array()
        .unwrap()
        .iter()
        .map(floats)
        .collect();
    Inertia {
        mass: v["mass"].as_f64().unwrap(),
        com: Vector3::from_vec(floats(&v["com"])),
        inertia: Matrix3::from_fn(|i, j| rows[i][j]),
    }
}

/// The largest difference relative to `1 + |reference|`.
fn gap(ours: &[f64], reference: &[f64]) -> f64 {
    assert_eq!(ours.len(), reference.len());
    ours.iter()
        .zip(reference)
        .map(|(a, b)| (a - b).abs() / (1.0 + b.abs()))
        .fold(0.0, f64::max)
}

#[test]
fn inverse_dynamics_equal_pinocchios() {
    let text =
        std::fs::read_to_string(root().join("fixtures/dynamics/pinocchio-reference.json")).unwrap();
    let doc: Value = serde_json::from_str(&text).unwrap();
    let (mut worst, mut samples, mut aims, mut assemblies, mut branched) = (0.0f64, 0, 0, 0, 0);
    for (k, case) in doc["cases"].as_array().unwrap().iter().enumerate() {
        let dynamics = if let Some(aim) = case["aim"].as_str() {
            let mut catalog = Catalog::thesis();
            for l in &mut catalog.links {
                l.inertia = Some(inertia(&case["masses"][&l.name]));
            }
            let model = Model::new(&Aim::parse(aim).unwrap(), &catalog, 0).unwrap();
            aims += 1;
            branched += usize::from(model.end_links().len() > 1);
            DynamicsModel::from_model(&model, &catalog).unwrap()
        } else {
            let name = case["db"].as_str().unwrap();
            let db =
                ModuleDb::from_file(&root().join(format!("fixtures/modules/{name}/modules.json")))
                    .unwrap();
            let assembly =
                Assembly::from_json_str(&case["assembly"].to_string(), "case", &db).unwrap();
            let model = AssemblyModel::new(&db, &assembly).unwrap();
            assemblies += 1;
            DynamicsModel::from_assembly(&model, &db).unwrap()
        };
        let n = dynamics.dof();
        assert_eq!(case["joints"].as_array().unwrap().len(), n, "case {k}");
        let mut data = DynamicsData::new(&dynamics);
        for s in case["samples"].as_array().unwrap() {
            let (q, qd, qdd) = (floats(&s["q"]), floats(&s["qd"]), floats(&s["qdd"]));
            let g = Vector3::from_vec(floats(&s["gravity_vector"]));
            let tau = rnea(&dynamics, &mut data, &q, &qd, &qdd, &g)
                .unwrap()
                .to_vec();
            let grav = generalized_gravity(&dynamics, &mut data, &q, &g)
                .unwrap()
                .to_vec();
            let m = crba(&dynamics, &mut data, &q).unwrap();
            let m: Vec<f64> = (0..n)
                .flat_map(|i| (0..n).map(move |j| (i, j)))
                .map(|ij| m[ij])
                .collect();
            let m_ref: Vec<f64> = s["mass_matrix"]
                .as_array()
                .unwrap()
                .iter()
                .flat_map(floats)
                .collect();
            let here = gap(&tau, &floats(&s["tau"]))
                .max(gap(&grav, &floats(&s["gravity"])))
                .max(gap(&m, &m_ref));
            assert!(
                here < DYNAMICS_REFERENCE,
                "case {k}: differs from Pinocchio by {here:e}"
            );
            worst = worst.max(here);
            samples += 1;
        }
    }
    assert!(
        aims >= 10 && assemblies >= 10 && branched >= 5,
        "{aims} AIMs ({branched} branched), {assemblies} assemblies"
    );
    eprintln!("{samples} samples of {aims} AIM trees ({branched} branched) and {assemblies} assemblies: largest relative difference {worst:.1e}");
}
