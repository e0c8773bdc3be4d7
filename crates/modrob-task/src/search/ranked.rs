//! The configurations a search kept, ranked: what a gallery of its results shows.

use super::{exhaustive_all, SearchOutcome};
use crate::error::TaskError;
use crate::space::{Configuration, Problem};

impl SearchOutcome {
    /// Every configuration the search kept, each once with its Ψ (eq. 6.5), best
    /// first (ties by the least configuration): its best, a GA's final best, its
    /// final population and its non-dominated set (whose Ψ are evaluated on
    /// `problem`); for an exhaustive search every configuration of the space (all
    /// evaluated again on `problem`).
    pub fn ranked(&self, problem: &Problem) -> Result<Vec<(Configuration, f64)>, TaskError> {
        let mut found: Vec<(Configuration, f64)> = Vec::new();
        fn push(found: &mut Vec<(Configuration, f64)>, c: &Configuration, v: f64) {
            if !found.iter().any(|(x, _)| x == c) {
                found.push((c.clone(), v));
            }
        }
        if self.search == "exhaustive" {
            for (c, v) in exhaustive_all(problem)? {
                push(&mut found, &c, v);
            }
        }
        for s in [&self.best, &self.final_best].into_iter().flatten() {
            push(&mut found, &s.configuration, s.fitness);
        }
        for m in &self.population {
            if let Some(c) = &m.configuration {
                push(&mut found, c, m.fitness);
            }
        }
        for (c, _) in &self.front {
            if !found.iter().any(|(x, _)| x == c) {
                let v = problem.fitness(c)?;
                push(&mut found, c, v);
            }
        }
        found.sort_by(|a, b| b.1.total_cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
        Ok(found)
    }
}
