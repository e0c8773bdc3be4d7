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

/// Work that is sharded by rank: each worker opens its own state, learns the size of
/// the space, and evaluates the units of its ranges one at a time.
pub trait Job: Send + Sync + 'static {
    /// A worker's own state (its `Problem`, its `Enumeration`).
    type State;
    /// What one unit yields; sent to worker 0 and written to the resume file.
    type Item: Serialize + DeserializeOwned + Clone + Send + 'static;
    /// A description of the space that every process must agree on (checked when
    /// the processes connect and against the resume file).
    fn describe(&self) -> String;
    /// Opens a worker's state.
    fn open(&self) -> Result<Self::State, String>;
    /// The number of units (ranks `0..units`).
    fn units(&self, state: &Self::State) -> u64;
    /// Tells the state which ranks it will be asked to evaluate (in increasing
    /// order), before the first [`Job::evaluate`].
    fn select(&self, state: &mut Self::State, ranks: &[Range<u64>]) -> Result<(), String>;
    /// Evaluates unit `rank`.
    fn evaluate(&self, state: &mut Self::State, rank: u64) -> Result<Self::Item, String>;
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

/// What worker 0 calls as a range completes: the share done and that range's items.
pub type OnRange<I> = Arc<dyn Fn(Share, &[I]) + Send + Sync>;

/// One range's results on their way to worker 0.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct RangeResult<I> {
    range: u64,
    items: Result<Vec<I>, String>,
}

/// What worker 0 holds at the end: every unit's item in rank order.
struct Collector<I> {
    range: u64,
    total: u64,
    ranges: BTreeMap<u64, Vec<I>>,
    done: u64,
    error: Option<(u64, String)>,
    log: Option<ResumeLog>,
}

/// Runs `job` on `cluster`, cut by `plan`; `progress` is called on worker 0 whenever
/// a range completes, with that range's items (and once at the start with the items
/// read from the resume file). Returns every unit's item in rank order on process 0 and
/// `None` on the others.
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
                        let items = r.items.as_deref().unwrap_or(&[]);
                        progress(
                            Share {
                                done: c.done,
                                total: c.total,
                            },
                            items,
                        );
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
            let mut all = Vec::new();
            for (r, items) in done {
                completed_in.send(r);
                c.done += items.len() as u64;
                all.extend(items.iter().cloned());
                c.ranges.insert(r, items);
            }
            c.log = Some(log);
            progress(
                Share {
                    done: c.done,
                    total: c.total,
                },
                &all,
            );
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
                    items: Err(e),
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
                let items: Result<Vec<J::Item>, String> = s
                    .clone()
                    .map(|rank| {
                        let item = job.evaluate(st, rank);
                        worker.step();
                        item
                    })
                    .collect();
                let failed = items.is_err();
                results_in.send(RangeResult { range: r, items });
                worker.step();
                if failed {
                    break;
                }
            }
        } else if let (Some(_), Err(e)) = (&state, selected) {
            results_in.send(RangeResult {
                range: 0,
                items: Err(e),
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

impl<I: Serialize + Clone> Collector<I> {
    /// Takes one range's results (the first error, by range, is kept).
    fn take(&mut self, r: RangeResult<I>) {
        let span = r.range * self.range..((r.range + 1) * self.range).min(self.total);
        match r.items {
            Ok(items) if items.len() as u64 == span.end - span.start => {
                if let Some(log) = &mut self.log {
                    if let Err(e) = log.append(r.range, &items) {
                        self.fail(r.range, e.to_string());
                    }
                }
                self.done += items.len() as u64;
                self.ranges.insert(r.range, items);
            }
            Ok(items) => self.fail(
                r.range,
                format!(
                    "range {} came back with {} results for {} units",
                    r.range,
                    items.len(),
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

    /// Every item in rank order, or the first error.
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
        Ok(self.ranges.into_values().flatten().collect())
    }
}
