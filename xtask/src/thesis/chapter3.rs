//! Chapter 3 and Section 4.1: rotation groups, cycle indices, Pólya inventories and
//! joint assembly patterns, all computed from the built-in catalog's port geometry.

use super::Page;
use modrob_aim::patterns::{Labelling, PatternRequest};
use modrob_aim::{Catalog, LinkType};
use modrob_groups::{burnside_count, PatternInventory};
use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use std::fmt::Write as _;

/// One printed row of Table 3.1 or 3.2: axis, angle (degrees), images, cycle type.
struct PrintedRow {
    axis: &'static str,
    angle: f64,
    images: &'static [usize],
    cycle_type: &'static [usize],
}

macro_rules! rows {
    ($( $axis:literal $angle:literal [$($i:literal),*] {$($t:literal),*} )*) => {
        &[ $( PrintedRow { axis: $axis, angle: $angle as f64, images: &[$($i),*], cycle_type: &[$($t),*] } ),* ]
    };
}

/// Table 3.1 as printed.
const TABLE_3_1: &[PrintedRow] = rows! {
    "identity" 0 [1,2,3,4,5,6,7,8,9,10] {10,0,0,0,0,0,0,0,0,0}
    "k" 90 [3,4,5,6,7,8,1,2,9,10] {2,0,0,2,0,0,0,0,0,0}
    "k" 180 [5,6,7,8,1,2,3,4,9,10] {2,0,0,4,0,0,0,0,0,0}
    "k" 270 [7,8,1,2,3,4,5,6,9,10] {2,0,0,2,0,0,0,0,0,0}
    "i" 180 [2,1,8,7,6,5,4,3,10,9] {0,5,0,0,0,0,0,0,0,0}
    "j" 180 [6,5,4,3,2,1,8,7,10,9] {0,5,0,0,0,0,0,0,0,0}
    "i + j" 180 [4,3,2,1,8,7,6,5,10,9] {0,5,0,0,0,0,0,0,0,0}
    "i - j" 180 [8,7,6,5,4,3,2,1,10,9] {0,5,0,0,0,0,0,0,0,0}
};

/// Table 3.2 as printed.
const TABLE_3_2: &[PrintedRow] = rows! {
    "identity" 0 [1,2,3,4,5,6] {6,0,0,0,0,0}
    "k" 90 [2,3,4,1,5,6] {2,0,0,1,0,0}
    "k" 180 [3,4,1,2,5,6] {2,2,0,0,0,0}
    "k" 270 [4,1,2,3,5,6] {2,0,0,1,0,0}
    "i" 90 [1,5,3,6,4,2] {2,0,0,1,0,0}
    "i" 180 [1,4,3,2,6,5] {2,2,0,0,0,0}
    "i" 270 [1,6,3,5,2,4] {2,0,0,1,0,0}
    "j" 90 [5,2,6,4,3,1] {2,0,0,1,0,0}
    "j" 180 [3,2,1,4,6,5] {2,2,0,0,0,0}
    "j" 270 [6,2,5,4,1,3] {2,0,0,1,0,0}
    "i + j" 180 [2,1,4,3,6,5] {0,3,0,0,0,0}
    "i - j" 180 [4,3,2,1,6,5] {0,3,0,0,0,0}
    "j + k" 180 [3,5,1,6,2,4] {0,3,0,0,0,0}
    "j - k" 180 [3,6,1,5,4,2] {0,3,0,0,0,0}
    "i + k" 180 [5,4,6,2,1,3] {0,3,0,0,0,0}
    "i - k" 180 [6,4,5,2,3,1] {0,3,0,0,0,0}
    "i + j + k" 120 [2,5,4,6,1,3] {0,0,2,0,0,0}
    "i + j + k" 240 [5,1,6,3,2,4] {0,0,2,0,0,0}
    "i + j - k" 120 [6,1,5,3,4,2] {0,0,2,0,0,0}
    "i + j - k" 240 [2,6,4,5,3,1] {0,0,2,0,0,0}
    "j + k - i" 120 [6,3,5,1,2,4] {0,0,2,0,0,0}
    "j + k - i" 240 [4,5,2,6,3,1] {0,0,2,0,0,0}
    "j - k - i" 120 [4,6,2,5,1,3] {0,0,2,0,0,0}
    "j - k - i" 240 [5,3,6,1,4,2] {0,0,2,0,0,0}
};

/// Parses "i + j - k" into a vector.
fn axis_vector(label: &str) -> Option<Vector3<f64>> {
    if label == "identity" {
        return None;
    }
    let mut v = Vector3::zeros();
    let mut sign = 1.0;
    for tok in label.split_whitespace() {
        match tok {
            "+" => sign = 1.0,
            "-" => sign = -1.0,
            "i" => v.x += sign,
            "j" => v.y += sign,
            "k" => v.z += sign,
            _ => return None,
        }
    }
    Some(v)
}

/// Axis and angle (radians, in [0, π]) of a rotation matrix, robust at π.
fn axis_angle(m: &Matrix3<f64>) -> Option<(Vector3<f64>, f64)> {
    let cos = ((m.trace() - 1.0) / 2.0).clamp(-1.0, 1.0);
    let angle = cos.acos();
    if angle < 1e-9 {
        return None;
    }
    let axis = if std::f64::consts::PI - angle < 1e-6 {
        let b = (m + Matrix3::identity()) / 2.0;
        let col = (0..3)
            .map(|c| b.column(c).into_owned())
            .max_by(|a, b| a.norm().total_cmp(&b.norm()))?;
        col.normalize()
    } else {
        Vector3::new(
            m[(2, 1)] - m[(1, 2)],
            m[(0, 2)] - m[(2, 0)],
            m[(1, 0)] - m[(0, 1)],
        ) / (2.0 * angle.sin())
    };
    Some((axis, angle))
}

/// Computed axis as an i/j/k combination (first non-zero component positive) and
/// angle in degrees by the right-hand rule (0..360).
fn describe(m: &Matrix3<f64>) -> String {
    match axis_angle(m) {
        None => "identity".into(),
        Some((mut axis, mut angle)) => {
            let first = axis.iter().copied().find(|x| x.abs() > 1e-6).unwrap_or(1.0);
            if first < 0.0 {
                axis = -axis;
                angle = std::f64::consts::TAU - angle;
            }
            let big = axis.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            let mut parts = String::new();
            for (c, name) in axis.iter().zip(["i", "j", "k"]) {
                let q = c / big;
                if q.abs() > 1e-6 {
                    if !parts.is_empty() {
                        parts.push_str(if q > 0.0 { " + " } else { " - " });
                    }
                    parts.push_str(name);
                }
            }
            format!("{parts} {:.0}°", angle.to_degrees())
        }
    }
}

fn table_page(title: &str, link: &LinkType, printed: &[PrintedRow], errata: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "## {title}\n");
    let _ = writeln!(
        s,
        "Derived from the port geometry of link `{}` ({} ports): {} symmetric rotations. Each printed row is matched to the computed rotation with the same permutation; the axis and angle are then checked by the right-hand rule, and the cycle type is recomputed.\n",
        link.name,
        link.port_count(),
        link.rotation_group().order()
    );
    let _ = writeln!(s, "| printed axis, angle | permutation (1-based) | computed rotation | printed type | computed type | verdict |");
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    let rots = link.rotation_group().rotations();
    let mut matched = vec![false; rots.len()];
    for row in printed {
        let found = rots.iter().position(|r| r.ports.one_based() == row.images);
        let (computed, ctype, verdict) = match found {
            None => (
                "—".to_string(),
                "—".to_string(),
                "**not a symmetric rotation of this port set**".to_string(),
            ),
            Some(i) => {
                matched[i] = true;
                let m = rots[i].matrix.unwrap_or_else(Matrix3::identity);
                let ct = rots[i].ports.cycle_type();
                let mut verdicts = Vec::new();
                if let Some(a) = axis_vector(row.axis) {
                    let ax = Unit::new_normalize(a);
                    let expect = Rotation3::from_axis_angle(&ax, row.angle.to_radians());
                    let opposite = Rotation3::from_axis_angle(&ax, -row.angle.to_radians());
                    if (expect.matrix() - m).norm() < 1e-9 {
                    } else if (opposite.matrix() - m).norm() < 1e-9 {
                        verdicts
                            .push("**misprint: turns the opposite way** (erratum 10a)".to_string());
                    } else {
                        verdicts.push("**axis/angle do not give this permutation**".to_string());
                    }
                }
                if ct != row.cycle_type {
                    verdicts.push("**misprint: cycle type** (erratum 1)".to_string());
                }
                if verdicts.is_empty() {
                    verdicts.push("as printed".into());
                }
                (describe(&m), format!("{ct:?}"), verdicts.join("; "))
            }
        };
        let label = if row.axis == "identity" {
            "identity".to_string()
        } else {
            format!("{} {}°", row.axis, row.angle)
        };
        let _ = writeln!(
            s,
            "| {label} | {:?} | {computed} | {:?} | {ctype} | {verdict} |",
            row.images, row.cycle_type
        );
    }
    for (i, r) in rots.iter().enumerate() {
        if !matched[i] {
            let _ = writeln!(
                s,
                "| (not printed) | {:?} | {} | — | {:?} | **missing from the printed table** |",
                r.ports.one_based(),
                describe(&r.matrix.unwrap_or_else(Matrix3::identity)),
                r.ports.cycle_type()
            );
        }
    }
    let _ = writeln!(s, "\n{errata}\n");
    let _ = writeln!(
        s,
        "Cycle index (Def. 3.11), computed: `P = {}`\n",
        link.rotation_group().port_group().cycle_index()
    );
    s
}

fn count_row(
    catalog: &Catalog,
    link: &str,
    joints: &[&str],
    labelling: Labelling,
    keyed_p: bool,
) -> Result<(String, String, usize, String), String> {
    let l = catalog.link(link).map_err(|e| e.to_string())?;
    let js = joints
        .iter()
        .map(|j| catalog.joint(j))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| e.to_string())?;
    let req = PatternRequest::with_keyed_prismatic(l, js, labelling, keyed_p)
        .map_err(|e| e.to_string())?;
    let c = req.count();
    let listed = req.representatives().map_err(|e| e.to_string())?.count();
    let burnside = if req.uses_orientations() {
        "n/a (ORIENT)".to_string()
    } else {
        burnside_count(l.rotation_group().port_group(), &req.content())
            .map_err(|e| e.to_string())?
            .to_string()
    };
    Ok((
        c.distinct.to_string(),
        c.placements.to_string(),
        listed,
        burnside,
    ))
}

/// The Chapter 3 page and the Section 4.1 page.
pub fn pages() -> Result<Vec<Page>, String> {
    let catalog = Catalog::thesis();
    let prism = catalog.link("L").map_err(|e| e.to_string())?;
    let cube = catalog.link("B").map_err(|e| e.to_string())?;

    let mut s = String::new();
    let _ = writeln!(s, "# Chapter 3: symmetric rotations and Pólya's theorem\n");
    let _ = writeln!(s, "Generated by `cargo xtask thesis` from the built-in catalog (`fixtures/catalogs/thesis.toml`); do not edit.\n");
    s.push_str(&table_page("Table 3.1: symmetric rotation group of the prism L", prism, TABLE_3_1, "Printed (3.10): `P = 1/8 (x1^10 + x1^2 x2^4 + 2 x1^2 x4^2 + 4 x2^5)`. The printed type of row k 180° is `{2,0,0,4,…}`; (1 5)(2 6)(3 7)(4 8) has type `{2,4,0,…}`, which (3.10) itself uses."));
    s.push_str(&table_page("Table 3.2: symmetric rotation group of the cube B", cube, TABLE_3_2, "Printed (3.11): `P = 1/24 (x1^6 + 3 x1^2 x2^2 + 6 x1^2 x4 + 6 x2^3 + 8 x3^2)`. The rows j 90° and j 270° turn the opposite way to the i and k rows under the right-hand rule; the set of permutations is the group all the same."));
    let inv = PatternInventory::new(&cube.rotation_group().port_group().cycle_index(), 2);
    let _ = writeln!(
        s,
        "## Example 3.13: painting the cube in two colours (3.14)\n"
    );
    let _ = writeln!(
        s,
        "Computed: `I_P = {inv}`; total {} distinct paintings of 64.\n",
        inv.total()
    );
    let _ = writeln!(s, "Printed: `I_P = y1^6 + y1^5 y2 + 2 y1^4 y2^2 + 2 y1^3 y2^3 + 2 y1^2 y2^4 + y1 y2^5 + y2^6` (the thesis numbers the colours from 1), total 10.\n");
    let fb = catalog.link("FB").map_err(|e| e.to_string())?;
    let _ = writeln!(
        s,
        "The fixed base `FB` has the cube's ports but cannot turn: its group has order {}.",
        fb.rotation_group().order()
    );

    let mut p = String::new();
    let _ = writeln!(p, "# Section 4.1: joint assembly patterns\n");
    let _ = writeln!(p, "Generated by `cargo xtask thesis`; do not edit. *Distinct* is the Pólya coefficient (Thm. 3.12); *listed* counts the orbit engine's representatives; *Burnside* counts orbits from each group element's fixed patterns; *placements* ignore symmetry.\n");
    let inv = PatternInventory::new(&prism.rotation_group().port_group().cycle_index(), 3);
    let _ = writeln!(
        p,
        "## Example 4.3: the inventory (4.3) of the prism with ATT = {{0, R, H}}\n"
    );
    let _ = writeln!(
        p,
        "| term | printed coefficient | computed coefficient |\n|---|---|---|"
    );
    for (term, printed, content) in [
        ("y0^9 y1", 2, [9, 1, 0]),
        ("y0^8 y1^2", 9, [8, 2, 0]),
        ("y0^8 y1 y2", 12, [8, 1, 1]),
        ("y0^7 y1^2 y2", 46, [7, 2, 1]),
        ("y0^6 y1^3 y2", 106, [6, 3, 1]),
        ("y0^5 y1^4 y2", 160, [5, 4, 1]),
        ("y0^9 y2", 2, [9, 0, 1]),
    ] {
        let c = inv.coefficient(&content).map_err(|e| e.to_string())?;
        let mark = if c.to_string() == printed.to_string() {
            ""
        } else {
            " **differs**"
        };
        let _ = writeln!(p, "| `{term}` | {printed} | {c}{mark} |");
    }
    let _ = writeln!(p, "\nThe whole inventory has {} terms and {} distinct patterns in all (3^10 = 59049 patterns).\n", inv.terms().count(), inv.total());
    let _ = writeln!(p, "## Counts on the prism L\n");
    let _ = writeln!(p, "| joints | joints of a type | printed | distinct | listed | Burnside | placements |\n|---|---|---|---|---|---|---|");
    for (joints, labelling, printed) in [
        (
            &["R", "H"][..],
            Labelling::Identical,
            "12 / 90 (Example 4.3)",
        ),
        (
            &["R", "R", "R", "H"][..],
            Labelling::Identical,
            "106 / 840 (Example 4.3)",
        ),
        (
            &["R", "R"][..],
            Labelling::Identical,
            "9 (Example 6.4; erratum 9)",
        ),
        (&["R", "R"][..], Labelling::Labelled, "12 (Example 4.17)"),
        (
            &["C", "C", "R"][..],
            Labelling::Identical,
            "46 (Step 5a; erratum 8a)",
        ),
        (
            &["C", "C", "R"][..],
            Labelling::Labelled,
            "— (erratum 8a: 90)",
        ),
        (&["R", "P", "H", "C"][..], Labelling::Identical, "—"),
    ] {
        let (d, pl, listed, b) = count_row(&catalog, "L", joints, labelling, false)?;
        let lab = if labelling == Labelling::Labelled {
            "labelled"
        } else {
            "identical"
        };
        let _ = writeln!(
            p,
            "| {} | {lab} | {printed} | {d} | {listed} | {b} | {pl} |",
            joints.join(",")
        );
    }
    let _ = writeln!(p, "\nStep 5a of RobotEnumerate says three *different* labelled joints give 46 patterns; 46 is the count with the two C joints identical, and three labelled joints give 90 (erratum 8a). Example 6.4's nine patterns are those of two identical joints; Chapter 4's twelve are those of two labelled ones (erratum 9).\n");

    // ORIENT, 4.1.3
    let _ = writeln!(
        p,
        "## 4.1.3: limited revolute joints and keyed orientations (Fig. 4.4, Table 4.2)\n"
    );
    let g = prism.rotation_group().orientation_group();
    let _ = writeln!(p, "Each of the prism's 10 ports has 4 keyed orientations (orientations 4n−3 … 4n on port n): the rotation group acts on 40 orientations with order {}; orbits of orientations: {}.\n", g.order(), g.orbits().len());
    let _ = writeln!(
        p,
        "| joints | realisable patterns | distinct (OrbitEnumerate) |\n|---|---|---|"
    );
    for joints in [
        &["Rl"][..],
        &["Rl", "R"][..],
        &["Rl", "Rl"][..],
        &["P", "R"][..],
    ] {
        let (d, pl, _, _) = count_row(&catalog, "L", joints, Labelling::Labelled, true)?;
        let note = if joints.contains(&"P") {
            ", P keyed: Remark of 4.2, Fig. 4.6"
        } else {
            ""
        };
        let _ = writeln!(p, "| {} (labelled{note}) | {pl} | {d} |", joints.join(","));
    }
    let rl = catalog.joint("Rl").map_err(|e| e.to_string())?;
    let r = catalog.joint("R").map_err(|e| e.to_string())?;
    let req =
        PatternRequest::new(prism, vec![rl, r], Labelling::Labelled).map_err(|e| e.to_string())?;
    // Table 4.2: f1 has R_l in orientation 1, f2 in orientation 3 (both on port 1).
    let single =
        PatternRequest::new(prism, vec![rl], Labelling::Labelled).map_err(|e| e.to_string())?;
    let mut f1 = vec![1u8; 40];
    f1[0] = 0;
    let mut f2 = vec![1u8; 40];
    f2[2] = 0;
    let same = modrob_groups::canonical_image(g, &f1) == modrob_groups::canonical_image(g, &f2);
    let _ = writeln!(p, "\nTable 4.2: f1 (R_l in orientation 1) and f2 (orientation 3) are {} (both are realisable: {}).\n",
        if same { "equivalent" } else { "distinct patterns" },
        single.orient_problem(&f1).is_none() && single.orient_problem(&f2).is_none());
    // (4.4) and (4.5): colours 0 = R_l, 1 = R, 2 = empty
    let mut f44 = vec![2u8; 40];
    f44[0] = 0;
    f44[4..8].fill(1);
    let mut f45 = f44.clone();
    f45[5] = 2;
    let _ = writeln!(
        p,
        "(4.4), R_l in orientation 1 and R on port 2 (orientations 5–8): {}.\n",
        req.orient_problem(&f44)
            .unwrap_or_else(|| "a realisable pattern".into())
    );
    let _ = writeln!(
        p,
        "(4.5), the same with orientation 6 empty: not realisable — {}.\n",
        req.orient_problem(&f45)
            .unwrap_or_else(|| "**accepted (wrong)**".into())
    );
    let _ = writeln!(p, "Pólya's theorem does not count these: only a subset of the colourings of ORIENT are patterns, so OrbitEnumerate (4.1.2) runs over the realisable ones.");

    Ok(vec![
        Page {
            name: "chapter3-symmetry.md".into(),
            content: s,
        },
        Page {
            name: "section4.1-patterns.md".into(),
            content: p,
        },
    ])
}
