//! Drawings of an assembled robot in a posture (as the thesis' Figs. 4.10,
//! 4.12–4.15, 5.12, 5.13): every link module as its solid ([`crate::solid`]), every
//! joint module as a cylinder along its axis coloured by joint type
//! ([`crate::colour::joint`]), the base darker, optional labels.
//!
//! The poses come from modrob-kinematics' forward kinematics
//! (`TreeRobotKinematics`, 5.1.3): link `v_i` is drawn at `T_bi`, and joint `e_k`
//! from the centre of its port on the predecessor to the centre of its port on the
//! successor, which both lie on the joint axis (the connecting line, Def. 5.1) in
//! every posture.
//!
//! Hidden surfaces: every part is convex, so back faces are dropped and the parts
//! are painted far to near (the painter's algorithm), ordered pairwise by a face
//! plane that separates them (a joint's end cap lies in its link's port face), by
//! depth where no face plane does.
//!
//! ```
//! use modrob_aim::{Aim, Catalog};
//! use modrob_draw::{draw_robot, DrawOptions};
//! // The arm of (5.22), Examples 5.6 and 5.10, at (0, −π/6, 0).
//! let aim = Aim::parse("1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0").unwrap();
//! let pic = draw_robot(&aim, &Catalog::thesis(), 0, &[0.0, -std::f64::consts::FRAC_PI_6, 0.0], &DrawOptions::default()).unwrap();
//! let svg = pic.to_svg();
//! assert_eq!(svg.matches("<g class=\"joint revolute\"").count(), 3);
//! assert_eq!(svg.matches("<g class=\"link").count(), 4);
//! // The wrong number of joint values is an error, not a panic.
//! assert!(draw_robot(&aim, &Catalog::thesis(), 0, &[0.0], &DrawOptions::default()).is_err());
//! ```

use crate::colour::{self, Rgb, INK};
use crate::error::DrawError;
use crate::picture::{Anchor, Item, Picture, Text};
use crate::solid::{cylinder, joint_radius, link_solid, JointEnds, JointSpan, Solid};
use crate::tolerance;
use crate::view::View;
use modrob_aim::{Aim, Catalog, JointKind, SymmetrySource};
use modrob_kinematics::{forward_kinematics, Data, LoopModel, Model};
use nalgebra::{Matrix3, Point3, Vector3};

/// How a robot is drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct DrawOptions {
    /// Direction of view.
    pub view: View,
    /// Picture width in pixels.
    pub width: u32,
    /// Picture height in pixels.
    pub height: u32,
    /// Label links `v1…` and joints `e1…` (1-based, as the thesis numbers them).
    pub labels: bool,
    /// Label the seen ports of every link with their 1-based numbers.
    pub port_labels: bool,
    /// A legend of the joint types drawn, with their colours.
    pub legend: bool,
    /// A caption under the drawing.
    pub caption: Option<String>,
    /// Joint radius as a fraction of the smaller of LinkWidth and LinkHeight
    /// (Section 2.3).
    pub joint_radius: f64,
    /// Flat sides of a joint cylinder.
    pub cylinder_sides: usize,
    /// Blank border, pixels.
    pub margin: f64,
    /// Outline width, pixels.
    pub stroke_width: f64,
    /// Bodies drawn in [`colour::COLLIDING`] red, named as
    /// `modrob_kinematics::collision` names them (`v1…`, `e1…` of an AIM;
    /// `m{i}.{module}.{body}` of an assembly): the colliding pairs' bodies.
    pub colliding: Vec<String>,
}

impl Default for DrawOptions {
    fn default() -> Self {
        DrawOptions {
            view: View::Iso,
            width: 480,
            height: 400,
            labels: false,
            port_labels: false,
            legend: true,
            caption: None,
            joint_radius: crate::solid::JOINT_RADIUS,
            cylinder_sides: 16,
            margin: 12.0,
            stroke_width: 0.6,
            colliding: Vec::new(),
        }
    }
}

/// What one part of the robot is.
#[derive(Clone, Debug, PartialEq)]
enum PartKind {
    Link { base: bool },
    Joint(JointKind),
}

/// One convex part of the robot with what is drawn on it.
#[derive(Clone, Debug)]
struct Part {
    solid: Solid,
    kind: PartKind,
    colour: Rgb,
    title: String,
    label: String,
    /// Port centres, outward normals and 1-based numbers (links only).
    ports: Vec<(Vector3<f64>, Vector3<f64>, usize)>,
    /// The first `smooth` faces are drawn without outlines between them (the
    /// sides of a cylinder).
    smooth: usize,
}

/// Draws `aim` (validated against `catalog`) with link `base` (0-based) as the
/// base, at joint values `q` (AIM column order; a C joint takes two).
pub fn draw_robot(
    aim: &Aim,
    catalog: &Catalog,
    base: usize,
    q: &[f64],
    options: &DrawOptions,
) -> Result<Picture, DrawError> {
    let model = Model::new(aim, catalog, base)?;
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, q)?;
    draw_posed(aim, catalog, &model, &data, options)
}

/// Draws a single-loop AIM (a closed-loop sub-assembly, thesis 4.4, Example 4.19)
/// at joint values `q`, a closed posture (`modrob_kinematics::closure`): the loop
/// cut at its closing joint ([`LoopModel`]) and posed by forward kinematics from
/// the link the cut closes on, drawn as the base; the copy of that link, at the
/// original's pose when `q` closes the loop, is not drawn again (the closing
/// joint's tooltip names it as link `v(m+1)`).
pub fn draw_loop(
    aim: &Aim,
    catalog: &Catalog,
    q: &[f64],
    options: &DrawOptions,
) -> Result<Picture, DrawError> {
    let lm = LoopModel::new(aim, catalog)?;
    let mut data = Data::new(lm.model());
    forward_kinematics(lm.model(), &mut data, q)?;
    draw_posed(aim, catalog, lm.model(), &data, options)
}

/// Draws a robot already posed: `data` after [`forward_kinematics`] of `model`,
/// built from `aim`.
pub fn draw_posed(
    aim: &Aim,
    catalog: &Catalog,
    model: &Model,
    data: &Data,
    options: &DrawOptions,
) -> Result<Picture, DrawError> {
    check_size(options.width, options.height)?;
    let parts = parts(aim, catalog, model, data, options)?;
    Ok(paint(&parts, options))
}

pub(crate) fn check_size(width: u32, height: u32) -> Result<(), DrawError> {
    if (1..=16384).contains(&width) && (1..=16384).contains(&height) {
        Ok(())
    } else {
        Err(DrawError::Size { width, height })
    }
}

fn parts(
    aim: &Aim,
    catalog: &Catalog,
    model: &Model,
    data: &Data,
    options: &DrawOptions,
) -> Result<Vec<Part>, DrawError> {
    let radius = joint_radius(catalog, options.joint_radius);
    let mut parts = Vec::with_capacity(aim.link_count() + aim.joint_count());
    for (i, name) in aim.link_types().iter().enumerate() {
        let lt = catalog.link(name)?;
        let pose = &data.poses[i];
        let base = i == model.base();
        let fixed = lt.symmetry == SymmetrySource::Fixed;
        let ports = lt
            .ports
            .iter()
            .enumerate()
            .map(|(k, p)| {
                (
                    (pose * Point3::from(p.position)).coords,
                    pose.rotation * p.normal,
                    k + 1,
                )
            })
            .collect();
        parts.push(Part {
            solid: link_solid(lt, radius).transformed(pose),
            kind: PartKind::Link { base },
            colour: if options
                .colliding
                .iter()
                .any(|c| *c == format!("v{}", i + 1))
            {
                colour::COLLIDING
            } else if base {
                colour::BASE
            } else {
                colour::LINK
            },
            title: format!(
                "v{}: {name}{}",
                i + 1,
                match (base, fixed) {
                    (true, true) => " (fixed base)",
                    (true, false) => " (base)",
                    _ => "",
                }
            ),
            label: format!("v{}", i + 1),
            ports,
            smooth: 0,
        });
    }
    for (ends, name) in JointEnds::of(model, catalog)?.iter().zip(aim.joint_types()) {
        let jt = catalog.joint(name)?;
        let j = ends.joint;
        let JointSpan {
            from,
            axis,
            key,
            length,
        } = ends.span(&data.poses);
        let dyad = model.dyad_of_joint(j);
        parts.push(Part {
            solid: cylinder(&from, &axis, length, radius, options.cylinder_sides, &key),
            kind: PartKind::Joint(jt.kind),
            colour: if options
                .colliding
                .iter()
                .any(|c| *c == format!("e{}", j + 1))
            {
                colour::COLLIDING
            } else {
                colour::joint(jt.kind)
            },
            title: format!(
                "e{}: {name} ({}), v{} port {} – v{} port {}",
                j + 1,
                jt.kind.as_str(),
                dyad.predecessor + 1,
                ends.predecessor.1 + 1,
                dyad.successor + 1,
                ends.successor.1 + 1
            ),
            label: format!("e{}", j + 1),
            ports: Vec::new(),
            smooth: options.cylinder_sides.max(3),
        });
    }
    Ok(parts)
}

/// Whether part `b` is in front of part `a` as seen along camera z (`Some(true)`),
/// behind it (`Some(false)`), or undecided: a face plane of one with the other
/// wholly on its outer side decides.
fn in_front(a: &Solid, b: &Solid, cam: &Matrix3<f64>) -> Option<bool> {
    for (first, second, flip) in [(a, b, false), (b, a, true)] {
        for f in &first.faces {
            let d = f.offset();
            if second
                .vertices()
                .all(|v| f.normal.dot(v) - d >= -tolerance::SEPARATION)
            {
                let facing = (cam * f.normal).z;
                if facing > tolerance::FACING {
                    return Some(!flip);
                }
                if facing < -tolerance::FACING {
                    return Some(flip);
                }
            }
        }
    }
    None
}

/// Far-to-near order of the parts (indices).
fn painting_order(parts: &[Part], cam: &Matrix3<f64>) -> Vec<usize> {
    let n = parts.len();
    let proj: Vec<Vec<Vector3<f64>>> = parts
        .iter()
        .map(|p| p.solid.vertices().map(|v| cam * v).collect())
        .collect();
    let bbox: Vec<[f64; 4]> = proj
        .iter()
        .map(|vs| {
            vs.iter().fold(
                [f64::MAX, f64::MAX, f64::MIN, f64::MIN],
                |[a, b, c, d], v| [a.min(v.x), b.min(v.y), c.max(v.x), d.max(v.y)],
            )
        })
        .collect();
    let depth: Vec<f64> = parts.iter().map(|p| (cam * p.solid.centroid()).z).collect();
    let overlap = |i: usize, j: usize| {
        let (a, b) = (bbox[i], bbox[j]);
        a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
    };
    // before[j]: parts that must be painted before j.
    let mut before = vec![Vec::new(); n];
    for i in 0..n {
        for j in i + 1..n {
            if !overlap(i, j) {
                continue;
            }
            let front = in_front(&parts[i].solid, &parts[j].solid, cam)
                .unwrap_or(depth[j] > depth[i] || (depth[j] == depth[i] && j > i));
            if front {
                before[j].push(i);
            } else {
                before[i].push(j);
            }
        }
    }
    let mut done = vec![false; n];
    let mut order = Vec::with_capacity(n);
    while order.len() < n {
        let ready = |k: usize| !done[k] && before[k].iter().all(|&p| done[p]);
        let farthest = |it: &mut dyn Iterator<Item = usize>| {
            it.min_by(|&a, &b| depth[a].total_cmp(&depth[b]).then(a.cmp(&b)))
        };
        // A cycle (parts that interpenetrate) is broken at its farthest part.
        let next = farthest(&mut (0..n).filter(|&k| ready(k)))
            .or_else(|| farthest(&mut (0..n).filter(|&k| !done[k])));
        let Some(k) = next else { break };
        done[k] = true;
        order.push(k);
    }
    order
}

/// Light on a face with camera-frame normal `n`: ambient plus diffuse from the
/// upper left, in front.
pub(crate) fn light(n: &Vector3<f64>) -> f64 {
    let l = Vector3::new(-0.45, 0.75, 0.5).normalize();
    0.55 + 0.45 * n.dot(&l).max(0.0)
}

fn paint(parts: &[Part], o: &DrawOptions) -> Picture {
    let cam = o.view.camera();
    let (w, h) = (f64::from(o.width), f64::from(o.height));
    let legend_kinds: Vec<(JointKind, Rgb)> = colour::legend()
        .into_iter()
        .filter(|(k, _)| parts.iter().any(|p| p.kind == PartKind::Joint(*k)))
        .collect();
    let label_size = 11.0;
    let bottom = o.margin
        + if o.caption.is_some() { 16.0 } else { 0.0 }
        + if o.legend && !legend_kinds.is_empty() {
            16.0
        } else {
            0.0
        };
    let fit = crate::view::Fit::new(
        parts
            .iter()
            .flat_map(|p| p.solid.vertices())
            .map(|v| cam * v),
        w,
        h,
        o.margin,
        bottom,
    );
    let to_px = |v: &Vector3<f64>| fit.px(&(cam * v));
    let text = |at: (f64, f64), t: &str, size: f64, fill: Rgb| {
        Item::Text(Text {
            at,
            text: t.to_string(),
            size,
            fill,
            anchor: Anchor::Middle,
            vertical: false,
        })
    };
    let mut items = Vec::new();
    let mut labels = Vec::new();
    for k in painting_order(parts, &cam) {
        let p = &parts[k];
        let mut g = Vec::new();
        for (fi, f) in p.solid.faces.iter().enumerate() {
            let n = cam * f.normal;
            if n.z <= tolerance::FACING {
                continue;
            }
            let fill = p.colour.shaded(light(&n));
            g.push(Item::Polygon {
                points: f.vertices.iter().map(to_px).collect(),
                fill,
                // Seams between a cylinder's sides in their own colour.
                stroke: if fi < p.smooth { fill } else { INK },
                stroke_width: o.stroke_width,
            });
        }
        if o.port_labels {
            for (at, normal, number) in &p.ports {
                if (cam * normal).z > tolerance::FACING {
                    g.push(text(to_px(at), &number.to_string(), 9.0, INK));
                }
            }
        }
        if o.labels {
            // On a white tag, painted over everything: a label stays readable
            // when its part is hidden.
            let at = to_px(&p.solid.centroid());
            let w = crate::font::text_width(&p.label, label_size) / 2.0 + 3.0;
            let h = label_size / 2.0 + 2.0;
            labels.push(Item::Polygon {
                points: vec![
                    (at.0 - w, at.1 - h),
                    (at.0 + w, at.1 - h),
                    (at.0 + w, at.1 + h),
                    (at.0 - w, at.1 + h),
                ],
                fill: colour::PAPER,
                stroke: p.colour,
                stroke_width: 1.0,
            });
            labels.push(text(at, &p.label, label_size, INK));
        }
        let mut class = match &p.kind {
            PartKind::Link { base: true } => "link base".to_string(),
            PartKind::Link { base: false } => "link".to_string(),
            PartKind::Joint(kind) => format!("joint {}", kind.as_str()),
        };
        if p.colour == colour::COLLIDING {
            class += " colliding";
        }
        items.push(Item::Group {
            class,
            title: p.title.clone(),
            items: g,
        });
    }
    if !labels.is_empty() {
        items.push(Item::Group {
            class: "labels".into(),
            title: String::new(),
            items: labels,
        });
    }
    let mut y = h - o.margin;
    if let Some(c) = &o.caption {
        items.push(text((w / 2.0, y - 6.0), c, 12.0, INK));
        y -= 16.0;
    }
    if o.legend && !legend_kinds.is_empty() {
        items.push(legend(&legend_kinds, o.margin, y));
    }
    Picture {
        width: o.width,
        height: o.height,
        items,
    }
}

/// The legend of the joint kinds drawn, with their colours, on the baseline `y`
/// from `x`.
pub(crate) fn legend(kinds: &[(JointKind, Rgb)], x: f64, y: f64) -> Item {
    let mut lx = x;
    let mut legend = Vec::new();
    for &(kind, c) in kinds {
        legend.push(Item::Polygon {
            points: vec![
                (lx, y - 11.0),
                (lx + 10.0, y - 11.0),
                (lx + 10.0, y - 1.0),
                (lx, y - 1.0),
            ],
            fill: c,
            stroke: INK,
            stroke_width: 0.5,
        });
        let name = kind.as_str();
        legend.push(Item::Text(Text {
            at: (lx + 14.0, y - 6.0),
            text: name.to_string(),
            size: 10.0,
            fill: INK,
            anchor: Anchor::Start,
            vertical: false,
        }));
        lx += 22.0 + crate::font::text_width(name, 10.0);
    }
    Item::Group {
        class: "legend".into(),
        title: "joint types".into(),
        items: legend,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_joint_cap_on_a_face_is_in_front_when_the_face_is_seen() {
        let c = Catalog::thesis();
        let cube = link_solid(c.link("B").unwrap(), 0.35);
        let joint = cylinder(
            &Vector3::new(0.5, 0.0, 0.0),
            &Vector3::x(),
            1.0,
            0.35,
            8,
            &Vector3::z(),
        );
        // Camera looking down −x (from +x): the joint is nearer.
        let from_plus_x = Matrix3::from_rows(&[
            Vector3::y().transpose(),
            Vector3::z().transpose(),
            Vector3::x().transpose(),
        ]);
        assert_eq!(in_front(&cube, &joint, &from_plus_x), Some(true));
        assert_eq!(in_front(&joint, &cube, &from_plus_x), Some(false));
        let from_minus_x = Matrix3::from_rows(&[
            (-Vector3::y()).transpose(),
            Vector3::z().transpose(),
            (-Vector3::x()).transpose(),
        ]);
        assert_eq!(in_front(&cube, &joint, &from_minus_x), Some(false));
    }
}
