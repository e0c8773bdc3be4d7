//! The exhaustive ACEF search (thesis 6.5) sharded by configuration rank: rank `i`
//! is the `i`-th configuration of RobotEnumerate's order, the order of
//! [`modrob_task::search::exhaustive_all`]. Every worker builds its own [`Problem`],
//! evaluates Ψ (eq. 6.5) of the configurations of its ranges with
//! [`Problem::fitness`], and sends the values to worker 0; process 0 puts them back
//! in rank order and finishes with [`modrob_task::search::exhaustive_outcome`], the
//! same function the one-process search finishes with, so the outcome is the same bit
//! for bit whatever the workers and processes.

use crate::cluster::Cluster;
use crate::error::DistError;
use crate::shard::{run, Job, Plan, Share};
use modrob_task::search::{exhaustive_outcome, exhaustive_size, Observer, Progress, SearchOutcome};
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

/// One configuration's result: Ψ (its bits, so that it travels and is stored exactly)
/// and whether a task point was left undecided.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Evaluated {
    /// `f64::to_bits` of Ψ.
    pub psi: u64,
    /// Whether the evaluation left a task point undecided (Ψ = 0 then).
    pub undecided: bool,
}

/// What a sharded exhaustive search returns on process 0.
#[derive(Clone, Debug, PartialEq)]
pub struct Sharded {
    /// The outcome, equal to [`modrob_task::search::Exhaustive`]'s on one process.
    pub outcome: SearchOutcome,
    /// Evaluations, over every worker, that left a task point undecided (what
    /// `Acef::undecided_evaluations` counts on one process).
    pub undecided: u64,
}

struct ExhaustiveJob<F> {
    make: F,
    run: String,
}

struct State {
    problem: Problem<'static>,
    selected: BTreeMap<u64, Configuration>,
}

impl<F: MakeProblem> Job for ExhaustiveJob<F> {
    type State = State;
    type Item = Evaluated;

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

    fn evaluate(&self, state: &mut State, rank: u64) -> Result<Evaluated, String> {
        let c = state
            .selected
            .get(&rank)
            .ok_or_else(|| format!("configuration rank {rank} is not in this worker's ranges"))?;
        let before = state.problem.acef().undecided_evaluations();
        let psi = state.problem.fitness(c).map_err(|e| e.to_string())?;
        let undecided = state.problem.acef().undecided_evaluations() > before;
        Ok(Evaluated {
            psi: psi.to_bits(),
            undecided,
        })
    }
}

/// The exhaustive search of the problem `make` builds, on `cluster`, cut by `plan`.
/// `run` names the run in the resume file (a resume file of another run is refused);
/// `observer` sees, on worker 0, the configurations done by all workers together.
/// Returns the outcome on process 0 and `None` on the others.
///
/// Errors: the problem's (an empty space, a space past
/// `MAX_EXHAUSTIVE_CONFIGURATIONS`), the cluster's, the resume file's, and
/// [`DistError::PeerLost`] when another process stops.
pub fn exhaustive(
    cluster: &Cluster,
    make: impl MakeProblem,
    run_name: &str,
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
    };
    let best = Arc::new(Mutex::new(0.0f64));
    let progress = move |share: Share, items: &[Evaluated]| {
        let mut b = best.lock().map(|b| *b).unwrap_or(0.0);
        for i in items {
            b = b.max(f64::from_bits(i.psi));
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
    let configurations = problem.configurations();
    if configurations.len() != items.len() {
        return Err(DistError::Work(format!(
            "{} results for {} configurations",
            items.len(),
            configurations.len()
        )));
    }
    let undecided = items.iter().filter(|i| i.undecided).count() as u64;
    let all: Vec<(Configuration, f64)> = configurations
        .into_iter()
        .zip(items.iter().map(|i| f64::from_bits(i.psi)))
        .collect();
    let outcome = exhaustive_outcome(&problem, &all).map_err(|e| DistError::Work(e.to_string()))?;
    Ok(Some(Sharded { outcome, undecided }))
}
