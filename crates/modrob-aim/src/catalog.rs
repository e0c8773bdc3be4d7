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
//!
//! [[link]]
//! name = "HEX"
//! # orientations = 4       # keyed orientations per port (ORIENT, 4.1.3); default 1
//! # fixed = true           # a base that cannot rotate: trivial rotation group
//! # generators = [[2, 1]]  # declare the group (1-based images) instead of deriving it
//! # base_port = 5          # a fixed base: the port robots stand on by default
//! ports = [                # port 1, 2, ... in this order
//!   { position = [1.0, 0.0, 1.5], normal = [1.0, 0.0, 0.0] },
//!   { position = [1.0, 0.0, -1.5], normal = [1.0, 0.0, 0.0], key = [0.0, 0.0, 1.0] },
//! ]
//! ```

use crate::error::{CatalogError, Location};
use crate::symmetry::RotationGroup;
use crate::tolerance;
use modrob_groups::Perm;
use nalgebra::Vector3;
use serde::Deserialize;
use std::fmt::Write as _;
use toml::Spanned;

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
        if orientations == 0 {
            return Err(link_err("orientations must be at least 1".into()));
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
}

fn validate_ports(
    link: &str,
    ports: Vec<Port>,
    location: &Location,
    port_locations: &[Location],
) -> Result<Vec<Port>, CatalogError> {
    let loc = |i: usize| port_locations.get(i).unwrap_or(location).clone();
    let scale = ports
        .iter()
        .map(|p| p.position.norm())
        .fold(1.0f64, f64::max);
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
        for (j, q) in out.iter().enumerate() {
            if (q.position - p.position).norm() < tolerance::COINCIDENT * scale {
                let what = if (q.normal - normal).norm() < tolerance::COINCIDENT {
                    "duplicates"
                } else {
                    "is coincident with"
                };
                return Err(err(format!(
                    "{what} port {} (both at {:?})",
                    j + 1,
                    p.position.as_slice()
                )));
            }
        }
        out.push(Port {
            position: p.position,
            normal,
            key,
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
    dimensions: Dimensions,
    #[serde(default)]
    joint: Vec<Spanned<RawJoint>>,
    #[serde(default)]
    link: Vec<Spanned<RawLink>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawJoint {
    name: String,
    kind: JointKind,
    length: Option<f64>,
    pitch: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLink {
    name: String,
    ports: Vec<Spanned<RawPort>>,
    #[serde(default)]
    orientations: Option<usize>,
    #[serde(default)]
    fixed: bool,
    #[serde(default)]
    generators: Option<Vec<Vec<usize>>>,
    #[serde(default)]
    base_port: Option<usize>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPort {
    position: [f64; 3],
    normal: [f64; 3],
    key: Option<[f64; 3]>,
}

fn line_of(src: &str, offset: usize) -> usize {
    src.as_bytes()[..offset.min(src.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

impl Catalog {
    /// Reads a catalog from TOML text; `file` names it in error messages.
    pub fn from_toml_str(src: &str, file: &str) -> Result<Self, CatalogError> {
        let at = |offset: usize| Location {
            file: file.to_string(),
            line: line_of(src, offset),
        };
        let raw: RawCatalog = toml::from_str(src).map_err(|e| CatalogError::Syntax {
            location: at(e.span().map(|s| s.start).unwrap_or(0)),
            message: e.message().to_string(),
        })?;
        let mut joints: Vec<JointType> = Vec::new();
        for j in raw.joint {
            let location = at(j.span().start);
            let j = j.into_inner();
            let err = |problem: String| CatalogError::Joint {
                location: location.clone(),
                joint: j.name.clone(),
                problem,
            };
            if j.name.is_empty() || j.name.contains(char::is_whitespace) || j.name == "0" {
                return Err(err(
                    "a name must be non-empty, not `0`, with no spaces".into()
                ));
            }
            if joints.iter().any(|k| k.name == j.name) {
                return Err(err("is defined twice".into()));
            }
            let length = j.length.unwrap_or(raw.dimensions.joint_length);
            if !length.is_finite() || length < 0.0 {
                return Err(err(format!("length {length} must be a finite number ≥ 0")));
            }
            match (j.kind, j.pitch) {
                (JointKind::Helical, Some(p)) if !p.is_finite() => {
                    return Err(err("pitch must be finite".into()))
                }
                (JointKind::Helical, None) => {
                    return Err(err("a helical joint needs a `pitch`".into()))
                }
                (k, Some(_)) if k != JointKind::Helical => {
                    return Err(err("only helical joints have a pitch".into()))
                }
                _ => {}
            }
            joints.push(JointType {
                name: j.name,
                kind: j.kind,
                length,
                pitch: j.pitch,
            });
        }
        let mut links: Vec<LinkType> = Vec::new();
        for l in raw.link {
            let location = at(l.span().start);
            let l = l.into_inner();
            if l.name.is_empty() || l.name.contains(char::is_whitespace) || l.name == "0" {
                return Err(CatalogError::Link {
                    location,
                    link: l.name,
                    problem: "a name must be non-empty, not `0`, with no spaces".into(),
                });
            }
            if links.iter().any(|k| k.name == l.name) || joints.iter().any(|k| k.name == l.name) {
                return Err(CatalogError::Link {
                    location,
                    link: l.name,
                    problem: "the name is already used by another link or joint type".into(),
                });
            }
            let port_locations: Vec<Location> =
                l.ports.iter().map(|p| at(p.span().start)).collect();
            let ports = l
                .ports
                .into_iter()
                .map(|p| {
                    let p = p.into_inner();
                    Port {
                        position: Vector3::from(p.position),
                        normal: Vector3::from(p.normal),
                        key: p.key.map(Vector3::from),
                    }
                })
                .collect();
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
                            Perm::from_one_based(g).map_err(|e| CatalogError::Link {
                                location: location.clone(),
                                link: l.name.clone(),
                                problem: format!("generator {}: {e}", i + 1),
                            })
                        })
                        .collect::<Result<_, _>>()?,
                ),
            };
            let link = LinkType::new(
                &l.name,
                ports,
                l.orientations.unwrap_or(1),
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
            links.push(link);
        }
        Ok(Catalog {
            dimensions: raw.dimensions,
            joints,
            links,
        })
    }

    /// Reads a catalog file.
    pub fn from_file(path: &std::path::Path) -> Result<Self, CatalogError> {
        let src = std::fs::read_to_string(path).map_err(|e| CatalogError::Io {
            file: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::from_toml_str(&src, &path.display().to_string())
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
        }
        for l in &self.links {
            let _ = writeln!(s, "\n[[link]]\nname = \"{}\"", l.name);
            if l.orientations != 1 {
                let _ = writeln!(s, "orientations = {}", l.orientations);
            }
            if let Some(p) = l.base_port {
                let _ = writeln!(s, "base_port = {}", p + 1);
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
