//! `modrob dynamics` end to end: on the IMPROV fixture assembly its JSON equals
//! Pinocchio's numbers in `fixtures/dynamics/pinocchio-reference.json`; on an AIM over
//! the catalog with masses, τ at rest is g(q) and the text form prints the three parts.

mod common;
use common::{json, modrob};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

fn path(rel: &str) -> String {
    format!("{ROOT}/{rel}")
}

fn joined(v: &serde_json::Value) -> String {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| format!("{:?}", x.as_f64().unwrap()))
        .collect::<Vec<_>>()
        .join(",")
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn assembly_dynamics_equal_pinocchio() {
    let file = path("fixtures/modules/assemblies/improv-6dof.json");
    let assembly: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    let doc: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(path("fixtures/dynamics/pinocchio-reference.json")).unwrap(),
    )
    .unwrap();
    let case = doc["cases"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["assembly"] == assembly)
        .expect("the fixture assembly is a reference case");
    let s = &case["samples"][0];
    let (q, qd, qdd, g) = (
        joined(&s["q"]),
        joined(&s["qd"]),
        joined(&s["qdd"]),
        joined(&s["gravity_vector"]),
    );
    let db = path("fixtures/modules/IMPROV/modules.json");
    let out = json(&[
        "dynamics",
        "--catalog",
        &db,
        "--assembly",
        &file,
        "--q",
        &q,
        "--qd",
        &qd,
        "--qdd",
        &qdd,
        "--gravity",
        &g,
        "--json",
    ]);
    let close = |a: &[f64], b: &[f64]| {
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(b) {
            assert!(
                (x - y).abs() <= 1e-9 * (1.0 + y.abs()),
                "{x} vs Pinocchio's {y}"
            );
        }
    };
    close(&floats(&out["tau"]), &floats(&s["tau"]));
    close(&floats(&out["gravity"]), &floats(&s["gravity"]));
    let m: Vec<f64> = out["mass_matrix"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(floats)
        .collect();
    let m_ref: Vec<f64> = s["mass_matrix"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(floats)
        .collect();
    close(&m, &m_ref);
}

#[test]
fn aim_dynamics_at_rest_is_gravity() {
    let aim = path("fixtures/aims/arm-6r.aim");
    let catalog = path("fixtures/catalogs/thesis-masses.toml");
    let q = "0.1,-0.4,0.9,0.2,-1.3,0.5";
    let out = json(&[
        "dynamics",
        "--aim",
        &aim,
        "--catalog",
        &catalog,
        "--q",
        q,
        "--json",
    ]);
    assert_eq!(floats(&out["tau"]), floats(&out["gravity"]));
    let m = out["mass_matrix"].as_array().unwrap();
    assert_eq!(m.len(), 6);
    for (i, row) in m.iter().enumerate() {
        for (j, x) in row.as_array().unwrap().iter().enumerate() {
            assert_eq!(*x, m[j][i]);
        }
        assert!(row[i].as_f64().unwrap() > 0.0);
    }
    // gravity along the first joint's axis (the base z) gives that joint no torque
    assert!(floats(&out["gravity"])[0].abs() < 1e-9);
    let (ok, text, _) = modrob(&[
        "dynamics",
        "--aim",
        &aim,
        "--catalog",
        &catalog,
        "--q",
        q,
        "--qd",
        "1,0,0,0,0,0",
    ]);
    assert!(ok);
    for part in [
        "joint forces τ (RNEA)",
        "gravity torques g(q)",
        "mass matrix M(q) (CRBA)",
    ] {
        assert!(text.contains(part), "{part} missing from:\n{text}");
    }
}

/// Joint limits (#22 item 2) are reported: `fk` lists positions outside the catalog's
/// limits, `dynamics` positions, speeds and joint forces beyond them, each with a
/// warning on stderr; a robot without limits reports none.
#[test]
fn limits_beyond_the_catalog_are_reported() {
    let catalog = path("fixtures/catalogs/thesis-masses.toml");
    let text = std::fs::read_to_string(path("fixtures/aims/arm-6r.aim")).unwrap();
    // The first joint prismatic: P's limits are [−0.5, 0.5], speed 0.25, force 200.
    let aim = std::env::temp_dir().join(format!("modrob-limits-{}.aim", std::process::id()));
    std::fs::write(&aim, text.replace("R R R R R R 0", "P R R R R R 0")).unwrap();
    let aim = aim.to_str().unwrap().to_string();
    let fk = json(&[
        "fk",
        "--aim",
        &aim,
        "--catalog",
        &catalog,
        "--angles",
        "0.7,0,0,0,0,0",
        "--json",
    ]);
    let v = fk["limit_violations"].as_array().unwrap();
    assert_eq!(v.len(), 1, "{v:?}");
    assert_eq!(v[0]["joint"], 1);
    assert_eq!(v[0]["type"], "P");
    assert_eq!(v[0]["upper"], 0.5);
    let (ok, _, err) = modrob(&[
        "fk",
        "--aim",
        &aim,
        "--catalog",
        &catalog,
        "--angles",
        "0.7,0,0,0,0,0",
    ]);
    assert!(ok && err.contains("warning: joint 1"), "{err}");
    let dy = json(&[
        "dynamics",
        "--aim",
        &aim,
        "--catalog",
        &catalog,
        "--q",
        "-0.6,0,0,0,0,0",
        "--qd",
        "0.3,0,0,0,0,0",
        "--json",
    ]);
    let kinds: Vec<&str> = dy["limit_violations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x["kind"].as_str().unwrap())
        .collect();
    assert_eq!(kinds, ["position", "velocity"]);
    // Within the limits: nothing.
    let fine = json(&[
        "dynamics",
        "--aim",
        &aim,
        "--catalog",
        &catalog,
        "--q",
        "0.2,0,0,0,0,0",
        "--json",
    ]);
    assert_eq!(fine["limit_violations"], serde_json::json!([]));
    let _ = std::fs::remove_file(&aim);
}
