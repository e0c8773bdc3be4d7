//! End-to-end runs of `modrob grasp manipulate` (thesis 7.4.5.3).

mod common;
use common::{json, modrob};

/// The thesis' example on a coarse graph (4° steps, 36 labels), then `rest`.
fn example<'a>(rest: &[&'a str]) -> Vec<&'a str> {
    let mut args = vec![
        "grasp",
        "manipulate",
        "--object",
        "ellipse:4,2.5",
        "--mu",
        "0.3",
        "--fingers",
        "3",
        "--turn",
        "120",
        "--step",
        "4",
        "--grid",
        "36",
    ];
    args.extend_from_slice(rest);
    args
}

#[test]
fn the_plan_is_printed_as_json_of_the_agreed_form() {
    let v = json(&example(&["--json"]));
    let top: Vec<&String> = v.as_object().unwrap().keys().collect();
    assert_eq!(top, vec!["phases", "turned_deg"]);
    assert!((v["turned_deg"].as_f64().unwrap() - 120.0).abs() < 1e-9);
    let phases = v["phases"].as_array().unwrap();
    assert!(phases.len() >= 2);
    let mut angle = 0.0;
    for p in phases {
        let keys: Vec<&String> = p.as_object().unwrap().keys().collect();
        assert_eq!(
            keys,
            vec![
                "contacts",
                "fc_modes",
                "finger_angles",
                "kind",
                "lifted",
                "object_angle"
            ]
        );
        let steps = p["contacts"].as_array().unwrap().len();
        for k in ["object_angle", "fc_modes", "finger_angles"] {
            assert_eq!(p[k].as_array().unwrap().len(), steps, "{k}");
        }
        for c in p["contacts"].as_array().unwrap() {
            assert_eq!(c.as_array().unwrap().len(), 3);
        }
        for modes in p["fc_modes"].as_array().unwrap() {
            // Force closure at every step; fingers 1-based.
            assert!(!modes.as_array().unwrap().is_empty());
            for set in modes.as_array().unwrap() {
                for f in set.as_array().unwrap() {
                    assert!((1..=3).contains(&f.as_u64().unwrap()));
                }
            }
        }
        let a = p["object_angle"].as_array().unwrap();
        assert!((a[0].as_f64().unwrap() - angle).abs() < 1e-9);
        angle = a[a.len() - 1].as_f64().unwrap();
        match p["kind"].as_str().unwrap() {
            "roll" => assert!(p["lifted"].is_null()),
            "gait" => {
                assert_eq!(steps, 2);
                assert!((1..=3).contains(&p["lifted"].as_u64().unwrap()));
            }
            other => panic!("kind {other}"),
        }
    }
}

#[test]
fn text_and_frames() {
    let dir = std::env::temp_dir().join(format!("modrob-manipulate-{}", std::process::id()));
    let d = dir.to_str().unwrap();
    let (ok, out, err) = modrob(&example(&["--frames", d]));
    assert!(ok, "{err}");
    assert!(
        out.contains("turned 120.00°") && out.contains("fewest relocations"),
        "{out}"
    );
    assert!(out.contains("gait") && out.contains("roll"), "{out}");
    for f in [
        "frame-001.svg",
        "snapshots.svg",
        "snapshots.png",
        "contacts.svg",
        "player.html",
    ] {
        assert!(dir.join(f).exists(), "{f}");
    }
    let html = std::fs::read_to_string(dir.join("player.html")).unwrap();
    assert!(html.matches("<svg").count() > 5);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_input_is_a_clear_error() {
    let hand = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/hands/fig7-14-three-fingers.toml"
    );
    let bad_hand =
        std::env::temp_dir().join(format!("modrob-bad-hand-{}.toml", std::process::id()));
    std::fs::write(
        &bad_hand,
        std::fs::read_to_string(hand)
            .unwrap()
            .replace("tip_radius = 0.7", "tip_radius = 0"),
    )
    .unwrap();
    let bad = bad_hand.to_str().unwrap();
    for (edit, needle) in [
        (("--mu", "0.3"), ("--mu", "-1"), "μ = -1"),
        (("--fingers", "3"), ("--fingers", "4"), "--fingers 4"),
        (("--turn", "120"), ("--turn", "0"), "turn"),
        (("--grid", "36"), ("--grid", "1"), "grid"),
        (
            ("--object", "ellipse:4,2.5"),
            ("--object", "ellipse:4"),
            "semi-axes",
        ),
        (("--step", "4"), ("--step", "nan"), "finite"),
        (("--step", "4"), ("--hand", bad), "tip_radius"),
    ]
    .map(|(a, b, n)| ((a, b), n))
    {
        let mut args = example(&[]);
        let at = args.iter().position(|x| *x == edit.0 .0).unwrap();
        args[at] = edit.1 .0;
        args[at + 1] = edit.1 .1;
        let (ok, _, err) = modrob(&args);
        assert!(!ok && err.contains(needle), "{args:?}: {err}");
    }
    std::fs::remove_file(&bad_hand).ok();
}
