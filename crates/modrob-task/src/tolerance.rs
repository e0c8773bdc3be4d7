//! Every numerical tolerance and default of modrob-task, in one place.

/// Workspace check (6.4.1): the NIK's iteration cap per start. A task point the
/// NIK does not reach within this many iterations (from any start) is out of reach.
/// Newton–Raphson "will converge to a solution within a few iterations if the
/// solution exists" (6.4.1); most of the ACEF's time goes to points out of reach,
/// which use up the cap at every start, so the cap is kept small. (On Table 6.3 at
/// 4 DOF, 30 iterations with 8 restarts find the same optimum as 100; 4 restarts
/// miss it.)
///
/// Why not the kinematics' default (`modrob_kinematics::tolerance::IK_MAX_ITERATIONS`,
/// 100, with [`CHECK_IK_RESTARTS`] against its 20 restarts): that one serves a single
/// IK call, where finding a solution matters more than its cost; the check runs the
/// NIK at every task point of every configuration a search evaluates (about 10⁵
/// times for the 5-DOF space of Table 4.3), the thesis' capped NIK with a small cap,
/// and escalates the two by [`DECIDE_ROUNDS`] where a point stays open.
pub const CHECK_IK_ITERATIONS: usize = 30;

/// Workspace check (6.4.1): the preset tolerance ε on `|x_d − x_k|` (in catalog
/// length units) within which a task point counts as reached.
pub const IK_TOLERANCE: f64 = 1e-6;

/// Workspace check (6.4.1): seeded random restarts after the zero posture (see
/// [`CHECK_IK_ITERATIONS`] for why fewer than the kinematics' default).
pub const CHECK_IK_RESTARTS: usize = 8;

/// The reach bound (`crate::reach`) rules out a task point only when it proves
/// every reachable position farther than the NIK's tolerance plus this margin (in
/// catalog length units), which covers the round-off of the bound and of the
/// forward kinematics.
pub const REACH_MARGIN: f64 = 1e-9;

/// The reach bound takes two consecutive revolute axes as one (coaxial: they turn
/// the chain as one joint) when the sine of their angle and their distance are both
/// below this (catalog length units; far below [`REACH_MARGIN`] over the reach of the
/// thesis' chains).
pub const REACH_COAXIAL: f64 = 1e-12;

/// Pruning of Ψ (`WorkspaceCheck::prune`): the budget of arc evaluations of the
/// reach bound (`crate::reach`) at every task point before any NIK runs. The cheap
/// tests (shells, axis boxes) cost nothing of it; a point the NIK reaches costs the
/// whole budget, so it is 0: only the cheap tests run before the NIK.
pub const PRUNE_FIRST_BUDGET: usize = 0;

/// Pruning of Ψ: the budget of the reach bound at a task point where the NIK's first
/// start has failed (most such points are out of reach, and the NIK's restarts there
/// cost `CHECK_IK_RESTARTS × CHECK_IK_ITERATIONS` iterations).
pub const PRUNE_BUDGET: usize = 64;

/// Singular values at or below this (relative to the largest) make a Jacobian
/// singular: the condition number is then infinite and the conditioning index 0.
pub const SINGULAR: f64 = 1e-12;

/// Two ACEF values closer than this (relative to the larger, at least 1) are equal
/// when searches are compared with the exhaustive optimum, when a GA run "reaches"
/// it, and when ties are broken towards the least configuration. The NIK stops
/// anywhere within [`IK_TOLERANCE`] of a point, which moves a TEC by about that much
/// relative to its size; kinematically equivalent configurations (Def. 5.12) then
/// differ in the sixth digit, so equality is taken at 1e-4.
pub const FITNESS_EQUAL: f64 = 1e-4;

/// The thesis' GA (6.5.2): how many times the initial population is redrawn when
/// every string has fitness 0, before the run proceeds with it anyway.
pub const GA_INITIAL_REDRAWS: usize = 1000;

/// The decided workspace check (`CheckMode::Decided`): rounds of the NIK and the
/// reach bound, each with four times the iterations, starts and bound budget of the
/// one before (and a tenth of the bound's give-up distance), before a point is
/// reported undecided. With the defaults the last round runs 480 iterations from
/// each of 144 starts and the bound with 65,536 arc evaluations.
pub const DECIDE_ROUNDS: u32 = 3;

/// The largest iteration cap per start a task file may ask for.
pub const MAX_IK_ITERATIONS: usize = 10_000;

/// The most restarts per point a task file may ask for.
pub const MAX_IK_RESTARTS: usize = 10_000;

/// Two IK solutions are the same branch when every joint variable agrees to this
/// (radians, revolute angles modulo 2π; catalog lengths for sliding joints).
pub const BRANCH_SAME: f64 = 1e-4;

/// Self-motion refinement of a redundant robot's branch (`Branch::Best`/`Worst`):
/// how many of the solutions from the seeded starts (the best, or the worst, by
/// their TEC) are moved to a local extremum on the self-motion manifold.
pub const REFINE_BRANCHES: usize = 2;

/// Self-motion refinement (`crate::selfmotion`): the most Newton (or gradient)
/// steps along the manifold. Newton's method converges quadratically near the
/// extremum, so a refinement that does not end by [`REFINE_GRADIENT`] within a few
/// dozen steps is at a kink or a singular posture; this bounds its cost there.
pub const REFINE_ITERATIONS: usize = 100;

/// Self-motion refinement: the first trust radius, the longest first step (radians,
/// the Euclidean length of the step in joint space).
pub const REFINE_FIRST_STEP: f64 = 0.1;

/// Self-motion refinement: the longest trust radius (radians): doubled after every
/// step taken, up to this, so a step is never far off the manifold for the NIK's
/// pull, and the refinement stays in its start's basin (the projected gradient it
/// replaced doubled its step without bound, and the NIK pulled steps of several
/// radians onto distant parts of the manifold).
pub const REFINE_MAX_STEP: f64 = 1.0;

/// Self-motion refinement: when no step longer than this (radians) improves the TEC
/// the refinement ends (at a kink of a criterion read from singular values, a
/// singular posture, or where the pull fails). A Newton step this short changes a
/// smooth TEC by about `½|H|·10⁻¹⁴`.
pub const REFINE_MIN_STEP: f64 = 1e-7;

/// Self-motion refinement: the refinement ends at a critical point, where the TEC's
/// gradient along the manifold (per radian) is below this times the TEC (at least 1,
/// as [`FITNESS_EQUAL`]). A further Newton step would change the TEC by about
/// `|g|²/2|H|`, some 10⁻¹² of it where the curvature `|H|` is of the TEC's size;
/// the central differences of [`REFINE_DIFFERENCE`] give the gradient to about
/// 10⁻⁸ of the TEC, so a tighter bound would chase their error.
pub const REFINE_GRADIENT: f64 = 1e-6;

/// Self-motion refinement: the step (radians) of the differences of the TEC and of
/// the Jacobian: central along the tangents (gradient, second derivatives, the
/// constraint's curvature; truncation error about `h²/6` of the third derivative),
/// forward along the row space (the multipliers, which only correct the Hessian).
/// Second differences lose `ε/h²` ≈ 10⁻⁸ of the TEC to rounding.
pub const REFINE_DIFFERENCE: f64 = 1e-4;

/// Self-motion refinement: the NIK's iteration cap when it pulls a step back onto
/// the manifold (the step starts near it).
pub const REFINE_PULL_ITERATIONS: usize = 20;

/// Self-motion refinement: the NIK pulls a step back onto the manifold to this
/// residual (catalog length units; far below [`IK_TOLERANCE`], one or two more
/// quadratically convergent iterations), so that the TECs of two postures compare
/// at about this relative precision and a Newton step near the extremum, whose gain
/// is far below [`IK_TOLERANCE`], is still seen to improve the TEC.
pub const REFINE_PULL_TOLERANCE: f64 = 1e-12;

/// Ψ alone under the best branch (`Acef::psi`): a point's first branch stops its
/// self-motion refinement once its TEC passes the least μ of the points settled so
/// far by this much (relative, and absolute below 1), since its μ can then no longer
/// be Ψ. The refinement climbs the manipulability by a determinant and μ is read
/// from the singular values; the two agree far closer than this, so the branch's μ
/// is still at least that least μ (and a branch that came out below it is refined
/// in full).
pub const PSI_REFINE_MARGIN: f64 = 1e-6;

/// A `base_pose` matrix is a rotation when `|RᵀR − I|` (largest entry) is below this.
pub const POSE_ROTATION: f64 = 1e-9;

/// The largest `max_dof` a task file may ask for: each DOF multiplies the space of
/// configurations (Table 4.3: by about 6 per DOF), and 12 is already beyond an
/// exhaustive search.
pub const MAX_DOF: usize = 12;

/// The most configurations an exhaustive search evaluates: its size (RobotEnumerate's
/// count, Section 4.3) is known before it starts, and a space past this is refused
/// with a hint instead of running for hours (the 4802 configurations of the 5-DOF
/// space of Table 4.3 take seconds; each DOF multiplies them by about 6).
pub const MAX_EXHAUSTIVE_CONFIGURATIONS: u64 = 1_000_000;

/// The largest population of the GA and NSGA-II.
pub const MAX_POPULATION: usize = 100_000;

/// The most assemblies Liu's rules may list for a task optimisation over a module
/// database (`modrob_task::modules`): each is listed once to find the distinct robots
/// (canonical forms) before any is evaluated, as `enumerate --liu` lists up to its own
/// limit for `distinct`.
pub const MAX_MODULE_ASSEMBLIES: u128 = 100_000;
