//! Chapter 5: port conversion tables and initial position tables derived from the
//! catalog's port geometry beside Tables 5.1–5.6 as printed, and Examples 5.3, 5.4,
//! 5.6, 5.9, 5.10 and 5.14 computed by modrob-kinematics.

use super::Page;
use modrob_aim::{Aim, Catalog, Dimensions, LinkType};
use modrob_kinematics::equivalence::check_equivalence;
use modrob_kinematics::ports::{self, Line, Motion};
use modrob_kinematics::se3::{exp_twist, homogeneous_rows, transform_twist, Pose};
use modrob_kinematics::{
    forward_kinematics, kinematic_classes, kinematically_equivalent, Data, Model,
};
use nalgebra::{Rotation3, Translation3, Vector3};
use std::f64::consts::PI;
use std::fmt::Write as _;

/// Agreement of a derived and a printed number.
const TOL: f64 = 1e-9;

/// Table 5.3 (Cube — Cube) as printed: port on link i | ports on link j | L_z.
const TABLE_5_3: &str = "\
1 | 1,2,3,4 | (0, 0, 1, 0, -(h + j), 0)
\
1 | 5 | (-1, 0, 0, 0, 0, 0)
\
1 | 6 | (1, 0, 0, 0, 0, 0)
\
2 | 1,2,3,4 | (0, 0, 1, 0, h + j, 0)
\
2 | 5 | (0, -1, 0, 0, 0, 0)
\
2 | 6 | (0, 1, 0, 0, 0, 0)
\
3 | 1,2,3,4 | (0, 0, 1, 0, h + j, 0)
\
3 | 5 | (1, 0, 0, 0, 0, 0)
\
3 | 6 | (-1, 0, 0, 0, 0, 0)
\
4 | 1,2,3,4 | (0, 0, 1, -(h + j), 0, 0)
\
4 | 5 | (0, 1, 0, 0, 0, 0)
\
4 | 6 | (0, -1, 0, 0, 0, 0)
\
5 | 1,2,3,4 | (1, 0, 0, 0, h + j, 0)
\
5 | 5 | (0, 0, -1, 0, 0, 0)
\
5 | 6 | (0, 0, 1, 0, 0, 0)
\
6 | 1,2,3,4 | (1, 0, 0, 0, -(h + j), 0)
\
6 | 5 | (0, 0, 1, 0, 0, 0)
\
6 | 6 | (0, 0, -1, 0, 0, 0)
\
";
/// Table 5.4 (Prism — Prism) as printed: port on link i | ports on link j | L_z.
const TABLE_5_4: &str = "\
1 | 1,3,5,7 | (0, 0, -1, 0, j + w, 0)
\
1 | 2,4,6,8 | (0, 0, 1, 0, -(j + w), 0)
\
1 | 9 | (-1, 0, 0, 0, -l/2, 0)
\
1 | 10 | (1, 0, 0, 0, l/2, 0)
\
2 | 1,3,5,7 | (0, 0, 1, 0, -(j + w), 0)
\
2 | 2,4,6,8 | (0, 0, -1, 0, j + w, 0)
\
2 | 9 | (-1, 0, 0, 0, l/2, 0)
\
2 | 10 | (1, 0, 0, 0, -l/2, 0)
\
3 | 1,3,5,7 | (0, 0, -1, -(j + w), 0, 0)
\
3 | 2,4,6,8 | (0, 0, 1, j + w, 0, 0)
\
3 | 9 | (0, -1, 0, l/2, 0, 0)
\
3 | 10 | (0, 1, 0, -l/2, 0, 0)
\
4 | 1,3,5,7 | (0, 0, 1, j + w, 0, 0)
\
4 | 2,4,6,8 | (0, 0, -1, -(j + w), 0, 0)
\
4 | 9 | (0, -1, 0, -l/2, 0, 0)
\
4 | 10 | (0, 1, 0, l/2, 0, 0)
\
5 | 1,3,5,7 | (0, 0, -1, 0, -(j + w), 0)
\
5 | 2,4,6,8 | (0, 0, 1, 0, j + w, 0)
\
5 | 9 | (1, 0, 0, 0, l/2, 0)
\
5 | 10 | (-1, 0, 0, 0, -l/2, 0)
\
6 | 1,3,5,7 | (0, 0, 1, 0, j + w, 0)
\
6 | 2,4,6,8 | (0, 0, -1, 0, -(j + w), 0)
\
6 | 9 | (1, 0, 0, 0, -l/2, 0)
\
6 | 10 | (-1, 0, 0, 0, l/2, 0)
\
7 | 1,3,5,7 | (0, 0, -1, j + w, 0, 0)
\
7 | 2,4,6,8 | (0, 0, 1, -(j + w), 0, 0)
\
7 | 9 | (0, 1, 0, -l/2, 0, 0)
\
7 | 10 | (0, -1, 0, l/2, 0, 0)
\
8 | 1,3,5,7 | (0, 0, 1, -(j + w), 0, 0)
\
8 | 2,4,6,8 | (0, 0, -1, j + w, 0, 0)
\
8 | 9 | (0, 1, 0, l/2, 0, 0)
\
8 | 10 | (0, -1, 0, -l/2, 0, 0)
\
9 | 1,2,3,4,5,6,7,8 | (1, 0, 0, 0, l/2 + j + (w + h)/2, 0)
\
9 | 9 | (0, 0, -1, 0, 0, 0)
\
9 | 10 | (0, 0, 1, 0, 0, 0)
\
10 | 1,2,3,4,5,6,7,8 | (-1, 0, 0, 0, l/2 + j + (w + h)/2, 0)
\
10 | 9 | (0, 0, 1, 0, 0, 0)
\
10 | 10 | (0, 0, -1, 0, 0, 0)
\
";
/// Table 5.5 (Cube — Prism) as printed: port on link i | ports on link j | L_z.
const TABLE_5_5: &str = "\
1 | 1,3,5,7 | (0, 0, -1, 0, j + (w + h)/2, 0)
\
1 | 2,4,6,8 | (0, 0, 1, 0, -(j + (w + h)/2), 0)
\
1 | 9 | (-1, 0, 0, 0, 0, 0)
\
1 | 10 | (1, 0, 0, 0, 0, 0)
\
2 | 1,3,5,7 | (0, 0, -1, -(j + (w + h)/2), 0, 0)
\
2 | 2,4,6,8 | (0, 0, 1, j + (w + h)/2, 0, 0)
\
2 | 9 | (0, -1, 0, 0, 0, 0)
\
2 | 10 | (0, 1, 0, 0, 0, 0)
\
3 | 1,3,5,7 | (0, 0, -1, 0, -(j + (w + h)/2), 0)
\
3 | 2,4,6,8 | (0, 0, 1, 0, j + (w + h)/2, 0)
\
3 | 9 | (1, 0, 0, 0, 0, 0)
\
3 | 10 | (-1, 0, 0, 0, 0, 0)
\
4 | 1,3,5,7 | (0, 0, -1, j + (w + h)/2, 0, 0)
\
4 | 2,4,6,8 | (0, 0, 1, -(j + (w + h)/2), 0, 0)
\
4 | 9 | (0, 1, 0, 0, 0, 0)
\
4 | 10 | (0, -1, 0, 0, 0, 0)
\
5 | 1,2,3,4,5,6,7,8 | (1, 0, 0, 0, j + (w + h)/2, 0)
\
5 | 9 | (0, 0, -1, 0, 0, 0)
\
5 | 10 | (0, 0, 1, 0, 0, 0)
\
6 | 1,2,3,4,5,6,7,8 | (-1, 0, 0, 0, j + (w + h)/2, 0)
\
6 | 9 | (0, 0, 1, 0, 0, 0)
\
6 | 10 | (0, 0, -1, 0, 0, 0)
\
";
/// Table 5.6 (Prism — Cube) as printed: port on link i | ports on link j | L_z.
const TABLE_5_6: &str = "\
1 | 1,2,3,4 | (0, 0, -1, 0, j + (w + h)/2, 0)
\
1 | 5 | (-1, 0, 0, 0, -l/2, 0)
\
1 | 6 | (1, 0, 0, 0, l/2, 0)
\
2 | 1,2,3,4 | (0, 0, 1, 0, -(j + (w + h)/2), 0)
\
2 | 5 | (-1, 0, 0, 0, l/2, 0)
\
2 | 6 | (1, 0, 0, 0, -l/2, 0)
\
3 | 1,2,3,4 | (0, 0, -1, -(j + (w + h)/2), 0, 0)
\
3 | 5 | (0, -1, 0, l/2, 0, 0)
\
3 | 6 | (0, 1, 0, -l/2, 0, 0)
\
4 | 1,2,3,4 | (0, 0, 1, j + (w + h)/2, 0, 0)
\
4 | 5 | (0, -1, 0, -l/2, 0, 0)
\
4 | 6 | (0, 1, 0, l/2, 0, 0)
\
5 | 1,2,3,4 | (0, 0, -1, 0, -(j + (w + h)/2), 0)
\
5 | 5 | (1, 0, 0, 0, l/2, 0)
\
5 | 6 | (-1, 0, 0, 0, -l/2, 0)
\
6 | 1,2,3,4 | (0, 0, 1, 0, j + (w + h)/2, 0)
\
6 | 5 | (1, 0, 0, 0, -l/2, 0)
\
6 | 6 | (-1, 0, 0, 0, l/2, 0)
\
7 | 1,2,3,4 | (0, 0, -1, j + (w + h)/2, 0, 0)
\
7 | 5 | (0, 1, 0, -l/2, 0, 0)
\
7 | 6 | (0, -1, 0, l/2, 0, 0)
\
8 | 1,2,3,4 | (0, 0, 1, -(j + (w + h)/2), 0, 0)
\
8 | 5 | (0, 1, 0, l/2, 0, 0)
\
8 | 6 | (0, -1, 0, -l/2, 0, 0)
\
9 | 1,2,3,4 | (1, 0, 0, 0, l/2 + j + (w + h)/2, 0)
\
9 | 5 | (0, 0, -1, 0, 0, 0)
\
9 | 6 | (0, 0, 1, 0, 0, 0)
\
10* | 1,2,3,4 | (-1, 0, 0, 0, l/2 + j + (w + h)/2, 0)
\
10* | 5 | (0, 0, 1, 0, 0, 0)
\
10* | 6 | (0, 0, -1, 0, 0, 0)
\
";

/// Table 5.1 as printed (port 10 repeats port 9's line: erratum 4).
const TABLE_5_1: &[&str] = &[
    "(1, 0, 0, 0, l/2, 0)",
    "(1, 0, 0, 0, -l/2, 0)",
    "(0, 1, 0, -l/2, 0, 0)",
    "(0, 1, 0, l/2, 0, 0)",
    "(-1, 0, 0, 0, -l/2, 0)",
    "(-1, 0, 0, 0, l/2, 0)",
    "(0, -1, 0, l/2, 0, 0)",
    "(0, -1, 0, -l/2, 0, 0)",
    "(0, 0, 1, 0, 0, 0)",
    "(0, 0, 1, 0, 0, 0)",
];

/// Table 5.2 as printed.
const TABLE_5_2: &[&str] = &[
    "(1, 0, 0, 0, 0, 0)",
    "(0, 1, 0, 0, 0, 0)",
    "(-1, 0, 0, 0, 0, 0)",
    "(0, -1, 0, 0, 0, 0)",
    "(0, 0, 1, 0, 0, 0)",
    "(0, 0, -1, 0, 0, 0)",
];

/// A tiny evaluator for the printed entries: numbers, `j w h l`, `+ - * /`, parentheses.
struct Expr<'a> {
    s: &'a [u8],
    i: usize,
    d: &'a Dimensions,
}

impl Expr<'_> {
    fn ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i] == b' ' {
            self.i += 1;
        }
    }
    fn expr(&mut self) -> Result<f64, String> {
        let mut v = self.term()?;
        loop {
            self.ws();
            match self.s.get(self.i) {
                Some(b'+') => {
                    self.i += 1;
                    v += self.term()?;
                }
                Some(b'-') => {
                    self.i += 1;
                    v -= self.term()?;
                }
                _ => return Ok(v),
            }
        }
    }
    fn term(&mut self) -> Result<f64, String> {
        let mut v = self.factor()?;
        loop {
            self.ws();
            match self.s.get(self.i) {
                Some(b'*') => {
                    self.i += 1;
                    v *= self.factor()?;
                }
                Some(b'/') => {
                    self.i += 1;
                    v /= self.factor()?;
                }
                _ => return Ok(v),
            }
        }
    }
    fn factor(&mut self) -> Result<f64, String> {
        self.ws();
        let c = *self
            .s
            .get(self.i)
            .ok_or("unexpected end of a printed entry")?;
        self.i += 1;
        Ok(match c {
            b'-' => -self.factor()?,
            b'(' => {
                let v = self.expr()?;
                self.ws();
                if self.s.get(self.i) != Some(&b')') {
                    return Err("missing `)` in a printed entry".into());
                }
                self.i += 1;
                v
            }
            b'j' => self.d.joint_length,
            b'w' => self.d.link_width,
            b'h' => self.d.link_height,
            b'l' => self.d.port_separation,
            b'0'..=b'9' => {
                let start = self.i - 1;
                while self.i < self.s.len()
                    && (self.s[self.i].is_ascii_digit() || self.s[self.i] == b'.')
                {
                    self.i += 1;
                }
                std::str::from_utf8(&self.s[start..self.i])
                    .ok()
                    .and_then(|t| t.parse().ok())
                    .ok_or("bad number in a printed entry")?
            }
            other => return Err(format!("unexpected `{}` in a printed entry", other as char)),
        })
    }
}

/// The six numbers of a printed line `(a, b, c, d, e, f)` under dimensions `d`.
fn printed_line(text: &str, d: &Dimensions) -> Result<[f64; 6], String> {
    let inner = text.trim().trim_start_matches('(').trim_end_matches(')');
    let parts: Vec<&str> = inner.split(',').collect();
    if parts.len() != 6 {
        return Err(format!("printed line `{text}` does not have six entries"));
    }
    let mut out = [0.0; 6];
    for (o, p) in out.iter_mut().zip(parts) {
        let mut e = Expr {
            s: p.as_bytes(),
            i: 0,
            d,
        };
        *o = e.expr()?;
    }
    Ok(out)
}

fn fmt_num(x: f64) -> String {
    let x = if x.abs() < 1e-12 { 0.0 } else { x };
    let s = format!("{x:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

fn fmt_line(v: &[f64; 6]) -> String {
    format!(
        "({})",
        v.iter().map(|x| fmt_num(*x)).collect::<Vec<_>>().join(", ")
    )
}

fn same(a: &[f64; 6], b: &[f64; 6]) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() < TOL)
}

fn pct_section(
    s: &mut String,
    title: &str,
    link: &LinkType,
    printed: &[&str],
    d: &Dimensions,
    note: &str,
) -> Result<(), String> {
    let _ = writeln!(s, "## {title}\n");
    let _ = writeln!(
        s,
        "| port | derived `(w, q × w)` | printed | agrees |\n|---|---|---|---|"
    );
    for (i, line) in ports::port_conversion_table(link).iter().enumerate() {
        let p = printed_line(printed[i], d)?;
        let c = line.coordinates();
        let _ = writeln!(
            s,
            "| {} | {} | `{}` = {} | {} |",
            i + 1,
            fmt_line(&c),
            printed[i],
            fmt_line(&p),
            if same(&c, &p) {
                "yes"
            } else {
                "**no — misprint**"
            }
        );
    }
    let _ = writeln!(s, "\n{note}\n");
    Ok(())
}

/// The quarter-turn offsets φ about the joint axis for which `e^{ξφ} T_ij(0)` has the
/// printed z-axis line.
fn offsets_for(
    li: &LinkType,
    pi: usize,
    lj: &LinkType,
    pj: usize,
    d: &Dimensions,
    printed: &[f64; 6],
) -> (Line, Vec<usize>) {
    let (a, b) = (&li.ports[pi], &lj.ports[pj]);
    let t0 = ports::initial_position(
        a,
        &ports::port_key(a, None, li.orientations),
        b,
        &ports::port_key(b, None, lj.orientations),
        d.joint_length,
    );
    let xi = ports::joint_twist(&ports::connecting_line(a), Motion::Revolute);
    let hits = (0..4)
        .filter(|&k| {
            same(
                &ports::z_axis_line(&(exp_twist(&xi, k as f64 * PI / 2.0) * t0)).coordinates(),
                printed,
            )
        })
        .collect();
    (ports::z_axis_line(&t0), hits)
}

fn ipt_section(
    s: &mut String,
    title: &str,
    li: &LinkType,
    lj: &LinkType,
    table: &str,
    d: &Dimensions,
) -> Result<(), String> {
    let _ = writeln!(s, "## {title}\n");
    let _ = writeln!(s, "| port i | port j | printed `L_z` | evaluated | derived `L_z` (modrob zero posture) | quarter turns about the joint axis that give the printed line |\n|---|---|---|---|---|---|");
    let (mut at_zero, mut turned, mut none) = (0, 0, 0);
    for row in table.lines().filter(|l| !l.trim().is_empty()) {
        let cells: Vec<&str> = row.split('|').map(str::trim).collect();
        if cells.len() != 3 {
            return Err(format!("bad printed row `{row}`"));
        }
        let (label, relabelled) = match cells[0].strip_suffix('*') {
            Some(p) => (p, true),
            None => (cells[0], false),
        };
        let pi: usize = label.parse().map_err(|_| format!("bad port `{label}`"))?;
        let printed = printed_line(cells[2], d)?;
        for pj in cells[1].split(',') {
            let pj: usize = pj.trim().parse().map_err(|_| format!("bad port `{pj}`"))?;
            let (line, hits) = offsets_for(li, pi - 1, lj, pj - 1, d, &printed);
            let verdict = if hits.is_empty() {
                none += 1;
                "none: the printed line does not satisfy (5.16) with these ports".to_string()
            } else {
                if hits.contains(&0) {
                    at_zero += 1;
                } else {
                    turned += 1;
                }
                hits.iter()
                    .map(|k| ["0", "π/2", "π", "3π/2"][*k])
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            let shown = if relabelled {
                format!("{pi} (printed 9, erratum 6)")
            } else {
                pi.to_string()
            };
            let _ = writeln!(
                s,
                "| {shown} | {pj} | `{}` | {} | {} | {verdict} |",
                cells[2],
                fmt_line(&printed),
                fmt_line(&line.coordinates())
            );
        }
    }
    let _ = writeln!(s, "\nOf these port pairs, {at_zero} agree at modrob's zero posture, {turned} at a quarter or half turn about the joint axis (a different zero posture: a fixed joint offset, which changes no kinematic property), and {none} with no turn at all.\n");
    Ok(())
}

fn matrix(m: &[[f64; 4]; 4]) -> String {
    let mut s = String::from("```\n");
    for r in m {
        let _ = writeln!(
            s,
            "{}",
            r.iter()
                .map(|x| format!("{:>8}", fmt_num(*x)))
                .collect::<Vec<_>>()
                .join(" ")
        );
    }
    s.push_str("```\n");
    s
}

fn model(text: &str, c: &Catalog, base: usize) -> Result<(Aim, Model), String> {
    let aim = Aim::parse(text).map_err(|e| e.to_string())?;
    let m = Model::new(&aim, c, base).map_err(|e| e.to_string())?;
    Ok((aim, m))
}

/// Example 5.14 as printed: three joint twists (rows) and the top three rows of the
/// end-link pose.
type Printed5_14 = ([[f64; 6]; 3], [[f64; 4]; 3]);

/// The printed twists (rows: joints) and end-link poses (top three rows) of Example
/// 5.14, read from `fixtures/thesis/example-5.14-printed.json` (the one copy).
fn printed_5_14(name: &str) -> Result<Printed5_14, String> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../fixtures/thesis/example-5.14-printed.json"
    );
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| format!("{path}: {e}"))?;
    let twists = serde_json::from_value(v[name]["twists"].clone())
        .map_err(|e| format!("{path}: {name}.twists: {e}"))?;
    let pose = serde_json::from_value(v[name]["pose"].clone())
        .map_err(|e| format!("{path}: {name}.pose: {e}"))?;
    Ok((twists, pose))
}

/// The Chapter 5 page.
pub fn pages() -> Result<Vec<Page>, String> {
    let c = Catalog::thesis();
    let d = c.dimensions.clone();
    let prism = c.link("L").map_err(|e| e.to_string())?;
    let cube = c.link("B").map_err(|e| e.to_string())?;
    let mut s = String::new();
    let _ = writeln!(s, "# Chapter 5: modular robot kinematics\n");
    let _ = writeln!(s, "Generated by `cargo xtask thesis` from the built-in catalog (`fixtures/catalogs/thesis.toml`) by modrob-kinematics; do not edit.\n");
    let _ = writeln!(s, "Dimensions: JointLength j = {}, LinkWidth w = {}, PortSeparation l = {}, LinkLength = {}, LinkHeight h = {}. Printed entries are evaluated with these values.\n", fmt_num(d.joint_length), fmt_num(d.link_width), fmt_num(d.port_separation), fmt_num(d.link_length), fmt_num(d.link_height));
    let _ = writeln!(s, "modrob's zero posture of a joint puts the two ports face to face, JointLength apart, with their keys (+z on side faces, +x on end faces) pointing the same way. The thesis fixes the zero posture by its initial position tables instead; where the two differ, the difference is a fixed rotation about the joint axis, shown below as the quarter turns that take one to the other.\n");
    pct_section(&mut s, "Table 5.1: port conversion table of the prism L", prism, TABLE_5_1, &d, "Port 10: the thesis prints port 9's line again; its own text says opposite ports carry opposite representations of one line, so port 10 is (0, 0, −1, 0, 0, 0) (erratum 4).")?;
    pct_section(
        &mut s,
        "Table 5.2: port conversion table of the cube B",
        cube,
        TABLE_5_2,
        &d,
        "Every cube port's line passes through the centre.",
    )?;

    let _ = writeln!(s, "## Examples 5.3 and 5.4: twists from the tables\n");
    let pct = ports::port_conversion_table(prism);
    let x1 = ports::joint_twist(&pct[0], Motion::Revolute);
    let x2 = ports::joint_twist(&pct[1], Motion::Prismatic);
    let cpct = ports::port_conversion_table(cube);
    let x3 = ports::joint_twist(&cpct[1], Motion::Revolute);
    let v = |t: &nalgebra::Vector6<f64>| fmt_line(&[t[0], t[1], t[2], t[3], t[4], t[5]]);
    let _ = writeln!(s, "- Example 5.3 (R on prism port 1, P on port 2): ξ₁ = {} (printed (0, l/2, 0, 1, 0, 0)), ξ₂ = {} (printed (1, 0, 0, 0, 0, 0)). The example cites Table 5.2 but uses the prism's Table 5.1 (erratum 5).", v(&x1), v(&x2));
    let _ = writeln!(s, "- Example 5.4 (R joint e₃ on port 2 of the cube v₄ of (4.6)): L₂ = {}, ξ₂ = {} (printed (0, 1, 0, 0, 0, 0) and (0, 0, 0, 0, 1, 0)). The example cites Table 5.1 but uses the cube's Table 5.2 (erratum 5).\n", fmt_line(&cpct[1].coordinates()), v(&x3));

    for (title, li, lj, table) in [
        (
            "Table 5.3: initial position table, cube — cube",
            cube,
            cube,
            TABLE_5_3,
        ),
        (
            "Table 5.4: initial position table, prism — prism",
            prism,
            prism,
            TABLE_5_4,
        ),
        (
            "Table 5.5: initial position table, cube — prism",
            cube,
            prism,
            TABLE_5_5,
        ),
        (
            "Table 5.6: initial position table, prism — cube",
            prism,
            cube,
            TABLE_5_6,
        ),
    ] {
        ipt_section(&mut s, title, li, lj, table, &d)?;
    }
    let _ = writeln!(s, "Why rows differ: (i) the thesis' zero postures turn some dyads by a half turn relative to key alignment — in Table 5.4 the successor's z-axis is reversed exactly when both side ports lie on the same half of their prisms (odd–odd or even–even), which keeps a chain of side-to-side prisms stretched out; (ii) end-port rows print `l/2 + j + (w + h)/2`, which equals modrob's `LinkLength/2 + j + w/2` only when LinkLength = l + h (true for the dimensions used here); (iii) the only rows no turn reconciles are Table 5.3's port 2 → ports 1–4: the successor cube's centre lies at (0, h + j, 0), so its z-axis has moment (h + j, 0, 0), but the row prints (0, h + j, 0), the moment of the port-3 row — a misprint not yet in `errata.md`; (iv) Table 5.6 labels its last block port 9 a second time: it is port 10 (erratum 6).\n");

    // Example 5.6.
    let (_, arm) = model("1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0", &c, 0)?;
    let dy = arm.dyad_of_joint(1);
    let _ = writeln!(s, "## Example 5.6: T₂₃(0) of (5.23)\n\nDyad vector (6, L, 1, L, R): L₂₃ = {}, L₃₂ = {}, L_z = {} (printed (0, 0, 1, 0, j + w, 0) = (0, 0, 1, 0, 2, 0)), ξ₂₃ = {} (printed (0, l/2, 0, −1, 0, 0)).\n\nDerived T₂₃(0) (printed: identity rotation, translation (−j − w, 0, −l) = (−2, 0, −3)):\n\n{}", fmt_line(&dy.line.coordinates()), fmt_line(&dy.successor_line.coordinates()), fmt_line(&ports::z_axis_line(&dy.initial).coordinates()), v(&dy.twists[0]), matrix(&homogeneous_rows(&dy.initial)));

    // Example 5.9.
    let quad = Aim::example_5_9();
    let qm = Model::new(&quad, &c, 1).map_err(|e| e.to_string())?;
    let mut qd = Data::new(&qm);
    let qq = [-PI / 4.0, -PI / 4.0, PI / 4.0, PI / 4.0];
    forward_kinematics(&qm, &mut qd, &qq).map_err(|e| e.to_string())?;
    let _ = writeln!(s, "## Example 5.9: the quadruped of (5.28)\n\nThe hashed AIM (5.28) decodes with the printed rule h = p·N_e + j·N_v + l (erratum 2) and the numbering (4.13) (L = 0, R = 0, N_e = 4: h = 4p) to\n\n```\n{}```\n\nBase v₂, joint angles (−π/4, −π/4, π/4, π/4). Leg poses in the base frame (TreeRobotKinematics):\n", quad.to_text());
    for leg in qm.end_links() {
        let _ = writeln!(
            s,
            "v{}:\n\n{}",
            leg + 1,
            matrix(&homogeneous_rows(&qd.poses[leg]))
        );
    }

    // Example 5.10.
    let mut ad = Data::new(&arm);
    forward_kinematics(&arm, &mut ad, &[0.0, -PI / 6.0, 0.0]).map_err(|e| e.to_string())?;
    let _ = writeln!(s, "## Example 5.10: the arm of (5.22) at (0, −π/6, 0)\n\nThe thesis shows only a picture (Fig. 5.7(b)). This is the eAIM (5.22) as printed, joint 1 on FB port 1 (the +x face); its hashed AIM (5.29) encodes another robot, on FB port 5 (the top face), which is the robot of Table 6.1 (erratum 3; see the Chapter 6 page). Link poses in the fixed base's frame:\n");
    for i in 1..arm.link_count() {
        let _ = writeln!(
            s,
            "v{}:\n\n{}",
            i + 1,
            matrix(&homogeneous_rows(&ad.poses[i]))
        );
    }

    // Example 5.14.
    let pairs = [
        ("A11", "5 0 0 FB\n4 7 0 L\n0 7 8 L\n0 0 8 L\nR R R 0"),
        ("A12", "5 0 0 FB\n7 8 0 L\n0 7 8 L\n0 0 8 L\nR R R 0"),
        ("A21", "5 0 0 FB\n5 8 0 L\n0 7 8 L\n0 0 8 L\nR R R 0"),
        ("A22", "5 0 0 FB\n6 7 0 L\n0 7 8 L\n0 0 8 L\nR R R 0"),
    ];
    let world = Pose::from_parts(
        Translation3::identity(),
        Rotation3::from_axis_angle(&Vector3::x_axis(), PI),
    );
    let _ = writeln!(s, "## Example 5.14: kinematically equivalent pairs\n\nThe AIMs (5.44) and (5.49) mount joint 1 on FB port 5, the top face, as Chapter 6's robots do. In the world frame of (5.45)–(5.51) — the base frame turned 180° about x (erratum 10c) — and at the half-turn offsets between the thesis' zero postures and modrob's, the joint twists (columns) and end-link poses are:\n");
    let mut models = Vec::new();
    for (name, text) in pairs {
        let (aim, m) = model(text, &c, 0)?;
        let mut dd = Data::new(&m);
        let (ptw, pend) = printed_5_14(name)?;
        let mut found = Vec::new();
        for code in 0..8u32 {
            let q: Vec<f64> = (0..3)
                .map(|k| if code >> k & 1 == 1 { PI } else { 0.0 })
                .collect();
            forward_kinematics(&m, &mut dd, &q).map_err(|e| e.to_string())?;
            let tw: Vec<[f64; 6]> = (0..3)
                .map(|k| {
                    let x = transform_twist(&world, &dd.twists.column(k).into_owned());
                    [x[0], x[1], x[2], x[3], x[4], x[5]]
                })
                .collect();
            let e = homogeneous_rows(&(world * dd.poses[3]));
            let twists_ok = tw.iter().zip(&ptw).all(|(a, b)| same(a, b));
            let end_ok = (0..3).all(|i| (0..4).all(|j| (e[i][j] - pend[i][j]).abs() < TOL));
            if twists_ok && end_ok {
                let q_text: Vec<&str> = q
                    .iter()
                    .map(|x| if *x == 0.0 { "0" } else { "π" })
                    .collect();
                found.push(format!("{name} reproduces the printed twists {} and end-link pose exactly at joint values ({}):\n\n{}", tw.iter().map(fmt_line).collect::<Vec<_>>().join(", "), q_text.join(", "), matrix(&e)));
            }
        }
        if found.is_empty() {
            let _ = writeln!(
                s,
                "{name}: no half-turn posture reproduces the printed numbers.\n"
            );
        }
        for f in found {
            let _ = writeln!(s, "{f}");
        }
        models.push((name, aim, m));
    }
    for (x, y) in [(0, 1), (2, 3), (0, 2)] {
        let eq =
            kinematically_equivalent(&models[x].2, &models[y].2, &c).map_err(|e| e.to_string())?;
        match eq {
            Some(eq) => {
                let err = check_equivalence(&models[x].2, &models[y].2, &c, &eq, 100, 7)
                    .map_err(|e| e.to_string())?;
                let _ = writeln!(s, "- {} ~ {}: signs {:?}, offsets ({}), end-link rotation of trace {} (a half turn); largest |f_A(θ) − f_B(sθ + φ)G| over 100 random postures: {:.1e}.", models[x].0, models[y].0, eq.signs, eq.offsets.iter().map(|o| fmt_num(*o)).collect::<Vec<_>>().join(", "), fmt_num(eq.end_rotation.trace()), err);
            }
            None => {
                let _ = writeln!(
                    s,
                    "- {} and {} are not kinematically equivalent.",
                    models[x].0, models[y].0
                );
            }
        }
    }
    let aims: Vec<Aim> = models.iter().map(|m| m.1.clone()).collect();
    let classes = kinematic_classes(&aims, &c, 0).map_err(|e| e.to_string())?;
    let _ = writeln!(
        s,
        "\nPartition of the four AIMs into kinematic equivalence classes: {}.\n",
        classes
            .iter()
            .map(|cl| format!(
                "{{{}}}",
                cl.iter()
                    .map(|i| models[*i].0)
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok(vec![Page {
        name: "chapter5.md".into(),
        content: s,
    }])
}

#[cfg(test)]
mod tests {
    #[test]
    fn chapter5_page_reproduces_the_examples() {
        let pages = super::pages().unwrap();
        let s = &pages[0].content;
        println!("{s}");
        for name in ["A11", "A12", "A21", "A22"] {
            assert!(
                s.contains(&format!("{name} reproduces the printed twists")),
                "{name}"
            );
        }
        assert!(s.contains("- A11 ~ A12:") && s.contains("- A21 ~ A22:"));
        assert!(s.contains("A11 and A21 are not kinematically equivalent"));
        assert!(s.contains("{A11, A12}, {A21, A22}"));
    }
}
