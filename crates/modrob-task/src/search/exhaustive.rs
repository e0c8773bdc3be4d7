//! Exhaustive search (6.5): Ψ of every distinct configuration RobotEnumerate
//! lists — the ground truth the other searches are measured against.

use super::summary::{Summary, SummaryShape};
use super::{scored, Observer, Progress, Quiet, Scored, Search, SearchOutcome};
use crate::error::TaskError;
use crate::space::{Configuration, Problem};
use crate::tolerance::MAX_EXHAUSTIVE_CONFIGURATIONS;
use rayon::prelude::*;

/// Exhaustive search over the whole space, in parallel.
#[derive(Clone, Copy, Debug, Default)]
pub struct Exhaustive;

/// Ψ of every configuration of `problem`, in RobotEnumerate's order (parallel,
/// deterministic).
pub fn exhaustive_all(problem: &Problem) -> Result<Vec<(Configuration, f64)>, TaskError> {
    exhaustive_all_observed(problem, &Quiet)
}

/// Configurations per batch between two progress reports of the exhaustive search
/// (each batch is evaluated in parallel).
const BATCH: usize = 256;

/// The number of configurations an exhaustive search of `problem` evaluates
/// (RobotEnumerate's count, Section 4.3), refused past
/// [`MAX_EXHAUSTIVE_CONFIGURATIONS`]: the size check every exhaustive search makes
/// before it starts, one process or many (`modrob-dist`).
pub fn exhaustive_size(problem: &Problem) -> Result<u64, TaskError> {
    let size = problem.size();
    if size > MAX_EXHAUSTIVE_CONFIGURATIONS.into() {
        return Err(TaskError::TooLarge {
            what: format!(
                "an exhaustive search over {} task points",
                problem.acef().task().points().len()
            ),
            size: format!("{size} configurations"),
            limit: MAX_EXHAUSTIVE_CONFIGURATIONS,
            name: "MAX_EXHAUSTIVE_CONFIGURATIONS",
            hint: "search the space with search = \"ga\", \"sa\" or \"nsga2\", or make it smaller (fewer joints, a lower max_dof, prune = true)",
        });
    }
    u64::try_from(&size).map_err(|_| TaskError::Structure(format!("{size} configurations")))
}

/// [`exhaustive_all`], reporting progress to `observer` after every batch of
/// configurations. The values and their order do not depend on the observer or on
/// the thread count.
pub fn exhaustive_all_observed(
    problem: &Problem,
    observer: &dyn Observer,
) -> Result<Vec<(Configuration, f64)>, TaskError> {
    let total = exhaustive_size(problem)?;
    let configs = problem.configurations();
    let mut out = Vec::with_capacity(configs.len());
    let mut best = 0.0f64;
    for chunk in configs.chunks(BATCH) {
        let values: Vec<Result<f64, TaskError>> =
            chunk.par_iter().map(|c| problem.fitness(c)).collect();
        for (c, v) in chunk.iter().zip(values) {
            let v = v?;
            best = best.max(v);
            out.push((c.clone(), v));
        }
        observer.progress(Progress {
            done: out.len() as u64,
            total,
            unit: "configurations",
            best,
            evaluations: out.len() as u64,
        });
    }
    Ok(out)
}

impl Search for Exhaustive {
    fn name(&self) -> &'static str {
        "exhaustive"
    }

    /// The configuration of largest Ψ (the least configuration among equals, within
    /// [`crate::tolerance::FITNESS_EQUAL`]).
    fn run_observed(
        &self,
        problem: &Problem,
        observer: &dyn Observer,
    ) -> Result<SearchOutcome, TaskError> {
        let all = exhaustive_all_observed(problem, observer)?;
        exhaustive_outcome(problem, &all)
    }
}

/// The outcome of an exhaustive search from Ψ of every configuration of `problem` in
/// RobotEnumerate's order (as [`exhaustive_all`] returns them): the configuration of
/// largest Ψ (the least among equals, within [`crate::tolerance::FITNESS_EQUAL`]),
/// the count and the one history entry (the exact mean, rounded once, and the largest
/// Ψ): [`exhaustive_outcome_of`] their [`Summary`].
pub fn exhaustive_outcome(
    problem: &Problem,
    all: &[(Configuration, f64)],
) -> Result<SearchOutcome, TaskError> {
    let summary = Summary::of(SummaryShape::default(), all.iter().map(|(c, v)| (c, *v)));
    exhaustive_outcome_of(problem, &summary)
}

/// The outcome of an exhaustive search from the [`Summary`] of Ψ over its space: the
/// one-process search ([`Exhaustive`]) and a search sharded over many workers
/// (`modrob-dist`), which merges the summaries of its ranges in any order, both
/// finish here, so their outcomes are equal bit for bit.
pub fn exhaustive_outcome_of(
    problem: &Problem,
    summary: &Summary,
) -> Result<SearchOutcome, TaskError> {
    let best: Option<Scored> = match summary.best.best() {
        Some((c, v)) => Some(scored(problem, c, v)?),
        None => None,
    };
    Ok(SearchOutcome {
        search: "exhaustive",
        final_best: best.clone(),
        best,
        evaluations: summary.count,
        history: vec![summary.stats(0)],
        population: Vec::new(),
        front: Vec::new(),
    })
}

/// The exhaustive search of `problem` on one process with its [`Summary`] of the
/// `shape` asked for (the top `K`, a histogram of Ψ): the same outcome as
/// [`Exhaustive`], and the summary a sharded search merges from its ranges.
pub fn exhaustive_summary(
    problem: &Problem,
    observer: &dyn Observer,
    shape: SummaryShape,
) -> Result<(SearchOutcome, Summary), TaskError> {
    let all = exhaustive_all_observed(problem, observer)?;
    let summary = Summary::of(shape, all.iter().map(|(c, v)| (c, *v)));
    Ok((exhaustive_outcome_of(problem, &summary)?, summary))
}
