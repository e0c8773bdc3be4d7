//! DOF escalation (6.3.1): "when all of the candidate assembly configurations for
//! a given number of DOFs fail to satisfy the task specifications, the number of
//! DOFs is increased by one and the enumeration procedure is started again", until
//! every task point is within reach.

use crate::acef::Acef;
use crate::error::TaskError;
use crate::search::{Observer, Scored, Search, SearchOutcome};
use crate::space::{Problem, Structure};

/// One round of the escalation.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct EscalationStep {
    /// DOF of this round.
    pub dof: usize,
    /// The search's best configuration (Ψ = 0 when no configuration reaches every point).
    pub best: Option<Scored>,
    /// ACEF evaluations of this round.
    pub evaluations: u64,
}

/// The rounds of an escalation; the last is the answer when `solved`.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Escalation {
    /// Every round, in increasing DOF.
    pub steps: Vec<EscalationStep>,
    /// Whether the last round found Ψ > 0.
    pub solved: bool,
}

/// `structure` with one more joint (the type of its last joint) and one more link
/// (the type of its last link): the next round of 6.3.1.
pub fn add_module(structure: &Structure) -> Result<Structure, TaskError> {
    let mut s = structure.clone();
    let joint = s
        .inventory
        .joints
        .last()
        .cloned()
        .ok_or_else(|| TaskError::Structure("no joint to repeat when adding a DOF".into()))?;
    let link = s
        .inventory
        .links
        .last()
        .cloned()
        .ok_or_else(|| TaskError::Structure("no link to repeat when adding a DOF".into()))?;
    s.inventory.joints.push(joint);
    s.inventory.links.push(link);
    s.dof = None;
    Ok(s)
}

/// Section 6.3.1: runs `search` on `structure`, and while its best Ψ is 0 adds a
/// joint and a link ([`add_module`]) and searches again, up to `max_dof` DOFs.
/// `acef` makes the ACEF of each round (it is moved into that round's problem).
pub fn escalate<'c>(
    acef: impl Fn() -> Result<Acef<'c>, TaskError>,
    structure: &Structure,
    max_dof: usize,
    search: &dyn Search,
) -> Result<Escalation, TaskError> {
    escalate_observed(
        acef,
        structure,
        max_dof,
        search,
        &crate::search::Quiet,
        |_| {},
    )
}

/// [`escalate`] reporting each round's search progress to `observer` and calling
/// `round` with each round's DOF before its search starts.
pub fn escalate_observed<'c>(
    acef: impl Fn() -> Result<Acef<'c>, TaskError>,
    structure: &Structure,
    max_dof: usize,
    search: &dyn Search,
    observer: &dyn Observer,
    round: impl Fn(usize),
) -> Result<Escalation, TaskError> {
    let mut s = structure.clone();
    let mut steps = Vec::new();
    loop {
        let a = acef()?;
        let dof: usize = s
            .inventory
            .joints
            .iter()
            .map(|j| a.catalog().joint(j).map(|t| t.kind.dof()).unwrap_or(1))
            .sum();
        round(dof);
        let problem = Problem::new(a, &s)?;
        let out = search.run_observed(&problem, observer)?;
        let solved = out.best.as_ref().is_some_and(|b| b.fitness > 0.0);
        steps.push(EscalationStep {
            dof,
            best: out.best,
            evaluations: out.evaluations,
        });
        if solved || dof >= max_dof {
            return Ok(Escalation { steps, solved });
        }
        s = add_module(&s)?;
    }
}

/// The answer of a search and, when it found no configuration with Ψ > 0, of the
/// escalation that followed it ([`Tally::of`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Tally {
    /// The best configuration: the escalation's last round's when that round found
    /// Ψ > 0, else the search's own best.
    pub best: Option<Scored>,
    /// ACEF evaluations of the search and of every escalation round after the
    /// first (which repeats the search at the starting DOF).
    pub evaluations: u64,
}

impl Tally {
    /// Tallies `outcome` (the search at the starting DOF) and the `escalation` run
    /// after it, if any.
    pub fn of(outcome: &SearchOutcome, escalation: Option<&Escalation>) -> Tally {
        match escalation.and_then(|e| e.steps.last()) {
            Some(step) if step.best.as_ref().is_some_and(|b| b.fitness > 0.0) => Tally {
                best: step.best.clone(),
                evaluations: outcome.evaluations
                    + escalation.map_or(0, |e| e.steps.iter().skip(1).map(|s| s.evaluations).sum()),
            },
            _ => Tally {
                best: outcome.best.clone(),
                evaluations: outcome.evaluations,
            },
        }
    }
}
