//! End-to-end runs of `modrob grasp planar | antipodal | regions`.

mod common;
use common::{json, modrob};

/// `grasp planar --object object --mu 0.3 --contacts contacts --json`, parsed.
fn planar(object: &str, contacts: &str) -> serde_json::Value {
    json(&[
        "grasp",
        "planar",
        "--object",
        object,
        "--mu",
        "0.3",
        "--contacts",
        contacts,
        "--json",
    ])
}

/// Runs `grasp regions --object object --mu 0.3 --fingers fingers rest…`.
fn regions(object: &str, fingers: &str, rest: &[&str]) -> (bool, String, String) {
    let mut args = vec![
        "grasp",
        "regions",
        "--object",
        object,
        "--mu",
        "0.3",
        "--fingers",
        fingers,
    ];
    args.extend_from_slice(rest);
    modrob(&args)
}

#[test]
fn planar_prints_force_closure_and_fc_sets() {
    let v = planar("ellipse:4,2.5", "0.1,2.0,4.0");
    assert_eq!(v["force_closure"], true);
    assert_eq!(v["fc_sets"], serde_json::json!([[1, 2, 3]]));
    let v = planar("disk:1", "0,1,3.1");
    assert_eq!(v["fc_sets"], serde_json::json!([[1, 3]]));
    assert_eq!(
        planar("disk:1", "0,0.5,1"),
        serde_json::json!({"force_closure": false, "fc_sets": []})
    );
}

#[test]
fn bad_input_is_a_clear_error() {
    for (args, needle) in [
        (
            vec!["--object", "disk:1", "--mu", "0", "--contacts", "0,1"],
            "μ = 0",
        ),
        (
            vec!["--object", "disk:1", "--mu", "0.3", "--contacts", "1,1"],
            "coincide",
        ),
        (
            vec!["--object", "disk:1", "--mu", "0.3", "--contacts", "1,9"],
            "outside",
        ),
        (
            vec!["--object", "disk:-2", "--mu", "0.3", "--contacts", "1,2"],
            "radius",
        ),
        (
            vec!["--object", "cube:1", "--mu", "0.3", "--contacts", "1,2"],
            "unknown object",
        ),
    ] {
        let mut full = vec!["grasp", "planar"];
        full.extend(args);
        let (ok, _, err) = modrob(&full);
        assert!(!ok && err.contains(needle), "{full:?}: {err}");
    }
}

#[test]
fn antipodal_and_regions_run_on_the_fixture() {
    let fixture = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/objects/bean8.toml"
    );
    let spec = format!("bspline:{fixture}");
    let v = json(&[
        "grasp",
        "antipodal",
        "--object",
        &spec,
        "--mu",
        "0.3",
        "--json",
    ]);
    let points = v["critical_points"].as_array().unwrap();
    assert!(points
        .iter()
        .any(|p| p["kind"] == "maximum" && p["antipodal"] == true));
    assert!(points.iter().any(|p| p["kind"] == "minimum"));
    let dir = std::env::temp_dir().join(format!("modrob-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("slice.png");
    let (ok, out, err) = regions(
        "disk:1",
        "3",
        &[
            "--slice",
            "0",
            "--grid",
            "60",
            "-o",
            png.to_str().unwrap(),
            "--json",
        ],
    );
    assert!(ok, "{err}");
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v["shares"]["fc3"].as_f64().unwrap() > 0.0);
    let svg = dir.join("c2.svg");
    let (ok, _, err) = regions(
        "ellipse:4,2.5",
        "2",
        &["--grid", "60", "-o", svg.to_str().unwrap()],
    );
    assert!(ok, "{err}");
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    let (ok, _, err) = regions("disk:1", "2", &["-o", "x.gif"]);
    assert!(!ok && err.contains(".svg or .png"));
    std::fs::remove_dir_all(&dir).ok();
}
