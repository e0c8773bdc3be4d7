//! The drawings checked as a person would look at them, through their SVG
//! structure: how many parts, which colours, where they lie, which hides which.

use modrob_aim::{Aim, Catalog, JointKind};
use modrob_draw::colour::{self, Rgb};
use modrob_draw::graph::{draw_graph, GraphOptions};
use modrob_draw::{draw_robot, DrawOptions, Item, Picture, View};

/// The arm of (5.22) (Examples 5.6, 5.10): a fixed base and three prisms, R joints.
const ARM: &str = "1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0";

fn groups<'a>(p: &'a Picture, class: &str) -> Vec<&'a [Item]> {
    p.items
        .iter()
        .filter_map(|i| match i {
            Item::Group {
                class: c, items, ..
            } if c == class => Some(items.as_slice()),
            _ => None,
        })
        .collect()
}

fn polygons(items: &[Item]) -> Vec<(&Vec<(f64, f64)>, Rgb)> {
    items
        .iter()
        .filter_map(|i| match i {
            Item::Polygon { points, fill, .. } => Some((points, *fill)),
            _ => None,
        })
        .collect()
}

/// Whether `c` is `base` lit by some light in [0.5, 1] (the shading of faces):
/// every channel the same fraction of `base`'s, to rounding.
fn is_shade_of(c: Rgb, base: Rgb) -> bool {
    let (b, x) = ([base.0, base.1, base.2], [c.0, c.1, c.2]);
    let k = (0..3).max_by_key(|&i| b[i]).unwrap_or(0);
    let t = f64::from(x[k]) / f64::from(b[k]);
    (0.5..=1.0).contains(&t) && (0..3).all(|i| (f64::from(b[i]) * t - f64::from(x[i])).abs() <= 1.5)
}

#[test]
fn the_arm_has_its_parts_in_their_colours() {
    let aim = Aim::parse(ARM).unwrap();
    let c = Catalog::thesis();
    let o = DrawOptions::default();
    let p = draw_robot(&aim, &c, 0, &[0.0; 3], &o).unwrap();
    let svg = p.to_svg();
    assert_eq!(svg.matches("<g class=\"link\">").count(), 3);
    assert_eq!(svg.matches("<g class=\"link base\">").count(), 1);
    assert_eq!(svg.matches("<g class=\"joint revolute\">").count(), 3);
    assert_eq!(svg.matches("<svg").count(), 1);
    // Axis-aligned boxes seen from the iso diagonal show three faces each.
    for g in groups(&p, "link")
        .into_iter()
        .chain(groups(&p, "link base"))
    {
        assert_eq!(polygons(g).len(), 3);
    }
    let red = colour::joint(JointKind::Revolute);
    for g in groups(&p, "joint revolute") {
        let polys = polygons(g);
        // About half the 16 sides of the cylinder, and at most one end cap.
        assert!((6..=10).contains(&polys.len()), "{}", polys.len());
        assert!(polys.iter().all(|(_, f)| is_shade_of(*f, red)));
    }
    for (_, f) in polygons(groups(&p, "link base")[0]) {
        assert!(is_shade_of(f, colour::BASE));
    }
    for (_, f) in groups(&p, "link").into_iter().flat_map(polygons) {
        assert!(is_shade_of(f, colour::LINK));
    }
    // The legend names the one joint type drawn.
    assert_eq!(groups(&p, "legend").len(), 1);
    assert!(svg.contains(">revolute</text>") && !svg.contains(">prismatic</text>"));
}

#[test]
fn the_drawing_fills_its_frame_and_stays_inside() {
    let aim = Aim::parse(ARM).unwrap();
    let c = Catalog::thesis();
    for view in [View::Iso, View::Front, View::Top] {
        let o = DrawOptions {
            view,
            legend: false,
            ..DrawOptions::default()
        };
        let p = draw_robot(&aim, &c, 0, &[0.3, -std::f64::consts::FRAC_PI_6, 1.0], &o).unwrap();
        let pts: Vec<(f64, f64)> = p
            .flat_items()
            .into_iter()
            .filter_map(|i| match i {
                Item::Polygon { points, .. } => Some(points.clone()),
                _ => None,
            })
            .flatten()
            .collect();
        let (x0, x1) = pts
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.0), b.max(p.0)));
        let (y0, y1) = pts
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.1), b.max(p.1)));
        let m = o.margin;
        let (w, h) = (f64::from(o.width), f64::from(o.height));
        let eps = 1e-6;
        assert!(x0 >= m - eps && x1 <= w - m + eps && y0 >= m - eps && y1 <= h - m + eps);
        // Fitted: the drawing spans the frame on one axis.
        let spans_w = (x1 - x0 - (w - 2.0 * m)).abs() < 1e-6;
        let spans_h = (y1 - y0 - (h - 2.0 * m)).abs() < 1e-6;
        assert!(spans_w || spans_h, "{view:?}: {x0} {x1} {y0} {y1}");
    }
}

#[test]
fn every_joint_type_has_its_colour() {
    // The hybrid robot of Fig. 3.6 (Example 4.6) with a P and an H joint added.
    let aim = Aim::parse("10 5 1 0 0 L\n0 1 0 0 0 B\n9 0 0 1 0 L\n0 0 2 0 3 B\n0 0 0 5 0 L\n0 0 0 0 4 L\nC C R P H 0").unwrap();
    let c = Catalog::thesis();
    let p = draw_robot(&aim, &c, 0, &[0.0; 7], &DrawOptions::default()).unwrap();
    for (class, kind) in [
        ("joint cylindrical", JointKind::Cylindrical),
        ("joint revolute", JointKind::Revolute),
        ("joint prismatic", JointKind::Prismatic),
        ("joint helical", JointKind::Helical),
    ] {
        let gs = groups(&p, class);
        assert_eq!(
            gs.len(),
            if kind == JointKind::Cylindrical { 2 } else { 1 },
            "{class}"
        );
        for g in gs {
            assert!(
                polygons(g)
                    .iter()
                    .all(|(_, f)| is_shade_of(*f, colour::joint(kind))),
                "{class}"
            );
        }
    }
    // Joint kinds have different colours.
    let mut hexes: Vec<String> = colour::legend().iter().map(|(_, c)| c.hex()).collect();
    hexes.sort();
    hexes.dedup();
    assert_eq!(hexes.len(), 5);
}

#[test]
fn a_joint_behind_a_link_is_painted_first() {
    // A cube with joints on its +y face (away from a front viewer, who looks
    // along +y of the world frame = −y of the base frame) and on its −y face.
    let aim = Aim::parse("2 4 B\n1 0 B\n0 1 B\nR P 0").unwrap();
    let c = Catalog::thesis();
    let o = DrawOptions {
        view: View::Front,
        legend: false,
        ..DrawOptions::default()
    };
    let p = draw_robot(&aim, &c, 0, &[0.0; 2], &o).unwrap();
    let pos = |class: &str| {
        p.items
            .iter()
            .position(|i| matches!(i, Item::Group { class: c, .. } if c == class))
            .unwrap()
    };
    let base = pos("link base");
    // Base-frame +y is world −y: towards the front viewer.
    assert!(
        pos("joint revolute") > base,
        "the joint in front is painted after"
    );
    assert!(
        pos("joint prismatic") < base,
        "the joint behind is painted before"
    );
}

#[test]
fn drawings_are_deterministic_and_labelled() {
    let aim = Aim::parse(ARM).unwrap();
    let c = Catalog::thesis();
    let o = DrawOptions {
        labels: true,
        port_labels: true,
        ..DrawOptions::default()
    };
    let a = draw_robot(&aim, &c, 0, &[0.0; 3], &o).unwrap().to_svg();
    let b = draw_robot(&aim, &c, 0, &[0.0; 3], &o).unwrap().to_svg();
    assert_eq!(a, b);
    for l in ["v1", "v2", "v3", "v4", "e1", "e2", "e3"] {
        assert!(a.contains(&format!(">{l}</text>")), "{l}");
    }
    // Port numbers of the prisms' seen faces: a side face shows two ports.
    assert!(a.matches(">10</text>").count() + a.matches(">9</text>").count() >= 1);
}

#[test]
fn bad_input_is_an_error() {
    let c = Catalog::thesis();
    let aim = Aim::parse(ARM).unwrap();
    let o = DrawOptions::default();
    let e = draw_robot(&aim, &c, 0, &[0.0; 2], &o).unwrap_err();
    assert!(e.to_string().contains("2 joint values given"), "{e}");
    assert!(draw_robot(&aim, &c, 0, &[f64::NAN; 3], &o).is_err());
    assert!(draw_robot(&aim, &c, 7, &[0.0; 3], &o).is_err());
    // Port 11 does not exist on a prism.
    let bad = Aim::parse("1 0 0 FB\n11 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0").unwrap();
    let e = draw_robot(&bad, &c, 0, &[0.0; 3], &o).unwrap_err();
    assert!(e.to_string().contains("port 11"), "{e}");
    let big = DrawOptions {
        width: 0,
        ..DrawOptions::default()
    };
    assert!(draw_robot(&aim, &c, 0, &[0.0; 3], &big).is_err());
}

#[test]
fn the_png_shows_the_joint_colours() {
    let aim = Aim::parse(ARM).unwrap();
    let c = Catalog::thesis();
    let p = draw_robot(&aim, &c, 0, &[0.0; 3], &DrawOptions::default()).unwrap();
    let png = p.to_png().unwrap();
    let img = tiny_skia::Pixmap::decode_png(&png).unwrap();
    assert_eq!((img.width(), img.height()), (p.width, p.height));
    let red = colour::joint(JointKind::Revolute);
    let reddish = img
        .pixels()
        .iter()
        .filter(|px| {
            let c = Rgb(px.red(), px.green(), px.blue());
            is_shade_of(c, red)
        })
        .count();
    assert!(reddish > 200, "{reddish} red pixels");
    let base = img
        .pixels()
        .iter()
        .filter(|px| is_shade_of(Rgb(px.red(), px.green(), px.blue()), colour::BASE))
        .count();
    assert!(base > 100, "{base} base pixels");
}

#[test]
fn the_graph_of_example_4_17s_chain() {
    let aim = Aim::parse("1 0 B\n2 1 L\n0 2 L\nR R 0").unwrap();
    let p = draw_graph(
        &aim,
        0,
        &GraphOptions {
            catalog: Some(Catalog::thesis()),
            ..GraphOptions::default()
        },
    )
    .unwrap();
    let svg = p.to_svg();
    assert_eq!(svg.matches("<circle").count(), 3);
    assert_eq!(svg.matches("<g class=\"vertex root\">").count(), 1);
    assert_eq!(svg.matches("<line").count(), 2);
    // Edges in the R colour, ports at both ends of both edges.
    assert_eq!(
        svg.matches(&format!(
            "stroke=\"{}\" stroke-width=\"2.5\"",
            colour::joint(JointKind::Revolute).hex()
        ))
        .count(),
        2
    );
    assert_eq!(svg.matches("font-size=\"9\"").count(), 4);
    // A chain is laid out in three levels.
    let cy: Vec<&str> = svg
        .match_indices("cy=\"")
        .map(|(i, _)| &svg[i + 4..i + 9])
        .collect();
    assert_eq!(cy.len(), 3);
    assert!(draw_graph(&aim, 5, &GraphOptions::default()).is_err());
}
