//! Inverse dynamics of any tree of rigid bodies: the recursive Newton–Euler
//! algorithm (τ for q, q̇, q̈ and gravity), the generalized gravity g(q) and the
//! joint-space inertia matrix M(q) by the composite-rigid-body algorithm
//! (Featherstone, *Rigid Body Dynamics Algorithms*, 2008, Tables 5.1 and 6.2), on the
//! Model/Data split: a [`DynamicsModel`] is built once and never changes, a
//! [`DynamicsData`] holds every per-body buffer, allocated once, so evaluating
//! allocates nothing.
//!
//! Both forward models lower into the one [`DynamicsModel`], so there is one
//! dynamics code: a list of moving bodies, parents before children, each with its
//! parent body (or the fixed world), the fixed placement of its joint frame in the
//! parent body's frame, the joint's motion along the joint frame's `z` (a turn, a
//! translation, or both for a screw), the index of its joint variable, and its
//! spatial inertia in its own (joint) frame — with the masses of every rigid part that
//! rides on it merged in.
//!
//! - [`DynamicsModel::from_model`]: an AIM over a catalog whose link types carry
//!   masses. Each degree of freedom of a dyad is one body whose frame is the motion's
//!   axis frame (the fast form of (5.12) that [`crate::forward_kinematics`]
//!   evaluates); a link's inertia rides on the last motion of the dyad that reaches
//!   it; a C joint's first motion is a massless body.
//! - [`DynamicsModel::from_assembly`]: an assembly of a module database; each module
//!   joint is one body whose frame is the joint frame, every module body rides on the
//!   nearest joint between it and the base connector (or on the world, then it does
//!   not move).
//!
//! Conventions: spatial vectors are `(linear, angular)` as twists are (5.7), in the
//! moving body's own frame (as Pinocchio's `LOCAL` frame); gravity is a vector in the
//! world frame (the base link's frame of an AIM; the frame of `basePose` of an
//! assembly); joint variables follow the kinematics' order (AIM columns; an
//! assembly's `moduleOrder`).

use crate::error::KinematicsError;
use crate::model::Model;
use crate::se3::{skew, Pose};
use modrob_aim::module::JointLimits;
use nalgebra::{DMatrix, Matrix3, Vector3};

/// A spatial vector `(linear, angular)`: a twist, a spatial acceleration or (as a
/// wrench) a force and a moment.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Spatial {
    /// Linear part (velocity of the frame origin; force).
    pub linear: Vector3<f64>,
    /// Angular part (angular velocity; moment about the frame origin).
    pub angular: Vector3<f64>,
}

impl Spatial {
    /// The zero vector.
    pub fn zero() -> Self {
        Spatial {
            linear: Vector3::zeros(),
            angular: Vector3::zeros(),
        }
    }

    /// A motion written in the parent frame, written in the frame of `g` (the child's
    /// pose in the parent): `Ad_g⁻¹ ξ` (5.68).
    #[inline(always)]
    fn motion_to_child(&self, g: &Pose) -> Spatial {
        let r = g.rotation.matrix();
        let lin = self.linear - g.translation.vector.cross(&self.angular);
        Spatial {
            linear: r.tr_mul(&lin),
            angular: r.tr_mul(&self.angular),
        }
    }

    /// A force written in the frame of `g`, written in the parent frame: the dual
    /// of the adjoint, `Ad_g⁻ᵀ f` (force `R f`, moment `R n + p × R f`).
    #[inline(always)]
    fn force_to_parent(&self, g: &Pose) -> Spatial {
        let f = g.rotation * self.linear;
        Spatial {
            linear: f,
            angular: g.rotation * self.angular + g.translation.vector.cross(&f),
        }
    }

    /// The motion cross product `self ×ₘ m`, `(w × u + v × ω_m, w × ω_m)`
    /// (Featherstone (2.31)), for `self = (v, w)`, `m = (u, ω_m)`.
    #[inline(always)]
    fn cross_motion(&self, m: &Spatial) -> Spatial {
        Spatial {
            linear: self.angular.cross(&m.linear) + self.linear.cross(&m.angular),
            angular: self.angular.cross(&m.angular),
        }
    }

    /// The force cross product `self ×* f`, `(w × f, w × n + v × f)` (Featherstone
    /// (2.32)), for `self = (v, w)`, `f = (f, n)`.
    #[inline(always)]
    fn cross_force(&self, f: &Spatial) -> Spatial {
        Spatial {
            linear: self.angular.cross(&f.linear),
            angular: self.angular.cross(&f.angular) + self.linear.cross(&f.linear),
        }
    }
}

impl std::ops::Add for Spatial {
    type Output = Spatial;
    #[inline(always)]
    fn add(self, o: Spatial) -> Spatial {
        Spatial {
            linear: self.linear + o.linear,
            angular: self.angular + o.angular,
        }
    }
}

impl std::ops::AddAssign for Spatial {
    #[inline(always)]
    fn add_assign(&mut self, o: Spatial) {
        self.linear += o.linear;
        self.angular += o.angular;
    }
}

/// The spatial inertia of a rigid body (Featherstone 2.13), about the origin of the
/// frame it is written in: mass `m`, first moment `h = m c` (`c` the centre of
/// mass) and rotational inertia `J` about the origin (`J = I_c − m S(c)²`, the
/// parallel-axis theorem). Sums of inertias in one frame are sums of their parts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialInertia {
    /// Mass.
    pub mass: f64,
    /// First moment of mass `m c` about the origin.
    pub first_moment: Vector3<f64>,
    /// Rotational inertia about the origin.
    pub rotational: Matrix3<f64>,
}

impl SpatialInertia {
    /// No mass.
    pub fn zero() -> Self {
        SpatialInertia {
            mass: 0.0,
            first_moment: Vector3::zeros(),
            rotational: Matrix3::zeros(),
        }
    }

    /// A body of `mass` with centre of mass `com` and inertia `inertia` about the
    /// centre of mass (the form module databases and URDF give).
    pub fn from_com(mass: f64, com: &Vector3<f64>, inertia: &Matrix3<f64>) -> Self {
        let s = skew(com);
        SpatialInertia {
            mass,
            first_moment: com * mass,
            rotational: inertia - s * s * mass,
        }
    }

    /// The inertia of a module body ([`modrob_aim::module::Inertia`]).
    pub fn of(i: &modrob_aim::module::Inertia) -> Self {
        Self::from_com(i.mass, &i.com, &i.inertia)
    }

    /// The centre of mass (the origin for a massless body).
    pub fn com(&self) -> Vector3<f64> {
        if self.mass > 0.0 {
            self.first_moment / self.mass
        } else {
            Vector3::zeros()
        }
    }

    /// The same body written in the frame in which the current frame sits at `g`:
    /// `h' = R h + m p`, `J' = R J Rᵀ − S(Rh) S(p) − S(p) S(Rh) − m S(p)²`.
    #[inline(always)]
    pub fn transformed(&self, g: &Pose) -> SpatialInertia {
        let r = g.rotation.matrix();
        let p = g.translation.vector;
        let rh = r * self.first_moment;
        // S(a) S(b) = b aᵀ − (a·b) I: the three skew products as outer products
        let diagonal = 2.0 * rh.dot(&p) + self.mass * p.norm_squared();
        let cross = p * rh.transpose();
        let mut rotational = r * self.rotational * r.transpose()
            - cross
            - cross.transpose()
            - p * p.transpose() * self.mass;
        for k in 0..3 {
            rotational[(k, k)] += diagonal;
        }
        SpatialInertia {
            mass: self.mass,
            first_moment: rh + p * self.mass,
            rotational,
        }
    }

    /// The momentum `I ξ` of the body moving with twist `ξ = (v, w)`:
    /// `(m v − h × w, J w + h × v)`.
    #[inline(always)]
    pub fn apply(&self, m: &Spatial) -> Spatial {
        Spatial {
            linear: m.linear * self.mass - self.first_moment.cross(&m.angular),
            angular: self.rotational * m.angular + self.first_moment.cross(&m.linear),
        }
    }
}

impl std::ops::AddAssign for SpatialInertia {
    fn add_assign(&mut self, o: SpatialInertia) {
        self.mass += o.mass;
        self.first_moment += o.first_moment;
        self.rotational += o.rotational;
    }
}

/// The motion of a joint along the `z` axis of its frame at unit joint speed: a turn
/// at rate `angular` and a translation at rate `linear` (a revolute joint
/// `(0, 1)`, a prismatic `(1, 0)`, a screw of pitch `h` `(h, 1)`, each scaled by the
/// twist's magnitude as in (5.8)). Its motion subspace, in the joint's frame, is
/// `S = (linear e_z, angular e_z)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointAxis {
    /// Translation along `z` per unit of the joint variable.
    pub linear: f64,
    /// Rotation about `z` per unit of the joint variable.
    pub angular: f64,
}

impl JointAxis {
    /// `S q̇`: the joint's twist at speed `qd`, in its own frame.
    #[inline(always)]
    fn twist(&self, qd: f64) -> Spatial {
        Spatial {
            linear: Vector3::new(0.0, 0.0, self.linear * qd),
            angular: Vector3::new(0.0, 0.0, self.angular * qd),
        }
    }

    /// `Sᵀ f`: the generalized force of a wrench on the body.
    #[inline(always)]
    fn project(&self, f: &Spatial) -> f64 {
        self.linear * f.linear.z + self.angular * f.angular.z
    }

    /// `placement · Rz(angular q) · Tz(linear q)`: the body's pose in its parent
    /// body's frame.
    #[inline(always)]
    fn pose(&self, placement: &Pose, q: f64) -> Pose {
        let mut g = *placement;
        let r = g.rotation.matrix_mut_unchecked();
        if self.angular != 0.0 {
            let (s, c) = crate::trig::sin_cos(self.angular * q);
            for row in 0..3 {
                let (x, y) = (r[(row, 0)], r[(row, 1)]);
                r[(row, 0)] = c * x + s * y;
                r[(row, 1)] = c * y - s * x;
            }
        }
        if self.linear != 0.0 {
            let z = r.column(2).into_owned();
            g.translation.vector += z * (self.linear * q);
        }
        g
    }
}

/// One moving body of a [`DynamicsModel`].
#[derive(Clone, Debug, PartialEq)]
pub struct DynamicsBody {
    /// The body it is carried by (an index into [`DynamicsModel::bodies`], smaller
    /// than its own), or `None` for the fixed world.
    pub parent: Option<usize>,
    /// The joint frame in the parent body's frame at joint position 0.
    pub placement: Pose,
    /// The joint's motion along the joint frame's `z`.
    pub axis: JointAxis,
    /// The index of its joint variable in `q`.
    pub variable: usize,
    /// The spatial inertia of everything rigidly attached to the body, in its frame.
    pub inertia: SpatialInertia,
}

/// The common description both forward models lower into: moving bodies, parents
/// before children, one joint variable each (see the module documentation). Build
/// it once; evaluate it with a [`DynamicsData`].
#[derive(Clone, Debug, PartialEq)]
pub struct DynamicsModel {
    bodies: Vec<DynamicsBody>,
    /// For every joint variable, the body it drives.
    body_of: Vec<usize>,
    /// For every joint variable, its limits (none unless set by
    /// [`DynamicsModel::with_limits`]; the two constructors from robots set them).
    limits: Vec<JointLimits>,
}

/// One joint value outside its limit, found by [`DynamicsModel::limit_violations`].
#[derive(Clone, Debug, PartialEq)]
pub struct LimitViolation {
    /// The 0-based joint variable.
    pub variable: usize,
    /// Which limit: `"position"` (below `lower` or above `upper`), `"velocity"` (|q̇|
    /// above `velocity`) or `"torque"` (|τ| above `torque`).
    pub kind: &'static str,
    /// The value.
    pub value: f64,
    /// The bound it passes (`lower` or `upper` for a position, else the magnitude).
    pub limit: f64,
}

impl DynamicsModel {
    /// The model of `bodies`, checked: every parent comes before its child, and the
    /// variables are `0, 1, …, n − 1` in some order, each used once.
    pub fn new(bodies: Vec<DynamicsBody>) -> Result<Self, KinematicsError> {
        let n = bodies.len();
        let mut body_of = vec![usize::MAX; n];
        let bad = |problem: String| KinematicsError::Dynamics { problem };
        for (i, b) in bodies.iter().enumerate() {
            if b.parent.is_some_and(|p| p >= i) {
                return Err(bad(format!(
                    "body {} has parent {}: parents must come before their children",
                    i + 1,
                    b.parent.map_or(0, |p| p + 1)
                )));
            }
            match body_of.get_mut(b.variable) {
                Some(slot) if *slot == usize::MAX => *slot = i,
                Some(_) => {
                    return Err(bad(format!(
                        "joint variable {} drives two bodies",
                        b.variable + 1
                    )))
                }
                None => {
                    return Err(bad(format!(
                        "body {} has joint variable {}; the model has {n} variables",
                        i + 1,
                        b.variable + 1
                    )))
                }
            }
            let finite = b.inertia.mass.is_finite()
                && b.inertia.first_moment.iter().all(|x| x.is_finite())
                && b.inertia.rotational.iter().all(|x| x.is_finite())
                && b.placement.translation.vector.iter().all(|x| x.is_finite())
                && b.axis.linear.is_finite()
                && b.axis.angular.is_finite();
            if !finite {
                return Err(bad(format!(
                    "body {} has a number that is not finite",
                    i + 1
                )));
            }
        }
        let limits = vec![JointLimits::none(); n];
        Ok(DynamicsModel {
            bodies,
            body_of,
            limits,
        })
    }

    /// This model with the joint limits `limits`, one per variable (error on a wrong
    /// count).
    pub fn with_limits(mut self, limits: Vec<JointLimits>) -> Result<Self, KinematicsError> {
        if limits.len() != self.dof() {
            return Err(KinematicsError::Dynamics {
                problem: format!(
                    "{} joint limits given for {} joint variables",
                    limits.len(),
                    self.dof()
                ),
            });
        }
        self.limits = limits;
        Ok(self)
    }

    /// The limits of every joint variable (position, velocity, acceleration, torque;
    /// infinite where none is given).
    pub fn limits(&self) -> &[JointLimits] {
        &self.limits
    }

    /// The values of a state and its joint forces outside the joints' limits
    /// (#22 item 2): positions `q` outside `[lower, upper]`, speeds `|q̇|` above
    /// `velocity`, forces `|τ|` above `torque`, in variable order (position, then
    /// velocity, then torque for each). The slices must be `dof()` long (shorter ones
    /// are read as far as they go).
    pub fn limit_violations(&self, q: &[f64], qd: &[f64], tau: &[f64]) -> Vec<LimitViolation> {
        let mut out = Vec::new();
        for (v, l) in self.limits.iter().enumerate() {
            let mut push = |kind, value, limit| {
                out.push(LimitViolation {
                    variable: v,
                    kind,
                    value,
                    limit,
                })
            };
            if let Some(&x) = q.get(v) {
                if x < l.lower {
                    push("position", x, l.lower);
                } else if x > l.upper {
                    push("position", x, l.upper);
                }
            }
            if let Some(&x) = qd.get(v) {
                if x.abs() > l.velocity {
                    push("velocity", x, l.velocity);
                }
            }
            if let Some(&x) = tau.get(v) {
                if x.abs() > l.torque {
                    push("torque", x, l.torque);
                }
            }
        }
        out
    }

    /// The dynamics of an AIM robot (see the module documentation): one body per
    /// degree of freedom of every dyad, on the frames [`crate::forward_kinematics`]
    /// evaluates (5.12), each link type's `inertia` from `catalog` (the one the model
    /// was built over) riding on the last motion of the dyad that reaches the link;
    /// the base link does not move. Errors when no moving link's type carries a mass.
    ///
    /// ```
    /// use modrob_aim::{module::Inertia, Aim, Catalog};
    /// use modrob_kinematics::dynamics::{generalized_gravity, DynamicsData, DynamicsModel};
    /// use modrob_kinematics::Model;
    /// use nalgebra::{Matrix3, Vector3};
    /// let mut catalog = Catalog::thesis();
    /// // A 2 kg prism, its mass at its centre.
    /// let l = catalog.links.iter_mut().find(|l| l.name == "L").unwrap();
    /// l.inertia = Some(Inertia { mass: 2.0, com: Vector3::zeros(), inertia: Matrix3::identity() * 0.1 });
    /// // (5.22), the 3-DOF arm of Examples 5.6 and 5.10.
    /// let aim = Aim::parse("1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0").unwrap();
    /// let model = Model::new(&aim, &catalog, 0).unwrap();
    /// let dynamics = DynamicsModel::from_model(&model, &catalog).unwrap();
    /// let mut data = DynamicsData::new(&dynamics);
    /// let g = generalized_gravity(&dynamics, &mut data, &[0.0; 3], &Vector3::new(0.0, 0.0, -9.81)).unwrap();
    /// assert_eq!(g.len(), 3);
    /// assert!(DynamicsModel::from_model(&model, &Catalog::thesis()).is_err());
    /// ```
    pub fn from_model(
        model: &Model,
        catalog: &modrob_aim::Catalog,
    ) -> Result<Self, KinematicsError> {
        let (dynamics, massive) = Self::lower_model(model, catalog)?;
        if !massive && model.dof() > 0 {
            return Err(KinematicsError::Dynamics {
                problem: "no moving link carries a mass: give the catalog's link types `mass`, `com` and `inertia`".into(),
            });
        }
        Ok(dynamics)
    }

    /// [`DynamicsModel::from_model`], also when no link type carries a mass (then
    /// every body is massless and only a [`Payload`] loads the joints): what a task
    /// that holds a load needs of the thesis' massless catalog.
    pub fn from_model_any_mass(
        model: &Model,
        catalog: &modrob_aim::Catalog,
    ) -> Result<Self, KinematicsError> {
        Ok(Self::lower_model(model, catalog)?.0)
    }

    /// The lowering of [`DynamicsModel::from_model`], and whether some moving link
    /// has a mass.
    fn lower_model(
        model: &Model,
        catalog: &modrob_aim::Catalog,
    ) -> Result<(Self, bool), KinematicsError> {
        let mut bodies: Vec<DynamicsBody> = Vec::with_capacity(model.dof());
        // the body each link rides on (None: the world), by link
        let mut rides = vec![None; model.link_count()];
        let mut massive = false;
        for (k, (d, f)) in model.dyads().iter().zip(&model.frames).enumerate() {
            let mut parent = rides[d.predecessor];
            let mut placement = model.bridge[k].pose;
            for (n, m) in f.motions.iter().enumerate() {
                let axis = if m.prismatic {
                    JointAxis {
                        linear: m.scale,
                        angular: 0.0,
                    }
                } else {
                    JointAxis {
                        linear: m.pitch * m.scale,
                        angular: m.scale,
                    }
                };
                bodies.push(DynamicsBody {
                    parent,
                    placement,
                    axis,
                    variable: d.first_variable + n,
                    inertia: SpatialInertia::zero(),
                });
                parent = Some(bodies.len() - 1);
                placement = m.next.as_ref().map_or_else(Pose::identity, |x| x.pose);
            }
            let last = bodies.len() - 1;
            let link = catalog.link(&model.link_types()[d.successor])?;
            if let Some(i) = &link.inertia {
                massive |= i.mass > 0.0;
                let at = f.last_next().map_or_else(Pose::identity, |x| x.pose);
                bodies[last].inertia += SpatialInertia::of(i).transformed(&at);
            }
            rides[d.successor] = Some(last);
        }
        let mut limits = vec![JointLimits::none(); model.dof()];
        for d in model.dyads() {
            let l = &catalog.joint(&d.joint_type)?.limits;
            for v in &mut limits[d.first_variable..d.first_variable + d.motions.len()] {
                *v = l.clone();
            }
        }
        Ok((DynamicsModel::new(bodies)?.with_limits(limits)?, massive))
    }

    /// The dynamics of an assembly of a module database (see the module
    /// documentation): one body per module joint, whose frame is the joint frame
    /// after the joint's motion, carrying every module body between it and the next
    /// joints (bodies before the first joint stay with the world). Errors when no
    /// moving body has a mass.
    pub fn from_assembly(
        model: &crate::assembly::AssemblyModel,
        db: &modrob_aim::module::ModuleDb,
    ) -> Result<Self, KinematicsError> {
        use crate::assembly::NodeKind;
        let mut bodies: Vec<DynamicsBody> = Vec::with_capacity(model.dof());
        // per node: the body it rides on and its pose in that body's frame
        let mut attached: Vec<(Option<usize>, Pose)> = Vec::with_capacity(model.nodes.len());
        let mut massive = false;
        for n in &model.nodes {
            let (on, pose) = match n.parent {
                None => (None, model.root),
                Some(p) => (attached[p].0, attached[p].1 * n.offset),
            };
            match n.kind {
                NodeKind::Joint { variable, kind, .. } => {
                    let axis = match kind {
                        modrob_aim::JointKind::Prismatic => JointAxis {
                            linear: 1.0,
                            angular: 0.0,
                        },
                        _ => JointAxis {
                            linear: 0.0,
                            angular: 1.0,
                        },
                    };
                    bodies.push(DynamicsBody {
                        parent: on,
                        placement: pose,
                        axis,
                        variable,
                        inertia: SpatialInertia::zero(),
                    });
                    attached.push((Some(bodies.len() - 1), Pose::identity()));
                }
                NodeKind::Body { module, body } => {
                    if let Some(b) = on {
                        let i = &db.modules[model.module_of(module)].bodies[body].inertia;
                        massive |= i.mass > 0.0;
                        bodies[b].inertia += SpatialInertia::of(i).transformed(&pose);
                    }
                    attached.push((on, pose));
                }
                NodeKind::Connector { .. } => attached.push((on, pose)),
            }
        }
        if !massive && model.dof() > 0 {
            return Err(KinematicsError::Dynamics {
                problem: "no body moved by a joint has a mass in the module database".into(),
            });
        }
        let limits = model
            .variables
            .iter()
            .map(|&(i, j, _, _)| db.modules[model.module_of(i)].joints[j].limits.clone())
            .collect();
        DynamicsModel::new(bodies)?.with_limits(limits)
    }

    /// The largest share of a joint's torque (or force) limit that `tau` uses:
    /// `max_j |τ_j| / τ_max_j` over the joint variables (a joint without a torque
    /// limit counts 0), the figure the torque margin of a task is read from (issue
    /// #22 item 5): at most 1 when every joint is within its limit. `tau` must be
    /// `dof()` long (a shorter one is read as far as it goes).
    pub fn torque_ratio(&self, tau: &[f64]) -> f64 {
        self.limits
            .iter()
            .zip(tau)
            .map(|(l, t)| {
                if l.torque.is_finite() {
                    t.abs() / l.torque
                } else {
                    0.0
                }
            })
            .fold(0.0, f64::max)
    }

    /// Whether some joint variable has a finite torque (or force) limit.
    pub fn has_torque_limits(&self) -> bool {
        self.limits.iter().any(|l| l.torque.is_finite())
    }

    /// The moving bodies, parents before children.
    pub fn bodies(&self) -> &[DynamicsBody] {
        &self.bodies
    }

    /// The degrees of freedom (one per body).
    pub fn dof(&self) -> usize {
        self.bodies.len()
    }

    /// Checks that `values` (named `what` in messages: joint positions, velocities,
    /// accelerations) has one finite number per degree of freedom.
    pub fn check(&self, what: &'static str, values: &[f64]) -> Result<(), KinematicsError> {
        if values.len() != self.dof() {
            return Err(KinematicsError::WrongLength {
                what,
                found: values.len(),
                expected: self.dof(),
            });
        }
        match values.iter().position(|x| !x.is_finite()) {
            Some(i) => Err(KinematicsError::NotFinite {
                what,
                index: i + 1,
                value: values[i],
            }),
            None => Ok(()),
        }
    }
}

/// The workspace of a [`DynamicsModel`]: per body its pose in its parent's frame,
/// velocity, acceleration, wrench and composite inertia, and the results. Built once
/// with [`DynamicsData::new`]; the algorithms overwrite it in place.
#[derive(Clone, Debug)]
pub struct DynamicsData {
    /// Per body: its pose in its parent body's frame (or the world's) at the last `q`.
    pub placements: Vec<Pose>,
    /// Per body: its twist in its own frame (RNEA).
    pub velocities: Vec<Spatial>,
    /// Per body: its spatial acceleration minus gravity's, in its own frame.
    pub accelerations: Vec<Spatial>,
    /// Per body: the wrench its parent exerts on it through its joint (RNEA), or the
    /// CRBA's column force.
    pub forces: Vec<Spatial>,
    /// Per body: the composite inertia of its subtree, in its frame (CRBA).
    pub composites: Vec<SpatialInertia>,
    /// The joint forces of the last [`rnea`], by joint variable.
    pub tau: Vec<f64>,
    /// The generalized gravity of the last [`generalized_gravity`], by joint variable.
    pub gravity: Vec<f64>,
    /// The joint-space inertia matrix of the last [`crba`], symmetric, by joint
    /// variable.
    pub mass_matrix: DMatrix<f64>,
}

impl DynamicsData {
    /// A workspace sized for `model`.
    pub fn new(model: &DynamicsModel) -> Self {
        let n = model.dof();
        DynamicsData {
            placements: vec![Pose::identity(); n],
            velocities: vec![Spatial::zero(); n],
            accelerations: vec![Spatial::zero(); n],
            forces: vec![Spatial::zero(); n],
            composites: vec![SpatialInertia::zero(); n],
            tau: vec![0.0; n],
            gravity: vec![0.0; n],
            mass_matrix: DMatrix::zeros(n, n),
        }
    }

    fn fit(&mut self, model: &DynamicsModel) {
        if self.placements.len() != model.dof() || self.mass_matrix.nrows() != model.dof() {
            *self = DynamicsData::new(model);
        }
    }
}

fn check_gravity(g: &Vector3<f64>) -> Result<(), KinematicsError> {
    match g.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(KinematicsError::NotFinite {
            what: "gravity component",
            index: i + 1,
            value: g[i],
        }),
        None => Ok(()),
    }
}

/// The recursive Newton–Euler algorithm (Featherstone, Table 5.1): the joint forces
/// `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)` that give accelerations `qdd` at positions `q`
/// and speeds `qd` under `gravity` (a vector in the world frame, e.g.
/// `(0, 0, −9.81)`), by joint variable, into `data.tau`. Gravity enters as an upward
/// acceleration of the world (`a_0 = −g`). Does not allocate.
pub fn rnea<'a>(
    model: &DynamicsModel,
    data: &'a mut DynamicsData,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    gravity: &Vector3<f64>,
) -> Result<&'a [f64], KinematicsError> {
    model.check("joint position", q)?;
    model.check("joint velocity", qd)?;
    model.check("joint acceleration", qdd)?;
    check_gravity(gravity)?;
    data.fit(model);
    let root = Spatial {
        linear: -gravity,
        angular: Vector3::zeros(),
    };
    for (i, b) in model.bodies.iter().enumerate() {
        let g = b.axis.pose(&b.placement, q[b.variable]);
        let (v_parent, a_parent) = match b.parent {
            Some(p) => (data.velocities[p], data.accelerations[p]),
            None => (Spatial::zero(), root),
        };
        let vj = b.axis.twist(qd[b.variable]);
        let v = v_parent.motion_to_child(&g) + vj;
        let a = a_parent.motion_to_child(&g) + b.axis.twist(qdd[b.variable]) + v.cross_motion(&vj);
        let h = b.inertia.apply(&v);
        data.forces[i] = b.inertia.apply(&a) + v.cross_force(&h);
        data.placements[i] = g;
        data.velocities[i] = v;
        data.accelerations[i] = a;
    }
    backward(model, &mut data.forces, &data.placements, &mut data.tau);
    Ok(&data.tau)
}

/// The generalized gravity `g(q)`: the joint forces that hold the robot still at `q`
/// under `gravity` (world frame), the [`rnea`] with `q̇ = q̈ = 0` without its
/// velocity terms, by joint variable, into `data.gravity`. Does not allocate.
pub fn generalized_gravity<'a>(
    model: &DynamicsModel,
    data: &'a mut DynamicsData,
    q: &[f64],
    gravity: &Vector3<f64>,
) -> Result<&'a [f64], KinematicsError> {
    model.check("joint position", q)?;
    check_gravity(gravity)?;
    data.fit(model);
    let root = Spatial {
        linear: -gravity,
        angular: Vector3::zeros(),
    };
    for (i, b) in model.bodies.iter().enumerate() {
        let g = b.axis.pose(&b.placement, q[b.variable]);
        let a_parent = b.parent.map_or(root, |p| data.accelerations[p]);
        let a = a_parent.motion_to_child(&g);
        data.forces[i] = b.inertia.apply(&a);
        data.placements[i] = g;
        data.accelerations[i] = a;
    }
    backward(model, &mut data.forces, &data.placements, &mut data.gravity);
    Ok(&data.gravity)
}

/// A load held at a robot's end frame (the end link's frame of an AIM robot, the
/// TCP of an assembly): a point mass, its centre given in the end frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Payload {
    /// The mass (kg, or the catalog's mass unit).
    pub mass: f64,
    /// Its centre of mass in the end frame.
    pub com: Vector3<f64>,
}

impl Payload {
    /// No payload.
    pub fn none() -> Self {
        Payload {
            mass: 0.0,
            com: Vector3::zeros(),
        }
    }
}

/// The joint forces that hold `payload` still at the end frame under `gravity`,
/// added into `tau`: the payload's weight `f = m g` is balanced by the joints with
/// `τ = −J_cᵀ f`, where `J_c = J_v − S(r) J_ω` is the Jacobian of the payload's
/// centre (`r = R c`, its offset from the end frame's origin in the base frame),
/// from the end frame's Jacobian `j6` of (5.69) (rows 1–3 the velocity of its
/// origin, rows 4–6 its angular velocity, base frame) and its orientation
/// `end_rotation` in the base frame; `gravity` is in the base frame. The same as
/// [`generalized_gravity`] of the robot with the payload's mass added to the end
/// body.
pub fn add_payload_torques(
    j6: &nalgebra::Matrix6xX<f64>,
    end_rotation: &nalgebra::Rotation3<f64>,
    payload: &Payload,
    gravity: &Vector3<f64>,
    tau: &mut [f64],
) {
    if payload.mass == 0.0 {
        return;
    }
    let f = -payload.mass * gravity;
    let r = end_rotation * payload.com;
    let moment = r.cross(&f);
    for (c, t) in tau.iter_mut().enumerate().take(j6.ncols()) {
        let col = j6.column(c);
        *t += col[0] * f.x
            + col[1] * f.y
            + col[2] * f.z
            + col[3] * moment.x
            + col[4] * moment.y
            + col[5] * moment.z;
    }
}

/// The backward pass of the recursive Newton–Euler algorithm (Featherstone, Table
/// 5.1): from the leaves, each body's net force (`forces`, in its own frame) is
/// projected on its joint's axis into `out` and added, in its parent's frame, to the
/// parent's. Shared by [`rnea`] and [`generalized_gravity`].
fn backward(model: &DynamicsModel, forces: &mut [Spatial], placements: &[Pose], out: &mut [f64]) {
    for (i, b) in model.bodies.iter().enumerate().rev() {
        let f = forces[i];
        out[b.variable] = b.axis.project(&f);
        if let Some(p) = b.parent {
            forces[p] += f.force_to_parent(&placements[i]);
        }
    }
}

/// The composite-rigid-body algorithm (Featherstone, Table 6.2): the joint-space
/// inertia matrix `M(q)` (symmetric, positive semi-definite; definite when every
/// joint moves some mass), by joint variable, into `data.mass_matrix`. Each body's
/// composite inertia `I^c_i = I_i + Σ_children X* I^c_j X` is gathered from the
/// leaves; then `M_ij = S_jᵀ X* … X* I^c_i S_i` along the path from `i` to the base.
/// Both triangles are written. Does not allocate.
pub fn crba<'a>(
    model: &DynamicsModel,
    data: &'a mut DynamicsData,
    q: &[f64],
) -> Result<&'a DMatrix<f64>, KinematicsError> {
    model.check("joint position", q)?;
    data.fit(model);
    for (i, b) in model.bodies.iter().enumerate() {
        data.placements[i] = b.axis.pose(&b.placement, q[b.variable]);
        data.composites[i] = b.inertia;
    }
    for (i, b) in model.bodies.iter().enumerate().rev() {
        let ic = data.composites[i];
        // column i: the force that moves joint i at unit acceleration, carried down
        let mut f = ic.apply(&b.axis.twist(1.0));
        let vi = b.variable;
        data.mass_matrix[(vi, vi)] = b.axis.project(&f);
        let mut j = i;
        while let Some(p) = model.bodies[j].parent {
            f = f.force_to_parent(&data.placements[j]);
            j = p;
            let vj = model.bodies[j].variable;
            let m = model.bodies[j].axis.project(&f);
            data.mass_matrix[(vi, vj)] = m;
            data.mass_matrix[(vj, vi)] = m;
        }
        if let Some(p) = b.parent {
            let up = ic.transformed(&data.placements[i]);
            data.composites[p] += up;
        }
    }
    Ok(&data.mass_matrix)
}

#[cfg(test)]
mod tests {
    use super::*;
    use modrob_aim::module::Inertia;
    use modrob_aim::{Aim, Catalog};
    use nalgebra::{DVector, Rotation3, Translation3};

    /// A catalog whose prism `L` and cube `B` carry off-centre masses with full
    /// inertia tensors.
    fn massive_catalog() -> Catalog {
        let mut c = Catalog::thesis();
        for (k, l) in c.links.iter_mut().enumerate() {
            let k = k as f64;
            l.inertia = Some(Inertia {
                mass: 1.5 + k,
                com: Vector3::new(0.1 * k, -0.2, 0.3 + 0.1 * k),
                inertia: Matrix3::new(0.4, 0.01, -0.02, 0.01, 0.5, 0.03, -0.02, 0.03, 0.6)
                    * (1.0 + k),
            });
        }
        c
    }

    fn model(aim: &str, catalog: &Catalog) -> (Model, DynamicsModel) {
        let aim = Aim::parse(aim).unwrap();
        let m = Model::new(&aim, catalog, 0).unwrap();
        let d = DynamicsModel::from_model(&m, catalog).unwrap();
        (m, d)
    }

    const ARM: &str = "1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0";
    /// A tree: a cube on the base with two prism branches, one through a C joint and
    /// a P joint.
    const TREE: &str = "5 0 0 0 FB\n1 2 3 0 B\n0 1 0 0 L\n0 0 1 6 L\n0 0 0 1 L\nR C R P 0";

    #[test]
    fn gravity_is_the_rnea_at_rest_and_m_its_columns() {
        let c = massive_catalog();
        for aim in [ARM, TREE] {
            let (_, d) = model(aim, &c);
            let n = d.dof();
            let mut data = DynamicsData::new(&d);
            let q: Vec<f64> = (0..n).map(|i| 0.3 * i as f64 - 0.4).collect();
            let zero = vec![0.0; n];
            let g = Vector3::new(0.3, -1.0, -9.81);
            let at_rest = rnea(&d, &mut data, &q, &zero, &zero, &g).unwrap().to_vec();
            let grav = generalized_gravity(&d, &mut data, &q, &g).unwrap().to_vec();
            for (a, b) in at_rest.iter().zip(&grav) {
                assert!((a - b).abs() < 1e-12, "{a} {b}");
            }
            let m = crba(&d, &mut data, &q).unwrap().clone();
            for k in 0..n {
                let mut e = zero.clone();
                e[k] = 1.0;
                let col = rnea(&d, &mut data, &q, &zero, &e, &Vector3::zeros()).unwrap();
                for r in 0..n {
                    assert!((col[r] - m[(r, k)]).abs() < 1e-12, "M[{r},{k}]");
                }
            }
            assert!((&m - m.transpose()).norm() < 1e-12);
            assert!(m.clone().cholesky().is_some(), "M is positive definite");
        }
    }

    /// The power balance: `q̇ᵀ τ(q, q̇, 0, 0) = q̇ᵀ (C q̇) = ½ q̇ᵀ Ṁ q̇` (since
    /// `Ṁ − 2C` is skew-symmetric), with `Ṁ` by central differences along `q̇`.
    #[test]
    fn coriolis_terms_balance_the_change_of_kinetic_energy() {
        let c = massive_catalog();
        for aim in [ARM, TREE] {
            let (_, d) = model(aim, &c);
            let n = d.dof();
            let mut data = DynamicsData::new(&d);
            let q: Vec<f64> = (0..n).map(|i| 0.7 - 0.25 * i as f64).collect();
            let qd: Vec<f64> = (0..n).map(|i| 0.5 + 0.2 * i as f64).collect();
            let tau = rnea(&d, &mut data, &q, &qd, &vec![0.0; n], &Vector3::zeros())
                .unwrap()
                .to_vec();
            let h = 1e-6;
            let at = |s: f64, data: &mut DynamicsData| {
                let qs: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + s * b).collect();
                crba(&d, data, &qs).unwrap().clone()
            };
            let mdot = (at(h, &mut data) - at(-h, &mut data)) / (2.0 * h);
            let v = DVector::from_vec(qd.clone());
            let half = 0.5 * (v.transpose() * mdot * &v)[0];
            let power: f64 = qd.iter().zip(&tau).map(|(a, b)| a * b).sum();
            assert!(
                (power - half).abs() < 1e-6 * (1.0 + half.abs()),
                "{power} {half}"
            );
        }
    }

    /// The payload's holding torques are the gradient of its potential energy
    /// `−m gᵀ c(q)`, its centre `c` placed in the end link's frame by
    /// [`crate::forward_kinematics`]; and the holding torques of a massless robot are
    /// the payload's alone.
    #[test]
    fn payload_torques_are_the_gradient_of_its_potential_energy() {
        let c = massive_catalog();
        let (m, _) = model(ARM, &c);
        let end = 3;
        let payload = Payload {
            mass: 2.5,
            com: Vector3::new(0.3, -0.2, 0.7),
        };
        let g = Vector3::new(0.5, 1.0, -9.81);
        let potential = |q: &[f64]| {
            let mut k = crate::Data::new(&m);
            crate::forward_kinematics(&m, &mut k, q).unwrap();
            -payload.mass * g.dot(&(k.poses[end] * nalgebra::Point3::from(payload.com)).coords)
        };
        let q = [0.4, -1.1, 0.8];
        let mut k = crate::Data::new(&m);
        let j6 = crate::end_link_jacobian_6(&m, &mut k, &q, end)
            .unwrap()
            .clone();
        let mut tau = vec![0.0; 3];
        add_payload_torques(&j6, &k.poses[end].rotation, &payload, &g, &mut tau);
        for (i, t) in tau.iter().enumerate() {
            let h = 1e-6;
            let (mut a, mut b) = (q, q);
            a[i] += h;
            b[i] -= h;
            let fd = (potential(&a) - potential(&b)) / (2.0 * h);
            assert!((fd - t).abs() < 1e-6, "joint {i}: {fd} {t}");
        }
        // The thesis' massless catalog: no self-weight, so from_model refuses it and
        // from_model_any_mass gives zero gravity torques.
        let bare = Catalog::thesis();
        let mm = Model::new(&Aim::parse(ARM).unwrap(), &bare, 0).unwrap();
        assert!(DynamicsModel::from_model(&mm, &bare).is_err());
        let d = DynamicsModel::from_model_any_mass(&mm, &bare).unwrap();
        let mut data = DynamicsData::new(&d);
        let grav = generalized_gravity(&d, &mut data, &q, &g).unwrap();
        assert!(grav.iter().all(|x| *x == 0.0));
    }

    #[test]
    fn torque_ratio_reads_the_torque_limits() {
        let (_, d) = model(ARM, &massive_catalog());
        assert!(!d.has_torque_limits());
        assert_eq!(d.torque_ratio(&[5.0, -3.0, 1.0]), 0.0);
        let limits = vec![
            JointLimits {
                torque: 10.0,
                ..JointLimits::none()
            },
            JointLimits::none(),
            JointLimits {
                torque: 0.5,
                ..JointLimits::none()
            },
        ];
        let d = d.with_limits(limits).unwrap();
        assert!(d.has_torque_limits());
        assert_eq!(d.torque_ratio(&[5.0, -300.0, -1.0]), 2.0);
        assert_eq!(d.torque_ratio(&[-5.0, 3.0, 0.1]), 0.5);
    }

    /// The gravity torques are the gradient of the potential energy `−m gᵀ c(q)`
    /// summed over the links, with every link's centre of mass placed by
    /// [`crate::forward_kinematics`]: the lowering agrees with the kinematics.
    #[test]
    fn gravity_is_the_gradient_of_the_potential_energy() {
        let c = massive_catalog();
        for aim in [ARM, TREE] {
            let (m, d) = model(aim, &c);
            let n = d.dof();
            let g = Vector3::new(0.5, 1.0, -9.81);
            let potential = |q: &[f64]| {
                let mut k = crate::Data::new(&m);
                crate::forward_kinematics(&m, &mut k, q).unwrap();
                (0..m.link_count())
                    .filter(|&i| i != m.base())
                    .map(|i| {
                        let inertia = c.link(&m.link_types()[i]).unwrap().inertia.clone().unwrap();
                        -inertia.mass
                            * g.dot(&(k.poses[i] * nalgebra::Point3::from(inertia.com)).coords)
                    })
                    .sum::<f64>()
            };
            let q: Vec<f64> = (0..n).map(|i| 0.2 + 0.35 * i as f64).collect();
            let mut data = DynamicsData::new(&d);
            let grav = generalized_gravity(&d, &mut data, &q, &g).unwrap().to_vec();
            for k in 0..n {
                let h = 1e-6;
                let (mut a, mut b) = (q.clone(), q.clone());
                a[k] += h;
                b[k] -= h;
                let fd = (potential(&a) - potential(&b)) / (2.0 * h);
                assert!(
                    (fd - grav[k]).abs() < 1e-6,
                    "joint variable {k}: {fd} {}",
                    grav[k]
                );
            }
        }
    }

    /// The same two checks on assemblies of both shipped module databases: gravity
    /// torques are the gradient of the potential energy of every body placed by
    /// [`AssemblyModel::forward`], and M's columns are the RNEA's.
    #[test]
    fn assemblies_lower_into_the_same_dynamics() {
        use crate::assembly::{AssemblyModel, NodeKind};
        use modrob_aim::cobra::Assembly;
        let root = std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../fixtures/modules"
        ));
        for (db, file) in [
            ("IMPROV", "improv-6dof.json"),
            ("geometric_primitive_modules", "primitives-3dof.json"),
        ] {
            let db = modrob_aim::ModuleDb::from_file(&root.join(db).join("modules.json")).unwrap();
            let text = std::fs::read_to_string(root.join("assemblies").join(file)).unwrap();
            let assembly = Assembly::from_json_str(&text, file, &db).unwrap();
            let model = AssemblyModel::new(&db, &assembly).unwrap();
            let d = DynamicsModel::from_assembly(&model, &db).unwrap();
            let n = d.dof();
            let g = Vector3::new(0.2, -0.5, -9.81);
            let potential = |q: &[f64]| {
                let poses = model.forward(q).unwrap();
                model
                    .nodes
                    .iter()
                    .zip(&poses)
                    .map(|(node, pose)| match node.kind {
                        NodeKind::Body { module, body } => {
                            let i = &db.modules[model.module_of(module)].bodies[body].inertia;
                            -i.mass * g.dot(&(pose * nalgebra::Point3::from(i.com)).coords)
                        }
                        _ => 0.0,
                    })
                    .sum::<f64>()
            };
            let q: Vec<f64> = (0..n).map(|i| 0.4 - 0.3 * i as f64).collect();
            let mut data = DynamicsData::new(&d);
            let grav = generalized_gravity(&d, &mut data, &q, &g).unwrap().to_vec();
            for k in 0..n {
                let h = 1e-6;
                let (mut a, mut b) = (q.clone(), q.clone());
                a[k] += h;
                b[k] -= h;
                let fd = (potential(&a) - potential(&b)) / (2.0 * h);
                assert!(
                    (fd - grav[k]).abs() < 1e-6 * (1.0 + fd.abs()),
                    "{file} joint {k}: {fd} {}",
                    grav[k]
                );
            }
            let m = crba(&d, &mut data, &q).unwrap().clone();
            let zero = vec![0.0; n];
            for k in 0..n {
                let mut e = zero.clone();
                e[k] = 1.0;
                let col = rnea(&d, &mut data, &q, &zero, &e, &Vector3::zeros()).unwrap();
                for r in 0..n {
                    assert!((col[r] - m[(r, k)]).abs() < 1e-12, "{file} M[{r},{k}]");
                }
            }
        }
    }

    #[test]
    fn transforming_an_inertia_moves_its_centre_of_mass() {
        let i = SpatialInertia::from_com(2.0, &Vector3::new(0.1, 0.2, 0.3), &Matrix3::identity());
        let g = Pose::from_parts(
            Translation3::new(1.0, -1.0, 0.5),
            Rotation3::from_euler_angles(0.3, 0.2, -0.4),
        );
        let t = i.transformed(&g);
        let c = g * nalgebra::Point3::new(0.1, 0.2, 0.3);
        assert!((t.com() - c.coords).norm() < 1e-14);
        let r = g.rotation.matrix();
        let back = SpatialInertia::from_com(2.0, &c.coords, &(r * r.transpose()));
        assert!((back.rotational - t.rotational).norm() < 1e-13);
        let inv = t.transformed(&g.inverse());
        assert!((inv.rotational - i.rotational).norm() < 1e-13);
    }

    #[test]
    fn bad_input_is_named() {
        let (_, d) = model(ARM, &massive_catalog());
        let mut data = DynamicsData::new(&d);
        let e = rnea(
            &d,
            &mut data,
            &[0.0; 3],
            &[0.0; 2],
            &[0.0; 3],
            &Vector3::zeros(),
        )
        .unwrap_err();
        assert!(e.to_string().contains("joint velocity"), "{e}");
        let e = rnea(
            &d,
            &mut data,
            &[0.0; 3],
            &[0.0; 3],
            &[0.0, f64::NAN, 0.0],
            &Vector3::zeros(),
        )
        .unwrap_err();
        assert!(e.to_string().contains("joint acceleration 2"), "{e}");
        let e = generalized_gravity(
            &d,
            &mut data,
            &[0.0; 3],
            &Vector3::new(0.0, f64::INFINITY, 0.0),
        )
        .unwrap_err();
        assert!(e.to_string().contains("gravity component 2"), "{e}");
        let aim = Aim::parse(ARM).unwrap();
        let m = Model::new(&aim, &Catalog::thesis(), 0).unwrap();
        let e = DynamicsModel::from_model(&m, &Catalog::thesis()).unwrap_err();
        assert!(e.to_string().contains("mass"), "{e}");
        let body = |parent, variable| DynamicsBody {
            parent,
            placement: Pose::identity(),
            axis: JointAxis {
                linear: 0.0,
                angular: 1.0,
            },
            variable,
            inertia: SpatialInertia::zero(),
        };
        assert!(DynamicsModel::new(vec![body(Some(0), 0)]).is_err());
        assert!(DynamicsModel::new(vec![body(None, 0), body(Some(0), 0)]).is_err());
        assert!(DynamicsModel::new(vec![body(None, 1)]).is_err());
    }
}
