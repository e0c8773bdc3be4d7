//! The module catalog: joint types, link types with connecting ports, and the module
//! dimensions of thesis Section 2.3.
//!
//! A catalog is read from TOML ([`Catalog::from_toml_str`]) or taken built in
//! ([`Catalog::thesis`], the square prism `L`, the cube `B` and the fixed base `FB` of
//! Chapters 2–5). Every link type's rotation group is derived from its port geometry
//! when the catalog is built ([`crate::RotationGroup`]), so a user-defined hexagonal
//! prism works exactly like the thesis prism.
//!
//! The TOML form (ports are numbered 1, 2, … in the order written):
//!
//! ```toml
//! [dimensions]             # optional; the thesis' values are the default
//! joint_length = 1.0
//!
//! [[joint]]
//! name = "R"
//! kind = "revolute"        # revolute | prismatic | helical | cylindrical | limited-revolute
//! length = 1.0
//! # pitch = 0.1            # helical joints: advance per radian
//! # lower = -1.5           # optional limits: position (rad or length units),
//! # upper = 1.5            #   speed and torque (or force); not for C joints
//! # velocity = 2.0
//! # torque = 40.0
//!
//! [[link]]
//! name = "HEX"
//! # orientations = 4       # keyed orientations per port (ORIENT, 4.1.3); default 1
//! # fixed = true           # a base that cannot rotate: trivial rotation group
//! # generators = [[2, 1]]  # declare the group (1-based images) instead of deriving it
//! # base_port = 5          # a fixed base: the port robots stand on by default
//! # mass = 2.0             # optional, for dynamics: mass, centre of mass in the
//! # com = [0.0, 0.0, 0.1]  #   module frame (default the origin) and inertia about
//! # inertia = [[0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.05]]  # it (default 0)
//! ports = [                # port 1, 2, ... in this order
//!   { position = [1.0, 0.0, 1.5], normal = [1.0, 0.0, 0.0] },
//!   { position = [1.0, 0.0, -1.5], normal = [1.0, 0.0, 0.0], key = [0.0, 0.0, 1.0] },
//! ]
//! ```

use crate::error::{CatalogError, Location};
use crate::module::{
    Body, Connector, Inertia, JointLimits, Mating, Module, ModuleHeader, ModuleJoint, Pose,
};
use crate::symmetry::RotationGroup;
use crate::tolerance;
use modrob_groups::Perm;
use nalgebra::Vector3;
use serde::Deserialize;
use std::fmt::Write as _;
use toml::Spanned;

/// The most ports a link type may have. The thesis' modules have 6 and 10; a cap keeps
/// a mistyped or generated catalog from making the symmetry search (cubic in the
/// ports for a symmetric link) and the groups on ports and orientations unbounded.
pub const MAX_PORTS: usize = 256;

/// The most keyed orientations per port (ORIENT, 4.1.3): the thesis' ports have four
/// (Fig. 4.4). The rotation group acts on `ports × orientations` points, so the cap
/// bounds its memory (`|R| · MAX_PORTS · MAX_ORIENTATIONS` images at most).
pub const MAX_ORIENTATIONS: usize = 64;

/// The largest length a catalog may give (dimensions, joint lengths, helical pitch
/// per radian, port coordinates), in the catalog's own unit: 10⁵ is 100 m in
/// millimetres. Larger numbers are typos (`1e308`) that turn forward kinematics into
/// infinities and the drawings into dots.
pub const MAX_LENGTH: f64 = 1e5;

/// The largest mass a catalog may give a link type, in the catalog's own unit (10⁶:
/// a thousand tonnes in kilograms); larger numbers are typos.
pub const MAX_MASS: f64 = 1e6;

/// The longest type name, in characters; names are printed in every AIM.
pub const MAX_NAME_CHARS: usize = 64;

/// The most bytes [`Catalog::from_file`] reads: 64 MiB, the CLI's input cap.
pub const MAX_CATALOG_BYTES: u64 = 64 << 20;

/// `[dimensions]` checked field by field (each a length > 0 and at most
/// [`MAX_LENGTH`]), the thesis' value where a field is absent.
fn dimensions_of(
    raw: &RawDimensions,
    at: &impl Fn(usize) -> Location,
) -> Result<Dimensions, CatalogError> {
    let mut d = Dimensions::thesis();
    for (field, value, slot) in [
        ("joint_length", &raw.joint_length, &mut d.joint_length),
        ("link_width", &raw.link_width, &mut d.link_width),
        (
            "port_separation",
            &raw.port_separation,
            &mut d.port_separation,
        ),
        ("link_length", &raw.link_length, &mut d.link_length),
        ("link_height", &raw.link_height, &mut d.link_height),
    ] {
        if let Some(v) = value {
            check_length(*v.get_ref(), false).map_err(|problem| CatalogError::Dimension {
                location: at(v.span().start),
                field,
                problem,
            })?;
            *slot = *v.get_ref();
        }
    }
    Ok(d)
}

/// Whether `name` can name a link or joint type: what the AIM text form
/// ([`crate::Aim::parse`]) reads back as a type — non-empty, not starting with a
/// digit (an entry would be read), no whitespace or `#` (a separator and a comment),
/// at most [`MAX_NAME_CHARS`] characters — the rule the catalog reader enforces.
pub fn valid_type_name(name: &str) -> bool {
    crate::aim::printable_name(name) && name.chars().count() <= MAX_NAME_CHARS
}

/// What [`valid_type_name`] asks of a name, for messages.
pub const TYPE_NAME_RULE: &str = "a type name must be what an AIM's text form reads back: non-empty, not starting with a digit, without spaces or `#`, at most 64 characters";

/// Checks a length read from a catalog: finite, and positive (or ≥ 0 when
/// `zero_ok`) and at most [`MAX_LENGTH`]; the message says which.
fn check_length(value: f64, zero_ok: bool) -> Result<(), String> {
    let low_ok = if zero_ok { value >= 0.0 } else { value > 0.0 };
    if !value.is_finite() || !low_ok || value > MAX_LENGTH {
        let low = if zero_ok { "≥ 0" } else { "> 0" };
        return Err(format!(
            "{value:?} is not a length: give a finite number {low} and at most {MAX_LENGTH:e} (MAX_LENGTH)"
        ));
    }
    Ok(())
}

/// The module dimensions of Section 2.3 (Figs. 2.5, 2.6).
#[derive(Clone, Debug, PartialEq, serde::Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Dimensions {
    /// JointLength: exposed length of a joint between the faces of its two links.
    pub joint_length: f64,
    /// LinkWidth: side of the prism's end square.
    pub link_width: f64,
    /// PortSeparation: distance between the two port centres on one side face.
    pub port_separation: f64,
    /// LinkLength: longitudinal length of the prism.
    pub link_length: f64,
    /// LinkHeight: edge of the cube.
    pub link_height: f64,
}

impl Dimensions {
    /// The values used throughout modrob's thesis examples: JointLength 1, LinkWidth 1,
    /// PortSeparation 3, LinkLength 4, LinkHeight 1 (inferred from Example 5.14: joint
    /// axes 3 and 6 apart, end link at x = 7.5, z = −2).
    pub fn thesis() -> Self {
        Dimensions {
            joint_length: 1.0,
            link_width: 1.0,
            port_separation: 3.0,
            link_length: 4.0,
            link_height: 1.0,
        }
    }
}

impl Default for Dimensions {
    fn default() -> Self {
        Self::thesis()
    }
}

/// The kinds of joint module of Section 2.1 (plus the limited revolute joint of 4.1.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum JointKind {
    /// R: unlimited 1-DOF rotation.
    Revolute,
    /// P: 1-DOF translation.
    Prismatic,
    /// H: 1-DOF screw motion (rotation coupled with translation by the pitch).
    Helical,
    /// C: 2-DOF rotation and translation along one axis.
    Cylindrical,
    /// Rl: rotation with a forbidden sector (4.1.3).
    LimitedRevolute,
}

impl JointKind {
    /// Degrees of freedom.
    pub fn dof(self) -> usize {
        match self {
            JointKind::Cylindrical => 2,
            _ => 1,
        }
    }

    /// Whether the joint is attached in one of a port's keyed orientations when
    /// `keyed_prismatic` says whether P joints are marked too (ORIENT, 4.1.3: an Rl
    /// joint's forbidden sector always is; a P joint's orientation is by the Remark
    /// of 4.2, when the user asks for it).
    pub fn is_keyed(self, keyed_prismatic: bool) -> bool {
        match self {
            JointKind::LimitedRevolute => true,
            JointKind::Prismatic => keyed_prismatic,
            _ => false,
        }
    }

    /// The name used in catalog files.
    pub fn as_str(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
            JointKind::Helical => "helical",
            JointKind::Cylindrical => "cylindrical",
            JointKind::LimitedRevolute => "limited-revolute",
        }
    }
}

/// A joint module type.
#[derive(Clone, Debug, PartialEq)]
pub struct JointType {
    /// Its name (`R`, `P`, …), as AIMs print it.
    pub name: String,
    /// What motion it makes.
    pub kind: JointKind,
    /// JointLength of this joint (Section 2.3), at its zero position.
    pub length: f64,
    /// Advance per radian, for helical joints.
    pub pitch: Option<f64>,
    /// Position, velocity and torque limits (`lower`, `upper`, `velocity`, `torque` in
    /// the catalog; none when not given: [`JointLimits::none`]).
    pub limits: JointLimits,
}

/// A connecting port of a link module (Section 2.2): its centre, its outward unit
/// normal, and optionally a reference tangent `key` (unit, perpendicular to the normal).
#[derive(Clone, Debug, PartialEq)]
pub struct Port {
    /// Centre of the port in the module frame.
    pub position: Vector3<f64>,
    /// Outward unit normal.
    pub normal: Vector3<f64>,
    /// Reference tangent: the zero direction for keyed orientations and joint angles.
    pub key: Option<Vector3<f64>>,
    /// What the port mates with (gender, type, size): the thesis' ports are all
    /// alike (hermaphroditic, untyped); a real module's connectors are not, and a
    /// symmetric rotation maps each port onto one of its own class.
    pub mating: Mating,
}

/// How a link type's rotation group is obtained.
#[derive(Clone, Debug, PartialEq)]
pub enum SymmetrySource {
    /// Every proper rotation mapping the ports onto themselves (Def. 3.9).
    Derived,
    /// The link cannot be turned (a fixed base): the trivial group.
    Fixed,
    /// Declared by generators (1-based port images), e.g. for a composite link (4.4).
    Declared(Vec<Perm>),
}

/// A link module type with its ports and its rotation group.
#[derive(Clone, Debug)]
pub struct LinkType {
    /// Its name (`L`, `B`, `FB`, …), as AIMs print it.
    pub name: String,
    /// Ports 1, 2, … (index 0 is port 1).
    pub ports: Vec<Port>,
    /// Keyed orientations per port, `k` of ORIENT (4.1.3); 1 when unused.
    pub orientations: usize,
    /// Where the rotation group comes from.
    pub symmetry: SymmetrySource,
    /// For a fixed base: the port (0-based) a robot's first joint is mounted on
    /// unless the inventory says otherwise (`base_port` in the catalog, 1-based).
    /// The built-in `FB` stands robots on its top face, port 5, as Chapter 6's
    /// robots do (the hashed AIM (5.29) of Example 5.10).
    pub base_port: Option<usize>,
    /// The link module's mass, centre of mass and inertia (in the module frame), when
    /// the catalog gives them (`mass`, `com`, `inertia`); the thesis gives none.
    pub inertia: Option<Inertia>,
    group: RotationGroup,
}

impl LinkType {
    /// Builds a link type, checking its ports and deriving its rotation group.
    /// `location` is where errors are reported.
    pub fn new(
        name: &str,
        ports: Vec<Port>,
        orientations: usize,
        symmetry: SymmetrySource,
        location: &Location,
        port_locations: &[Location],
    ) -> Result<Self, CatalogError> {
        let link_err = |problem: String| CatalogError::Link {
            location: location.clone(),
            link: name.to_string(),
            problem,
        };
        if ports.is_empty() {
            return Err(link_err("has no ports".into()));
        }
        if orientations == 0 || orientations > MAX_ORIENTATIONS {
            return Err(link_err(format!(
                "orientations = {orientations}: give 1 to {MAX_ORIENTATIONS} (MAX_ORIENTATIONS) keyed orientations per port"
            )));
        }
        if ports.len() > MAX_PORTS {
            return Err(link_err(format!(
                "has {} ports; a link type may have at most {MAX_PORTS} (MAX_PORTS)",
                ports.len()
            )));
        }
        if !valid_type_name(name) {
            return Err(link_err(TYPE_NAME_RULE.into()));
        }
        let ports = validate_ports(name, ports, location, port_locations)?;
        if orientations > 1 && ports.iter().any(|p| p.key.is_none()) {
            let port = ports.iter().position(|p| p.key.is_none()).unwrap_or(0) + 1;
            return Err(CatalogError::Port {
                location: port_locations.get(port - 1).unwrap_or(location).clone(),
                link: name.to_string(),
                port,
                problem: format!("the link has {orientations} keyed orientations per port, so every port needs a `key`"),
            });
        }
        let group = match &symmetry {
            SymmetrySource::Derived => RotationGroup::derive(&ports, orientations),
            SymmetrySource::Fixed => Ok(RotationGroup::trivial(ports.len(), orientations)),
            SymmetrySource::Declared(gens) => {
                RotationGroup::declared(ports.len(), orientations, gens)
            }
        }
        .map_err(link_err)?;
        Ok(LinkType {
            name: name.to_string(),
            ports,
            orientations,
            symmetry,
            base_port: None,
            inertia: None,
            group,
        })
    }

    /// The link with robots mounted on its port `port` (0-based) by default; see
    /// [`LinkType::base_port`]. Errors when the link is not fixed or has no such port.
    pub fn with_base_port(mut self, port: usize) -> Result<Self, String> {
        if self.symmetry != SymmetrySource::Fixed {
            return Err("`base_port` is for a fixed base; declare the link `fixed = true`".into());
        }
        if port >= self.ports.len() {
            return Err(format!(
                "`base_port = {}`: the link has ports 1 to {}",
                port + 1,
                self.ports.len()
            ));
        }
        self.base_port = Some(port);
        Ok(self)
    }

    /// The link's symmetric rotation group `R` and its permutation group `S` on ports
    /// (Section 3.2).
    pub fn rotation_group(&self) -> &RotationGroup {
        &self.group
    }

    /// The number of ports `|PORT|`.
    pub fn port_count(&self) -> usize {
        self.ports.len()
    }

    /// Half the sides of the box about the module origin that bounds every port
    /// centre: `max |p_k|` per axis over the ports. For the thesis modules this is
    /// the module itself (Section 2.3, Figs. 2.5, 2.6): LinkWidth/2 × LinkWidth/2 ×
    /// LinkLength/2 for the prism, LinkHeight/2 on every axis for the cube. The URDF
    /// export and the drawings take their link shapes from it.
    pub fn port_half_extents(&self) -> Vector3<f64> {
        self.ports.iter().fold(Vector3::zeros(), |m, p| {
            m.zip_map(&p.position, |a, b| a.max(b.abs()))
        })
    }

    /// The link as an instance of the one module model: one body (named after the
    /// type, with the link's mass when the catalog gives one) whose connectors are the ports `1`, `2`, … — the port's
    /// normal as the connector's `z`, its key as `x`, mating at the link's keyed
    /// orientations (or at any turn when keyless). Its
    /// [`Module::rotation_group`](crate::module::Module::rotation_group) is this
    /// link's [`LinkType::rotation_group`] for a derived group.
    pub fn module(&self) -> Module {
        Module {
            header: ModuleHeader {
                id: self.name.clone(),
                name: self.name.clone(),
                ..Default::default()
            },
            bodies: vec![Body {
                id: self.name.clone(),
                inertia: self.inertia.clone().unwrap_or_else(Inertia::zero),
                visual: Vec::new(),
                collision: Vec::new(),
                connectors: self
                    .ports
                    .iter()
                    .enumerate()
                    .map(|(i, p)| Connector::from_port(&(i + 1).to_string(), p, self.orientations))
                    .collect(),
            }],
            joints: Vec::new(),
        }
    }
}

impl JointType {
    /// The joint as an instance of the one module model: two bodies, `proximal` and
    /// `distal`, one joint of this kind about `z` between them, and one connector on
    /// each, facing away along `−z` and `+z`; at position 0 the connectors are the
    /// joint's [`JointType::length`] apart (JointLength, Section 2.3).
    pub fn module(&self) -> Module {
        let flip = crate::module::mating_flip();
        let body = |id: &str, connector: Connector| Body {
            id: id.into(),
            inertia: Inertia::zero(),
            visual: Vec::new(),
            collision: Vec::new(),
            connectors: vec![connector],
        };
        let connector = |id: &str, pose: Pose| Connector {
            id: id.into(),
            pose,
            mating: Mating::default(),
            turns: 0,
        };
        Module {
            header: ModuleHeader {
                id: self.name.clone(),
                name: self.name.clone(),
                ..Default::default()
            },
            bodies: vec![
                body("proximal", connector("proximal", flip)),
                body("distal", connector("distal", Pose::identity())),
            ],
            joints: vec![ModuleJoint {
                id: self.name.clone(),
                kind: self.kind,
                parent: 0,
                child: 1,
                pose_parent: Pose::identity(),
                pose_child: Pose::translation(0.0, 0.0, self.length),
                limits: self.limits.clone(),
                gear_ratio: 1.0,
                motor_inertia: 0.0,
                friction_coulomb: 0.0,
                friction_viscous: 0.0,
                passive: false,
                pitch: self.pitch,
            }],
        }
    }
}

fn validate_ports(
    link: &str,
    ports: Vec<Port>,
    location: &Location,
    port_locations: &[Location],
) -> Result<Vec<Port>, CatalogError> {
    let loc = |i: usize| port_locations.get(i).unwrap_or(location).clone();
    let mut out: Vec<Port> = Vec::with_capacity(ports.len());
    for (i, p) in ports.into_iter().enumerate() {
        let err = |problem: String| CatalogError::Port {
            location: loc(i),
            link: link.to_string(),
            port: i + 1,
            problem,
        };
        let finite = |v: &Vector3<f64>| v.iter().all(|x| x.is_finite());
        if !finite(&p.position) || !finite(&p.normal) || p.key.as_ref().is_some_and(|k| !finite(k))
        {
            return Err(err("a coordinate is not a finite number".into()));
        }
        if let Some(x) = p.position.iter().find(|x| x.abs() > MAX_LENGTH) {
            return Err(err(format!(
                "position {:?}: coordinate {x} is farther than {MAX_LENGTH:e} (MAX_LENGTH) from the module centre",
                p.position.as_slice()
            )));
        }
        let normal = unit(&p.normal).map_err(|l| {
            err(format!(
                "normal {:?} has length {l:.6}; give a unit vector (lengths within {} of 1 are normalised)",
                p.normal.as_slice(),
                tolerance::UNIT_LENGTH
            ))
        })?;
        let key = match p.key {
            None => None,
            Some(k) => {
                let k = unit(&k).map_err(|l| {
                    err(format!(
                        "key {:?} has length {l:.6}; give a unit vector",
                        k.as_slice()
                    ))
                })?;
                let dot = k.dot(&normal);
                if dot.abs() > tolerance::PERPENDICULAR {
                    return Err(err(format!(
                        "key {:?} is not perpendicular to the normal {:?} (cosine {dot:.6})",
                        k.as_slice(),
                        normal.as_slice()
                    )));
                }
                Some(k)
            }
        };
        // relative to the two ports' own distance from the centre: one far port
        // must not make two near ones "coincident"
        for (j, q) in out.iter().enumerate() {
            let scale = 1.0f64.max(p.position.norm()).max(q.position.norm());
            let gap = (q.position - p.position).norm();
            if gap < tolerance::COINCIDENT * scale {
                let what = if (q.normal - normal).norm() < tolerance::COINCIDENT {
                    "duplicates"
                } else {
                    "is coincident with"
                };
                return Err(err(format!(
                    "{what} port {} (at {:?} and {:?}, {gap:.1e} apart, within {:.1e} of each other)",
                    j + 1,
                    p.position.as_slice(),
                    q.position.as_slice(),
                    tolerance::COINCIDENT * scale
                )));
            }
        }
        out.push(Port {
            position: p.position,
            normal,
            key,
            mating: p.mating,
        });
    }
    Ok(out)
}

/// The unit vector along `v`, or `Err(length)` when its length is not within
/// [`tolerance::UNIT_LENGTH`] of 1.
fn unit(v: &Vector3<f64>) -> Result<Vector3<f64>, f64> {
    let l = v.norm();
    if (l - 1.0).abs() <= tolerance::UNIT_LENGTH {
        Ok(v / l)
    } else {
        Err(l)
    }
}

/// A module catalog: the joint and link types available, and their dimensions.
#[derive(Clone, Debug)]
pub struct Catalog {
    /// The module dimensions (Section 2.3) the built-in shapes were made from.
    pub dimensions: Dimensions,
    /// Joint types, in file order.
    pub joints: Vec<JointType>,
    /// Link types, in file order.
    pub links: Vec<LinkType>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCatalog {
    #[serde(default)]
    dimensions: RawDimensions,
    #[serde(default)]
    joint: Vec<Spanned<RawJoint>>,
    #[serde(default)]
    link: Vec<Spanned<RawLink>>,
}

/// `[dimensions]` as written: each field with where it is, for messages.
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawDimensions {
    joint_length: Option<Spanned<f64>>,
    link_width: Option<Spanned<f64>>,
    port_separation: Option<Spanned<f64>>,
    link_length: Option<Spanned<f64>>,
    link_height: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawJoint {
    name: String,
    kind: JointKind,
    length: Option<Spanned<f64>>,
    pitch: Option<Spanned<f64>>,
    lower: Option<Spanned<f64>>,
    upper: Option<Spanned<f64>>,
    velocity: Option<Spanned<f64>>,
    torque: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLink {
    name: String,
    ports: Vec<Spanned<RawPort>>,
    #[serde(default)]
    orientations: Option<Spanned<usize>>,
    #[serde(default)]
    fixed: bool,
    #[serde(default)]
    generators: Option<Vec<Vec<usize>>>,
    #[serde(default)]
    base_port: Option<usize>,
    mass: Option<Spanned<f64>>,
    com: Option<Spanned<[f64; 3]>>,
    inertia: Option<Spanned<[[f64; 3]; 3]>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPort {
    position: [f64; 3],
    normal: [f64; 3],
    key: Option<[f64; 3]>,
}

/// A link's `mass`, `com` and `inertia` checked (mass finite, ≥ 0 and at most
/// [`MAX_MASS`]; centre of mass finite and within [`MAX_LENGTH`]; the tensor
/// symmetric and positive semi-definite, [`Inertia::tensor_problem`]), or `None` when
/// the link gives none of them; errors carry the field's line.
type RawInertia<'a> = (
    &'a Option<Spanned<f64>>,
    &'a Option<Spanned<[f64; 3]>>,
    &'a Option<Spanned<[[f64; 3]; 3]>>,
);

fn link_inertia(
    (mass, com, inertia): RawInertia<'_>,
    at: &impl Fn(usize) -> Location,
) -> Result<Option<Inertia>, (Location, String)> {
    let Some(mass) = mass else {
        return match (com, inertia) {
            (None, None) => Ok(None),
            (Some(c), _) => Err((
                at(c.span().start),
                "`com` without `mass`: give the link's `mass` too".into(),
            )),
            (None, Some(i)) => Err((
                at(i.span().start),
                "`inertia` without `mass`: give the link's `mass` too".into(),
            )),
        };
    };
    let m = *mass.get_ref();
    if !m.is_finite() || !(0.0..=MAX_MASS).contains(&m) {
        return Err((
            at(mass.span().start),
            format!("mass {m:?}: give a finite number ≥ 0 and at most {MAX_MASS:e} (MAX_MASS)"),
        ));
    }
    let com = match com {
        None => Vector3::zeros(),
        Some(c) => {
            let v = Vector3::from(*c.get_ref());
            if !v.iter().all(|x| x.is_finite() && x.abs() <= MAX_LENGTH) {
                return Err((
                    at(c.span().start),
                    format!(
                        "com {:?}: give finite coordinates of at most {MAX_LENGTH:e} (MAX_LENGTH)",
                        c.get_ref()
                    ),
                ));
            }
            v
        }
    };
    let inertia = match inertia {
        None => nalgebra::Matrix3::zeros(),
        Some(i) => {
            let r = i.get_ref();
            let t = nalgebra::Matrix3::from_fn(|a, b| r[a][b]);
            if let Some(problem) = Inertia::tensor_problem(&t) {
                return Err((at(i.span().start), format!("inertia: {problem}")));
            }
            t
        }
    };
    Ok(Some(Inertia {
        mass: m,
        com,
        inertia,
    }))
}

/// A joint's `lower`, `upper`, `velocity` and `torque` checked (finite; `lower ≤
/// upper`; speed and torque > 0; none on a cylindrical joint, whose two motions one
/// pair of numbers cannot limit), the absent ones unlimited; errors carry the field's
/// line.
fn joint_limits(
    j: &RawJoint,
    at: &impl Fn(usize) -> Location,
) -> Result<JointLimits, (Location, String)> {
    let mut limits = JointLimits::none();
    let fields = [
        ("lower", &j.lower),
        ("upper", &j.upper),
        ("velocity", &j.velocity),
        ("torque", &j.torque),
    ];
    for (key, v) in fields {
        let Some(v) = v else { continue };
        let x = *v.get_ref();
        let here = at(v.span().start);
        if j.kind == JointKind::Cylindrical {
            return Err((
                here,
                format!("`{key}`: a cylindrical joint takes no limits (it has two motions)"),
            ));
        }
        let positive = matches!(key, "velocity" | "torque");
        if !x.is_finite() || (positive && x <= 0.0) {
            let what = if positive {
                "a finite number > 0"
            } else {
                "a finite number"
            };
            return Err((here, format!("{key} = {x:?}: give {what}")));
        }
        match key {
            "lower" => limits.lower = x,
            "upper" => limits.upper = x,
            "velocity" => limits.velocity = x,
            _ => limits.torque = x,
        }
    }
    if limits.lower > limits.upper {
        let here = j.lower.as_ref().map_or(0, |v| v.span().start);
        return Err((
            at(here),
            format!(
                "lower = {:?} is above upper = {:?}",
                limits.lower, limits.upper
            ),
        ));
    }
    Ok(limits)
}

/// The text of the file at `path`: at most [`MAX_CATALOG_BYTES`], UTF-8 checked (the
/// readers of this crate, TOML catalogs and JSON module databases, share it).
pub fn read_capped(path: &std::path::Path) -> Result<String, String> {
    use std::io::Read;
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(MAX_CATALOG_BYTES + 1).read_to_end(&mut bytes))
        .map_err(|e| e.to_string())?;
    if bytes.len() as u64 > MAX_CATALOG_BYTES {
        return Err(format!(
            "larger than the input limit of {} MiB (MAX_CATALOG_BYTES)",
            MAX_CATALOG_BYTES >> 20
        ));
    }
    String::from_utf8(bytes).map_err(|e| {
        format!(
            "not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        )
    })
}

/// Line numbers of byte offsets, by binary search over the line starts: one pass
/// over the text, not one per item (which made 8 000 link types take seconds).
pub struct Lines {
    starts: Vec<usize>,
}

impl Lines {
    /// The line starts of `src`.
    pub fn new(src: &str) -> Self {
        let mut starts = vec![0];
        starts.extend(src.match_indices('\n').map(|(i, _)| i + 1));
        Lines { starts }
    }

    /// The 1-based line of byte `offset`.
    pub fn line_of(&self, offset: usize) -> usize {
        self.starts.partition_point(|&s| s <= offset)
    }
}

/// The most characters of one line of a parser message: the toml parser quotes
/// what it read (an unknown variant, a value), which for a one-line file of megabytes
/// can be megabytes of message.
pub const MAX_QUOTED_CHARS: usize = 160;

/// A parser message with every line longer than [`MAX_QUOTED_CHARS`] cut to its
/// head and tail around a note of how much was left out (for every TOML reader:
/// catalogs here, task files in modrob-task).
pub fn cut_message(message: &str) -> String {
    let half = MAX_QUOTED_CHARS / 2;
    message
        .lines()
        .map(|line| {
            let n = line.chars().count();
            if n <= MAX_QUOTED_CHARS {
                return line.to_string();
            }
            let head: String = line.chars().take(half).collect();
            let tail: String = line.chars().skip(n - half).collect();
            format!("{head}…[{} characters cut]…{tail}", n - 2 * half)
        })
        .collect::<Vec<_>>()
        .join("\n")
}

impl Catalog {
    /// Reads a catalog from TOML text; `file` names it in error messages. Every
    /// number is checked at the boundary (finite, in a physical range, at most
    /// [`MAX_LENGTH`]), every name against [`valid_type_name`], and the counts against
    /// [`MAX_PORTS`] and [`MAX_ORIENTATIONS`]; a message names the field, the type and
    /// the line.
    pub fn from_toml_str(src: &str, file: &str) -> Result<Self, CatalogError> {
        let lines = Lines::new(src);
        let at = |offset: usize| Location {
            file: file.to_string(),
            line: lines.line_of(offset),
        };
        let raw: RawCatalog = toml::from_str(src).map_err(|e| CatalogError::Syntax {
            location: at(e.span().map(|s| s.start).unwrap_or(0)),
            message: cut_message(e.message()),
        })?;
        let dimensions = dimensions_of(&raw.dimensions, &at)?;
        let mut names: std::collections::HashSet<String> = std::collections::HashSet::new();
        let mut joints: Vec<JointType> = Vec::new();
        for j in raw.joint {
            let location = at(j.span().start);
            let j = j.into_inner();
            let err_at = |location: &Location, problem: String| CatalogError::Joint {
                location: location.clone(),
                joint: j.name.clone(),
                problem,
            };
            let err = |problem: String| err_at(&location, problem);
            let length_at = j
                .length
                .as_ref()
                .map_or(location.clone(), |v| at(v.span().start));
            let pitch_at = j
                .pitch
                .as_ref()
                .map_or(location.clone(), |v| at(v.span().start));
            let length = j.length.as_ref().map(|v| *v.get_ref());
            let pitch = j.pitch.as_ref().map(|v| *v.get_ref());
            if !valid_type_name(&j.name) {
                return Err(err(TYPE_NAME_RULE.into()));
            }
            if !names.insert(j.name.clone()) {
                return Err(err("is defined twice".into()));
            }
            let length = length.unwrap_or(dimensions.joint_length);
            check_length(length, false).map_err(|e| err_at(&length_at, format!("length: {e}")))?;
            match (j.kind, pitch) {
                (JointKind::Helical, Some(p)) if !p.is_finite() || p.abs() > MAX_LENGTH => {
                    return Err(err_at(&pitch_at, format!(
                        "pitch {p:?} must be a finite advance per radian of at most {MAX_LENGTH:e} (MAX_LENGTH) either way"
                    )))
                }
                (JointKind::Helical, None) => {
                    return Err(err("a helical joint needs a `pitch`".into()))
                }
                (k, Some(_)) if k != JointKind::Helical => {
                    return Err(err("only helical joints have a pitch".into()))
                }
                _ => {}
            }
            let limits = joint_limits(&j, &at).map_err(|(l, p)| err_at(&l, p))?;
            joints.push(JointType {
                name: j.name,
                kind: j.kind,
                length,
                pitch,
                limits,
            });
        }
        let mut links: Vec<LinkType> = Vec::new();
        for l in raw.link {
            let location = at(l.span().start);
            let l = l.into_inner();
            if !valid_type_name(&l.name) {
                return Err(CatalogError::Link {
                    location,
                    link: l.name,
                    problem: TYPE_NAME_RULE.into(),
                });
            }
            if !names.insert(l.name.clone()) {
                return Err(CatalogError::Link {
                    location,
                    link: l.name,
                    problem: "the name is already used by another link or joint type".into(),
                });
            }
            if l.ports.len() > MAX_PORTS {
                return Err(CatalogError::Link {
                    location,
                    link: l.name,
                    problem: format!(
                        "has {} ports; a link type may have at most {MAX_PORTS} (MAX_PORTS)",
                        l.ports.len()
                    ),
                });
            }
            let port_locations: Vec<Location> =
                l.ports.iter().map(|p| at(p.span().start)).collect();
            let ports: Vec<Port> = l
                .ports
                .into_iter()
                .map(|p| {
                    let p = p.into_inner();
                    Port {
                        position: Vector3::from(p.position),
                        normal: Vector3::from(p.normal),
                        key: p.key.map(Vector3::from),
                        mating: Mating::default(),
                    }
                })
                .collect();
            let orientations = l.orientations.as_ref().map_or(1, |v| *v.get_ref());
            if let Some(v) = &l.orientations {
                if orientations == 0 || orientations > MAX_ORIENTATIONS {
                    return Err(CatalogError::Link {
                        location: at(v.span().start),
                        link: l.name,
                        problem: format!(
                            "orientations = {orientations}: give 1 to {MAX_ORIENTATIONS} (MAX_ORIENTATIONS) keyed orientations per port"
                        ),
                    });
                }
            }
            let inertia = link_inertia((&l.mass, &l.com, &l.inertia), &at).map_err(
                |(location, problem)| CatalogError::Link {
                    location,
                    link: l.name.clone(),
                    problem,
                },
            )?;
            let symmetry = match (l.fixed, l.generators) {
                (true, Some(_)) => {
                    return Err(CatalogError::Link {
                        location,
                        link: l.name,
                        problem: "`fixed` and `generators` exclude each other".into(),
                    })
                }
                (true, None) => SymmetrySource::Fixed,
                (false, None) => SymmetrySource::Derived,
                (false, Some(gens)) => SymmetrySource::Declared(
                    gens.iter()
                        .enumerate()
                        .map(|(i, g)| {
                            let bad = |problem: String| CatalogError::Link {
                                location: location.clone(),
                                link: l.name.clone(),
                                problem,
                            };
                            if g.len() != ports.len() {
                                return Err(bad(format!(
                                    "generator {} lists {} images; the link has {} ports (give the 1-based image of every port)",
                                    i + 1,
                                    g.len(),
                                    ports.len()
                                )));
                            }
                            Perm::from_one_based(g)
                                .map_err(|e| bad(format!("generator {}: {e}", i + 1)))
                        })
                        .collect::<Result<_, _>>()?,
                ),
            };
            let link = LinkType::new(
                &l.name,
                ports,
                orientations,
                symmetry,
                &location,
                &port_locations,
            )?;
            let link = match l.base_port {
                None => Ok(link),
                Some(0) => Err("`base_port = 0`: ports are numbered from 1".to_string()),
                Some(p) => link.with_base_port(p - 1),
            }
            .map_err(|problem| CatalogError::Link {
                location: location.clone(),
                link: l.name.clone(),
                problem,
            })?;
            let mut link = link;
            link.inertia = inertia;
            links.push(link);
        }
        Ok(Catalog {
            dimensions,
            joints,
            links,
        })
    }

    /// Reads a catalog file, refusing files over [`MAX_CATALOG_BYTES`] without
    /// reading past the cap.
    pub fn from_file(path: &std::path::Path) -> Result<Self, CatalogError> {
        let file = path.display().to_string();
        let src = read_capped(path).map_err(|message| CatalogError::Io {
            file: file.clone(),
            message,
        })?;
        Self::from_toml_str(&src, &file)
    }

    /// The built-in thesis catalog, built from [`Dimensions::thesis`]; see
    /// [`Catalog::thesis_with`].
    pub fn thesis() -> Self {
        Self::thesis_with(&Dimensions::thesis())
    }

    /// The thesis' modules for given dimensions:
    ///
    /// - joints `R`, `P`, `H` (pitch 0.1 per radian, a modrob choice: the thesis gives
    ///   none), `C` and `Rl`, each of length JointLength;
    /// - the square prism `L` (Fig. 2.2, numbered as Tables 3.1 and 5.1): ports 1/2 on
    ///   +x, 3/4 on +y, 5/6 on −x, 7/8 on −y, odd ports at z = +PortSeparation/2, even at
    ///   −PortSeparation/2, 9 on the +z end face, 10 on the −z end face;
    /// - the cube `B` (Table 5.2): ports on +x, +y, −x, −y, +z, −z;
    /// - the fixed base `FB`: a cube that cannot rotate (trivial group).
    ///
    /// Keys: +z on side faces, +x on the ±z faces; four keyed orientations per port
    /// (Fig. 4.4).
    pub fn thesis_with(d: &Dimensions) -> Self {
        let joint = |name: &str, kind, pitch| JointType {
            name: name.into(),
            kind,
            length: d.joint_length,
            pitch,
            limits: JointLimits::none(),
        };
        let joints = vec![
            joint("R", JointKind::Revolute, None),
            joint("P", JointKind::Prismatic, None),
            joint("H", JointKind::Helical, Some(0.1)),
            joint("C", JointKind::Cylindrical, None),
            joint("Rl", JointKind::LimitedRevolute, None),
        ];
        let (x, y, z) = (Vector3::x(), Vector3::y(), Vector3::z());
        let port = |position: Vector3<f64>, normal: Vector3<f64>, key: Vector3<f64>| Port {
            position,
            normal,
            key: Some(key),
            mating: Mating::default(),
        };
        let (w, s, len) = (
            d.link_width / 2.0,
            d.port_separation / 2.0,
            d.link_length / 2.0,
        );
        let mut prism = Vec::new();
        for n in [x, y, -x, -y] {
            prism.push(port(n * w + z * s, n, z));
            prism.push(port(n * w - z * s, n, z));
        }
        prism.push(port(z * len, z, x));
        prism.push(port(-z * len, -z, x));
        let h = d.link_height / 2.0;
        let cube: Vec<Port> = [x, y, -x, -y, z, -z]
            .into_iter()
            .map(|n| port(n * h, n, if n.z.abs() > 0.5 { x } else { z }))
            .collect();
        let here = Location {
            file: "<built-in thesis catalog>".into(),
            line: 0,
        };
        let link = |name: &str, ports: Vec<Port>, symmetry| {
            LinkType::new(name, ports, 4, symmetry, &here, &[])
                .expect("the built-in thesis catalog is valid")
        };
        Catalog {
            dimensions: d.clone(),
            joints,
            links: vec![
                link("L", prism, SymmetrySource::Derived),
                link("B", cube.clone(), SymmetrySource::Derived),
                link("FB", cube, SymmetrySource::Fixed)
                    .with_base_port(4)
                    .expect("the built-in base has a port 5"),
            ],
        }
    }

    /// The link type called `name`.
    pub fn link(&self, name: &str) -> Result<&LinkType, CatalogError> {
        self.links
            .iter()
            .find(|l| l.name == name)
            .ok_or_else(|| CatalogError::UnknownLink {
                name: name.to_string(),
                known: self.links.iter().map(|l| l.name.clone()).collect(),
            })
    }

    /// The joint type called `name`.
    pub fn joint(&self, name: &str) -> Result<&JointType, CatalogError> {
        self.joints
            .iter()
            .find(|j| j.name == name)
            .ok_or_else(|| CatalogError::UnknownJoint {
                name: name.to_string(),
                known: self.joints.iter().map(|j| j.name.clone()).collect(),
            })
    }

    /// The catalog in its TOML form; [`Catalog::from_toml_str`] reads it back to an
    /// equal catalog.
    pub fn to_toml(&self) -> String {
        let f = |v: &Vector3<f64>| format!("[{}, {}, {}]", num(v.x), num(v.y), num(v.z));
        let d = &self.dimensions;
        let mut s = String::new();
        let _ = writeln!(s, "[dimensions]");
        let _ = writeln!(s, "joint_length = {}", num(d.joint_length));
        let _ = writeln!(s, "link_width = {}", num(d.link_width));
        let _ = writeln!(s, "port_separation = {}", num(d.port_separation));
        let _ = writeln!(s, "link_length = {}", num(d.link_length));
        let _ = writeln!(s, "link_height = {}", num(d.link_height));
        for j in &self.joints {
            let _ = writeln!(
                s,
                "\n[[joint]]\nname = \"{}\"\nkind = \"{}\"\nlength = {}",
                j.name,
                j.kind.as_str(),
                num(j.length)
            );
            if let Some(p) = j.pitch {
                let _ = writeln!(s, "pitch = {}", num(p));
            }
            let lim = &j.limits;
            for (key, x) in [
                ("lower", lim.lower),
                ("upper", lim.upper),
                ("velocity", lim.velocity),
                ("torque", lim.torque),
            ] {
                if x.is_finite() {
                    let _ = writeln!(s, "{key} = {}", num(x));
                }
            }
        }
        for l in &self.links {
            let _ = writeln!(s, "\n[[link]]\nname = \"{}\"", l.name);
            if l.orientations != 1 {
                let _ = writeln!(s, "orientations = {}", l.orientations);
            }
            if let Some(p) = l.base_port {
                let _ = writeln!(s, "base_port = {}", p + 1);
            }
            if let Some(i) = &l.inertia {
                let rows: Vec<String> = i.inertia.row_iter().map(|r| f(&r.transpose())).collect();
                let _ = writeln!(
                    s,
                    "mass = {}\ncom = {}\ninertia = [{}]",
                    num(i.mass),
                    f(&i.com),
                    rows.join(", ")
                );
            }
            match &l.symmetry {
                SymmetrySource::Derived => {}
                SymmetrySource::Fixed => {
                    let _ = writeln!(s, "fixed = true");
                }
                SymmetrySource::Declared(g) => {
                    let gens: Vec<String> =
                        g.iter().map(|p| format!("{:?}", p.one_based())).collect();
                    let _ = writeln!(s, "generators = [{}]", gens.join(", "));
                }
            }
            let _ = writeln!(s, "ports = [");
            for (i, p) in l.ports.iter().enumerate() {
                let key = p
                    .key
                    .as_ref()
                    .map(|k| format!(", key = {}", f(k)))
                    .unwrap_or_default();
                let _ = writeln!(
                    s,
                    "  {{ position = {}, normal = {}{key} }},  # port {}",
                    f(&p.position),
                    f(&p.normal),
                    i + 1
                );
            }
            let _ = writeln!(s, "]");
        }
        s
    }
}

/// A float as TOML writes it (always with a decimal point; `-0` as `0.0`).
fn num(x: f64) -> String {
    let x = if x == 0.0 { 0.0 } else { x };
    let s = format!("{x:?}");
    if s.contains('.') || s.contains('e') {
        s
    } else {
        format!("{s}.0")
    }
}
