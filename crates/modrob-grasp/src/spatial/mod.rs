//! Spatial grasps: 3-D frictional force closure (thesis 7.2.3, 7.4.6; Zheng & Qian
//! 2005) and spherical-product surfaces (thesis 7.3.2).
//!
//! # The ray-shooting test
//!
//! A grasp is n contacts with positions r_i and frames R_i (first column the inward
//! normal), friction μ, and each friction cone linearised by an m-sided pyramid with
//! edges d_j (eq. (7)), giving primitive wrenches w_ij = [s_ij; r_i × s_ij],
//! s_ij = R_i d_j (eq. (8)). The grasp is force closure iff the origin is interior to
//! the convex hull H(W). With P the centroid of W, Liu's ray from P to the origin
//! leaves H(W) at Q; Zheng & Qian's shortcut (Thm. 2) reads the verdict from the
//! optimum of LP (2) with t = −P alone: z_max(−P) = d_2/d_1, force closure iff
//! z_max(−P) < 1.
//!
//! ```
//! use modrob_grasp::spatial::{GraspInput, force_closure, Options};
//! let text = std::fs::read_to_string(concat!(
//!     env!("CARGO_MANIFEST_DIR"), "/../../fixtures/grasps/zq-example1-mu05.json")).unwrap();
//! let grasp = GraspInput::from_json(&text).unwrap().to_grasp().unwrap();
//! let report = force_closure(&grasp, Options::default()).unwrap(); // unit wrenches
//! assert!(report.force_closure);
//! assert!((report.z_max.unwrap() - 0.7421).abs() < 1e-3); // printed 0.7421
//! ```
//!
//! Conventions (erratum 13): primitive wrenches are either used raw, as eq. (8) gives
//! them, or scaled to unit length, the paper's implicit choice; every [`Report`] says
//! which. The verdict never depends on the choice, the index z_max does.
//!
//! Degenerate grasps get verdicts, not NaN ([`Reason`]): fewer than seven wrenches,
//! affine rank below six, P at the origin, unbounded LP.
//!
//! # Solvers
//!
//! [`simplex`] is a dense two-phase simplex on the 6-row dual of (2) with fixed-size
//! nalgebra matrices, pricing the wrenches stored coordinate by coordinate
//! ([`Columns`]); [`conic`] solves the same LP with clarabel, the crate's general
//! solver, and the exact-cone variant with second-order cones; [`socp`] is a small
//! primal–dual interior-point method for that exact-cone SOCP (6 variables, a
//! handful of 3-D cones), which [`ForceClosureTest::test_exact`] uses, with clarabel
//! as its cross-check and fallback, both in the whitened wrench coordinates of
//! [`conic::ConeWhitening`].
//!
//! # z_max as an index
//!
//! z_max(−P) = d_2/d_1 measures how deep the origin sits in H(W): 0 when the origin is
//! P itself, 1 on the boundary, above 1 outside. Because the m-sided pyramid is
//! inscribed in the cone and contains the cone of friction μ cos(π/m), with the
//! raw centroid shared by both, z_exact(μ) ≤ z_pyramid(μ, m) ≤ z_exact(μ cos(π/m)).

pub mod antipodal;
pub mod bottle;
pub mod conic;
pub mod contact;
pub mod error;
pub mod input;
pub mod ray_shooting;
pub mod simplex;
pub mod socp;
pub mod surface;
pub mod tolerance;
pub mod wrench;

pub use antipodal::{
    antipodal_grasps, grasping_energy, is_antipodal, two_finger_fc, AntipodalGrasp,
    AntipodalOptions, Extremum, Subset, TwoFingerFc,
};
pub use bottle::{BottleContact, BottleGraspInput, SnuffBottle};
pub use contact::{Contact, ContactModel, Grasp};
pub use error::SpatialError;
pub use input::{grasp_from_json, ContactInput, GraspInput, Printed};
pub use ray_shooting::{
    affine_rank, force_closure, force_closure_exact, ForceClosureTest, LiuSteps, LpSolver, Options,
    Reason, Report,
};
pub use surface::{Curve, SphericalProduct, SurfaceInput, SurfacePoint};
pub use wrench::{centroid, edge_vector, primitive_wrenches, raw_centroid, Columns, WrenchScaling};

#[cfg(test)]
mod proptests;
#[cfg(test)]
mod surface_tests;
#[cfg(test)]
mod tests;
