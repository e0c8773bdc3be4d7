//! Single-link and dyad kinematics from port geometry (thesis 5.1.1–5.1.2): connecting
//! lines (Def. 5.1), port conversion tables (Def. 5.2), joint twists (the procedure
//! after Table 5.2), initial positions of dyads (eqs. (5.16)–(5.21)) and the
//! initial-position-table entries `L_z` (Def. 5.5).
//!
//! Nothing is typed in: every line and every `T_ij(0)` comes from the catalog's
//! ports (position, outward normal, key) and the joint's JointLength. The zero
//! position of a joint puts the two ports face to face, JointLength apart, with
//! their keys pointing the same way (architecture choice 3); this is the extra
//! constraint that (5.21) supplies in the thesis.

use crate::se3::{twist, Pose, Twist};
use modrob_aim::{JointKind, JointType, LinkType, Port};
use nalgebra::{Matrix3, Rotation3, Translation3, Unit, Vector3};

/// A line in Plücker coordinates `L = (w, q × w)` (5.1.1): unit direction `w` and
/// moment `q × w` for any point `q` on the line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line {
    /// Unit direction `w`.
    pub direction: Vector3<f64>,
    /// Moment `q × w`.
    pub moment: Vector3<f64>,
}

impl Line {
    /// The line through `point` along the unit vector `direction`.
    pub fn through(point: &Vector3<f64>, direction: &Vector3<f64>) -> Self {
        Line {
            direction: *direction,
            moment: point.cross(direction),
        }
    }

    /// The six coordinates in the thesis' order `(w, q × w)`, as Tables 5.1–5.6 print.
    pub fn coordinates(&self) -> [f64; 6] {
        let (w, m) = (self.direction, self.moment);
        [w.x, w.y, w.z, m.x, m.y, m.z]
    }

    /// The point of the line nearest the origin, `w × (q × w)`.
    pub fn nearest_point(&self) -> Vector3<f64> {
        self.direction.cross(&self.moment)
    }
}

/// Def. 5.1: the connecting line of a port, through its centre along its outward
/// normal.
///
/// ```
/// use modrob_aim::Catalog;
/// use modrob_kinematics::ports::connecting_line;
/// let c = Catalog::thesis();
/// // Table 5.1, port 1 of the prism: (1, 0, 0, 0, l/2, 0) with l = PortSeparation = 3.
/// let l1 = connecting_line(&c.link("L").unwrap().ports[0]);
/// assert_eq!(l1.coordinates(), [1.0, 0.0, 0.0, 0.0, 1.5, 0.0]);
/// ```
pub fn connecting_line(port: &Port) -> Line {
    Line::through(&port.position, &port.normal)
}

/// Def. 5.2, eq. (5.9): the port conversion table of a link type, `PORT → ℝ⁶`,
/// port `i + 1` at index `i`.
pub fn port_conversion_table(link: &LinkType) -> Vec<Line> {
    link.ports.iter().map(connecting_line).collect()
}

/// One degree of freedom of a joint module: the motion its twist generates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Motion {
    /// Rotation about the connecting line (R, R_l, the rotation of C).
    Revolute,
    /// Translation along the connecting line (P, the translation of C).
    Prismatic,
    /// Screw motion along the connecting line with the given pitch (H).
    Helical(f64),
}

/// The motions of a joint type, one per degree of freedom (Section 2.1): C is a
/// rotation followed by a translation along the same axis.
pub fn motions(joint: &JointType) -> Vec<Motion> {
    match joint.kind {
        JointKind::Revolute | JointKind::LimitedRevolute => vec![Motion::Revolute],
        JointKind::Prismatic => vec![Motion::Prismatic],
        JointKind::Helical => vec![Motion::Helical(joint.pitch.unwrap_or(0.0))],
        JointKind::Cylindrical => vec![Motion::Revolute, Motion::Prismatic],
    }
}

/// The procedure after Table 5.2, step 2 (Example 5.3): the twist of a joint on the
/// connecting line `L = (w, v)`: `ξ = (v, w)` for an R joint, `(w, 0)` for a P joint,
/// and `(v + h w, w)` for an H joint of pitch `h` (5.7).
///
/// ```
/// use modrob_kinematics::ports::{Line, Motion, joint_twist};
/// use nalgebra::Vector3;
/// // Example 5.3: L1 = (1, 0, 0, 0, l/2, 0) with l = 3.
/// let l1 = Line::through(&Vector3::new(0.5, 0.0, 1.5), &Vector3::x());
/// assert_eq!(joint_twist(&l1, Motion::Revolute).as_slice(), &[0.0, 1.5, 0.0, 1.0, 0.0, 0.0]);
/// assert_eq!(joint_twist(&l1, Motion::Prismatic).as_slice(), &[1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
/// ```
pub fn joint_twist(line: &Line, motion: Motion) -> Twist {
    match motion {
        Motion::Revolute => twist(line.moment, line.direction),
        Motion::Prismatic => twist(line.direction, Vector3::zeros()),
        Motion::Helical(h) => twist(line.moment + line.direction * h, line.direction),
    }
}

/// A port's reference tangent in keyed orientation `orientation` of `k` (4.1.3):
/// the key turned by `2π·orientation/k` about the normal. A port given without a key
/// gets a fixed one: the component of `z` (or of `x` for ports facing along `z`)
/// perpendicular to the normal.
pub fn port_key(port: &Port, orientation: Option<usize>, k: usize) -> Vector3<f64> {
    let n = port.normal;
    let key = port.key.unwrap_or_else(|| {
        let e = if n.z.abs() < 0.9 {
            Vector3::z()
        } else {
            Vector3::x()
        };
        (e - n * n.dot(&e)).normalize()
    });
    match orientation {
        Some(s) if k > 1 => {
            let angle = std::f64::consts::TAU * (s % k) as f64 / k as f64;
            Rotation3::from_axis_angle(&Unit::new_unchecked(n), angle) * key
        }
        _ => key,
    }
}

/// Eqs. (5.16)–(5.21): the initial position `T_ij(0)` of frame `j` in frame `i` for
/// a joint of length `joint_length` from port `port_i` (key `key_i`) of link `i` to
/// port `port_j` (key `key_j`) of link `j`.
///
/// The two connecting lines coincide with opposite directions (5.16), (5.19):
/// `R n_j = −n_i`; the keys agree, `R k_j = k_i` (the constraint (5.21) supplies in
/// the thesis); the port faces are JointLength apart along the line, which fixes
/// `d = p_i + JointLength·n_i − R p_j` (5.20).
///
/// ```
/// use modrob_aim::Catalog;
/// use modrob_kinematics::ports::{initial_position, port_key};
/// // Example 5.6, (5.23): port 6 of a prism to port 1 of a prism:
/// // T_23(0) = (I, (−j − w, 0, −l)) with j = w = 1, l = 3.
/// let c = Catalog::thesis();
/// let l = c.link("L").unwrap();
/// let (p6, p1) = (&l.ports[5], &l.ports[0]);
/// let t = initial_position(p6, &port_key(p6, None, 4), p1, &port_key(p1, None, 4), 1.0);
/// assert!((t.rotation.matrix() - nalgebra::Matrix3::identity()).norm() < 1e-12);
/// assert!((t.translation.vector - nalgebra::Vector3::new(-2.0, 0.0, -3.0)).norm() < 1e-12);
/// ```
pub fn initial_position(
    port_i: &Port,
    key_i: &Vector3<f64>,
    port_j: &Port,
    key_j: &Vector3<f64>,
    joint_length: f64,
) -> Pose {
    let (ni, nj) = (port_i.normal, port_j.normal);
    let target = Matrix3::from_columns(&[-ni, *key_i, (-ni).cross(key_i)]);
    let source = Matrix3::from_columns(&[nj, *key_j, nj.cross(key_j)]);
    let r = Rotation3::from_matrix_unchecked(target * source.transpose());
    let d = port_i.position + ni * joint_length - r * port_j.position;
    Pose::from_parts(Translation3::from(d), r)
}

/// Def. 5.5, eq. (5.15): the entry `L_z` of an initial position table: the line of
/// the z-axis of frame `j` written in frame `i`, `(R e_z, d × R e_z)` for
/// `T_ij(0) = (R, d)`.
pub fn z_axis_line(t0: &Pose) -> Line {
    let w = t0.rotation * Vector3::z();
    Line::through(&t0.translation.vector, &w)
}

/// The residual of condition (5.16), `|−(v_i, w_i) − Ad_{T(0)} (v_j, w_j)|`, for the
/// connecting lines `L_ij` (in frame `i`) and `L_ji` (in frame `j`): zero when
/// `T(0)` puts the two lines on each other with opposite directions.
pub fn condition_5_16(t0: &Pose, l_ij: &Line, l_ji: &Line) -> f64 {
    let lhs = -twist(l_ij.moment, l_ij.direction);
    let rhs = crate::se3::transform_twist(t0, &twist(l_ji.moment, l_ji.direction));
    (lhs - rhs).norm()
}

#[cfg(test)]
mod tests {
    use super::*;
    use modrob_aim::Catalog;

    #[test]
    fn every_dyad_of_the_thesis_catalog_satisfies_5_16() {
        let c = Catalog::thesis();
        for li in &c.links {
            for lj in &c.links {
                for pi in &li.ports {
                    for pj in &lj.ports {
                        for s in 0..4 {
                            let ki = port_key(pi, Some(s), 4);
                            let kj = port_key(pj, None, 4);
                            let t = initial_position(pi, &ki, pj, &kj, 1.0);
                            let r = t.rotation.matrix();
                            assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-12);
                            assert!((r.determinant() - 1.0).abs() < 1e-12);
                            let res =
                                condition_5_16(&t, &connecting_line(pi), &connecting_line(pj));
                            assert!(res < 1e-12, "{} {:?} {:?}: {res}", li.name, pi, pj);
                            assert!((t.rotation * kj - ki).norm() < 1e-12);
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn opposite_prism_ports_have_opposite_lines() {
        // Erratum 4: port 10 is the opposite representation of port 9's line.
        let c = Catalog::thesis();
        let pct = port_conversion_table(c.link("L").unwrap());
        assert_eq!(pct[8].coordinates(), [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
        assert_eq!(
            pct[9].coordinates().map(|x| x + 0.0),
            [0.0, 0.0, -1.0, 0.0, 0.0, 0.0]
        );
        let keyless = Port {
            position: Vector3::zeros(),
            normal: Vector3::z(),
            key: None,
            mating: Default::default(),
        };
        assert!((port_key(&keyless, None, 1) - Vector3::x()).norm() < 1e-15);
    }
}
