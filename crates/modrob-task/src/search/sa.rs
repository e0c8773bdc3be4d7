//! Simulated annealing over configurations — one of the "other combinatorial
//! optimization techniques" Chapter 8 names for the task-optimal problem.
//!
//! Independent chains run in parallel, each on its own ChaCha stream. A move
//! changes the distinct-pattern index of one link (or, with several specialised
//! trees, jumps to a random configuration of a random tree); it is accepted by the
//! Metropolis rule `exp(ΔΨ / (T·s))`, where `s` is the best Ψ the chain has seen
//! (1 while it is 0), and `T` cools geometrically from `t_start` to `t_end`.

use super::{
    pick_best, scored, stats, stream, GenerationStats, Observer, Progress, Search, SearchOutcome,
};
use crate::error::TaskError;
use crate::space::{Configuration, Problem};
use modrob_kinematics::sample;
use rand::Rng;
use rayon::prelude::*;
use std::collections::HashMap;

/// Simulated annealing parameters.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SaParams {
    /// Independent chains (run in parallel).
    pub chains: usize,
    /// Moves per chain.
    pub iterations: usize,
    /// Initial relative temperature.
    pub t_start: f64,
    /// Final relative temperature.
    pub t_end: f64,
    /// The seed of every random choice.
    pub seed: u64,
}

impl Default for SaParams {
    fn default() -> Self {
        SaParams {
            chains: 4,
            iterations: 60,
            t_start: 0.3,
            t_end: 0.003,
            seed: 0,
        }
    }
}

impl SaParams {
    /// Refuses zero chains and temperatures that are not positive with `t_end ≤ t_start`.
    pub fn validate(&self) -> Result<(), TaskError> {
        if self.chains == 0 {
            return Err(TaskError::Parameter {
                name: "chains",
                value: "0".into(),
                expected: "at least 1",
            });
        }
        let ok = |t: f64| t.is_finite() && t > 0.0;
        if !ok(self.t_start) || !ok(self.t_end) || self.t_end > self.t_start {
            return Err(TaskError::Parameter {
                name: "t_start, t_end",
                value: format!("{}, {}", self.t_start, self.t_end),
                expected: "positive finite temperatures with t_end <= t_start",
            });
        }
        Ok(())
    }
}

/// Simulated annealing.
#[derive(Clone, Debug, PartialEq)]
pub struct Sa(pub SaParams);

fn random_configuration(problem: &Problem, rng: &mut impl Rng) -> Configuration {
    let trees = problem.trees();
    loop {
        let k = sample::below(rng, trees.len());
        let counts = &trees[k].pattern_counts;
        if counts.contains(&0) {
            continue;
        }
        return Configuration {
            tree: k,
            patterns: counts.iter().map(|&n| sample::below(rng, n)).collect(),
        };
    }
}

fn neighbour(problem: &Problem, rng: &mut impl Rng, c: &Configuration) -> Configuration {
    let counts = &problem.trees()[c.tree].pattern_counts;
    let movable: Vec<usize> = (0..counts.len()).filter(|&v| counts[v] > 1).collect();
    let jump = problem.trees().len() > 1 && sample::below(rng, movable.len() + 1) == 0;
    if jump || movable.is_empty() {
        return random_configuration(problem, rng);
    }
    let v = movable[sample::below(rng, movable.len())];
    let mut next = c.clone();
    let shift = 1 + sample::below(rng, counts[v] - 1);
    next.patterns[v] = (c.patterns[v] + shift) % counts[v];
    next
}

struct Chain {
    trace: Vec<f64>,
    best: (Configuration, f64),
    evaluations: u64,
}

fn run_chain(problem: &Problem, p: &SaParams, chain: usize) -> Result<Chain, TaskError> {
    let mut rng = stream(p.seed, chain as u64);
    let mut cache: HashMap<Configuration, f64> = HashMap::new();
    let mut evaluations = 0u64;
    let mut fitness = |c: &Configuration| -> Result<f64, TaskError> {
        if let Some(&v) = cache.get(c) {
            return Ok(v);
        }
        let v = problem.fitness(c)?;
        cache.insert(c.clone(), v);
        evaluations += 1;
        Ok(v)
    };
    let mut current = random_configuration(problem, &mut rng);
    let mut f = fitness(&current)?;
    let mut best = (current.clone(), f);
    let mut trace = vec![f];
    let steps = p.iterations.max(1) as f64;
    for i in 0..p.iterations {
        let t = p.t_start * (p.t_end / p.t_start).powf(i as f64 / steps);
        let cand = neighbour(problem, &mut rng, &current);
        let g = fitness(&cand)?;
        let scale = if best.1 > 0.0 { best.1 } else { 1.0 };
        let accept = g >= f || sample::unit(&mut rng) < ((g - f) / (t * scale)).exp();
        if accept {
            current = cand;
            f = g;
        }
        if f > best.1 || (f == best.1 && current < best.0) {
            best = (current.clone(), f);
        }
        trace.push(f);
    }
    Ok(Chain {
        trace,
        best,
        evaluations,
    })
}

impl Search for Sa {
    fn name(&self) -> &'static str {
        "sa"
    }

    fn run_observed(
        &self,
        problem: &Problem,
        observer: &dyn Observer,
    ) -> Result<SearchOutcome, TaskError> {
        let p = &self.0;
        p.validate()?;
        // Chains finish in any order; the count and the best so far are only shown.
        let done = std::sync::Mutex::new((0u64, 0.0f64, 0u64));
        let chains: Vec<Result<Chain, TaskError>> = (0..p.chains)
            .into_par_iter()
            .map(|c| {
                let chain = run_chain(problem, p, c);
                if let (Ok(ch), Ok(mut d)) = (&chain, done.lock()) {
                    d.0 += 1;
                    d.1 = d.1.max(ch.best.1);
                    d.2 += ch.evaluations;
                    observer.progress(Progress {
                        done: d.0,
                        total: p.chains as u64,
                        unit: "chains",
                        best: d.1,
                        evaluations: d.2,
                    });
                }
                chain
            })
            .collect();
        let chains = chains.into_iter().collect::<Result<Vec<_>, _>>()?;
        let best = pick_best(chains.iter().map(|ch| (&ch.best.0, ch.best.1)));
        let history: Vec<GenerationStats> = (0..=p.iterations)
            .map(|i| {
                let at: Vec<f64> = chains.iter().map(|c| c.trace[i]).collect();
                stats(i, &at)
            })
            .collect();
        let best = match best {
            Some((c, v)) => Some(scored(problem, c, v)?),
            None => None,
        };
        Ok(SearchOutcome {
            search: "sa",
            final_best: best.clone(),
            best,
            evaluations: chains.iter().map(|c| c.evaluations).sum(),
            history,
            population: Vec::new(),
            front: Vec::new(),
        })
    }
}
