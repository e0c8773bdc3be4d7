//! The assembly configuration evaluation function (ACEF) of serial robots (6.4):
//! the workspace check by NIK with an iteration cap and restarts (6.4.1), the TEC
//! at every task point, the total performance μ (6.1), the structural preference Φ
//! (6.3) and `Ψ = Φ·μ` (Def. 6.5).
//!
//! The [`ReachBound`] of the chain rules out task points that it proves out of
//! reach (no joint values come within the NIK's tolerance); it only ever rules out
//! points the NIK could not reach either, so Ψ is the same with and without it.
//! [`Acef::psi`] uses it by default ([`WorkspaceCheck::prune`]: cheap tests before
//! the NIK, the branch and bound only where the NIK's first start fails);
//! [`WorkspaceCheck::reach_bound`] (off by default) runs it with its full budget
//! before the NIK in [`Acef::evaluate`] too.

use crate::error::TaskError;
use crate::preference::Preference;
use crate::reach::ReachBound;
use crate::task::{measures, total_performance, Criterion, JacobianMeasures, TaskPoint, TaskSpec};
use crate::tolerance;
use modrob_aim::{Aim, Catalog};
use modrob_kinematics::{end_link_jacobian_6, solve_ik, Data, IkOptions, Model};
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};

/// The workspace check's NIK settings (6.4.1).
#[derive(Clone, Debug, PartialEq)]
pub struct WorkspaceCheck {
    /// Iteration cap per start: beyond it a point is out of reach.
    pub max_iterations: usize,
    /// The tolerance ε on the position (and orientation) error.
    pub tolerance: f64,
    /// Seeded random restarts after the zero posture.
    pub restarts: usize,
    /// Seed of the restarts (the same for every configuration, so Ψ is a function
    /// of the AIM alone and every search sees the same value).
    pub seed: u64,
    /// IK branches compared at each point: 1 takes the NIK's first solution (from
    /// the zero posture, then restarts) as the thesis does; `b > 1` also solves from
    /// `b − 1` seeded random postures and takes the largest TEC among the solutions
    /// that converge, so μ_i no longer depends on which branch the NIK lands on.
    pub branches: usize,
    /// Rule out task points the reach bound ([`ReachBound`]) proves out of reach
    /// before running the NIK there (6.4: a point out of reach makes Ψ = 0). Ψ is the
    /// same either way. `false` (the default) runs no full-budget bound, in
    /// [`Acef::evaluate`] the NIK at every point, as the thesis does ([`Acef::psi`]
    /// still prunes with [`WorkspaceCheck::prune`]). Off by default: on Table 6.2 the
    /// points the NIK misses lie inside the triangle-inequality reach of the chains,
    /// and proving them out of reach with the full budget costs more than the NIK
    /// saved (docs/benchmarks.md, "Task optimiser").
    pub reach_bound: bool,
    /// Let [`Acef::psi`] (what the exhaustive search, the GA and SA ask for; NSGA-II's
    /// objectives come from [`Acef::evaluate`]) skip the NIK at a task point the
    /// reach bound proves out of reach: first the cheap tests at every point (shells
    /// and the axis boxes of [`ReachBound`], budget
    /// [`tolerance::PRUNE_FIRST_BUDGET`]), then, at
    /// a point where the NIK's first start (the zero posture) fails, the branch and
    /// bound with a larger budget before the seeded restarts. The NIK's answer at a
    /// point is never replaced, only skipped when the point is proved out of reach
    /// (so the NIK could not converge there): Ψ is identical either way. `true` by
    /// default; [`Acef::evaluate`] (the detailed evaluation) does not use it.
    pub prune: bool,
}

impl Default for WorkspaceCheck {
    fn default() -> Self {
        WorkspaceCheck {
            max_iterations: tolerance::IK_MAX_ITERATIONS,
            tolerance: tolerance::IK_TOLERANCE,
            restarts: tolerance::IK_RESTARTS,
            seed: 0,
            branches: 1,
            reach_bound: false,
            prune: true,
        }
    }
}

impl WorkspaceCheck {
    fn options(&self) -> IkOptions {
        IkOptions {
            max_iterations: self.max_iterations,
            tolerance: self.tolerance,
            restarts: self.restarts,
            seed: self.seed,
            ..IkOptions::default()
        }
    }

    /// Refuses a zero iteration cap or a tolerance that is not positive and finite.
    pub fn validate(&self) -> Result<(), TaskError> {
        if self.branches == 0 {
            return Err(TaskError::Parameter {
                name: "branches",
                value: "0".into(),
                expected: "at least 1",
            });
        }
        if self.max_iterations == 0 {
            return Err(TaskError::Parameter {
                name: "max_iterations",
                value: "0".into(),
                expected: "at least 1",
            });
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
}

/// What the NIK found at one task point.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct PointEvaluation {
    /// Whether the point is in the workspace (the NIK converged within the cap).
    pub reached: bool,
    /// Joint values there (the best found when not reached).
    pub angles: Vec<f64>,
    /// The measures of 6.2.2 of the Jacobian there (`None` when not reached).
    pub measures: Option<JacobianMeasures>,
    /// The TEC `μ_i` (0 when not reached).
    pub value: f64,
    /// The point was ruled out by the reach bound ([`ReachBound`]): it is proved out
    /// of reach, no NIK was run, and `angles` is empty.
    pub ruled_out: bool,
}

/// One configuration's ACEF in detail.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Evaluation {
    /// Φ(A), eq. (6.3).
    pub phi: u8,
    /// The points evaluated, in task order; the evaluation stops at the first point
    /// out of reach (6.4: "there is no need to proceed"), and is empty when Φ = 0.
    pub points: Vec<PointEvaluation>,
    /// μ(A), eq. (6.1): 0 when a point is out of reach.
    pub mu: f64,
    /// Ψ(A) = Φ(A)·μ(A), eq. (6.5).
    pub psi: f64,
}

/// The ACEF of a serial fixed-base robot for a task (Fig. 6.5): the task points,
/// the TEC, the MAP and the workspace check.
#[derive(Debug)]
pub struct Acef<'c> {
    catalog: &'c Catalog,
    task: TaskSpec,
    criterion: Criterion,
    preference: Preference,
    check: WorkspaceCheck,
}

impl<'c> Acef<'c> {
    /// The ACEF of `task` under `criterion` and `preference` on `catalog`.
    pub fn new(
        catalog: &'c Catalog,
        task: TaskSpec,
        criterion: Criterion,
        preference: Preference,
        check: WorkspaceCheck,
    ) -> Result<Self, TaskError> {
        check.validate()?;
        Ok(Acef {
            catalog,
            task,
            criterion,
            preference,
            check,
        })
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

    /// Def. 6.5 in detail for the AIM `aim` with its base at row 0: Φ by (6.3); if
    /// Φ = 1, the workspace check and the TEC at every task point (6.4.1), μ by
    /// (6.1), and Ψ = Φ·μ.
    ///
    /// Errors when the AIM is not a serial chain from the base or does not fit the
    /// catalog.
    pub fn evaluate(&self, aim: &Aim) -> Result<Evaluation, TaskError> {
        Ok(self.walk(aim, true)?.0)
    }

    /// The one walk over the task points behind [`Acef::evaluate`] (`detail`) and
    /// [`Acef::psi_traced`] (not `detail`): Φ (6.3); if Φ = 1, the reach bound
    /// before any NIK where it is asked for; then, in task order, the NIK and the
    /// TEC (6.4.1) up to the first point out of reach (6.4: "there is no need to
    /// proceed"); μ (6.1) and Ψ = Φ·μ.
    ///
    /// The reach bound ([`ReachBound`]) runs before any NIK at every point when
    /// [`WorkspaceCheck::reach_bound`] is set (full budget), or for a Ψ with
    /// [`WorkspaceCheck::prune`] (budget [`tolerance::PRUNE_FIRST_BUDGET`]); the
    /// detailed evaluation runs the NIK up to the first point it rules out and
    /// records that point as ruled out, a Ψ returns at once. With `prune` (Ψ only)
    /// each point's NIK is staged: its first start alone (the zero posture, no
    /// restart); where it converges, that is the NIK's answer (the restarts only run
    /// after a failed start, 5.3), else the bound with the budget
    /// [`tolerance::PRUNE_BUDGET`], and only if that proves nothing the seeded
    /// restarts (the same call with its failed first start skipped,
    /// [`IkOptions::skip_starts`]: the same answer whenever one converges). Every TEC
    /// comes from the same NIK answer either way, and a point is only skipped when no
    /// joint values come within the NIK's tolerance of it, so Ψ is bit for bit the
    /// same with and without the bound.
    fn walk(&self, aim: &Aim, detail: bool) -> Result<(Evaluation, PsiTrace), TaskError> {
        let phi = self.preference.structural_preference(self.catalog, aim)?;
        let stop = |points: Vec<PointEvaluation>, trace: PsiTrace| {
            (
                Evaluation {
                    phi,
                    points,
                    mu: 0.0,
                    psi: 0.0,
                },
                trace,
            )
        };
        if phi == 0 {
            return Ok(stop(Vec::new(), PsiTrace::Unpreferred));
        }
        let model = Model::new(aim, self.catalog, 0)?;
        let end = end_link(&model)?;
        let threshold = self.check.tolerance + tolerance::REACH_MARGIN;
        let prune = self.check.prune && !detail;
        let bound = if prune || self.check.reach_bound {
            ReachBound::new(&model, end)
        } else {
            None
        };
        let ruled_out = PointEvaluation {
            reached: false,
            angles: Vec::new(),
            measures: None,
            value: 0.0,
            ruled_out: true,
        };
        let points = self.task.points();
        // The first task point the bound proves out of reach before any NIK.
        let cut = bound.as_ref().and_then(|b| {
            let first = if self.check.reach_bound {
                b.clone()
            } else {
                b.clone()
                    .with_budget(tolerance::PRUNE_FIRST_BUDGET, crate::reach::GIVE_UP)
            };
            points
                .iter()
                .position(|p| first.proves_unreachable(&p.position(), threshold))
        });
        let before_nik = PsiTrace::Proved {
            after_first_start: false,
        };
        if cut.is_some() && !detail {
            return Ok(stop(vec![ruled_out], before_nik));
        }
        // With pruning, the bound between a failed first start and the restarts.
        let after = bound
            .filter(|_| prune)
            .map(|b| b.with_budget(tolerance::PRUNE_BUDGET, crate::reach::GIVE_UP));
        let mut data = Data::new(&model);
        let options = self.check.options();
        let first_start = IkOptions {
            restarts: 0,
            ..options.clone()
        };
        let restarts_only = IkOptions {
            skip_starts: 1,
            ..options.clone()
        };
        let mut evaluated = Vec::with_capacity(points.len());
        let mut values = Vec::with_capacity(points.len());
        for (i, p) in points.iter().enumerate() {
            if cut == Some(i) {
                evaluated.push(ruled_out);
                return Ok(stop(evaluated, before_nik));
            }
            let target = p.ik_target();
            let s = match &after {
                // Without a bound (a joint that translates) there is nothing to try
                // between the first start and the restarts: one call.
                None => solve_ik(&model, &mut data, end, &target, None, &options)?,
                Some(b) => {
                    let s = solve_ik(&model, &mut data, end, &target, None, &first_start)?;
                    if s.converged || options.restarts == 0 {
                        s
                    } else if b.proves_unreachable(&p.position(), threshold) {
                        evaluated.push(ruled_out);
                        let trace = PsiTrace::Proved {
                            after_first_start: true,
                        };
                        return Ok(stop(evaluated, trace));
                    } else {
                        // The seeded restarts of the same call (the first start has
                        // just failed): converged answers are those of the whole call.
                        solve_ik(&model, &mut data, end, &target, None, &restarts_only)?
                    }
                }
            };
            if !s.converged {
                evaluated.push(PointEvaluation {
                    reached: false,
                    angles: s.angles,
                    measures: None,
                    value: 0.0,
                    ruled_out: false,
                });
                return Ok(stop(evaluated, PsiTrace::Missed));
            }
            let best = self.point_tec(&model, &mut data, end, p, s.angles)?;
            let value = self.criterion.of(&best.0);
            values.push(value);
            evaluated.push(PointEvaluation {
                reached: true,
                angles: best.1,
                measures: Some(best.0),
                value,
                ruled_out: false,
            });
        }
        let mu = total_performance(&values);
        let e = Evaluation {
            phi,
            points: evaluated,
            mu,
            psi: f64::from(phi) * mu,
        };
        Ok((e, PsiTrace::Reached))
    }

    /// The measures of 6.2.2 at task point `p` reached at joint values `angles` (the
    /// NIK's first solution), and with [`WorkspaceCheck::branches`] `> 1` the branch
    /// of largest TEC among those found from seeded random postures.
    fn point_tec(
        &self,
        model: &Model,
        data: &mut Data,
        end: usize,
        p: &TaskPoint,
        angles: Vec<f64>,
    ) -> Result<(JacobianMeasures, Vec<f64>), TaskError> {
        let at = |data: &mut Data, q: &[f64]| -> Result<JacobianMeasures, TaskError> {
            let j6 = end_link_jacobian_6(model, data, q, end)?;
            Ok(measures(&DMatrix::from_fn(p.rows(), j6.ncols(), |r, c| {
                j6[(r, c)]
            })))
        };
        let mut best = (at(data, &angles)?, angles);
        if self.check.branches > 1 {
            let ranges = model.variable_ranges();
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(self.check.seed);
            let once = IkOptions {
                restarts: 0,
                ..self.check.options()
            };
            for _ in 1..self.check.branches {
                let q0: Vec<f64> = ranges
                    .iter()
                    .map(|&(lo, hi)| rng.gen_range(lo..=hi))
                    .collect();
                let t = solve_ik(model, data, end, &p.ik_target(), Some(&q0), &once)?;
                if t.converged {
                    let m = at(data, &t.angles)?;
                    if self.criterion.of(&m) > self.criterion.of(&best.0) {
                        best = (m, t.angles);
                    }
                }
            }
        }
        Ok(best)
    }

    /// Ψ(A), eq. (6.5).
    pub fn psi(&self, aim: &Aim) -> Result<f64, TaskError> {
        Ok(self.psi_traced(aim)?.0)
    }

    /// Ψ(A), eq. (6.5), and how it was decided. With [`WorkspaceCheck::prune`]
    /// (the default) the reach bound skips the NIK at task points it proves out of
    /// reach (6.4: one point out of reach makes Ψ = 0):
    ///
    /// 1. before any NIK, the bound with a small budget
    ///    ([`tolerance::PRUNE_FIRST_BUDGET`]; [`crate::reach::REACH_BUDGET`] when
    ///    [`WorkspaceCheck::reach_bound`] is set) at every task point;
    /// 2. then, in task order, the NIK's first start alone (the zero posture, no
    ///    restart); where it converges, that is the NIK's answer (the restarts only
    ///    run after a failed start, 5.3), else the bound with the budget
    ///    [`tolerance::PRUNE_BUDGET`], and only if that proves nothing the NIK's
    ///    seeded restarts (the call [`Acef::evaluate`] makes with its failed first
    ///    start skipped, [`IkOptions::skip_starts`]: the same answer whenever one
    ///    converges).
    ///
    /// Every TEC is computed from the same NIK answer as without pruning, and a point
    /// is only skipped when no joint values come within the NIK's tolerance of it, so
    /// Ψ is bit for bit the one without pruning. Without `prune` this is
    /// [`Acef::evaluate`] stopped at the first point out of reach.
    pub fn psi_traced(&self, aim: &Aim) -> Result<(f64, PsiTrace), TaskError> {
        let (e, trace) = self.walk(aim, false)?;
        Ok((e.psi, trace))
    }

    /// The TEC of every reachable point (for multi-objective searches): `None` when
    /// Φ = 0 or a point is out of reach.
    pub fn point_values(
        &self,
        aim: &Aim,
        criterion: Criterion,
    ) -> Result<Option<Vec<f64>>, TaskError> {
        let e = self.evaluate(aim)?;
        if e.psi <= 0.0 && (e.phi == 0 || e.points.iter().any(|p| !p.reached)) {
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

/// How [`Acef::psi_traced`] decided Ψ.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PsiTrace {
    /// Φ = 0 (6.3): no NIK was run.
    Unpreferred,
    /// The NIK reached every task point: Ψ = Φ·μ.
    Reached,
    /// The reach bound proved a task point out of reach: Ψ = 0.
    Proved {
        /// Whether the NIK's first start had failed there (else the point was
        /// ruled out before any NIK).
        after_first_start: bool,
    },
    /// The NIK missed a task point from every start: Ψ = 0.
    Missed,
}

/// The one end link of a serial chain from the base.
fn end_link(model: &Model) -> Result<usize, TaskError> {
    let ends: Vec<usize> = model
        .end_links()
        .into_iter()
        .filter(|&e| e != model.base())
        .collect();
    match ends[..] {
        [end] => Ok(end),
        _ => Err(TaskError::Structure(format!(
            "the robot has {} end links; a serial chain from the base has one",
            ends.len()
        ))),
    }
}

/// Whether the points of `task` are all positions (the thesis' case).
pub fn positions_only(task: &TaskSpec) -> bool {
    task.points()
        .iter()
        .all(|p| matches!(p, TaskPoint::Position(_)))
}
