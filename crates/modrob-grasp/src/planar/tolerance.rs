//! Every floating-point tolerance of the planar code, in one place.
//!
//! Wrenches are decided in normalised coordinates — moments about the curve's
//! [`centre`](crate::planar::PlanarCurve::centre) divided by its
//! [`size`](crate::planar::PlanarCurve::size), each wrench then scaled to unit
//! length (neither changes force closure) — so the tolerances below are
//! dimensionless and the verdicts do not depend on the object's scale.

/// Two unit edge wrenches whose cross product is shorter than this span no plane:
/// the pair is skipped in (7.30) (see [`crate::planar::GraspMap::face`]).
pub const PARALLEL: f64 = 1e-12;

/// A triple product `(w_i × w_j) · w_k` of unit wrenches, divided by `|w_i × w_j|`,
/// whose magnitude is below this counts as zero in SameSignQ (7.29).
pub const TRIPLE_PRODUCT: f64 = 1e-12;

/// Two contacts closer than this (relative to the curve's size) coincide
/// (they would lie on a diagonal Δ_ij of Def. 7.2).
pub const COINCIDENT: f64 = 1e-9;

/// A tangent shorter than this (relative to the curve's size) counts as zero length.
pub const ZERO_TANGENT: f64 = 1e-9;

/// Slack allowed when a contact parameter is checked against the curve's domain.
pub const DOMAIN: f64 = 1e-12;

/// A local search of the grasping energy that ends with its two contacts closer
/// than this (relative to the curve's size) has collapsed onto the diagonal of C_2
/// (the trivial minimum E = 0) and is dropped.
pub const OFF_DIAGONAL: f64 = 1e-6;

/// The grasping energy `κ/2 ‖p(u₁) − p(u₂)‖²` must be representable: the antipodal
/// search refuses curves whose size is outside [1/ENERGY_SIZE_LIMIT,
/// ENERGY_SIZE_LIMIT] (the energy overflows from ~1e154 and underflows below ~1e-154).
pub const ENERGY_SIZE_LIMIT: f64 = 1e150;

/// A critical point of the grasping energy: `|∇E|` below this, relative to the
/// curve's size squared.
pub const GRADIENT: f64 = 1e-10;

/// Hessian eigenvalues of the grasping energy smaller than this, relative to the
/// curve's size squared, are treated as zero (a degenerate critical point).
pub const HESSIAN: f64 = 1e-7;

/// Two critical points closer than this in the parameter space are the same.
pub const SAME_CRITICAL_POINT: f64 = 1e-5;

/// An antipodal pair satisfies (7.16) when `|n⁺(u_1) + n⁺(u_2)|` is below this.
pub const ANTIPODAL_NORMALS: f64 = 1e-6;

/// Friction coefficients above this are decided as this value by the grasp-map
/// test (7.29)–(7.31). The normal component of a unit edge of the friction sector
/// is about `1/μ`: beyond ~1e12 it would fall below [`TRIPLE_PRODUCT`] and a sector
/// that tends to a half-plane would be read as the tangent line (losing force
/// closure as μ grows), and the plane through one contact's two nearly opposite
/// edges is only accurate to about `2.2e-16·μ`. At 10⁶ that error stays near
/// 1e-10 and the sector's edges lie within 1e-6 rad of the tangent line.
/// Saturating keeps the verdict monotone in μ and constant above this value; a
/// grasp that needs a friction angle closer to 90° than that (two contacts less
/// than ~2e-6 of the object's size apart) is not force closure for this test.
pub const FRICTION_SATURATION: f64 = 1e6;

/// A planar 3R finger reaches a wrist point only when the cosine of its elbow
/// angle is at most `1 − REACH` in magnitude (the elbow at least ~2.6° from
/// stretched out or folded back, where the IK is singular).
pub const REACH: f64 = 1e-3;

/// Points of a curve in the polygon of the interference checks
/// ([`crate::planar::hand::Outline`]).
pub const OUTLINE_POINTS: usize = 360;

/// A fingertip cuts into the object when its centre is nearer than
/// `r·(1 − TIP_CONTACT)` to the object's outline (the polygon's chords lie up to
/// ~1e-4 of the size inside a smooth curve, and the fingertip touches it).
pub const TIP_CONTACT: f64 = 1e-3;

/// Intervals of the node table of the rolling coordinate
/// ([`crate::planar::RollingChart`]), each integrated by five-point Gauss–Legendre.
pub const ROLLING_CHART_NODES: usize = 2048;

/// Newton steps of τ⁻¹ stop below this fraction of a node interval.
pub const ROLLING_NEWTON: f64 = 1e-14;
