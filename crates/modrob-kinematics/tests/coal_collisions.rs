//! Self-collision verdicts equal Pinocchio + coal's on 1,000 sampled postures of
//! several robots: thesis AIMs (the arm of (5.22), the 6-DOF bench arm, the 18-DOF
//! hexapod) and assemblies of IMPROV and the geometric primitive modules. The
//! reference `fixtures/collision/coal-reference.json` was written by
//! `benches/reference/collide_coal.sh` from the URDFs `modrob urdf` writes, over the
//! pair set modrob checks (`modrob collide --list-pairs`); the postures are drawn by
//! splitmix64 from the seed and ranges it records, here as there. Each posture's
//! verdict and colliding pairs must equal coal's; where the script recorded a
//! disagreement, they must equal the script's independent verdict of each pair the
//! two differ on (a linear programme over the convex sets' vertices: see
//! `collide_coal.py`). The least distance of postures apart must equal coal's to
//! `1e-6` more than the largest difference the script recorded for that robot
//! (2.7e-6 on the 3-R arm, 8.7e-7 on the 6-DOF arm, 6.9e-7 on IMPROV, 2.6e-10 on the
//! hexapod, 2.3e-11 on the primitives).

use modrob_aim::cobra::Assembly;
use modrob_aim::{Aim, Catalog, ModuleDb};
use modrob_kinematics::assembly::AssemblyModel;
use modrob_kinematics::collision::{check, CollisionData, CollisionModel};
use modrob_kinematics::{forward_kinematics, Data, Model, Pose};
use serde_json::Value;
use std::path::Path;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// splitmix64's next state and output.
fn splitmix(state: u64) -> (u64, u64) {
    let s = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = s;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    (s, z ^ (z >> 31))
}

/// The postures of `collide_coal.py`: joint `k` uniform in `ranges[k]`.
fn postures(seed: u64, ranges: &[(f64, f64)], n: usize) -> Vec<Vec<f64>> {
    let mut state = seed;
    (0..n)
        .map(|_| {
            ranges
                .iter()
                .map(|&(lo, hi)| {
                    let (s, z) = splitmix(state);
                    state = s;
                    lo + (hi - lo) * ((z >> 11) as f64 * 2f64.powi(-53))
                })
                .collect()
        })
        .collect()
}

enum Robot {
    Aim(Model, Data),
    Assembly(AssemblyModel, Data),
}

impl Robot {
    fn frames(&mut self, q: &[f64]) -> &[Pose] {
        match self {
            Robot::Aim(m, d) => {
                forward_kinematics(m, d, q).unwrap();
                &d.poses
            }
            Robot::Assembly(m, d) => {
                m.forward_data(d, q).unwrap();
                &d.poses
            }
        }
    }
}

fn robot(args: &[String]) -> (CollisionModel, Robot) {
    let arg = |flag: &str| {
        args.iter()
            .position(|a| a == flag)
            .map(|i| root().join(&args[i + 1]))
    };
    if let Some(aim) = arg("--aim") {
        let aim = Aim::parse(&std::fs::read_to_string(aim).unwrap()).unwrap();
        let c = Catalog::thesis();
        let model = Model::new(&aim, &c, 0).unwrap();
        let cm = CollisionModel::from_aim(&aim, &c, &model).unwrap();
        let data = Data::new(&model);
        (cm, Robot::Aim(model, data))
    } else {
        let db = ModuleDb::from_file(&arg("--catalog").unwrap()).unwrap();
        let path = arg("--assembly").unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let assembly = Assembly::from_json_str(&text, "assembly", &db).unwrap();
        let model = AssemblyModel::new(&db, &assembly).unwrap();
        let cm = CollisionModel::from_assembly(&db, &model).unwrap();
        let data = Data::new(&model);
        (cm, Robot::Assembly(model, data))
    }
}

#[test]
fn self_collision_verdicts_equal_coals() {
    let text = std::fs::read_to_string(root().join("fixtures/collision/coal-reference.json"))
        .expect("fixtures/collision/coal-reference.json (benches/reference/collide_coal.sh)");
    let doc: Value = serde_json::from_str(&text).unwrap();
    let mut colliding = 0;
    for r in doc["robots"].as_array().unwrap() {
        let name = r["name"].as_str().unwrap();
        let args: Vec<String> = r["args"]
            .as_array()
            .unwrap()
            .iter()
            .map(|a| a.as_str().unwrap().to_string())
            .collect();
        let (cm, mut robot) = robot(&args);
        assert_eq!(
            cm.self_pairs().len(),
            r["pairs"].as_u64().unwrap() as usize,
            "{name}"
        );
        let ranges: Vec<(f64, f64)> = r["ranges"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
            .collect();
        let rows = r["postures"].as_array().unwrap();
        let qs = postures(r["seed"].as_u64().unwrap(), &ranges, rows.len());
        // posture → the independent verdicts of the pairs coal and modrob differ on
        let independent: Vec<(u64, &Vec<Value>)> = r["disagreements"]
            .as_array()
            .unwrap()
            .iter()
            .map(|d| {
                (
                    d["posture"].as_u64().unwrap(),
                    d["independent"].as_array().unwrap(),
                )
            })
            .collect();
        // the least distances of postures apart differ from coal's by at most what
        // the script recorded
        let recorded_gap = r["max_min_distance_difference"].as_f64().unwrap();
        let mut cd = CollisionData::new(&cm);
        let names = cm.body_names().to_vec();
        for (i, (q, row)) in qs.iter().zip(rows).enumerate() {
            let report = check(&cm, &mut cd, robot.frames(q)).unwrap();
            let mut ours: Vec<[&str; 2]> = report
                .pairs
                .iter()
                .map(|&(a, b)| [names[a].as_str(), names[b].as_str()])
                .collect();
            ours.sort();
            let mut theirs: Vec<[&str; 2]> = row["pairs"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| [p[0].as_str().unwrap(), p[1].as_str().unwrap()])
                .collect();
            colliding += usize::from(!theirs.is_empty());
            if let Some((_, verdicts)) = independent.iter().find(|(p, _)| *p == i as u64) {
                // where coal and modrob differ, the independent test decides
                for v in verdicts.iter() {
                    let pair = [v[0].as_str().unwrap(), v[1].as_str().unwrap()];
                    let meet = v[2]
                        .as_bool()
                        .unwrap_or_else(|| panic!("{name}, posture {i}: {pair:?} undecided"));
                    theirs.retain(|p| *p != pair);
                    if meet {
                        theirs.push(pair);
                    }
                }
                theirs.sort();
                assert_eq!(
                    ours, theirs,
                    "{name}, posture {i} (independent verdict): {q:?}"
                );
                continue;
            }
            assert_eq!(ours, theirs, "{name}, posture {i}: {q:?}");
            if let Some(d) = row["min_distance"].as_f64() {
                if d > 1e-6 {
                    assert!(
                        (report.min_distance - d).abs() < 1e-6 + recorded_gap,
                        "{name}, posture {i}: distance {} against coal's {d}",
                        report.min_distance
                    );
                }
            }
        }
    }
    // the reference is not all of one verdict
    assert!(colliding > 0);
}
