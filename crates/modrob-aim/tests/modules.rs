//! The module model and the CoBRA/Timor JSON readers on the two shipped databases
//! (`fixtures/modules/`, from Timor-python, MIT licence beside them).

use modrob_aim::cobra::{to_json_text, Assembly};
use modrob_aim::module::{Role, Shape};
use modrob_aim::{Catalog, JointKind, ModuleDb};
use proptest::prelude::*;
use std::path::{Path, PathBuf};

fn db_path(name: &str) -> PathBuf {
    Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/modules"
    ))
    .join(name)
    .join("modules.json")
}

/// The first difference between two module lists, small enough to print.
fn first_difference(a: &[modrob_aim::Module], b: &[modrob_aim::Module]) -> Option<String> {
    if a.len() != b.len() {
        return Some(format!("{} modules against {}", a.len(), b.len()));
    }
    for (x, y) in a.iter().zip(b) {
        if x.header != y.header {
            return Some(format!("{:?} against {:?}", x.header, y.header));
        }
        for (p, q) in x.bodies.iter().zip(&y.bodies) {
            if p != q {
                return Some(format!("module {}: {p:?}\nagainst {q:?}", x.id()));
            }
        }
        for (p, q) in x.joints.iter().zip(&y.joints) {
            if p != q {
                return Some(format!("module {}: {p:?}\nagainst {q:?}", x.id()));
            }
        }
        if x != y {
            return Some(format!("module {} differs in its counts", x.id()));
        }
    }
    None
}

fn db(name: &str) -> ModuleDb {
    ModuleDb::from_file(&db_path(name)).unwrap()
}

#[test]
fn improv_reads_completely() {
    let d = db("IMPROV");
    assert_eq!(d.name, "IMPROV");
    assert_eq!(d.modules.len(), 16);
    assert!(d.warnings.is_empty(), "{:?}", d.warnings);
    assert_eq!(d.ignore_collisions.as_deref(), Some("rigid_via_joint"));
    let pb21 = d.module("21").unwrap();
    assert_eq!(
        (pb21.bodies.len(), pb21.joints.len(), pb21.dof()),
        (3, 2, 2)
    );
    assert_eq!(pb21.joints[0].gear_ratio, 160.0);
    assert_eq!(pb21.joints[0].limits.upper, 2.9671);
    assert_eq!(pb21.role(), Role::Joint);
    assert_eq!(d.module("1").unwrap().role(), Role::Base);
    assert_eq!(d.module("101").unwrap().role(), Role::EndEffector);
    assert_eq!(d.module("4").unwrap().role(), Role::Link);
    // every mesh resolves to a file beside the database
    let mut meshes = 0;
    for m in &d.modules {
        for b in &m.bodies {
            for g in b.visual.iter().chain(&b.collision) {
                if let Shape::Mesh { resolved, .. } = &g.shape {
                    assert!(resolved.is_file(), "{}", resolved.display());
                    meshes += 1;
                }
            }
        }
    }
    assert!(meshes > 10);
}

#[test]
fn primitives_read_completely_with_infinite_limits() {
    let d = db("geometric_primitive_modules");
    assert_eq!(d.modules.len(), 10);
    assert!(d.warnings.is_empty(), "{:?}", d.warnings);
    let j1 = d.module("J1").unwrap();
    assert_eq!(j1.joints[0].kind, JointKind::Prismatic);
    assert_eq!(j1.joints[0].limits.torque, f64::INFINITY);
    assert_eq!(d.module("J2").unwrap().joints[0].kind, JointKind::Revolute);
}

#[test]
fn databases_round_trip_through_their_json() {
    for name in ["IMPROV", "geometric_primitive_modules"] {
        let d = db(name);
        let text = to_json_text(&d.to_json());
        let again = ModuleDb::from_json_str(&text, &db_path(name).display().to_string()).unwrap();
        assert_eq!(first_difference(&again.modules, &d.modules), None, "{name}");
        assert_eq!(again, d, "{name}");
    }
}

#[test]
fn unknown_fields_are_warnings_with_their_path() {
    let src = std::fs::read_to_string(db_path("geometric_primitive_modules")).unwrap();
    let src = src.replacen("\"mass\"", "\"colour\": \"red\", \"mass\"", 1);
    let d = ModuleDb::from_json_str(&src, "x/modules.json").unwrap();
    assert_eq!(d.warnings.len(), 1, "{:?}", d.warnings);
    assert!(
        d.warnings[0].contains("modules[0].bodies[0].colour")
            && d.warnings[0].contains("module `J1`"),
        "{}",
        d.warnings[0]
    );
}

#[test]
fn errors_name_module_body_connector_and_path() {
    let src = std::fs::read_to_string(db_path("IMPROV")).unwrap();
    let bad = src.replacen("\"gender\": \"m\"", "\"gender\": \"x\"", 1);
    let e = ModuleDb::from_json_str(&bad, "IMPROV/modules.json")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("modules[0].bodies[0].connectors[1].gender")
            && e.contains("module `1`, body `1`, connector `base_out`"),
        "{e}"
    );
    let bad = src.replacen("\"mass\": 0.347", "\"mass\": -0.347", 1);
    let e = ModuleDb::from_json_str(&bad, "f").unwrap_err().to_string();
    assert!(
        e.contains("modules[1].bodies[0].mass") && e.contains("module `101`"),
        "{e}"
    );
    let bad = src.replacen("\"parent\": \"21_body_1\"", "\"parent\": \"nobody\"", 1);
    let e = ModuleDb::from_json_str(&bad, "f").unwrap_err().to_string();
    assert!(
        e.contains("joint `21_joint_1`") && e.contains("no body `nobody`"),
        "{e}"
    );
}

#[test]
fn thesis_modules_are_instances_of_the_one_model() {
    let c = Catalog::thesis();
    for name in ["L", "B"] {
        let link = c.link(name).unwrap();
        let module = link.module();
        assert_eq!(module.bodies.len(), 1);
        assert_eq!(module.bodies[0].connectors.len(), link.port_count());
        let g = module.rotation_group().unwrap();
        assert_eq!(g.order(), link.rotation_group().order(), "{name}");
        assert_eq!(
            g.port_group().elements(),
            link.rotation_group().port_group().elements(),
            "{name}"
        );
    }
    let r = c.joint("R").unwrap().module();
    assert_eq!((r.bodies.len(), r.joints.len(), r.dof()), (2, 1, 1));
    let cyl = c.joint("C").unwrap().module();
    assert_eq!(cyl.dof(), 2);
}

#[test]
fn real_modules_get_groups_from_connector_geometry() {
    // A link's two connectors differ in gender (and type): nothing maps one onto the
    // other, so only the identity permutes them; the base's `base` connector too.
    for name in ["IMPROV", "geometric_primitive_modules"] {
        for m in &db(name).modules {
            let g = m.rotation_group().unwrap();
            assert_eq!(g.port_group().order(), 1, "{name} {}", m.id());
        }
    }
    // Two alike connectors facing away from each other along z: the half turn about
    // x that swaps them (and flips both frames' x... only if the keys agree).
    let src = r#"{"modules": [{"header": {"ID": "sym"}, "bodies": [{"ID": "b", "mass": 1.0,
        "r_com": [0, 0, 0], "inertia": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
        "connectors": [
          {"ID": "up", "pose": [[1,0,0,0],[0,1,0,0],[0,0,1,0.1],[0,0,0,1]], "gender": "h", "type": "t", "size": [1]},
          {"ID": "down", "pose": [[1,0,0,0],[0,-1,0,0],[0,0,-1,-0.1],[0,0,0,1]], "gender": "h", "type": "t", "size": [1]}
        ]}]}]}"#;
    let d = ModuleDb::from_json_str(src, "sym.json").unwrap();
    let g = d.modules[0].rotation_group().unwrap();
    assert_eq!(g.order(), 2);
    // and with different sizes they are told apart
    let d =
        ModuleDb::from_json_str(&src.replacen("\"size\": [1]", "\"size\": [2]", 1), "s").unwrap();
    assert_eq!(d.modules[0].rotation_group().unwrap().order(), 1);
}

#[test]
fn serial_assemblies_round_trip() {
    let d = db("geometric_primitive_modules");
    let a = Assembly::serial(&d, &["base", "J1", "i_15", "J2", "eef"]).unwrap();
    let text = a.to_json().to_string();
    let b = Assembly::from_json_str(&text, "a.json", &d).unwrap();
    assert_eq!(a, b);
    // Timor's own example assembly (its README)
    let timor = r#"{"moduleSet": "geometric_primitive_modules",
 "moduleOrder": ["base", "J1", "i_15", "J1", "i_30", "J1", "eef"],
 "moduleConnection": [[2, "8-0", 1, "J1_distal"], [6, "robot2eef", 5, "J1_distal"],
                      [1, "J1_proximal", 0, "base2robot"], [5, "J1_proximal", 4, "8-1"],
                      [4, "8-0", 3, "J1_distal"], [3, "J1_proximal", 2, "8-1"]],
 "baseConnection": [[0, "base", 0]],
 "basePose": [[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]]}"#;
    let a = Assembly::from_json_str(timor, "t.json", &d).unwrap();
    assert_eq!(a.connections.len(), 6);
    let e = Assembly::from_json_str(&timor.replace("\"8-0\", 1", "\"8-1\", 1"), "t.json", &d)
        .unwrap_err()
        .to_string();
    assert!(e.contains("do not mate"), "{e}");
    let e = Assembly::from_json_str(
        &timor.replace("[2, \"8-0\", 1, \"J1_distal\"], ", ""),
        "t.json",
        &d,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("not connected"), "{e}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Byte mutations of a real database never panic the reader: each is read (with
    /// warnings, perhaps) or refused with a message that names the file.
    #[test]
    fn mutated_databases_never_panic(
        which in 0usize..2,
        edits in proptest::collection::vec((any::<proptest::sample::Index>(), any::<u8>(), 0u8..3), 1..6),
    ) {
        let name = ["IMPROV", "geometric_primitive_modules"][which];
        let mut bytes = std::fs::read(db_path(name)).unwrap();
        for (at, byte, op) in edits {
            let i = at.index(bytes.len().max(1)).min(bytes.len().saturating_sub(1));
            match op {
                0 => bytes[i] = byte,
                1 => { bytes.remove(i); }
                _ => bytes.insert(i, byte),
            }
        }
        if let Ok(text) = String::from_utf8(bytes) {
            match ModuleDb::from_json_str(&text, "mutant.json") {
                Ok(d) => {
                    // whatever was read writes back and reads again to the same
                    let again = ModuleDb::from_json_str(&to_json_text(&d.to_json()), "mutant.json")
                        .map_err(|e| TestCaseError::fail(e.to_string()))?;
                    prop_assert_eq!(first_difference(&again.modules, &d.modules), None);
                }
                Err(e) => prop_assert!(e.to_string().starts_with("mutant.json")),
            }
        }
    }

    /// Numbers swapped for anything in a field the format checks are refused or read,
    /// never accepted out of range: masses stay ≥ 0, limits ordered, lengths > 0.
    #[test]
    fn read_numbers_are_in_range(x in prop_oneof![Just(-1.0f64), Just(0.0), Just(1e300), -10.0f64..10.0]) {
        let src = std::fs::read_to_string(db_path("geometric_primitive_modules")).unwrap();
        let text = src.replacen("\"mass\": ", &format!("\"mass\": {x:?}, \"x_mass\": "), 1);
        if let Ok(d) = ModuleDb::from_json_str(&text, "m.json") {
            for m in &d.modules {
                for b in &m.bodies {
                    prop_assert!(b.inertia.mass >= 0.0);
                }
                for j in &m.joints {
                    prop_assert!(j.limits.lower <= j.limits.upper);
                }
            }
        }
    }
}

/// `len(Science2019(db, …))` for the settings recorded in
/// `fixtures/modules/timor-reference.json` by `bash benches/reference/timor_modules.sh`
/// (Timor-python 1.1.1), and the listing's length equal to the count.
#[test]
fn liu_counts_equal_timors() {
    use modrob_aim::liu::LiuRules;
    let text = std::fs::read_to_string(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/modules/timor-reference.json"
    )))
    .unwrap();
    let doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    let cases = doc["liu"].as_array().unwrap();
    assert!(cases.len() >= 10);
    for case in cases {
        let d = db(case["db"].as_str().unwrap());
        let a = &case["args"];
        let get =
            |k: &str, default: usize| a.get(k).map_or(default, |v| v.as_u64().unwrap() as usize);
        let rules = LiuRules {
            min_dof: get("min_dof", 0),
            max_dof: get("max_dof", 6),
            min_links_between_joints: get("min_links_between_joints", 0),
            max_links_between_joints: get("max_links_between_joints", 3),
            max_links_before_first_joint: get("max_links_before_first_joint", 0),
            max_links_after_last_joint: get("max_links_after_last_joint", 0),
        };
        let space = rules.space(&d).unwrap();
        let want = case["count"].as_u64().unwrap() as u128;
        assert_eq!(space.count().unwrap(), want, "{case}");
        if want <= 20_000 {
            let mut listed = 0u128;
            let mut seen = std::collections::HashSet::new();
            space.for_each(|chain| {
                listed += 1;
                assert!(seen.insert(chain.to_vec()), "listed twice: {chain:?}");
                true
            });
            assert_eq!(listed, want, "{case}");
            // canonical forms over the listing agree with the count over the
            // merged database (every Liu module's group fixes its connectors)
            let (n, method) = space.distinct_robots(u128::MAX).unwrap().unwrap();
            assert_eq!(method, modrob_aim::liu::DistinctMethod::CanonicalForms);
            assert_eq!(n, rules.distinct(&d).unwrap(), "{case}");
            let (m, method) = space.distinct_robots(0).unwrap().unwrap();
            assert_eq!(method, modrob_aim::liu::DistinctMethod::MergedModules);
            assert_eq!(m, n, "{case}");
        }
        assert!(rules.distinct(&d).unwrap() <= want);
    }
}

/// Every reference assembly goes to the AIM of its bodies and back unchanged (the
/// base connector found again as the free `base` one, each connection written with
/// its lower instance first).
#[test]
fn assemblies_round_trip_through_the_aim_of_their_bodies() {
    let text = std::fs::read_to_string(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/modules/timor-reference.json"
    )))
    .unwrap();
    let doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    for case in doc["assemblies"].as_array().unwrap() {
        let d = db(case["db"].as_str().unwrap());
        let a = Assembly::from_json_str(&case["assembly"].to_string(), "case", &d).unwrap();
        let aim = a.to_aim(&d).unwrap();
        let bodies: usize = a
            .modules
            .iter()
            .map(|id| d.module(id).unwrap().bodies.len())
            .sum();
        assert_eq!(aim.link_count(), bodies);
        let joints: usize = a
            .modules
            .iter()
            .map(|id| d.module(id).unwrap().joints.len())
            .sum();
        assert_eq!(aim.joint_count(), joints + a.connections.len());
        // the text form reads back to the same AIM
        let again = modrob_aim::Aim::parse(&aim.to_text()).unwrap();
        assert_eq!(again, aim);
        let b = Assembly::from_aim(&d, &again, &a.module_set, &a.base_pose).unwrap();
        // a connection is an unordered pair: the AIM writes the lower instance first
        let mut a = a;
        for c in &mut a.connections {
            if c.module_a > c.module_b {
                std::mem::swap(&mut c.module_a, &mut c.module_b);
                std::mem::swap(&mut c.connector_a, &mut c.connector_b);
            }
        }
        assert_eq!(b, a);
    }
}
