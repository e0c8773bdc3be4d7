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

/// Clarabel's primal/dual tolerances for the general LP (the cross-check of the
/// dense simplex).
pub const CLARABEL_EPS: f64 = 1e-10;

/// Clarabel's primal/dual tolerances for the exact-cone SOCP: z_max to about this
/// relative accuracy, far below [`VERDICT_MARGIN`]'s neighbourhood of the boundary
/// that any solver tolerance leaves undecided.
pub const CLARABEL_EXACT_EPS: f64 = 1e-10;

/// The exact-cone interior-point method ([`super::socp`]) stops when the primal and
/// dual residuals of the self-dual embedding, relative to ‖h‖ = √K and ‖t‖ = 1 and
/// divided by τ, are below this (and the gap is below [`SOCP_GAP`]).
pub const SOCP_FEASIBILITY: f64 = 1e-10;

/// Absolute or relative duality gap sᵀz/τ² at which [`super::socp`] stops: z_max to
/// about this accuracy, like [`CLARABEL_EXACT_EPS`].
pub const SOCP_GAP: f64 = 1e-10;

/// [`super::socp`] certifies unboundedness (z_max = +∞) when a direction x with
/// tᵀx > 0 has ‖Gx + s‖ / (√K tᵀx) below this: −Gx lies in the cones up to that
/// relative residual.
pub const SOCP_INFEASIBILITY: f64 = 1e-9;

/// Fraction of the step to the boundary of the cones that [`super::socp`] takes.
pub const SOCP_STEP_FRACTION: f64 = 0.99;

/// A step length below this means [`super::socp`] has stalled (it then reports
/// failure and the test falls back to clarabel).
pub const SOCP_MIN_STEP: f64 = 1e-10;

/// Iteration limit of [`super::socp`] (a handful of cones converges in 10–20).
pub const SOCP_MAX_ITERATIONS: usize = 100;

/// Largest relative difference |z_ipm − z_clarabel| / max(1, z) between the dedicated
/// interior-point method and clarabel on the same exact-cone problem, checked in the
/// tests (both solve to about 1e-10).
pub const SOCP_CLARABEL_AGREEMENT: f64 = 1e-7;

/// Simplex steps θ at most this count as degenerate (also the tie width of the
/// ratio test).
pub const SIMPLEX_DEGENERATE_STEP: f64 = 1e-14;

/// A primitive wrench w lies on Liu's facet hyperplane when |(w − P)ᵀE − 1| is below this.
pub const FACET: f64 = 1e-7;

/// Vectors shorter than this (absolute) count as zero in frame and tangent
/// constructions on surfaces; two contact points closer than this times the
/// surface's size coincide (two-finger FC functions, antipodality).
pub const GEOMETRIC_ZERO: f64 = 1e-9;

/// Relative size below which a curve value or derivative counts as zero when
/// –(R-3) are checked.
pub const SURFACE_REGULARITY: f64 = 1e-9;

/// the profile's end tangents must have |f_2'| ≤ this · ‖f'‖ (zero slope).
pub const SURFACE_SLOPE: f64 = 1e-7;

/// A finger is at a pole when u is within this fraction of the profile domain of 0 or u_max.
pub const POLE: f64 = 1e-6;

/// Antipodality (7.14)–(7.16): |d̂·n⁺_1| ≥ 1 − ANTIPODAL and n⁺_1·n⁺_2 ≤ −1 + ANTIPODAL.
pub const ANTIPODAL: f64 = 1e-6;

/// Two antipodal grasps are the same when both contact points agree within this
/// (relative to the object's size).
pub const SAME_GRASP: f64 = 1e-5;

/// Step, as a fraction of the parameter domains, of the neighbours used to classify
/// a critical point of E_3, and the relative change of E_3 that counts.
pub const CLASSIFY_STEP: f64 = 1e-3;
/// See [`CLASSIFY_STEP`].
pub const CLASSIFY_ENERGY: f64 = 1e-13;

/// A critical point of E_3 (Newton search for saddles): ‖∇E_3‖ at most this times
/// the object's size squared.
pub const CRITICAL_GRADIENT: f64 = 1e-11;

/// Step, as a fraction of each parameter domain, of the central differences of ∇E_3
/// that make the Hessian of the Newton search.
pub const NEWTON_DIFFERENCE: f64 = 1e-6;

/// Friction coefficients above this are decided as this value (and a soft
/// finger's torsional friction γ above this times the grasp's size). The raw
/// primitive wrenches of a pyramid are about μ times longer along the tangent
/// planes than along the normals, and a soft finger's torsion γ/μ times shorter;
/// the LP's pivot and condition tolerances ([`SIMPLEX_PIVOT`],
/// [`SIMPLEX_CONDITION`]) and the exact-cone solvers lose their grip on such sets
/// from μ ≈ 10³ (on the raw rows two soft fingers at μ = 10³ stall clarabel, and
/// rarely already at 10², which is why the exact-cone test solves whitened rows,
/// [`super::conic::ConeWhitening`]), the normal components of unit wrenches (≈ 1/μ) sink towards the verdict margin, and from
/// μ ≈ 1e154 the wrenches overflow. At 10² the edges lie within 0.01 rad (0.6°)
/// of the tangent plane; a grasp that needs a steeper friction angle is decided
/// as not force closure. Saturating keeps the verdict monotone in μ (and γ) and
/// constant above this value.
pub const FRICTION_SATURATION: f64 = 1e2;

/// Positions are used as given when the grasp's size L (the largest distance of a
/// contact from the centroid c of the contact positions) lies in
/// [1/SIZE_RANGE, SIZE_RANGE] and ‖c‖ ≤ [`CENTROID_OFFSET`] · L; otherwise the
/// grasp is decided with positions (r − c)/L (and γ/L), which changes no verdict
/// but keeps forces and moments of comparable size (the moments of a grasp of
/// size L are about L times its forces, and a far-away origin adds a large c × f
/// to every moment, both of which drive the wrench set towards the rank
/// tolerance). The paper's grasps (L ≈ 2 and ≈ 30) are used as given.
pub const SIZE_RANGE: f64 = 100.0;

/// See [`SIZE_RANGE`].
pub const CENTROID_OFFSET: f64 = 10.0;

/// Two contacts at different positions closer than this, relative to the grasp's
/// size, cannot be told apart by their moments in double precision: the grasp is
/// refused rather than decided as if they coincided.
pub const POSITION_RESOLUTION: f64 = 1e-9;
