//! The kinematic model of a tree AIM and its workspace, as Pinocchio separates them
//! (`../shared/docs/style.md`): a [`Model`] is built once from an AIM, a catalog and
//! a base link and never changes; a [`Data`] holds every result and scratch buffer,
//! so evaluating allocates nothing. Share one model across threads and give each
//! thread its own data.
//!
//! Joint variables are ordered by AIM column: joint `e_1`'s value first; a C joint
//! takes two values, its rotation then its translation.

use crate::error::KinematicsError;
use crate::ik::IkModel;
use crate::ports::{self, Line, Motion};
use crate::se3::{angular, exp_twist, linear, twist, Pose, Twist};
use modrob_aim::{Aim, Catalog, JointKind, TypeName};
use nalgebra::{Matrix6xX, Rotation3, Translation3, Vector3};

/// One dyad (5.1.2): joint `e_k` from predecessor link `v_i` to successor link `v_j`,
/// with what (5.12) needs: the joint's twists in frame `i` and `T_ij(0)`.
#[derive(Clone, Debug)]
pub struct Dyad {
    /// 0-based joint (AIM column).
    pub joint: usize,
    /// 0-based predecessor link `i` (nearer the base).
    pub predecessor: usize,
    /// 0-based successor link `j`.
    pub successor: usize,
    /// The 0-based ports the joint takes on the predecessor and on the successor.
    pub ports: (usize, usize),
    /// The joint type's name.
    pub joint_type: TypeName,
    /// The joint type's kind.
    pub kind: JointKind,
    /// The connecting line `L_ij` of the predecessor's port, in frame `i` (Def. 5.1).
    pub line: Line,
    /// The connecting line `L_ji` of the successor's port, in frame `j`.
    pub successor_line: Line,
    /// One motion per degree of freedom (C: rotation, then translation).
    pub motions: Vec<Motion>,
    /// One twist `ξ_ij` per degree of freedom, in frame `i` (5.12).
    pub twists: Vec<Twist>,
    /// `T_ij(0)` (5.16)–(5.21).
    pub initial: Pose,
    /// Index of the dyad's first joint variable.
    pub first_variable: usize,
    /// The joint's length (Section 2.3).
    pub joint_length: f64,
}

/// One degree of freedom of a dyad in the form forward kinematics evaluates fast:
/// the screw `e^{ξ̂θ}` of (5.8), (5.12) written in a frame `A` whose z axis is the
/// screw's axis, `e^{ξ̂θ} = A · Rz(sθ) Tz(h s θ) · A⁻¹` for a rotation or screw
/// (`s = |w|`, pitch `h = w·v/|w|²`), `A · Tz(sθ) · A⁻¹` for a translation
/// (`s = |v|`). Built once in [`Model::new`].
#[derive(Clone, Debug)]
pub(crate) struct ScrewFrame {
    /// `|w|` (rotary) or `|v|` (translation): the rate along the unit screw.
    pub(crate) scale: f64,
    /// Pitch `h` of the unit screw (0 for R); unused for a translation.
    pub(crate) pitch: f64,
    /// Whether the motion is a pure translation (w = 0).
    pub(crate) prismatic: bool,
    /// What follows this motion: `A_k⁻¹ A_{k+1}` before the next motion of the same
    /// dyad (`None` when the frames coincide, as for the two motions of a C joint), or
    /// `A_k⁻¹ T_ij(0)` after the last.
    pub(crate) next: Option<Fixed>,
}

/// A constant pose of the model (an axis frame, a port's `T_ij(0)`, their
/// products), kept also as a signed permutation of the axes when its rotation is one
/// (every port of the thesis' cubic modules): right-multiplying a pose by it then
/// moves and negates columns instead of forming a 3 × 3 product. The result is the
/// same to the bit as the full product (the products by 0 and ±1 it skips are exact),
/// signs of zero apart.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Fixed {
    pub(crate) pose: Pose,
    /// For every column `k` of the rotation, the column of the left factor it takes
    /// and its sign, when every entry of the rotation is exactly 0 or ±1.
    permutation: Option<[(usize, f64); 3]>,
}

impl Fixed {
    fn new(pose: Pose) -> Self {
        let r = pose.rotation.matrix();
        let mut permutation = Some([(0, 1.0); 3]);
        for k in 0..3 {
            let col = r.column(k);
            let mut nonzero = (0..3).filter(|&i| col[i] != 0.0);
            match (nonzero.next(), nonzero.next(), &mut permutation) {
                (Some(i), None, Some(p)) if col[i].abs() == 1.0 => p[k] = (i, col[i]),
                _ => permutation = None,
            }
        }
        Fixed { pose, permutation }
    }

    /// The signed permutation of the rotation's columns, when it is one: for every
    /// column, the column of the left factor it takes and its sign.
    #[inline(always)]
    pub(crate) fn permutation(&self) -> Option<&[(usize, f64); 3]> {
        self.permutation.as_ref()
    }

    /// `g ← g · self`.
    #[inline(always)]
    fn apply(&self, g: &mut Pose) {
        match &self.permutation {
            Some(p) => {
                let shift = g.rotation.matrix() * self.pose.translation.vector;
                let r = g.rotation.matrix();
                let cols = [
                    r.column(0).into_owned(),
                    r.column(1).into_owned(),
                    r.column(2).into_owned(),
                ];
                // Selected by match, not by index, so that the columns stay in
                // registers.
                let pick = |(from, sign): (usize, f64)| {
                    let c = match from {
                        0 => cols[0],
                        1 => cols[1],
                        _ => cols[2],
                    };
                    c * sign
                };
                let m = nalgebra::Matrix3::from_columns(&[pick(p[0]), pick(p[1]), pick(p[2])]);
                *g.rotation.matrix_mut_unchecked() = m;
                g.translation.vector += shift;
            }
            None => *g *= self.pose,
        }
    }
}

/// The precomputed frames of one dyad: `A_1` (the first motion's axis frame in the
/// predecessor's frame) and its motions.
#[derive(Clone, Debug)]
pub(crate) struct DyadFrames {
    pub(crate) pre: Fixed,
    pub(crate) motions: Vec<ScrewFrame>,
}

impl DyadFrames {
    /// `A_K⁻¹ T_ij(0)`: from the last motion's axis frame to the successor's frame.
    /// `None` only for a dyad without motions, which no joint kind has
    /// (`ports::motions`).
    pub(crate) fn last_next(&self) -> Option<&Fixed> {
        self.motions.last().and_then(|m| m.next.as_ref())
    }
}

/// A frame whose z axis is the unit vector `z`, at `origin`.
fn axis_frame(z: &Vector3<f64>, origin: &Vector3<f64>) -> Pose {
    // Complete z to a right-handed orthonormal basis with the coordinate axis least
    // aligned with it.
    let a = if z.x.abs() <= z.y.abs() && z.x.abs() <= z.z.abs() {
        Vector3::x()
    } else if z.y.abs() <= z.z.abs() {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let x = (a - z * z.dot(&a)).normalize();
    let y = z.cross(&x);
    let r = nalgebra::Matrix3::from_columns(&[x, y, *z]);
    Pose::from_parts(
        Translation3::from(*origin),
        Rotation3::from_matrix_unchecked(r),
    )
}

/// The axis frame, scale and pitch of twist `xi` (5.7), (5.8).
fn screw_of(xi: &Twist) -> (Pose, f64, f64, bool) {
    let (v, w) = (linear(xi), angular(xi));
    let wn = w.norm();
    if wn < crate::tolerance::PARALLEL {
        let vn = v.norm();
        let z = if vn > 0.0 { v / vn } else { Vector3::z() };
        (axis_frame(&z, &Vector3::zeros()), vn, 0.0, true)
    } else {
        let (w, v) = (w / wn, v / wn);
        (axis_frame(&w, &w.cross(&v)), wn, w.dot(&v), false)
    }
}

fn dyad_frames(twists: &[Twist], initial: &Pose) -> DyadFrames {
    let screws: Vec<_> = twists.iter().map(screw_of).collect();
    let pre = Fixed::new(screws.first().map_or(Pose::identity(), |s| s.0));
    let motions = screws
        .iter()
        .enumerate()
        .map(|(k, &(a, scale, pitch, prismatic))| {
            let next = match screws.get(k + 1) {
                Some(b) => {
                    let x = a.inverse() * b.0;
                    let same = (x.to_homogeneous() - nalgebra::Matrix4::identity()).norm()
                        < crate::tolerance::GEOMETRY;
                    (!same).then_some(Fixed::new(x))
                }
                None => Some(Fixed::new(a.inverse() * initial)),
            };
            ScrewFrame {
                scale,
                pitch,
                prismatic,
                next,
            }
        })
        .collect();
    DyadFrames { pre, motions }
}

/// A robot built from an AIM (5.1.3): the dyads in the breadth-first order of
/// `TreeRobotKinematics` from the base, every joint's twist in its predecessor's
/// frame and every dyad's `T_ij(0)`.
#[derive(Clone, Debug)]
pub struct Model {
    base: usize,
    link_types: Vec<modrob_aim::TypeName>,
    dyads: Vec<Dyad>,
    /// For every dyad, its screw frames (the fast form of (5.12)).
    pub(crate) frames: Vec<DyadFrames>,
    /// For every dyad, the pose of its first axis frame `A_1` in the frame of the
    /// parent dyad's last axis frame (that dyad's last `next` times this dyad's
    /// `pre`), or in the base frame for a dyad at the base: the one product per joint
    /// of [`end_link_kinematics`].
    pub(crate) bridge: Vec<Fixed>,
    /// For every link, the dyads on its path from the base, base first.
    path: Vec<Vec<usize>>,
    /// For every 0-based joint (column), its position in `dyads`.
    dyad_of_joint: Vec<usize>,
    /// For every link, the dyad that reaches it (`None` for the base).
    parent: Vec<Option<usize>>,
    /// For every link, the joint variables on its path from the base, increasing.
    support: Vec<Vec<usize>>,
    /// For every link, its successors.
    children: Vec<Vec<usize>>,
    dof: usize,
    /// For every joint variable, its position limits `(lower, upper)` from the
    /// catalog's joint type (infinite where the catalog gives none).
    limits: Vec<(f64, f64)>,
    /// Whether any variable has a finite position limit.
    limited: bool,
}

impl Model {
    /// Builds the model of `aim` with its links in `catalog`, rooted at `base`
    /// (0-based link index; the base frame is the reference frame): validates the
    /// AIM, orders its dyads breadth-first from the base (5.1.3) and computes every
    /// twist from the port conversion tables (Defs. 5.1, 5.2) and every `T_ij(0)`
    /// (5.16)–(5.21).
    ///
    /// ```
    /// use modrob_aim::{Aim, Catalog};
    /// use modrob_kinematics::Model;
    /// // (5.22), the 3-DOF arm of Examples 5.6 and 5.10.
    /// let aim = Aim::parse("1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0").unwrap();
    /// let model = Model::new(&aim, &Catalog::thesis(), 0).unwrap();
    /// assert_eq!(model.dof(), 3);
    /// // Example 5.6: the twist of e2 in frame 2 is (0, l/2, 0, −1, 0, 0), l = 3.
    /// assert_eq!(model.dyad_of_joint(1).twists[0].as_slice(), &[0.0, 1.5, 0.0, -1.0, 0.0, 0.0]);
    /// ```
    pub fn new(aim: &Aim, catalog: &Catalog, base: usize) -> Result<Self, KinematicsError> {
        let m = aim.link_count();
        if base >= m {
            return Err(KinematicsError::NoSuchLink {
                link: base + 1,
                links: m,
            });
        }
        aim.validate(catalog)?;
        let vectors = aim.dyads_from(base)?;
        let mut dyads = Vec::with_capacity(vectors.len());
        let mut first_variable = vec![0usize; aim.joint_count() + 1];
        for (j, name) in aim.joint_types().iter().enumerate() {
            first_variable[j + 1] = first_variable[j] + catalog.joint(name)?.kind.dof();
        }
        for dv in &vectors {
            let jt = catalog.joint(&dv.joint_type)?;
            let li = catalog.link(&dv.predecessor_type)?;
            let lj = catalog.link(&dv.successor_type)?;
            let (ei, ej) = (dv.predecessor.entry, dv.successor.entry);
            let (pi, pj) = (&li.ports[ei.port], &lj.ports[ej.port]);
            let ki = ports::port_key(pi, ei.orientation, li.orientations);
            let kj = ports::port_key(pj, ej.orientation, lj.orientations);
            let initial = ports::initial_position(pi, &ki, pj, &kj, jt.length);
            let line = ports::connecting_line(pi);
            let motions = ports::motions(jt);
            let twists = motions
                .iter()
                .map(|&mo| ports::joint_twist(&line, mo))
                .collect();
            if !initial.translation.vector.iter().all(|x| x.is_finite()) {
                return Err(KinematicsError::Joint {
                    joint: dv.joint + 1,
                    problem: "the initial position is not finite".into(),
                });
            }
            dyads.push(Dyad {
                joint: dv.joint,
                predecessor: dv.predecessor.link,
                successor: dv.successor.link,
                ports: (ei.port, ej.port),
                joint_type: dv.joint_type.clone(),
                kind: jt.kind,
                line,
                successor_line: ports::connecting_line(pj),
                motions,
                twists,
                initial,
                first_variable: first_variable[dv.joint],
                joint_length: jt.length,
            });
        }
        let dof = first_variable[aim.joint_count()];
        let mut limits = vec![(f64::NEG_INFINITY, f64::INFINITY); dof];
        for (j, name) in aim.joint_types().iter().enumerate() {
            let l = &catalog.joint(name)?.limits;
            // The catalog refuses limits on C joints (two motions), so a joint with
            // limits has one variable.
            for v in &mut limits[first_variable[j]..first_variable[j + 1]] {
                *v = (l.lower, l.upper);
            }
        }
        let limited = limits
            .iter()
            .any(|&(lo, hi)| lo.is_finite() || hi.is_finite());
        let mut dyad_of_joint = vec![0usize; aim.joint_count()];
        let mut parent = vec![None; m];
        let mut children = vec![Vec::new(); m];
        let mut support: Vec<Vec<usize>> = vec![Vec::new(); m];
        let mut path: Vec<Vec<usize>> = vec![Vec::new(); m];
        for (k, d) in dyads.iter().enumerate() {
            dyad_of_joint[d.joint] = k;
            parent[d.successor] = Some(k);
            children[d.predecessor].push(d.successor);
            let mut s = support[d.predecessor].clone();
            s.extend(d.first_variable..d.first_variable + d.motions.len());
            s.sort_unstable();
            support[d.successor] = s;
            let mut p = path[d.predecessor].clone();
            p.push(k);
            path[d.successor] = p;
        }
        let frames: Vec<DyadFrames> = dyads
            .iter()
            .map(|d| dyad_frames(&d.twists, &d.initial))
            .collect();
        let bridge = dyads
            .iter()
            .zip(&frames)
            .map(|(d, f)| match parent[d.predecessor] {
                Some(up) => Fixed::new(
                    frames[up]
                        .last_next()
                        .map_or_else(Pose::identity, |n| n.pose)
                        * f.pre.pose,
                ),
                None => f.pre,
            })
            .collect();
        Ok(Model {
            base,
            link_types: aim.link_types().to_vec(),
            dyads,
            frames,
            bridge,
            path,
            dyad_of_joint,
            parent,
            support,
            children,
            dof,
            limits,
            limited,
        })
    }

    /// The position limits `(lower, upper)` of every joint variable (rad or length
    /// units), from the catalog's `lower`/`upper` of each joint type; infinite where
    /// the catalog gives none (the thesis' modules have none).
    pub fn position_limits(&self) -> &[(f64, f64)] {
        &self.limits
    }

    /// Whether any joint variable has a finite position limit.
    pub fn has_limits(&self) -> bool {
        self.limited
    }

    /// The joint values of `q` outside their position limits: (0-based variable,
    /// value, lower, upper). Values are compared as given (no wrapping of angles).
    pub fn limit_violations(&self, q: &[f64]) -> Vec<(usize, f64, f64, f64)> {
        outside_limits(q, self.limits.iter().copied())
    }

    /// The 0-based base link.
    pub fn base(&self) -> usize {
        self.base
    }

    /// The number of links.
    pub fn link_count(&self) -> usize {
        self.link_types.len()
    }

    /// The number of joints (AIM columns).
    pub fn joint_count(&self) -> usize {
        self.dyads.len()
    }

    /// The degrees of freedom: the length of a joint-variable vector.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// The link types, by 0-based link.
    pub fn link_types(&self) -> &[modrob_aim::TypeName] {
        &self.link_types
    }

    /// The dyads in breadth-first order from the base (5.1.3).
    pub fn dyads(&self) -> &[Dyad] {
        &self.dyads
    }

    /// The dyad of 0-based joint `j`. Panics when `j ≥ joint_count()`.
    pub fn dyad_of_joint(&self, j: usize) -> &Dyad {
        &self.dyads[self.dyad_of_joint[j]]
    }

    /// The dyad that reaches 0-based link `i` from its predecessor (`None` for the
    /// base or an out-of-range link).
    pub fn parent_dyad(&self, i: usize) -> Option<&Dyad> {
        self.parent
            .get(i)
            .copied()
            .flatten()
            .map(|k| &self.dyads[k])
    }

    /// The successors of 0-based link `i`.
    pub fn children(&self, i: usize) -> &[usize] {
        self.children.get(i).map_or(&[], Vec::as_slice)
    }

    /// The dyads (indices into [`Model::dyads`]) on the path from the base to 0-based
    /// link `i`, base first. Panics when `i ≥ link_count()`.
    pub(crate) fn path(&self, i: usize) -> &[usize] {
        &self.path[i]
    }

    /// The joint variables on the path from the base to 0-based link `i`.
    pub fn support(&self, i: usize) -> &[usize] {
        self.support.get(i).map_or(&[], Vec::as_slice)
    }

    /// The pendant (end) links of the tree (5.1.3): links other than the base with
    /// no successor, in increasing order.
    pub fn end_links(&self) -> Vec<usize> {
        (0..self.link_count())
            .filter(|&i| i != self.base && self.children[i].is_empty())
            .collect()
    }

    /// Checks a link index.
    pub fn check_link(&self, link: usize) -> Result<(), KinematicsError> {
        if link < self.link_count() {
            Ok(())
        } else {
            Err(KinematicsError::NoSuchLink {
                link: link + 1,
                links: self.link_count(),
            })
        }
    }

    /// Checks a joint-variable vector: its length and that every value is finite.
    pub fn check_variables(&self, q: &[f64]) -> Result<(), KinematicsError> {
        if q.len() != self.dof {
            return Err(KinematicsError::WrongDof {
                found: q.len(),
                expected: self.dof,
                joints: self.joint_count(),
            });
        }
        finite_joint_values(q)
    }

    /// A variable vector's natural range for sampling: `[−π, π]` for rotations,
    /// `[−JointLength, JointLength]` for translations, each cut to the variable's
    /// position limits where the catalog gives them.
    pub fn variable_ranges(&self) -> Vec<(f64, f64)> {
        let mut r = vec![(0.0, 0.0); self.dof];
        for d in &self.dyads {
            for (k, mo) in d.motions.iter().enumerate() {
                let v = d.first_variable + k;
                let (lo, hi) = match mo {
                    Motion::Prismatic => (-d.joint_length.max(1.0), d.joint_length.max(1.0)),
                    _ => (-std::f64::consts::PI, std::f64::consts::PI),
                };
                let (l, u) = self.limits[v];
                // Limits outside the natural range: a range as wide inside them.
                r[v] = if l > hi {
                    (l, u.min(l + (hi - lo)))
                } else if u < lo {
                    (l.max(u - (hi - lo)), u)
                } else {
                    (lo.max(l), hi.min(u))
                };
            }
        }
        r
    }
}

/// The values of `q` outside their `(lower, upper)` limits: (0-based variable, value,
/// lower, upper). One check for AIM models and assemblies.
pub(crate) fn outside_limits(
    q: &[f64],
    limits: impl Iterator<Item = (f64, f64)>,
) -> Vec<(usize, f64, f64, f64)> {
    q.iter()
        .zip(limits)
        .enumerate()
        .filter(|(_, (x, (lo, hi)))| **x < *lo || **x > *hi)
        .map(|(i, (x, (lo, hi)))| (i, *x, lo, hi))
        .collect()
}

/// Moves every value of `q` into its `(lower, upper)` limits (the nearest point of
/// the box); whether any moved. The projection of [`crate::ik::IkModel::project`].
pub(crate) fn clamp_into(q: &mut [f64], limits: impl Iterator<Item = (f64, f64)>) -> bool {
    let mut moved = false;
    for (x, (lo, hi)) in q.iter_mut().zip(limits) {
        let y = x.clamp(lo, hi);
        moved |= y != *x;
        *x = y;
    }
    moved
}

/// The angle `x` wrapped into (−π, π] where the wrapped value lies within
/// `[lo, hi]` (always, without limits); else `x` unchanged.
pub(crate) fn wrap_within(x: &mut f64, lo: f64, hi: f64) {
    use std::f64::consts::PI;
    let y = (*x + PI).rem_euclid(2.0 * PI) - PI;
    let y = if y <= -PI { y + 2.0 * PI } else { y };
    if (lo..=hi).contains(&y) {
        *x = y;
    }
}

/// Every joint value of `q` finite, or [`KinematicsError::NotFinite`] naming the first
/// that is not (1-based).
pub(crate) fn finite_joint_values(q: &[f64]) -> Result<(), KinematicsError> {
    match q.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(KinematicsError::NotFinite {
            what: "joint value",
            index: i + 1,
            value: q[i],
        }),
        None => Ok(()),
    }
}

/// The workspace of a [`Model`] (or of another [`IkModel`]: the frames of an
/// assembly): every link's pose and every joint's twist in the
/// base frame after [`forward_kinematics`], the last Jacobian computed, and IK
/// scratch. Built once with [`Data::new`]; algorithms overwrite it in place.
#[derive(Clone, Debug)]
pub struct Data {
    /// `T_bi` of every link (0-based), base frame = reference frame (5.1.3).
    pub poses: Vec<Pose>,
    /// Column `k`: the twist of joint variable `k` in the base frame, `ξ_b = Ad_{T_bi} ξ_ij`
    /// (5.25), for all joints of the tree.
    pub twists: Matrix6xX<f64>,
    /// The last Jacobian computed (spatial, body or end-link, 6 × dof).
    pub jacobian: Matrix6xX<f64>,
    pub(crate) q: Vec<f64>,
    pub(crate) q_trial: Vec<f64>,
    pub(crate) q_best: Vec<f64>,
    pub(crate) step: Vec<f64>,
}

impl Data {
    /// A workspace sized for `model` (an AIM's [`Model`], or any other
    /// [`IkModel`]: one pose per frame, one twist per joint variable), poses at
    /// identity.
    pub fn new<M: IkModel + ?Sized>(model: &M) -> Self {
        let n = model.dof();
        Data {
            poses: vec![Pose::identity(); model.frame_count()],
            twists: Matrix6xX::zeros(n),
            jacobian: Matrix6xX::zeros(n),
            q: vec![0.0; n],
            q_trial: vec![0.0; n],
            q_best: vec![0.0; n],
            step: vec![0.0; n],
        }
    }

    /// Makes this a workspace of `model` ([`Data::new`]) unless it is one already
    /// (its buffers of the sizes `model` needs).
    pub(crate) fn fit<M: IkModel + ?Sized>(&mut self, model: &M) {
        let n = model.dof();
        if self.poses.len() != model.frame_count() || self.twists.ncols() != n || self.q.len() != n
        {
            *self = Data::new(model);
        }
    }

    /// The pose of 0-based link `i` after the last [`forward_kinematics`].
    pub fn pose(&self, i: usize) -> Option<&Pose> {
        self.poses.get(i)
    }

    /// The origin of 0-based link `i`'s frame.
    pub fn origin(&self, i: usize) -> Option<Vector3<f64>> {
        self.poses.get(i).map(|p| p.translation.vector)
    }
}

/// Eq. (5.12): the forward transformation of one dyad,
/// `T_ij(θ) = e^{ξ̂_ij θ} T_ij(0)` (for a C joint, the product of its two
/// exponentials). `values` are the dyad's own joint values.
pub fn dyad_transform(dyad: &Dyad, values: &[f64]) -> Pose {
    let mut g = Pose::identity();
    for (xi, &t) in dyad.twists.iter().zip(values) {
        g *= exp_twist(xi, t);
    }
    g * dyad.initial
}

/// `TreeRobotKinematics` and `ForwardTransform` (5.1.3): the pose `T_bi` of every
/// link relative to the base frame under joint values `q` (in AIM column order), and
/// every joint's twist in the base frame (5.25), written into `data`. Breadth first
/// from the base: `T_bj = T_bi e^{ξ̂_ij θ_ij} T_ij(0)`, each exponential evaluated
/// in its axis frame (`A Rz(θ) A⁻¹`, precomputed in [`Model::new`]: one sine and
/// cosine, two pose products per joint). The twist of degree of freedom `k` of a
/// dyad is `Ad_{T_bi e^{ξ̂_1θ_1}⋯e^{ξ̂_{k−1}θ_{k−1}}} ξ_k`, the column of the
/// product-of-exponentials Jacobian (5.25). Does not allocate.
///
/// ```
/// use modrob_aim::{Aim, Catalog};
/// use modrob_kinematics::{forward_kinematics, Data, Model};
/// let aim = Aim::parse("1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0").unwrap();
/// let model = Model::new(&aim, &Catalog::thesis(), 0).unwrap();
/// let mut data = Data::new(&model);
/// // Example 5.10's posture {0, −π/6, 0}.
/// forward_kinematics(&model, &mut data, &[0.0, -std::f64::consts::FRAC_PI_6, 0.0]).unwrap();
/// assert_eq!(data.poses.len(), 4);
/// assert!(forward_kinematics(&model, &mut data, &[0.0, f64::NAN, 0.0]).is_err());
/// ```
pub fn forward_kinematics(
    model: &Model,
    data: &mut Data,
    q: &[f64],
) -> Result<(), KinematicsError> {
    model.check_variables(q)?;
    data.fit(model);
    data.poses[model.base] = Pose::identity();
    for (d, f) in model.dyads.iter().zip(&model.frames) {
        // g = T_bi A_1; then per motion: the base-frame twist, the screw and the next
        // frame.
        let mut g = data.poses[d.predecessor];
        f.pre.apply(&mut g);
        for (k, m) in f.motions.iter().enumerate() {
            let col = d.first_variable + k;
            screw_motion(&mut g, m, q[col], &mut data.twists, col);
            if let Some(n) = &m.next {
                n.apply(&mut g);
            }
        }
        data.poses[d.successor] = g;
    }
    Ok(())
}

/// One motion of (5.12) in its axis frame `g` (base-frame pose of the motion's axis
/// frame): writes the base-frame twist `Ad_g (h s e_z, s e_z)` (or `(s e_z, 0)`) of
/// (5.25) into column `col` of `twists`, then applies the screw `Rz(sθ) Tz(hsθ)` (or
/// `Tz(sθ)`) to `g`: one sine and cosine.
#[inline(always)]
fn screw_motion(g: &mut Pose, m: &ScrewFrame, value: f64, twists: &mut Matrix6xX<f64>, col: usize) {
    let z = g.rotation.matrix().column(2).into_owned();
    let xb = if m.prismatic {
        twist(z * m.scale, Vector3::zeros())
    } else {
        let p = g.translation.vector;
        twist((p.cross(&z) + z * m.pitch) * m.scale, z * m.scale)
    };
    twists.fixed_view_mut::<6, 1>(0, col).copy_from(&xb);
    let t = value * m.scale;
    if m.prismatic {
        g.translation.vector += z * t;
    } else {
        let (s, c) = crate::trig::sin_cos(t);
        let r = g.rotation.matrix_mut_unchecked();
        for row in 0..3 {
            let (x, y) = (r[(row, 0)], r[(row, 1)]);
            r[(row, 0)] = c * x + s * y;
            r[(row, 1)] = c * y - s * x;
        }
        if m.pitch != 0.0 {
            g.translation.vector += z * (m.pitch * t);
        }
    }
}

/// [`forward_kinematics`] of one link only (what the inverse kinematics evaluates):
/// the pose `T_b,end` of 0-based link `end` (into `data.poses[end]`) and the
/// base-frame twists (5.25) of the joints on its path from the base (into their
/// columns of `data.twists`), with one pose product per joint instead of two — the
/// link frames between are skipped (each dyad's last `next` is folded into its
/// child's first axis frame, [`Model::new`]). The other poses and twists in `data`
/// are left as they were. Agrees with [`forward_kinematics`] to rounding. Does not
/// allocate (unless `data` is not sized for `model`).
///
/// ```
/// use modrob_aim::{Aim, Catalog};
/// use modrob_kinematics::{end_link_kinematics, forward_kinematics, Data, Model};
/// let aim = Aim::parse("1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0").unwrap();
/// let model = Model::new(&aim, &Catalog::thesis(), 0).unwrap();
/// let (mut a, mut b) = (Data::new(&model), Data::new(&model));
/// let q = [0.3, -0.5, 0.8];
/// end_link_kinematics(&model, &mut a, &q, 3).unwrap();
/// forward_kinematics(&model, &mut b, &q).unwrap();
/// let d = a.poses[3].to_homogeneous() - b.poses[3].to_homogeneous();
/// assert!(d.norm() < 1e-12);
/// assert!(end_link_kinematics(&model, &mut a, &q, 4).is_err());
/// ```
pub fn end_link_kinematics(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    end: usize,
) -> Result<(), KinematicsError> {
    model.check_link(end)?;
    model.check_variables(q)?;
    data.fit(model);
    end_link_kinematics_unchecked(model, data, q, end);
    Ok(())
}

/// [`end_link_kinematics`] without its checks: `end` must be a link, `q` must pass
/// [`Model::check_variables`] and `data` must be sized for `model`.
pub(crate) fn end_link_kinematics_unchecked(model: &Model, data: &mut Data, q: &[f64], end: usize) {
    let path = &model.path[end];
    let mut g = Pose::identity();
    for &k in path {
        let (d, f) = (&model.dyads[k], &model.frames[k]);
        model.bridge[k].apply(&mut g);
        let last = f.motions.len().saturating_sub(1);
        for (i, m) in f.motions.iter().enumerate() {
            let col = d.first_variable + i;
            screw_motion(&mut g, m, q[col], &mut data.twists, col);
            if i < last {
                if let Some(n) = &m.next {
                    n.apply(&mut g);
                }
            }
        }
    }
    if let Some(n) = path.last().and_then(|&k| model.frames[k].last_next()) {
        n.apply(&mut g);
    }
    data.poses[end] = g;
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, UnitQuaternion};

    fn pose(r: Matrix3<f64>, t: [f64; 3]) -> Pose {
        Pose::from_parts(
            Translation3::new(t[0], t[1], t[2]),
            Rotation3::from_matrix_unchecked(r),
        )
    }

    /// A signed permutation is applied by moving columns, to the bit what the full
    /// product gives; any other rotation takes the full product.
    #[test]
    fn fixed_poses_multiply_as_poses() {
        let g = Pose::from_parts(
            Translation3::new(0.3, -1.7, 2.2),
            UnitQuaternion::from_euler_angles(0.4, -1.1, 2.9).to_rotation_matrix(),
        );
        let signed = Matrix3::new(0.0, 0.0, -1.0, 1.0, 0.0, 0.0, 0.0, -1.0, 0.0);
        let f = Fixed::new(pose(signed, [1.5, -2.0, 0.25]));
        assert_eq!(f.permutation, Some([(1, 1.0), (2, -1.0), (0, -1.0)]));
        let mut a = g;
        f.apply(&mut a);
        assert_eq!(a.to_homogeneous(), (g * f.pose).to_homogeneous());
        let oblique = Rotation3::from_euler_angles(0.2, 0.0, 0.0).into_inner();
        let f = Fixed::new(pose(oblique, [1.0, 0.0, 0.0]));
        assert!(f.permutation.is_none());
        let mut b = g;
        f.apply(&mut b);
        assert_eq!(b.to_homogeneous(), (g * f.pose).to_homogeneous());
        // Nearly a permutation is not one.
        let mut near = signed;
        near[(1, 0)] = 1.0 - f64::EPSILON;
        assert!(Fixed::new(pose(near, [0.0; 3])).permutation.is_none());
    }
}
