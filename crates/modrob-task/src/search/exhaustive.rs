//! Exhaustive search (6.5): Ψ of every distinct configuration RobotEnumerate
//! lists — the ground truth the other searches are measured against.

use super::summary::{Summary, SummaryShape};
use super::{scored, Observer, Progress, Quiet, Scored, Search, SearchOutcome};
use crate::error::TaskError;
use crate::space::{Configuration, Problem};
use crate::tolerance::MAX_EXHAUSTIVE_CONFIGURATIONS;
use rayon::prelude::*;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

/// Exhaustive search over the whole space, in parallel.
#[derive(Clone, Copy, Debug, Default)]
pub struct Exhaustive;

/// Ψ of every configuration of `problem`, in RobotEnumerate's order (parallel,
/// deterministic).
pub fn exhaustive_all(problem: &Problem) -> Result<Vec<(Configuration, f64)>, TaskError> {
    exhaustive_all_observed(problem, &Quiet)
}

/// Configurations between two progress reports of the exhaustive search.
const BATCH: u64 = 256;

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

/// [`exhaustive_all`], reporting progress to `observer` every `BATCH` (256)
/// configurations and at the end. The values and their order do not depend on the
/// observer or on the thread count; the progress between reports does (each report
/// counts the configurations finished so far, on whichever thread finishes a
/// batch's last, and the largest Ψ among them).
///
/// The whole space is one parallel loop: batches with a join after each left a core
/// idle while a batch's slowest configurations (a redundant robot's refinements,
/// escalated rounds) finished, about a tenth of the wall time on two cores.
pub fn exhaustive_all_observed(
    problem: &Problem,
    observer: &dyn Observer,
) -> Result<Vec<(Configuration, f64)>, TaskError> {
    let total = exhaustive_size(problem)?;
    let configs = problem.configurations();
    let done = AtomicU64::new(0);
    // Ψ ≥ 0, whose bits order as the numbers do.
    let best = AtomicU64::new(0.0f64.to_bits());
    // The last count reported, under the lock that keeps the reports in order.
    let reported = Mutex::new(0u64);
    let values: Vec<Result<f64, TaskError>> = configs
        .par_iter()
        .map(|c| {
            let v = problem.fitness(c);
            if let Ok(psi) = &v {
                best.fetch_max((psi.max(0.0) + 0.0).to_bits(), Ordering::SeqCst);
            }
            let d = done.fetch_add(1, Ordering::SeqCst) + 1;
            if d.is_multiple_of(BATCH) || d == total {
                if let Ok(mut last) = reported.lock() {
                    let d = done.load(Ordering::SeqCst);
                    if d > *last {
                        *last = d;
                        observer.progress(Progress {
                            done: d,
                            total,
                            unit: "configurations",
                            best: f64::from_bits(best.load(Ordering::SeqCst)),
                            evaluations: d,
                        });
                    }
                }
            }
            v
        })
        .collect();
    configs
        .iter()
        .zip(values)
        .map(|(c, v)| Ok((c.clone(), v?)))
        .collect()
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
