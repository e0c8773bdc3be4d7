//! The one module model: bodies, joints between bodies, and connectors on bodies.
//!
//! A module (CoBRA/Timor's format, and the thesis' modules alike) is one or more rigid
//! [`Body`]s — mass, centre of mass, inertia, visual and collision [`Geometry`] — with
//! [`ModuleJoint`]s between them (revolute or prismatic about the joint frame's `z`,
//! parent and child body, the joint's pose in both, limits, gear ratio) and
//! [`Connector`]s on the bodies (a pose pointing away from its body, and a
//! [`Mating`]: gender, type, size). Two connectors mate when their types and sizes are
//! equal and their genders connect ([`Mating::mates`]); their frames are then
//! opposed: the second is the first turned by a half turn about its `x` axis
//! ([`mating_flip`], Timor's `rotX(π)`).
//!
//! The thesis' modules are instances of the same model ([`crate::LinkType::module`],
//! [`crate::JointType::module`]): a link is one body whose ports are its connectors, a
//! joint module two bodies and one joint. A connector seen from its body is a
//! [`Port`] — position, outward normal (the connector's `z`), key (its `x`) and its
//! mating class — so a module's rotation group is derived by the same code as a
//! thesis link's ([`Module::rotation_group`], [`crate::RotationGroup::derive`]).
//!
//! Module databases are read from their JSON ([`ModuleDb::from_json_str`], in
//! [`crate::cobra`]).

use crate::catalog::{JointKind, Port};
use crate::symmetry::RotationGroup;
use nalgebra::{IsometryMatrix3, Matrix3, Rotation3, Translation3, Vector3};
use std::path::PathBuf;

/// A rigid pose: rotation matrix and translation (the 4 × 4 homogeneous matrices of
/// the JSON format).
pub type Pose = IsometryMatrix3<f64>;

/// A connector's gender: male and female connect, hermaphroditic connects
/// hermaphroditic (Timor's `Gender.connects`). The thesis' ports are hermaphroditic.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub enum Gender {
    /// `f`.
    Female,
    /// `m`.
    Male,
    /// `h`: connects to hermaphroditic connectors only.
    #[default]
    Hermaphroditic,
}

impl Gender {
    /// Whether a connector of this gender connects one of `other`'s.
    pub fn connects(self, other: Gender) -> bool {
        match (self, other) {
            (Gender::Hermaphroditic, o) => o == Gender::Hermaphroditic,
            (_, Gender::Hermaphroditic) => false,
            (a, b) => a != b,
        }
    }

    /// The one-letter form of the JSON format (`f`, `m`, `h`).
    pub fn as_str(self) -> &'static str {
        match self {
            Gender::Female => "f",
            Gender::Male => "m",
            Gender::Hermaphroditic => "h",
        }
    }

    /// Reads every spelling the format accepts: `f`/`female`, `m`/`male`,
    /// `h`/`hermaphroditic`.
    pub fn parse(s: &str) -> Option<Gender> {
        match s {
            "f" | "female" => Some(Gender::Female),
            "m" | "male" => Some(Gender::Male),
            "h" | "hermaphroditic" => Some(Gender::Hermaphroditic),
            _ => None,
        }
    }
}

/// What decides whether two connectors mate: gender, type and size.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Mating {
    /// The connector's gender.
    pub gender: Gender,
    /// Its type (`schunk`, `default`, `base`, `eef`, …); empty for the thesis' ports.
    pub kind: String,
    /// Its size, as the format gives it (possibly empty).
    pub size: Vec<f64>,
}

impl Mating {
    /// Whether connectors of these two classes mate: equal types, equal sizes,
    /// genders that connect (Timor's `Connector.connects`).
    pub fn mates(&self, other: &Mating) -> bool {
        self.kind == other.kind && self.size == other.size && self.gender.connects(other.gender)
    }
}

/// The half turn about `x` that takes a connector's frame to the frame of the
/// connector it mates with (Timor's `rotX(π)`, exact: the matrix diag(1, −1, −1)).
pub fn mating_flip() -> Pose {
    let r = Matrix3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0);
    Pose::from_parts(
        Translation3::identity(),
        Rotation3::from_matrix_unchecked(r),
    )
}

/// A connector on a body: where another module can be attached.
#[derive(Clone, Debug, PartialEq)]
pub struct Connector {
    /// Its ID, unique within the module.
    pub id: String,
    /// The pose of the connector frame in its body's frame; its `z` points away from
    /// the body.
    pub pose: Pose,
    /// Gender, type and size.
    pub mating: Mating,
    /// The turns about its `z` axis at which it may mate: `1` for a connector whose
    /// frame is fixed once mated (every connector of the JSON format), `k` for a
    /// thesis port with `k` keyed orientations (ORIENT, 4.1.3), `0` for a thesis port
    /// that mates at any turn (no key).
    pub turns: usize,
}

impl Connector {
    /// The connector as a port of its body: the frame's origin, its `z` axis as the
    /// outward normal, its `x` axis as the key (unless it mates at any turn), and its
    /// mating class.
    pub fn port(&self) -> Port {
        self.port_in(&Pose::identity())
    }

    /// The connector as a port in the frame in which its body sits at `body`.
    pub fn port_in(&self, body: &Pose) -> Port {
        let g = body * self.pose;
        let r = g.rotation.matrix();
        Port {
            position: g.translation.vector,
            normal: r.column(2).into_owned(),
            key: (self.turns != 0).then(|| r.column(0).into_owned()),
            mating: self.mating.clone(),
        }
    }

    /// The connector of a thesis port: its frame has the port's normal as `z` and its
    /// key (or, for a keyless port, a fixed perpendicular) as `x`.
    pub fn from_port(id: &str, port: &Port, turns: usize) -> Connector {
        let z = port.normal;
        let x = port.key.unwrap_or_else(|| {
            let t = if z.x.abs() < 0.9 {
                Vector3::x()
            } else {
                Vector3::y()
            };
            (t - z * z.dot(&t)).normalize()
        });
        let y = z.cross(&x);
        let r = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z]));
        Connector {
            id: id.to_string(),
            pose: Pose::from_parts(Translation3::from(port.position), r),
            mating: port.mating.clone(),
            turns: if port.key.is_some() { turns } else { 0 },
        }
    }
}

/// Mass, centre of mass and rotational inertia of a body (about its centre of mass,
/// in the body frame, as the format and Pinocchio give it).
#[derive(Clone, Debug, PartialEq)]
pub struct Inertia {
    /// Mass in kg.
    pub mass: f64,
    /// Centre of mass in the body frame.
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, in body-frame axes.
    pub inertia: Matrix3<f64>,
}

impl Inertia {
    /// What is wrong with an inertia tensor, if anything: not symmetric, or not
    /// positive semi-definite (within [`crate::tolerance::INERTIA_SYMMETRY`] and
    /// [`crate::tolerance::INERTIA_DEFINITE`] relative to `1 + |I|`). The readers of
    /// catalogs and module databases share it.
    pub fn tensor_problem(inertia: &Matrix3<f64>) -> Option<&'static str> {
        let scale = 1.0 + inertia.norm();
        if !inertia.iter().all(|x| x.is_finite()) {
            return Some("the inertia tensor has an entry that is not a finite number");
        }
        if (inertia - inertia.transpose())
            .iter()
            .any(|x| x.abs() > crate::tolerance::INERTIA_SYMMETRY * scale)
        {
            return Some("the inertia tensor is not symmetric");
        }
        if inertia
            .symmetric_eigenvalues()
            .iter()
            .any(|&e| e < -crate::tolerance::INERTIA_DEFINITE * scale)
        {
            return Some("the inertia tensor is not positive semi-definite");
        }
        None
    }

    /// No mass (the thesis' modules carry none).
    pub fn zero() -> Self {
        Inertia {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        }
    }
}

/// A shape of visual or collision geometry, in its own frame.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A box of sides `x`, `y`, `z`, centred.
    Box {
        /// The three side lengths.
        size: Vector3<f64>,
    },
    /// A cylinder of radius `r` and length `z` along `z`, centred.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Length along `z`.
        length: f64,
    },
    /// A sphere of radius `r`, centred.
    Sphere {
        /// Radius.
        radius: f64,
    },
    /// A mesh file, scaled per axis.
    Mesh {
        /// The path as the database writes it (relative to the database file).
        file: String,
        /// The path resolved against the database file's directory.
        resolved: PathBuf,
        /// Scale per axis.
        scale: Vector3<f64>,
    },
}

/// One piece of geometry: a shape at a pose in its body's frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Geometry {
    /// The shape.
    pub shape: Shape,
    /// Its pose in the body frame.
    pub pose: Pose,
}

/// A rigid body of a module.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Its ID, unique within the module.
    pub id: String,
    /// Mass, centre of mass and inertia.
    pub inertia: Inertia,
    /// Visual geometry (possibly none).
    pub visual: Vec<Geometry>,
    /// Collision geometry (possibly none).
    pub collision: Vec<Geometry>,
    /// Its connectors.
    pub connectors: Vec<Connector>,
}

/// Position, velocity, acceleration and torque limits of a joint (infinite when not
/// given).
#[derive(Clone, Debug, PartialEq)]
pub struct JointLimits {
    /// Lowest joint position (rad or m).
    pub lower: f64,
    /// Highest joint position.
    pub upper: f64,
    /// Largest speed.
    pub velocity: f64,
    /// Largest acceleration.
    pub acceleration: f64,
    /// Largest torque (or force).
    pub torque: f64,
}

impl JointLimits {
    /// No limits.
    pub fn none() -> Self {
        JointLimits {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            velocity: f64::INFINITY,
            acceleration: f64::INFINITY,
            torque: f64::INFINITY,
        }
    }
}

/// A joint between two bodies of one module: the child body moves about (revolute)
/// or along (prismatic) the `z` axis of the joint frame.
#[derive(Clone, Debug, PartialEq)]
pub struct ModuleJoint {
    /// Its ID, unique within the module.
    pub id: String,
    /// The motion it makes (the thesis' joint kinds; the JSON format has revolute and
    /// prismatic).
    pub kind: JointKind,
    /// The parent body (index into [`Module::bodies`]).
    pub parent: usize,
    /// The child body.
    pub child: usize,
    /// The joint frame in the parent body's frame.
    pub pose_parent: Pose,
    /// The child body's frame in the joint frame (at joint position 0).
    pub pose_child: Pose,
    /// Limits.
    pub limits: JointLimits,
    /// Gear ratio (motor speed over joint speed), 1 when not given.
    pub gear_ratio: f64,
    /// Motor inertia, 0 when not given.
    pub motor_inertia: f64,
    /// Coulomb friction, 0 when not given.
    pub friction_coulomb: f64,
    /// Viscous friction, 0 when not given.
    pub friction_viscous: f64,
    /// Whether the joint is passive (the shipped databases have none).
    pub passive: bool,
    /// Advance per radian, for a thesis helical joint.
    pub pitch: Option<f64>,
}

/// The header of a module: who made it and what it costs.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ModuleHeader {
    /// The module's ID, unique in its database (assemblies name modules by it).
    pub id: String,
    /// Its name.
    pub name: String,
    /// Date as written.
    pub date: String,
    /// Authors.
    pub author: Vec<String>,
    /// E-mail addresses.
    pub email: Vec<String>,
    /// Affiliations.
    pub affiliation: Vec<String>,
    /// Cost.
    pub cost: f64,
}

/// A module: bodies, the joints between them and the connectors on them.
#[derive(Clone, Debug, PartialEq)]
pub struct Module {
    /// ID, name and provenance.
    pub header: ModuleHeader,
    /// Bodies; the first is the module's reference body.
    pub bodies: Vec<Body>,
    /// Joints between bodies.
    pub joints: Vec<ModuleJoint>,
}

/// Where a connector is in its module: body index and connector index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ConnectorRef {
    /// Index into [`Module::bodies`].
    pub body: usize,
    /// Index into that body's connectors.
    pub connector: usize,
}

/// The role a module plays in a serial robot (Timor's classification of a
/// database into bases, links, joints and end-effectors).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Role {
    /// Has a connector of type `base`.
    Base,
    /// Has a connector of type `eef` (and none of type `base`).
    EndEffector,
    /// Has at least one joint.
    Joint,
    /// Anything else: a rigid link.
    Link,
}

impl Module {
    /// The module's ID.
    pub fn id(&self) -> &str {
        &self.header.id
    }

    /// Every connector, body by body, with where it is.
    pub fn connectors(&self) -> impl Iterator<Item = (ConnectorRef, &Connector)> {
        self.bodies.iter().enumerate().flat_map(|(b, body)| {
            body.connectors.iter().enumerate().map(move |(c, con)| {
                (
                    ConnectorRef {
                        body: b,
                        connector: c,
                    },
                    con,
                )
            })
        })
    }

    /// The connector with ID `id`.
    pub fn connector(&self, id: &str) -> Option<(ConnectorRef, &Connector)> {
        self.connectors().find(|(_, c)| c.id == id)
    }

    /// The number of degrees of freedom: the joints' (a cylindrical joint has two).
    pub fn dof(&self) -> usize {
        self.joints.iter().map(|j| j.kind.dof()).sum()
    }

    /// Total mass.
    pub fn mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.inertia.mass).sum()
    }

    /// The pose of every body in the reference body's (body 0's) frame with every
    /// joint at position 0, or `None` for a body no joint chain reaches.
    pub fn zero_poses(&self) -> Vec<Option<Pose>> {
        let mut poses: Vec<Option<Pose>> = vec![None; self.bodies.len()];
        if poses.is_empty() {
            return poses;
        }
        poses[0] = Some(Pose::identity());
        let mut changed = true;
        while changed {
            changed = false;
            for j in &self.joints {
                let through = j.pose_parent * j.pose_child;
                match (poses[j.parent], poses[j.child]) {
                    (Some(p), None) => {
                        poses[j.child] = Some(p * through);
                        changed = true;
                    }
                    (None, Some(c)) => {
                        poses[j.parent] = Some(c * through.inverse());
                        changed = true;
                    }
                    _ => {}
                }
            }
        }
        poses
    }

    /// Every connector as a port in the reference body's frame at joint position 0,
    /// in [`Module::connectors`] order (a body no joint reaches is taken at the
    /// reference body's frame; the reader refuses such modules).
    pub fn ports(&self) -> Vec<Port> {
        let poses = self.zero_poses();
        self.connectors()
            .map(|(r, c)| c.port_in(&poses[r.body].unwrap_or_else(Pose::identity)))
            .collect()
    }

    /// The module's rotation group: every proper rotation of the module (at joint
    /// position 0, about its reference body's origin) that maps its connectors onto
    /// connectors of the same gender, type and size with their frames — the same
    /// derivation as a thesis link's (Def. 3.9, [`RotationGroup::derive`]). Connector
    /// frames are fixed once mated (Timor's rule allows no turn about the normal), so
    /// each connector is keyed by its `x` axis.
    pub fn rotation_group(&self) -> Result<RotationGroup, String> {
        let ports = self.ports();
        let mut turns = self.connectors().map(|(_, c)| c.turns.max(1));
        let k = turns.next().unwrap_or(1);
        if turns.any(|t| t != k) {
            return Err(
                "its connectors mate at different numbers of turns; a rotation group acts on one number of keyed orientations per connector".into(),
            );
        }
        if ports.is_empty() {
            return Ok(RotationGroup::trivial(0, 1));
        }
        RotationGroup::derive(&ports, k)
    }

    /// The module's role in a serial robot, tested in Timor's order
    /// (`get_module_type`): a base if a connector has type `base`, else an
    /// end-effector if one has type `eef`, else a joint module if it has joints, else
    /// a link.
    pub fn role(&self) -> Role {
        let has = |kind: &str| self.connectors().any(|(_, c)| c.mating.kind == kind);
        if has("base") {
            Role::Base
        } else if has("eef") {
            Role::EndEffector
        } else if !self.joints.is_empty() {
            Role::Joint
        } else {
            Role::Link
        }
    }

    /// Whether some connector of this module mates some connector of `other`.
    pub fn can_connect(&self, other: &Module) -> bool {
        self.connectors()
            .any(|(_, a)| other.connectors().any(|(_, b)| a.mating.mates(&b.mating)))
    }
}

/// A module database: its modules, in file order.
#[derive(Clone, Debug, PartialEq)]
pub struct ModuleDb {
    /// The database's name (its directory's name, as Timor names it).
    pub name: String,
    /// `ignore_collisions` as written (`rigid`, `via_joint`, `rigid_via_joint`).
    pub ignore_collisions: Option<String>,
    /// The modules, in file order.
    pub modules: Vec<Module>,
    /// Fields the reader did not know, each with its JSON path: kept as warnings,
    /// not silent.
    pub warnings: Vec<String>,
}

impl ModuleDb {
    /// The module with ID `id`.
    pub fn module(&self, id: &str) -> Option<&Module> {
        self.modules.iter().find(|m| m.header.id == id)
    }

    /// The index of the module with ID `id`.
    pub fn index_of(&self, id: &str) -> Option<usize> {
        self.modules.iter().position(|m| m.header.id == id)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn genders_connect_as_timor_says() {
        use Gender::*;
        for (a, b, ok) in [
            (Female, Male, true),
            (Male, Female, true),
            (Female, Female, false),
            (Male, Male, false),
            (Hermaphroditic, Hermaphroditic, true),
            (Hermaphroditic, Male, false),
            (Female, Hermaphroditic, false),
        ] {
            assert_eq!(a.connects(b), ok, "{a:?} {b:?}");
        }
    }

    #[test]
    fn mating_needs_type_and_size() {
        let m = |g, k: &str, s: &[f64]| Mating {
            gender: g,
            kind: k.into(),
            size: s.to_vec(),
        };
        assert!(m(Gender::Male, "schunk", &[1.0]).mates(&m(Gender::Female, "schunk", &[1.0])));
        assert!(!m(Gender::Male, "schunk", &[1.0]).mates(&m(Gender::Female, "schunk", &[3.0])));
        assert!(!m(Gender::Male, "schunk", &[1.0]).mates(&m(Gender::Female, "eef", &[1.0])));
        assert!(!m(Gender::Male, "schunk", &[]).mates(&m(Gender::Male, "schunk", &[])));
    }

    #[test]
    fn the_flip_is_an_involution() {
        let f = mating_flip();
        assert_eq!(f * f, Pose::identity());
    }
}
