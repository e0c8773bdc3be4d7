//! Every floating-point tolerance of the planar code, in one place.
//!
//! Wrenches are scaled to unit length before any sign test (a positive scale does
//! not change force closure), so the tolerances below are dimensionless.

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
