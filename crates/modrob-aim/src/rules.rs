//! Rules that restrict the joint patterns of a link: Remark 2 of RobotEnumerate (4.3)
//! and the module assembly preferences of 6.3.3.
//!
//! A rule must be invariant under the link's symmetric rotations and under
//! exchanges of joints of the same type (a rule is a property of a physical
//! assembly, not of its numbering); RobotEnumerate checks the patterns it keeps
//! for closure under the robot's automorphisms and reports a rule that breaks it.

use crate::catalog::{JointKind, JointType, LinkType};
use crate::patterns::JointPattern;
use crate::tolerance;
use nalgebra::{Matrix3, SymmetricEigen, Vector3};

/// A predicate on joint patterns of one link.
pub trait PatternRule: Send + Sync {
    /// The name used on the command line.
    fn name(&self) -> &str;
    /// Whether `pattern` (the ports of `joints`, in order) is allowed on `link`.
    fn allows(&self, link: &LinkType, joints: &[&JointType], pattern: &JointPattern) -> bool;
}

/// `different-ends`: no two joints at the same end of a prism (Remark 2, Example
/// 4.18, Example 6.4). A port's end is the sign of its position along the link's long
/// axis — the principal axis of the port positions with the largest spread, when that
/// axis is unique (a cube has none, and the rule then allows everything). Ports in the
/// middle plane belong to no end.
#[derive(Clone, Copy, Debug, Default)]
pub struct DifferentEnds;

/// `no-collinear`: no two R, H or C joint axes on one link collinear (the
/// non-redundant joint requirement of Remark 2). A joint's axis is the line through its
/// port along the port normal.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoCollinear;

/// The long axis of a link, if its port positions have a unique direction of
/// largest spread.
pub fn long_axis(link: &LinkType) -> Option<Vector3<f64>> {
    let mut m = Matrix3::zeros();
    for p in &link.ports {
        m += p.position * p.position.transpose();
    }
    let eig = SymmetricEigen::new(m);
    let mut idx: Vec<usize> = (0..3).collect();
    idx.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let (l0, l1) = (eig.eigenvalues[idx[0]], eig.eigenvalues[idx[1]]);
    let scale = l0.abs().max(1.0);
    if l0 - l1 <= tolerance::COINCIDENT * scale {
        return None;
    }
    Some(eig.eigenvectors.column(idx[0]).into_owned())
}

/// The end (+1 or −1) of port `port` along `axis`, or 0 in the middle.
fn end_of(link: &LinkType, axis: &Vector3<f64>, port: usize) -> i8 {
    let scale = link
        .ports
        .iter()
        .map(|p| p.position.norm())
        .fold(1.0f64, f64::max);
    let x = link.ports[port].position.dot(axis);
    if x.abs() <= tolerance::COINCIDENT * scale {
        0
    } else if x > 0.0 {
        1
    } else {
        -1
    }
}

impl PatternRule for DifferentEnds {
    fn name(&self) -> &str {
        "different-ends"
    }
    fn allows(&self, link: &LinkType, _joints: &[&JointType], pattern: &JointPattern) -> bool {
        let Some(axis) = long_axis(link) else {
            return true;
        };
        let ends: Vec<i8> = pattern
            .ports
            .iter()
            .map(|&p| end_of(link, &axis, p))
            .collect();
        let count = |e: i8| ends.iter().filter(|&&x| x == e).count();
        count(1) <= 1 && count(-1) <= 1
    }
}

/// Whether the axes of ports `a` and `b` of `link` are one line.
pub fn collinear(link: &LinkType, a: usize, b: usize) -> bool {
    let (p, q) = (&link.ports[a], &link.ports[b]);
    let scale = link
        .ports
        .iter()
        .map(|p| p.position.norm())
        .fold(1.0f64, f64::max);
    p.normal.cross(&q.normal).norm() <= tolerance::PARALLEL
        && (q.position - p.position).cross(&p.normal).norm() <= tolerance::COINCIDENT * scale
}

impl PatternRule for NoCollinear {
    fn name(&self) -> &str {
        "no-collinear"
    }
    fn allows(&self, link: &LinkType, joints: &[&JointType], pattern: &JointPattern) -> bool {
        let axial = |k: JointKind| {
            matches!(
                k,
                JointKind::Revolute | JointKind::Helical | JointKind::Cylindrical
            )
        };
        for i in 0..joints.len() {
            for j in i + 1..joints.len() {
                if axial(joints[i].kind)
                    && axial(joints[j].kind)
                    && collinear(link, pattern.ports[i], pattern.ports[j])
                {
                    return false;
                }
            }
        }
        true
    }
}

/// The built-in rule called `name` (`different-ends`, `no-collinear`).
pub fn builtin_rule(name: &str) -> Option<Box<dyn PatternRule>> {
    match name {
        "different-ends" => Some(Box::new(DifferentEnds)),
        "no-collinear" => Some(Box::new(NoCollinear)),
        _ => None,
    }
}

/// The names of the built-in rules.
pub const BUILTIN_RULES: &[&str] = &["different-ends", "no-collinear"];

/// The built-in rules called `names`, in order (names trimmed): what `modrob
/// enumerate --rule` and the Python `modrob.enumerate(rules=…)` take. An unknown
/// name is refused with the names there are.
pub fn builtin_rules<S: AsRef<str>>(
    names: &[S],
) -> Result<Vec<Box<dyn PatternRule>>, crate::enumerate::EnumerateError> {
    names
        .iter()
        .map(|r| {
            let r = r.as_ref().trim();
            builtin_rule(r).ok_or_else(|| crate::enumerate::EnumerateError::UnknownRule(r.into()))
        })
        .collect()
}
