#![doc = include_str!("../README.md")]
//!
//! ## Overview
//!
//! The modular robot as a mechanism (Chen 1994, Chapter 5): a product-of-exponentials
//! model built automatically from any tree-structured AIM.
//!
//! - [`ports`]: connecting lines and port conversion tables (Defs. 5.1, 5.2), joint
//!   twists, the initial position of a dyad `T_ij(0)` (5.16)–(5.21) and the
//!   initial-position-table entries `L_z` (Def. 5.5), all from the catalog's port
//!   geometry.
//! - [`model`]: [`Model`] (built once: twists in the predecessor frame, `T_ij(0)`,
//!   breadth-first order from the base) and [`Data`] (every link's pose, every joint's
//!   base-frame twist, Jacobians, scratch), as Pinocchio separates them;
//!   [`forward_kinematics`] is `TreeRobotKinematics` (5.1.3) and allocates nothing;
//!   [`end_link_kinematics`] evaluates one link's path only (the IK's inner loop).
//! - [`batch`]: [`forward_kinematics_many`], the poses of many postures at once,
//!   several postures to a SIMD register, the same to the bit as posture by posture.
//! - [`closure`]: closed-loop sub-assemblies (4.4, Example 4.19): a loop AIM cut
//!   into a tree [`Model`], closed by the NIK from seeded starts (the loop's product
//!   of exponentials equal to the identity), its mobility as `N − rank` of the
//!   closure Jacobian checked by continuation, beside the Grübler–Kutzbach counts.
//! - [`jacobian`]: spatial (5.25)–(5.27), body (5.62) and end-link (5.69)–(5.71)
//!   Jacobians of any link of a tree.
//! - [`ik`]: Newton–Raphson IK with the singularity-robust inverse (5.60), position or
//!   full pose, seeded restarts, several end links at once; its at most 6 × 6 normal
//!   matrices are factored by a small `L D Lᵀ` kernel of its own (private module
//!   `ldl`).
//! - [`equivalence`]: kinematic equivalence of AIMs (Def. 5.12) with the `(d, α)`
//!   pre-test (5.40)–(5.43) and end-link symmetric rotations (5.34), its extension
//!   to branching trees, and a partition of any list of AIMs into kinematic
//!   equivalence classes.
//! - [`dynamics`]: inverse dynamics of any tree — recursive Newton–Euler [`rnea`],
//!   [`generalized_gravity`] and the joint-space inertia matrix by the
//!   composite-rigid-body algorithm [`crba`] — on one [`DynamicsModel`] that both an
//!   AIM [`Model`] (link types with masses) and an [`assembly::AssemblyModel`] lower
//!   into, with a [`DynamicsData`] workspace.
//! - [`urdf`]: URDF export of any tree through `urdf-rs`.
//! - [`assembly`]: kinematics of assemblies of real modules (CoBRA/Timor module
//!   databases): every body's pose, the TCP, its spatial Jacobian.
//!
//! Conventions (architecture choice 3): twists are `(v, w)` (5.7); links and joints
//! are 0-based in this API and 1-based in messages; joint variables follow the AIM's
//! columns (a C joint takes two, rotation then translation); the base frame is the
//! reference frame; a joint's zero position puts its two ports face to face with
//! their keys aligned. Tolerances live in [`tolerance`].
//!
//! ```
//! use modrob_aim::{Aim, Catalog};
//! use modrob_kinematics::{forward_kinematics, spatial_jacobian, Data, Model};
//! let aim = Aim::parse("1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0").unwrap();
//! let model = Model::new(&aim, &Catalog::thesis(), 0).unwrap();
//! let mut data = Data::new(&model);
//! forward_kinematics(&model, &mut data, &[0.0, 0.0, 0.0]).unwrap();
//! // Example 5.6, (5.23): T_23(0) translates by (−j − w, 0, −l) = (−2, 0, −3).
//! let t23 = data.poses[1].inverse() * data.poses[2];
//! assert!((t23.translation.vector - nalgebra::Vector3::new(-2.0, 0.0, -3.0)).norm() < 1e-12);
//! let js = spatial_jacobian(&model, &mut data, &[0.0, 0.0, 0.0], 3).unwrap();
//! assert_eq!(js.shape(), (6, 3));
//! ```

pub mod assembly;
pub mod batch;
pub mod closure;
pub mod collision;
pub mod dynamics;
pub mod equivalence;
pub mod error;
pub mod ik;
pub mod jacobian;
mod ldl;
pub mod mesh;
pub mod mjcf;
pub mod model;
pub mod ports;
pub mod sample;
pub mod se3;
pub mod solid;
pub mod tolerance;
pub mod trig;
pub mod urdf;

pub use batch::{forward_kinematics_many, BatchData};
pub use closure::{
    close_loop, close_loops, ClosureOptions, LoopClosure, LoopKind, LoopModel, LoopTally,
};
pub use dynamics::{crba, generalized_gravity, rnea, DynamicsData, DynamicsModel};
pub use equivalence::{
    kinematic_classes, kinematically_equivalent, tree_equivalent, Equivalence, TreeEquivalence,
};
pub use error::KinematicsError;
pub use ik::{
    solve_ik, solve_ik_from, solve_ik_many, solve_ik_weighted, IkOptions, IkSolution, IkTarget,
    Starts,
};
pub use jacobian::{body_jacobian, end_link_jacobian, end_link_jacobian_6, spatial_jacobian};
pub use mjcf::{mjcf_bodies, to_mjcf, MjcfBody, MjcfJoint};
pub use model::{dyad_transform, end_link_kinematics, forward_kinematics, Data, Dyad, Model};
pub use se3::{Pose, Twist};
pub use urdf::{to_urdf, urdf_joint_name, urdf_robot};
