//! `modrob draw` and `--gallery` end to end: files written, their structure, and bad input.

mod common;
use common::{enumerate_serial_fb, modrob};

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("modrob-draw-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

const ARM: &str = "1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0\n";

#[test]
fn draw_writes_svg_png_and_graphs() {
    let dir = tmp("ok");
    let aim = dir.join("arm.aim");
    std::fs::write(&aim, ARM).unwrap();
    let a = aim.to_str().unwrap();
    let svg = dir.join("arm.svg");
    let (ok, out, err) = modrob(&[
        "draw",
        "--aim",
        a,
        "--angles",
        "0,-0.5236,0",
        "--view",
        "front",
        "--labels",
        "-o",
        svg.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("wrote"), "{out}");
    let s = std::fs::read_to_string(&svg).unwrap();
    assert_eq!(s.matches("<g class=\"joint revolute\">").count(), 3);
    assert_eq!(s.matches("<g class=\"link").count(), 4);
    let png = dir.join("arm.png");
    let (ok, _, err) = modrob(&["draw", "--aim", a, "-o", png.to_str().unwrap(), "--json"]);
    assert!(ok, "{err}");
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    let graph = dir.join("graph.svg");
    let (ok, _, err) = modrob(&["draw", "--aim", a, "--graph", "-o", graph.to_str().unwrap()]);
    assert!(ok, "{err}");
    let g = std::fs::read_to_string(&graph).unwrap();
    assert_eq!(g.matches("<circle").count(), 4);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn draw_refuses_bad_input_clearly() {
    let dir = tmp("bad");
    let aim = dir.join("arm.aim");
    std::fs::write(&aim, ARM).unwrap();
    let a = aim.to_str().unwrap();
    let out = dir.join("x.svg");
    let o = out.to_str().unwrap();
    let (ok, _, err) = modrob(&["draw", "--aim", a, "--angles", "0,0", "-o", o]);
    assert!(!ok && err.contains("2 joint values given"), "{err}");
    let (ok, _, err) = modrob(&["draw", "--aim", a, "--view", "side", "-o", o]);
    assert!(!ok && err.contains("unknown view"), "{err}");
    let (ok, _, err) = modrob(&[
        "draw",
        "--aim",
        a,
        "-o",
        dir.join("x.txt").to_str().unwrap(),
    ]);
    assert!(!ok && err.contains(".svg or .png"), "{err}");
    let blocker = dir.join("file");
    std::fs::write(&blocker, "x").unwrap();
    let (ok, _, err) = modrob(&[
        "draw",
        "--aim",
        a,
        "-o",
        blocker.join("x.svg").to_str().unwrap(),
    ]);
    assert!(!ok && err.contains("cannot write"), "{err}");
    let bad = dir.join("bad.aim");
    std::fs::write(&bad, "1 0 0 FB\n11 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0\n").unwrap();
    let (ok, _, err) = modrob(&["draw", "--aim", bad.to_str().unwrap(), "-o", o]);
    assert!(!ok && err.contains("port 11"), "{err}");
    assert!(!err.contains("panicked"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn enumerate_gallery_has_a_card_per_configuration() {
    let dir = tmp("gallery");
    let g = dir.join("g");
    let (ok, out, err) = modrob(&enumerate_serial_fb(
        "L,L",
        "R,R",
        &["--gallery", g.to_str().unwrap()],
    ));
    assert!(ok, "{err}");
    assert!(out.contains("14 distinct"), "{out}");
    let html = std::fs::read_to_string(g.join("index.html")).unwrap();
    assert_eq!(html.matches("<div class=\"card\"").count(), 14);
    assert_eq!(html.matches("<svg").count(), 14);
    assert_eq!(html.matches("different-ends (filter)").count(), 14);
    assert!(html.contains("hashed AIM") && html.contains("<script>"));
    assert!(
        !html.contains("http://")
            || html.matches("http://").count()
                == html.matches("xmlns=\"http://www.w3.org/2000/svg\"").count()
    );
    // Too many: a clear error that suggests a filter.
    let (ok, _, err) = modrob(&[
        "enumerate",
        "--links",
        "L,L,L",
        "--joints",
        "R,R,R",
        "--base",
        "FB",
        "--gallery",
        dir.join("big").to_str().unwrap(),
        "--gallery-max",
        "50",
    ]);
    assert!(!ok, "too many");
    assert!(
        err.contains("more than the gallery's limit of 50") && err.contains("--rule"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn optimize_gallery_is_best_first() {
    let dir = tmp("optimize");
    let g = dir.join("best");
    let (ok, _, err) = modrob(&[
        "optimize",
        "--gallery",
        g.to_str().unwrap(),
        "--gallery-top",
        "5",
    ]);
    assert!(ok, "{err}");
    let html = std::fs::read_to_string(g.join("index.html")).unwrap();
    assert_eq!(html.matches("<div class=\"card\"").count(), 5);
    let psi: Vec<f64> = html
        .match_indices("data-s0=\"")
        .map(|(i, _)| {
            let rest = &html[i + 9..];
            rest[..rest.find('"').unwrap()].parse().unwrap()
        })
        .collect();
    assert_eq!(psi.len(), 5);
    assert!(psi.windows(2).all(|w| w[0] >= w[1]), "{psi:?}");
    assert!(psi[0] > 0.0);
    std::fs::remove_dir_all(&dir).unwrap();
}
