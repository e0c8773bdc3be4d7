//! URDF export of any tree robot built from an AIM.
//!
//! Every link module becomes a URDF link `v1`, `v2`, … whose frame is the module
//! frame, drawn as a box bounding its ports (for the thesis modules: LinkWidth ×
//! LinkWidth × LinkLength prisms and LinkHeight cubes, Section 2.3). A joint
//! `e_k` becomes a URDF joint whose frame sits on the successor's port, so that its
//! axis passes through the joint origin as URDF requires, followed by a fixed joint
//! back to the successor's module frame; its origin is `T_ij(0)` (5.16)–(5.21)
//! composed with that offset. R → `continuous`; R_l → `revolute` on [−π, π] (the
//! catalog gives no sector size); P → `prismatic` on [−JointLength, JointLength];
//! C → a `continuous` and a `prismatic` joint in series; H → `continuous`, **the
//! pitch is lost** (URDF has no screw joint; a comment in the file says so). With
//! joint values `q` the URDF's forward kinematics equals [`crate::forward_kinematics`]
//! for R, R_l, P and C joints.

use crate::model::Model;
use crate::ports::Motion;
use crate::se3::Pose;
use modrob_aim::{Catalog, JointKind};
use nalgebra::{Translation3, Vector3};
use std::fmt::Write as _;

fn num(x: f64) -> String {
    let x = if x.abs() < 1e-15 { 0.0 } else { x };
    format!("{x}")
}

fn origin(g: &Pose) -> String {
    let t = g.translation.vector;
    let (r, p, y) = g.rotation.euler_angles();
    format!(
        "<origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/>",
        num(t.x),
        num(t.y),
        num(t.z),
        num(r),
        num(p),
        num(y)
    )
}

/// The URDF text of `model` (links named `v1…`, joints `e1…`), the robot called
/// `name`. Link boxes come from `catalog`'s port geometry.
pub fn to_urdf(model: &Model, catalog: &Catalog, name: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "<?xml version=\"1.0\"?>");
    let _ = writeln!(s, "<!-- Written by modrob-kinematics from an AIM; frames are the module frames of Chen (1994), Chapter 5. -->");
    let _ = writeln!(s, "<robot name=\"{name}\">");
    for (i, t) in model.link_types().iter().enumerate() {
        let size = catalog.link(t).map_or(Vector3::repeat(0.1), |l| {
            let mut m = Vector3::repeat(0.0f64);
            for p in &l.ports {
                m = m.zip_map(&p.position, |a, b| a.max(b.abs()));
            }
            m.map(|x| (2.0 * x).max(1e-3))
        });
        let _ = writeln!(
            s,
            "  <link name=\"v{}\"><!-- {t} --><visual><geometry><box size=\"{} {} {}\"/></geometry></visual></link>",
            i + 1,
            num(size.x),
            num(size.y),
            num(size.z)
        );
    }
    for d in model.dyads() {
        let k = d.joint + 1;
        // A point of the successor's connecting line (the joint axis, in its frame):
        // the one nearest the successor's origin.
        let port_point = d.successor_line.nearest_point();
        let axis = -d.successor_line.direction;
        let joint_origin = d.initial * Translation3::from(port_point);
        let axis_s = format!(
            "<axis xyz=\"{} {} {}\"/>",
            num(axis.x),
            num(axis.y),
            num(axis.z)
        );
        let mut parent = format!("v{}", d.predecessor + 1);
        let mut frame = joint_origin;
        if d.kind == JointKind::Helical {
            let _ = writeln!(s, "  <!-- e{k} is helical ({}); URDF has no screw joint: exported as continuous, pitch lost -->", d.joint_type);
        }
        for (n, mo) in d.motions.iter().enumerate() {
            let child = format!("e{k}_{n}");
            let (ty, limit) = match (mo, d.kind) {
                (Motion::Prismatic, _) => (
                    "prismatic",
                    format!(
                        "<limit lower=\"{}\" upper=\"{}\" effort=\"0\" velocity=\"0\"/>",
                        num(-d.joint_length),
                        num(d.joint_length)
                    ),
                ),
                (_, JointKind::LimitedRevolute) => (
                    "revolute",
                    format!(
                        "<limit lower=\"{}\" upper=\"{}\" effort=\"0\" velocity=\"0\"/>",
                        num(-std::f64::consts::PI),
                        num(std::f64::consts::PI)
                    ),
                ),
                _ => ("continuous", String::new()),
            };
            let _ = writeln!(s, "  <link name=\"{child}\"/>");
            let _ = writeln!(
                s,
                "  <joint name=\"e{k}{}\" type=\"{ty}\"><parent link=\"{parent}\"/><child link=\"{child}\"/>{}{axis_s}{limit}</joint>",
                if d.motions.len() > 1 { format!("_{n}") } else { String::new() },
                origin(&frame)
            );
            parent = child;
            frame = Pose::identity();
        }
        let _ = writeln!(
            s,
            "  <joint name=\"e{k}_mount\" type=\"fixed\"><parent link=\"{parent}\"/><child link=\"v{}\"/>{}</joint>",
            d.successor + 1,
            origin(&Pose::from_parts(Translation3::from(-port_point), nalgebra::Rotation3::identity()))
        );
    }
    let _ = writeln!(s, "</robot>");
    s
}
