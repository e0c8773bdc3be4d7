//! The task file (TOML): structure specification, task specification, workspace
//! check and search, everything `modrob optimize --task FILE` reads. The format,
//! with every key, is `fixtures/tasks/example-6.6.toml`:
//!
//! ```toml
//! [structure]                      # 6.3
//! base = "FB"                      # fixed base (the ACEF of 6.4 is for fixed-base serial robots)
//! links = ["L", "L", "L"]          # link modules, base excluded
//! joints = ["R", "R", "R"]         # joint modules
//! topology = "serial"              # only serial (6.3.2)
//! dof = 3                          # optional; checked against the joints
//! rules = ["different-ends", "no-collinear"]   # the MAP (6.3.3)
//! prune = true                     # rules also prune the enumeration (else Φ filters)
//! max_dof = 3                      # DOF escalation (6.3.1) up to this many DOFs
//! base_port = 5                    # the base's port joint 1 stands on (default: the base type's own; FB: 5, its top face)
//! base_pose = [0, 0, 0, 0, 0, 0]   # the base in the world frame: x, y, z, roll, pitch, yaw, or a 4×4 matrix
//!
//! [task]                           # 6.2
//! criterion = "manipulability"     # or min-singular-value, conditioning-index
//! points = [[3.0, 0.5, 0.5], [3.0, 0.5, 1.5]]   # (x, y, z) or (x, y, z, θ, φ, ψ)
//!
//! [workspace_check]                # 6.4.1
//! max_iterations = 30
//! tolerance = 1e-6
//! restarts = 8
//! seed = 0
//! branch = "best"                  # best | worst | first: whose TEC is μ_i (first = the NIK's first solution)
//! mode = "decided"                 # decided | thesis-cap: decide reachability, or the thesis' capped NIK
//! prune = true                     # use the reach bound to prove points out of reach (same Ψ)
//! lambda_max = 0.1                 # the NIK's damping at a singularity (5.60)
//! max_step = 2.0                   # the NIK's longest joint step per iteration
//! collision_free = false           # require postures free of self-collision and of the [[obstacle]]s
//! max_torque_ratio = 1.0           # optional: require postures that hold the [load] within this share of every torque limit
//!
//! [load]                           # optional: what the robot holds at the task points (crate::load)
//! gravity = [0.0, 0.0, -9.81]      # in the world frame of the task points
//! payload = 0.0                    # a point mass at the end frame (kg)
//! payload_com = [0.0, 0.0, 0.0]    # its centre in the end frame
//!
//! [search]
//! method = "exhaustive"            # exhaustive | ga | sa | nsga2
//! seed = 1
//! population = 6                   # ga, nsga2
//! p_cross = 0.6                    # ga, nsga2
//! p_mutate = 0.1                   # ga, nsga2
//! generations = 10                 # ga, nsga2
//! chains = 4                       # sa
//! iterations = 60                  # sa
//! t_start = 0.3                    # sa
//! t_end = 0.003                    # sa
//! objectives = ["worst-manipulability", "mean-conditioning-index"]   # nsga2
//!
//! [[obstacle]]                     # workcell obstacles for collision checks (crate::obstacle), any number
//! name = "table"                   # optional (default obstacle1, obstacle2, …)
//! shape = "box"                    # box | cylinder | sphere
//! size = [4.0, 4.0, 0.1]           # box: its sides
//! radius = 0.5                     # cylinder, sphere
//! length = 1.0                     # cylinder: along the obstacle's z
//! pose = [0, 0, -0.6, 0, 0, 0]     # in the world frame, as base_pose (default: identity)
//! ```
//!
//! Every section and key is optional; a missing one takes Example 6.6's value (no
//! obstacles).

use crate::acef::{Acef, Branch, CheckMode, WorkspaceCheck};
use crate::error::TaskError;
use crate::load::Load;
use crate::modules::ModuleStructure;
use crate::preference::Preference;
use crate::search::{
    Exhaustive, Ga, GaParams, Nsga2, Nsga2Params, Objective, Sa, SaParams, Search,
};
use crate::space::Structure;
use crate::task::{Criterion, TaskPoint, TaskSpec, TABLE_6_2};
use crate::tolerance;
use modrob_aim::catalog::Lines;
use modrob_aim::enumerate::Inventory;
use modrob_aim::liu::LiuRules;
use modrob_aim::Catalog;
use modrob_kinematics::dynamics::Payload;
use modrob_kinematics::Pose;
use nalgebra::{Matrix3, Rotation3, Translation3, Vector3};
use serde::Deserialize;
use toml::Spanned;

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawFile {
    structure: Option<Spanned<RawStructure>>,
    task: Option<Spanned<RawTask>>,
    workspace_check: Option<Spanned<RawCheck>>,
    search: Option<Spanned<RawSearch>>,
    load: Option<Spanned<RawLoad>>,
    obstacle: Option<Vec<Spanned<crate::obstacle::RawObstacle>>>,
}

/// A section's value and the line it starts on (0 when the file leaves it out).
fn section<T: Default>(lines: &Lines, s: Option<Spanned<T>>) -> (T, usize) {
    match s {
        None => (T::default(), 0),
        Some(s) => {
            let line = lines.line_of(s.span().start);
            (s.into_inner(), line)
        }
    }
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawStructure {
    base: Option<String>,
    links: Option<Vec<String>>,
    joints: Option<Vec<String>>,
    topology: Option<String>,
    dof: Option<usize>,
    rules: Option<Vec<String>>,
    prune: Option<bool>,
    max_dof: Option<usize>,
    base_port: Option<usize>,
    base_pose: Option<RawPose>,
    end_effectors: Option<Vec<String>>,
    liu: Option<RawLiu>,
}

/// `[structure.liu]`: Liu's serial rules over a module database.
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawLiu {
    min_dof: Option<usize>,
    max_dof: Option<usize>,
    min_links_between_joints: Option<usize>,
    max_links_between_joints: Option<usize>,
    max_links_before_first_joint: Option<usize>,
    max_links_after_last_joint: Option<usize>,
}

impl RawStructure {
    /// The structure over a module database: the modules named, Liu's rules (the
    /// defaults of [`ModuleStructure`], `dof` as `min_dof` = `max_dof`), and the
    /// keys given that only the thesis' catalogs read.
    fn modules(&self) -> Result<(ModuleStructure, Vec<&'static str>), String> {
        let d = ModuleStructure::default().rules;
        let l = self.liu.as_ref();
        let get = |f: fn(&RawLiu) -> Option<usize>| l.and_then(f);
        let (min_dof, max_dof) = match (self.dof, get(|l| l.min_dof), get(|l| l.max_dof)) {
            (Some(n), None, None) => (n, n),
            (Some(_), _, _) => {
                return Err(
                    "dof and [structure.liu] min_dof/max_dof both given: give one of them".into(),
                )
            }
            (None, lo, hi) => (lo.unwrap_or(d.min_dof), hi.unwrap_or(d.max_dof)),
        };
        let rules = LiuRules {
            min_dof,
            max_dof,
            min_links_between_joints: get(|l| l.min_links_between_joints)
                .unwrap_or(d.min_links_between_joints),
            max_links_between_joints: get(|l| l.max_links_between_joints)
                .unwrap_or(d.max_links_between_joints),
            max_links_before_first_joint: get(|l| l.max_links_before_first_joint)
                .unwrap_or(d.max_links_before_first_joint),
            max_links_after_last_joint: get(|l| l.max_links_after_last_joint)
                .unwrap_or(d.max_links_after_last_joint),
        };
        let thesis_only: Vec<&'static str> = [
            ("rules", self.rules.is_some()),
            ("prune", self.prune.is_some()),
            ("max_dof", self.max_dof.is_some()),
            ("base_port", self.base_port.is_some()),
        ]
        .into_iter()
        .filter(|x| x.1)
        .map(|x| x.0)
        .collect();
        Ok((
            ModuleStructure {
                base: self.base.clone(),
                joints: self.joints.clone(),
                links: self.links.clone(),
                end_effectors: self.end_effectors.clone(),
                rules,
            },
            thesis_only,
        ))
    }

    /// The keys given that only module databases read.
    fn database_keys(&self) -> Vec<&'static str> {
        [
            ("end_effectors", self.end_effectors.is_some()),
            ("liu", self.liu.is_some()),
        ]
        .into_iter()
        .filter(|x| x.1)
        .map(|x| x.0)
        .collect()
    }
}

/// `base_pose`: a 4×4 homogeneous matrix (rows), or `[x, y, z, roll, pitch, yaw]`
/// with the rotation `Rz(yaw)·Ry(pitch)·Rx(roll)`.
#[derive(Deserialize)]
#[serde(untagged)]
pub(crate) enum RawPose {
    Xyzrpy([f64; 6]),
    Matrix([[f64; 4]; 4]),
}

impl RawPose {
    /// The pose, checked: finite, a proper rotation, a last row `0 0 0 1`.
    pub(crate) fn pose(&self, key: &str) -> Result<Pose, String> {
        match self {
            RawPose::Xyzrpy(v) => {
                if v.iter().any(|x| !x.is_finite()) {
                    return Err(format!("{key} {v:?}: every number must be finite"));
                }
                let r = Rotation3::from_euler_angles(v[3], v[4], v[5]);
                Ok(Pose::from_parts(Translation3::new(v[0], v[1], v[2]), r))
            }
            RawPose::Matrix(m) => {
                if m.iter().flatten().any(|x| !x.is_finite()) {
                    return Err(format!("{key}: every number of the matrix must be finite"));
                }
                if m[3] != [0.0, 0.0, 0.0, 1.0] {
                    return Err(format!(
                        "{key}: the last row is {:?}, not [0, 0, 0, 1]",
                        m[3]
                    ));
                }
                let r = Matrix3::from_fn(|i, j| m[i][j]);
                let off = (r.transpose() * r - Matrix3::identity()).abs().max();
                if off > tolerance::POSE_ROTATION || r.determinant() < 0.0 {
                    return Err(format!(
                        "{key}: the upper-left 3×3 block is not a rotation (|RᵀR − I| = {off:.1e}, det = {:.6})",
                        r.determinant()
                    ));
                }
                let r = Rotation3::from_matrix(&r);
                Ok(Pose::from_parts(
                    Translation3::new(m[0][3], m[1][3], m[2][3]),
                    r,
                ))
            }
        }
    }
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawTask {
    criterion: Option<String>,
    points: Option<Vec<Vec<f64>>>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawCheck {
    max_iterations: Option<usize>,
    tolerance: Option<f64>,
    restarts: Option<usize>,
    seed: Option<u64>,
    branch: Option<String>,
    mode: Option<String>,
    prune: Option<bool>,
    lambda_max: Option<f64>,
    max_step: Option<f64>,
    collision_free: Option<bool>,
    max_torque_ratio: Option<f64>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawLoad {
    gravity: Option<[f64; 3]>,
    payload: Option<f64>,
    payload_com: Option<[f64; 3]>,
}

/// The `[search]` table as written; kept in [`TaskFile`] so that `--search` can
/// switch the method and keep the file's parameters.
#[derive(Deserialize, Default, Clone, Debug)]
#[serde(deny_unknown_fields)]
struct RawSearch {
    method: Option<String>,
    seed: Option<u64>,
    population: Option<usize>,
    p_cross: Option<f64>,
    p_mutate: Option<f64>,
    generations: Option<usize>,
    chains: Option<usize>,
    iterations: Option<usize>,
    t_start: Option<f64>,
    t_end: Option<f64>,
    objectives: Option<Vec<String>>,
}

/// The search named in a task file, with all its parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum SearchSpec {
    /// Exhaustive search.
    Exhaustive,
    /// The thesis' GA.
    Ga(GaParams),
    /// Simulated annealing.
    Sa(SaParams),
    /// NSGA-II.
    Nsga2(Nsga2Params),
}

impl SearchSpec {
    /// The strategy.
    pub fn strategy(&self) -> Box<dyn Search + Send + Sync> {
        match self {
            SearchSpec::Exhaustive => Box::new(Exhaustive),
            SearchSpec::Ga(p) => Box::new(Ga(p.clone())),
            SearchSpec::Sa(p) => Box::new(Sa(p.clone())),
            SearchSpec::Nsga2(p) => Box::new(Nsga2(p.clone())),
        }
    }

    /// The name (`exhaustive`, `ga`, `sa`, `nsga2`).
    pub fn name(&self) -> &'static str {
        match self {
            SearchSpec::Exhaustive => "exhaustive",
            SearchSpec::Ga(_) => "ga",
            SearchSpec::Sa(_) => "sa",
            SearchSpec::Nsga2(_) => "nsga2",
        }
    }
}

/// A parsed task file: everything one optimisation needs except the catalog.
#[derive(Clone, Debug)]
pub struct TaskFile {
    /// The structure specification (6.3).
    pub structure: Structure,
    /// The MAP's rule names (6.3.3).
    pub rules: Vec<String>,
    /// DOF escalation limit (6.3.1); the structure's own DOF means no escalation.
    pub max_dof: Option<usize>,
    /// The base module's frame in the world frame of the task points (identity:
    /// the base module's own frame).
    pub base_pose: Pose,
    /// The task (6.2.1).
    pub task: TaskSpec,
    /// The TEC (6.2.2).
    pub criterion: Criterion,
    /// The workspace check (6.4.1).
    pub check: WorkspaceCheck,
    /// The search.
    pub search: SearchSpec,
    /// Workcell obstacles (`[[obstacle]]`), poses in the world frame of the task
    /// points; see [`crate::obstacle`].
    pub obstacles: Vec<modrob_kinematics::collision::Obstacle>,
    /// The load held at the task points (`[load]`), gravity in the world frame of
    /// the task points; `None` when the file has no `[load]`.
    pub load: Option<Load>,
    /// The structure over a module database (`--catalog modules.json`): the same
    /// section's `base`, `joints`, `links` as module IDs, `end_effectors`, and
    /// `[structure.liu]` ([`crate::modules`]).
    pub modules: ModuleStructure,
    /// `[structure]` keys given that only the thesis' catalogs read (refused over a
    /// module database by [`TaskFile::module_structure`]).
    thesis_keys: Vec<&'static str>,
    /// `[structure]` keys given that only module databases read (refused over a
    /// catalog by [`TaskFile::acef`]).
    database_keys: Vec<&'static str>,
    raw_search: RawSearch,
}

impl TaskFile {
    /// Example 6.6: Table 6.2's points, a 3-DOF fixed-base serial R robot of prisms,
    /// `different-ends` + `no-collinear`, manipulability, exhaustive search.
    pub fn example_6_6() -> Self {
        TaskFile::parse("", "<built-in Example 6.6>")
            .unwrap_or_else(|_| unreachable!("the empty file is Example 6.6"))
    }

    /// Reads a task file's text; `file` names it in errors. Unknown keys, wrong
    /// types, NaN coordinates, bad names and out-of-range parameters are errors.
    pub fn parse(src: &str, file: &str) -> Result<Self, TaskError> {
        // Every error names the file, also those found after the TOML is read.
        Self::parse_named(src, file).map_err(|e| match e {
            TaskError::File { .. } => e,
            other => TaskError::File {
                file: file.to_string(),
                message: other.to_string(),
            },
        })
    }

    fn parse_named(src: &str, file: &str) -> Result<Self, TaskError> {
        let err = |message: String| TaskError::File {
            file: file.to_string(),
            message,
        };
        let raw: RawFile = toml::from_str(src)
            .map_err(|e| err(modrob_aim::catalog::cut_message(&e.to_string())))?;
        // Errors found in a section name it and the line it starts on.
        let within = |name: &str, line: usize| {
            let file = file.to_string();
            let name = name.to_string();
            move |e: TaskError| {
                let message = match e {
                    TaskError::File { message, .. } => message,
                    other => other.to_string(),
                };
                TaskError::File {
                    file: file.clone(),
                    message: if line == 0 {
                        message
                    } else {
                        format!("[{name}] (line {line}): {message}")
                    },
                }
            }
        };
        let lines = Lines::new(src);
        let (st, st_line) = section(&lines, raw.structure);
        let (tk, tk_line) = section(&lines, raw.task);
        let (ck, ck_line) = section(&lines, raw.workspace_check);
        let (rs, rs_line) = section(&lines, raw.search);
        let load = match raw.load {
            None => None,
            Some(l) => {
                let line = lines.line_of(l.span().start);
                Some(Self::load(l.into_inner()).map_err(|m| within("load", line)(err(m)))?)
            }
        };
        let (modules, thesis_keys) = st
            .modules()
            .map_err(|m| within("structure", st_line)(err(m)))?;
        let database_keys = st.database_keys();
        let (structure, rules, base_pose, max_dof) =
            Self::structure(st, &err).map_err(within("structure", st_line))?;
        let (criterion, task) = Self::task(tk).map_err(within("task", tk_line))?;
        let check = Self::check(ck).map_err(within("workspace_check", ck_line))?;
        let method = rs.method.clone().unwrap_or_else(|| "exhaustive".into());
        let search = build_search(&method, &rs, None).map_err(within("search", rs_line))?;
        let obstacles =
            crate::obstacle::obstacles(&lines, raw.obstacle.unwrap_or_default()).map_err(err)?;
        Ok(TaskFile {
            structure,
            rules,
            max_dof,
            base_pose,
            task,
            criterion,
            check,
            search,
            obstacles,
            load,
            modules,
            thesis_keys,
            database_keys,
            raw_search: rs,
        })
    }

    /// The `[structure]` section: the structure, the MAP's rules, the base pose and
    /// the DOF escalation limit.
    #[allow(clippy::type_complexity)]
    fn structure(
        st: RawStructure,
        err: &dyn Fn(String) -> TaskError,
    ) -> Result<(Structure, Vec<String>, Pose, Option<usize>), TaskError> {
        if let Some(t) = &st.topology {
            if t != "serial" {
                return Err(err(format!(
                    "topology `{t}`: the ACEF of 6.4 is defined for serial robots; use \"serial\""
                )));
            }
        }
        let links = st.links.unwrap_or_else(|| vec!["L".into(); 3]);
        let joints = st.joints.unwrap_or_else(|| vec!["R".into(); 3]);
        let structure = Structure {
            inventory: Inventory {
                links,
                joints,
                base: Some(st.base.unwrap_or_else(|| "FB".into())),
                base_port: match st.base_port {
                    Some(0) => return Err(err("base_port = 0: ports are numbered from 1".into())),
                    p => p.map(|p| p - 1),
                },
            },
            dof: st.dof,
            prune: st.prune.unwrap_or(true),
        };
        let base_pose = match &st.base_pose {
            None => Pose::identity(),
            Some(p) => p.pose("base_pose").map_err(err)?,
        };
        if let Some(m) = st.max_dof {
            if m > tolerance::MAX_DOF {
                return Err(err(format!(
                    "max_dof = {m}: at most {} (each DOF multiplies the space)",
                    tolerance::MAX_DOF
                )));
            }
            let dof = st.dof.unwrap_or(structure.inventory.joints.len());
            if m < dof {
                return Err(err(format!(
                    "max_dof = {m} is below the structure's {dof} DOF; DOF escalation (6.3.1) only adds joints"
                )));
            }
        }
        let rules = st
            .rules
            .unwrap_or_else(|| vec!["different-ends".into(), "no-collinear".into()]);
        Preference::builtin(&rules)?;
        Ok((structure, rules, base_pose, st.max_dof))
    }

    /// The `[task]` section: the TEC and the task points.
    fn task(tk: RawTask) -> Result<(Criterion, TaskSpec), TaskError> {
        let criterion = Criterion::parse(tk.criterion.as_deref().unwrap_or("manipulability"))?;
        let task = match tk.points {
            None => TaskSpec::positions(&TABLE_6_2)?,
            Some(pts) => TaskSpec::new(
                pts.iter()
                    .enumerate()
                    .map(|(i, p)| TaskPoint::from_coordinates(i, p))
                    .collect::<Result<Vec<_>, _>>()?,
            )?,
        };
        Ok((criterion, task))
    }

    /// The `[load]` section: finite gravity, a payload mass that is finite and not
    /// negative, a finite centre of mass.
    fn load(l: RawLoad) -> Result<Load, String> {
        let d = Load::default();
        let vector = |key: &str, v: Option<[f64; 3]>, default: Vector3<f64>| match v {
            None => Ok(default),
            Some(v) if v.iter().all(|x| x.is_finite()) => Ok(Vector3::from(v)),
            Some(v) => Err(format!("{key} = {v:?}: every number must be finite")),
        };
        let mass = l.payload.unwrap_or(0.0);
        if !(mass.is_finite() && mass >= 0.0) {
            return Err(format!("payload = {mass}: a mass (finite, not negative)"));
        }
        Ok(Load {
            gravity: vector("gravity", l.gravity, d.gravity)?,
            payload: Payload {
                mass,
                com: vector("payload_com", l.payload_com, Vector3::zeros())?,
            },
        })
    }

    /// The `[workspace_check]` section.
    fn check(ck: RawCheck) -> Result<WorkspaceCheck, TaskError> {
        let d = WorkspaceCheck::default();
        let check = WorkspaceCheck {
            max_iterations: ck.max_iterations.unwrap_or(d.max_iterations),
            tolerance: ck.tolerance.unwrap_or(d.tolerance),
            restarts: ck.restarts.unwrap_or(d.restarts),
            seed: ck.seed.unwrap_or(d.seed),
            branch: match &ck.branch {
                None => d.branch,
                Some(b) => Branch::parse(b)?,
            },
            mode: match &ck.mode {
                None => d.mode,
                Some(m) => CheckMode::parse(m)?,
            },
            prune: ck.prune.unwrap_or(d.prune),
            collision_free: ck.collision_free.unwrap_or(d.collision_free),
            max_torque_ratio: ck.max_torque_ratio,
            damping: (
                ck.lambda_max.unwrap_or(d.damping.0),
                ck.max_step.unwrap_or(d.damping.1),
            ),
        };
        check.validate()?;
        Ok(check)
    }

    /// Reads a task file from disk.
    pub fn from_file(path: &std::path::Path) -> Result<Self, TaskError> {
        let name = path.display().to_string();
        let src = std::fs::read_to_string(path).map_err(|e| TaskError::File {
            file: name.clone(),
            message: e.to_string(),
        })?;
        TaskFile::parse(&src, &name)
    }

    /// The search `method` (overriding the file's) with the file's parameters,
    /// and `seed` overriding the file's seed.
    pub fn with_search(
        &mut self,
        method: Option<&str>,
        seed: Option<u64>,
    ) -> Result<(), TaskError> {
        let m = method.unwrap_or(self.search.name()).to_string();
        self.search = build_search(&m, &self.raw_search, seed)?;
        Ok(())
    }

    /// The MAP.
    pub fn preference(&self) -> Result<Preference, TaskError> {
        Preference::builtin(&self.rules)
    }

    /// The optimisation of `modrob optimize` and the Python `modrob.optimize` on one
    /// process: the file's search on `problem` (built from [`TaskFile::acef`] and the
    /// file's structure), then, when it found no configuration with Ψ > 0 and
    /// `max_dof` exceeds the structure's DOF, the DOF escalation of 6.3.1
    /// ([`crate::escalate::escalate_observed`], calling `round` with each round's
    /// DOF). Progress goes to `observer`; [`crate::escalate::Tally::of`] gives the answer.
    pub fn search_and_escalate(
        &self,
        catalog: &Catalog,
        problem: &crate::space::Problem<'_>,
        observer: &dyn crate::search::Observer,
        round: impl Fn(usize),
    ) -> Result<
        (
            crate::search::SearchOutcome,
            Option<crate::escalate::Escalation>,
        ),
        TaskError,
    > {
        let strategy = self.search.strategy();
        let outcome = strategy.run_observed(problem, observer)?;
        let solved = outcome.best.as_ref().is_some_and(|b| b.fitness > 0.0);
        let dof: usize = self.structure.inventory.joints.len();
        let escalation = match self.max_dof {
            Some(max) if !solved && max > dof => Some(crate::escalate::escalate_observed(
                || self.acef(catalog),
                &self.structure,
                max,
                strategy.as_ref(),
                observer,
                round,
            )?),
            _ => None,
        };
        Ok((outcome, escalation))
    }

    /// The ACEF on `catalog`; refuses the keys only module databases read
    /// (`end_effectors`, `[structure.liu]`).
    pub fn acef<'c>(&self, catalog: &'c Catalog) -> Result<Acef<'c>, TaskError> {
        if let Some(key) = self.database_keys.first() {
            return Err(TaskError::Structure(format!(
                "[structure] {key}: a key of tasks over a module database (--catalog modules.json); this catalog is the thesis' kind"
            )));
        }
        self.check_torque_limits(catalog)?;
        self.acef_any(catalog)
    }

    /// The structure over a module database; refuses the `[structure]` keys only the
    /// thesis' catalogs read (the MAP's `rules`, `prune`, `max_dof`, `base_port`) and
    /// a search other than exhaustive.
    pub fn module_structure(&self) -> Result<&ModuleStructure, TaskError> {
        if let Some(key) = self.thesis_keys.first() {
            return Err(TaskError::Structure(format!(
                "[structure] {key}: a key of the thesis' catalogs; a task over a module database takes base, joints, links, end_effectors, dof, base_pose and [structure.liu]"
            )));
        }
        if self.search != SearchSpec::Exhaustive {
            return Err(TaskError::Structure(format!(
                "[search] method = \"{}\": a task over a module database is searched exhaustively (its candidates are listed); use \"exhaustive\"",
                self.search.name()
            )));
        }
        Ok(&self.modules)
    }

    /// The ACEF of a task over a module database ([`crate::modules`]): Φ = 1, the
    /// base at `base_pose`; `catalog` is read only for AIMs, so any will do.
    pub fn module_acef<'c>(&self, catalog: &'c Catalog) -> Result<Acef<'c>, TaskError> {
        self.module_structure()?;
        self.acef_any(catalog)
    }

    /// Refuses a load (`[load]` or `max_torque_ratio`) over a catalog none of whose
    /// joint types has a torque limit: its torque ratio would say nothing.
    fn check_torque_limits(&self, catalog: &Catalog) -> Result<(), TaskError> {
        let asked = self.load.is_some() || self.check.max_torque_ratio.is_some();
        if asked && !catalog.joints.iter().any(|j| j.limits.torque.is_finite()) {
            return Err(TaskError::Structure(
                "[load] / max_torque_ratio: no joint type of the catalog has a torque limit, so no torque ratio can be read; give the joint types `torque = …` (fixtures/catalogs/thesis-masses.toml)".into(),
            ));
        }
        Ok(())
    }

    fn acef_any<'c>(&self, catalog: &'c Catalog) -> Result<Acef<'c>, TaskError> {
        Acef::new(
            catalog,
            self.task.clone(),
            self.criterion,
            self.preference()?,
            self.check.clone(),
        )
        .map(|a| {
            let a = a
                .with_base_pose(self.base_pose)
                .with_obstacles(self.obstacles.clone());
            match &self.load {
                Some(l) => a.with_load(l.clone()),
                None => a,
            }
        })
    }
}

/// The search `method` with the parameters of `r` (Example 6.6's or the method's
/// defaults where absent) and `seed` overriding `r`'s, validated.
fn build_search(method: &str, r: &RawSearch, seed: Option<u64>) -> Result<SearchSpec, TaskError> {
    let seed = seed.or(r.seed).unwrap_or(1);
    let objectives = match &r.objectives {
        None => None,
        Some(list) => Some(
            list.iter()
                .map(|s| Objective::parse(s))
                .collect::<Result<Vec<_>, _>>()?,
        ),
    };
    let spec = match method {
        "exhaustive" => SearchSpec::Exhaustive,
        "ga" => {
            let d = GaParams::example_6_6(seed);
            SearchSpec::Ga(GaParams {
                population: r.population.unwrap_or(d.population),
                p_cross: r.p_cross.unwrap_or(d.p_cross),
                p_mutate: r.p_mutate.unwrap_or(d.p_mutate),
                generations: r.generations.unwrap_or(d.generations),
                seed,
            })
        }
        "sa" => {
            let d = SaParams::default();
            SearchSpec::Sa(SaParams {
                chains: r.chains.unwrap_or(d.chains),
                iterations: r.iterations.unwrap_or(d.iterations),
                t_start: r.t_start.unwrap_or(d.t_start),
                t_end: r.t_end.unwrap_or(d.t_end),
                seed,
            })
        }
        "nsga2" => {
            let d = Nsga2Params::default();
            SearchSpec::Nsga2(Nsga2Params {
                population: r.population.unwrap_or(d.population),
                generations: r.generations.unwrap_or(d.generations),
                p_cross: r.p_cross.unwrap_or(d.p_cross),
                p_mutate: r.p_mutate.unwrap_or(d.p_mutate),
                objectives: objectives.unwrap_or(d.objectives),
                seed,
            })
        }
        other => return Err(TaskError::UnknownSearch(other.to_string())),
    };
    match &spec {
        SearchSpec::Exhaustive => {}
        SearchSpec::Ga(p) => p.validate()?,
        SearchSpec::Sa(p) => p.validate()?,
        SearchSpec::Nsga2(p) => p.validate()?,
    }
    Ok(spec)
}
