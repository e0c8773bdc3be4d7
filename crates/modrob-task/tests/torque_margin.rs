//! The load a task holds (issue #22, item 5): `[load]` (gravity, a payload at the end
//! frame) and `[workspace_check] max_torque_ratio`, on the thesis' prisms with
//! masses and torque-limited joints (`fixtures/catalogs/thesis-masses.toml`) and on
//! the IMPROV module database.

use modrob_aim::module::ModuleDb;
use modrob_aim::Catalog;
use modrob_kinematics::dynamics::{rnea, DynamicsData, DynamicsModel, SpatialInertia};
use modrob_kinematics::{forward_kinematics, Data, Model, Pose};
use modrob_task::space::Problem;
use modrob_task::spec::TaskFile;
use nalgebra::{Matrix3, Point3, Vector3};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures");

fn masses() -> Catalog {
    Catalog::from_file(std::path::Path::new(&format!(
        "{ROOT}/catalogs/thesis-masses.toml"
    )))
    .unwrap()
}

/// Example 6.6's points, three torque-limited revolute joints (40 N·m), a 0.5 kg
/// payload 0.2 off the end frame's origin, and `check` in `[workspace_check]`.
fn task(check: &str) -> TaskFile {
    let src = format!(
        "[structure]\njoints = [\"Rl\", \"Rl\", \"Rl\"]\n\n[workspace_check]\n{check}\n\n[load]\npayload = 0.5\npayload_com = [0.0, 0.2, 0.0]\n"
    );
    TaskFile::parse(&src, "hold.toml").unwrap()
}

/// The torques that hold the robot of `aim` and the payload still at `q`, by an
/// independent path: the payload's point mass added to the last body's inertia and
/// the recursive Newton–Euler algorithm at rest.
fn holding_torques(aim: &modrob_aim::Aim, c: &Catalog, q: &[f64]) -> Vec<f64> {
    let model = Model::new(aim, c, 0).unwrap();
    let dynamics = DynamicsModel::from_model(&model, c).unwrap();
    let mut data = DynamicsData::new(&dynamics);
    let zero = vec![0.0; q.len()];
    let g = Vector3::new(0.0, 0.0, -9.81);
    rnea(&dynamics, &mut data, q, &zero, &zero, &g).unwrap();
    // the last body's pose in the base frame: the chain of its placements at q
    let mut bodies = dynamics.bodies().to_vec();
    let mut world = vec![Pose::identity(); bodies.len()];
    for (i, b) in bodies.iter().enumerate() {
        world[i] = b.parent.map_or(Pose::identity(), |p| world[p]) * data.placements[i];
    }
    let mut k = Data::new(&model);
    forward_kinematics(&model, &mut k, q).unwrap();
    let end = *model
        .end_links()
        .iter()
        .find(|&&e| e != model.base())
        .unwrap();
    let centre = k.poses[end] * Point3::new(0.0, 0.2, 0.0);
    let last = bodies.len() - 1;
    let local = world[last].inverse_transform_point(&centre).coords;
    bodies[last].inertia += SpatialInertia::from_com(0.5, &local, &Matrix3::zeros());
    let loaded = DynamicsModel::new(bodies).unwrap();
    let mut data = DynamicsData::new(&loaded);
    rnea(&loaded, &mut data, q, &zero, &zero, &g)
        .unwrap()
        .to_vec()
}

#[test]
fn chosen_postures_hold_the_load_and_the_requirement_bites() {
    let c = masses();
    let hold = task("max_torque_ratio = 1.0");
    let report = task("");
    let p_hold = Problem::new(hold.acef(&c).unwrap(), &hold.structure).unwrap();
    let p_report = Problem::new(report.acef(&c).unwrap(), &report.structure).unwrap();
    let (mut checked, mut over, mut held) = (0, 0, 0);
    let configurations = p_hold.configurations();
    // a spread sample of the space (every configuration takes minutes in debug)
    for conf in configurations.iter().step_by(configurations.len() / 60 + 1) {
        let aim = p_hold.aim(conf).unwrap();
        let e_hold = p_hold.acef().evaluate(&aim).unwrap();
        let e_report = p_report.acef().evaluate(&aim).unwrap();
        assert_eq!(e_hold.torque_ratios.len(), e_hold.points.len());
        for (i, p) in e_report.points.iter().enumerate() {
            let Some(r) = e_report.torque_ratios[i] else {
                assert!(!p.reached());
                continue;
            };
            // the reported ratio is the one of the torques found independently
            let tau = holding_torques(&aim, &c, &p.angles);
            let want = tau.iter().map(|t| t.abs() / 40.0).fold(0.0, f64::max);
            assert!((r - want).abs() < 1e-9, "{aim}: ratio {r}, RNEA {want}");
            over += usize::from(r > 1.0);
            checked += 1;
        }
        for (i, p) in e_hold.points.iter().enumerate() {
            if p.reached() {
                let r = e_hold.torque_ratios[i].unwrap();
                assert!(r <= 1.0, "{aim}: a chosen posture needs {r} of the limits");
                held += 1;
            }
        }
    }
    assert!(checked > 20, "only {checked} reached points sampled");
    assert!(held > 0, "no point reached while holding the load");
    assert!(
        over > 0,
        "no posture exceeds the limits: the requirement is not tested"
    );
}

#[test]
fn the_optimum_changes_when_the_load_must_be_held() {
    let c = masses();
    let best = |f: &TaskFile| {
        let p = Problem::new(f.acef(&c).unwrap(), &f.structure).unwrap();
        let confs = p.configurations();
        confs
            .iter()
            .step_by(97)
            .map(|conf| {
                let aim = p.aim(conf).unwrap();
                (p.acef().evaluate(&aim).unwrap(), aim)
            })
            .max_by(|a, b| a.0.psi.total_cmp(&b.0.psi))
            .unwrap()
    };
    let (free, _) = best(&task(""));
    let (held, aim) = best(&task("max_torque_ratio = 1.0"));
    assert!(free.psi > 0.0 && held.psi > 0.0);
    assert!(
        free.worst_torque_ratio().unwrap() > 1.0,
        "the unconstrained optimum holds the load: nothing to show"
    );
    assert!(held.worst_torque_ratio().unwrap() <= 1.0, "{aim}");
    assert!(held.psi < free.psi);
}

#[test]
fn a_load_over_the_improv_modules_is_held_collision_free() {
    let db = ModuleDb::from_file(std::path::Path::new(&format!(
        "{ROOT}/modules/IMPROV/modules.json"
    )))
    .unwrap();
    let base = std::fs::read_to_string(format!("{ROOT}/tasks/improv-points.toml")).unwrap();
    let file = |extra: &str| TaskFile::parse(&format!("{base}\n{extra}"), "improv.toml").unwrap();
    let catalog = Catalog::thesis();
    let strict = file("[workspace_check]\ncollision_free = true\nmax_torque_ratio = 0.5\n\n[load]\npayload = 15.0\n");
    let loose = file("[load]\npayload = 15.0\n");
    let a_strict = strict.module_acef(&catalog).unwrap();
    let a_loose = loose.module_acef(&catalog).unwrap();
    let space = strict.module_structure().unwrap().candidates(&db).unwrap();
    let (mut reached, mut refused) = (0, 0);
    for a in &space.assemblies {
        let robot = a_strict.module_robot(&db, a).unwrap();
        let e = a_strict.evaluate_robot(&robot).unwrap();
        let l = a_loose
            .evaluate_robot(&a_loose.module_robot(&db, a).unwrap())
            .unwrap();
        let model = modrob_task::modules::candidate_model(&db, a).unwrap();
        let cm = modrob_kinematics::collision::CollisionModel::from_assembly(&db, &model).unwrap();
        let mut cd = modrob_kinematics::collision::CollisionData::new(&cm);
        for (i, p) in e.points.iter().enumerate() {
            if !p.reached() {
                continue;
            }
            reached += 1;
            assert!(e.torque_ratios[i].unwrap() <= 0.5);
            let poses = model.forward(&p.angles).unwrap();
            let r = modrob_kinematics::collision::check(&cm, &mut cd, &poses).unwrap();
            assert!(
                r.collision_free(),
                "{:?}: a chosen posture collides",
                a.modules
            );
        }
        refused += l
            .torque_ratios
            .iter()
            .flatten()
            .filter(|&&r| r > 0.5)
            .count();
    }
    assert!(
        reached > 0 && refused > 0,
        "reached {reached}, over 0.5 without the requirement {refused}"
    );
}

#[test]
fn bad_loads_are_named() {
    let bad = |src: &str, want: &str| {
        let e = TaskFile::parse(src, "t.toml").err().map(|e| e.to_string());
        let e = e.unwrap_or_else(|| panic!("{src}: accepted"));
        assert!(e.contains(want), "{src}: {e}");
    };
    bad("[load]\npayload = -1.0\n", "payload = -1");
    bad("[load]\ngravity = [0.0, nan, -9.81]\n", "gravity");
    bad("[load]\npayload_com = [0.0, 0.0, inf]\n", "payload_com");
    bad("[load]\nmass = 2.0\n", "mass");
    bad(
        "[workspace_check]\nmax_torque_ratio = 0.0\n",
        "max_torque_ratio",
    );
    bad(
        "[workspace_check]\nmax_torque_ratio = -2.0\n",
        "max_torque_ratio",
    );
    // the built-in catalog's joints have no torque limits: no ratio to read
    let f = TaskFile::parse("[load]\npayload = 1.0\n", "t.toml").unwrap();
    let e = f.acef(&Catalog::thesis()).unwrap_err().to_string();
    assert!(e.contains("torque limit"), "{e}");
}
