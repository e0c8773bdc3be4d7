//! The kinematic model of a tree AIM and its workspace, as Pinocchio separates them
//! (`../shared/docs/style.md`): a [`Model`] is built once from an AIM, a catalog and
//! a base link and never changes; a [`Data`] holds every result and scratch buffer,
//! so evaluating allocates nothing. Share one model across threads and give each
//! thread its own data.
//!
//! Joint variables are ordered by AIM column: joint `e_1`'s value first; a C joint
//! takes two values, its rotation then its translation.

use crate::error::KinematicsError;
use crate::ports::{self, Line, Motion};
use crate::se3::{exp_twist, transform_twist, Pose, Twist};
use modrob_aim::{Aim, Catalog, JointKind};
use nalgebra::{Matrix6xX, Vector3};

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
    /// The joint type's name.
    pub joint_type: String,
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

/// A robot built from an AIM (5.1.3): the dyads in the breadth-first order of
/// `TreeRobotKinematics` from the base, every joint's twist in its predecessor's
/// frame and every dyad's `T_ij(0)`.
#[derive(Clone, Debug)]
pub struct Model {
    base: usize,
    link_types: Vec<String>,
    dyads: Vec<Dyad>,
    /// For every 0-based joint (column), its position in `dyads`.
    dyad_of_joint: Vec<usize>,
    /// For every link, the dyad that reaches it (`None` for the base).
    parent: Vec<Option<usize>>,
    /// For every link, the joint variables on its path from the base, increasing.
    support: Vec<Vec<usize>>,
    /// For every link, its successors.
    children: Vec<Vec<usize>>,
    dof: usize,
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
                joint_type: jt.name.clone(),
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
        let mut dyad_of_joint = vec![0usize; aim.joint_count()];
        let mut parent = vec![None; m];
        let mut children = vec![Vec::new(); m];
        let mut support: Vec<Vec<usize>> = vec![Vec::new(); m];
        for (k, d) in dyads.iter().enumerate() {
            dyad_of_joint[d.joint] = k;
            parent[d.successor] = Some(k);
            children[d.predecessor].push(d.successor);
            let mut s = support[d.predecessor].clone();
            s.extend(d.first_variable..d.first_variable + d.motions.len());
            s.sort_unstable();
            support[d.successor] = s;
        }
        Ok(Model {
            base,
            link_types: aim.link_types().to_vec(),
            dyads,
            dyad_of_joint,
            parent,
            support,
            children,
            dof: first_variable[aim.joint_count()],
        })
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
    pub fn link_types(&self) -> &[String] {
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
        match q.iter().position(|x| !x.is_finite()) {
            Some(i) => Err(KinematicsError::NotFinite {
                what: "joint value",
                index: i + 1,
                value: q[i],
            }),
            None => Ok(()),
        }
    }

    /// A variable vector's natural range for sampling: `[−π, π]` for rotations,
    /// `[−JointLength, JointLength]` for translations.
    pub fn variable_ranges(&self) -> Vec<(f64, f64)> {
        let mut r = vec![(0.0, 0.0); self.dof];
        for d in &self.dyads {
            for (k, mo) in d.motions.iter().enumerate() {
                r[d.first_variable + k] = match mo {
                    Motion::Prismatic => (-d.joint_length.max(1.0), d.joint_length.max(1.0)),
                    _ => (-std::f64::consts::PI, std::f64::consts::PI),
                };
            }
        }
        r
    }
}

/// The workspace of a [`Model`]: every link's pose and every joint's twist in the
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
    /// A workspace sized for `model`, poses at identity.
    pub fn new(model: &Model) -> Self {
        let n = model.dof();
        Data {
            poses: vec![Pose::identity(); model.link_count()],
            twists: Matrix6xX::zeros(n),
            jacobian: Matrix6xX::zeros(n),
            q: vec![0.0; n],
            q_trial: vec![0.0; n],
            q_best: vec![0.0; n],
            step: vec![0.0; n],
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
/// from the base: `T_bj = T_bi e^{ξ̂_ij θ_ij} T_ij(0)`. Does not allocate.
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
    if data.poses.len() != model.link_count() || data.twists.ncols() != model.dof() {
        *data = Data::new(model);
    }
    data.poses[model.base] = Pose::identity();
    for d in &model.dyads {
        let t_bi = data.poses[d.predecessor];
        let mut g = t_bi;
        for (k, xi) in d.twists.iter().enumerate() {
            let col = d.first_variable + k;
            let xb = transform_twist(&t_bi, xi);
            data.twists.fixed_view_mut::<6, 1>(0, col).copy_from(&xb);
            g *= exp_twist(xi, q[col]);
        }
        data.poses[d.successor] = g * d.initial;
    }
    Ok(())
}
