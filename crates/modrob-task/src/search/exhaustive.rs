//! Exhaustive search (6.5): Ψ of every distinct configuration RobotEnumerate
//! lists — the ground truth the other searches are measured against.

use super::{pick_best, scored, stats, Scored, Search, SearchOutcome};
use crate::error::TaskError;
use crate::space::{Configuration, Problem};
use rayon::prelude::*;

/// Exhaustive search over the whole space, in parallel.
#[derive(Clone, Copy, Debug, Default)]
pub struct Exhaustive;

/// Ψ of every configuration of `problem`, in RobotEnumerate's order (parallel,
/// deterministic).
pub fn exhaustive_all(problem: &Problem) -> Result<Vec<(Configuration, f64)>, TaskError> {
    let configs = problem.configurations();
    let values: Vec<Result<f64, TaskError>> =
        configs.par_iter().map(|c| problem.fitness(c)).collect();
    configs
        .into_iter()
        .zip(values)
        .map(|(c, v)| v.map(|v| (c, v)))
        .collect()
}

impl Search for Exhaustive {
    fn name(&self) -> &'static str {
        "exhaustive"
    }

    /// The configuration of largest Ψ (the least configuration among equals, within
    /// [`crate::tolerance::FITNESS_EQUAL`]).
    fn run(&self, problem: &Problem) -> Result<SearchOutcome, TaskError> {
        let all = exhaustive_all(problem)?;
        let values: Vec<f64> = all.iter().map(|x| x.1).collect();
        let best: Option<Scored> = match pick_best(all.iter().map(|(c, v)| (c, *v))) {
            Some((c, v)) => Some(scored(problem, c, v)?),
            None => None,
        };
        Ok(SearchOutcome {
            search: "exhaustive",
            final_best: best.clone(),
            best,
            evaluations: all.len() as u64,
            history: vec![stats(0, &values)],
            population: Vec::new(),
            front: Vec::new(),
        })
    }
}
