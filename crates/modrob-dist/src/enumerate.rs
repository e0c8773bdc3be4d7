//! RobotEnumerate (thesis 4.3) counted and listed with a predicate, sharded by
//! block: the blocks of [`Enumeration::blocks`] are the ranked units, each worker
//! visits the tuples of its blocks with [`Enumeration::for_each_tuple_in_block`]
//! (RobotEnumerate's own listing), and the per-block tallies are reduced on worker 0
//! in block order: counts, counts per specialised tree, and the first matching
//! configurations in enumeration order.

use crate::cluster::Cluster;
use crate::error::DistError;
use crate::shard::{run, Job, Plan, RangeItem, Share};
use modrob_aim::enumerate::{EnumerateError, Enumeration, TupleBlock};
use serde::{Deserialize, Serialize};
use std::ops::Range;
use std::sync::Arc;

/// Builds the enumeration a worker visits.
pub trait MakeEnumeration:
    Fn() -> Result<Enumeration<'static>, EnumerateError> + Send + Sync + 'static
{
}
impl<F: Fn() -> Result<Enumeration<'static>, EnumerateError> + Send + Sync + 'static>
    MakeEnumeration for F
{
}

/// Whether a configuration (specialised tree index, pattern index per link) is
/// counted and listed.
pub trait Predicate: Fn(&Enumeration, usize, &[usize]) -> bool + Send + Sync + 'static {}
impl<F: Fn(&Enumeration, usize, &[usize]) -> bool + Send + Sync + 'static> Predicate for F {}

/// One block's tally.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct BlockTally {
    /// The block's specialised tree.
    pub tree: usize,
    /// Distinct configurations in the block.
    pub tuples: u64,
    /// Those the predicate accepts.
    pub matched: u64,
    /// The first accepted ones (at most the listing limit): their index in the block
    /// and their tuple.
    pub listed: Vec<(u64, Vec<usize>)>,
}

/// A configuration listed by [`enumerate`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Listed {
    /// Its rank in RobotEnumerate's order (that of `Enumeration::for_each_tuple`).
    pub rank: u64,
    /// Specialised tree.
    pub tree: usize,
    /// Pattern index per link.
    pub tuple: Vec<usize>,
}

/// What [`enumerate`] returns on process 0.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Tally {
    /// Distinct configurations in all (RobotEnumerate's count).
    pub tuples: u64,
    /// Those the predicate accepts.
    pub matched: u64,
    /// Accepted configurations per specialised tree (index = tree).
    pub matched_by_tree: Vec<u64>,
    /// The first accepted configurations in enumeration order (at most the limit).
    pub listed: Vec<Listed>,
}

struct EnumerationJob<M, P> {
    make: M,
    predicate: P,
    limit: usize,
    run: String,
}

struct State {
    enumeration: Enumeration<'static>,
    blocks: Vec<TupleBlock>,
}

impl<M: MakeEnumeration, P: Predicate> Job for EnumerationJob<M, P> {
    type State = State;
    type Unit = BlockTally;
    type Item = Vec<BlockTally>;

    fn describe(&self) -> String {
        self.run.clone()
    }

    fn open(&self) -> Result<State, String> {
        let enumeration = (self.make)().map_err(|e| e.to_string())?;
        let blocks = enumeration.blocks();
        Ok(State {
            enumeration,
            blocks,
        })
    }

    fn units(&self, state: &State) -> u64 {
        state.blocks.len() as u64
    }

    fn select(&self, _: &mut State, _: &[Range<u64>]) -> Result<(), String> {
        Ok(())
    }

    fn evaluate(&self, state: &mut State, rank: u64) -> Result<BlockTally, String> {
        let block = usize::try_from(rank)
            .ok()
            .and_then(|b| state.blocks.get(b))
            .ok_or_else(|| format!("block {rank} is not in the space"))?;
        let mut tally = BlockTally {
            tree: block.tree,
            tuples: 0,
            matched: 0,
            listed: Vec::new(),
        };
        let e = &state.enumeration;
        e.for_each_tuple_in_block(block, |k, t| {
            if (self.predicate)(e, k, t) {
                if tally.listed.len() < self.limit {
                    tally.listed.push((tally.tuples, t.to_vec()));
                }
                tally.matched += 1;
            }
            tally.tuples += 1;
        });
        Ok(tally)
    }

    fn summarise(&self, _: &mut State, units: Vec<BlockTally>) -> Vec<BlockTally> {
        units
    }
}

impl RangeItem for Vec<BlockTally> {
    fn units(&self) -> u64 {
        self.len() as u64
    }
}

/// Counts the configurations of the enumeration `make` builds that `predicate`
/// accepts, and lists the first `limit` of them, on `cluster`, cut by `plan` into
/// ranges of blocks. `run` names the run in the resume file; `progress` sees, on
/// worker 0, the blocks done by all workers together. Returns the tally on process
/// 0 and `None` on the others.
pub fn enumerate(
    cluster: &Cluster,
    make: impl MakeEnumeration,
    predicate: impl Predicate,
    limit: usize,
    run_name: &str,
    plan: &Plan,
    progress: Arc<dyn Fn(Share) + Send + Sync>,
) -> Result<Option<Tally>, DistError> {
    let job = EnumerationJob {
        make,
        predicate,
        limit,
        run: run_name.to_string(),
    };
    let on_range = move |share: Share, _: Option<&Vec<BlockTally>>| progress(share);
    let Some(blocks) = run(cluster, job, plan, Arc::new(on_range))? else {
        return Ok(None);
    };
    let mut tally = Tally {
        tuples: 0,
        matched: 0,
        matched_by_tree: Vec::new(),
        listed: Vec::new(),
    };
    for b in blocks.into_iter().flatten() {
        if tally.matched_by_tree.len() <= b.tree {
            tally.matched_by_tree.resize(b.tree + 1, 0);
        }
        tally.matched_by_tree[b.tree] += b.matched;
        for (i, t) in b.listed {
            if tally.listed.len() < limit {
                tally.listed.push(Listed {
                    rank: tally.tuples + i,
                    tree: b.tree,
                    tuple: t,
                });
            }
        }
        tally.tuples += b.tuples;
        tally.matched += b.matched;
    }
    Ok(Some(tally))
}
