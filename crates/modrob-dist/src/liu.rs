//! Liu's serial rules over a module database (`modrob_aim::liu`, Timor's
//! `Science2019` iterator) listed and counted, sharded by block: the blocks of
//! [`LiuSpace::blocks`] (an augmented base, an augmented end-effector and the joint
//! modules between them) are the ranked units, each worker lists the assemblies of
//! its blocks with [`LiuSpace::for_each_in_block`] (the one-process listing's own
//! loop) and, when asked, renders each as its CoBRA assembly JSON line; worker 0
//! puts the blocks back in order, so the count and the lines are those of one
//! process.

use crate::cluster::Cluster;
use crate::error::DistError;
use crate::shard::{run, Job, Plan, RangeItem, Share};
use modrob_aim::liu::{LiuBlock, LiuSpace};
use serde::{Deserialize, Serialize};
use std::ops::Range;
use std::sync::Arc;

/// Builds the space a worker lists.
pub trait MakeLiuSpace: Fn() -> Result<LiuSpace<'static>, String> + Send + Sync + 'static {}
impl<F: Fn() -> Result<LiuSpace<'static>, String> + Send + Sync + 'static> MakeLiuSpace for F {}

/// One block's listing: its number of assemblies and, when lines are asked for,
/// each assembly's CoBRA JSON line (at most the run's limit over the block).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LiuBlockTally {
    /// Assemblies in the block.
    pub assemblies: u64,
    /// Their CoBRA assembly JSON lines, in Timor's order (empty unless listed).
    pub lines: Vec<String>,
}

impl RangeItem for Vec<LiuBlockTally> {
    fn units(&self) -> u64 {
        self.len() as u64
    }
}

/// What [`liu`] returns on process 0.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LiuTally {
    /// Assemblies in all (`len(Science2019(…))`, counted by listing).
    pub assemblies: u128,
    /// The first `limit` assemblies' CoBRA JSON lines, in Timor's order.
    pub lines: Vec<String>,
}

struct LiuJob<M> {
    make: M,
    limit: usize,
    run: String,
}

struct State {
    space: LiuSpace<'static>,
    blocks: Vec<LiuBlock>,
}

impl<M: MakeLiuSpace> Job for LiuJob<M> {
    type State = State;
    type Unit = LiuBlockTally;
    type Item = Vec<LiuBlockTally>;

    fn describe(&self) -> String {
        self.run.clone()
    }

    fn open(&self) -> Result<State, String> {
        let space = (self.make)()?;
        let blocks = space.blocks();
        Ok(State { space, blocks })
    }

    fn units(&self, state: &State) -> u64 {
        state.blocks.len() as u64
    }

    fn select(&self, _: &mut State, _: &[Range<u64>]) -> Result<(), String> {
        Ok(())
    }

    fn evaluate(&self, state: &mut State, rank: u64) -> Result<LiuBlockTally, String> {
        let block = usize::try_from(rank)
            .ok()
            .and_then(|b| state.blocks.get(b))
            .ok_or_else(|| format!("block {rank} is not in the space"))?;
        let db = state.space.db();
        let mut tally = LiuBlockTally {
            assemblies: 0,
            lines: Vec::new(),
        };
        let mut failure = None;
        let complete = state.space.for_each_in_block(block, |chain| {
            if tally.lines.len() < self.limit {
                let ids: Vec<&str> = chain.iter().map(|&i| db.modules[i].id()).collect();
                match modrob_aim::cobra::Assembly::serial(db, &ids) {
                    Ok(a) => tally.lines.push(a.to_json().to_string()),
                    Err(e) => {
                        failure = Some(format!("assembly {}: {e}", ids.join(" ")));
                        return false;
                    }
                }
            }
            tally.assemblies += 1;
            true
        });
        match failure {
            Some(e) => Err(e),
            None if !complete => Err(format!("block {rank} does not fit the space")),
            None => Ok(tally),
        }
    }

    fn summarise(&self, _: &mut State, units: Vec<LiuBlockTally>) -> Vec<LiuBlockTally> {
        units
    }
}

/// Lists the assemblies of the space `make` builds on `cluster`, cut by `plan` into
/// ranges of blocks: their number and the CoBRA JSON lines of the first `limit`
/// (0: count only), as [`LiuSpace::for_each`] lists them on one process. `run` names
/// the run in the resume file; `progress` sees, on worker 0, the blocks done by all
/// workers together. Returns the tally on process 0 and `None` on the others.
pub fn liu(
    cluster: &Cluster,
    make: impl MakeLiuSpace,
    limit: usize,
    run_name: &str,
    plan: &Plan,
    progress: Arc<dyn Fn(Share) + Send + Sync>,
) -> Result<Option<LiuTally>, DistError> {
    let job = LiuJob {
        make,
        limit,
        run: run_name.to_string(),
    };
    let on_range = move |share: Share, _: Option<&Vec<LiuBlockTally>>| progress(share);
    let Some(ranges) = run(cluster, job, plan, Arc::new(on_range))? else {
        return Ok(None);
    };
    let mut tally = LiuTally {
        assemblies: 0,
        lines: Vec::new(),
    };
    for b in ranges.into_iter().flatten() {
        tally.assemblies += u128::from(b.assemblies);
        let room = limit - tally.lines.len();
        tally.lines.extend(b.lines.into_iter().take(room));
    }
    Ok(Some(tally))
}
