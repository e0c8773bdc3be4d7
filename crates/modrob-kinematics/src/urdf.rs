//! URDF export of any tree robot built from an AIM, through the `urdf-rs` crate's
//! types and writer.
//!
//! Every link module becomes a URDF link `v1`, `v2`, … whose frame is the module
//! frame, drawn as a box bounding its ports (for the thesis modules: LinkWidth ×
//! LinkWidth × LinkLength prisms and LinkHeight cubes, Section 2.3). A joint
//! `e_k` becomes a URDF joint whose frame sits on the successor's port, so that its
//! axis passes through the joint origin as URDF requires, followed by a fixed joint
//! `e_k_mount` back to the successor's module frame; its origin is `T_ij(0)`
//! (5.16)–(5.21) composed with that offset, so that the URDF joint at value `θ`
//! gives the dyad transform `T_ij(θ) = e^{ξ̂_ij θ} T_ij(0)` of (5.12).
//!
//! R → `continuous`; R_l → `revolute` on [−π, π] (the catalog gives no sector size);
//! P → `prismatic` on [−JointLength, JointLength]; C → a `continuous` joint `e_k_0`
//! and a `prismatic` joint `e_k_1` in series (through a massless link `e_k_0`);
//! H → `continuous`, **the pitch is lost** (URDF has no screw joint; a comment in
//! the file says so). A joint with one motion is named `e_k`, its URDF child link
//! `e_k_0`; see [`urdf_joint_name`]. With joint values `q` the URDF's forward
//! kinematics equals [`crate::forward_kinematics`] for R, R_l, P and C joints
//! (tested by reading the file back with `urdf-rs` and composing its joints).
//!
//! A link whose type carries a mass in the catalog (`mass`, `com`, `inertia`) gets
//! it as its `<inertial>` (origin at the centre of mass, the tensor about it in the
//! module axes); others carry none (the thesis gives no masses): `urdf-rs` writes a
//! zero `<inertial>`, which kinematic tools (Pinocchio, the `k` crate, urdfdom)
//! accept. A joint type's `lower`/`upper` limits make an R joint `revolute` and
//! replace the default range of R_l and P joints; its `velocity` and `torque` become
//! the `<limit>`'s `velocity` and `effort`. A catalog without these fields gives the
//! file it gave before they existed.
//!
//! Collision geometry is that of [`crate::collision`] (the shapes of
//! [`crate::solid`]): every link carries its box (the link solid's box, which is the
//! solid for every module no port face cuts), and the link before each rotary joint
//! (R, R_l, H) carries that joint's cylinder, named `e_k`, from its port's centre
//! along the port's normal for the joint's length. A P or C joint's cylinder changes
//! length with the joint and is not in the file.

use crate::error::KinematicsError;
use crate::model::Model;
use crate::ports::Motion;
use crate::se3::Pose;
use modrob_aim::{Catalog, JointKind};
use nalgebra::{Rotation3, Translation3, Vector3};

/// Rounds values within 1e-15 of zero to zero, so that files do not carry `1e-17`
/// (the URDF and the MJCF export).
pub(crate) fn clean(x: f64) -> f64 {
    if x.abs() < 1e-15 {
        0.0
    } else {
        x
    }
}

pub(crate) fn vec3(v: &Vector3<f64>) -> urdf_rs::Vec3 {
    urdf_rs::Vec3([clean(v.x), clean(v.y), clean(v.z)])
}

/// A URDF `<origin>` (translation, then fixed-axis roll–pitch–yaw) of a pose.
pub(crate) fn origin(g: &Pose) -> urdf_rs::Pose {
    let (r, p, y) = g.rotation.euler_angles();
    urdf_rs::Pose {
        xyz: vec3(&g.translation.vector),
        rpy: vec3(&Vector3::new(r, p, y)),
    }
}

/// The URDF name of the joint that carries degree of freedom `n` (0-based) of the
/// AIM's 0-based joint `joint` with `motions` degrees of freedom: `e{joint+1}` for a
/// joint with one motion, `e{joint+1}_{n}` for each motion of a C joint.
pub fn urdf_joint_name(joint: usize, n: usize, motions: usize) -> String {
    if motions > 1 {
        format!("e{}_{n}", joint + 1)
    } else {
        format!("e{}", joint + 1)
    }
}

/// A URDF `<inertial>` of a module's inertia: origin at the centre of mass, the
/// tensor about it.
pub(crate) fn inertial(i: &modrob_aim::module::Inertia) -> urdf_rs::Inertial {
    let t = &i.inertia;
    urdf_rs::Inertial {
        origin: urdf_rs::Pose {
            xyz: vec3(&i.com),
            rpy: urdf_rs::Vec3([0.0; 3]),
        },
        mass: urdf_rs::Mass { value: i.mass },
        inertia: urdf_rs::Inertia {
            ixx: t[(0, 0)],
            ixy: t[(0, 1)],
            ixz: t[(0, 2)],
            iyy: t[(1, 1)],
            iyz: t[(1, 2)],
            izz: t[(2, 2)],
        },
    }
}

fn limit(lower: f64, upper: f64) -> urdf_rs::JointLimit {
    urdf_rs::JointLimit {
        lower,
        upper,
        ..urdf_rs::JointLimit::default()
    }
}

/// Link `i`'s collision geometry: its box, and the cylinder of every rotary joint
/// that has it as predecessor (see the module documentation).
fn link_collision(
    model: &Model,
    catalog: &Catalog,
    i: usize,
    radius: f64,
    ends: &[crate::solid::JointEnds],
) -> Vec<urdf_rs::Collision> {
    let Ok(lt) = catalog.link(&model.link_types()[i]) else {
        return Vec::new();
    };
    let h = crate::solid::link_half_extents(lt, radius);
    let mut out = vec![urdf_rs::Collision {
        name: Some(format!("v{}", i + 1)),
        origin: urdf_rs::Pose::default(),
        geometry: urdf_rs::Geometry::Box {
            size: vec3(&(2.0 * h)),
        },
    }];
    for e in ends.iter().filter(|e| e.predecessor.0 == i) {
        let d = model.dyad_of_joint(e.joint);
        if d.motions.contains(&Motion::Prismatic) {
            continue;
        }
        let length = e.zero_length(model).max(crate::tolerance::MIN_JOINT_LENGTH);
        let centre = e.from + e.axis * (length / 2.0);
        let r = Rotation3::rotation_between(&Vector3::z(), &e.axis).unwrap_or_else(|| {
            Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
        });
        out.push(urdf_rs::Collision {
            name: Some(format!("e{}", e.joint + 1)),
            origin: origin(&Pose::from_parts(Translation3::from(centre), r)),
            geometry: urdf_rs::Geometry::Cylinder { radius, length },
        });
    }
    out
}

/// The robot of `model` as `urdf-rs` types (links `v1…`, joints `e1…`, see the
/// module documentation), named `name`. Link boxes come from `catalog`'s port
/// geometry (Section 2.3); joint origins are `T_ij(0)` (5.16)–(5.21) moved onto the
/// successor's port, axes the successor's connecting line (Def. 5.1) reversed, i.e.
/// the predecessor's line `L_ij` carried by `T_ij(0)`.
pub fn urdf_robot(model: &Model, catalog: &Catalog, name: &str) -> urdf_rs::Robot {
    let mut links = Vec::new();
    let mut joints = Vec::new();
    let radius = crate::solid::joint_radius(catalog, crate::solid::JOINT_RADIUS);
    let ends = crate::solid::JointEnds::of(model, catalog).unwrap_or_default();
    for (i, t) in model.link_types().iter().enumerate() {
        let size = catalog.link(t).map_or(Vector3::repeat(0.1), |l| {
            l.port_half_extents().map(|x| (2.0 * x).max(1e-3))
        });
        let inertial = catalog
            .link(t)
            .ok()
            .and_then(|l| l.inertia.as_ref())
            .map_or_else(urdf_rs::Inertial::default, inertial);
        links.push(urdf_rs::Link {
            name: format!("v{}", i + 1),
            inertial,
            visual: vec![urdf_rs::Visual {
                name: Some(t.to_string()),
                origin: urdf_rs::Pose::default(),
                geometry: urdf_rs::Geometry::Box { size: vec3(&size) },
                material: None,
            }],
            collision: link_collision(model, catalog, i, radius, &ends),
        });
    }
    for d in model.dyads() {
        // A point of the successor's connecting line (the joint axis, in its frame):
        // the one nearest the successor's origin.
        let port_point = d.successor_line.nearest_point();
        let axis = urdf_rs::Axis {
            xyz: vec3(&-d.successor_line.direction),
        };
        let mut parent = format!("v{}", d.predecessor + 1);
        let mut frame = d.initial * Translation3::from(port_point);
        let n_motions = d.motions.len();
        let given = catalog.joint(&d.joint_type).map_or_else(
            |_| modrob_aim::module::JointLimits::none(),
            |j| j.limits.clone(),
        );
        for (n, mo) in d.motions.iter().enumerate() {
            let child = format!("e{}_{n}", d.joint + 1);
            let (mut joint_type, mut lim) = match (mo, d.kind) {
                (Motion::Prismatic, _) => (
                    urdf_rs::JointType::Prismatic,
                    limit(-d.joint_length, d.joint_length),
                ),
                (_, JointKind::LimitedRevolute) => (
                    urdf_rs::JointType::Revolute,
                    limit(-std::f64::consts::PI, std::f64::consts::PI),
                ),
                _ => (
                    urdf_rs::JointType::Continuous,
                    urdf_rs::JointLimit::default(),
                ),
            };
            if given.lower.is_finite() || given.upper.is_finite() {
                // URDF needs both bounds: a side the catalog leaves open keeps the
                // default range's bound
                if joint_type == urdf_rs::JointType::Continuous {
                    joint_type = urdf_rs::JointType::Revolute;
                    lim = limit(-std::f64::consts::PI, std::f64::consts::PI);
                }
                if given.lower.is_finite() {
                    lim.lower = given.lower;
                }
                if given.upper.is_finite() {
                    lim.upper = given.upper;
                }
            }
            if given.velocity.is_finite() {
                lim.velocity = given.velocity;
            }
            if given.torque.is_finite() {
                lim.effort = given.torque;
            }
            links.push(urdf_rs::Link {
                name: child.clone(),
                inertial: urdf_rs::Inertial::default(),
                visual: Vec::new(),
                collision: Vec::new(),
            });
            joints.push(urdf_rs::Joint {
                name: urdf_joint_name(d.joint, n, n_motions),
                joint_type,
                origin: origin(&frame),
                parent: urdf_rs::LinkName { link: parent },
                child: urdf_rs::LinkName {
                    link: child.clone(),
                },
                axis: axis.clone(),
                limit: lim,
                calibration: None,
                dynamics: None,
                mimic: None,
                safety_controller: None,
            });
            parent = child;
            frame = Pose::identity();
        }
        joints.push(urdf_rs::Joint {
            name: format!("e{}_mount", d.joint + 1),
            joint_type: urdf_rs::JointType::Fixed,
            origin: origin(&Pose::from_parts(
                Translation3::from(-port_point),
                Rotation3::identity(),
            )),
            parent: urdf_rs::LinkName { link: parent },
            child: urdf_rs::LinkName {
                link: format!("v{}", d.successor + 1),
            },
            axis: urdf_rs::Axis::default(),
            limit: urdf_rs::JointLimit::default(),
            calibration: None,
            dynamics: None,
            mimic: None,
            safety_controller: None,
        });
    }
    urdf_rs::Robot {
        name: name.to_string(),
        version: None,
        links,
        joints,
        materials: Vec::new(),
    }
}

/// The URDF text of `model` (see [`urdf_robot`]), written by `urdf-rs`, with an XML
/// declaration and comments naming the source and any helical joint whose pitch
/// the file cannot carry. Errors only if the writer fails.
///
/// ```
/// use modrob_aim::{Aim, Catalog};
/// use modrob_kinematics::{to_urdf, Model};
/// let aim = Aim::parse("1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0").unwrap();
/// let c = Catalog::thesis();
/// let text = to_urdf(&Model::new(&aim, &c, 0).unwrap(), &c, "arm").unwrap();
/// let back = urdf_rs::read_from_string(&text).unwrap();
/// assert_eq!(back.joints.iter().filter(|j| j.joint_type == urdf_rs::JointType::Continuous).count(), 3);
/// ```
pub fn to_urdf(model: &Model, catalog: &Catalog, name: &str) -> Result<String, KinematicsError> {
    let robot = urdf_robot(model, catalog, name);
    let body = urdf_rs::write_to_string(&robot).map_err(|e| KinematicsError::Urdf {
        problem: e.to_string(),
    })?;
    let mut s = String::from("<?xml version=\"1.0\"?>\n");
    s.push_str("<!-- Written by modrob-kinematics from an AIM; frames are the module frames of Chen (1994), Chapter 5. -->\n");
    for d in model.dyads() {
        if d.kind == JointKind::Helical {
            s.push_str(&format!(
                "<!-- e{} is helical ({}); URDF has no screw joint: exported as continuous, pitch lost -->\n",
                d.joint + 1,
                d.joint_type
            ));
        }
    }
    s.push_str(&body);
    if !s.ends_with('\n') {
        s.push('\n');
    }
    Ok(s)
}
