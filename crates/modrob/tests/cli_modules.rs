//! The command line over real module databases (`fixtures/modules/`): fk, jacobian,
//! ik and urdf of CoBRA assemblies, and Liu's enumeration.

mod common;
use common::{json, modrob};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

fn path(rel: &str) -> String {
    format!("{ROOT}/{rel}")
}

fn improv() -> String {
    path("fixtures/modules/IMPROV/modules.json")
}

/// The reference case of `timor-reference.json` whose assembly is the fixture.
fn reference_for(assembly: &str) -> serde_json::Value {
    let doc: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(path("fixtures/modules/timor-reference.json")).unwrap(),
    )
    .unwrap();
    let a: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path(assembly)).unwrap()).unwrap();
    doc["assemblies"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["assembly"] == a)
        .cloned()
        .expect("the fixture assembly is a reference case")
}

#[test]
fn fk_json_equals_timor_for_the_fixture_assembly() {
    let case = reference_for("fixtures/modules/assemblies/improv-6dof.json");
    // the reference's joints are in moduleOrder here (a chain), as modrob takes them
    let q: Vec<String> = case["q"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| format!("{}", x.as_f64().unwrap()))
        .collect();
    let q = q.join(",");
    let asm = path("fixtures/modules/assemblies/improv-6dof.json");
    let db = improv();
    let v = json(&[
        "fk",
        "--catalog",
        &db,
        "--assembly",
        &asm,
        "--angles",
        &q,
        "--json",
    ]);
    let bodies = v["bodies"].as_array().unwrap();
    assert_eq!(bodies.len(), case["bodies"].as_array().unwrap().len());
    for want in case["bodies"].as_array().unwrap() {
        let got = bodies
            .iter()
            .find(|b| b["module"] == want["module"] && b["body"] == want["body"])
            .expect("every Timor body is printed");
        for i in 0..4 {
            for j in 0..4 {
                let (a, b) = (
                    got["transform"][i][j].as_f64().unwrap(),
                    want["transform"][i][j].as_f64().unwrap(),
                );
                assert!((a - b).abs() < 1e-9, "{want}");
            }
        }
    }
    for i in 0..4 {
        for j in 0..4 {
            let (a, b) = (
                v["tcp"][i][j].as_f64().unwrap(),
                case["tcp"][i][j].as_f64().unwrap(),
            );
            assert!((a - b).abs() < 1e-9);
        }
    }
}

#[test]
fn ik_reaches_a_reachable_point_within_the_limits() {
    let asm = path("fixtures/modules/assemblies/improv-6dof.json");
    let db = improv();
    let q = "0.3,-0.4,0.5,0.2,-0.6,0.1";
    let fk = json(&[
        "fk",
        "--catalog",
        &db,
        "--assembly",
        &asm,
        "--angles",
        q,
        "--json",
    ]);
    let t: Vec<String> = (0..3)
        .map(|i| format!("{}", fk["tcp"][i][3].as_f64().unwrap()))
        .collect();
    let target = t.join(",");
    let v = json(&[
        "ik",
        "--catalog",
        &db,
        "--assembly",
        &asm,
        "--target",
        &target,
        "--json",
    ]);
    assert_eq!(v["converged"], true, "{v}");
    let angles: Vec<f64> = v["angles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!(angles.iter().all(|a| a.abs() <= 2.9671), "{angles:?}");
    let back = json(&[
        "fk",
        "--catalog",
        &db,
        "--assembly",
        &asm,
        "--angles",
        &angles
            .iter()
            .map(|a| a.to_string())
            .collect::<Vec<_>>()
            .join(","),
        "--json",
    ]);
    for i in 0..3 {
        let d = back["tcp"][i][3].as_f64().unwrap() - fk["tcp"][i][3].as_f64().unwrap();
        assert!(d.abs() < 1e-5, "{d}");
    }
}

#[test]
fn jacobian_matches_finite_differences_of_fk() {
    let asm = path("fixtures/modules/assemblies/primitives-3dof.json");
    let db = path("fixtures/modules/geometric_primitive_modules/modules.json");
    let q = [0.01, 0.7, 0.02];
    let s = |q: &[f64]| {
        q.iter()
            .map(|x| x.to_string())
            .collect::<Vec<_>>()
            .join(",")
    };
    let j = json(&[
        "jacobian",
        "--catalog",
        &db,
        "--assembly",
        &asm,
        "--angles",
        &s(&q),
        "--json",
    ]);
    let fk = |q: &[f64]| {
        json(&[
            "fk",
            "--catalog",
            &db,
            "--assembly",
            &asm,
            "--angles",
            &s(q),
            "--json",
        ])
    };
    let p =
        |v: &serde_json::Value| -> [f64; 3] { [0, 1, 2].map(|i| v["tcp"][i][3].as_f64().unwrap()) };
    let p0 = p(&fk(&q));
    let h = 1e-6;
    for c in 0..3 {
        let mut q1 = q;
        q1[c] += h;
        let p1 = p(&fk(&q1));
        // the TCP origin's velocity: v + w × p
        let col: Vec<f64> = (0..6)
            .map(|r| j["spatial"][r][c].as_f64().unwrap())
            .collect();
        let (v, w) = ([col[0], col[1], col[2]], [col[3], col[4], col[5]]);
        let wxp = [
            w[1] * p0[2] - w[2] * p0[1],
            w[2] * p0[0] - w[0] * p0[2],
            w[0] * p0[1] - w[1] * p0[0],
        ];
        for r in 0..3 {
            let fd = (p1[r] - p0[r]) / h;
            assert!(
                (fd - (v[r] + wxp[r])).abs() < 1e-4,
                "joint {c} row {r}: {fd} against {}",
                v[r] + wxp[r]
            );
        }
    }
}

#[test]
fn urdf_carries_masses_geometry_and_limits() {
    let asm = path("fixtures/modules/assemblies/improv-6dof.json");
    let db = improv();
    let (ok, out, err) = modrob(&["urdf", "--catalog", &db, "--assembly", &asm]);
    assert!(ok, "{err}");
    assert_eq!(out.matches("type=\"revolute\"").count(), 6);
    assert_eq!(out.matches("upper=\"2.9671\"").count(), 6);
    assert!(out.contains("<mass value=\"3.9\"/>"));
    assert!(out.contains("<sphere radius=\"0.09\"/>"));
}

/// `enumerate --liu --count --json` on Timor's documented example: IMPROV, 1–3 DOF,
/// at most one link between joints.
fn timor_example_count() -> serde_json::Value {
    json(&[
        "enumerate",
        "--catalog",
        &improv(),
        "--liu",
        "--min-dof",
        "1",
        "--max-dof",
        "3",
        "--max-links-between-joints",
        "1",
        "--count",
        "--json",
    ])
}

#[test]
fn liu_count_is_timors_example() {
    let db = improv();
    let v = timor_example_count();
    assert_eq!(v["liu"], 16);
    // PB22 and PB24 are the same hardware under two IDs
    assert_eq!(v["distinct"], 12);
    let (ok, out, err) = modrob(&[
        "enumerate",
        "--catalog",
        &db,
        "--liu",
        "--min-dof",
        "1",
        "--max-dof",
        "3",
        "--max-links-between-joints",
        "1",
        "--list",
    ]);
    assert!(ok, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 16);
    // each line is an assembly that fk reads
    let dir = std::env::temp_dir().join(format!("modrob-liu-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let a = dir.join("a.json");
    std::fs::write(&a, lines[15]).unwrap();
    let v = json(&[
        "fk",
        "--catalog",
        &db,
        "--assembly",
        a.to_str().unwrap(),
        "--json",
    ]);
    assert!(v["bodies"].as_array().unwrap().len() >= 3);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn draw_writes_an_improv_robot_with_its_meshes() {
    let dir = std::env::temp_dir().join(format!("modrob-cli-draw-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let assembly = path("fixtures/modules/assemblies/improv-upright.json");
    let svg = dir.join("robot.svg");
    let v = json(&[
        "draw",
        "--catalog",
        &improv(),
        "--assembly",
        &assembly,
        "--angles",
        "0.6,0.8,1.6,0,1.2,0",
        "--view",
        "front",
        "-o",
        svg.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["kind"], "assembly");
    let text = std::fs::read_to_string(&svg).unwrap();
    // the L9 link (module 15) is its STL mesh: thousands of triangles
    let l9: usize = text
        .split("<g ")
        .filter(|g| g.contains("(`15`, L9), body `15`"))
        .map(|g| g.matches("<polygon").count())
        .sum();
    assert!(l9 > 1000, "{l9} triangles of L9");
    // AIM-only flags are refused with a reason
    let (ok, _, err) = modrob(&[
        "draw",
        "--catalog",
        &improv(),
        "--assembly",
        &assembly,
        "--graph",
        "-o",
        svg.to_str().unwrap(),
    ]);
    assert!(!ok && err.contains("are for AIMs"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// The chains of a Liu setting and their kinematic models, listed by the library.
fn liu_models(
    db: &modrob_aim::ModuleDb,
    rules: &modrob_aim::liu::LiuRules,
) -> Vec<(Vec<String>, modrob_kinematics::assembly::AssemblyModel)> {
    let space = rules.space(db).unwrap();
    let mut out = Vec::new();
    space.for_each(|chain| {
        let ids: Vec<&str> = chain.iter().map(|&i| db.modules[i].id()).collect();
        let a = modrob_aim::cobra::Assembly::serial(db, &ids).unwrap();
        let m = modrob_kinematics::assembly::AssemblyModel::new(db, &a).unwrap();
        out.push((ids.iter().map(|s| s.to_string()).collect(), m));
        true
    });
    out
}

#[test]
fn liu_distinct_and_kinematic_classes_are_derived_independently() {
    let v = timor_example_count();
    assert_eq!(v["liu"], 16);
    let text = std::fs::read_to_string(improv()).unwrap();
    let db = modrob_aim::ModuleDb::from_json_str(&text, &improv()).unwrap();
    let rules = modrob_aim::liu::LiuRules {
        min_dof: 1,
        max_dof: 3,
        max_links_between_joints: 1,
        ..Default::default()
    };
    let models = liu_models(&db, &rules);
    assert_eq!(models.len(), 16);
    // distinct by hand: the 16 are base 1, one PB joint module (21, 22, 23, 29) and
    // one of four end modules; PB24 (ID 29) is PB22 (ID 22) under another ID, and
    // every module's connectors are a male and a female (trivial rotation groups):
    // 3 × 4 robots
    let renamed: std::collections::HashSet<Vec<String>> = models
        .iter()
        .map(|(ids, _)| {
            ids.iter()
                .map(|i| {
                    if i == "29" {
                        "22".to_string()
                    } else {
                        i.clone()
                    }
                })
                .collect()
        })
        .collect();
    assert_eq!(renamed.len(), 12);
    assert_eq!(v["distinct"], 12);
    // kinematic classes by brute force over joint-angle samples. An upper bound:
    // chains merged when f_A(θ) = f_B(sθ + φ) at sampled θ for some signs s = ±1
    // and offsets φ in quarter turns. A lower bound: chains whose TCP distance from
    // the base has different extremes over a grid of postures are not equivalent.
    let tcp = |m: &modrob_kinematics::assembly::AssemblyModel, q: &[f64]| {
        m.forward(q).unwrap()[m.tcp].to_homogeneous()
    };
    let samples: Vec<Vec<f64>> = (0..5)
        .map(|k| vec![0.37 + 1.1 * k as f64, -0.81 + 0.7 * k as f64])
        .collect();
    let equivalent = |a: &modrob_kinematics::assembly::AssemblyModel,
                      b: &modrob_kinematics::assembly::AssemblyModel| {
        let turns = [0.0, 0.5, 1.0, 1.5].map(|t| t * std::f64::consts::PI);
        for s0 in [1.0, -1.0] {
            for s1 in [1.0, -1.0] {
                for p0 in turns {
                    for p1 in turns {
                        if samples.iter().all(|q| {
                            let qb = [s0 * q[0] + p0, s1 * q[1] + p1];
                            (tcp(a, q) - tcp(b, &qb)).norm() < 1e-9
                        }) {
                            return true;
                        }
                    }
                }
            }
        }
        false
    };
    let n = models.len();
    let mut class: Vec<usize> = (0..n).collect();
    for i in 0..n {
        for j in 0..i {
            if class[j] == j && equivalent(&models[i].1, &models[j].1) {
                class[i] = j;
                break;
            }
        }
    }
    let upper = (0..n).filter(|&i| class[i] == i).count();
    let extremes = |m: &modrob_kinematics::assembly::AssemblyModel| {
        let (mut lo, mut hi) = (f64::MAX, f64::MIN);
        for a in 0..60 {
            for b in 0..60 {
                let t =
                    |k: i32| -std::f64::consts::PI + std::f64::consts::TAU * f64::from(k) / 60.0;
                let p = tcp(m, &[t(a), t(b)]);
                let d = (p[(0, 3)].powi(2) + p[(1, 3)].powi(2) + p[(2, 3)].powi(2)).sqrt();
                lo = lo.min(d);
                hi = hi.max(d);
            }
        }
        ((lo * 1e6).round() as i64, (hi * 1e6).round() as i64)
    };
    let lower = models
        .iter()
        .map(|(_, m)| extremes(m))
        .collect::<std::collections::HashSet<_>>()
        .len();
    assert_eq!((lower, upper), (8, 8), "bounds on the kinematic classes");
    assert_eq!(v["kinematic_classes"], 8);
}

#[test]
fn liu_kinematic_classes_are_null_with_a_reason_above_the_limit() {
    let v = json(&[
        "enumerate",
        "--catalog",
        &improv(),
        "--liu",
        "--count",
        "--json",
    ]);
    assert!(v["liu"].as_u64().unwrap() > 2000);
    assert!(v["kinematic_classes"].is_null());
    assert!(v["kinematic_classes_reason"]
        .as_str()
        .unwrap()
        .contains("more than the 2000"));
    assert!(v["distinct"].as_u64().unwrap() <= v["liu"].as_u64().unwrap());
}

/// The task points of `fixtures/tasks/improv-points.toml`.
fn improv_task_points() -> Vec<[f64; 3]> {
    let src = std::fs::read_to_string(path("fixtures/tasks/improv-points.toml")).unwrap();
    let t: toml::Value = toml::from_str(&src).unwrap();
    t["task"]["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let v: Vec<f64> = p
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_float().unwrap())
                .collect();
            [v[0], v[1], v[2]]
        })
        .collect()
}

/// `optimize --catalog IMPROV --task improv-points.toml`: the same answer twice, and
/// the assembly it writes reaches every task point at the joint values it reports
/// (checked by `fk` of the written assembly, not by the optimiser's word), within the
/// joints' limits.
#[test]
fn optimize_over_improv_is_reproducible_and_its_best_reaches_the_points() {
    let dir = std::env::temp_dir().join(format!("modrob-opt-improv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("best.json");
    let out_s = out.to_str().unwrap();
    let (db, task) = (improv(), path("fixtures/tasks/improv-points.toml"));
    let args = [
        "optimize",
        "--catalog",
        &db,
        "--task",
        &task,
        "--best-assembly",
        out_s,
        "--json",
    ];
    let mut first = json(&args);
    let mut second = json(&args);
    first["seconds"] = serde_json::Value::Null;
    second["seconds"] = serde_json::Value::Null;
    assert_eq!(first, second, "the same answer twice");
    assert_eq!(first["liu"], 96);
    assert_eq!(first["space"], 54, "PB22 and PB24 are one robot");
    assert_eq!(first["evaluations"], 54);
    let best = &first["best"];
    let psi = best["fitness"].as_f64().unwrap();
    assert!(psi > 0.0);
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(written, best["assembly"]);
    let points = best["points"].as_array().unwrap();
    let targets = improv_task_points();
    assert_eq!(points.len(), targets.len());
    let mut least = f64::INFINITY;
    for (p, target) in points.iter().zip(&targets) {
        assert_eq!(p["status"], "reached");
        let q: Vec<String> = p["angles"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| format!("{:.17e}", x.as_f64().unwrap()))
            .collect();
        let q = q.join(",");
        let (ok, fk_out, err) = modrob(&[
            "fk",
            "--catalog",
            &db,
            "--assembly",
            out_s,
            &format!("--angles={q}"),
            "--json",
        ]);
        assert!(ok, "{err}");
        let fk: serde_json::Value = serde_json::from_str(&fk_out).unwrap();
        assert!(
            fk.get("limit_violations")
                .is_none_or(|v| v.as_array().unwrap().is_empty()),
            "joint values within the limits: {fk}"
        );
        let tcp = fk["tcp"].as_array().unwrap();
        let d: f64 = (0..3)
            .map(|i| (tcp[i][3].as_f64().unwrap() - target[i]).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(d < 1e-5, "the TCP is {d} from the task point");
        least = least.min(p["value"].as_f64().unwrap());
    }
    assert_eq!(least, psi, "Ψ = min μ_i (6.1)");
    // The text form names the same robot.
    let (ok, text, err) = modrob(&["optimize", "--catalog", &db, "--task", &task]);
    assert!(ok, "{err}");
    assert!(text.contains("54 distinct robots (up to module symmetry) of 96 assemblies"));
    let modules: Vec<&str> = best["modules"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m.as_str().unwrap())
        .collect();
    assert_eq!(modules, ["1", "21", "14", "21", "16"], "{text}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A task point far out of every assembly's reach is reported as proved out of
/// reach of every assembly, and no assembly is chosen.
#[test]
fn optimize_over_improv_reports_a_point_out_of_every_reach() {
    let src = std::fs::read_to_string(path("fixtures/tasks/improv-points.toml")).unwrap();
    let src = src.replace("[-0.1429, -0.2808, 0.2488]", "[3.0, 0.0, 0.5]");
    let dir = std::env::temp_dir().join(format!("modrob-opt-far-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let task = dir.join("far.toml");
    std::fs::write(&task, src).unwrap();
    let db = improv();
    let v = json(&[
        "optimize",
        "--catalog",
        &db,
        "--task",
        task.to_str().unwrap(),
        "--json",
    ]);
    assert!(v["best"].is_null(), "{v}");
    let tally = v["point_tally"].as_array().unwrap();
    assert_eq!(tally[2]["unreachable"], 54, "{v}");
    assert_eq!(tally[2]["reached"], 0);
    let (ok, text, _) = modrob(&[
        "optimize",
        "--catalog",
        &db,
        "--task",
        task.to_str().unwrap(),
    ]);
    assert!(ok);
    assert!(
        text.contains("point 3: out of reach of every assembly (54, proved)"),
        "{text}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Bad structure keys over a module database name the key and the module.
#[test]
fn optimize_over_improv_names_bad_structure_keys() {
    let dir = std::env::temp_dir().join(format!("modrob-opt-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let db = improv();
    let cases = [
        (
            "joints = [\"21\"]",
            "joints = [\"99\"]",
            "joints: no module `99`",
        ),
        (
            "links = [\"14\", \"15\"]",
            "links = [\"21\"]",
            "links: module `21` (PB21) is a joint module, not a link module",
        ),
        (
            "base = \"1\"",
            "base = \"14\"",
            "base: module `14` (L8) is a link module, not a base module",
        ),
        (
            "end_effectors = [\"16\", \"101\"]",
            "end_effectors = [\"14\"]",
            "end_effectors: module `14` (L8) is a link module",
        ),
        (
            "\n[structure.liu]\n",
            "\nrules = [\"no-collinear\"]\n[structure.liu]\n",
            "[structure] rules: a key of the thesis' catalogs",
        ),
        (
            "min_dof = 4",
            "min_dof = 4\nmax_doff = 4",
            "unknown field `max_doff`",
        ),
        (
            "min_dof = 4 ",
            "min_dof = 6 ",
            "min-dof 6 is above --max-dof 4",
        ),
    ];
    let src = std::fs::read_to_string(path("fixtures/tasks/improv-points.toml")).unwrap();
    let src = src.replace(
        "joints = [\"21\", \"22\", \"23\", \"29\"]",
        "joints = [\"21\"]",
    );
    for (k, (from, to, expect)) in cases.iter().enumerate() {
        assert!(src.contains(from), "{from}");
        let task = dir.join(format!("bad{k}.toml"));
        std::fs::write(&task, src.replacen(from, to, 1)).unwrap();
        let (ok, _, err) = modrob(&[
            "optimize",
            "--catalog",
            &db,
            "--task",
            task.to_str().unwrap(),
        ]);
        assert!(!ok, "{to}");
        assert!(err.contains(expect), "{to}: {err}");
    }
    // the database's keys over the thesis' catalog
    let task = dir.join("thesis.toml");
    std::fs::write(&task, "[structure]\nend_effectors = [\"16\"]\n").unwrap();
    let (ok, _, err) = modrob(&["optimize", "--task", task.to_str().unwrap()]);
    assert!(!ok);
    assert!(
        err.contains("end_effectors: a key of tasks over a module database"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
