//! End-to-end runs of `modrob grasp fc3d | antipodal3d`.

mod common;
use common::modrob;

fn fixture(name: &str) -> String {
    format!(
        "{}/../../fixtures/grasps/{name}",
        env!("CARGO_MANIFEST_DIR")
    )
}

/// Writes `text` to a scratch file named after the test and returns its path.
fn scratch(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("modrob-grasp3d-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

#[test]
fn fc3d_reproduces_example_1_in_json() {
    let input = fixture("zq-example1-mu05.json");
    let (ok, out, err) = modrob(&["grasp", "fc3d", "--input", &input, "--json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["force_closure"], true);
    assert_eq!(v["wrenches"], "unit");
    assert_eq!(v["centroid"].as_array().unwrap().len(), 6);
    assert!((v["z_max"].as_f64().unwrap() - 0.7421).abs() < 1e-3, "{v}");
    let (ok, out, _) = modrob(&["grasp", "fc3d", "--input", &input, "--wrenches", "raw"]);
    assert!(ok);
    assert!(
        out.contains("wrenches: raw") && out.contains("z_max(-P) = 0.7493"),
        "{out}"
    );
    let (ok, out, _) = modrob(&["grasp", "fc3d", "--input", &input, "--exact", "--json"]);
    assert!(ok);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(
        (v["exact"].clone(), v["wrenches"].clone()),
        (true.into(), "raw".into())
    );
    // Inscribed pyramid: exact z_max below the pyramid's raw 0.7493.
    assert!(v["z_max"].as_f64().unwrap() < 0.7493, "{v}");
    let not_fc = fixture("zq-example1-mu03.json");
    let (ok, out, _) = modrob(&["grasp", "fc3d", "--input", &not_fc]);
    assert!(ok && out.contains("verdict: not force closure"), "{out}");
}

#[test]
fn fc3d_bad_input_is_a_clear_error_naming_the_contact() {
    let good = r#"{"position": [2, 0, 0], "frame": [[-1, 0, 0], [0, 0, 1], [0, 1, 0]]}"#;
    let cases = [
        (
            "mu.json",
            format!(r#"{{"mu": -0.1, "sides": 10, "contacts": [{good}]}}"#),
            "friction coefficient mu = -0.1",
        ),
        (
            "sides.json",
            format!(r#"{{"mu": 0.1, "sides": 2, "contacts": [{good}]}}"#),
            "sides = 2",
        ),
        (
            "none.json",
            r#"{"mu": 0.1, "sides": 10, "contacts": []}"#.to_string(),
            "the grasp has no contacts",
        ),
        (
            "frame.json",
            format!(
                r#"{{"mu": 0.1, "sides": 10, "contacts": [{good}, {{"position": [0, 0, 0], "frame": [[1, 0, 0], [0, 1.1, 0], [0, 0, 1]]}}]}}"#
            ),
            "contact 2: frame is not a rotation",
        ),
        (
            "shape.json",
            format!(
                r#"{{"mu": 0.1, "sides": 10, "contacts": [{good}, {{"position": [0, 0], "frame": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}}]}}"#
            ),
            "contact 2: position must be 3 numbers",
        ),
        (
            "field.json",
            format!(
                r#"{{"mu": 0.1, "sides": 10, "contacts": [{good}, {good}, {{"position": [0, 0, 0]}}]}}"#
            ),
            "contact 3: missing field `frame`",
        ),
        (
            "nan.json",
            r#"{"mu": 0.1, "sides": 10, "contacts": [{"position": [NaN, 0, 0], "frame": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}]}"#
                .to_string(),
            "malformed grasp input",
        ),
        (
            "truncated.json",
            r#"{"mu": 0.3,"#.to_string(),
            "malformed grasp input",
        ),
    ];
    for (name, text, needle) in cases {
        let path = scratch(name, &text);
        let (ok, _, err) = modrob(&["grasp", "fc3d", "--input", &path]);
        assert!(!ok, "{name} accepted");
        assert!(err.contains(needle), "{name}: {err}");
        assert!(!err.contains("panicked"), "{name}: {err}");
    }
    let input = fixture("zq-example1-mu05.json");
    let (ok, _, err) = modrob(&[
        "grasp",
        "fc3d",
        "--input",
        &input,
        "--exact",
        "--wrenches",
        "unit",
    ]);
    assert!(
        !ok && err.contains("exact cones are defined with raw wrenches only"),
        "{err}"
    );
    let (ok, _, err) = modrob(&["grasp", "fc3d", "--input", "/nonexistent/grasp.json"]);
    assert!(!ok && err.contains("cannot read"), "{err}");
}

#[test]
fn antipodal3d_lists_the_face_pairs_of_the_rounded_box() {
    let surface = fixture("surface-rounded-box.json");
    let (ok, out, err) = modrob(&[
        "grasp",
        "antipodal3d",
        "--surface",
        &surface,
        "--saddles",
        "--starts-u",
        "3",
        "--starts-v",
        "4",
        "--json",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let grasps = v.as_array().unwrap();
    // Face-centre pairs: E_3 = 2 a² for the half-widths 1.2, 1.0, 0.8.
    for half in [1.2f64, 1.0, 0.8] {
        assert!(
            grasps.iter().any(|g| {
                (g["energy"].as_f64().unwrap() - 2.0 * half * half).abs() < 1e-8
                    && g["extremum"] == "saddle"
            }),
            "{half}: {out}"
        );
    }
    let bad = scratch(
        "diamond.json",
        r#"{"profile": {"kind": "superquadric", "axes": [1, 1], "epsilon": 2.5},
            "section": {"kind": "superquadric", "axes": [1, 1], "epsilon": 1}}"#,
    );
    let (ok, _, err) = modrob(&["grasp", "antipodal3d", "--surface", &bad]);
    assert!(!ok && err.contains("(R-1)"), "{err}");
}
