//! Kinematics of an assembly of real modules (CoBRA/Timor module databases).
//!
//! An [`AssemblyModel`] is built once from a [`ModuleDb`] and an [`Assembly`]: the
//! graph of every module's bodies, joints and connectors (edges carry the JSON poses:
//! body → connector, body → joint frame, joint frame → child body at position 0) and
//! of the assembly's connections (a half turn about `x`, [`mating_flip`]) is walked
//! breadth first from the base connector, whose frame is the world's `basePose`
//! turned by the same half turn (Timor's `to_pin_robot`). Each node keeps its fixed
//! pose relative to its predecessor; a joint node adds the joint's motion about or
//! along its frame's `z` after it. Forward kinematics is one pose product per node.
//!
//! Joint variables are ordered by module instance (`moduleOrder`), then by the
//! module's joints in file order; the TCP is the frame of the last module's free
//! connector (the end-effector's).

use crate::error::KinematicsError;
use crate::ik::{IkModel, IkOptions, IkSolution, IkTarget};
use crate::model::Data;
use crate::se3::Pose;
use modrob_aim::cobra::Assembly;
use modrob_aim::module::{mating_flip, ModuleDb};
use modrob_aim::JointKind;
use nalgebra::{DMatrix, Rotation3, Translation3, Vector6};
use std::collections::{HashMap, VecDeque};

/// What a node of the assembly graph is.
#[derive(Clone, Debug, PartialEq)]
pub enum NodeKind {
    /// Body `body` of module instance `module`.
    Body {
        /// Module instance (index into `moduleOrder`).
        module: usize,
        /// Body index in the module.
        body: usize,
    },
    /// Joint `joint` of instance `module`, driven by variable `variable`.
    Joint {
        /// Module instance.
        module: usize,
        /// Joint index in the module.
        joint: usize,
        /// Index of its variable in `q`.
        variable: usize,
        /// Revolute or prismatic.
        kind: JointKind,
    },
    /// Connector `connector` on body `body` of instance `module`.
    Connector {
        /// Module instance.
        module: usize,
        /// Body index in the module.
        body: usize,
        /// Connector index on the body.
        connector: usize,
    },
}

/// One node: its predecessor in the breadth-first tree and its fixed pose there.
#[derive(Clone, Debug)]
pub struct Node {
    /// What it is.
    pub kind: NodeKind,
    /// The node it is reached from (`None` for the base connector).
    pub parent: Option<usize>,
    /// The node's frame in its parent's frame (for a joint: of the joint frame at
    /// position 0).
    pub offset: Pose,
}

/// The kinematic model of an assembly: nodes in breadth-first order from the base.
#[derive(Clone, Debug)]
pub struct AssemblyModel {
    /// Nodes, parents before children.
    pub nodes: Vec<Node>,
    /// The world pose of the base connector's frame: `basePose · rotX(π)`.
    pub root: Pose,
    /// Per variable: (module instance, joint index, lower limit, upper limit).
    pub variables: Vec<(usize, usize, f64, f64)>,
    /// The node of the TCP frame.
    pub tcp: usize,
    /// Module IDs per instance, as `moduleOrder` names them.
    pub modules: Vec<String>,
    /// Per instance: the database index of its module.
    module_index: Vec<usize>,
    /// Per node: the variables of the joints between the base and it, increasing.
    support: Vec<Vec<usize>>,
    /// Per variable: a rotation or a translation.
    kinds: Vec<JointKind>,
}

impl AssemblyModel {
    /// Builds the model of `assembly` over `db` (which [`Assembly::from_json_str`]
    /// has checked the assembly against).
    pub fn new(db: &ModuleDb, assembly: &Assembly) -> Result<AssemblyModel, String> {
        let module_index: Vec<usize> = assembly
            .modules
            .iter()
            .map(|id| db.index_of(id).ok_or_else(|| format!("no module `{id}`")))
            .collect::<Result<_, _>>()?;
        let module = |i: usize| &db.modules[module_index[i]];
        // variables: by instance, then the module's joints in order
        let mut variables = Vec::new();
        let mut kinds = Vec::new();
        let mut variable_of: HashMap<(usize, usize), usize> = HashMap::new();
        for (i, _) in assembly.modules.iter().enumerate() {
            for (j, joint) in module(i).joints.iter().enumerate() {
                if joint.kind.dof() != 1 {
                    return Err(format!(
                        "joint `{}` of module `{}` has {} degrees of freedom; assemblies take 1-DOF joints",
                        joint.id,
                        module(i).id(),
                        joint.kind.dof()
                    ));
                }
                variable_of.insert((i, j), variables.len());
                variables.push((i, j, joint.limits.lower, joint.limits.upper));
                kinds.push(joint.kind);
            }
        }
        let connector_index = |i: usize, id: &str| {
            module(i)
                .connector(id)
                .map(|(r, _)| (r.body, r.connector))
                .ok_or_else(|| format!("module {i} has no connector `{id}`"))
        };
        let mut mates: HashMap<(usize, usize, usize), (usize, usize, usize)> = HashMap::new();
        for c in &assembly.connections {
            let (ba, ca) = connector_index(c.module_a, &c.connector_a)?;
            let (bb, cb) = connector_index(c.module_b, &c.connector_b)?;
            mates.insert((c.module_a, ba, ca), (c.module_b, bb, cb));
            mates.insert((c.module_b, bb, cb), (c.module_a, ba, ca));
        }
        #[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
        enum Key {
            Body(usize, usize),
            Joint(usize, usize),
            Connector(usize, usize, usize),
        }
        let (bm, bc) = (assembly.base.0, &assembly.base.1);
        let (bb, bci) = connector_index(bm, bc)?;
        let start = Key::Connector(bm, bb, bci);
        let mut seen: HashMap<Key, usize> = HashMap::new();
        let mut nodes: Vec<Node> = Vec::new();
        let mut queue = VecDeque::new();
        let kind_of = |k: Key| match k {
            Key::Body(m, b) => NodeKind::Body { module: m, body: b },
            Key::Joint(m, j) => NodeKind::Joint {
                module: m,
                joint: j,
                variable: variable_of[&(m, j)],
                kind: module(m).joints[j].kind,
            },
            Key::Connector(m, b, c) => NodeKind::Connector {
                module: m,
                body: b,
                connector: c,
            },
        };
        seen.insert(start, 0);
        nodes.push(Node {
            kind: kind_of(start),
            parent: None,
            offset: Pose::identity(),
        });
        queue.push_back(start);
        while let Some(k) = queue.pop_front() {
            let here = seen[&k];
            // neighbours with the pose of the neighbour's frame in this node's frame
            let mut next: Vec<(Key, Pose)> = Vec::new();
            match k {
                Key::Connector(m, b, c) => {
                    let con = &module(m).bodies[b].connectors[c];
                    next.push((Key::Body(m, b), con.pose.inverse()));
                    if let Some(&(m2, b2, c2)) = mates.get(&(m, b, c)) {
                        next.push((Key::Connector(m2, b2, c2), mating_flip()));
                    }
                }
                Key::Body(m, b) => {
                    let md = module(m);
                    for (j, joint) in md.joints.iter().enumerate() {
                        if joint.parent == b {
                            next.push((Key::Joint(m, j), joint.pose_parent));
                        } else if joint.child == b {
                            next.push((Key::Joint(m, j), joint.pose_child.inverse()));
                        }
                    }
                    for (c, con) in md.bodies[b].connectors.iter().enumerate() {
                        next.push((Key::Connector(m, b, c), con.pose));
                    }
                }
                Key::Joint(m, j) => {
                    let joint = &module(m).joints[j];
                    next.push((Key::Body(m, joint.child), joint.pose_child));
                    next.push((Key::Body(m, joint.parent), joint.pose_parent.inverse()));
                }
            }
            for (n, offset) in next {
                if seen.contains_key(&n) {
                    continue;
                }
                seen.insert(n, nodes.len());
                nodes.push(Node {
                    kind: kind_of(n),
                    parent: Some(here),
                    offset,
                });
                queue.push_back(n);
            }
        }
        // TCP: the last instance's free connector (its last, if it has several)
        let last = assembly.modules.len() - 1;
        let tcp = nodes
            .iter()
            .enumerate()
            .filter(|(_, n)| match n.kind {
                NodeKind::Connector {
                    module: m,
                    body,
                    connector,
                } => {
                    m == last
                        && !mates.contains_key(&(m, body, connector))
                        && (m, body, connector) != (bm, bb, bci)
                }
                _ => false,
            })
            .map(|(i, _)| i)
            .next_back()
            .ok_or_else(|| {
                format!(
                    "the last module (`{}`) has no free connector for a TCP",
                    assembly.modules[last]
                )
            })?;
        let mut support: Vec<Vec<usize>> = Vec::with_capacity(nodes.len());
        for n in &nodes {
            let mut s = n.parent.map_or_else(Vec::new, |p| support[p].clone());
            if let NodeKind::Joint { variable, .. } = n.kind {
                s.push(variable);
                s.sort_unstable();
            }
            support.push(s);
        }
        Ok(AssemblyModel {
            nodes,
            root: assembly.base_pose * mating_flip(),
            variables,
            tcp,
            modules: assembly.modules.clone(),
            module_index,
            support,
            kinds,
        })
    }

    /// The number of joint variables.
    pub fn dof(&self) -> usize {
        self.variables.len()
    }

    /// The database index of instance `i`'s module.
    pub fn module_of(&self, i: usize) -> usize {
        self.module_index[i]
    }

    /// Checks a joint-value vector: its length and that every value is finite.
    pub fn check_variables(&self, q: &[f64]) -> Result<(), KinematicsError> {
        if q.len() != self.dof() {
            return Err(KinematicsError::AssemblyDof {
                found: q.len(),
                expected: self.dof(),
            });
        }
        crate::model::finite_joint_values(q)
    }

    /// The joint values of `q` outside their position limits: (variable, value,
    /// lower, upper).
    pub fn limit_violations(&self, q: &[f64]) -> Vec<(usize, f64, f64, f64)> {
        crate::model::outside_limits(q, self.variables.iter().map(|&(_, _, lo, hi)| (lo, hi)))
    }

    /// The world pose of every node at joint positions `q`.
    pub fn forward(&self, q: &[f64]) -> Result<Vec<Pose>, KinematicsError> {
        let mut data = Data::new(self);
        self.forward_data(&mut data, q)?;
        Ok(data.poses)
    }

    /// Forward kinematics at `q` into `data` (made with [`Data::new`] for this
    /// model): every node's world pose in `data.poses` and every joint variable's
    /// unit twist in the world frame in `data.twists` (`(−w × p, w)` for a revolute
    /// joint through `p` with axis `w`, `(w, 0)` for a prismatic one, as (5.25)).
    pub fn forward_data(&self, data: &mut Data, q: &[f64]) -> Result<(), KinematicsError> {
        self.check_variables(q)?;
        data.fit(self);
        for (i, n) in self.nodes.iter().enumerate() {
            let base = n.parent.map_or(self.root, |p| data.poses[p]);
            let mut g = base * n.offset;
            if let NodeKind::Joint { variable, kind, .. } = n.kind {
                g *= motion(kind, q[variable]);
                let w = g.rotation.matrix().column(2).into_owned();
                let p = g.translation.vector;
                let col: Vector6<f64> = match kind {
                    JointKind::Prismatic => Vector6::new(w.x, w.y, w.z, 0.0, 0.0, 0.0),
                    _ => {
                        let v = -w.cross(&p);
                        Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
                    }
                };
                data.twists.set_column(variable, &col);
            }
            data.poses[i] = g;
        }
        Ok(())
    }

    /// The spatial Jacobian of the TCP at `q` (6 × n, rows `(v, w)` as in (5.7): column
    /// `j` is joint `j`'s unit twist in the world frame, see [`Self::forward_data`]),
    /// zero for joints not between the base and the TCP.
    pub fn spatial_jacobian(&self, q: &[f64]) -> Result<DMatrix<f64>, KinematicsError> {
        let mut data = Data::new(self);
        self.forward_data(&mut data, q)?;
        let mut j = DMatrix::zeros(6, self.dof());
        for &c in &self.support[self.tcp] {
            j.set_column(c, &data.twists.column(c));
        }
        Ok(j)
    }

    /// Eq. (5.69) for the TCP at `q`: `J^E = [[I, −S(p_tcp)], [0, I]] J^s`, rows 1–3
    /// the velocity of the TCP's origin, rows 4–6 its angular velocity, both in the
    /// world frame (zero columns for joints not between the base and the TCP). Written
    /// into `data.jacobian` after the forward kinematics at `q`.
    pub fn tcp_jacobian_6<'d>(
        &self,
        data: &'d mut Data,
        q: &[f64],
    ) -> Result<&'d nalgebra::Matrix6xX<f64>, KinematicsError> {
        self.forward_data(data, q)?;
        let p = data.poses[self.tcp].translation.vector;
        data.jacobian.fill(0.0);
        for &c in &self.support[self.tcp] {
            crate::jacobian::end_link_column(data, c, &p);
        }
        Ok(&data.jacobian)
    }

    /// The NIK of 5.3 for the TCP, within the joints' position limits: the Newton
    /// scheme of [`crate::solve_ik`] (singularity-robust inverse (5.60),
    /// Levenberg–Marquardt safeguard, seeded restarts), each trial step projected
    /// into the limits (the box of `[lower, upper]`; the step taken is the projected
    /// one, and the acceptance test and gain ratio are those of the projected step).
    /// Starts: `initial` (the zero posture when `None`) projected into the limits,
    /// then `options.restarts` seeded random postures within the limits (rotations
    /// without limits drawn from `[−π, π]`). Rotations are wrapped into (−π, π] where
    /// that keeps them within their limits. On return `data` holds the forward
    /// kinematics at the answer. Errors on a non-finite target or a wrong-length or
    /// non-finite initial posture; an unreachable target gives `converged: false`.
    pub fn solve_ik(
        &self,
        data: &mut Data,
        target: &IkTarget,
        initial: Option<&[f64]>,
        options: &IkOptions,
    ) -> Result<IkSolution, KinematicsError> {
        target.check()?;
        if let Some(q0) = initial {
            self.check_variables(q0)?;
        }
        Ok(crate::ik::solve_stacked(
            self,
            data,
            &[(self.tcp, *target)],
            None,
            initial,
            options,
        ))
    }
}

impl IkModel for AssemblyModel {
    fn dof(&self) -> usize {
        self.variables.len()
    }
    fn frame_count(&self) -> usize {
        self.nodes.len()
    }
    fn support(&self, frame: usize) -> &[usize] {
        self.support.get(frame).map_or(&[], Vec::as_slice)
    }
    fn forward_into(&self, data: &mut Data, q: &[f64]) -> bool {
        self.forward_data(data, q).is_ok()
    }
    fn start_ranges(&self) -> Vec<(f64, f64)> {
        use std::f64::consts::PI;
        self.variables
            .iter()
            .zip(&self.kinds)
            .map(|(&(_, _, lo, hi), kind)| match kind {
                // a translation without limits: a metre either way
                JointKind::Prismatic => (lo.max(-1.0), hi.min(1.0)),
                _ => (lo.max(-PI), hi.min(PI)),
            })
            .collect()
    }
    fn project(&self, q: &mut [f64]) -> bool {
        crate::model::clamp_into(q, self.variables.iter().map(|&(_, _, lo, hi)| (lo, hi)))
    }
    fn wrap(&self, q: &mut [f64]) {
        for (v, x) in q.iter_mut().enumerate() {
            if self.kinds[v] != JointKind::Prismatic {
                crate::model::wrap_within(x, self.variables[v].2, self.variables[v].3);
            }
        }
    }
}

/// The motion of a joint at position `x` in its own frame: a turn about `z` or a
/// translation along it.
fn motion(kind: JointKind, x: f64) -> Pose {
    match kind {
        JointKind::Prismatic => {
            Pose::from_parts(Translation3::new(0.0, 0.0, x), Rotation3::identity())
        }
        _ => {
            let (s, c) = crate::trig::sin_cos(x);
            let r = nalgebra::Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
            Pose::from_parts(
                Translation3::identity(),
                Rotation3::from_matrix_unchecked(r),
            )
        }
    }
}

/// The URDF name of body `body` of module instance `m`: `m{m}.{module ID}.{body ID}`.
pub fn urdf_body_name(db: &ModuleDb, model: &AssemblyModel, m: usize, body: usize) -> String {
    let module = &db.modules[model.module_of(m)];
    format!("m{m}.{}.{}", module.id(), module.bodies[body].id)
}

/// Infinite limits (the format's default) are written as this finite number, since
/// URDF readers take no `inf`.
pub const URDF_UNLIMITED: f64 = f64::MAX;

fn urdf_geometry(g: &modrob_aim::module::Geometry) -> urdf_rs::Geometry {
    use modrob_aim::module::Shape;
    match &g.shape {
        Shape::Box { size } => urdf_rs::Geometry::Box {
            size: crate::urdf::vec3(size),
        },
        Shape::Cylinder { radius, length } => urdf_rs::Geometry::Cylinder {
            radius: *radius,
            length: *length,
        },
        Shape::Sphere { radius } => urdf_rs::Geometry::Sphere { radius: *radius },
        Shape::Mesh { file, scale, .. } => urdf_rs::Geometry::Mesh {
            filename: file.clone(),
            scale: Some(crate::urdf::vec3(scale)),
        },
    }
}

/// The URDF text of an assembly: one link per body (`m{i}.{module}.{body}`, its body
/// frame; mass, centre of mass and inertia; visual and collision geometry, meshes by
/// the path the database writes, relative to the database file), a link `world`
/// with a fixed joint to the base body at `basePose`, per module joint a revolute
/// (or, without position limits, continuous) or prismatic joint about `z` onto a
/// massless link of the joint frame and a fixed joint from it to the next body, and
/// fixed joints for the rigid connections between bodies. Limits are the database's
/// (infinite ones written as [`URDF_UNLIMITED`]).
pub fn to_urdf(
    db: &ModuleDb,
    assembly: &Assembly,
    model: &AssemblyModel,
    name: &str,
) -> Result<String, String> {
    use crate::urdf::origin;
    let finite = |x: f64| if x.is_finite() { x } else { URDF_UNLIMITED };
    let mut links = vec![urdf_rs::Link {
        name: "world".into(),
        inertial: urdf_rs::Inertial::default(),
        visual: Vec::new(),
        collision: Vec::new(),
    }];
    let mut joints = Vec::new();
    // the URDF link each node's frame is rigidly attached to, and the node's pose in it
    let mut attached: Vec<(String, Pose)> = Vec::with_capacity(model.nodes.len());
    let fixed = |name: String, parent: &str, child: &str, g: &Pose| urdf_rs::Joint {
        name,
        joint_type: urdf_rs::JointType::Fixed,
        origin: origin(g),
        parent: urdf_rs::LinkName {
            link: parent.to_string(),
        },
        child: urdf_rs::LinkName {
            link: child.to_string(),
        },
        axis: urdf_rs::Axis::default(),
        limit: urdf_rs::JointLimit::default(),
        calibration: None,
        dynamics: None,
        mimic: None,
        safety_controller: None,
    };
    for n in &model.nodes {
        let (link, pose) = match n.parent {
            None => ("world".to_string(), model.root),
            Some(p) => (attached[p].0.clone(), attached[p].1 * n.offset),
        };
        match n.kind {
            NodeKind::Body { module, body } => {
                let b = &db.modules[model.module_of(module)].bodies[body];
                let body_name = urdf_body_name(db, model, module, body);
                links.push(urdf_rs::Link {
                    name: body_name.clone(),
                    inertial: crate::urdf::inertial(&b.inertia),
                    visual: b
                        .visual
                        .iter()
                        .map(|g| urdf_rs::Visual {
                            name: None,
                            origin: origin(&g.pose),
                            geometry: urdf_geometry(g),
                            material: None,
                        })
                        .collect(),
                    collision: b
                        .collision
                        .iter()
                        .map(|g| urdf_rs::Collision {
                            name: None,
                            origin: origin(&g.pose),
                            geometry: urdf_geometry(g),
                        })
                        .collect(),
                });
                joints.push(fixed(
                    format!("{body_name}.mount"),
                    &link,
                    &body_name,
                    &pose,
                ));
                attached.push((body_name, Pose::identity()));
            }
            NodeKind::Joint {
                module,
                joint,
                kind,
                ..
            } => {
                let m = &db.modules[model.module_of(module)];
                let j = &m.joints[joint];
                let joint_name = format!("m{module}.{}.{}", m.id(), j.id);
                let frame = format!("{joint_name}.frame");
                links.push(urdf_rs::Link {
                    name: frame.clone(),
                    inertial: urdf_rs::Inertial::default(),
                    visual: Vec::new(),
                    collision: Vec::new(),
                });
                let joint_type = match kind {
                    JointKind::Prismatic => urdf_rs::JointType::Prismatic,
                    _ if !j.limits.lower.is_finite() && !j.limits.upper.is_finite() => {
                        urdf_rs::JointType::Continuous
                    }
                    _ => urdf_rs::JointType::Revolute,
                };
                joints.push(urdf_rs::Joint {
                    name: joint_name,
                    joint_type,
                    origin: origin(&pose),
                    parent: urdf_rs::LinkName { link },
                    child: urdf_rs::LinkName {
                        link: frame.clone(),
                    },
                    axis: urdf_rs::Axis {
                        xyz: urdf_rs::Vec3([0.0, 0.0, 1.0]),
                    },
                    limit: urdf_rs::JointLimit {
                        lower: if j.limits.lower.is_finite() {
                            j.limits.lower
                        } else {
                            -URDF_UNLIMITED
                        },
                        upper: finite(j.limits.upper),
                        effort: finite(j.limits.torque),
                        velocity: finite(j.limits.velocity),
                        acceleration: finite(j.limits.acceleration),
                        ..urdf_rs::JointLimit::default()
                    },
                    calibration: None,
                    dynamics: Some(urdf_rs::Dynamics {
                        damping: j.friction_viscous,
                        friction: j.friction_coulomb,
                    }),
                    mimic: None,
                    safety_controller: None,
                });
                attached.push((frame, Pose::identity()));
            }
            NodeKind::Connector { .. } => attached.push((link, pose)),
        }
    }
    let robot = urdf_rs::Robot {
        name: name.to_string(),
        version: None,
        links,
        joints,
        materials: Vec::new(),
    };
    let body = urdf_rs::write_to_string(&robot).map_err(|e| e.to_string())?;
    let mut s = String::from("<?xml version=\"1.0\"?>\n");
    s.push_str(&format!(
        "<!-- Written by modrob-kinematics from a CoBRA assembly of module set `{}`; links are the modules' body frames, mesh paths relative to the module database. -->\n",
        assembly.module_set
    ));
    s.push_str(&body);
    if !s.ends_with('\n') {
        s.push('\n');
    }
    Ok(s)
}
