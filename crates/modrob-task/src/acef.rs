//! The assembly configuration evaluation function (ACEF) of serial robots (6.4):
//! the workspace check by NIK with an iteration cap and restarts (6.4.1), the TEC
//! at every task point, the total performance μ (6.1), the structural preference Φ
//! (6.3) and `Ψ = Φ·μ` (Def. 6.5).
//!
//! A task point is *reached*, *unreachable* (proved by the [`ReachBound`]) or
//! *undecided* ([`PointStatus`]); the default [`CheckMode::Decided`] escalates the
//! NIK's starts and iterations and the bound's budget until each point is decided
//! or a generous budget is spent, and [`CheckMode::ThesisCap`] is the thesis' capped
//! NIK. μ_i is the TEC of the best, worst or first IK branch ([`Branch`]; best by
//! default, so Ψ is the robot's and not the NIK's path's). The bound only ever
//! rules out points no joint values reach, so Ψ is the same with and without it.

use crate::error::TaskError;
use crate::load::{Holding, Load};
use crate::preference::Preference;
use crate::reach::ReachBound;
use crate::robot::{AimRobot, ModuleRobot, TaskRobot};
use crate::task::{measures, total_performance, Criterion, JacobianMeasures, TaskPoint, TaskSpec};
use crate::tolerance;
use modrob_aim::{Aim, Catalog};
use modrob_kinematics::collision::{CollisionModel, Obstacle};
use modrob_kinematics::ik::IkModel;
use modrob_kinematics::{Data, DynamicsModel, IkOptions, IkTarget, Model, Pose, Starts};
use nalgebra::{DMatrix, Point3, Vector3};
use std::sync::atomic::{AtomicU64, Ordering};

/// How the workspace check decides whether a task point is reached (6.4.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum CheckMode {
    /// Decide every point: the NIK from the seeded starts; where none converges the
    /// reach bound ([`ReachBound`]) with its full budget; then rounds with four times
    /// the iterations, four times the starts (a new seeded stream) and a bound with
    /// four times the budget and a tenth of the give-up distance, up to
    /// [`tolerance::DECIDE_ROUNDS`] rounds. A point is then *reached*, *unreachable*
    /// (proved) or, when the budget is spent, *undecided* — reported, never counted
    /// as reached or as out of reach.
    Decided,
    /// The thesis' check: the NIK with its iteration cap and restarts, and a point it
    /// misses is taken as out of reach (6.4.1: "this task point is considered out of
    /// reach"). The reach bound still proves points out of reach where it can;
    /// others the NIK misses are reported undecided, and Ψ = 0 there as in the thesis.
    ThesisCap,
}

impl CheckMode {
    const NAMES: [(CheckMode, &'static str); 2] = [
        (CheckMode::Decided, "decided"),
        (CheckMode::ThesisCap, "thesis-cap"),
    ];

    /// Reads `decided` or `thesis-cap`.
    pub fn parse(name: &str) -> Result<Self, TaskError> {
        from_name(&Self::NAMES, "mode", name, "\"decided\" or \"thesis-cap\"")
    }

    /// The name the task file uses.
    pub fn name(self) -> &'static str {
        name_of(&Self::NAMES, self)
    }
}

/// The value called `name` in `table`; errors name the task-file key `field` and
/// the choices `expected`.
fn from_name<T: Copy>(
    table: &[(T, &'static str)],
    field: &'static str,
    name: &str,
    expected: &'static str,
) -> Result<T, TaskError> {
    table
        .iter()
        .find(|(_, n)| *n == name)
        .map(|&(v, _)| v)
        .ok_or_else(|| TaskError::Parameter {
            name: field,
            value: format!("`{name}`"),
            expected,
        })
}

/// The name of `value` in `table`.
fn name_of<T: Copy + PartialEq>(table: &[(T, &'static str)], value: T) -> &'static str {
    table
        .iter()
        .find(|(v, _)| *v == value)
        .map_or("", |&(_, n)| n)
}

/// Which IK solution's TEC is μ_i (6.2.2: "μ_i is obtained by substituting the
/// solution of the inverse kinematics for task point i to the TEC").
///
/// A robot reaches a point in several postures. For a non-redundant robot (as many
/// joint variables as task coordinates) they are isolated: the *branches* of its
/// inverse kinematics, each found from some of the seeded starts. For a redundant
/// robot (more joint variables than task coordinates) the postures form a
/// continuum, the self-motion manifold; there each converged solution is moved
/// along the manifold (a safeguarded Newton method on the TEC in the coordinates
/// of the Jacobian's null space, every step pulled back onto the manifold by the
/// NIK, until the TEC's gradient along the manifold vanishes: `crate::selfmotion`)
/// to a local maximum of the TEC for `Best` or a local minimum for `Worst`, so a
/// branch is a local extremum of the TEC on the self-motion manifold, reached from
/// the seeded starts: the solutions of the starts are scored, and the most extreme
/// few ([`tolerance::REFINE_BRANCHES`]) are refined.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Branch {
    /// The largest TEC over the distinct solutions found from every seeded start: a
    /// property of the robot, not of the NIK's path (the default).
    Best,
    /// The smallest TEC over them.
    Worst,
    /// The NIK's first solution (zero posture, then the seeded restarts in turn), as
    /// the thesis takes it: depends on the NIK's path.
    First,
}

impl Branch {
    const NAMES: [(Branch, &'static str); 3] = [
        (Branch::Best, "best"),
        (Branch::Worst, "worst"),
        (Branch::First, "first"),
    ];

    /// Reads `best`, `worst` or `first`.
    pub fn parse(name: &str) -> Result<Self, TaskError> {
        from_name(
            &Self::NAMES,
            "branch",
            name,
            "\"best\", \"worst\" or \"first\"",
        )
    }

    /// The name the task file uses.
    pub fn name(self) -> &'static str {
        name_of(&Self::NAMES, self)
    }

    /// The direction a redundant robot's branch is refined in: up the TEC for
    /// `Best` (1), down for `Worst` (−1), not at all for `First` (0).
    fn sign(self) -> f64 {
        match self {
            Branch::Best => 1.0,
            Branch::Worst => -1.0,
            Branch::First => 0.0,
        }
    }
}

/// The workspace check's settings (6.4.1).
#[derive(Clone, Debug, PartialEq)]
pub struct WorkspaceCheck {
    /// Iteration cap per start in the first round.
    pub max_iterations: usize,
    /// The tolerance ε on the position (and orientation) error.
    pub tolerance: f64,
    /// Seeded random restarts after the zero posture in the first round.
    pub restarts: usize,
    /// Seed of the restarts (the same for every configuration, so Ψ is a function
    /// of the AIM alone and every search sees the same value).
    pub seed: u64,
    /// The NIK's damping and step (5.60): the damping λ at a singularity and the
    /// longest joint step of one iteration (`IkOptions::lambda_max`, `max_step`).
    /// They move the NIK's path, not the robot: with [`Branch::Best`] Ψ does not
    /// depend on them.
    pub damping: (f64, f64),
    /// Which solution's TEC is μ_i.
    pub branch: Branch,
    /// How a point is decided.
    pub mode: CheckMode,
    /// Use the reach bound ([`ReachBound`]): its cheap tests at every point before
    /// any NIK, its branch and bound where the NIK's first start fails and, in the
    /// decided mode, between rounds. A point is only ever ruled out when no joint
    /// values come within the tolerance of it, so Ψ is the same without it; without
    /// it the decided mode cannot prove a point out of reach (it stays undecided).
    pub prune: bool,
    /// Require collision-free postures (issue #22, item 5): an IK solution whose
    /// posture collides with itself (the bodies of
    /// `modrob_kinematics::collision`, pairs adjacent through a joint skipped) or
    /// with the workcell's obstacles ([`Acef::with_obstacles`]) is rejected like one
    /// that did not converge, so the NIK goes on to the next start, and a branch is
    /// kept only when collision-free. A point reached only in collision is then
    /// undecided (the reach bound knows no bodies). Off by default (the thesis' check
    /// has no geometry).
    pub collision_free: bool,
    /// Require postures that hold the task's load ([`Acef::with_load`]; gravity
    /// alone when the task gives none) within this share of every joint's torque
    /// limit (issue #22, item 5): a posture whose torque ratio `max_j |τ_j| /
    /// τ_max_j` ([`crate::load`]) exceeds it is rejected as a colliding one is (1 =
    /// within the limits; 0.8 keeps a 20 % margin). `None` (the default) requires
    /// nothing.
    pub max_torque_ratio: Option<f64>,
}

impl Default for WorkspaceCheck {
    fn default() -> Self {
        WorkspaceCheck {
            max_iterations: tolerance::CHECK_IK_ITERATIONS,
            tolerance: tolerance::IK_TOLERANCE,
            restarts: tolerance::CHECK_IK_RESTARTS,
            seed: 0,
            damping: (
                modrob_kinematics::tolerance::IK_LAMBDA_MAX,
                modrob_kinematics::tolerance::IK_MAX_STEP,
            ),
            branch: Branch::Best,
            mode: CheckMode::Decided,
            prune: true,
            collision_free: false,
            max_torque_ratio: None,
        }
    }
}

impl WorkspaceCheck {
    /// The thesis' check: capped NIK, its first solution (6.4.1, 6.2.2).
    pub fn thesis() -> Self {
        WorkspaceCheck {
            branch: Branch::First,
            mode: CheckMode::ThesisCap,
            ..WorkspaceCheck::default()
        }
    }

    /// Refuses a zero iteration cap, a tolerance that is not positive and finite,
    /// and restarts or iterations beyond [`tolerance::MAX_IK_ITERATIONS`] and
    /// [`tolerance::MAX_IK_RESTARTS`].
    pub fn validate(&self) -> Result<(), TaskError> {
        if self.max_iterations == 0 || self.max_iterations > tolerance::MAX_IK_ITERATIONS {
            return Err(TaskError::Parameter {
                name: "max_iterations",
                value: self.max_iterations.to_string(),
                expected: "from 1 to 10000",
            });
        }
        if self.restarts > tolerance::MAX_IK_RESTARTS {
            return Err(TaskError::Parameter {
                name: "restarts",
                value: self.restarts.to_string(),
                expected: "at most 10000",
            });
        }
        let (lambda, step) = self.damping;
        if !(lambda.is_finite() && lambda > 0.0 && step.is_finite() && step > 0.0) {
            return Err(TaskError::Parameter {
                name: "damping",
                value: format!("{lambda}, {step}"),
                expected: "a positive finite λ and step",
            });
        }
        if let Some(r) = self.max_torque_ratio {
            if !(r.is_finite() && r > 0.0) {
                return Err(TaskError::Parameter {
                    name: "max_torque_ratio",
                    value: r.to_string(),
                    expected: "a positive finite share of the torque limits (1 = within them)",
                });
            }
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return Err(TaskError::Parameter {
                name: "tolerance",
                value: self.tolerance.to_string(),
                expected: "a positive finite number",
            });
        }
        Ok(())
    }

    /// What the check requires of a posture beyond reaching the point, as a
    /// clause for the text reports (`; postures free of collisions; holding the
    /// load within 0.8 of the torque limits`); empty for the thesis' check.
    pub fn requirements(&self) -> String {
        let mut out = String::new();
        if self.collision_free {
            out.push_str("; postures free of collisions");
        }
        if let Some(r) = self.max_torque_ratio {
            out.push_str(&format!(
                "; holding the load within {r} of the torque limits"
            ));
        }
        out
    }

    /// Round `k` of the check: iteration cap, number of starts and their seed.
    fn round(&self, k: u32) -> (usize, usize, u64) {
        let f = 4usize.pow(k);
        (
            self.max_iterations * f,
            (self.restarts + 1) * f,
            self.seed.wrapping_add(u64::from(k)),
        )
    }

    fn rounds(&self) -> u32 {
        match self.mode {
            CheckMode::Decided => tolerance::DECIDE_ROUNDS,
            CheckMode::ThesisCap => 1,
        }
    }
}

/// Whether a task point is in the workspace.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PointStatus {
    /// Some posture puts the end link within the tolerance of the point.
    Reached,
    /// Proved out of reach by the reach bound: no joint values come within the
    /// tolerance.
    Unreachable,
    /// Neither: the NIK found no posture within the budget and nothing proves the
    /// point out of reach (scored 0, as the thesis scores a miss).
    Undecided,
}

/// One IK branch found at a task point.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct BranchEvaluation {
    /// The TEC there.
    pub tec: f64,
    /// The joint values.
    pub angles: Vec<f64>,
}

/// What the workspace check found at one task point.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct PointEvaluation {
    /// Reached, unreachable or undecided.
    pub status: PointStatus,
    /// Joint values of the chosen branch (empty when not reached).
    pub angles: Vec<f64>,
    /// The measures of 6.2.2 of the Jacobian there (`None` when not reached).
    pub measures: Option<JacobianMeasures>,
    /// The TEC `μ_i` (0 when not reached).
    pub value: f64,
    /// Every distinct branch found, in the order found (one with [`Branch::First`]).
    pub branches: Vec<BranchEvaluation>,
}

impl PointStatus {
    /// `reached`, `unreachable` or `undecided`, as text and JSON print it.
    pub fn name(self) -> &'static str {
        match self {
            PointStatus::Reached => "reached",
            PointStatus::Unreachable => "unreachable",
            PointStatus::Undecided => "undecided",
        }
    }
}

impl PointEvaluation {
    /// Whether the point is reached.
    pub fn reached(&self) -> bool {
        self.status == PointStatus::Reached
    }

    fn not_reached(status: PointStatus) -> Self {
        PointEvaluation {
            status,
            angles: Vec::new(),
            measures: None,
            value: 0.0,
            branches: Vec::new(),
        }
    }
}

/// One configuration's ACEF in detail.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Evaluation {
    /// Φ(A), eq. (6.3).
    pub phi: u8,
    /// The points evaluated, in task order; empty when Φ = 0. [`Acef::evaluate`]
    /// evaluates every point; [`Acef::psi`] stops at the first unreachable one (6.4:
    /// "there is no need to proceed").
    pub points: Vec<PointEvaluation>,
    /// μ(A), eq. (6.1): 0 when a point is not reached.
    pub mu: f64,
    /// Ψ(A) = Φ(A)·μ(A), eq. (6.5).
    pub psi: f64,
    /// With a load ([`Acef::with_load`]) and [`Acef::evaluate`]: for every point of
    /// `points`, the torque ratio `max_j |τ_j| / τ_max_j` of holding the load at its
    /// chosen posture ([`crate::load`]), `None` where the point is not reached;
    /// empty without a load.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub torque_ratios: Vec<Option<f64>>,
}

impl Evaluation {
    /// The evaluation before the workspace check: Φ alone.
    fn structural(phi: u8) -> Self {
        Evaluation {
            phi,
            points: Vec::new(),
            mu: 0.0,
            psi: 0.0,
            torque_ratios: Vec::new(),
        }
    }

    /// The worst torque ratio over the reached points (the task's torque margin is
    /// its complement); `None` without a load or with no point reached.
    pub fn worst_torque_ratio(&self) -> Option<f64> {
        self.torque_ratios
            .iter()
            .flatten()
            .copied()
            .reduce(f64::max)
    }

    /// Whether Ψ = 0 only because some point is undecided (none is unreachable).
    pub fn undecided(&self) -> bool {
        self.points
            .iter()
            .any(|p| p.status == PointStatus::Undecided)
            && !self
                .points
                .iter()
                .any(|p| p.status == PointStatus::Unreachable)
    }
}

/// The ACEF of a serial fixed-base robot for a task (Fig. 6.5): the task points,
/// the TEC, the MAP, the workspace check and where the base stands in the world.
#[derive(Debug)]
pub struct Acef<'c> {
    catalog: &'c Catalog,
    task: TaskSpec,
    criterion: Criterion,
    preference: Preference,
    check: WorkspaceCheck,
    /// The base module's frame in the world frame of the task points.
    base_pose: Pose,
    /// Workcell obstacles, poses in the world frame of the task points (checked with
    /// [`WorkspaceCheck::collision_free`]).
    obstacles: Vec<Obstacle>,
    /// The load held at the task points: the one given by [`Acef::with_load`], or
    /// gravity alone when only [`WorkspaceCheck::max_torque_ratio`] asks for one.
    load: Option<Load>,
    undecided: AtomicU64,
}

impl<'c> Acef<'c> {
    /// The ACEF of `task` under `criterion` and `preference` on `catalog`, the base
    /// module's own frame being the world frame of the task points.
    pub fn new(
        catalog: &'c Catalog,
        task: TaskSpec,
        criterion: Criterion,
        preference: Preference,
        check: WorkspaceCheck,
    ) -> Result<Self, TaskError> {
        check.validate()?;
        let load = check.max_torque_ratio.map(|_| Load::default());
        Ok(Acef {
            catalog,
            task,
            criterion,
            preference,
            check,
            base_pose: Pose::identity(),
            obstacles: Vec::new(),
            load,
            undecided: AtomicU64::new(0),
        })
    }

    /// The same ACEF with workcell `obstacles` (poses in the world frame of the task
    /// points), which [`WorkspaceCheck::collision_free`] checks every posture against.
    pub fn with_obstacles(mut self, obstacles: Vec<Obstacle>) -> Self {
        self.obstacles = obstacles;
        self
    }

    /// The same ACEF holding `load` at the task points: [`Acef::evaluate`] reports
    /// the torque ratio of every chosen posture and
    /// [`WorkspaceCheck::max_torque_ratio`] bounds it. The robots' dynamics come
    /// from the catalog's (or module database's) masses and torque limits.
    pub fn with_load(mut self, load: Load) -> Self {
        self.load = Some(load);
        self
    }

    /// The load held at the task points: the one given, or gravity alone when only
    /// [`WorkspaceCheck::max_torque_ratio`] asks for it.
    pub fn load(&self) -> Option<&Load> {
        self.load.as_ref()
    }

    /// The robot of `aim`'s serial chain as the task asks for it: with its bodies'
    /// collision model (obstacles in its base frame) under
    /// [`WorkspaceCheck::collision_free`], and holding the task's load ([`Acef::load`]).
    pub fn aim_robot(&self, aim: &Aim) -> Result<AimRobot, TaskError> {
        let mut robot = AimRobot::new(Model::new(aim, self.catalog, 0)?)?;
        if self.check.collision_free {
            let cm = CollisionModel::from_aim(aim, self.catalog, robot.model())?
                .with_obstacles(&self.obstacles_in_base())?;
            robot = robot.with_collisions(cm);
        }
        if let Some(load) = self.load() {
            let d = DynamicsModel::from_model_any_mass(robot.model(), self.catalog)?;
            robot = robot.with_holding(Holding::new(d, load, &self.base_pose));
        }
        Ok(robot)
    }

    /// The robot of assembly `a` over the module database `db` as the task asks for
    /// it ([`Acef::aim_robot`]'s counterpart): built at the identity (the ACEF's
    /// `base_pose` places it), with its collision model and dynamics where asked.
    pub fn module_robot(
        &self,
        db: &modrob_aim::module::ModuleDb,
        a: &modrob_aim::cobra::Assembly,
    ) -> Result<ModuleRobot, TaskError> {
        let mut robot = ModuleRobot::new(crate::modules::candidate_model(db, a)?);
        if self.check.collision_free {
            let cm = CollisionModel::from_assembly(db, robot.model())?
                .with_obstacles(&self.obstacles_in_base())?;
            robot = robot.with_collisions(cm);
        }
        if let Some(load) = self.load() {
            let limited = db
                .modules
                .iter()
                .any(|m| m.joints.iter().any(|j| j.limits.torque.is_finite()));
            if !limited {
                return Err(TaskError::Structure(format!(
                    "[load] / max_torque_ratio: no joint of the module database `{}` has a torque limit, so no torque ratio can be read",
                    db.name
                )));
            }
            let d = DynamicsModel::from_assembly(robot.model(), db)?;
            robot = robot.with_holding(Holding::new(d, load, &self.base_pose));
        }
        Ok(robot)
    }

    /// The obstacles in the frame of the robot's base (the base stands at
    /// `base_pose` in the world frame of the task points).
    fn obstacles_in_base(&self) -> Vec<Obstacle> {
        let to_base = self.base_pose.inverse();
        self.obstacles
            .iter()
            .map(|o| {
                let mut o = o.clone();
                o.geometry.pose = to_base * o.geometry.pose;
                o
            })
            .collect()
    }

    /// Whether the posture `q` may serve a task point: always, unless
    /// [`WorkspaceCheck::collision_free`] asks for a collision-free one or
    /// [`WorkspaceCheck::max_torque_ratio`] bounds the torques that hold the load.
    fn admissible<R: TaskRobot>(
        &self,
        robot: &R,
        data: &mut Data,
        q: &[f64],
    ) -> Result<bool, TaskError> {
        if self.check.collision_free && !robot.collision_free(data, q)? {
            return Ok(false);
        }
        if let Some(max) = self.check.max_torque_ratio {
            if robot.torque_ratio(data, q)?.is_some_and(|r| r > max) {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// The same ACEF with the base module's frame at `pose` in the world frame of
    /// the task points (`base_pose` of the structure specification).
    pub fn with_base_pose(mut self, pose: Pose) -> Self {
        self.base_pose = pose;
        self
    }

    /// The task.
    pub fn task(&self) -> &TaskSpec {
        &self.task
    }
    /// The TEC.
    pub fn criterion(&self) -> Criterion {
        self.criterion
    }
    /// The MAP.
    pub fn preference(&self) -> &Preference {
        &self.preference
    }
    /// The catalog.
    pub fn catalog(&self) -> &'c Catalog {
        self.catalog
    }
    /// The workspace check settings.
    pub fn workspace_check(&self) -> &WorkspaceCheck {
        &self.check
    }
    /// The base module's pose in the world frame.
    pub fn base_pose(&self) -> &Pose {
        &self.base_pose
    }
    /// How many evaluations so far ended with Ψ = 0 because a point was undecided
    /// (none unreachable): the answers a search could not rank for certain.
    pub fn undecided_evaluations(&self) -> u64 {
        self.undecided.load(Ordering::Relaxed)
    }

    /// Def. 6.5 in detail for the AIM `aim` with its base at row 0: Φ by (6.3); if
    /// Φ = 1, the workspace check and the TEC at every task point (6.4.1), μ by
    /// (6.1), and Ψ = Φ·μ.
    ///
    /// Errors when the AIM is not a serial chain from the base or does not fit the
    /// catalog.
    pub fn evaluate(&self, aim: &Aim) -> Result<Evaluation, TaskError> {
        self.walk(aim, true)
    }

    /// Ψ(A), eq. (6.5): [`Acef::evaluate`] stopped at the first point proved out of
    /// reach (the same Ψ).
    pub fn psi(&self, aim: &Aim) -> Result<f64, TaskError> {
        Ok(self.walk(aim, false)?.psi)
    }

    /// Def. 6.5 in detail for a robot that is not an AIM over the catalog (an
    /// assembly of real modules, [`crate::robot::TaskRobot`]): Φ = 1, as the MAP's
    /// rules (6.3.3) are predicates on the thesis' joint patterns; the workspace
    /// check and the TEC at every task point, μ and Ψ = μ, by the same walk as
    /// [`Acef::evaluate`]. The robot's base frame is the one `base_pose` places.
    pub fn evaluate_robot<R: TaskRobot>(&self, robot: &R) -> Result<Evaluation, TaskError> {
        self.walk_robot(robot, Evaluation::structural(1), true)
    }

    /// Ψ of a robot that is not an AIM ([`Acef::evaluate_robot`] stopped at the first
    /// point proved out of reach: the same Ψ).
    pub fn psi_robot<R: TaskRobot>(&self, robot: &R) -> Result<f64, TaskError> {
        Ok(self
            .walk_robot(robot, Evaluation::structural(1), false)?
            .psi)
    }

    /// The task point `p` as the NIK's target in the base frame.
    fn target(&self, p: &TaskPoint) -> IkTarget {
        match p.ik_target() {
            IkTarget::Position(x) => IkTarget::Position(
                self.base_pose
                    .inverse_transform_point(&Point3::from(x))
                    .coords,
            ),
            IkTarget::Pose(t) => IkTarget::Pose(self.base_pose.inverse() * t),
        }
    }

    /// The one walk over the task points: Φ (6.3); if Φ = 1, the reach bound's
    /// cheap tests at every point before any NIK ([`WorkspaceCheck::prune`]); then
    /// the workspace check (6.4.1) in three passes, each only where the ones before
    /// leave Ψ open: (1) the first round at every point in task order, stopping at a
    /// point proved unreachable; (2) the escalating rounds at the points still
    /// undecided; (3) where every point is reached, the branches of each and the TEC
    /// by the branch policy. μ (6.1) and Ψ = Φ·μ. With `all` (the detailed
    /// evaluation) no pass stops early, so every point gets its status and branches;
    /// Ψ is the same either way.
    fn walk(&self, aim: &Aim, all: bool) -> Result<Evaluation, TaskError> {
        let phi = self.preference.structural_preference(self.catalog, aim)?;
        let e = Evaluation::structural(phi);
        if phi == 0 {
            return Ok(e);
        }
        let robot = self.aim_robot(aim)?;
        self.walk_robot(&robot, e, all)
    }

    /// [`Acef::walk`] on a robot, from its Φ on (`e`, with Φ = `e.phi` > 0).
    fn walk_robot<R: TaskRobot>(
        &self,
        robot: &R,
        mut e: Evaluation,
        all: bool,
    ) -> Result<Evaluation, TaskError> {
        let phi = e.phi;
        let threshold = self.check.tolerance + tolerance::REACH_MARGIN;
        let bound = if self.check.prune {
            robot.reach_bound()
        } else {
            None
        };
        let targets: Vec<IkTarget> = self.task.points().iter().map(|p| self.target(p)).collect();
        let mut found: Vec<Found> = targets
            .iter()
            .map(|t| {
                let proved = bound.as_ref().is_some_and(|b| {
                    b.proves_unreachable_within(
                        &target_position(t),
                        threshold,
                        tolerance::PRUNE_FIRST_BUDGET,
                        crate::reach::GIVE_UP,
                    )
                });
                if proved {
                    Found::Unreachable
                } else {
                    Found::Open
                }
            })
            .collect();
        let unreachable = |f: &[Found]| f.iter().any(|x| matches!(x, Found::Unreachable));
        let mut data = Data::new(robot.ik());
        let rounds = self.check.rounds();
        'passes: for pass in 0..2 {
            if !all && unreachable(&found) {
                break;
            }
            if pass == 1 && !all {
                self.escalate_for_psi(robot, &mut data, &targets, bound.as_ref(), &mut found)?;
                break;
            }
            let (from, to) = if pass == 0 { (0, 1) } else { (1, rounds) };
            for (i, t) in targets.iter().enumerate() {
                if !matches!(found[i], Found::Open) {
                    continue;
                }
                found[i] = self.decide(robot, &mut data, t, bound.as_ref(), from..to, true)?;
                if !all && matches!(found[i], Found::Unreachable) {
                    break 'passes;
                }
            }
        }
        let reached_all = found.iter().all(|f| matches!(f, Found::Reached { .. }));
        if reached_all && !all && self.check.branch == Branch::Best {
            e.points = self.best_for_psi(robot, &mut data, &targets, &found)?;
        } else {
            for (i, f) in found.iter().enumerate() {
                let status = match f {
                    Found::Reached { .. } => PointStatus::Reached,
                    Found::Unreachable => PointStatus::Unreachable,
                    Found::Open => PointStatus::Undecided,
                };
                if status != PointStatus::Reached || !(all || reached_all) {
                    e.points.push(PointEvaluation::not_reached(status));
                    if !all && status == PointStatus::Unreachable {
                        break;
                    }
                    continue;
                }
                let p = &self.task.points()[i];
                e.points
                    .push(self.branches(robot, &mut data, p, &targets[i], f)?);
            }
        }
        if all && self.load().is_some() {
            for p in &e.points {
                let r = if p.reached() {
                    robot.torque_ratio(&mut data, &p.angles)?
                } else {
                    None
                };
                e.torque_ratios.push(r);
            }
        }
        if reached_all {
            let values: Vec<f64> = e.points.iter().map(|p| p.value).collect();
            e.mu = total_performance(&values);
            e.psi = f64::from(phi) * e.mu;
        } else if e.undecided() {
            self.undecided.fetch_add(1, Ordering::Relaxed);
        }
        Ok(e)
    }

    /// Ψ's points under [`Branch::Best`] when every point is reached. Ψ = min_i μ_i
    /// (6.1), and refining a redundant robot's branch only raises its TEC, so Ψ is
    /// that of refining the points in increasing order of their best unrefined TEC
    /// (their *lead*, ties in task order) while the lead is below the least refined
    /// μ so far: a point whose lead is at least that cannot lower the minimum, nor
    /// can any after it (the same Ψ as with every point refined). Two shortcuts keep
    /// that order and those μ, so Ψ is the same bit for bit:
    ///
    /// - a point's lead is at least the TEC of its first solution (one of its
    ///   candidates), so the point's other starts are solved ([`Acef::candidates`])
    ///   only when that lower bound comes first in the order and is below the least
    ///   refined μ; a point whose bound is already at least that is not solved
    ///   further;
    /// - a point's first branch stops refining once it passes the least refined μ
    ///   (see `above` in [`Acef::settle`]).
    ///
    /// Returns the points refined, in the order refined: the least of their μ is Ψ
    /// (every point left out has μ at least that).
    fn best_for_psi<R: TaskRobot>(
        &self,
        robot: &R,
        data: &mut Data,
        targets: &[IkTarget],
        found: &[Found],
    ) -> Result<Vec<PointEvaluation>, TaskError> {
        let points = self.task.points();
        let n = found.len();
        // A lower bound on each point's lead, then (once its candidates are solved)
        // the lead itself.
        let mut key = Vec::with_capacity(n);
        for (i, f) in found.iter().enumerate() {
            let Found::Reached { first, .. } = f else {
                return Ok(Vec::new());
            };
            key.push(
                self.criterion
                    .of(&self.measures_at(robot, data, &points[i], first)?),
            );
        }
        let mut candidates: Vec<Option<Candidates>> = vec![None; n];
        let mut done = vec![false; n];
        let mut least = f64::INFINITY;
        let mut settled = Vec::new();
        while let Some(i) = (0..n)
            .filter(|&i| !done[i])
            .min_by(|&a, &b| key[a].total_cmp(&key[b]).then(a.cmp(&b)))
        {
            // Every point left has its lead at least its key, at least key[i].
            if key[i].partial_cmp(&least) != Some(std::cmp::Ordering::Less) {
                break;
            }
            let Some(c) = candidates[i].take() else {
                let c = self.candidates(robot, data, &points[i], &targets[i], &found[i])?;
                key[i] = c.first().map_or(0.0, |x| x.0);
                candidates[i] = Some(c);
                continue;
            };
            done[i] = true;
            let pe = self.settle(robot, data, &points[i], &targets[i], c, true, least)?;
            least = least.min(pe.value);
            settled.push(pe);
        }
        Ok(settled)
    }

    /// The escalating rounds (1 and on) at the points the first round left open, as
    /// Ψ needs them. Ψ is 0 unless every point is reached, and it is reported
    /// undecided only when no point is proved out of reach, so (1) the reach bound
    /// with the last round's budget at every open point, until one proves its point
    /// out of reach (it proves whatever an earlier round's bound proves: the same
    /// depth-first search with a larger budget, giving up only nearer); then (2) the
    /// NIK's rounds at each open point in task order, until one stays open (Ψ = 0,
    /// undecided). These are the NIK calls of [`Acef::decide`], in the same order,
    /// and the bound never proves a point the NIK reaches, so every point reached is
    /// reached from the same start, and Ψ and the undecided count are those of the
    /// detailed evaluation; a point left unvisited after an open one stays open.
    fn escalate_for_psi<R: TaskRobot>(
        &self,
        robot: &R,
        data: &mut Data,
        targets: &[IkTarget],
        bound: Option<&ReachBound>,
        found: &mut [Found],
    ) -> Result<(), TaskError> {
        let rounds = self.check.rounds();
        let open: Vec<usize> = (0..found.len())
            .filter(|&i| matches!(found[i], Found::Open))
            .collect();
        if rounds > 1 {
            for &i in &open {
                if self.round_bound_proves(bound, &targets[i], rounds - 1) {
                    found[i] = Found::Unreachable;
                    return Ok(());
                }
            }
        }
        for &i in &open {
            found[i] = self.decide(robot, data, &targets[i], bound, 1..rounds, false)?;
            if matches!(found[i], Found::Open) {
                return Ok(());
            }
        }
        Ok(())
    }

    /// The workspace check's rounds `rounds` at one target (6.4.1, [`CheckMode`]):
    /// in each round the NIK from the round's seeded starts until one converges
    /// ([`Acef::nik_round`]), then, where none did and `with_bounds`, the reach bound
    /// with the round's budget ([`Acef::round_bound_proves`]).
    #[allow(clippy::too_many_arguments)]
    fn decide<R: TaskRobot>(
        &self,
        robot: &R,
        data: &mut Data,
        target: &IkTarget,
        bound: Option<&ReachBound>,
        rounds: std::ops::Range<u32>,
        with_bounds: bool,
    ) -> Result<Found, TaskError> {
        for round in rounds {
            if let Some(f) = self.nik_round(robot, data, target, bound, round)? {
                return Ok(f);
            }
            if with_bounds && self.round_bound_proves(bound, target, round) {
                return Ok(Found::Unreachable);
            }
        }
        Ok(Found::Open)
    }

    /// Round `round` of the NIK at one target: the round's seeded starts until one
    /// converges (`Some(Found::Reached)`); in round 0, after the first failed start,
    /// the reach bound with the small budget [`tolerance::PRUNE_BUDGET`] first (most
    /// such points are out of reach: `Some(Found::Unreachable)`). `None` when no start
    /// converged.
    fn nik_round<R: TaskRobot>(
        &self,
        robot: &R,
        data: &mut Data,
        target: &IkTarget,
        bound: Option<&ReachBound>,
        round: u32,
    ) -> Result<Option<Found>, TaskError> {
        let threshold = self.check.tolerance + tolerance::REACH_MARGIN;
        let (iterations, starts, seed) = self.check.round(round);
        let once = self.once(iterations, seed);
        let mut from = Starts::new(robot.ik(), None, seed);
        let mut q = vec![0.0; robot.ik().dof()];
        for k in 0..starts {
            from.next_into(&mut q);
            let s = robot.solve_from(data, target, &q, &once)?;
            if s.converged && self.admissible(robot, data, &s.angles)? {
                return Ok(Some(Found::Reached {
                    round,
                    start: k,
                    first: s.angles,
                }));
            }
            if round == 0
                && k == 0
                && starts > 1
                && bound.is_some_and(|b| {
                    b.proves_unreachable_within(
                        &target_position(target),
                        threshold,
                        tolerance::PRUNE_BUDGET,
                        crate::reach::GIVE_UP,
                    )
                })
            {
                return Ok(Some(Found::Unreachable));
            }
        }
        Ok(None)
    }

    /// Whether the reach bound with round `round`'s budget (`4^round` times
    /// [`crate::reach::REACH_BUDGET`], give-up distance `10^−round` times
    /// [`crate::reach::GIVE_UP`]) proves the target out of reach.
    fn round_bound_proves(
        &self,
        bound: Option<&ReachBound>,
        target: &IkTarget,
        round: u32,
    ) -> bool {
        let threshold = self.check.tolerance + tolerance::REACH_MARGIN;
        let f = 4usize.pow(round);
        bound.is_some_and(|b| {
            b.proves_unreachable_within(
                &target_position(target),
                threshold,
                crate::reach::REACH_BUDGET * f,
                crate::reach::GIVE_UP / 10f64.powi(round as i32),
            )
        })
    }

    /// The NIK of one start: `iterations` at most, no restart.
    fn once(&self, iterations: usize, seed: u64) -> IkOptions {
        IkOptions {
            max_iterations: iterations,
            tolerance: self.check.tolerance,
            restarts: 0,
            seed,
            lambda_max: self.check.damping.0,
            max_step: self.check.damping.1,
            ..IkOptions::default()
        }
    }

    /// A reached point's branches and its TEC by the branch policy: the first
    /// solution for [`Branch::First`]; else the converged solutions from every start
    /// of the round that reached it — for a redundant robot the most extreme few
    /// moved to a local extremum of the TEC on the self-motion manifold —,
    /// deduplicated, and the best or worst of them.
    fn branches<R: TaskRobot>(
        &self,
        robot: &R,
        data: &mut Data,
        p: &TaskPoint,
        target: &IkTarget,
        found: &Found,
    ) -> Result<PointEvaluation, TaskError> {
        let candidates = self.candidates(robot, data, p, target, found)?;
        self.settle(robot, data, p, target, candidates, true, f64::INFINITY)
    }

    /// The solutions of a reached point from every start of the round that reached
    /// it (the first alone for [`Branch::First`]), with their TECs, the most
    /// extreme by the policy first.
    fn candidates<R: TaskRobot>(
        &self,
        robot: &R,
        data: &mut Data,
        p: &TaskPoint,
        target: &IkTarget,
        found: &Found,
    ) -> Result<Candidates, TaskError> {
        let Found::Reached {
            round,
            start,
            first,
        } = found
        else {
            return Ok(Vec::new());
        };
        let mut solutions = vec![first.clone()];
        let sign = self.check.branch.sign();
        if sign != 0.0 {
            let (iterations, starts, seed) = self.check.round(*round);
            let once = self.once(iterations, seed);
            let mut from = Starts::new(robot.ik(), None, seed);
            let mut q = vec![0.0; robot.ik().dof()];
            // The starts up to the first converged one have been solved already.
            for _ in 0..=*start {
                from.next_into(&mut q);
            }
            for _ in start + 1..starts {
                from.next_into(&mut q);
                let s = robot.solve_from(data, target, &q, &once)?;
                if s.converged && self.admissible(robot, data, &s.angles)? {
                    solutions.push(s.angles);
                }
            }
        }
        let mut scored: Vec<(f64, Vec<f64>)> = Vec::with_capacity(solutions.len());
        for angles in solutions {
            let tec = self
                .criterion
                .of(&self.measures_at(robot, data, p, &angles)?);
            scored.push((tec, angles));
        }
        if sign != 0.0 {
            scored.sort_by(|a, b| (sign * b.0).total_cmp(&(sign * a.0)));
        }
        Ok(scored)
    }

    /// The branches of a reached point from its candidates ([`Acef::candidates`]):
    /// for a redundant robot and `refine`, the [`tolerance::REFINE_BRANCHES`] most
    /// extreme moved to a local extremum of the TEC on the self-motion manifold;
    /// deduplicated; the best, worst or first of them.
    ///
    /// With a finite `above` (Ψ alone, [`Branch::Best`]: the least μ of the points
    /// settled so far) the caller needs the point's μ only when it is below
    /// `above`: μ is at least the TEC of the first branch, refinement only raises
    /// the TEC, so once the first branch's refinement climbs past `above` by
    /// [`tolerance::PSI_REFINE_MARGIN`] it stops there and the point is that one
    /// branch, of μ at least `above` (the margin covers the difference between the
    /// determinant the refinement climbs and the singular values μ is read from; a
    /// branch that still came out below `above` is refined in full instead).
    #[allow(clippy::too_many_arguments)]
    fn settle<R: TaskRobot>(
        &self,
        robot: &R,
        data: &mut Data,
        p: &TaskPoint,
        target: &IkTarget,
        mut scored: Vec<(f64, Vec<f64>)>,
        refine: bool,
        above: f64,
    ) -> Result<PointEvaluation, TaskError> {
        if scored.is_empty() {
            return Ok(PointEvaluation::not_reached(PointStatus::Undecided));
        }
        let sign = self.check.branch.sign();
        let redundant = refine && sign != 0.0 && robot.ik().dof() > p.rows();
        if redundant {
            scored.truncate(tolerance::REFINE_BRANCHES);
        }
        // Only several solutions need comparing.
        let periodic = if scored.len() > 1 {
            periodic_variables(robot.ik())
        } else {
            Vec::new()
        };
        let mut branches: Vec<(JacobianMeasures, BranchEvaluation)> = Vec::new();
        let stop = above + tolerance::PSI_REFINE_MARGIN * (1.0 + above.abs());
        for (_, angles) in scored {
            let angles = if redundant {
                if branches.is_empty() && stop.is_finite() {
                    let (q, stopped) =
                        self.refine(robot, data, p, target, angles.clone(), sign, stop)?;
                    if stopped {
                        let m = self.measures_at(robot, data, p, &q)?;
                        let tec = self.criterion.of(&m);
                        if tec >= above && self.admissible(robot, data, &q)? {
                            return Ok(PointEvaluation {
                                status: PointStatus::Reached,
                                angles: q.clone(),
                                measures: Some(m),
                                value: tec,
                                branches: vec![BranchEvaluation { tec, angles: q }],
                            });
                        }
                        self.refine(robot, data, p, target, angles, sign, f64::INFINITY)?
                            .0
                    } else {
                        q
                    }
                } else {
                    self.refine(robot, data, p, target, angles, sign, f64::INFINITY)?
                        .0
                }
            } else {
                angles
            };
            if branches
                .iter()
                .any(|(_, b)| same_posture(&periodic, &b.angles, &angles))
                // the candidates were checked when found; only a refined branch moved
                || (redundant && !self.admissible(robot, data, &angles)?)
            {
                continue;
            }
            let m = self.measures_at(robot, data, p, &angles)?;
            let tec = self.criterion.of(&m);
            branches.push((m, BranchEvaluation { tec, angles }));
        }
        if branches.is_empty() {
            // every branch collides (refinement moved them into collision)
            return Ok(PointEvaluation::not_reached(PointStatus::Undecided));
        }
        let pick = match self.check.branch {
            Branch::First => 0,
            Branch::Best => arg_extreme(&branches, |a, b| a > b),
            Branch::Worst => arg_extreme(&branches, |a, b| a < b),
        };
        let (measures, chosen) = branches[pick].clone();
        Ok(PointEvaluation {
            status: PointStatus::Reached,
            angles: chosen.angles,
            measures: Some(measures),
            value: chosen.tec,
            branches: branches.into_iter().map(|b| b.1).collect(),
        })
    }

    /// The measures of 6.2.2 of the end-link Jacobian (5.71) at `q`, on the rows the
    /// task point constrains.
    fn measures_at<R: TaskRobot>(
        &self,
        robot: &R,
        data: &mut Data,
        p: &TaskPoint,
        q: &[f64],
    ) -> Result<JacobianMeasures, TaskError> {
        Ok(measures(&task_jacobian(robot, data, q, p.rows())?))
    }

    /// The TEC at `q` and the task Jacobian it was read from: for the
    /// manipulability `√det(J Jᵀ)` (6.2.2) from a determinant, for the other
    /// criteria from the singular values.
    fn tec_at<R: TaskRobot>(
        &self,
        robot: &R,
        data: &mut Data,
        p: &TaskPoint,
        q: &[f64],
    ) -> Result<(f64, DMatrix<f64>), TaskError> {
        let j = task_jacobian(robot, data, q, p.rows())?;
        let tec = if self.criterion == Criterion::Manipulability {
            (&j * j.transpose()).determinant().max(0.0).sqrt()
        } else {
            self.criterion.of(&measures(&j))
        };
        Ok((tec, j))
    }

    /// Moves a solution of a redundant robot along its self-motion manifold to a
    /// local maximum (`sign` = 1) or minimum (−1) of the TEC by the safeguarded
    /// Newton method of [`crate::selfmotion`] (the TEC by [`Acef::tec_at`], every
    /// step pulled back onto the manifold by the NIK to
    /// [`tolerance::REFINE_PULL_TOLERANCE`]), or (then with `true`) until `sign`
    /// times the TEC reaches `stop`.
    #[allow(clippy::too_many_arguments)]
    fn refine<R: TaskRobot>(
        &self,
        robot: &R,
        data: &mut Data,
        p: &TaskPoint,
        target: &IkTarget,
        q: Vec<f64>,
        sign: f64,
        stop: f64,
    ) -> Result<(Vec<f64>, bool), TaskError> {
        let pull = IkOptions {
            tolerance: tolerance::REFINE_PULL_TOLERANCE.min(self.check.tolerance),
            ..self.once(tolerance::REFINE_PULL_ITERATIONS, self.check.seed)
        };
        let data = std::cell::RefCell::new(data);
        let r = crate::selfmotion::refine(
            q,
            p.rows(),
            sign,
            stop,
            |q| self.tec_at(robot, &mut data.borrow_mut(), p, q),
            |q| {
                let s = robot.solve_from(&mut data.borrow_mut(), target, q, &pull)?;
                Ok(s.converged.then_some(s.angles))
            },
        )?;
        Ok((r.q, r.ending == crate::selfmotion::Ending::Stopped))
    }

    /// The TEC of every reachable point (for multi-objective searches): `None` when
    /// Φ = 0 or a point is not reached.
    pub fn point_values(
        &self,
        aim: &Aim,
        criterion: Criterion,
    ) -> Result<Option<Vec<f64>>, TaskError> {
        let e = self.evaluate(aim)?;
        if e.phi == 0 || !e.points.iter().all(PointEvaluation::reached) {
            return Ok(None);
        }
        Ok(Some(
            e.points
                .iter()
                .map(|p| p.measures.map_or(0.0, |m| criterion.of(&m)))
                .collect(),
        ))
    }
}

/// A reached point's solutions with their TECs ([`Acef::candidates`]).
type Candidates = Vec<(f64, Vec<f64>)>;

/// What the workspace check knows of one task point.
enum Found {
    /// Not decided yet (or undecided after every round).
    Open,
    /// Proved out of reach.
    Unreachable,
    /// Reached in round `round` from its start `start` (0-based), at `first`.
    Reached {
        round: u32,
        start: usize,
        first: Vec<f64>,
    },
}

/// The end-link Jacobian (5.71) at `q` on the first `rows` rows: the ones a task
/// point constrains (3 for a position, 6 for a pose).
fn task_jacobian<R: TaskRobot>(
    robot: &R,
    data: &mut Data,
    q: &[f64],
    rows: usize,
) -> Result<DMatrix<f64>, TaskError> {
    let j6 = robot.end_jacobian_6(data, q)?;
    Ok(DMatrix::from_fn(rows, j6.ncols(), |r, c| j6[(r, c)]))
}

/// The position part of an IK target.
fn target_position(t: &IkTarget) -> Vector3<f64> {
    match t {
        IkTarget::Position(p) => *p,
        IkTarget::Pose(x) => x.translation.vector,
    }
}

/// Which joint variables are angles that wrap (revolute: their sampling range is
/// one turn).
fn periodic_variables<M: IkModel>(model: &M) -> Vec<bool> {
    model
        .start_ranges()
        .iter()
        .map(|&(lo, hi)| ((hi - lo) - std::f64::consts::TAU).abs() < 1e-9)
        .collect()
}

/// Whether two postures are the same branch: every joint variable within
/// [`tolerance::BRANCH_SAME`], the `periodic` ones compared modulo 2π.
fn same_posture(periodic: &[bool], a: &[f64], b: &[f64]) -> bool {
    use std::f64::consts::TAU;
    a.iter().zip(b).zip(periodic).all(|((x, y), &wraps)| {
        let d = (x - y).abs();
        let d = if wraps {
            d.rem_euclid(TAU).min(TAU - d.rem_euclid(TAU))
        } else {
            d
        };
        d < tolerance::BRANCH_SAME
    })
}

/// The index of the branch whose TEC is extreme under `better` (the first among
/// equals).
fn arg_extreme(
    branches: &[(JacobianMeasures, BranchEvaluation)],
    better: impl Fn(f64, f64) -> bool,
) -> usize {
    let mut k = 0;
    for (i, b) in branches.iter().enumerate() {
        if better(b.1.tec, branches[k].1.tec) {
            k = i;
        }
    }
    k
}

/// Whether the points of `task` are all positions (the thesis' case).
pub fn positions_only(task: &TaskSpec) -> bool {
    task.points()
        .iter()
        .all(|p| matches!(p, TaskPoint::Position(_)))
}
