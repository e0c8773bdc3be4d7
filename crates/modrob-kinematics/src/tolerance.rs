//! Every floating-point tolerance and default numerical parameter of this crate, in
//! one place (architecture choice 4: only geometry is floating point).

/// Two lengths, directions or matrix entries are equal when they differ by less than
/// this (absolute; the thesis' modules are of size 1–10).
pub const GEOMETRY: f64 = 1e-9;

/// Tolerance of the kinematic-equivalence tests (Def. 5.12, (5.40)–(5.43)): twists,
/// (d, α) pairs and end-link poses computed along different chains agree to this.
pub const EQUIVALENCE: f64 = 1e-7;

/// A direction counts as parallel to another when the sine of their angle is below
/// this.
pub const PARALLEL: f64 = 1e-9;

/// Default IK stopping tolerance (5.3): `|x_d − x_k| < ε` on the residual norm.
pub const IK_TOLERANCE: f64 = 1e-6;

/// Default IK iteration cap per start (5.58)–(5.59), for one IK call. The ACEF's
/// workspace check, which runs the NIK at every task point of every configuration,
/// caps it lower (`modrob_task::tolerance::CHECK_IK_ITERATIONS`, with fewer restarts)
/// and escalates where a point stays open.
pub const IK_MAX_ITERATIONS: usize = 100;

/// Default number of seeded random restarts after the first start, for one IK call
/// (the ACEF's check uses fewer: `modrob_task::tolerance::CHECK_IK_RESTARTS`).
pub const IK_RESTARTS: usize = 20;

/// Largest damping λ of the singularity-robust inverse (5.60), used at a singularity.
pub const IK_LAMBDA_MAX: f64 = 1e-1;

/// Manipulability `w = sqrt(det(J Jᵀ))` below which damping is switched on (5.60):
/// `λ = λ_max (1 − w/w₀)²` for `w < w₀` (Nakamura and Hanafusa's rule).
pub const IK_MANIPULABILITY_THRESHOLD: f64 = 1e-2;

/// Largest joint step (Euclidean norm, rad or length units) of one Newton–Raphson
/// iteration; longer steps are shortened to it.
pub const IK_MAX_STEP: f64 = 2.0;

/// Weight of the orientation rows (rad) against the position rows (length units) of
/// a full-pose IK target in the Newton–Raphson step and in the test of whether a
/// step helps: a length of the order of one module (the thesis' modules are of size
/// 1–10), so that a radian of orientation error counts as much as the displacement
/// it causes at that distance. The convergence test is on the unweighted residual.
pub const IK_ORIENTATION_WEIGHT: f64 = 5.0;

/// Levenberg–Marquardt safeguard of the NIK (5.3): the damping added to (5.60)'s λ
/// at the start and after the first refused step, relative to the mean diagonal of
/// the normal matrix `J Jᵀ`.
pub const IK_DAMPING_START: f64 = 3e-2;

/// Factor `ν` by which that damping grows after a refused step (Nielsen's rule; `ν`
/// doubles with every further refusal in a row).
pub const IK_DAMPING_INCREASE: f64 = 2.0;

/// Largest factor by which that damping shrinks after an accepted step (Nielsen's
/// rule `max(1/3, 1 − (2ρ − 1)³)` on the gain ratio `ρ`).
pub const IK_DAMPING_DECREASE: f64 = 3.0;

/// Memory of the non-monotone acceptance test of the NIK (Grippo, Lampariello and
/// Lucidi): a trial step is taken when its weighted squared residual is below the
/// largest of the last this many accepted iterates' (1: a plain decrease test).
pub const IK_NONMONOTONE_MEMORY: usize = 4;

/// An IK start is given up when the decrease of the squared residual predicted for
/// the next step by its linear model falls below this fraction of the squared
/// residual (a local minimum, or a singular valley with no way out at this damping):
/// the next seeded restart is cheaper than the crawl.
pub const IK_MIN_PREDICTED_DECREASE: f64 = 1e-3;

/// Iterations over which an IK start must halve its residual or be given up for
/// the next restart (`IkOptions::stall_window`; 0 turns the test off).
pub const IK_STALL_WINDOW: usize = 0;

/// Step of the central finite differences the tests compare Jacobians with.
pub const FINITE_DIFFERENCE_STEP: f64 = 1e-6;

/// Inverse dynamics (RNEA, CRBA, generalized gravity) equal Pinocchio's on the URDFs
/// modrob exports to this, relative to `1 + |value|` (the fixture
/// `fixtures/dynamics/pinocchio-reference.json`): the URDF's roll–pitch–yaw angles
/// and decimal numbers round each placement by a few ulps.
pub const DYNAMICS_REFERENCE: f64 = 1e-9;

/// A point lies on a clipping plane of a link solid ([`crate::solid`]) when its
/// distance is below this; clipped polygons with fewer than three points this far
/// apart are dropped.
pub const SOLID_CLIP: f64 = 1e-9;

/// A port bounds a link solid's box along an axis when its normal and position
/// agree with that side to this ([`crate::solid::link_solid`]); also the smallest
/// length of a cylinder's reference direction off its axis.
pub const SOLID_SEPARATION: f64 = 1e-6;

/// A joint shorter than this (JointLength 0 in a catalog, or a prismatic joint
/// pushed in) is a disc this thick, in drawings and collision checks.
pub const MIN_JOINT_LENGTH: f64 = 1e-3;

/// Two bodies collide when the distance between them is at most this (length units):
/// touching counts as colliding (the verdict of Pinocchio + coal's
/// `computeCollisions` at distance zero, up to rounding).
pub const COLLISION: f64 = 1e-9;

/// Closure residual (the NIK's pose residual of the loop's product of exponentials
/// against the identity, `modrob_kinematics::closure`) below which a loop counts as
/// closed.
pub const CLOSURE_TOLERANCE: f64 = 1e-10;

/// NIK iterations per start of the loop-closure solve.
pub const CLOSURE_ITERATIONS: usize = 200;

/// Seeded starts of the loop-closure solve (the zero posture first): a loop none
/// of whose starts closes is reported as not assemblable.
pub const CLOSURE_STARTS: usize = 24;

/// Singular values of the closure Jacobian below this, relative to the largest
/// (or to 1 if that is smaller), count as zero in its rank.
pub const CLOSURE_RANK: f64 = 1e-7;

/// Two closed postures are the same when no joint value differs by more than this
/// (rotations modulo 2π).
pub const CLOSURE_DISTINCT: f64 = 1e-5;

/// Length of the continuation step along a null direction of the closure Jacobian
/// that checks the measured mobility.
pub const CLOSURE_STEP: f64 = 1e-2;

/// Parallel axes, concurrent axes and zero screw parts in the classification of a
/// loop as planar or spherical.
pub const CLOSURE_GEOMETRY: f64 = 1e-6;
