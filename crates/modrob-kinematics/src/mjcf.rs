//! MuJoCo MJCF export of any tree robot built from an AIM: the frames, joint axes,
//! limits and geometry of the URDF export ([`crate::urdf`]) as MJCF's nested
//! bodies.
//!
//! Every link module becomes a body `v1`, `v2`, … whose frame is the module frame,
//! nested as the tree is (the base at the top, welded to the world), with a box
//! geom bounding its ports (Section 2.3). The body of the successor of joint `e_k`
//! sits at `T_ij(0)` (5.16)–(5.21) in its predecessor's frame and carries the
//! joint: MJCF moves a body by its joints about axes given in the body's own frame,
//! here the successor's connecting line (Def. 5.1) reversed through its port, so
//! that at joint value `θ` the body is at `T_ij(0) e^{ξ̂' θ} = e^{ξ̂_ij θ} T_ij(0)`
//! (5.12), `ξ'` being `ξ_ij` seen from the successor. R → `hinge` (unlimited);
//! R_l → `hinge` on [−π, π]; P → `slide` on [−JointLength, JointLength]; C → a
//! `hinge` and a `slide` on the same axis in one body; H → `hinge`, **the pitch is
//! lost** (a comment in the file says so), as in the URDF. Joint names are the
//! URDF's ([`crate::urdf_joint_name`]); MuJoCo orders `qpos` by the file's
//! depth-first order, so a user maps joint values by name.
//!
//! The thesis gives no masses: each geom takes MuJoCo's default density, which
//! gives every moving body the positive mass and inertia MuJoCo requires.

use crate::model::Model;
use crate::ports::Motion;
use crate::se3::Pose;
use crate::urdf::{clean, urdf_joint_name};
use modrob_aim::{Catalog, JointKind};
use nalgebra::{UnitQuaternion, Vector3};
use std::fmt::Write as _;

/// `x y z` of a vector, shortest round-trip decimals.
fn triple(v: &Vector3<f64>) -> String {
    format!("{} {} {}", clean(v.x), clean(v.y), clean(v.z))
}

/// One MJCF joint of a body: name, `hinge` or `slide`, a point of its axis and the
/// axis (in the body's frame), and its range when limited.
#[derive(Clone, Debug, PartialEq)]
pub struct MjcfJoint {
    /// The URDF's name of the degree of freedom ([`urdf_joint_name`]).
    pub name: String,
    /// True for `slide` (prismatic), false for `hinge` (revolute).
    pub slide: bool,
    /// A point of the axis, in the body frame (the successor's port).
    pub point: Vector3<f64>,
    /// The unit axis, in the body frame.
    pub axis: Vector3<f64>,
    /// `(lower, upper)` when limited.
    pub range: Option<(f64, f64)>,
    /// The AIM variable this degree of freedom is (0-based, AIM column order).
    pub variable: usize,
}

/// One MJCF body: a link module, its pose in its parent body's frame at zero joint
/// values, the joints that move it, its box's half extents and its children.
#[derive(Clone, Debug, PartialEq)]
pub struct MjcfBody {
    /// 0-based link (body `v{link+1}`).
    pub link: usize,
    /// Link type name (the geom's name).
    pub link_type: String,
    /// `T_ij(0)` (5.16)–(5.21) of the joint into this link; the identity for the base.
    pub pose: Pose,
    /// The joints between the parent and this body, in order.
    pub joints: Vec<MjcfJoint>,
    /// Half extents of the box that bounds the module's ports.
    pub half_extents: Vector3<f64>,
    /// Child bodies, in the order of the joints that lead to them.
    pub children: Vec<MjcfBody>,
}

/// The body tree of `model` as MJCF would nest it (see the module documentation).
pub fn mjcf_bodies(model: &Model, catalog: &Catalog) -> MjcfBody {
    fn body(model: &Model, catalog: &Catalog, link: usize, into: Option<usize>) -> MjcfBody {
        let link_type = model.link_types()[link].to_string();
        let half_extents = catalog.link(&link_type).map_or(Vector3::repeat(0.05), |l| {
            l.port_half_extents().map(|x| x.max(5e-4))
        });
        let (pose, joints) = match into.map(|k| &model.dyads()[k]) {
            None => (Pose::identity(), Vec::new()),
            Some(d) => {
                let point = d.successor_line.nearest_point();
                let axis = -d.successor_line.direction;
                let n = d.motions.len();
                let joints = d
                    .motions
                    .iter()
                    .enumerate()
                    .map(|(m, mo)| {
                        let slide = matches!(mo, Motion::Prismatic);
                        let range = if slide {
                            Some((-d.joint_length, d.joint_length))
                        } else if d.kind == JointKind::LimitedRevolute {
                            Some((-std::f64::consts::PI, std::f64::consts::PI))
                        } else {
                            None
                        };
                        MjcfJoint {
                            name: urdf_joint_name(d.joint, m, n),
                            slide,
                            point,
                            axis,
                            range,
                            variable: d.first_variable + m,
                        }
                    })
                    .collect();
                (d.initial, joints)
            }
        };
        let children = model
            .dyads()
            .iter()
            .enumerate()
            .filter(|(_, d)| d.predecessor == link)
            .map(|(k, d)| body(model, catalog, d.successor, Some(k)))
            .collect();
        MjcfBody {
            link,
            link_type,
            pose,
            joints,
            half_extents,
            children,
        }
    }
    body(model, catalog, model.base(), None)
}

/// The MJCF text of `model` (see [`mjcf_bodies`]), named `name`, with comments
/// naming the source and any helical joint whose pitch the file cannot carry.
///
/// ```
/// use modrob_aim::{Aim, Catalog};
/// use modrob_kinematics::{to_mjcf, Model};
/// let aim = Aim::parse("1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0").unwrap();
/// let c = Catalog::thesis();
/// let text = to_mjcf(&Model::new(&aim, &c, 0).unwrap(), &c, "arm");
/// assert_eq!(text.matches("<joint ").count(), 3);
/// assert_eq!(text.matches("<body ").count(), 4);
/// ```
pub fn to_mjcf(model: &Model, catalog: &Catalog, name: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "<mujoco model=\"{}\">", xml_escape(name));
    s.push_str("  <!-- Written by modrob-kinematics from an AIM; frames are the module frames of Chen (1994), Chapter 5. -->\n");
    for d in model.dyads() {
        if d.kind == JointKind::Helical {
            let _ = writeln!(
                s,
                "  <!-- e{} is helical ({}); MJCF has no screw joint: exported as a hinge, pitch lost -->",
                d.joint + 1,
                xml_escape(d.joint_type.as_str())
            );
        }
    }
    s.push_str("  <compiler angle=\"radian\"/>\n  <worldbody>\n");
    write_body(&mut s, &mjcf_bodies(model, catalog), 2);
    s.push_str("  </worldbody>\n</mujoco>\n");
    s
}

fn write_body(s: &mut String, b: &MjcfBody, depth: usize) {
    let pad = "  ".repeat(depth);
    let q = UnitQuaternion::from_rotation_matrix(&b.pose.rotation);
    let _ = writeln!(
        s,
        "{pad}<body name=\"v{}\" pos=\"{}\" quat=\"{} {} {} {}\">",
        b.link + 1,
        triple(&b.pose.translation.vector),
        clean(q.w),
        clean(q.i),
        clean(q.j),
        clean(q.k)
    );
    for j in &b.joints {
        let range = match j.range {
            Some((lo, hi)) => format!(" limited=\"true\" range=\"{lo} {hi}\""),
            None => " limited=\"false\"".to_string(),
        };
        let _ = writeln!(
            s,
            "{pad}  <joint name=\"{}\" type=\"{}\" pos=\"{}\" axis=\"{}\"{range}/>",
            j.name,
            if j.slide { "slide" } else { "hinge" },
            triple(&j.point),
            triple(&j.axis)
        );
    }
    let _ = writeln!(
        s,
        "{pad}  <geom name=\"v{}_{}\" type=\"box\" size=\"{}\"/>",
        b.link + 1,
        xml_escape(&b.link_type),
        triple(&b.half_extents)
    );
    for c in &b.children {
        write_body(s, c, depth + 1);
    }
    let _ = writeln!(s, "{pad}</body>");
}

/// `&`, `<`, `>` and `"` escaped for an XML attribute.
fn xml_escape(x: &str) -> String {
    x.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{forward_kinematics, Data};
    use modrob_aim::Aim;
    use nalgebra::{Rotation3, Translation3};

    /// MJCF's kinematics of the body tree — each body at its parent's pose times its
    /// `pos`/`quat`, then its joints about their axes in order — equals
    /// [`forward_kinematics`] for R, R_l, P and C joints and a branching tree.
    #[test]
    fn body_tree_kinematics_is_forward_kinematics() {
        let c = Catalog::thesis();
        for (text, q) in [
            (
                "1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0",
                vec![0.3, -1.2, 2.0],
            ),
            (
                "5/1 0 0 FB\n1/1 4 0 L\n0 1 10 L\n0 0 1 L\nRl P R 0",
                vec![-2.5, 0.7, 1.1],
            ),
            ("1 0 FB\n3 7 L\n0 2 B\nC R 0", vec![0.4, 0.9, -0.6]),
            (
                "1 3 0 0 B\n4 0 9 0 L\n0 4 0 9/2 L\n0 0 1 0 L\n0 0 0 1/1 L\nR P R Rl 0",
                vec![0.4, -0.3, 0.7, 1.1],
            ),
        ] {
            let aim = Aim::parse(text).unwrap();
            let model = Model::new(&aim, &c, 0).unwrap();
            let mut data = Data::new(&model);
            forward_kinematics(&model, &mut data, &q).unwrap();
            let mut poses = vec![Pose::identity(); model.link_types().len()];
            fn walk(b: &MjcfBody, parent: &Pose, q: &[f64], out: &mut [Pose]) {
                let mut g = parent * b.pose;
                for j in &b.joints {
                    let v = q[j.variable];
                    let motion = if j.slide {
                        Pose::from_parts(Translation3::from(j.axis * v), Rotation3::identity())
                    } else {
                        let r =
                            Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(j.axis), v);
                        Pose::from_parts(Translation3::from(j.point - r * j.point), r)
                    };
                    g *= motion;
                }
                out[b.link] = g;
                for c in &b.children {
                    walk(c, &g, q, out);
                }
            }
            walk(&mjcf_bodies(&model, &c), &Pose::identity(), &q, &mut poses);
            for (i, p) in poses.iter().enumerate() {
                let d = (p.to_homogeneous() - data.poses[i].to_homogeneous())
                    .abs()
                    .max();
                assert!(d < 1e-12, "{text}: link {} off by {d}", i + 1);
            }
            let file = to_mjcf(&model, &c, "t");
            assert_eq!(file.matches("<body ").count(), model.link_types().len());
            assert_eq!(file.matches("<joint ").count(), model.dof());
        }
    }
}
