//! Planar grasps (thesis 7.1–7.4).
//!
//! The object is a smooth boundary curve `p(u)` ([`PlanarCurve`]: [`Disk`],
//! [`Ellipse`], uniform cubic [`BSpline`]s, or your own type). A grasp is a tuple of
//! contact parameters `q = (u_1, …, u_n)` in the contact configuration space C_n
//! (Defs. 7.1, 7.2; [`ContactSpace`]). On top of that:
//!
//! - [`two_finger`]: squeezing and expanding force-closure grasps (7.6)–(7.9) and
//!   the force-closure regions of C_2 with their boundary curves ([`regions`]);
//! - [`grasp_map`]: the grasp map W (7.13) of friction-sector edge wrenches and the
//!   qualitative n-finger test `ForceClosure` (7.29)–(7.31);
//! - [`surfaces`]: FC-surfaces of Types I and II (7.35)–(7.46) and their number (7.47);
//! - [`modes`]: FCGRASPID (7.4.3.2), FC-m contact modes and gait transition regions
//!   (7.4.4) over grids of C_3;
//! - [`antipodal`]: the grasping energy (7.17) and antipodal grasps (Def. 7.5,
//!   Prop. 7.6) found by multistart constrained optimisation (7.22) with tunnelling;
//! - [`hand`], [`rolling`], [`gaits`]: dextrous manipulation (7.4.5) — a hand of
//!   planar 3R fingers with circular fingertips (Fig. 7.14), rolling by the contact
//!   equations (7.52)–(7.53), and finger gaits planned by an exhaustive search that
//!   proves the fewest relocations (Example of 7.4.5.3, Figs. 7.15–7.16);
//!
//! Pictures of all of the above are drawn by `modrob-draw` (its `grasp` module)
//! from the data computed here ([`RegionGrid2`], [`ModeSlice`], [`AntipodalReport`]).
//!
//! # Conventions
//!
//! - The parameter of a closed curve runs counter-clockwise; the outward normal is
//!   `n⁺ = [ŷ, −x̂]` (errata 10b: the thesis prints `[−ŷ, x̂]`, which is the inward
//!   normal of a counter-clockwise curve). With the true outward normal the printed
//!   inequalities (7.6)–(7.7) describe squeezing grasps and (7.8)–(7.9) expanding
//!   ones. A curve whose object lies on its right says so through
//!   [`PlanarCurve::orientation`].
//! - Contacts are 0-based in the API and 1-based in every printout (CLI, pictures,
//!   thesis pages), as the thesis numbers fingers.
//! - Every floating-point tolerance lives in [`tolerance`].
//!
//! ```
//! use modrob_grasp::planar::{Ellipse, force_closure};
//! let e = Ellipse::new(4.0, 2.5).unwrap();
//! // Two fingers at the ends of the major axis: a squeezing grasp.
//! assert!(force_closure(&e, &[0.0, std::f64::consts::PI], 0.3).unwrap());
//! // Two fingers close together: no force closure.
//! assert!(!force_closure(&e, &[0.0, 0.2], 0.3).unwrap());
//! ```

pub mod antipodal;
pub mod bspline;
pub mod curve;
mod error;
pub mod gaits;
pub mod grasp_map;
pub mod hand;
pub mod modes;
pub mod regions;
pub mod rolling;
pub mod spec;
pub mod surfaces;
pub mod tolerance;
pub mod two_finger;

pub use antipodal::{
    critical_points, energy_gradient, energy_hessian, grasping_energy, AntipodalOptions,
    AntipodalReport, CriticalKind, CriticalPoint, FoundBy,
};
pub use bspline::BSpline;
pub use curve::{check_friction, ContactSpace, Disk, Ellipse, PlanarCurve};
pub use error::PlanarError;
pub use gaits::{
    contacts_text, finger_sets_text, plan_manipulation, ManipulationPlan, Phase, PhaseKind,
    PlanOptions, SearchStats,
};
pub use grasp_map::{force_closure, same_sign_q, EdgeWrenches, GraspMap};
pub use hand::{Elbow, Finger, Hand, Violation};
pub use modes::{fc_grasp_id, ModeGrid3, ModeShares, ModeSlice};
pub use regions::{fc_curves, FcCurveFamily, FcCurveSegment, RegionGrid2};
pub use rolling::{
    contact_rates, HandState, Manipulation, ObjectMotion, RollEnd, RollOutcome, RollingChart,
};
pub use spec::Object;
pub use surfaces::{fc_surface_count, fc_surfaces, FcSurface, FcSurfaceType};
pub use two_finger::{two_finger_grasp, TwoFingerGrasp};
