//! `modrob optimize` end to end: the main job (Example 6.6), flags, task files and bad input.

mod common;
use common::modrob;

fn fixture(name: &str) -> String {
    format!("{}/../../fixtures/tasks/{name}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn the_main_job_solves_example_6_6() {
    let (ok, out, err) = modrob(&["optimize"]);
    assert!(ok, "{err}");
    assert!(out.contains("best Ψ = "), "{out}");
    assert!(out.contains("on FB port 5"), "{out}");
    assert!(out.contains("72 ACEF evaluations"), "{out}");
    let (ok, out, err) = modrob(&["optimize", "--json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(v["search"], "exhaustive");
    assert_eq!(v["evaluations"], 72);
    let best = v["best"]["fitness"].as_f64().expect("fitness");
    assert!(best > 0.0);
    let aim = v["best"]["aim"].as_str().expect("aim");
    assert!(aim.starts_with("5 0"), "robots stand on FB's port 5: {aim}");
    assert_eq!(v["workspace_check"]["branch"], "best");
    assert_eq!(v["base_port"], 5);
    // the task file with the same content gives the same answer
    let (ok, out2, err) = modrob(&["optimize", "--json", "--task", &fixture("example-6.6.toml")]);
    assert!(ok, "{err}");
    let v2: serde_json::Value = serde_json::from_str(&out2).expect("JSON");
    assert_eq!(v2["best"], v["best"]);
}

/// Table 6.1 from the robot of Example 5.10 (its hashed AIM (5.29)): the printed
/// manipulabilities, every point reached, under every branch policy.
#[test]
fn evaluate_reproduces_table_6_1() {
    let aim = format!(
        "{}/../../fixtures/aims/example-5.10.aim",
        env!("CARGO_MANIFEST_DIR")
    );
    let (ok, out, err) = modrob(&[
        "evaluate",
        "--aim",
        &aim,
        "--task",
        &fixture("table-6.1.toml"),
    ]);
    assert!(ok, "{err}");
    for v in [
        "μ_1 = 16.0997",
        "μ_2 = 21.3534",
        "μ_3 = 23.1894",
        "Ψ = 16.0997",
    ] {
        assert!(out.contains(v), "{v}: {out}");
    }
    let (ok, out, err) = modrob(&[
        "evaluate",
        "--aim",
        &aim,
        "--task",
        &fixture("table-6.1.toml"),
        "--json",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    let points = v["points"].as_array().expect("points");
    assert_eq!(points.len(), 3);
    for (p, printed) in points.iter().zip([16.0997, 21.3534, 23.1894]) {
        assert_eq!(p["status"], "reached");
        assert!(
            (p["tec"].as_f64().expect("tec") - printed).abs() < 5e-5,
            "{p}"
        );
        assert!(!p["branches"].as_array().expect("branches").is_empty());
    }
    // Table 6.2's far points: the decided check proves them out of reach.
    let (ok, out, err) = modrob(&["evaluate", "--aim", &aim, "--json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(v["points"].as_array().map(Vec::len), Some(6));
    // no load, no torque ratio
    assert!(v.get("torque_ratio").is_none() && v["points"][0].get("torque_ratio").is_none());
}

/// An IK that does not converge is not a success; a plot must be SVG or PNG.
#[test]
fn failures_are_not_success() {
    let aim = format!(
        "{}/../../fixtures/aims/example-5.10.aim",
        env!("CARGO_MANIFEST_DIR")
    );
    let (ok, out, err) = modrob(&["ik", "--aim", &aim, "--target", "100,0,0"]);
    assert!(
        !ok && out.contains("did not converge") && err.contains("did not reach"),
        "{out} {err}"
    );
    let (ok, _, err) = modrob(&["optimize", "--plot", "p.jpg"]);
    assert!(!ok && err.contains(".svg or .png"), "{err}");
    let (ok, _, err) = modrob(&["fk", "--aim", &aim, "--angles", "0,0,0", "--end", "5"]);
    assert!(!ok && err.contains("--end"), "{err}");
}

#[test]
fn every_search_and_the_plot() {
    let dir = std::env::temp_dir().join(format!("modrob-optimize-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let svg = dir.join("fig6_10.svg");
    let svg_arg = svg.to_string_lossy().to_string();
    let (ok, out, err) = modrob(&[
        "optimize", "--search", "ga", "--seed", "4", "--json", "--plot", &svg_arg,
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(v["search"], "ga");
    assert_eq!(v["history"].as_array().map(Vec::len), Some(11));
    let picture = std::fs::read_to_string(&svg).expect("SVG written");
    assert!(
        picture.starts_with("<svg") && picture.contains("polyline") && picture.contains("maximum")
    );
    let png = dir.join("fig6_10.png");
    let (_, again, _) = modrob(&[
        "optimize",
        "--search",
        "ga",
        "--seed",
        "4",
        "--json",
        "--plot",
        &png.to_string_lossy(),
    ]);
    assert!(std::fs::read(&png)
        .expect("PNG written")
        .starts_with(b"\x89PNG"));
    let w: serde_json::Value = serde_json::from_str(&again).expect("JSON");
    assert_eq!(w["best"], v["best"], "same seed, same answer");
    for s in ["sa", "nsga2", "exhaustive"] {
        let (ok, out, err) = modrob(&["optimize", "--search", s]);
        assert!(ok, "{s}: {err}");
        assert!(out.contains(&format!("search: {s}")), "{out}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_input_is_reported() {
    let dir = std::env::temp_dir().join(format!("modrob-optimize-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let cases = [
        ("[task]\npoints = []\n", "no points"),
        ("[task]\npoints = [[1.0, nan, 0.0]]\n", "coordinate 2"),
        ("[structure]\ndof = 5\n", "dof = 5"),
        ("[structure]\nlinks = [\"L\", \"Q\", \"L\"]\n", "Q"),
        ("[search]\nmethod = \"ga\"\np_mutate = 1.5\n", "p_mutate"),
        ("[search]\nmethod = \"ga\"\npopulation = 0\n", "population"),
        (
            "[task]\ncriterion = \"condition-number\"\n",
            "conditioning-index",
        ),
    ];
    for (i, (src, needle)) in cases.iter().enumerate() {
        let f = dir.join(format!("bad{i}.toml"));
        std::fs::write(&f, src).expect("write");
        let (ok, _, err) = modrob(&["optimize", "--task", &f.to_string_lossy()]);
        assert!(!ok, "{src} should fail");
        assert!(err.contains(needle), "{src}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    let (ok, _, err) = modrob(&["optimize", "--search", "tabu"]);
    assert!(!ok && err.contains("tabu"), "{err}");
    let (ok, _, err) = modrob(&["optimize", "--task", "/nonexistent/task.toml"]);
    assert!(!ok && err.contains("/nonexistent/task.toml"), "{err}");
    // an unreachable task is an answer, not an error
    let f = dir.join("far.toml");
    std::fs::write(
        &f,
        "[task]\npoints = [[100.0, 0.0, 0.0]]\n[structure]\nmax_dof = 4\n",
    )
    .expect("write");
    let (ok, out, err) = modrob(&["optimize", "--task", &f.to_string_lossy()]);
    assert!(ok, "{err}");
    assert!(
        out.contains("no configuration reaches every task point") && out.contains("DOF escalation"),
        "{out}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn progress_bar_on_request_and_the_same_answer() {
    let (ok, out, err) = modrob(&["optimize", "--json", "--progress"]);
    assert!(ok, "{err}");
    assert!(
        err.contains("72/72 configurations") && err.contains("100%"),
        "{err}"
    );
    let (_, quiet, qerr) = modrob(&["optimize", "--json"]);
    assert!(
        qerr.is_empty(),
        "no bar when stderr is not a terminal: {qerr}"
    );
    let best = |s: &str| {
        let v: serde_json::Value = serde_json::from_str(s).unwrap();
        (v["best"].clone(), v["evaluations"].clone())
    };
    assert_eq!(best(&out), best(&quiet));
    let (ok, _, err) = modrob(&["optimize", "--search", "ga", "--seed", "3", "--progress"]);
    assert!(ok && err.contains("11/11 generations"), "{err}");
}

/// A task with a `[load]` (issue #22 item 5): `modrob evaluate` reports the torque
/// ratio of every chosen posture, and `max_torque_ratio` is named in the report.
#[test]
fn evaluate_reports_the_torque_ratio_of_a_load() {
    let root = format!("{}/../../fixtures", env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::temp_dir().join(format!("modrob-torque-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // (5.29) of Example 5.10 with the torque-limited joints Rl (40 N·m), each
    // port keyed in orientation 1
    let aim = "5/1 0 0 FB\n1/1 6/1 0 L\n0 1/1 10/1 L\n0 0 1/1 L\nRl Rl Rl 0\n";
    let aim_path = dir.join("rl.aim");
    std::fs::write(&aim_path, aim).unwrap();
    let task = std::fs::read_to_string(format!("{root}/tasks/table-6.1.toml")).unwrap();
    let task_path = dir.join("hold.toml");
    std::fs::write(&task_path, task + "\n[load]\npayload = 0.5\n").unwrap();
    let catalog = format!("{root}/catalogs/thesis-masses.toml");
    let args = [
        "evaluate",
        "--catalog",
        &catalog,
        "--aim",
        aim_path.to_str().unwrap(),
        "--task",
        task_path.to_str().unwrap(),
    ];
    let (ok, out, err) = modrob(&args);
    assert!(ok, "{err}");
    assert!(
        out.contains("; torque ratio ") && out.contains("worst torque ratio"),
        "{out}"
    );
    let (ok, out, err) = modrob(&[&args[..], &["--json"]].concat());
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    let worst = v["torque_ratio"].as_f64().expect("torque_ratio");
    let per: Vec<f64> = v["points"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|p| p["torque_ratio"].as_f64())
        .collect();
    assert!(!per.is_empty(), "{out}");
    assert_eq!(per.iter().copied().fold(0.0, f64::max), worst);
    // the built-in catalog has no torque limits: a clear error, not a ratio of 0
    let (ok, _, err) = modrob(&[
        "evaluate",
        "--aim",
        aim_path.to_str().unwrap(),
        "--task",
        task_path.to_str().unwrap(),
    ]);
    assert!(!ok && err.contains("torque limit"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}
