//! The exhaustive ACEF search (thesis 6.5) sharded by configuration rank: rank `i`
//! is the `i`-th configuration of RobotEnumerate's order, the order of
//! [`modrob_task::search::exhaustive_all`]. Every worker builds its own [`Problem`],
//! evaluates Ψ (eq. 6.5) of the configurations of its ranges with
//! [`Problem::fitness`], and sums each range up into a [`Summary`] (the exact sum of
//! Ψ, the largest, the best configuration's candidates, the top `K`, a histogram):
//! only the summaries travel to worker 0, which merges them — merging is exact and
//! order-free — and process 0 finishes with
//! [`modrob_task::search::exhaustive_outcome_of`], the same function the one-process
//! search finishes with, so the outcome, the top `K` and the histogram are the same
//! bit for bit whatever the workers and processes.

use crate::cluster::Cluster;
use crate::error::DistError;
use crate::shard::{run, Job, Plan, RangeItem, Share};
use modrob_task::search::summary::{Summary, SummaryShape};
use modrob_task::search::{
    exhaustive_outcome_of, exhaustive_size, Observer, Progress, SearchOutcome,
};
use modrob_task::space::{Configuration, Problem};
use modrob_task::TaskError;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::ops::Range;
use std::sync::{Arc, Mutex};

/// Builds the problem a worker evaluates (each worker builds its own: a [`Problem`]
/// counts its undecided evaluations, and that count is summed over workers).
pub trait MakeProblem: Fn() -> Result<Problem<'static>, TaskError> + Send + Sync + 'static {}
impl<F: Fn() -> Result<Problem<'static>, TaskError> + Send + Sync + 'static> MakeProblem for F {}

/// One range's result: the [`Summary`] of Ψ over its configurations and how many of
/// their evaluations left a task point undecided.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RangeSummary {
    /// The summary of Ψ over the range.
    pub summary: Summary,
    /// Evaluations that left a task point undecided (Ψ = 0 then).
    pub undecided: u64,
}

impl RangeItem for RangeSummary {
    fn units(&self) -> u64 {
        self.summary.count
    }
}

/// What a sharded exhaustive search returns on process 0.
#[derive(Clone, Debug, PartialEq)]
pub struct Sharded {
    /// The outcome, equal to [`modrob_task::search::Exhaustive`]'s on one process.
    pub outcome: SearchOutcome,
    /// Evaluations, over every worker, that left a task point undecided (what
    /// `Acef::undecided_evaluations` counts on one process).
    pub undecided: u64,
    /// The summary of Ψ over the whole space, of the shape asked for (equal to
    /// [`modrob_task::search::exhaustive_summary`]'s on one process).
    pub summary: Summary,
}

struct ExhaustiveJob<F> {
    make: F,
    run: String,
    shape: SummaryShape,
}

struct State {
    problem: Problem<'static>,
    selected: BTreeMap<u64, Configuration>,
}

impl<F: MakeProblem> Job for ExhaustiveJob<F> {
    type State = State;
    type Unit = (Configuration, f64, bool);
    type Item = RangeSummary;

    fn describe(&self) -> String {
        self.run.clone()
    }

    fn open(&self) -> Result<State, String> {
        let problem = (self.make)().map_err(|e| e.to_string())?;
        exhaustive_size(&problem).map_err(|e| e.to_string())?;
        Ok(State {
            problem,
            selected: BTreeMap::new(),
        })
    }

    fn units(&self, state: &State) -> u64 {
        exhaustive_size(&state.problem).unwrap_or(0)
    }

    fn select(&self, state: &mut State, ranks: &[Range<u64>]) -> Result<(), String> {
        // One pass over RobotEnumerate's order (nothing is built), keeping this
        // worker's ranks.
        let mut rank = 0u64;
        let mut next = 0usize;
        let mut selected = BTreeMap::new();
        state.problem.enumeration().for_each_tuple(|k, t| {
            while next < ranks.len() && ranks[next].end <= rank {
                next += 1;
            }
            if next < ranks.len() && ranks[next].contains(&rank) {
                selected.insert(
                    rank,
                    Configuration {
                        tree: k,
                        patterns: t.to_vec(),
                    },
                );
            }
            rank += 1;
        });
        state.selected = selected;
        Ok(())
    }

    fn evaluate(&self, state: &mut State, rank: u64) -> Result<Self::Unit, String> {
        let c = state
            .selected
            .remove(&rank)
            .ok_or_else(|| format!("configuration rank {rank} is not in this worker's ranges"))?;
        let before = state.problem.acef().undecided_evaluations();
        let psi = state.problem.fitness(&c).map_err(|e| e.to_string())?;
        let undecided = state.problem.acef().undecided_evaluations() > before;
        Ok((c, psi, undecided))
    }

    fn summarise(&self, _: &mut State, units: Vec<Self::Unit>) -> RangeSummary {
        let summary = Summary::of(self.shape, units.iter().map(|(c, v, _)| (c, *v)));
        RangeSummary {
            summary,
            undecided: units.iter().filter(|u| u.2).count() as u64,
        }
    }
}

/// The exhaustive search of the problem `make` builds, on `cluster`, cut by `plan`,
/// summarised with the top `K` and histogram of `shape`. `run` names the run in the
/// resume file (a resume file of another run is refused; the shape belongs in the
/// name); `observer` sees, on worker 0, the configurations done by all workers
/// together. Returns the outcome on process 0 and `None` on the others.
///
/// Errors: the problem's (an empty space, a space past
/// `MAX_EXHAUSTIVE_CONFIGURATIONS`), the cluster's, the resume file's, and
/// [`DistError::PeerLost`] when another process stops.
pub fn exhaustive(
    cluster: &Cluster,
    make: impl MakeProblem,
    run_name: &str,
    shape: SummaryShape,
    plan: &Plan,
    observer: Arc<dyn Observer + Send + Sync>,
) -> Result<Option<Sharded>, DistError> {
    let make = Arc::new(make);
    let job = ExhaustiveJob {
        make: {
            let make = Arc::clone(&make);
            move || make()
        },
        run: run_name.to_string(),
        shape,
    };
    let best = Arc::new(Mutex::new(0.0f64));
    let progress = move |share: Share, item: Option<&RangeSummary>| {
        let mut b = best.lock().map(|b| *b).unwrap_or(0.0);
        if let Some(i) = item {
            b = b.max(i.summary.maximum());
        }
        if let Ok(mut x) = best.lock() {
            *x = b;
        }
        observer.progress(Progress {
            done: share.done,
            total: share.total,
            unit: "configurations",
            best: b,
            evaluations: share.done,
        });
    };
    let Some(items) = run(cluster, job, plan, Arc::new(progress))? else {
        return Ok(None);
    };
    let problem = make().map_err(|e| DistError::Work(e.to_string()))?;
    let mut summary = Summary::new(shape);
    let mut undecided = 0;
    for i in &items {
        summary.merge(&i.summary).map_err(DistError::Work)?;
        undecided += i.undecided;
    }
    let size = exhaustive_size(&problem).map_err(|e| DistError::Work(e.to_string()))?;
    if summary.count != size {
        return Err(DistError::Work(format!(
            "{} results for {size} configurations",
            summary.count
        )));
    }
    let outcome =
        exhaustive_outcome_of(&problem, &summary).map_err(|e| DistError::Work(e.to_string()))?;
    Ok(Some(Sharded {
        outcome,
        undecided,
        summary,
    }))
}
