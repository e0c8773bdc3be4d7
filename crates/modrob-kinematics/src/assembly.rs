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
        Ok(AssemblyModel {
            nodes,
            root: assembly.base_pose * mating_flip(),
            variables,
            tcp,
            modules: assembly.modules.clone(),
            module_index,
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

    /// The world pose of every node at joint positions `q`.
    pub fn forward(&self, q: &[f64]) -> Result<Vec<Pose>, String> {
        if q.len() != self.dof() {
            return Err(format!(
                "{} joint values given; the assembly has {} joints",
                q.len(),
                self.dof()
            ));
        }
        if let Some(x) = q.iter().find(|x| !x.is_finite()) {
            return Err(format!("joint value {x} is not a finite number"));
        }
        let mut poses: Vec<Pose> = Vec::with_capacity(self.nodes.len());
        for n in &self.nodes {
            let base = n.parent.map_or(self.root, |p| poses[p]);
            let mut g = base * n.offset;
            if let NodeKind::Joint { variable, kind, .. } = n.kind {
                g *= motion(kind, q[variable]);
            }
            poses.push(g);
        }
        Ok(poses)
    }

    /// The spatial Jacobian of the TCP at `q` (6 × n, rows `(v, w)` as in (5.7): column
    /// `j` is joint `j`'s unit twist in the world frame, `(−w × p, w)` for a revolute
    /// joint through `p` with axis `w`, `(w, 0)` for a prismatic one), zero for joints
    /// not between the base and the TCP.
    pub fn spatial_jacobian(&self, q: &[f64]) -> Result<DMatrix<f64>, String> {
        let poses = self.forward(q)?;
        let mut j = DMatrix::zeros(6, self.dof());
        let mut at = Some(self.tcp);
        while let Some(i) = at {
            if let NodeKind::Joint { variable, kind, .. } = self.nodes[i].kind {
                let g = poses[i];
                let w = g.rotation.matrix().column(2).into_owned();
                let p = g.translation.vector;
                let col: Vector6<f64> = match kind {
                    JointKind::Prismatic => Vector6::new(w.x, w.y, w.z, 0.0, 0.0, 0.0),
                    _ => {
                        let v = -w.cross(&p);
                        Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
                    }
                };
                j.set_column(variable, &col);
            }
            at = self.nodes[i].parent;
        }
        Ok(j)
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
