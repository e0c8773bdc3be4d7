//! `modrob collide` end to end: the JSON report of an AIM and of an assembly, many
//! postures at once agreeing with one at a time, obstacles from a task file, the
//! colliding bodies in red in `modrob draw --collisions`, and bad input refused by name.

mod common;
use common::{json, modrob};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

fn path(rel: &str) -> String {
    format!("{ROOT}/{rel}")
}

/// The 3-R arm of (5.22) (Examples 5.6, 5.10), whose last link folds onto the base.
fn arm() -> String {
    scratch("arm.aim", "1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0\n")
        .display()
        .to_string()
}

/// A grid of postures of that arm over (θ2, θ3), as `--postures` text.
fn grid() -> Vec<String> {
    let pi = std::f64::consts::PI;
    (0..64)
        .map(|k| {
            let t = |i: usize| pi * (i as f64 / 4.0 - 1.0);
            format!("0,{:?},{:?}", t(k % 8), t(k / 8))
        })
        .collect()
}

fn scratch(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("modrob-cli-collide-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn aim_reports_agree_one_by_one_and_in_bulk() {
    let aim = arm();
    let file = scratch("grid.txt", &grid().join("\n"));
    let bulk = json(&[
        "collide",
        "--aim",
        &aim,
        "--postures",
        file.to_str().unwrap(),
        "--json",
    ]);
    let rows = bulk["postures"].as_array().unwrap();
    assert_eq!(rows.len(), 64);
    let hits = rows.iter().filter(|r| r["self_collision"] == true).count();
    assert!(hits > 0 && hits < 64, "{hits} of 64 collide");
    for (q, row) in grid().iter().zip(rows).step_by(9) {
        let one = json(&["collide", "--aim", &aim, "--angles", q, "--json"]);
        assert_eq!(&one, row, "{q}");
        assert_eq!(
            one["self_collision"],
            !one["pairs"].as_array().unwrap().is_empty()
        );
        for p in one["pairs"].as_array().unwrap() {
            for b in p.as_array().unwrap() {
                let b = b.as_str().unwrap();
                assert!(b.starts_with('v') || b.starts_with('e'), "{b}");
            }
        }
        assert!(one.get("obstacle_pairs").is_none());
    }
    // the pair list: 4 links + 3 joints, less each joint's three neighbours
    let listed = json(&["collide", "--aim", &aim, "--list-pairs", "--json"]);
    assert_eq!(listed["pairs"].as_array().unwrap().len(), 21 - 9);
    assert_eq!(listed["joints"], serde_json::json!(["e1", "e2", "e3"]));
    // text
    let (ok, out, _) = modrob(&["collide", "--aim", &aim, "--angles", "0,0,0"]);
    assert!(
        ok && out.contains("pairs checked") && out.contains("minimum distance"),
        "{out}"
    );
}

#[test]
fn obstacles_of_a_task_file_are_hit() {
    let aim = path("fixtures/aims/example-5.10.aim");
    // a slab through the base's top face, and a ball far away
    let task = scratch(
        "task.toml",
        "[[obstacle]]\nname = \"slab\"\nshape = \"box\"\nsize = [3, 3, 0.2]\npose = [0, 0, 0.5, 0, 0, 0]\n\n[[obstacle]]\nname = \"ball\"\nshape = \"sphere\"\nradius = 0.5\npose = [100, 0, 0, 0, 0, 0]\n",
    );
    let r = json(&[
        "collide",
        "--aim",
        &aim,
        "--task",
        task.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(r["obstacle_collision"], true);
    let pairs = r["obstacle_pairs"].as_array().unwrap();
    assert!(
        pairs.iter().any(|p| p[0] == "v1" && p[1] == "slab"),
        "{pairs:?}"
    );
    assert!(pairs.iter().all(|p| p[1] == "slab"));
    assert!(r["obstacle_min_distance"].as_f64().unwrap() <= 0.0);
    // a bad obstacle is named with its line
    let bad = scratch("bad.toml", "[[obstacle]]\nshape = \"cone\"\n");
    let (ok, _, err) = modrob(&["collide", "--aim", &aim, "--task", bad.to_str().unwrap()]);
    assert!(
        !ok && err.contains("[[obstacle]] 1 (line 1)") && err.contains("cone"),
        "{err}"
    );
}

#[test]
fn assemblies_are_checked_by_body() {
    let db = path("fixtures/modules/IMPROV/modules.json");
    let asm = path("fixtures/modules/assemblies/improv-6dof.json");
    let r = json(&["collide", "--catalog", &db, "--assembly", &asm, "--json"]);
    assert!(r["min_distance"].as_f64().is_some());
    let listed = json(&[
        "collide",
        "--catalog",
        &db,
        "--assembly",
        &asm,
        "--list-pairs",
        "--json",
    ]);
    let bodies = listed["bodies"].as_array().unwrap();
    assert!(bodies.iter().all(|b| b.as_str().unwrap().starts_with('m')));
    assert_eq!(listed["joints"].as_array().unwrap().len(), 6);
}

#[test]
fn bad_input_is_refused_by_name() {
    let aim = path("fixtures/aims/example-5.10.aim");
    for (args, words) in [
        (vec!["--angles", "0,0"], "degrees of freedom"),
        (vec!["--angles", "0,nan,0"], "not a finite number"),
    ] {
        let mut a = vec!["collide", "--aim", &aim];
        a.extend(args);
        let (ok, _, err) = modrob(&a);
        assert!(!ok && err.contains(words), "{a:?}: {err}");
    }
    let file = scratch("short.txt", "0,0,0\n0,0\n");
    let (ok, _, err) = modrob(&[
        "collide",
        "--aim",
        &aim,
        "--postures",
        file.to_str().unwrap(),
    ]);
    assert!(
        !ok && err.contains("line 2") && err.contains("3 degrees of freedom"),
        "{err}"
    );
    let file = scratch("word.txt", "0,x,0\n");
    let (ok, _, err) = modrob(&[
        "collide",
        "--aim",
        &aim,
        "--postures",
        file.to_str().unwrap(),
    ]);
    assert!(!ok && err.contains("`x` is not a number"), "{err}");
}

#[test]
fn draw_paints_colliding_bodies_red() {
    let aim = arm();
    let rows = grid();
    let file = scratch("grid2.txt", &rows.join("\n"));
    let bulk = json(&[
        "collide",
        "--aim",
        &aim,
        "--postures",
        file.to_str().unwrap(),
        "--json",
    ]);
    let k = bulk["postures"]
        .as_array()
        .unwrap()
        .iter()
        .position(|r| r["self_collision"] == true)
        .unwrap();
    let svg = scratch("folded.svg", "");
    let (ok, _, err) = modrob(&[
        "draw",
        "--aim",
        &aim,
        "--angles",
        &rows[k],
        "--collisions",
        "-o",
        svg.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    // faces are shaded, so the red is in the part's class and the caption
    assert!(
        text.contains(" colliding\"") && text.contains("colliding: "),
        "no red body"
    );
    let free = bulk["postures"]
        .as_array()
        .unwrap()
        .iter()
        .position(|r| r["self_collision"] == false)
        .unwrap();
    let (ok, _, _) = modrob(&[
        "draw",
        "--aim",
        &aim,
        "--angles",
        &rows[free],
        "--collisions",
        "-o",
        svg.to_str().unwrap(),
    ]);
    assert!(ok);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(!text.contains(" colliding\"") && text.contains("no self-collision"));
}
