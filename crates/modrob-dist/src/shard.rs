//! The one dataflow every sharded run is: a space of `units` ranked units (the
//! exhaustive search's configurations, the enumeration's blocks) cut into ranges of
//! `range` consecutive ranks, range `r` evaluated by worker `r mod peers`, every
//! range's results exchanged to worker 0, which puts them back in rank order.
//!
//! ```text
//!  worker 0: resume ranges ──► broadcast ──► every worker: skip those ranges
//!  worker w: its ranges ──► evaluate unit by unit ──► exchange(→ 0) ──► worker 0:
//!            collect by range, append to the resume file, report progress
//! ```
//!
//! Workers step the dataflow after every unit, so a process that stops is noticed
//! within one unit's evaluation (see [`crate::cluster::execute`]).

use crate::cluster::{execute, Cluster};
use crate::error::DistError;
use crate::resume::{Completed, ResumeLog, ResumeState};
use crate::tolerance::{MAX_RANGE, PARK};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::collections::{BTreeMap, BTreeSet};
use std::ops::Range;
use std::path::PathBuf;
use std::rc::Rc;
use std::sync::Arc;
use timely::dataflow::operators::vec::Broadcast;
use timely::dataflow::operators::{Exchange, Input, Inspect, Probe};
use timely::dataflow::{InputHandleVec, ProbeHandle};

/// What one range yields: sent to worker 0 and written to the resume file.
pub trait RangeItem: Serialize + DeserializeOwned + Clone + Send + 'static {
    /// How many units it stands for (checked against the range's length).
    fn units(&self) -> u64;
}

/// Work that is sharded by rank: each worker opens its own state, learns the size of
/// the space, evaluates the units of its ranges one at a time and sums each range up
/// into the one item it sends.
pub trait Job: Send + Sync + 'static {
    /// A worker's own state (its `Problem`, its `Enumeration`).
    type State;
    /// What one unit yields, kept on the worker until its range is summed up.
    type Unit;
    /// What one range yields (its units' summary).
    type Item: RangeItem;
    /// A description of the run, checked against the resume file (that the
    /// processes run the same task is checked by the cluster's fingerprint in the
    /// roll call, see [`crate::cluster`]).
    fn describe(&self) -> String;
    /// Opens a worker's state.
    fn open(&self) -> Result<Self::State, String>;
    /// The number of units (ranks `0..units`).
    fn units(&self, state: &Self::State) -> u64;
    /// Tells the state which ranks it will be asked to evaluate (in increasing
    /// order), before the first [`Job::evaluate`].
    fn select(&self, state: &mut Self::State, ranks: &[Range<u64>]) -> Result<(), String>;
    /// Evaluates unit `rank`.
    fn evaluate(&self, state: &mut Self::State, rank: u64) -> Result<Self::Unit, String>;
    /// Sums up the units of one range (in rank order) into the item sent to worker 0.
    fn summarise(&self, state: &mut Self::State, units: Vec<Self::Unit>) -> Self::Item;
}

/// How a sharded run is cut and where process 0 keeps its completed ranges.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Plan {
    /// Units per range (at least 1, at most [`MAX_RANGE`]).
    pub range: u64,
    /// Process 0's resume file: read at the start (its completed ranges are not
    /// evaluated again) and appended to as ranges complete. Ignored on other
    /// processes.
    pub resume: Option<PathBuf>,
}

/// Progress as worker 0 sees it: units done (by every worker, and read from the
/// resume file) of the total.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Share {
    /// Units done.
    pub done: u64,
    /// Units in all.
    pub total: u64,
}

/// What worker 0 calls as a range completes: the share done and that range's item
/// (`None` for the call at the start, after the resume file's ranges).
pub type OnRange<I> = Arc<dyn Fn(Share, Option<&I>) + Send + Sync>;

/// One range's results on their way to worker 0.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct RangeResult<I> {
    range: u64,
    item: Result<I, String>,
}

/// What worker 0 holds at the end: every range's item in rank order.
struct Collector<I> {
    range: u64,
    total: u64,
    ranges: BTreeMap<u64, I>,
    done: u64,
    error: Option<(u64, String)>,
    log: Option<ResumeLog>,
}

/// Runs `job` on `cluster`, cut by `plan`; `progress` is called on worker 0 whenever
/// a range completes, with that range's item (and at the start with each range read
/// from the resume file and then with `None`, all with the share of those ranges). Returns every range's
/// item in rank order on process 0 and `None` on the others.
pub fn run<J: Job>(
    cluster: &Cluster,
    job: J,
    plan: &Plan,
    progress: OnRange<J::Item>,
) -> Result<Option<Vec<J::Item>>, DistError> {
    if plan.range == 0 || plan.range > MAX_RANGE {
        return Err(DistError::Parameter {
            name: "--range",
            value: plan.range.to_string(),
            expected: format!("from 1 to {MAX_RANGE} units per range"),
        });
    }
    let description = job.describe();
    // The state is opened once here first, so that a task that cannot be set up, or
    // a resume file that does not fit the space, is refused on this process before
    // it connects to the others.
    let units = job.units(&job.open().map_err(DistError::Work)?);
    let resume: Option<(ResumeLog, Completed<J::Item>)> = match (&plan.resume, cluster.process) {
        (Some(path), 0) => Some(ResumeState::open(path, &description, plan.range)?.start(units)?),
        _ => None,
    };
    let resume = Arc::new(std::sync::Mutex::new(resume));
    let job = Arc::new(job);
    let range = plan.range;
    let results = execute(cluster, move |worker| {
        let index = worker.index();
        let peers = worker.peers();
        // Worker 0 takes the resume file's completed ranges (there is one worker 0).
        let resumed: Option<(ResumeLog, Completed<J::Item>)> = if index == 0 {
            resume.lock().map_err(|e| e.to_string())?.take()
        } else {
            None
        };
        let collector: Rc<RefCell<Collector<J::Item>>> = Rc::new(RefCell::new(Collector {
            range,
            total: 0,
            ranges: BTreeMap::new(),
            done: 0,
            error: None,
            log: None,
        }));
        let mut completed_in: InputHandleVec<u64, u64> = InputHandleVec::new();
        let mut results_in: InputHandleVec<u64, RangeResult<J::Item>> = InputHandleVec::new();
        let skip: Rc<RefCell<BTreeSet<u64>>> = Rc::new(RefCell::new(BTreeSet::new()));
        let skip_probe = ProbeHandle::new();
        let results_probe = ProbeHandle::new();
        {
            let skip = Rc::clone(&skip);
            let collector = Rc::clone(&collector);
            let progress = Arc::clone(&progress);
            worker.dataflow::<u64, _, _>(|scope| {
                scope
                    .input_from(&mut completed_in)
                    .broadcast()
                    .inspect(move |r: &u64| {
                        skip.borrow_mut().insert(*r);
                    })
                    .probe_with(&skip_probe);
                scope
                    .input_from(&mut results_in)
                    .container::<Vec<_>>()
                    .exchange(|_| 0)
                    .inspect(move |r: &RangeResult<J::Item>| {
                        let mut c = collector.borrow_mut();
                        c.take(r.clone());
                        if let Ok(item) = &r.item {
                            progress(
                                Share {
                                    done: c.done,
                                    total: c.total,
                                },
                                Some(item),
                            );
                        }
                    })
                    .probe_with(&results_probe);
            });
        }
        // Every worker opens its state after the dataflow is built, so that a worker
        // that cannot open reports it through the dataflow rather than leaving the
        // others waiting for it.
        let opened = job.open();
        let units = opened.as_ref().map_or(0, |s| job.units(s));
        let ranges = units.div_ceil(range);
        let span = |r: u64| r * range..((r + 1) * range).min(units);
        collector.borrow_mut().total = units;
        if let Some((log, done)) = resumed {
            let mut c = collector.borrow_mut();
            c.done += done.iter().map(|(_, item)| item.units()).sum::<u64>();
            let share = Share {
                done: c.done,
                total: c.total,
            };
            // Every resumed range is reported with the share of them all.
            for (r, item) in done {
                completed_in.send(r);
                progress(share, Some(&item));
                c.ranges.insert(r, item);
            }
            c.log = Some(log);
            progress(share, None);
        }
        completed_in.close();
        while !skip_probe.done() {
            worker.step_or_park(Some(PARK));
        }
        let skip = skip.borrow().clone();
        let mine: Vec<u64> = (0..ranges)
            .filter(|&r| r % peers as u64 == index as u64 && !skip.contains(&r))
            .collect();
        let spans: Vec<Range<u64>> = mine.iter().map(|&r| span(r)).collect();
        let mut state = match opened {
            Ok(state) => Some(state),
            Err(e) => {
                // Range 0 stands for the whole space in the error.
                results_in.send(RangeResult {
                    range: 0,
                    item: Err(e),
                });
                None
            }
        };
        let selected = match &mut state {
            Some(st) => job.select(st, &spans),
            None => Err(String::new()),
        };
        if let (Some(st), Ok(())) = (&mut state, &selected) {
            for (&r, s) in mine.iter().zip(&spans) {
                let units: Result<Vec<J::Unit>, String> = s
                    .clone()
                    .map(|rank| {
                        let unit = job.evaluate(st, rank);
                        worker.step();
                        unit
                    })
                    .collect();
                let failed = units.is_err();
                let item = units.map(|u| job.summarise(st, u));
                results_in.send(RangeResult { range: r, item });
                worker.step();
                if failed {
                    break;
                }
            }
        } else if let (Some(_), Err(e)) = (&state, selected) {
            results_in.send(RangeResult {
                range: 0,
                item: Err(e),
            });
        }
        results_in.close();
        while !results_probe.done() {
            worker.step_or_park(Some(PARK));
        }
        if index != 0 {
            return Ok(None);
        }
        let c = Rc::try_unwrap(collector)
            .map_err(|_| "the collector is still in use".to_string())?
            .into_inner();
        c.finish(ranges).map(Some)
    })?;
    let mut out = None;
    for r in results {
        match r {
            Ok(Some(items)) => out = Some(items),
            Ok(None) => {}
            Err(e) => return Err(DistError::Work(e)),
        }
    }
    Ok(out)
}

impl<I: RangeItem> Collector<I> {
    /// Takes one range's result (the first error, by range, is kept).
    fn take(&mut self, r: RangeResult<I>) {
        let span = r.range * self.range..((r.range + 1) * self.range).min(self.total);
        match r.item {
            Ok(item) if item.units() == span.end - span.start => {
                if let Some(log) = &mut self.log {
                    if let Err(e) = log.append(r.range, &item) {
                        self.fail(r.range, e.to_string());
                    }
                }
                self.done += item.units();
                self.ranges.insert(r.range, item);
            }
            Ok(item) => self.fail(
                r.range,
                format!(
                    "range {} came back with {} results for {} units",
                    r.range,
                    item.units(),
                    span.end - span.start
                ),
            ),
            Err(e) => self.fail(r.range, e),
        }
    }

    fn fail(&mut self, range: u64, e: String) {
        if self.error.as_ref().is_none_or(|(r, _)| range < *r) {
            self.error = Some((range, e));
        }
    }

    /// Every range's item in rank order, or the first error.
    fn finish(self, ranges: u64) -> Result<Vec<I>, String> {
        if let Some((_, e)) = self.error {
            return Err(e);
        }
        if self.ranges.len() as u64 != ranges {
            return Err(format!(
                "{} of {ranges} ranges came back",
                self.ranges.len()
            ));
        }
        Ok(self.ranges.into_values().collect())
    }
}
