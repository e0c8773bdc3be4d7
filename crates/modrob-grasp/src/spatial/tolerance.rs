//! Every floating-point tolerance of the spatial force-closure code, in one place.
//!
//! Tolerances that compare lengths or pivots are *relative*: they are multiplied by
//! the largest absolute entry of the data they act on (see the callers).

/// A contact frame R_i is accepted as a rotation when every entry of RᵀR − I is at
/// most this in absolute value and det R > 0. The paper prints frames to four
/// decimals (deviations up to ~2e-4), so the tolerance admits them; frames are used
/// as given, not re-orthonormalised (erratum 14 depends on this).
pub const FRAME_ORTHONORMALITY: f64 = 1e-3;

/// Relative size below which an eigenvalue of the wrench scatter matrix
/// Σ (w − P)(w − P)ᵀ counts as zero when the rank of the wrench set is computed.
pub const RANK_RELATIVE: f64 = 1e-10;

/// Norm of the centroid P below which P counts as the origin itself. Then the
/// origin is the centroid of a full-rank point set, hence interior: force closure
/// with z_max = 0, no LP needed.
pub const CENTROID_AT_ORIGIN: f64 = 1e-12;

/// Relative pivot tolerance of the dense simplex ratio test.
pub const SIMPLEX_PIVOT: f64 = 1e-9;

/// Reduced costs above −SIMPLEX_OPTIMALITY count as non-negative (optimality).
pub const SIMPLEX_OPTIMALITY: f64 = 1e-10;

/// Basic variables above −SIMPLEX_FEASIBILITY count as non-negative; a phase-1
/// residual above it means the dual LP is infeasible (LP (2) unbounded).
pub const SIMPLEX_FEASIBILITY: f64 = 1e-9;

/// Largest accepted 1-norm condition number of the final simplex basis; a worse
/// basis means the wrench set is numerically rank deficient.
pub const SIMPLEX_CONDITION: f64 = 1e12;

/// Verdict margin: force closure iff z_max < 1 − VERDICT_MARGIN. A grasp whose ray
/// meets ∂H(W) at the origin itself (z_max = 1) is not force closure.
pub const VERDICT_MARGIN: f64 = 1e-9;

/// Clarabel's primal/dual tolerances for the general LP and the exact-cone SOCP.
pub const CLARABEL_EPS: f64 = 1e-10;
