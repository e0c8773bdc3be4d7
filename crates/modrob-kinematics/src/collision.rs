//! Collisions (issue #22, item 4): every body's shape placed by forward kinematics,
//! self-collision between the pairs of bodies that are not adjacent through a
//! joint, collision with fixed obstacles of the workcell, and the minimum distance
//! over the pairs checked. Distances and intersection tests are parry's
//! (`parry3d-f64`, over glam): poses and points are converted at this module's
//! boundary, nothing else of the crate sees parry's types.
//!
//! **Shapes.** An AIM robot's bodies are the shapes of [`crate::solid`], the one
//! derivation the drawings and the URDF share: link `v_i` is its link solid (its box
//! when no port face cuts the box, as for every thesis module; otherwise the convex
//! hull of the cut solid), joint `e_k` an exact cylinder of radius
//! [`solid::joint_radius`] from its predecessor port's centre to its successor port's
//! centre ([`JointEnds`]; its length changes with a prismatic joint). An assembly's
//! bodies are its module database's collision geometry: boxes, cylinders (along
//! `z`), spheres, STL meshes taken as their **convex hulls**, and convex
//! decompositions in VRML (`.wrl`, as IMPROV's `convexDecompose/` files: one hull per
//! piece; a body whose collision meshes are in another format is checked with its
//! visual geometry, [`checked_geometry`]) — a solid, as the modules are, where a triangle soup would miss a body wholly inside another and
//! makes every query a traversal of its triangles; a module's shell is close to
//! convex, and a hull over-approximates it, so a posture found collision-free is.
//!
//! **Pairs.** AIM: every pair of bodies except a joint with either of its two links
//! and the two links a joint connects. Assembly: Timor's `ignore_collisions` of the
//! module database (`Module.py`, `ModuleAssembly.to_pin_robot`), default
//! `via_joint`: bodies rigidly connected (no joint between them) are never checked;
//! `via_joint` also skips the parent and child bodies of each joint; `rigid_via_joint`
//! skips every pair of bodies with one joint between their rigid groups; `rigid`
//! skips nothing more. Obstacles are checked against every robot body, not against
//! each other.
//!
//! **Verdict.** A pair collides when the distance between its shapes is at most
//! [`tolerance::COLLISION`] (touching counts); its signed distance is the distance,
//! or minus the penetration depth when it collides. [`check`] writes every checked
//! pair's signed distance and the colliding pairs into a [`CollisionData`] made once,
//! as `Data` is for forward kinematics.
//!
//! ```
//! use modrob_aim::{Aim, Catalog};
//! use modrob_kinematics::collision::{check, CollisionData, CollisionModel};
//! use modrob_kinematics::{forward_kinematics, Data, Model};
//! let aim = Aim::parse("1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0").unwrap();
//! let c = Catalog::thesis();
//! let model = Model::new(&aim, &c, 0).unwrap();
//! let cm = CollisionModel::from_aim(&aim, &c, &model).unwrap();
//! assert_eq!(cm.body_names()[..2], ["v1".to_string(), "v2".to_string()]);
//! let (mut data, mut cd) = (Data::new(&model), CollisionData::new(&cm));
//! forward_kinematics(&model, &mut data, &[0.0, 0.0, 0.0]).unwrap();
//! let report = check(&cm, &mut cd, &data.poses).unwrap();
//! assert!(report.min_distance.is_finite());
//! ```

use crate::assembly::{urdf_body_name, AssemblyModel, NodeKind};
use crate::error::KinematicsError;
use crate::mesh::{read_convex_pieces, read_stl};
use crate::model::Model;
use crate::se3::Pose;
use crate::solid::{self, JointEnds};
use crate::tolerance;
use modrob_aim::module::{Geometry, ModuleDb, Shape};
use modrob_aim::{Aim, Catalog};
use nalgebra::{Rotation3, UnitQuaternion, Vector3};
use parry3d_f64::math::{Pose as PPose, Rotation as PRotation, Vector as PVector};
use parry3d_f64::query;
use parry3d_f64::shape::{Ball, Cuboid, Cylinder, SharedShape};

/// A workcell obstacle: a named shape (box, cylinder along its `z`, sphere; a mesh
/// as its convex hull) fixed at a pose in the world frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Obstacle {
    /// Its name, as the report names it.
    pub name: String,
    /// The shape, in the obstacle's frame, and that frame in the world.
    pub geometry: Geometry,
}

/// Where a shape is.
#[derive(Clone, Debug)]
enum Attach {
    /// Fixed at `placement` in frame `frame` of the poses passed to [`check`].
    Frame { frame: usize, placement: Pose },
    /// Fixed in the world.
    World(Pose),
    /// The cylinder of an AIM joint (index into `joints`), rebuilt per posture.
    Joint(usize),
}

/// One shape of one body.
#[derive(Clone, Debug)]
struct Collider {
    body: usize,
    attach: Attach,
    shape: SharedShape,
}

/// The collision model of a robot, built once: its bodies (and obstacles), their
/// shapes, and the pairs that are checked.
#[derive(Clone, Debug)]
pub struct CollisionModel {
    names: Vec<String>,
    robot_bodies: usize,
    colliders: Vec<Collider>,
    /// Per body: its colliders (indices).
    of_body: Vec<Vec<usize>>,
    joints: Vec<JointEnds>,
    joint_radius: f64,
    /// Pairs of bodies checked for self-collision, `a < b`.
    self_pairs: Vec<(usize, usize)>,
    /// Pairs (robot body, obstacle) checked.
    obstacle_pairs: Vec<(usize, usize)>,
    /// The frames `check` needs.
    frames: usize,
}

/// The answer of [`check`] for one posture.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CollisionReport {
    /// The colliding pairs of robot bodies (indices into
    /// [`CollisionModel::body_names`], `a < b`), in the order of
    /// [`CollisionModel::self_pairs`].
    pub pairs: Vec<(usize, usize)>,
    /// The least signed distance over the self-collision pairs checked (`+∞` when
    /// none is checked).
    pub min_distance: f64,
    /// The colliding (robot body, obstacle) pairs.
    pub obstacle_pairs: Vec<(usize, usize)>,
    /// The least signed distance between a robot body and an obstacle (`+∞` when
    /// there are none).
    pub obstacle_min_distance: f64,
    /// The signed distance of every pair checked: the self pairs, then the
    /// obstacle pairs, in the model's order.
    pub distances: Vec<f64>,
}

impl CollisionReport {
    /// Whether two robot bodies collide.
    pub fn self_collision(&self) -> bool {
        !self.pairs.is_empty()
    }

    /// Whether no pair checked collides (neither self-collision nor an obstacle).
    pub fn collision_free(&self) -> bool {
        self.pairs.is_empty() && self.obstacle_pairs.is_empty()
    }
}

/// The workspace [`check`] writes into: world poses of the shapes, the rebuilt joint
/// cylinders and the report. Make one per model (and per thread).
#[derive(Clone, Debug)]
pub struct CollisionData {
    world: Vec<PPose>,
    cylinders: Vec<Cylinder>,
    /// The report of the last [`check`].
    pub report: CollisionReport,
}

impl CollisionData {
    /// A workspace for `model`.
    pub fn new(model: &CollisionModel) -> Self {
        CollisionData {
            world: vec![PPose::IDENTITY; model.colliders.len()],
            cylinders: vec![Cylinder::new(0.5, 0.5); model.colliders.len()],
            report: CollisionReport {
                distances: Vec::with_capacity(model.self_pairs.len() + model.obstacle_pairs.len()),
                ..CollisionReport::default()
            },
        }
    }
}

fn to_parry(g: &Pose) -> PPose {
    let q = UnitQuaternion::from_rotation_matrix(&g.rotation);
    let t = g.translation.vector;
    PPose::from_parts(
        PVector::new(t.x, t.y, t.z),
        PRotation::from_xyzw(q.i, q.j, q.k, q.w),
    )
}

fn pv(v: &Vector3<f64>) -> PVector {
    PVector::new(v.x, v.y, v.z)
}

/// parry's cylinders stand along `y`; the formats' along `z`: this turns `y` onto `z`.
fn y_to_z() -> Pose {
    Pose::from_parts(
        nalgebra::Translation3::identity(),
        Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
    )
}

fn shape_error(what: &str, problem: impl std::fmt::Display) -> KinematicsError {
    KinematicsError::Collision {
        problem: format!("{what}: {problem}"),
    }
}

/// The parry shape of `g` and its placement in its frame; `what` names it in errors.
/// The parry shapes of one geometry and their placements in the body frame: one
/// shape, or, for a convex decomposition (a VRML `.wrl` mesh), one hull per piece.
fn geometry_shapes(g: &Geometry, what: &str) -> Result<Vec<(SharedShape, Pose)>, KinematicsError> {
    let positive = |x: f64, name: &str| {
        if x.is_finite() && x > 0.0 {
            Ok(x)
        } else {
            Err(shape_error(
                what,
                format!("{name} {x} is not a positive length"),
            ))
        }
    };
    Ok(vec![match &g.shape {
        Shape::Box { size } => {
            for k in 0..3 {
                positive(size[k], "box side")?;
            }
            (SharedShape::new(Cuboid::new(pv(&(size / 2.0)))), g.pose)
        }
        Shape::Cylinder { radius, length } => (
            SharedShape::new(Cylinder::new(
                positive(*length, "cylinder length")? / 2.0,
                positive(*radius, "cylinder radius")?,
            )),
            g.pose * y_to_z(),
        ),
        Shape::Sphere { radius } => (
            SharedShape::new(Ball::new(positive(*radius, "sphere radius")?)),
            g.pose,
        ),
        Shape::Mesh {
            file,
            resolved,
            scale,
        } => {
            let hull = |points: &[PVector], piece: &str| {
                SharedShape::convex_hull(points).ok_or_else(|| {
                    shape_error(
                        what,
                        format!(
                            "the mesh {}{piece} has no solid convex hull",
                            resolved.display()
                        ),
                    )
                })
            };
            if is_convex_decomposition(file) {
                let pieces = read_convex_pieces(resolved).map_err(|e| shape_error(what, e))?;
                return pieces
                    .iter()
                    .enumerate()
                    .map(|(k, piece)| {
                        let points: Vec<PVector> =
                            piece.iter().map(|v| pv(&v.component_mul(scale))).collect();
                        Ok((hull(&points, &format!(" (piece {})", k + 1))?, g.pose))
                    })
                    .collect();
            }
            let mesh = read_stl(resolved).map_err(|e| shape_error(what, e))?;
            let points: Vec<PVector> = mesh
                .triangles
                .iter()
                .flatten()
                .map(|v| pv(&v.component_mul(scale)))
                .collect();
            (hull(&points, "")?, g.pose)
        }
    }])
}

/// Whether a mesh file is a convex decomposition in VRML (`.wrl`), read as one
/// convex piece per shape ([`read_convex_pieces`]).
fn is_convex_decomposition(file: &str) -> bool {
    file.to_ascii_lowercase().ends_with(".wrl")
}

/// The geometry of `body` that is checked: its collision geometry, or, when that
/// has a mesh in another format than STL (IMPROV's convex decompositions are VRML
/// files), its visual geometry.
pub fn checked_geometry(body: &modrob_aim::module::Body) -> &[Geometry] {
    let readable = body.collision.iter().all(|g| match &g.shape {
        Shape::Mesh { file, .. } => {
            file.to_ascii_lowercase().ends_with(".stl") || is_convex_decomposition(file)
        }
        _ => true,
    });
    if readable || body.visual.is_empty() {
        &body.collision
    } else {
        &body.visual
    }
}

impl CollisionModel {
    fn from_parts(
        names: Vec<String>,
        colliders: Vec<Collider>,
        joints: Vec<JointEnds>,
        joint_radius: f64,
        self_pairs: Vec<(usize, usize)>,
        frames: usize,
    ) -> Self {
        let mut of_body = vec![Vec::new(); names.len()];
        for (k, c) in colliders.iter().enumerate() {
            of_body[c.body].push(k);
        }
        CollisionModel {
            robot_bodies: names.len(),
            names,
            colliders,
            of_body,
            joints,
            joint_radius,
            self_pairs,
            obstacle_pairs: Vec::new(),
            frames,
        }
    }

    /// The collision model of an AIM robot (`model` built from `aim` and
    /// `catalog`): bodies `v1…` (links) and `e1…` (joints), see the module
    /// documentation. [`check`] takes the link poses of `Data::poses`.
    pub fn from_aim(aim: &Aim, catalog: &Catalog, model: &Model) -> Result<Self, KinematicsError> {
        let radius = solid::joint_radius(catalog, solid::JOINT_RADIUS);
        let n = aim.link_count();
        let mut names = Vec::new();
        let mut colliders = Vec::new();
        for (i, t) in aim.link_types().iter().enumerate() {
            let lt = catalog.link(t)?;
            let h = solid::link_half_extents(lt, radius);
            let cut = solid::link_solid(lt, radius);
            let shape = if cut == solid::Solid::cuboid(&h) {
                SharedShape::new(Cuboid::new(pv(&h)))
            } else {
                let points: Vec<PVector> = cut.vertices().map(pv).collect();
                SharedShape::convex_hull(&points).ok_or_else(|| {
                    shape_error(&format!("link v{} ({t})", i + 1), "its solid is flat")
                })?
            };
            names.push(format!("v{}", i + 1));
            colliders.push(Collider {
                body: i,
                attach: Attach::Frame {
                    frame: i,
                    placement: Pose::identity(),
                },
                shape,
            });
        }
        let joints = JointEnds::of(model, catalog)?;
        let mut adjacent = std::collections::HashSet::new();
        for (k, e) in joints.iter().enumerate() {
            names.push(format!("e{}", e.joint + 1));
            colliders.push(Collider {
                body: n + k,
                attach: Attach::Joint(k),
                // rebuilt per posture
                shape: SharedShape::new(Cylinder::new(0.5, radius)),
            });
            let (p, s) = (e.predecessor.0, e.successor.0);
            adjacent.insert((p.min(s), p.max(s)));
            adjacent.insert((p, n + k));
            adjacent.insert((s, n + k));
        }
        let total = names.len();
        let self_pairs = (0..total)
            .flat_map(|a| (a + 1..total).map(move |b| (a, b)))
            .filter(|p| !adjacent.contains(p))
            .collect();
        Ok(Self::from_parts(
            names, colliders, joints, radius, self_pairs, n,
        ))
    }

    /// The collision model of an assembly of real modules: one body per module body
    /// with collision geometry (named `m{i}.{module}.{body}`, as the URDF export
    /// names its links), pairs by the database's `ignore_collisions` (module
    /// documentation). [`check`] takes the node poses of
    /// [`AssemblyModel::forward`] (or `Data::poses` after
    /// [`AssemblyModel::forward_data`]).
    pub fn from_assembly(db: &ModuleDb, model: &AssemblyModel) -> Result<Self, KinematicsError> {
        #[derive(PartialEq)]
        enum Rule {
            Rigid,
            ViaJoint,
            RigidViaJoint,
        }
        let rule = match db.ignore_collisions.as_deref() {
            None | Some("via_joint") => Rule::ViaJoint,
            Some("rigid") => Rule::Rigid,
            Some("rigid_via_joint") => Rule::RigidViaJoint,
            Some(other) => {
                return Err(KinematicsError::Collision {
                    problem: format!(
                        "ignore_collisions `{other}` is none of `rigid`, `via_joint`, `rigid_via_joint`"
                    ),
                })
            }
        };
        // rigid groups: a joint node starts a new one
        let mut group = vec![0usize; model.nodes.len()];
        let mut groups = 1;
        // (parent group, child group) of every joint, and (module, joint) → those
        let mut joint_groups = Vec::new();
        for (i, n) in model.nodes.iter().enumerate() {
            group[i] = match (n.parent, &n.kind) {
                (_, NodeKind::Joint { .. }) => {
                    groups += 1;
                    joint_groups.push((n.parent.map_or(0, |p| group[p]), groups - 1));
                    groups - 1
                }
                (Some(p), _) => group[p],
                (None, _) => 0,
            };
        }
        let mut names = Vec::new();
        let mut colliders = Vec::new();
        // per body: (node, module, body index)
        let mut bodies = Vec::new();
        for (i, n) in model.nodes.iter().enumerate() {
            let NodeKind::Body { module, body } = n.kind else {
                continue;
            };
            let b = &db.modules[model.module_of(module)].bodies[body];
            let name = urdf_body_name(db, model, module, body);
            let k = names.len();
            for (g, geometry) in checked_geometry(b).iter().enumerate() {
                for (shape, placement) in geometry_shapes(
                    geometry,
                    &format!("body {name}, collision geometry {}", g + 1),
                )? {
                    colliders.push(Collider {
                        body: k,
                        attach: Attach::Frame {
                            frame: i,
                            placement,
                        },
                        shape,
                    });
                }
            }
            names.push(name);
            bodies.push((i, module, body));
        }
        let skip = |a: &(usize, usize, usize), b: &(usize, usize, usize)| {
            let (ga, gb) = (group[a.0], group[b.0]);
            if ga == gb {
                return true;
            }
            let via_one = joint_groups
                .iter()
                .any(|&(p, c)| (p, c) == (ga, gb) || (p, c) == (gb, ga));
            match rule {
                Rule::Rigid => false,
                Rule::RigidViaJoint => via_one,
                Rule::ViaJoint => {
                    // body – joint – body: the parent and child of one module joint
                    a.1 == b.1
                        && db.modules[model.module_of(a.1)].joints.iter().any(|j| {
                            (j.parent, j.child) == (a.2, b.2) || (j.parent, j.child) == (b.2, a.2)
                        })
                }
            }
        };
        let mut self_pairs = Vec::new();
        for a in 0..bodies.len() {
            for b in a + 1..bodies.len() {
                if !skip(&bodies[a], &bodies[b]) {
                    self_pairs.push((a, b));
                }
            }
        }
        Ok(Self::from_parts(
            names,
            colliders,
            Vec::new(),
            0.0,
            self_pairs,
            model.nodes.len(),
        ))
    }

    /// Adds workcell obstacles (checked against every robot body; see the module
    /// documentation). Errors name the obstacle whose shape is not valid.
    pub fn with_obstacles(mut self, obstacles: &[Obstacle]) -> Result<Self, KinematicsError> {
        for o in obstacles {
            let k = self.names.len();
            let shapes = geometry_shapes(
                &Geometry {
                    shape: o.geometry.shape.clone(),
                    pose: Pose::identity(),
                },
                &format!("obstacle `{}`", o.name),
            )?;
            let first = self.colliders.len();
            for (shape, placement) in shapes {
                self.colliders.push(Collider {
                    body: k,
                    attach: Attach::World(o.geometry.pose * placement),
                    shape,
                });
            }
            self.names.push(o.name.clone());
            self.of_body.push((first..self.colliders.len()).collect());
            for b in 0..self.robot_bodies {
                self.obstacle_pairs.push((b, k));
            }
        }
        Ok(self)
    }

    /// Every body's name (robot bodies, then obstacles), indexed as the report's
    /// pairs are.
    pub fn body_names(&self) -> &[String] {
        &self.names
    }

    /// The number of robot bodies (the obstacles follow them in
    /// [`Self::body_names`]).
    pub fn robot_bodies(&self) -> usize {
        self.robot_bodies
    }

    /// The pairs of robot bodies checked for self-collision, `a < b`.
    pub fn self_pairs(&self) -> &[(usize, usize)] {
        &self.self_pairs
    }

    /// The (robot body, obstacle) pairs checked.
    pub fn obstacle_pairs(&self) -> &[(usize, usize)] {
        &self.obstacle_pairs
    }

    /// Whether body `b` has any shape (an assembly's body may carry none).
    pub fn has_shape(&self, b: usize) -> bool {
        !self.of_body[b].is_empty()
    }
}

/// Checks the posture whose frames (an AIM's link poses, an assembly's node
/// poses, base/world frame) are `frames`: every self pair and obstacle pair of
/// `model`, into `data.report` (returned). Errors when `frames` is too short or a
/// pair of shapes has no distance query.
pub fn check<'a>(
    model: &CollisionModel,
    data: &'a mut CollisionData,
    frames: &[Pose],
) -> Result<&'a CollisionReport, KinematicsError> {
    if frames.len() < model.frames {
        return Err(KinematicsError::Collision {
            problem: format!(
                "{} frame poses given; the collision model needs {}",
                frames.len(),
                model.frames
            ),
        });
    }
    for (k, c) in model.colliders.iter().enumerate() {
        data.world[k] = match &c.attach {
            Attach::Frame { frame, placement } => to_parry(&(frames[*frame] * placement)),
            Attach::World(g) => to_parry(g),
            Attach::Joint(j) => {
                let s = model.joints[*j].span(frames);
                let length = s.length.max(tolerance::MIN_JOINT_LENGTH);
                let centre = s.from + s.axis * (length / 2.0);
                let r = Rotation3::rotation_between(&Vector3::y(), &s.axis).unwrap_or_else(|| {
                    Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
                });
                data.cylinders[k] = Cylinder::new(length / 2.0, model.joint_radius);
                to_parry(&Pose::from_parts(nalgebra::Translation3::from(centre), r))
            }
        };
    }
    let report = &mut data.report;
    report.pairs.clear();
    report.obstacle_pairs.clear();
    report.distances.clear();
    report.min_distance = f64::INFINITY;
    report.obstacle_min_distance = f64::INFINITY;
    let shape = |k: usize| -> &dyn parry3d_f64::shape::Shape {
        match model.colliders[k].attach {
            Attach::Joint(_) => &data.cylinders[k],
            _ => model.colliders[k].shape.as_ref(),
        }
    };
    let pair_distance = |a: usize, b: usize| -> Result<Option<f64>, KinematicsError> {
        let mut least: Option<f64> = None;
        for &ka in &model.of_body[a] {
            for &kb in &model.of_body[b] {
                let (ga, gb) = (shape(ka), shape(kb));
                let (wa, wb) = (&data.world[ka], &data.world[kb]);
                let unsupported = |_| KinematicsError::Collision {
                    problem: format!(
                        "no distance query between the shapes of {} and {}",
                        model.names[a], model.names[b]
                    ),
                };
                let mut d = match (ga.as_cuboid(), gb.as_cuboid()) {
                    // parry's cuboid–cuboid distance goes through its SAT closest
                    // points, which overstate the distance of some skew boxes (by 0.06
                    // on unit boxes, against coal and alternating projections): GJK
                    (Some(ca), Some(cb)) => {
                        query::details::distance_support_map_support_map(&wa.inv_mul(wb), ca, cb)
                    }
                    _ => {
                        query::distance(wa, ga, wb, gb)
                            .map_err(unsupported)?
                            .distance
                    }
                };
                if d <= tolerance::COLLISION {
                    // signed: minus the penetration depth
                    if let Some(c) = query::contact(wa, ga, wb, gb, 0.0).map_err(unsupported)? {
                        d = d.min(c.dist);
                    }
                }
                least = Some(least.map_or(d, |l: f64| l.min(d)));
            }
        }
        Ok(least)
    };
    let mut distances = std::mem::take(&mut report.distances);
    let (mut pairs, mut opairs) = (
        std::mem::take(&mut report.pairs),
        std::mem::take(&mut report.obstacle_pairs),
    );
    let (mut min_self, mut min_obstacle) = (f64::INFINITY, f64::INFINITY);
    for (list, out, least) in [
        (&model.self_pairs, &mut pairs, &mut min_self),
        (&model.obstacle_pairs, &mut opairs, &mut min_obstacle),
    ] {
        for &(a, b) in list {
            let d = pair_distance(a, b)?.unwrap_or(f64::INFINITY);
            distances.push(d);
            *least = least.min(d);
            if d <= tolerance::COLLISION {
                out.push((a, b));
            }
        }
    }
    let report = &mut data.report;
    report.distances = distances;
    report.pairs = pairs;
    report.obstacle_pairs = opairs;
    report.min_distance = min_self;
    report.obstacle_min_distance = min_obstacle;
    Ok(&data.report)
}

/// Whether a posture is collision-free, and its clearance: the answer a task
/// criterion needs (an IK branch is kept only when it is collision-free).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clearance {
    /// No self-collision and no obstacle hit.
    pub collision_free: bool,
    /// The least signed distance over every pair checked, self and obstacle
    /// (`+∞` when none is checked; negative when bodies interpenetrate).
    pub min_distance: f64,
}

/// [`check`] of an AIM robot's posture `q`: forward kinematics into `data`, then
/// the collision check into `cdata`, answered as a [`Clearance`].
pub fn aim_clearance(
    model: &Model,
    data: &mut crate::model::Data,
    collision: &CollisionModel,
    cdata: &mut CollisionData,
    q: &[f64],
) -> Result<Clearance, KinematicsError> {
    crate::model::forward_kinematics(model, data, q)?;
    let r = check(collision, cdata, &data.poses)?;
    Ok(Clearance {
        collision_free: r.collision_free(),
        min_distance: r.min_distance.min(r.obstacle_min_distance),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Translation3;

    fn boxes(a: Pose, b: Pose) -> (CollisionModel, Vec<Pose>) {
        let shape = SharedShape::new(Cuboid::new(PVector::new(0.5, 0.5, 0.5)));
        let colliders = (0..2)
            .map(|i| Collider {
                body: i,
                attach: Attach::Frame {
                    frame: i,
                    placement: Pose::identity(),
                },
                shape: shape.clone(),
            })
            .collect();
        (
            CollisionModel::from_parts(
                vec!["a".into(), "b".into()],
                colliders,
                Vec::new(),
                0.0,
                vec![(0, 1)],
                2,
            ),
            vec![a, b],
        )
    }

    fn at(x: f64, y: f64, z: f64) -> Pose {
        Pose::from_parts(Translation3::new(x, y, z), Rotation3::identity())
    }

    #[test]
    fn unit_boxes_apart_touching_and_overlapping() {
        for (x, d, hit) in [(1.5, 0.5, false), (1.0, 0.0, true), (0.75, -0.25, true)] {
            let (m, f) = boxes(at(0.0, 0.0, 0.0), at(x, 0.0, 0.0));
            let mut cd = CollisionData::new(&m);
            let r = check(&m, &mut cd, &f).unwrap();
            assert!(
                (r.min_distance - d).abs() < 1e-9,
                "x = {x}: {}",
                r.min_distance
            );
            assert_eq!(r.self_collision(), hit, "x = {x}");
        }
        // a corner towards a face: the box turned 45° about z, its edge √2/2 out
        let turned = Pose::from_parts(
            Translation3::new(2.0, 0.0, 0.0),
            Rotation3::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_4),
        );
        let (m, f) = boxes(at(0.0, 0.0, 0.0), turned);
        let mut cd = CollisionData::new(&m);
        let d = check(&m, &mut cd, &f).unwrap().min_distance;
        assert!((d - (1.5 - 0.5 * 2f64.sqrt())).abs() < 1e-9, "{d}");
    }

    #[test]
    fn skew_boxes_have_their_gjk_distance() {
        // two 1 × 1 × 4 boxes of the 3-R arm (5.22) at a posture where parry's
        // cuboid–cuboid closest points gave 1.2218; coal and alternating projections
        // give 1.16291
        let aim = Aim::parse("5 0 0 FB\n1 6 0 L\n0 1 10 L\n0 0 1 L\nR R R 0").unwrap();
        let c = Catalog::thesis();
        let model = Model::new(&aim, &c, 0).unwrap();
        let cm = CollisionModel::from_aim(&aim, &c, &model).unwrap();
        let mut data = crate::model::Data::new(&model);
        let q = [-2.628800703215492, 2.66306409178027, -2.312309199350624];
        crate::model::forward_kinematics(&model, &mut data, &q).unwrap();
        let mut cd = CollisionData::new(&cm);
        let r = check(&cm, &mut cd, &data.poses).unwrap();
        assert!(
            (r.min_distance - 1.162906194659).abs() < 1e-6,
            "{}",
            r.min_distance
        );
    }

    #[test]
    fn a_cylinder_and_a_box_and_a_sphere_obstacle() {
        // a z cylinder of radius 0.5, length 2 at the origin (an obstacle) against
        // a unit box at x = 2: distance 2 − 0.5 − 0.5 = 1; a sphere of radius 0.25
        // at z = 3 is 3 − 0.25 − 0.5 = 2.25 from the box (the box's top at 0.5).
        let (m, f) = boxes(at(0.0, 0.0, 100.0), at(2.0, 0.0, 0.0));
        let obstacles = [
            Obstacle {
                name: "post".into(),
                geometry: Geometry {
                    shape: Shape::Cylinder {
                        radius: 0.5,
                        length: 2.0,
                    },
                    pose: Pose::identity(),
                },
            },
            Obstacle {
                name: "ball".into(),
                geometry: Geometry {
                    shape: Shape::Sphere { radius: 0.25 },
                    pose: at(2.0, 0.0, 3.0),
                },
            },
        ];
        let m = m.with_obstacles(&obstacles).unwrap();
        let mut cd = CollisionData::new(&m);
        let r = check(&m, &mut cd, &f).unwrap();
        assert!(r.collision_free());
        assert_eq!(m.obstacle_pairs(), &[(0, 2), (1, 2), (0, 3), (1, 3)]);
        let d = &r.distances;
        // GJK on a curved shape: to its tolerance
        assert!((d[2] - 1.0).abs() < 1e-6, "{d:?}");
        assert!((d[4] - 2.25).abs() < 1e-6, "{d:?}");
        assert!((r.obstacle_min_distance - 1.0).abs() < 1e-6);
        // the cylinder stands along z: a box above its top at z = 1.5 touches it
        let f2 = vec![at(0.0, 0.0, 1.5), at(5.0, 0.0, 0.0)];
        let r = check(&m, &mut cd, &f2).unwrap();
        assert_eq!(r.obstacle_pairs, vec![(0, 2)]);
        // a bad obstacle is named
        let bad = Obstacle {
            name: "flat".into(),
            geometry: Geometry {
                shape: Shape::Sphere { radius: 0.0 },
                pose: Pose::identity(),
            },
        };
        let e = boxes(at(0., 0., 0.), at(3., 0., 0.))
            .0
            .with_obstacles(&[bad])
            .unwrap_err()
            .to_string();
        assert!(e.contains("obstacle `flat`") && e.contains("radius"), "{e}");
    }

    #[test]
    fn thesis_arm_pairs_skip_the_joints_neighbours() {
        let aim = Aim::parse("1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0").unwrap();
        let c = Catalog::thesis();
        let model = Model::new(&aim, &c, 0).unwrap();
        let cm = CollisionModel::from_aim(&aim, &c, &model).unwrap();
        // 4 links + 3 joints = 21 pairs, less 3 per joint
        assert_eq!(cm.self_pairs().len(), 21 - 9);
        let names = cm.body_names();
        let has = |a: &str, b: &str| {
            cm.self_pairs()
                .iter()
                .any(|&(x, y)| (names[x].as_str(), names[y].as_str()) == (a, b))
        };
        assert!(!has("v1", "v2") && !has("v1", "e1") && !has("v2", "e1"));
        assert!(has("v1", "v3") && has("v1", "e2"));
        // the joint cylinder of e1 ends on v2's port face: JointLength long
        let mut data = crate::model::Data::new(&model);
        crate::model::forward_kinematics(&model, &mut data, &[0.3, 0.2, 0.1]).unwrap();
        let ends = JointEnds::of(&model, &c).unwrap();
        assert!((ends[0].zero_length(&model) - c.dimensions.joint_length).abs() < 1e-12);
        let s = ends[0].span(&data.poses);
        assert!((s.length - c.dimensions.joint_length).abs() < 1e-12);
        // some postures of a grid over (θ2, θ3) collide, others do not
        let mut cd = CollisionData::new(&cm);
        let (mut hit, mut free) = (0, 0);
        for k in 0..256 {
            let t = |i: usize| std::f64::consts::PI * (i as f64 / 8.0 - 1.0);
            let q = [0.0, t(k % 16), t(k / 16)];
            crate::model::forward_kinematics(&model, &mut data, &q).unwrap();
            let r = check(&cm, &mut cd, &data.poses).unwrap();
            if r.self_collision() {
                hit += 1;
                assert!(r.min_distance <= tolerance::COLLISION);
            } else {
                free += 1;
                assert!(r.min_distance > 0.0);
            }
        }
        assert!(hit > 0 && free > 0, "{hit} colliding, {free} free");
    }
}
