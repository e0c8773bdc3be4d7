//! A planar multifinger hand (thesis 7.4.5, Fig. 7.14): planar 3R fingers with
//! circular fingertips, their closed-form inverse kinematics, and the checks a
//! manipulation must pass at every instant — joint reachability, the usable arc
//! of the fingertip surface, and no interference between a finger and the object
//! or between two fingers.
//!
//! The thesis does not print the placement of its fingers (Fig. 7.14 is a
//! picture); a hand is read from a TOML file (the one of the thesis' example is
//! `fixtures/hands/fig7-14-three-fingers.toml`):
//!
//! ```toml
//! tip_radius = 0.7             # circular fingertips (7.4.5.3)
//! link_width = 0.4             # links are stadiums this wide about their axes
//! clearance = 0.05             # the least gap between bodies that do not touch
//! tip_arc_deg = 100.0          # usable fingertip surface: |φ_f| ≤ this
//! placement_tip_angle_deg = -60.0
//! [[finger]]
//! base = [0.0, 7.0]            # joint 1, in the world (palm) frame
//! links = [2.4, 2.4, 1.0]      # joint 1→2, 2→3, joint 3→fingertip centre
//! elbow = "ccw"                # IK branch: q2 in (0, π) ("ccw") or (−π, 0) ("cw")
//! ```
//!
//! Joint angles: `q1` is the first link's angle from the world x axis, `q2`, `q3`
//! the relative angles of links 2 and 3; the third link's direction
//! `α = q1 + q2 + q3` is the fingertip frame's x axis. A point of the fingertip
//! circle is named by its angle `φ_f` from that axis (the fingertip curve
//! `c_f(φ_f)` of 7.4.5, counter-clockwise, `M_f = r`, `k_f = 1/r`); the link joins
//! the fingertip at `φ_f = π`.

use super::curve::PlanarCurve;
use super::{tolerance, PlanarError};
use nalgebra::{Rotation2, Vector2};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Which of the two inverse-kinematics branches a finger uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Elbow {
    /// `q2 ∈ (0, π)`: link 2 turns counter-clockwise from link 1.
    Ccw,
    /// `q2 ∈ (−π, 0)`.
    Cw,
}

/// One planar 3R finger.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Finger {
    /// Joint 1's position in the world frame.
    pub base: [f64; 2],
    /// Link lengths: joint 1 → joint 2, joint 2 → joint 3, joint 3 → fingertip centre.
    pub links: [f64; 3],
    /// The IK branch.
    pub elbow: Elbow,
}

/// The file form of a [`Hand`] (angles in degrees).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct HandFile {
    tip_radius: f64,
    link_width: f64,
    clearance: f64,
    tip_arc_deg: f64,
    placement_tip_angle_deg: f64,
    finger: Vec<Finger>,
}

/// A planar hand of 3R fingers with circular fingertips of one radius (Fig. 7.14).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Hand {
    /// The fingertips' radius `r` (`k_f = 1/r`, `M_f = r` in (7.52)–(7.53)).
    pub tip_radius: f64,
    /// The links' width: each link is the set of points within half of it of its axis.
    pub link_width: f64,
    /// The least gap between two bodies that must not touch.
    pub clearance: f64,
    /// The usable fingertip surface: contacts at `|φ_f| ≤ tip_arc` (radians).
    pub tip_arc: f64,
    /// Where a relocated finger touches the object on its fingertip, as `φ_f`
    /// (radians; see [`crate::planar::gaits`]).
    pub placement_tip_angle: f64,
    /// The fingers, numbered 1.. in every printout.
    pub fingers: Vec<Finger>,
}

fn bad(reason: impl Into<String>) -> PlanarError {
    PlanarError::InvalidOption {
        what: "hand",
        reason: reason.into(),
    }
}

fn positive(what: &str, x: f64) -> Result<f64, PlanarError> {
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(bad(format!("{what} = {x} must be positive and finite")))
    }
}

impl Hand {
    /// The most fingers a hand may have (FCGRASPID visits every subset).
    pub const MAX_FINGERS: usize = super::modes::MAX_FINGERS;

    /// Reads a hand from its TOML form (see the module docs); every value is checked.
    pub fn from_toml(text: &str) -> Result<Self, PlanarError> {
        let f: HandFile = toml::from_str(text).map_err(|e| bad(e.to_string()))?;
        let hand = Hand {
            tip_radius: f.tip_radius,
            link_width: f.link_width,
            clearance: f.clearance,
            tip_arc: f.tip_arc_deg.to_radians(),
            placement_tip_angle: f.placement_tip_angle_deg.to_radians(),
            fingers: f.finger,
        };
        hand.check()?;
        Ok(hand)
    }

    /// Checks the hand: positive finite sizes, a non-negative clearance, the
    /// placement angle inside the usable arc, 1 to [`Self::MAX_FINGERS`] fingers.
    pub fn check(&self) -> Result<(), PlanarError> {
        positive("tip_radius", self.tip_radius)?;
        positive("link_width", self.link_width)?;
        if !(self.clearance.is_finite() && self.clearance >= 0.0) {
            return Err(bad(format!(
                "clearance = {} must be finite and not negative",
                self.clearance
            )));
        }
        if !(self.tip_arc.is_finite() && self.tip_arc > 0.0 && self.tip_arc < PI) {
            return Err(bad(format!(
                "tip_arc_deg = {} must lie in (0, 180)",
                self.tip_arc.to_degrees()
            )));
        }
        if !(self.placement_tip_angle.is_finite() && self.placement_tip_angle.abs() < self.tip_arc)
        {
            return Err(bad(format!(
                "placement_tip_angle_deg = {} must lie inside the usable arc ±{}",
                self.placement_tip_angle.to_degrees(),
                self.tip_arc.to_degrees()
            )));
        }
        if self.fingers.is_empty() || self.fingers.len() > Self::MAX_FINGERS {
            return Err(bad(format!(
                "needs 1 to {} fingers, got {}",
                Self::MAX_FINGERS,
                self.fingers.len()
            )));
        }
        for (i, f) in self.fingers.iter().enumerate() {
            if !f.base.iter().all(|x| x.is_finite()) {
                return Err(bad(format!(
                    "finger {}: base {:?} is not finite",
                    i + 1,
                    f.base
                )));
            }
            for (k, &l) in f.links.iter().enumerate() {
                positive(&format!("finger {}: link {}", i + 1, k + 1), l)?;
            }
        }
        Ok(())
    }

    /// The number of fingers.
    pub fn len(&self) -> usize {
        self.fingers.len()
    }

    /// Whether the hand has no fingers (never, for a checked hand).
    pub fn is_empty(&self) -> bool {
        self.fingers.is_empty()
    }

    /// Closed-form inverse kinematics of finger `i` (0-based): the joint angles that
    /// put its fingertip centre at `centre` with the fingertip frame's x axis at
    /// angle `alpha`, on the finger's [`Elbow`] branch; `None` when the wrist point
    /// is out of reach or within [`tolerance::REACH`] of the boundary of the
    /// workspace (links 1 and 2 stretched out or folded back).
    pub fn ik(&self, i: usize, centre: Vector2<f64>, alpha: f64) -> Option<[f64; 3]> {
        let f = &self.fingers[i];
        let [l1, l2, l3] = f.links;
        let wrist = centre - Vector2::new(alpha.cos(), alpha.sin()) * l3;
        let d = wrist - Vector2::new(f.base[0], f.base[1]);
        let c2 = (d.norm_squared() - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
        if c2.is_nan() || c2.abs() > 1.0 - tolerance::REACH {
            return None;
        }
        let s2 = match f.elbow {
            Elbow::Ccw => 1.0,
            Elbow::Cw => -1.0,
        } * (1.0 - c2 * c2).sqrt();
        let q2 = s2.atan2(c2);
        let q1 = d.y.atan2(d.x) - (l2 * s2).atan2(l1 + l2 * c2);
        let q3 = alpha - q1 - q2;
        Some([wrap_pi(q1), q2, wrap_pi(q3)])
    }

    /// Forward kinematics of finger `i`: joint 1, joint 2, joint 3 and the fingertip
    /// centre in the world frame, and the fingertip frame's angle `α`.
    pub fn joint_points(&self, i: usize, q: &[f64; 3]) -> ([Vector2<f64>; 4], f64) {
        let f = &self.fingers[i];
        let mut p = Vector2::new(f.base[0], f.base[1]);
        let mut out = [p; 4];
        let mut a = 0.0;
        for k in 0..3 {
            a += q[k];
            p += Vector2::new(a.cos(), a.sin()) * f.links[k];
            out[k + 1] = p;
        }
        (out, a)
    }

    /// The axes of finger `i`'s three links for the joint points of
    /// [`joint_points`](Self::joint_points): the third stops where it meets the
    /// fingertip circle.
    pub fn link_axes(&self, pts: &[Vector2<f64>; 4]) -> [(Vector2<f64>, Vector2<f64>); 3] {
        let r = self.tip_radius;
        let d = pts[3] - pts[2];
        let n = d.norm();
        let root = if n > r { pts[3] - d * (r / n) } else { pts[2] };
        [(pts[0], pts[1]), (pts[1], pts[2]), (pts[2], root)]
    }
}

/// `x` wrapped into `(−π, π]`.
pub fn wrap_pi(x: f64) -> f64 {
    let y = x.rem_euclid(2.0 * PI);
    if y > PI {
        y - 2.0 * PI
    } else {
        y
    }
}

/// Distance from the point `p` to the segment `[a, b]`.
pub fn point_segment_distance(p: Vector2<f64>, a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    let ab = b - a;
    let l2 = ab.norm_squared();
    let t = if l2 > 0.0 {
        ((p - a).dot(&ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + ab * t - p).norm()
}

fn cross(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Distance between the segments `[a, b]` and `[c, d]` (zero when they cross).
pub fn segment_distance(a: Vector2<f64>, b: Vector2<f64>, c: Vector2<f64>, d: Vector2<f64>) -> f64 {
    let (d1, d2) = (cross(b - a, c - a), cross(b - a, d - a));
    let (d3, d4) = (cross(d - c, a - c), cross(d - c, b - c));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return 0.0;
    }
    point_segment_distance(a, c, d)
        .min(point_segment_distance(b, c, d))
        .min(point_segment_distance(c, a, b))
        .min(point_segment_distance(d, a, b))
}

/// The object's boundary as a closed polygon in the object frame, for the
/// interference checks ([`tolerance::OUTLINE_POINTS`] points of the curve, which for a
/// smooth convex curve lie on it, the chords inside).
#[derive(Debug, Clone)]
pub struct Outline {
    points: Vec<Vector2<f64>>,
}

impl Outline {
    /// The outline of a closed `curve`.
    pub fn new<C: PlanarCurve + ?Sized>(curve: &C) -> Self {
        let (lo, hi) = curve.domain();
        let n = tolerance::OUTLINE_POINTS;
        Outline {
            points: (0..n)
                .map(|k| curve.point(lo + (hi - lo) * k as f64 / n as f64))
                .collect(),
        }
    }

    /// The outline's points placed by the object pose (angle `psi` about the object
    /// frame's origin, then the translation `centre`).
    pub fn placed(&self, psi: f64, centre: Vector2<f64>) -> Vec<Vector2<f64>> {
        let r = Rotation2::new(psi);
        self.points.iter().map(|p| r * p + centre).collect()
    }
}

/// Whether `p` lies inside the closed polygon `poly` (even–odd rule).
pub fn inside(poly: &[Vector2<f64>], p: Vector2<f64>) -> bool {
    let mut c = false;
    let n = poly.len();
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if p.x < x {
                c = !c;
            }
        }
    }
    c
}

/// Distance from the segment `[a, b]` to the boundary of `poly`.
pub fn segment_polygon_distance(poly: &[Vector2<f64>], a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    let n = poly.len();
    (0..n)
        .map(|i| segment_distance(a, b, poly[i], poly[(i + 1) % n]))
        .fold(f64::INFINITY, f64::min)
}

/// Why a finger's posture is not allowed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Violation {
    /// The grasp is not force closure (Def. 7.10).
    ForceClosureLost,
    /// The fingertip pose is out of the finger's reach ([`Hand::ik`]).
    Unreachable,
    /// The contact left the usable arc of the fingertip surface.
    TipSurface,
    /// A link of the finger comes within `link_width/2 + clearance` of the object.
    FingerObject,
    /// Two fingers come closer than the clearance.
    FingerFinger,
    /// Two contacts coincide on the object.
    CoincidentContacts,
    /// A contact left the domain of an open object curve.
    OffTheCurve,
}

impl Violation {
    /// A short description, for messages.
    pub fn describe(self) -> &'static str {
        match self {
            Violation::ForceClosureLost => "force closure would be lost",
            Violation::Unreachable => "a finger could not reach its contact",
            Violation::TipSurface => "a contact would leave the fingertip's usable surface",
            Violation::FingerObject => "a finger would hit the object",
            Violation::FingerFinger => "two fingers would hit each other",
            Violation::CoincidentContacts => "two contacts would coincide",
            Violation::OffTheCurve => "a contact would leave the object's curve",
        }
    }
}

impl Hand {
    /// Checks finger `i` alone in the posture `q` against the placed object outline
    /// `poly`: its links keep `link_width/2 + clearance` from the object (and no
    /// joint lies inside it), and its fingertip does not cut into the object
    /// (centre at least `r` from the outline, within [`tolerance::TIP_CONTACT`]·r).
    pub fn finger_object_ok(&self, i: usize, q: &[f64; 3], poly: &[Vector2<f64>]) -> bool {
        let (pts, _) = self.joint_points(i, q);
        let gap = self.link_width / 2.0 + self.clearance;
        for (a, b) in self.link_axes(&pts) {
            if inside(poly, a) || inside(poly, b) || segment_polygon_distance(poly, a, b) < gap {
                return false;
            }
        }
        let c = pts[3];
        let n = poly.len();
        let d = (0..n)
            .map(|k| point_segment_distance(c, poly[k], poly[(k + 1) % n]))
            .fold(f64::INFINITY, f64::min);
        !inside(poly, c) && d >= self.tip_radius * (1.0 - tolerance::TIP_CONTACT)
    }

    /// Checks fingers `i` and `j` in the postures `qi`, `qj` against each other:
    /// fingertips at least `2r + clearance` apart, a fingertip at least
    /// `r + link_width/2 + clearance` from the other's links, links at least
    /// `link_width + clearance` apart.
    pub fn fingers_apart(&self, i: usize, qi: &[f64; 3], j: usize, qj: &[f64; 3]) -> bool {
        let (pi, _) = self.joint_points(i, qi);
        let (pj, _) = self.joint_points(j, qj);
        let (r, w, c) = (self.tip_radius, self.link_width, self.clearance);
        if (pi[3] - pj[3]).norm() < 2.0 * r + c {
            return false;
        }
        let (ai, aj) = (self.link_axes(&pi), self.link_axes(&pj));
        for (a, b) in aj {
            if point_segment_distance(pi[3], a, b) < r + w / 2.0 + c {
                return false;
            }
        }
        for (a, b) in ai {
            if point_segment_distance(pj[3], a, b) < r + w / 2.0 + c {
                return false;
            }
            for (p, q) in aj {
                if segment_distance(a, b, p, q) < w + c {
                    return false;
                }
            }
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const HAND: &str = include_str!("../../../../fixtures/hands/fig7-14-three-fingers.toml");

    #[test]
    fn ik_inverts_fk_on_both_branches() {
        let mut hand = Hand::from_toml(HAND).unwrap();
        for elbow in [Elbow::Ccw, Elbow::Cw] {
            hand.fingers[0].elbow = elbow;
            for k in 0..40 {
                let q = [
                    0.3 * k as f64 - 4.0,
                    0.2 + 0.07 * k as f64,
                    -1.0 + 0.11 * k as f64,
                ];
                let q = [q[0], if elbow == Elbow::Ccw { q[1] } else { -q[1] }, q[2]];
                let (pts, a) = hand.joint_points(0, &q);
                if let Some(s) = hand.ik(0, pts[3], a) {
                    let (back, b) = hand.joint_points(0, &s);
                    assert!((back[3] - pts[3]).norm() < 1e-9 && wrap_pi(a - b).abs() < 1e-9);
                    assert!((back[2] - pts[2]).norm() < 1e-9, "{q:?} → {s:?}");
                }
            }
        }
        // Out of reach.
        assert!(hand.ik(0, Vector2::new(100.0, 0.0), 0.0).is_none());
    }

    #[test]
    fn bad_hands_are_named() {
        for (edit, says) in [
            ("tip_radius = 0.7", "tip_radius = -1", "tip_radius"),
            ("tip_arc_deg = 100.0", "tip_arc_deg = 200.0", "tip_arc_deg"),
            (
                "links = [2.4, 2.4, 1.0]",
                "links = [2.4, 0.0, 1.0]",
                "link 2",
            ),
            ("elbow = \"ccw\"", "elbow = \"up\"", "elbow"),
        ]
        .map(|(a, b, c)| ((a, b), c))
        {
            let text = HAND.replacen(edit.0, edit.1, 1);
            let e = Hand::from_toml(&text).unwrap_err().to_string();
            assert!(e.contains(says), "{e}");
        }
    }

    proptest::proptest! {
        /// Any values in the fields give a checked hand or an error naming a field.
        #[test]
        fn any_numbers_read_or_are_named(
            r in proptest::num::f64::ANY, w in -1.0f64..1.0, arc in -10.0f64..400.0,
            place in -200.0f64..200.0, l in proptest::num::f64::ANY, x in proptest::num::f64::ANY,
        ) {
            let text = HAND
                .replacen("tip_radius = 0.7", &format!("tip_radius = {r:?}"), 1)
                .replacen("link_width = 0.4", &format!("link_width = {w:?}"), 1)
                .replacen("tip_arc_deg = 100.0", &format!("tip_arc_deg = {arc:?}"), 1)
                .replacen("placement_tip_angle_deg = -60.0", &format!("placement_tip_angle_deg = {place:?}"), 1)
                .replacen("links = [2.4, 2.4, 1.0]", &format!("links = [{l:?}, 2.4, 1.0]"), 1)
                .replacen("base = [0.0, 7.0]", &format!("base = [{x:?}, 7.0]"), 1);
            match Hand::from_toml(&text) {
                Ok(h) => {
                    proptest::prop_assert!(h.check().is_ok());
                    proptest::prop_assert!(h.tip_radius > 0.0 && h.link_width > 0.0);
                }
                Err(e) => proptest::prop_assert!(e.to_string().starts_with("hand: "), "{}", e),
            }
        }
    }

    #[test]
    fn segment_distances() {
        let v = |x, y| Vector2::new(x, y);
        assert_eq!(
            segment_distance(v(0., 0.), v(2., 2.), v(0., 2.), v(2., 0.)),
            0.0
        );
        assert!((segment_distance(v(0., 0.), v(1., 0.), v(0., 1.), v(1., 1.)) - 1.0).abs() < 1e-15);
        let sq = [v(0., 0.), v(1., 0.), v(1., 1.), v(0., 1.)];
        assert!(inside(&sq, v(0.5, 0.5)) && !inside(&sq, v(1.5, 0.5)));
    }
}
