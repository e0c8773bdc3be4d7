//! Where a run's workers are: threads of one process, or processes connected over
//! TCP (timely's hosts-file convention), and running a timely computation on them.
//!
//! Everything between processes is timely's own: its `Config::Cluster` opens the
//! connections (process `i` connects to every `j < i` and accepts every `j > i`,
//! retrying), and its send and receive threads carry every message. Around that
//! code, three things are added here:
//!
//! - **A deadline.** Timely's connector retries forever, so it runs on a thread of
//!   its own while the caller waits at most
//!   [`CONNECT_TIMEOUT`](crate::tolerance::CONNECT_TIMEOUT) (the cluster's
//!   `connect_timeout`) for it and then returns [`DistError::Connect`] naming the
//!   processes that did not come. Timely's connecting threads cannot be stopped:
//!   they are left to retry, and the program is expected to report and stop (the
//!   command line does). Timely takes the first 8 bytes of any connection as a
//!   process index, so a connection from something else (a port scan) fails its
//!   connector; that too is a [`DistError::Connect`], at once.
//! - **Standard output.** Timely prints its retries (`error connecting to worker
//!   …; retrying`, `awaiting connections …`) on standard output whether or not its
//!   `report` flag is set, and nothing in its API turns that off. A program that
//!   keeps standard output for its result calls [`quiet_timely`]: while timely
//!   connects, file descriptor 1 is then a pipe read by a thread of this module,
//!   which learns from timely's own report (`report: true`) which processes have
//!   connected, and the deadline's error names exactly the missing ones; after the
//!   connection standard output is given back. Without it, timely prints where it
//!   always does, and the error lists every process that was waited for.
//! - **A roll call.** Timely's handshake sends only the process index. The first
//!   dataflow of every run is therefore a broadcast in which the first worker of
//!   each process sends its index, its `--processes`, `--workers` and the run's
//!   [`fingerprint`] to every worker; a worker that receives a different one stops
//!   before any work, and every process returns the same named error. Processes
//!   started with different `--workers` do not get that far — timely routes by
//!   worker index, and the first message of such a peer addresses a worker this
//!   process does not have, which fails timely's receive thread — and with
//!   [`quiet_timely`] that failure is reported as such, naming the process.
//!
//! A peer that stops during the run fails timely's receive thread (its socket
//! closes); every worker finds its queues poisoned at its next step and
//! [`execute`] returns [`DistError::PeerLost`], never a hang.

use crate::error::DistError;
use crate::tolerance::{CLOSE_GRACE, MAX_LINE, MAX_PROCESSES, MAX_WORKERS, PARK};
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::collections::BTreeSet;
use std::rc::Rc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc, Mutex};
use std::time::Duration;
use timely::communication::Config as CommConfig;
use timely::dataflow::operators::vec::Broadcast;
use timely::dataflow::operators::{Input, Inspect, Probe};
use timely::dataflow::{InputHandleVec, ProbeHandle};
use timely::worker::Worker;
use timely::WorkerConfig;

/// The workers of a run: `workers` threads in each of `processes` processes, this
/// one being `process`, at the addresses `hosts` (line `i` of timely's hosts file is
/// process `i`'s `host:port`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Cluster {
    /// Worker threads per process (timely's `-w`); every process must give the same.
    pub workers: usize,
    /// Processes (timely's `-n`).
    pub processes: usize,
    /// This process (timely's `-p`), from 0.
    pub process: usize,
    /// Each process's address, `host:port`, process 0 first (timely's `-h FILE`);
    /// empty for one process.
    pub hosts: Vec<String>,
    /// A number that every process of the run must agree on (the task's and the
    /// space's fingerprint, see [`fingerprint`]); checked in the roll call, the run's
    /// first dataflow.
    pub fingerprint: u64,
    /// How long to wait for the other processes to connect.
    pub connect_timeout: Duration,
}

impl Cluster {
    /// `workers` threads in this process alone.
    pub fn local(workers: usize) -> Self {
        Cluster {
            workers,
            processes: 1,
            process: 0,
            hosts: Vec::new(),
            fingerprint: 0,
            connect_timeout: crate::tolerance::CONNECT_TIMEOUT,
        }
    }

    /// Every worker of the run, all processes together.
    pub fn peers(&self) -> usize {
        self.workers * self.processes
    }

    /// Checks the numbers: at least one worker and one process (at most
    /// [`MAX_WORKERS`] and [`MAX_PROCESSES`]), `process < processes`, and one address
    /// per process when there are several.
    pub fn validate(&self) -> Result<(), DistError> {
        if self.workers == 0 || self.workers > MAX_WORKERS {
            return Err(DistError::Parameter {
                name: "--workers",
                value: self.workers.to_string(),
                expected: format!("from 1 to {MAX_WORKERS} threads per process"),
            });
        }
        if self.processes == 0 || self.processes > MAX_PROCESSES {
            return Err(DistError::Parameter {
                name: "--processes",
                value: self.processes.to_string(),
                expected: format!("from 1 to {MAX_PROCESSES}"),
            });
        }
        if self.process >= self.processes {
            return Err(DistError::Parameter {
                name: "--process",
                value: self.process.to_string(),
                expected: format!(
                    "a process index from 0 to {} (--processes {})",
                    self.processes - 1,
                    self.processes
                ),
            });
        }
        if self.processes > 1 && self.hosts.len() < self.processes {
            return Err(DistError::Parameter {
                name: "--hosts",
                value: format!("{} addresses", self.hosts.len()),
                expected: format!("one address per process ({})", self.processes),
            });
        }
        Ok(())
    }
}

/// The 64-bit FNV-1a hash of `bytes`: the fingerprint of a run's description (the
/// task file, the catalog, the worker count), which every process must share.
pub fn fingerprint(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Parses a hosts file in timely's convention: line `i` (from 1) is process `i − 1`'s
/// address `host:port`; the first `processes` lines are used and later lines ignored,
/// as timely does. Leading and trailing blanks are trimmed. `file` names the file in
/// errors.
///
/// Errors name the line: a blank line among the first `processes`, an address
/// without a port or with a port that is not a number from 1 to 65535, the same
/// address twice, or fewer lines than processes.
pub fn parse_hosts(text: &str, processes: usize, file: &str) -> Result<Vec<String>, DistError> {
    let err = |line: usize, message: String| DistError::Hosts {
        file: file.to_string(),
        line,
        message,
    };
    let mut out: Vec<String> = Vec::new();
    for (i, raw) in text.lines().take(processes).enumerate() {
        let line = i + 1;
        if raw.len() > MAX_LINE {
            return Err(err(line, format!("longer than {MAX_LINE} bytes")));
        }
        let address = raw.trim();
        if address.is_empty() {
            return Err(err(
                line,
                format!(
                    "empty; line {line} is the address host:port of process {}",
                    line - 1
                ),
            ));
        }
        if address.chars().any(char::is_whitespace) {
            return Err(err(
                line,
                format!("`{address}` holds blanks; give one address host:port per line"),
            ));
        }
        let Some((host, port)) = address.rsplit_once(':') else {
            return Err(err(
                line,
                format!("`{address}` has no port; write host:port, e.g. localhost:2101"),
            ));
        };
        if host.is_empty() {
            return Err(err(
                line,
                format!("`{address}` has no host before the port"),
            ));
        }
        match port.parse::<u16>() {
            Ok(p) if p > 0 => {}
            _ => {
                return Err(err(
                    line,
                    format!("`{address}`: port `{port}` is not a number from 1 to 65535"),
                ))
            }
        }
        if let Some(first) = out.iter().position(|a| a == address) {
            return Err(err(
                line,
                format!(
                    "`{address}` is also process {first}'s address (line {}); each process needs its own port",
                    first + 1
                ),
            ));
        }
        out.push(address.to_string());
    }
    if out.len() < processes {
        return Err(err(
            0,
            format!(
                "{} addresses for {processes} processes; give one line host:port per process",
                out.len()
            ),
        ));
    }
    Ok(out)
}

/// What the first worker of each process tells every worker in the roll call.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
struct Hello {
    process: u64,
    processes: u64,
    workers: u64,
    fingerprint: u64,
}

impl Hello {
    fn of(cluster: &Cluster) -> Self {
        Hello {
            process: cluster.process as u64,
            processes: cluster.processes as u64,
            workers: cluster.workers as u64,
            fingerprint: cluster.fingerprint,
        }
    }

    /// Whether `other` belongs to the same run as `self`.
    fn check(&self, other: &Hello) -> Result<(), String> {
        if other.processes != self.processes {
            return Err(format!(
                "process {} runs with --processes {}, this one with {}",
                other.process, other.processes, self.processes
            ));
        }
        if other.workers != self.workers {
            return Err(format!(
                "process {} runs with --workers {}, this one with {}; every process needs the same",
                other.process, other.workers, self.workers
            ));
        }
        if other.fingerprint != self.fingerprint {
            return Err(format!(
                "process {} runs another task or space (fingerprint {:016x}, this one {:016x}); give every process the same task file and catalog",
                other.process, other.fingerprint, self.fingerprint
            ));
        }
        Ok(())
    }
}

/// The roll call, the first dataflow of a run on several processes: the first
/// worker of every process broadcasts its [`Hello`], and every worker waits until it
/// has all of them, stopping at the first that does not belong to this run (the
/// dataflow is dropped then, so that the worker can end).
fn roll_call(worker: &mut Worker, hello: Hello) -> Result<(), String> {
    let id = worker.next_dataflow_index();
    let seen: Rc<RefCell<Vec<Hello>>> = Rc::new(RefCell::new(Vec::new()));
    let mut input: InputHandleVec<u64, Hello> = InputHandleVec::new();
    let probe = ProbeHandle::new();
    {
        let seen = Rc::clone(&seen);
        worker.dataflow::<u64, _, _>(|scope| {
            scope
                .input_from(&mut input)
                .broadcast()
                .inspect(move |h: &Hello| seen.borrow_mut().push(*h))
                .probe_with(&probe);
        });
    }
    if (worker.index() as u64).is_multiple_of(hello.workers) {
        input.send(hello);
    }
    input.close();
    loop {
        let wrong = seen.borrow().iter().find_map(|h| hello.check(h).err());
        if let Some(e) = wrong {
            worker.drop_dataflow(id);
            return Err(e);
        }
        if probe.done() {
            break;
        }
        worker.step_or_park(Some(PARK));
    }
    let answered: BTreeSet<u64> = seen.borrow().iter().map(|h| h.process).collect();
    if answered.len() as u64 != hello.processes {
        return Err(format!(
            "{} of {} processes answered the roll call",
            answered.len(),
            hello.processes
        ));
    }
    Ok(())
}

/// Whether [`quiet_timely`] was called.
static QUIET: AtomicBool = AtomicBool::new(false);

/// The first panic of a timely thread, its thread's name and its message, kept by
/// the hook of [`quiet_timely`].
static TIMELY_PANIC: Mutex<Option<(String, String)>> = Mutex::new(None);

/// For programs (the command line) that keep standard output for their result and
/// report a run's failure as one error: keeps timely's connection reports off
/// standard output (see the [module](self) notes; on Unix) and installs a
/// process-wide panic hook that keeps the panics of timely's threads (named
/// `timely:…`: a network thread whose peer is gone, the workers that then find their
/// queues poisoned; and its connecting threads, which fail on a connection that is
/// not one of the run's) off standard error, keeping the first for the error
/// [`execute`] returns; every other panic goes to the hook that was installed
/// before. A library caller that wants timely's own reports simply does not call it.
/// Calling it again does nothing.
pub fn quiet_timely() {
    if QUIET.swap(true, Ordering::SeqCst) {
        return;
    }
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        // Timely's threads, the thread that runs its connector, and timely's own
        // code on its unnamed connecting threads (a stray connection fails them).
        let name = std::thread::current()
            .name()
            .unwrap_or("<unnamed>")
            .to_string();
        let in_timely = info
            .location()
            .is_some_and(|l| l.file().contains("timely_communication"));
        if !(name.starts_with("timely:") || name == "modrob:connect" || in_timely) {
            return previous(info);
        }
        let payload = info.payload();
        let message = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a timely thread stopped".into());
        if let Ok(mut first) = TIMELY_PANIC.lock() {
            first.get_or_insert((name, message));
        }
    }));
}

/// What stopped a broken run: the first timely panic recorded, else what the
/// worker's join said.
fn panic_text(e: &str) -> String {
    let recorded = TIMELY_PANIC.lock().ok().and_then(|m| m.clone());
    recorded.map(|(_, m)| m).unwrap_or_else(|| {
        if e.contains("Any") {
            "a timely thread stopped".into()
        } else {
            e.trim_matches('"').to_string()
        }
    })
}

/// What timely's connection report (its lines on standard output) said so far.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
struct Report {
    /// Lines read.
    lines: usize,
    /// Processes connected to or from.
    connected: BTreeSet<usize>,
    /// The last failed attempt to connect: the process and timely's reason.
    last_error: Option<(usize, String)>,
}

impl Report {
    /// Takes one line of timely's report (`worker I:\tconnection to worker J`,
    /// `worker I:\tconnection from worker J`, `worker I:\terror connecting to worker
    /// J: REASON; retrying`, `awaiting connections (at K/N)`); other lines are
    /// counted and otherwise ignored.
    fn take(&mut self, line: &str) {
        self.lines += 1;
        let body = line.split_once(":\t").map_or(line, |(_, b)| b).trim();
        if let Some(rest) = body.strip_prefix("error connecting to worker ") {
            if let Some((j, reason)) = rest.split_once(": ") {
                if let Ok(j) = j.parse() {
                    let reason = reason.strip_suffix("; retrying").unwrap_or(reason);
                    self.last_error = Some((j, reason.to_string()));
                }
            }
        } else if let Some(j) = body
            .strip_prefix("connection to worker ")
            .or_else(|| body.strip_prefix("connection from worker "))
        {
            if let Ok(j) = j.parse() {
                self.connected.insert(j);
            }
        }
    }
}

/// Standard output taken while timely connects (see [`quiet_timely`]).
#[cfg(unix)]
struct Capture {
    /// The standard output that was, to give back.
    saved: std::os::fd::OwnedFd,
    /// What the reading thread learnt.
    report: Arc<Mutex<Report>>,
    /// The reading thread, which ends when the pipe's last writer closes.
    reader: std::thread::JoinHandle<()>,
}

#[cfg(unix)]
impl Capture {
    /// Points file descriptor 1 at a pipe whose lines a thread reads into a
    /// [`Report`].
    fn start() -> std::io::Result<Capture> {
        use std::io::{BufRead, Write};
        use std::os::fd::AsFd;
        let saved = {
            let mut out = std::io::stdout().lock();
            out.flush()?;
            out.as_fd().try_clone_to_owned()?
        };
        let (reader, writer) = std::io::pipe()?;
        rustix::stdio::dup2_stdout(&writer)?;
        drop(writer);
        let report = Arc::new(Mutex::new(Report::default()));
        let seen = Arc::clone(&report);
        let reader = std::thread::Builder::new()
            .name("modrob:timely-report".into())
            .spawn(move || {
                for line in std::io::BufReader::new(reader).lines() {
                    let Ok(line) = line else { break };
                    if let Ok(mut r) = seen.lock() {
                        r.take(&line);
                    }
                }
            });
        match reader {
            Ok(reader) => Ok(Capture {
                saved,
                report,
                reader,
            }),
            Err(e) => {
                rustix::stdio::dup2_stdout(&saved)?;
                Err(e)
            }
        }
    }

    /// What timely has reported so far.
    fn report(&self) -> Report {
        self.report.lock().map(|r| r.clone()).unwrap_or_default()
    }

    /// Gives standard output back (once timely's connecting threads are done).
    fn restore(self) -> std::io::Result<()> {
        use std::io::Write;
        std::io::stdout().lock().flush()?;
        rustix::stdio::dup2_stdout(&self.saved)?;
        // Standard output no longer writes to the pipe: the reader sees its end.
        let _ = self.reader.join();
        Ok(())
    }
}

/// Standard output is not taken where there is no `dup2`.
#[cfg(not(unix))]
struct Capture;

#[cfg(not(unix))]
impl Capture {
    fn start() -> std::io::Result<Capture> {
        Err(std::io::ErrorKind::Unsupported.into())
    }
    fn report(&self) -> Report {
        Report::default()
    }
    fn restore(self) -> std::io::Result<()> {
        Ok(())
    }
}

/// The error of a connection that did not complete in time: the processes that
/// did not come (as timely's report tells, when it was read), else every process
/// that was waited for.
fn not_connected(cluster: &Cluster, report: Option<Report>) -> DistError {
    let me = cluster.process;
    let seconds = cluster.connect_timeout.as_secs_f64();
    let name = |j: usize| format!("process {j} at {}", cluster.hosts[j]);
    let others = (0..cluster.processes).filter(|&j| j != me);
    let known = report.filter(|r| r.lines > 0).and_then(|r| {
        let missing: Vec<String> = others
            .clone()
            .filter(|j| !r.connected.contains(j))
            .map(name)
            .collect();
        let last = r
            .last_error
            .map(|(j, e)| format!(" (timely's last attempt to reach process {j}: {e})"))
            .unwrap_or_default();
        (!missing.is_empty()).then(|| {
            let verb = if missing.len() == 1 {
                "is it"
            } else {
                "are they"
            };
            format!(
                "{} did not connect within {seconds} s{last}; {verb} running?",
                missing.join(", ")
            )
        })
    });
    let message = known.unwrap_or_else(|| {
        let waited: Vec<String> = others.map(name).collect();
        format!(
            "timely did not connect every process within {seconds} s; waited for {}; are they running?",
            waited.join(", ")
        )
    });
    DistError::Connect {
        process: me,
        message,
    }
}

/// The network of a run on several processes: timely's allocators, one per worker
/// of this process, and the guard of its send and receive threads.
type Network = (
    Vec<timely::communication::allocator::AllocatorBuilder>,
    Box<dyn std::any::Any + Send>,
);

/// Connects this process to the others with timely's `Config::Cluster`, waiting at
/// most the cluster's `connect_timeout`.
fn connect(cluster: &Cluster) -> Result<Network, DistError> {
    let me = cluster.process;
    let capture = if QUIET.load(Ordering::SeqCst) {
        Capture::start().ok()
    } else {
        None
    };
    let config = CommConfig::Cluster {
        threads: cluster.workers,
        process: me,
        addresses: cluster.hosts[..cluster.processes].to_vec(),
        // The report is read only when standard output is taken.
        report: capture.is_some(),
        zerocopy: false,
    };
    let (sender, receiver) = mpsc::channel();
    let spawned = std::thread::Builder::new()
        .name("modrob:connect".into())
        .spawn(move || {
            let _ = sender.send(config.try_build());
        });
    let fail = |message: String| DistError::Connect {
        process: me,
        message,
    };
    if let Err(e) = spawned {
        if let Some(c) = capture {
            let _ = c.restore();
        }
        return Err(fail(format!("cannot start timely's connection: {e}")));
    }
    match receiver.recv_timeout(cluster.connect_timeout) {
        Ok(built) => {
            if let Some(c) = capture {
                c.restore()
                    .map_err(|e| fail(format!("giving standard output back: {e}")))?;
            }
            built.map_err(|e| {
                fail(format!(
                    "timely could not connect the processes at {}: {e}",
                    cluster.hosts[me]
                ))
            })
        }
        // Timely's connecting threads go on retrying and cannot be stopped;
        // standard output stays with the pipe, which is read until the program ends.
        Err(mpsc::RecvTimeoutError::Timeout) => Err(not_connected(
            cluster,
            capture.as_ref().map(Capture::report),
        )),
        Err(mpsc::RecvTimeoutError::Disconnected) => {
            if let Some(c) = capture {
                let _ = c.restore();
            }
            let why = TIMELY_PANIC
                .lock()
                .ok()
                .and_then(|m| m.clone())
                .map(|(_, m)| format!(": {m}"))
                .unwrap_or_default();
            Err(fail(format!(
                "timely's connecting thread stopped{why}; was it a connection from something other than a process of this run?"
            )))
        }
    }
}

/// Drops timely's network guard, which joins its send threads (they send what is
/// left and close cleanly) and its receive threads (they end when the other side
/// closes), waiting at most [`CLOSE_GRACE`].
fn close(network: Box<dyn std::any::Any + Send>) {
    let (sender, receiver) = mpsc::channel();
    let spawned = std::thread::Builder::new()
        .name("modrob:close".into())
        .spawn(move || {
            drop(network);
            let _ = sender.send(());
        });
    if spawned.is_ok() {
        let _ = receiver.recv_timeout(CLOSE_GRACE);
    }
}

/// Runs `func` on every worker of `cluster` (this process's share of them) as one
/// timely computation and returns what this process's workers returned, in worker
/// order. On several processes the connection is timely's (see the [module](self)
/// notes), within the cluster's `connect_timeout`, and a roll call checks that every
/// process runs the same task on the same layout before `func` runs.
///
/// Errors: [`DistError::Connect`] when the processes do not all connect in time or
/// do not belong to the same run (naming the process and what differs);
/// [`DistError::PeerLost`] when another process stops or its connection breaks
/// during the run — timely's receive thread fails and every worker that next
/// exchanges data stops, never a hang.
pub fn execute<T, F>(cluster: &Cluster, func: F) -> Result<Vec<T>, DistError>
where
    T: Send + 'static,
    F: Fn(&mut Worker) -> T + Send + Sync + 'static,
{
    cluster.validate()?;
    let me = cluster.process;
    let work = |e: String| DistError::Work(format!("starting timely: {e}"));
    if cluster.processes == 1 {
        let config = if cluster.workers == 1 {
            CommConfig::Thread
        } else {
            CommConfig::Process(cluster.workers)
        };
        let (builders, others) = config.try_build().map_err(work)?;
        let guards = timely::execute::execute_from(builders, others, WorkerConfig::default(), func)
            .map_err(work)?;
        return guards
            .join()
            .into_iter()
            .map(|r| r.map_err(|e| DistError::Work(format!("a worker failed: {}", panic_text(&e)))))
            .collect();
    }
    let (builders, network) = connect(cluster)?;
    let hello = Hello::of(cluster);
    let called = Arc::new(AtomicBool::new(false));
    let answered = Arc::clone(&called);
    let guards = timely::execute::execute_from(
        builders,
        Box::new(()),
        WorkerConfig::default(),
        move |worker| {
            roll_call(worker, hello).map(|()| {
                answered.store(true, Ordering::SeqCst);
                func(worker)
            })
        },
    )
    .map_err(work)?;
    let results = guards.join();
    let refused = results
        .iter()
        .find_map(|r| r.as_ref().ok().and_then(|r| r.as_ref().err()))
        .cloned();
    if results.iter().all(Result::is_ok) {
        return match refused {
            Some(message) => {
                // Every worker ended cleanly: the others get this process's hello
                // before it closes, and refuse the run too.
                close(network);
                Err(DistError::Connect {
                    process: me,
                    message,
                })
            }
            None => {
                // A clean end: the network threads send their last messages and close.
                drop(network);
                Ok(results.into_iter().flatten().flatten().collect())
            }
        };
    }
    // A broken run: the network threads have failed or are blocked on a peer that is
    // gone; joining them would panic or wait, and the process is about to report and
    // stop.
    std::mem::forget(network);
    if let Some(message) = refused {
        return Err(DistError::Connect {
            process: me,
            message,
        });
    }
    let recorded = TIMELY_PANIC.lock().ok().and_then(|m| m.clone());
    if let Some((thread, message)) = &recorded {
        // Before the roll call, a receive thread that fails for another reason than
        // its socket got a message it cannot place: a peer with another layout.
        let from = thread.strip_prefix("timely:recv-");
        if let (Some(from), false, false) = (
            from,
            called.load(Ordering::SeqCst),
            message.starts_with("timely communication error"),
        ) {
            return Err(DistError::Connect {
                process: me,
                message: format!(
                    "process {from} does not lay the run out as this one: its first message is for a worker this process does not have (timely's receive thread: {message}); start every process with the same --workers and --processes"
                ),
            });
        }
    }
    let cause = results
        .into_iter()
        .filter_map(Result::err)
        .map(|e| panic_text(&e))
        .next()
        .unwrap_or_default();
    let cause = if called.load(Ordering::SeqCst) {
        cause
    } else {
        format!("{cause}; before the roll call, so the other process may have been started with another --workers")
    };
    Err(DistError::PeerLost { process: me, cause })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn timely_report_lines_tell_who_connected() {
        let mut r = Report::default();
        r.take(
            "worker 1:\terror connecting to worker 0: Connection refused (os error 111); retrying",
        );
        r.take("awaiting connections (at 0/1)");
        r.take("worker 1:\tconnection from worker 2");
        assert_eq!(r.lines, 3);
        assert_eq!(r.connected, BTreeSet::from([2]));
        assert_eq!(
            r.last_error,
            Some((0, "Connection refused (os error 111)".to_string()))
        );
        r.take("worker 1:\tconnection to worker 0");
        assert_eq!(r.connected, BTreeSet::from([0, 2]));
    }

    #[test]
    fn the_deadline_error_names_the_missing_processes() {
        let cluster = Cluster {
            workers: 1,
            processes: 3,
            process: 1,
            hosts: vec!["a:1".into(), "b:2".into(), "c:3".into()],
            fingerprint: 0,
            connect_timeout: Duration::from_millis(1500),
        };
        let mut r = Report::default();
        r.take("worker 1:\tconnection to worker 0");
        r.take("awaiting connections (at 0/1)");
        let e = not_connected(&cluster, Some(r)).to_string();
        assert_eq!(
            e,
            "process 1: process 2 at c:3 did not connect within 1.5 s; is it running?"
        );
        let e = not_connected(&cluster, None).to_string();
        assert!(e.contains("process 0 at a:1, process 2 at c:3"), "{e}");
    }

    #[test]
    fn hellos_of_another_run_are_refused_by_name() {
        let a = Hello {
            process: 0,
            processes: 2,
            workers: 2,
            fingerprint: 5,
        };
        assert_eq!(a.check(&Hello { process: 1, ..a }), Ok(()));
        let e = a.check(&Hello {
            process: 1,
            workers: 3,
            ..a
        });
        assert!(e.unwrap_err().contains("--workers 3, this one with 2"));
        let e = a.check(&Hello {
            process: 1,
            fingerprint: 6,
            ..a
        });
        assert!(e.unwrap_err().contains("another task"));
    }

    proptest! {
        #[test]
        fn any_report_line_is_taken_without_panic(line in ".{0,80}", j in 0usize..10) {
            let mut r = Report::default();
            r.take(&line);
            r.take(&format!("worker 3:\tconnection from worker {j}{line}"));
            prop_assert_eq!(r.lines, 2);
        }
    }
}
