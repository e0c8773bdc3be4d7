//! Search strategies over the space of a [`Problem`], behind one trait.
//!
//! Every strategy evaluates the ACEF in parallel (rayon) and is deterministic for
//! its seed whatever the thread count: random numbers come from ChaCha streams
//! seeded per generation (or per chain), drawn on one thread; only fitness
//! evaluation is parallel, and its results are put back in a fixed order. Ties are
//! broken towards the least configuration.

use crate::error::TaskError;
use crate::space::{Configuration, Problem};
use crate::tolerance;
use modrob_aim::Aim;
use rayon::prelude::*;
use std::collections::HashMap;

mod exhaustive;
mod ga;
mod nsga2;
mod ranked;
mod sa;
pub mod summary;

pub use exhaustive::{
    exhaustive_all, exhaustive_all_observed, exhaustive_outcome, exhaustive_outcome_of,
    exhaustive_size, exhaustive_summary, Exhaustive,
};
pub use ga::{Ga, GaParams};
pub use nsga2::{dominates as nsga2_dominates, Nsga2, Nsga2Params, Objective};
pub use sa::{Sa, SaParams};

/// A configuration with its AIM and Ψ.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Scored {
    /// The configuration.
    pub configuration: Configuration,
    /// Its AIM in the thesis' text form.
    pub aim: String,
    /// Ψ, eq. (6.5).
    pub fitness: f64,
}

/// Average and maximum fitness of one generation (Fig. 6.10).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct GenerationStats {
    /// 0 = the initial population.
    pub generation: usize,
    /// Mean Ψ of the population.
    pub average: f64,
    /// Largest Ψ of the population.
    pub maximum: f64,
}

/// One member of a final population: its configuration (`None` for a string that
/// maps to no AIM) and Ψ.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Member {
    /// The assembly string (0/1 characters); empty for searches without strings.
    pub string: String,
    /// The configuration it codes.
    pub configuration: Option<Configuration>,
    /// Ψ (0 for no AIM).
    pub fitness: f64,
}

/// What a search returns.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SearchOutcome {
    /// The search's name (`exhaustive`, `ga`, `sa`, `nsga2`).
    pub search: &'static str,
    /// The best configuration the search found (the largest Ψ ever evaluated);
    /// `None` only if nothing was evaluated.
    pub best: Option<Scored>,
    /// The thesis' answer for a GA: the best of the final generation (6.5.2).
    pub final_best: Option<Scored>,
    /// Distinct ACEF evaluations made.
    pub evaluations: u64,
    /// Per generation (or per temperature stage), average and maximum Ψ.
    pub history: Vec<GenerationStats>,
    /// The final population (GA, NSGA-II).
    pub population: Vec<Member>,
    /// The non-dominated configurations with their objective vectors (NSGA-II).
    pub front: Vec<(Configuration, Vec<f64>)>,
}

/// How far a running search has got: `done` of `total` units (configurations for
/// the exhaustive search, generations for the GA and NSGA-II, chains for SA) and
/// the largest Ψ evaluated so far.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// Units finished.
    pub done: u64,
    /// Units in the whole search.
    pub total: u64,
    /// What a unit is (`configurations`, `generations`, `chains`).
    pub unit: &'static str,
    /// The largest Ψ (6.5) evaluated so far.
    pub best: f64,
    /// Distinct ACEF evaluations so far.
    pub evaluations: u64,
}

/// Watches a search's [`Progress`] (the command line draws a progress bar with it).
/// Called between batches of ACEF evaluations, possibly from several threads; what
/// it does never changes the search's result.
pub trait Observer: Sync {
    /// Called after each batch with the progress so far.
    fn progress(&self, progress: Progress);
}

/// The observer that ignores progress.
#[derive(Clone, Copy, Debug, Default)]
pub struct Quiet;

impl Observer for Quiet {
    fn progress(&self, _: Progress) {}
}

impl<F: Fn(Progress) + Sync> Observer for F {
    fn progress(&self, progress: Progress) {
        self(progress)
    }
}

/// A search strategy over a [`Problem`].
pub trait Search {
    /// The name used on the command line.
    fn name(&self) -> &'static str;
    /// Runs the search, reporting its progress to `observer`; the outcome does not
    /// depend on the observer.
    fn run_observed(
        &self,
        problem: &Problem,
        observer: &dyn Observer,
    ) -> Result<SearchOutcome, TaskError>;
    /// Runs the search quietly.
    fn run(&self, problem: &Problem) -> Result<SearchOutcome, TaskError> {
        self.run_observed(problem, &Quiet)
    }
}

/// Whether two ACEF values are equal within [`tolerance::FITNESS_EQUAL`].
pub fn same_fitness(a: f64, b: f64) -> bool {
    (a - b).abs() <= tolerance::FITNESS_EQUAL * a.abs().max(b.abs()).max(1.0)
}

/// How an [`Evaluator`] values one configuration.
type Evaluate<'a, V> = dyn Fn(&Configuration) -> Result<V, TaskError> + Sync + 'a;

/// A memo of one value per configuration of the strings a search evaluates (Ψ for
/// the GA, Ψ and the objective vector for NSGA-II): each configuration is evaluated
/// once; batches are evaluated in parallel and put back in order, so counts and
/// results do not depend on threads.
pub(crate) struct Evaluator<'a, 'c, V> {
    problem: &'a Problem<'c>,
    evaluate: Box<Evaluate<'a, V>>,
    /// The value of a string that maps to no AIM.
    none: V,
    cache: HashMap<Configuration, V>,
}

impl<'a, 'c> Evaluator<'a, 'c, f64> {
    /// The memo of Ψ (0 for a string that maps to no AIM).
    pub(crate) fn psi(problem: &'a Problem<'c>) -> Self {
        Evaluator::new(problem, 0.0, move |c| problem.fitness(c))
    }

    /// The best configuration evaluated so far (largest Ψ, least configuration on ties).
    pub(crate) fn best(&self) -> Option<(Configuration, f64)> {
        pick_best(self.cache.iter().map(|(c, &v)| (c, v)))
    }
}

impl<'a, 'c, V: Clone + Send> Evaluator<'a, 'c, V> {
    /// The memo of `evaluate`, with `none` for strings that map to no AIM.
    pub(crate) fn new(
        problem: &'a Problem<'c>,
        none: V,
        evaluate: impl Fn(&Configuration) -> Result<V, TaskError> + Sync + 'a,
    ) -> Self {
        Evaluator {
            problem,
            evaluate: Box::new(evaluate),
            none,
            cache: HashMap::new(),
        }
    }

    /// The value of every assembly string, in order, evaluating the configurations
    /// not seen before in parallel (in their own order, each once).
    pub(crate) fn batch(&mut self, strings: &[Vec<bool>]) -> Result<Vec<V>, TaskError> {
        let configs: Vec<Option<Configuration>> =
            strings.iter().map(|s| self.problem.decode(s)).collect();
        let mut new: Vec<Configuration> = configs
            .iter()
            .flatten()
            .filter(|c| !self.cache.contains_key(*c))
            .cloned()
            .collect();
        new.sort();
        new.dedup();
        let values: Vec<Result<V, TaskError>> = new.par_iter().map(&*self.evaluate).collect();
        for (c, v) in new.into_iter().zip(values) {
            self.cache.insert(c, v?);
        }
        Ok(configs
            .iter()
            .map(|c| {
                c.as_ref()
                    .and_then(|c| self.cache.get(c).cloned())
                    .unwrap_or_else(|| self.none.clone())
            })
            .collect())
    }

    /// Distinct configurations evaluated so far.
    pub(crate) fn evaluations(&self) -> u64 {
        self.cache.len() as u64
    }

    /// Every configuration evaluated so far with its value, in no particular order.
    pub(crate) fn values(&self) -> impl Iterator<Item = (&Configuration, &V)> {
        self.cache.iter()
    }
}

/// The least configuration among those whose Ψ equals the largest within
/// [`tolerance::FITNESS_EQUAL`] (so IK round-off never decides between
/// configurations of equal Ψ).
pub(crate) fn pick_best<'x>(
    items: impl Iterator<Item = (&'x Configuration, f64)> + Clone,
) -> Option<(Configuration, f64)> {
    let max = items.clone().map(|x| x.1).fold(f64::NEG_INFINITY, f64::max);
    items
        .filter(|x| same_fitness(x.1, max))
        .min_by(|a, b| a.0.cmp(b.0))
        .map(|(c, v)| (c.clone(), v))
}

pub(crate) fn scored(
    problem: &Problem,
    c: Configuration,
    fitness: f64,
) -> Result<Scored, TaskError> {
    let aim: Aim = problem.aim(&c)?;
    Ok(Scored {
        configuration: c,
        aim: aim.to_text(),
        fitness,
    })
}

pub(crate) fn stats(generation: usize, fitness: &[f64]) -> GenerationStats {
    let n = fitness.len().max(1) as f64;
    GenerationStats {
        generation,
        average: fitness.iter().sum::<f64>() / n,
        maximum: fitness.iter().copied().fold(0.0, f64::max),
    }
}

/// The operator parameters the thesis' GA and NSGA-II share (6.5.2): a population
/// of at least one string and crossover and mutation probabilities in [0, 1].
pub(crate) fn check_operators(
    population: usize,
    p_cross: f64,
    p_mutate: f64,
) -> Result<(), TaskError> {
    if population == 0 || population > crate::tolerance::MAX_POPULATION {
        return Err(TaskError::Parameter {
            name: "population",
            value: population.to_string(),
            expected: "from 1 to 100000 strings",
        });
    }
    check_probability("p_cross", p_cross)?;
    check_probability("p_mutate", p_mutate)
}

/// The final population of a string search as [`Member`]s, and the best of it
/// (the thesis' answer, 6.5.2).
pub(crate) fn final_population(
    problem: &Problem,
    strings: &[Vec<bool>],
    fitness: impl IntoIterator<Item = f64>,
) -> Result<(Vec<Member>, Option<Scored>), TaskError> {
    let members: Vec<Member> = strings
        .iter()
        .zip(fitness)
        .map(|(s, f)| Member {
            string: bit_string(s),
            configuration: problem.decode(s),
            fitness: f,
        })
        .collect();
    let best = pick_best(
        members
            .iter()
            .filter_map(|m| m.configuration.as_ref().map(|c| (c, m.fitness))),
    );
    let best = scored_best(problem, best)?;
    Ok((members, best))
}

/// [`scored`] of a best configuration, if any.
pub(crate) fn scored_best(
    problem: &Problem,
    best: Option<(Configuration, f64)>,
) -> Result<Option<Scored>, TaskError> {
    best.map(|(c, v)| scored(problem, c, v)).transpose()
}

pub(crate) fn check_probability(name: &'static str, p: f64) -> Result<(), TaskError> {
    if (0.0..=1.0).contains(&p) {
        Ok(())
    } else {
        Err(TaskError::Parameter {
            name,
            value: p.to_string(),
            expected: "a probability in [0, 1]",
        })
    }
}

pub(crate) fn bit_string(s: &[bool]) -> String {
    s.iter().map(|&b| if b { '1' } else { '0' }).collect()
}

/// A seeded ChaCha stream: `seed` with stream number `stream` (a generation, a
/// chain, an individual), independent of every other stream.
pub(crate) fn stream(seed: u64, stream: u64) -> rand_chacha::ChaCha8Rng {
    use rand::SeedableRng;
    let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    r.set_stream(stream);
    r
}
