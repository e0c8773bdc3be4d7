//! NSGA-II (Deb et al. 2002) over assembly strings: the multi-objective GA that
//! Chapter 8 proposes, with a vector-valued objective in place of the single ACEF.
//!
//! Objectives are maximised. Each is Φ times a statistic of one TEC over the task
//! points — [`Objective::Worst`] is the ACEF of that TEC (6.1, 6.5), and
//! [`Objective::Mean`] its average over the points; a configuration that misses a
//! point (or has Φ = 0, or a string with no AIM) scores 0 on every objective. The
//! default pair is the worst manipulability (Ψ) and the mean conditioning index.
//!
//! Per generation: binary tournaments on (front rank, crowding distance), the
//! thesis' crossover and mutation (6.5.2), then the best `population` of parents ∪
//! offspring by fast non-dominated sorting and crowding distance.

use super::ga::{mate, random_string};
use super::{
    check_operators, final_population, pick_best, scored_best, stats, stream, Evaluator,
    GenerationStats, Observer, Progress, Search, SearchOutcome,
};
use crate::error::TaskError;
use crate::space::{Configuration, Problem};
use crate::task::Criterion;
use modrob_kinematics::sample;

/// One objective of NSGA-II (maximised).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case", tag = "of", content = "criterion")]
pub enum Objective {
    /// `Φ · min_i μ_i` of the criterion: the ACEF (6.5) of that TEC.
    Worst(Criterion),
    /// `Φ · mean_i μ_i` of the criterion.
    Mean(Criterion),
}

impl Objective {
    /// `worst-NAME` or `mean-NAME` with a criterion name of [`Criterion::parse`].
    pub fn parse(s: &str) -> Result<Self, TaskError> {
        if let Some(c) = s.strip_prefix("worst-") {
            return Ok(Objective::Worst(Criterion::parse(c)?));
        }
        if let Some(c) = s.strip_prefix("mean-") {
            return Ok(Objective::Mean(Criterion::parse(c)?));
        }
        Err(TaskError::Criterion(format!(
            "objective `{s}`: expected worst-CRITERION or mean-CRITERION"
        )))
    }
}

/// NSGA-II parameters.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Nsga2Params {
    /// Strings per generation.
    pub population: usize,
    /// Generations after the initial one.
    pub generations: usize,
    /// Crossover probability of a mating pair.
    pub p_cross: f64,
    /// Bit-flip probability.
    pub p_mutate: f64,
    /// The objectives (at least one).
    pub objectives: Vec<Objective>,
    /// The seed of every random choice.
    pub seed: u64,
}

impl Default for Nsga2Params {
    fn default() -> Self {
        Nsga2Params {
            population: 12,
            generations: 10,
            p_cross: 0.9,
            p_mutate: 0.1,
            objectives: vec![
                Objective::Worst(Criterion::Manipulability),
                Objective::Mean(Criterion::ConditioningIndex),
            ],
            seed: 0,
        }
    }
}

impl Nsga2Params {
    /// Refuses an empty population or objective list and probabilities outside [0, 1].
    pub fn validate(&self) -> Result<(), TaskError> {
        if self.objectives.is_empty() {
            return Err(TaskError::Parameter {
                name: "objectives",
                value: "[]".into(),
                expected: "at least one objective",
            });
        }
        check_operators(self.population, self.p_cross, self.p_mutate)
    }
}

/// NSGA-II.
#[derive(Clone, Debug, PartialEq)]
pub struct Nsga2(pub Nsga2Params);

/// Ψ and the objective vector of one configuration.
fn objectives(
    problem: &Problem,
    c: &Configuration,
    objs: &[Objective],
) -> Result<(f64, Vec<f64>), TaskError> {
    let e = problem.acef().evaluate(&problem.aim(c)?)?;
    if e.phi == 0 || !e.points.iter().all(|p| p.reached()) || e.points.is_empty() {
        return Ok((e.psi, vec![0.0; objs.len()]));
    }
    let values = |k: Criterion| -> Vec<f64> {
        e.points
            .iter()
            .map(|p| p.measures.map_or(0.0, |m| k.of(&m)))
            .collect()
    };
    let v = objs
        .iter()
        .map(|o| match *o {
            Objective::Worst(k) => values(k).into_iter().fold(f64::INFINITY, f64::min),
            Objective::Mean(k) => {
                let v = values(k);
                v.iter().sum::<f64>() / v.len() as f64
            }
        })
        .collect();
    Ok((e.psi, v))
}

/// Whether `a` dominates `b` (maximisation).
pub fn dominates(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(x, y)| x >= y) && a.iter().zip(b).any(|(x, y)| x > y)
}

/// Fast non-dominated sorting: the fronts as index lists, best first.
fn fronts(v: &[Vec<f64>]) -> Vec<Vec<usize>> {
    let n = v.len();
    let mut dominated_by = vec![0usize; n];
    let mut dominates_list = vec![Vec::new(); n];
    for i in 0..n {
        for j in 0..n {
            if i != j && dominates(&v[i], &v[j]) {
                dominates_list[i].push(j);
            } else if i != j && dominates(&v[j], &v[i]) {
                dominated_by[i] += 1;
            }
        }
    }
    let mut out = Vec::new();
    let mut current: Vec<usize> = (0..n).filter(|&i| dominated_by[i] == 0).collect();
    while !current.is_empty() {
        let mut next = Vec::new();
        for &i in &current {
            for &j in &dominates_list[i] {
                dominated_by[j] -= 1;
                if dominated_by[j] == 0 {
                    next.push(j);
                }
            }
        }
        next.sort_unstable();
        out.push(current);
        current = next;
    }
    out
}

/// Crowding distance of each member of `front` (indices into `v`).
// `k` indexes the objective inside each vector, not `v` itself.
#[allow(clippy::needless_range_loop)]
fn crowding(v: &[Vec<f64>], front: &[usize]) -> Vec<f64> {
    let m = v.first().map_or(0, Vec::len);
    let mut d = vec![0.0; front.len()];
    for k in 0..m {
        let mut order: Vec<usize> = (0..front.len()).collect();
        order.sort_by(|&a, &b| v[front[a]][k].total_cmp(&v[front[b]][k]).then(a.cmp(&b)));
        let (lo, hi) = (v[front[order[0]]][k], v[front[order[order.len() - 1]]][k]);
        d[order[0]] = f64::INFINITY;
        d[order[order.len() - 1]] = f64::INFINITY;
        if hi > lo {
            for w in order.windows(3) {
                d[w[1]] += (v[front[w[2]]][k] - v[front[w[0]]][k]) / (hi - lo);
            }
        }
    }
    d
}

/// Ranks and crowding of a population, for tournaments and truncation.
fn rank_and_crowding(v: &[Vec<f64>]) -> (Vec<usize>, Vec<f64>, Vec<Vec<usize>>) {
    let fr = fronts(v);
    let mut rank = vec![0usize; v.len()];
    let mut crowd = vec![0.0; v.len()];
    for (r, f) in fr.iter().enumerate() {
        let d = crowding(v, f);
        for (k, &i) in f.iter().enumerate() {
            rank[i] = r;
            crowd[i] = d[k];
        }
    }
    (rank, crowd, fr)
}

impl Search for Nsga2 {
    fn name(&self) -> &'static str {
        "nsga2"
    }

    fn run_observed(
        &self,
        problem: &Problem,
        observer: &dyn Observer,
    ) -> Result<SearchOutcome, TaskError> {
        let p = &self.0;
        p.validate()?;
        let report = |done: usize, memo: &Evaluator<(f64, Vec<f64>)>| {
            observer.progress(Progress {
                done: done as u64,
                total: p.generations as u64 + 1,
                unit: "generations",
                best: memo.values().map(|(_, v)| v.0).fold(0.0, f64::max),
                evaluations: memo.evaluations(),
            })
        };
        let len = problem.string_length();
        let zero = (0.0, vec![0.0; p.objectives.len()]);
        let mut memo = Evaluator::new(problem, zero, move |c| {
            objectives(problem, c, &p.objectives)
        });
        let mut rng0 = stream(p.seed, 1u64 << 32);
        let mut pop: Vec<Vec<bool>> = (0..p.population)
            .map(|_| random_string(&mut rng0, len))
            .collect();
        let mut val = memo.batch(&pop)?;
        let mut history: Vec<GenerationStats> =
            vec![stats(0, &val.iter().map(|x| x.0).collect::<Vec<_>>())];
        report(1, &memo);
        for g in 1..=p.generations {
            let mut rng = stream(p.seed, g as u64);
            let objs: Vec<Vec<f64>> = val.iter().map(|x| x.1.clone()).collect();
            let (rank, crowd, _) = rank_and_crowding(&objs);
            let better = |a: usize, b: usize| -> usize {
                if rank[a] != rank[b] {
                    if rank[a] < rank[b] {
                        a
                    } else {
                        b
                    }
                } else if crowd[a] != crowd[b] {
                    if crowd[a] > crowd[b] {
                        a
                    } else {
                        b
                    }
                } else {
                    a.min(b)
                }
            };
            let mut offspring = Vec::with_capacity(p.population + 1);
            while offspring.len() < p.population {
                let n = pop.len();
                let pick = |rng: &mut rand_chacha::ChaCha8Rng| {
                    better(sample::below(rng, n), sample::below(rng, n))
                };
                let (i, j) = (pick(&mut rng), pick(&mut rng));
                let (mut a, mut b) = (pop[i].clone(), pop[j].clone());
                mate(&mut rng, &mut a, &mut b, p.p_cross, p.p_mutate);
                offspring.push(a);
                offspring.push(b);
            }
            offspring.truncate(p.population);
            let off_val = memo.batch(&offspring)?;
            let mut all = pop;
            all.extend(offspring);
            let mut all_val = val;
            all_val.extend(off_val);
            let objs: Vec<Vec<f64>> = all_val.iter().map(|x| x.1.clone()).collect();
            let (_, crowd, fr) = rank_and_crowding(&objs);
            let mut keep: Vec<usize> = Vec::with_capacity(p.population);
            for f in fr {
                if keep.len() + f.len() <= p.population {
                    keep.extend(f);
                } else {
                    let mut f = f;
                    f.sort_by(|&a, &b| crowd[b].total_cmp(&crowd[a]).then(a.cmp(&b)));
                    f.truncate(p.population - keep.len());
                    keep.extend(f);
                    break;
                }
            }
            pop = keep.iter().map(|&i| all[i].clone()).collect();
            val = keep.iter().map(|&i| all_val[i].clone()).collect();
            history.push(stats(g, &val.iter().map(|x| x.0).collect::<Vec<_>>()));
            report(g + 1, &memo);
        }
        // The non-dominated set of everything evaluated (distinct configurations).
        let mut seen: Vec<(Configuration, (f64, Vec<f64>))> =
            memo.values().map(|(c, v)| (c.clone(), v.clone())).collect();
        seen.sort_by(|a, b| a.0.cmp(&b.0));
        let objs: Vec<Vec<f64>> = seen.iter().map(|x| x.1 .1.clone()).collect();
        let front: Vec<(Configuration, Vec<f64>)> = fronts(&objs)
            .first()
            .map(|f| {
                f.iter()
                    .map(|&i| (seen[i].0.clone(), seen[i].1 .1.clone()))
                    .collect()
            })
            .unwrap_or_default();
        let best = scored_best(
            problem,
            pick_best(seen.iter().map(|(c, (psi, _))| (c, *psi))),
        )?;
        let (population, final_best) = final_population(problem, &pop, val.iter().map(|v| v.0))?;
        Ok(SearchOutcome {
            search: "nsga2",
            best,
            final_best,
            evaluations: memo.evaluations(),
            history,
            population,
            front,
        })
    }
}
