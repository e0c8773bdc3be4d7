//! Convex solids: the shapes of link and joint modules (Section 2.3).
//!
//! A link module is the box bounding its port centres
//! ([`LinkType::port_half_extents`], the shape the URDF export uses too) cut by the
//! plane of every port face, so that the thesis' prism and cube come out as their
//! LinkWidth × LinkWidth × LinkLength and LinkHeight³ boxes and a user's hexagonal
//! prism as a hexagonal prism. Along an axis where no port face bounds the box, it
//! is widened by the joint radius so that ports do not sit on an edge. A joint
//! module is a cylinder (a prism over a regular polygon) along its axis from one
//! port centre to the other.
//!
//! This is the one derivation of an AIM robot's body shapes: modrob-draw paints
//! these solids, [`crate::collision`] checks them (a link as its box when no port
//! face cuts it, else as the convex hull of the solid; a joint as an exact cylinder
//! between the same two port centres, [`JointEnds`]), and the URDF export writes
//! the same boxes and cylinders as collision geometry.

use crate::error::KinematicsError;
use crate::model::Model;
use crate::se3::Pose;
use crate::tolerance;
use modrob_aim::{Catalog, LinkType};
use nalgebra::{Point3, Vector3};

/// A joint module's radius as a fraction of the smaller of LinkWidth and
/// LinkHeight (Section 2.3 gives joints a length but no radius): the drawings'
/// default and the collision checks' radius.
pub const JOINT_RADIUS: f64 = 0.35;

/// The joint radius of `catalog`'s modules at the fraction `fraction` (default
/// [`JOINT_RADIUS`]) of the smaller of LinkWidth and LinkHeight.
pub fn joint_radius(catalog: &Catalog, fraction: f64) -> f64 {
    let d = &catalog.dimensions;
    fraction * d.link_width.min(d.link_height).max(f64::MIN_POSITIVE)
}

/// Where joint `joint` (0-based) of an AIM sits: the centre and outward normal of
/// its port on the predecessor (in the predecessor's frame, with the port's key)
/// and the centre of its port on the successor (in the successor's frame). Both
/// centres lie on the joint axis in every posture, so the joint module is the
/// cylinder from the first along the normal to the second ([`JointEnds::span`]).
#[derive(Clone, Debug, PartialEq)]
pub struct JointEnds {
    /// 0-based joint (AIM column).
    pub joint: usize,
    /// 0-based predecessor link and port.
    pub predecessor: (usize, usize),
    /// 0-based successor link and port.
    pub successor: (usize, usize),
    /// The predecessor port's centre, in its link's frame.
    pub from: Vector3<f64>,
    /// The predecessor port's outward unit normal, in its link's frame.
    pub axis: Vector3<f64>,
    /// The predecessor port's key (or `z` for a keyless port), in its link's frame.
    pub key: Vector3<f64>,
    /// The successor port's centre, in its link's frame.
    pub to: Vector3<f64>,
}

/// A joint module in a posture, in the base frame: from `from` along the unit
/// `axis` for `length`, `key` fixing the cylinder's seam.
#[derive(Clone, Debug, PartialEq)]
pub struct JointSpan {
    /// The predecessor port's centre.
    pub from: Vector3<f64>,
    /// The predecessor port's outward normal (the joint axis).
    pub axis: Vector3<f64>,
    /// The predecessor port's key.
    pub key: Vector3<f64>,
    /// The distance along `axis` to the successor port's centre (JointLength for
    /// a rotary joint; it varies with a prismatic one).
    pub length: f64,
}

impl JointEnds {
    /// The ends of every joint of `model` (built over `catalog`), in AIM column
    /// order.
    pub fn of(model: &Model, catalog: &Catalog) -> Result<Vec<JointEnds>, KinematicsError> {
        let mut out = Vec::with_capacity(model.joint_count());
        for j in 0..model.joint_count() {
            let dyad = model.dyad_of_joint(j);
            let port = |link: usize, port: usize| {
                let lt = catalog.link(&model.link_types()[link])?;
                lt.ports.get(port).cloned().ok_or(KinematicsError::Joint {
                    joint: j + 1,
                    problem: format!("link v{} has no port {}", link + 1, port + 1),
                })
            };
            let p = port(dyad.predecessor, dyad.ports.0)?;
            let s = port(dyad.successor, dyad.ports.1)?;
            out.push(JointEnds {
                joint: j,
                predecessor: (dyad.predecessor, dyad.ports.0),
                successor: (dyad.successor, dyad.ports.1),
                from: p.position,
                axis: p.normal,
                key: p.key.unwrap_or_else(Vector3::z),
                to: s.position,
            });
        }
        Ok(out)
    }

    /// The joint's length in the zero posture (JointLength for the thesis' joints):
    /// the distance from its predecessor port's centre along the axis to its
    /// successor port's centre at `T_ij(0)`.
    pub fn zero_length(&self, model: &Model) -> f64 {
        let d = model.dyad_of_joint(self.joint);
        let to = (d.initial * Point3::from(self.to)).coords;
        (to - self.from).dot(&self.axis)
    }

    /// The joint in the posture whose link poses are `poses` (base frame).
    pub fn span(&self, poses: &[Pose]) -> JointSpan {
        let (gp, gs) = (&poses[self.predecessor.0], &poses[self.successor.0]);
        let from = (gp * Point3::from(self.from)).coords;
        let axis = gp.rotation * self.axis;
        let to = (gs * Point3::from(self.to)).coords;
        JointSpan {
            from,
            axis,
            key: gp.rotation * self.key,
            length: (to - from).dot(&axis),
        }
    }
}

/// A planar convex face: its corners in order (counter-clockwise seen from outside)
/// and its outward unit normal.
#[derive(Clone, Debug, PartialEq)]
pub struct Face {
    /// Corners, counter-clockwise seen from outside.
    pub vertices: Vec<Vector3<f64>>,
    /// Outward unit normal.
    pub normal: Vector3<f64>,
}

impl Face {
    /// The offset `d` of the face's plane `n·x = d`.
    pub fn offset(&self) -> f64 {
        self.vertices.first().map_or(0.0, |v| self.normal.dot(v))
    }

    /// The mean of the corners.
    pub fn centroid(&self) -> Vector3<f64> {
        let n = self.vertices.len().max(1) as f64;
        self.vertices.iter().sum::<Vector3<f64>>() / n
    }
}

/// A convex polyhedron as its faces.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Solid {
    /// The faces, outward normals.
    pub faces: Vec<Face>,
}

impl Solid {
    /// The box `[-h, h]` on every axis.
    pub fn cuboid(h: &Vector3<f64>) -> Solid {
        let c = |sx: f64, sy: f64, sz: f64| Vector3::new(sx * h.x, sy * h.y, sz * h.z);
        let quad = |n: Vector3<f64>, v: [Vector3<f64>; 4]| Face {
            vertices: v.to_vec(),
            normal: n,
        };
        Solid {
            faces: vec![
                quad(
                    Vector3::x(),
                    [
                        c(1., -1., -1.),
                        c(1., 1., -1.),
                        c(1., 1., 1.),
                        c(1., -1., 1.),
                    ],
                ),
                quad(
                    -Vector3::x(),
                    [
                        c(-1., -1., -1.),
                        c(-1., -1., 1.),
                        c(-1., 1., 1.),
                        c(-1., 1., -1.),
                    ],
                ),
                quad(
                    Vector3::y(),
                    [
                        c(-1., 1., -1.),
                        c(-1., 1., 1.),
                        c(1., 1., 1.),
                        c(1., 1., -1.),
                    ],
                ),
                quad(
                    -Vector3::y(),
                    [
                        c(-1., -1., -1.),
                        c(1., -1., -1.),
                        c(1., -1., 1.),
                        c(-1., -1., 1.),
                    ],
                ),
                quad(
                    Vector3::z(),
                    [
                        c(-1., -1., 1.),
                        c(1., -1., 1.),
                        c(1., 1., 1.),
                        c(-1., 1., 1.),
                    ],
                ),
                quad(
                    -Vector3::z(),
                    [
                        c(-1., -1., -1.),
                        c(-1., 1., -1.),
                        c(1., 1., -1.),
                        c(1., -1., -1.),
                    ],
                ),
            ],
        }
    }

    /// The part of the solid with `normal·x ≤ offset` (`normal` unit). A plane that
    /// does not cut the solid leaves it as it is.
    pub fn clipped(&self, normal: &Vector3<f64>, offset: f64) -> Solid {
        let s = |v: &Vector3<f64>| normal.dot(v) - offset;
        if self
            .faces
            .iter()
            .flat_map(|f| &f.vertices)
            .all(|v| s(v) <= tolerance::SOLID_CLIP)
        {
            return self.clone();
        }
        let mut faces = Vec::with_capacity(self.faces.len() + 1);
        let mut on_plane: Vec<Vector3<f64>> = Vec::new();
        for f in &self.faces {
            let n = f.vertices.len();
            let mut out = Vec::with_capacity(n + 1);
            for k in 0..n {
                let (a, b) = (f.vertices[k], f.vertices[(k + 1) % n]);
                let (sa, sb) = (s(&a), s(&b));
                if sa <= tolerance::SOLID_CLIP {
                    out.push(a);
                    if sa.abs() <= tolerance::SOLID_CLIP {
                        on_plane.push(a);
                    }
                }
                if (sa < -tolerance::SOLID_CLIP && sb > tolerance::SOLID_CLIP)
                    || (sa > tolerance::SOLID_CLIP && sb < -tolerance::SOLID_CLIP)
                {
                    let p = a + (b - a) * (sa / (sa - sb));
                    out.push(p);
                    on_plane.push(p);
                }
            }
            if out.len() >= 3 {
                faces.push(Face {
                    vertices: out,
                    normal: f.normal,
                });
            }
        }
        if let Some(cap) = convex_polygon(on_plane, normal) {
            faces.push(cap);
        }
        Solid { faces }
    }

    /// The solid moved by `pose`.
    pub fn transformed(&self, pose: &Pose) -> Solid {
        Solid {
            faces: self
                .faces
                .iter()
                .map(|f| Face {
                    vertices: f
                        .vertices
                        .iter()
                        .map(|v| (pose * Point3::from(*v)).coords)
                        .collect(),
                    normal: pose.rotation * f.normal,
                })
                .collect(),
        }
    }

    /// Every corner, once per face it belongs to.
    pub fn vertices(&self) -> impl Iterator<Item = &Vector3<f64>> {
        self.faces.iter().flat_map(|f| f.vertices.iter())
    }

    /// The mean of the face centroids.
    pub fn centroid(&self) -> Vector3<f64> {
        let n = self.faces.len().max(1) as f64;
        self.faces.iter().map(Face::centroid).sum::<Vector3<f64>>() / n
    }
}

/// The points (all on the plane with unit normal `normal`) as a convex polygon,
/// counter-clockwise about `normal`; `None` when they span no area.
fn convex_polygon(mut points: Vec<Vector3<f64>>, normal: &Vector3<f64>) -> Option<Face> {
    let mut unique: Vec<Vector3<f64>> = Vec::with_capacity(points.len());
    for p in points.drain(..) {
        if unique
            .iter()
            .all(|q| (q - p).norm() > tolerance::SOLID_CLIP * 1e3)
        {
            unique.push(p);
        }
    }
    if unique.len() < 3 {
        return None;
    }
    let c = unique.iter().sum::<Vector3<f64>>() / unique.len() as f64;
    let u = (unique[0] - c).normalize();
    let v = normal.cross(&u);
    unique.sort_by(|a, b| {
        let (da, db) = (a - c, b - c);
        da.dot(&v)
            .atan2(da.dot(&u))
            .total_cmp(&db.dot(&v).atan2(db.dot(&u)))
    });
    Some(Face {
        vertices: unique,
        normal: *normal,
    })
}

/// The solid of link type `link` in its module frame: the box of its port centres,
/// widened by `pad` along axes no port face bounds, cut by every port face's plane.
///
/// ```
/// use modrob_aim::Catalog;
/// use modrob_kinematics::solid::link_solid;
/// // The thesis prism L: a 1 × 1 × 4 box (LinkWidth, LinkLength of Section 2.3).
/// let prism = link_solid(Catalog::thesis().link("L").unwrap(), 0.35);
/// assert_eq!(prism.faces.len(), 6);
/// let zmax = prism.vertices().map(|v| v.z).fold(f64::MIN, f64::max);
/// assert!((zmax - 2.0).abs() < 1e-12);
/// ```
pub fn link_solid(link: &LinkType, pad: f64) -> Solid {
    let mut solid = Solid::cuboid(&link_half_extents(link, pad));
    for p in &link.ports {
        solid = solid.clipped(&p.normal, p.normal.dot(&p.position));
    }
    solid
}

/// Half the sides of the box [`link_solid`] cuts: [`LinkType::port_half_extents`]
/// widened by `pad` along every axis that no pair of opposite port faces bounds (and
/// at least `pad`). For the thesis modules this is their box.
pub fn link_half_extents(link: &LinkType, pad: f64) -> Vector3<f64> {
    let mut h = link.port_half_extents();
    for axis in 0..3 {
        let bounded = |sign: f64| {
            link.ports.iter().any(|p| {
                sign * p.normal[axis] > 1.0 - tolerance::SOLID_SEPARATION
                    && (sign * p.position[axis] - h[axis]).abs() <= tolerance::SOLID_SEPARATION
            })
        };
        if !(bounded(1.0) && bounded(-1.0)) {
            h[axis] += pad;
        }
        h[axis] = h[axis].max(pad);
    }
    h
}

/// A cylinder of radius `radius` with `sides` flat sides, its axis from `from`
/// along the unit vector `axis` for `length` (at least
/// [`tolerance::MIN_JOINT_LENGTH`]). `reference` (not parallel to `axis`) fixes where
/// the first side starts.
pub fn cylinder(
    from: &Vector3<f64>,
    axis: &Vector3<f64>,
    length: f64,
    radius: f64,
    sides: usize,
    reference: &Vector3<f64>,
) -> Solid {
    let sides = sides.max(3);
    let length = length.max(tolerance::MIN_JOINT_LENGTH);
    let mut u = reference - axis * axis.dot(reference);
    if u.norm() < tolerance::SOLID_SEPARATION {
        u = if axis.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        u -= axis * axis.dot(&u);
    }
    let u = u.normalize();
    let v = axis.cross(&u);
    let to = from + axis * length;
    let ring = |c: &Vector3<f64>| -> Vec<Vector3<f64>> {
        (0..sides)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / sides as f64;
                c + (u * t.cos() + v * t.sin()) * radius
            })
            .collect()
    };
    let (a, b) = (ring(from), ring(&to));
    let mut faces = Vec::with_capacity(sides + 2);
    for k in 0..sides {
        let k1 = (k + 1) % sides;
        let t = std::f64::consts::TAU * (k as f64 + 0.5) / sides as f64;
        faces.push(Face {
            vertices: vec![a[k], a[k1], b[k1], b[k]],
            normal: u * t.cos() + v * t.sin(),
        });
    }
    faces.push(Face {
        vertices: b.clone(),
        normal: *axis,
    });
    faces.push(Face {
        vertices: a.into_iter().rev().collect(),
        normal: -axis,
    });
    Solid { faces }
}

/// A sphere of radius `radius` about the origin as a convex polyhedron: `bands`
/// bands of latitude (at least 2) of `sides` faces each (at least 3), triangles
/// at the poles and quadrilaterals between, every corner on the sphere.
pub fn sphere(radius: f64, bands: usize, sides: usize) -> Solid {
    let (bands, sides) = (bands.max(2), sides.max(3));
    let corner = |band: usize, side: usize| {
        let polar = std::f64::consts::PI * band as f64 / bands as f64;
        let azimuth = std::f64::consts::TAU * side as f64 / sides as f64;
        Vector3::new(
            polar.sin() * azimuth.cos(),
            polar.sin() * azimuth.sin(),
            polar.cos(),
        ) * radius
    };
    let mut faces = Vec::with_capacity(bands * sides);
    for b in 0..bands {
        for k in 0..sides {
            let k1 = (k + 1) % sides;
            // counter-clockwise seen from outside: down the meridian, then east
            let mut vertices = vec![
                corner(b, k),
                corner(b + 1, k),
                corner(b + 1, k1),
                corner(b, k1),
            ];
            if b == 0 {
                vertices.remove(3);
            } else if b + 1 == bands {
                vertices.remove(2);
            }
            let c = vertices.iter().sum::<Vector3<f64>>() / vertices.len() as f64;
            let n = (vertices[1] - vertices[0])
                .cross(&(vertices[2] - vertices[0]))
                .try_normalize(0.0)
                .unwrap_or_else(|| c.normalize());
            faces.push(Face {
                vertices,
                normal: n,
            });
        }
    }
    Solid { faces }
}

#[cfg(test)]
mod tests {
    use super::*;
    use modrob_aim::Catalog;

    #[test]
    fn thesis_cube_and_prism_are_their_boxes() {
        let c = Catalog::thesis();
        for (name, h) in [("L", [0.5, 0.5, 2.0]), ("B", [0.5, 0.5, 0.5])] {
            let s = link_solid(c.link(name).unwrap(), 0.35);
            assert_eq!(s.faces.len(), 6, "{name}");
            for k in 0..3 {
                let max = s.vertices().map(|v| v[k]).fold(f64::MIN, f64::max);
                assert!((max - h[k]).abs() < 1e-12, "{name} axis {k}: {max}");
            }
        }
    }

    #[test]
    fn a_hexagonal_prism_is_hexagonal() {
        let mut src = String::from("[[link]]\nname = \"HEX\"\nports = [\n");
        for k in 0..6 {
            let t = std::f64::consts::TAU * k as f64 / 6.0;
            for z in [1.0, -1.0] {
                src += &format!(
                    "{{ position = [{}, {}, {z}], normal = [{}, {}, 0.0] }},\n",
                    t.cos(),
                    t.sin(),
                    t.cos(),
                    t.sin()
                );
            }
        }
        src += "]\n";
        let c = Catalog::from_toml_str(&src, "hex.toml").unwrap();
        let s = link_solid(c.link("HEX").unwrap(), 0.3);
        // Six sides and two ends; the ends widened beyond the ports at z = ±1.
        assert_eq!(s.faces.len(), 8);
        let zmax = s.vertices().map(|v| v.z).fold(f64::MIN, f64::max);
        assert!((zmax - 1.3).abs() < 1e-9);
        let hexagons = s.faces.iter().filter(|f| f.vertices.len() == 6).count();
        assert_eq!(hexagons, 2);
        // Every face normal points away from the centre.
        for f in &s.faces {
            assert!(f.normal.dot(&f.centroid()) > 0.0);
        }
    }

    #[test]
    fn cylinder_faces_point_outwards() {
        let s = cylinder(
            &Vector3::new(1.0, 0.0, 0.0),
            &Vector3::x(),
            2.0,
            0.5,
            12,
            &Vector3::z(),
        );
        assert_eq!(s.faces.len(), 14);
        let c = s.centroid();
        assert!((c - Vector3::new(2.0, 0.0, 0.0)).norm() < 1e-9);
        for f in &s.faces {
            assert!(f.normal.dot(&(f.centroid() - c)) > 0.0);
        }
    }

    #[test]
    fn sphere_faces_point_outwards_and_are_planar() {
        let s = sphere(2.0, 6, 10);
        assert_eq!(s.faces.len(), 60);
        for f in &s.faces {
            assert!(f.normal.dot(&f.centroid()) > 0.0);
            for v in &f.vertices {
                assert!((v.norm() - 2.0).abs() < 1e-12);
                assert!((f.normal.dot(v) - f.offset()).abs() < 1e-12);
            }
        }
    }
}
