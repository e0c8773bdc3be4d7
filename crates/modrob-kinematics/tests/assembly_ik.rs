//! The NIK of an assembly of real modules (`AssemblyModel::solve_ik`): the Newton
//! scheme of `solve_ik` on the assembly's forward model, within the joints' position
//! limits. Targets are TCP poses of the assemblies of the Timor reference fixture (both
//! shipped databases) at random joint values within the limits, so every target is
//! reachable inside the limits.

use modrob_aim::cobra::Assembly;
use modrob_aim::ModuleDb;
use modrob_kinematics::assembly::AssemblyModel;
use modrob_kinematics::{Data, IkOptions, IkTarget};
use rand::SeedableRng;
use std::path::Path;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// The assemblies of the Timor reference fixture with their databases.
fn assemblies() -> Vec<(String, ModuleDb, Assembly)> {
    let text =
        std::fs::read_to_string(root().join("fixtures/modules/timor-reference.json")).unwrap();
    let doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    doc["assemblies"]
        .as_array()
        .unwrap()
        .iter()
        .map(|case| {
            let name = case["db"].as_str().unwrap().to_string();
            let db =
                ModuleDb::from_file(&root().join(format!("fixtures/modules/{name}/modules.json")))
                    .unwrap();
            let a = Assembly::from_json_str(&case["assembly"].to_string(), "case", &db).unwrap();
            (name, db, a)
        })
        .collect()
}

fn within_limits(model: &AssemblyModel, q: &[f64]) -> bool {
    model.limit_violations(q).is_empty()
}

/// Joint values drawn within the limits (rotations without limits in [−π, π]).
fn sample(model: &AssemblyModel, rng: &mut rand_chacha::ChaCha8Rng) -> Vec<f64> {
    model
        .variables
        .iter()
        .map(|&(_, _, lo, hi)| modrob_kinematics::sample::closed(rng, lo.max(-3.0), hi.min(3.0)))
        .collect()
}

#[test]
fn reaches_tcp_positions_and_poses_within_the_limits() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let (mut positions, mut poses) = (0, 0);
    for (name, db, a) in assemblies() {
        let model = AssemblyModel::new(&db, &a).unwrap();
        if model.dof() == 0 {
            continue;
        }
        let mut data = Data::new(&model);
        for k in 0..3 {
            let q = sample(&model, &mut rng);
            let g = model.forward(&q).unwrap()[model.tcp];
            let mut targets = vec![IkTarget::Position(g.translation.vector)];
            if model.dof() >= 6 {
                targets.push(IkTarget::Pose(g));
            }
            for target in targets {
                let options = IkOptions {
                    seed: k,
                    ..IkOptions::default()
                };
                let s = model.solve_ik(&mut data, &target, None, &options).unwrap();
                assert!(
                    s.converged,
                    "{name} {:?}: {target:?} from {q:?}: residual {}",
                    a.modules, s.residual
                );
                assert!(within_limits(&model, &s.angles), "{:?}", s.angles);
                // data holds the kinematics at the answer
                let at = data.poses[model.tcp].translation.vector;
                let err = match target {
                    IkTarget::Position(p) => (at - p).norm(),
                    IkTarget::Pose(p) => (at - p.translation.vector).norm(),
                };
                assert!(err < 1e-5, "{err}");
                match target {
                    IkTarget::Position(_) => positions += 1,
                    IkTarget::Pose(_) => poses += 1,
                }
            }
        }
    }
    assert!(positions >= 30 && poses >= 3, "{positions} {poses}");
}

#[test]
fn answers_stay_within_the_limits_for_any_target_and_start() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    for (_, db, a) in assemblies().into_iter().take(8) {
        let model = AssemblyModel::new(&db, &a).unwrap();
        if model.dof() == 0 {
            continue;
        }
        let mut data = Data::new(&model);
        for _ in 0..3 {
            // far and near targets; a start outside the limits
            let t = nalgebra::Vector3::new(
                modrob_kinematics::sample::closed(&mut rng, -2.0, 2.0),
                modrob_kinematics::sample::closed(&mut rng, -2.0, 2.0),
                modrob_kinematics::sample::closed(&mut rng, -0.5, 2.0),
            );
            let start: Vec<f64> = model.variables.iter().map(|v| v.3 + 1.0).collect();
            let options = IkOptions {
                restarts: 2,
                ..IkOptions::default()
            };
            let s = model
                .solve_ik(&mut data, &IkTarget::Position(t), Some(&start), &options)
                .unwrap();
            assert!(within_limits(&model, &s.angles), "{:?}", s.angles);
            assert!(s.residual.is_finite());
        }
    }
}

#[test]
fn bad_input_is_an_error() {
    let (_, db, a) = assemblies().swap_remove(0);
    let model = AssemblyModel::new(&db, &a).unwrap();
    let mut data = Data::new(&model);
    let o = IkOptions::default();
    let nan = IkTarget::Position(nalgebra::Vector3::new(f64::NAN, 0.0, 0.0));
    assert!(model.solve_ik(&mut data, &nan, None, &o).is_err());
    let short = vec![0.0; model.dof() + 1];
    let t = IkTarget::Position(nalgebra::Vector3::zeros());
    let e = model.solve_ik(&mut data, &t, Some(&short), &o).unwrap_err();
    assert!(e.to_string().contains("joint"), "{e}");
}
