//! The thesis' genetic algorithm over assembly strings (6.5.1, 6.5.2, Fig. 6.7):
//! a random initial population (redrawn while every fitness is 0), then per
//! generation roulette-wheel reproduction, pairwise single-point crossover with
//! probability `P_cross`, and bitwise mutation with probability `P_mutate`.
//! Strings that map to no AIM have fitness 0. The answer is the best string of the
//! final generation (6.5.2); the best ever evaluated is reported too.

use super::{
    check_operators, final_population, scored_best, stats, stream, Evaluator, Observer, Progress,
    Search, SearchOutcome,
};
use crate::error::TaskError;
use crate::space::Problem;
use crate::tolerance;
use modrob_kinematics::sample;
use rand::Rng;

/// GA parameters (Examples 6.6–6.8).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GaParams {
    /// Strings per generation (6 in the thesis).
    pub population: usize,
    /// Probability that a mating pair exchanges pieces (0.6).
    pub p_cross: f64,
    /// Probability that a bit flips (0.1 or 0.25).
    pub p_mutate: f64,
    /// The destination generation `PopFinal` (10, 20, 3).
    pub generations: usize,
    /// The seed of every random choice.
    pub seed: u64,
}

impl GaParams {
    /// Example 6.6: population 6, `P_cross` 0.6, `P_mutate` 0.1, 10 generations.
    pub fn example_6_6(seed: u64) -> Self {
        GaParams {
            population: 6,
            p_cross: 0.6,
            p_mutate: 0.1,
            generations: 10,
            seed,
        }
    }
    /// Example 6.7: as 6.6 with 20 generations.
    pub fn example_6_7(seed: u64) -> Self {
        GaParams {
            generations: 20,
            ..GaParams::example_6_6(seed)
        }
    }
    /// Example 6.8: `P_mutate` 0.25, 3 generations.
    pub fn example_6_8(seed: u64) -> Self {
        GaParams {
            p_mutate: 0.25,
            generations: 3,
            ..GaParams::example_6_6(seed)
        }
    }

    /// Refuses an empty population and probabilities outside [0, 1].
    pub fn validate(&self) -> Result<(), TaskError> {
        check_operators(self.population, self.p_cross, self.p_mutate)
    }
}

/// The thesis' GA.
#[derive(Clone, Debug, PartialEq)]
pub struct Ga(pub GaParams);

/// Roulette-wheel selection (6.5.2): `n` indices drawn with probability
/// proportional to fitness (uniformly when every fitness is 0).
pub(crate) fn roulette(rng: &mut impl Rng, fitness: &[f64], n: usize) -> Vec<usize> {
    let total: f64 = fitness.iter().sum();
    (0..n)
        .map(|_| {
            if total <= 0.0 {
                return sample::below(rng, fitness.len());
            }
            let mut x = sample::unit(rng) * total;
            for (i, &f) in fitness.iter().enumerate() {
                if x < f {
                    return i;
                }
                x -= f;
            }
            fitness.iter().rposition(|&f| f > 0.0).unwrap_or(0)
        })
        .collect()
}

/// Single-point crossover of a pair with probability `p` and bitwise mutation
/// with probability `pm` (6.5.2), in place.
pub(crate) fn mate(rng: &mut impl Rng, a: &mut [bool], b: &mut [bool], p: f64, pm: f64) {
    let len = a.len();
    if len > 1 && sample::unit(rng) < p {
        let cut = 1 + sample::below(rng, len - 1);
        a[cut..].swap_with_slice(&mut b[cut..]);
    }
    mutate(rng, a, pm);
    mutate(rng, b, pm);
}

pub(crate) fn mutate(rng: &mut impl Rng, s: &mut [bool], pm: f64) {
    for bit in s.iter_mut() {
        if sample::unit(rng) < pm {
            *bit = !*bit;
        }
    }
}

pub(crate) fn random_string(rng: &mut impl Rng, len: usize) -> Vec<bool> {
    (0..len).map(|_| sample::bit(rng)).collect()
}

impl Search for Ga {
    fn name(&self) -> &'static str {
        "ga"
    }

    fn run_observed(
        &self,
        problem: &Problem,
        observer: &dyn Observer,
    ) -> Result<SearchOutcome, TaskError> {
        let p = &self.0;
        p.validate()?;
        let len = problem.string_length();
        let mut eval = Evaluator::psi(problem);
        let report = |done: usize, eval: &Evaluator<f64>| {
            observer.progress(Progress {
                done: done as u64,
                total: p.generations as u64 + 1,
                unit: "generations",
                best: eval.best().map_or(0.0, |b| b.1),
                evaluations: eval.evaluations(),
            })
        };
        // Initial population PopInitial: one stream per redraw; redrawn while all
        // fitness values are 0 (6.5.2).
        let mut pop: Vec<Vec<bool>> = Vec::new();
        let mut fit: Vec<f64> = Vec::new();
        for draw in 0..=tolerance::GA_INITIAL_REDRAWS {
            let mut rng = stream(p.seed, (1u64 << 32) + draw as u64);
            pop = (0..p.population)
                .map(|_| random_string(&mut rng, len))
                .collect();
            fit = eval.batch(&pop)?;
            if fit.iter().any(|&f| f > 0.0) {
                break;
            }
        }
        let mut history = vec![stats(0, &fit)];
        report(1, &eval);
        for g in 1..=p.generations {
            let mut rng = stream(p.seed, g as u64);
            let pool: Vec<Vec<bool>> = roulette(&mut rng, &fit, p.population)
                .into_iter()
                .map(|i| pop[i].clone())
                .collect();
            let mut next = Vec::with_capacity(p.population);
            let mut it = pool.into_iter();
            while let Some(mut a) = it.next() {
                match it.next() {
                    Some(mut b) => {
                        mate(&mut rng, &mut a, &mut b, p.p_cross, p.p_mutate);
                        next.push(a);
                        next.push(b);
                    }
                    None => {
                        mutate(&mut rng, &mut a, p.p_mutate);
                        next.push(a);
                    }
                }
            }
            pop = next;
            fit = eval.batch(&pop)?;
            history.push(stats(g, &fit));
            report(g + 1, &eval);
        }
        let (population, final_best) = final_population(problem, &pop, fit)?;
        let best = scored_best(problem, eval.best())?;
        Ok(SearchOutcome {
            search: "ga",
            best,
            final_best,
            evaluations: eval.evaluations(),
            history,
            population,
            front: Vec::new(),
        })
    }
}
