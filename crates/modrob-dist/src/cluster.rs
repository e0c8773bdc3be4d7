//! Where a run's workers are: threads of one process, or processes connected over
//! TCP (timely's hosts-file convention), and running a timely computation on them.
//!
//! The connections between processes are timely's own: its communication layer
//! (`timely_communication`) carries every message, and its send and receive threads
//! own the sockets. Only the opening of those sockets is done here rather than by
//! timely's `Config::Cluster`, because timely's connector retries forever and prints
//! its retries on standard output: a run here gives up after
//! [`CONNECT_TIMEOUT`](crate::tolerance::CONNECT_TIMEOUT) with an error naming the
//! process that did not come, checks in a handshake that every process runs the same
//! task with the same worker count, and keeps standard output for the result.

use crate::error::DistError;
use crate::tolerance::{CONNECT_RETRY, MAX_LINE, MAX_PROCESSES, MAX_WORKERS};
use std::io::{Read, Write};
use std::net::{TcpListener, TcpStream, ToSocketAddrs};
use std::time::{Duration, Instant};
use timely::communication::allocator::zero_copy::initialize::initialize_networking_from_sockets;
use timely::communication::allocator::{AllocatorBuilder, ProcessBuilder};
use timely::communication::{Config as CommConfig, Hooks};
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
    /// space's fingerprint, see [`fingerprint`]); checked when they connect.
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

/// The handshake's first bytes, naming the protocol and its version.
const MAGIC: [u8; 8] = *b"modrobD1";

/// What each side of a connection tells the other before timely takes the socket.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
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

    fn bytes(&self) -> [u8; 40] {
        let mut b = [0u8; 40];
        b[..8].copy_from_slice(&MAGIC);
        for (i, x) in [self.process, self.processes, self.workers, self.fingerprint]
            .iter()
            .enumerate()
        {
            b[8 + 8 * i..16 + 8 * i].copy_from_slice(&x.to_be_bytes());
        }
        b
    }

    fn read(stream: &mut TcpStream) -> Result<Hello, String> {
        let mut b = [0u8; 40];
        stream
            .read_exact(&mut b)
            .map_err(|e| format!("no handshake ({e})"))?;
        if b[..8] != MAGIC {
            return Err("the other side is not a modrob run of this version".into());
        }
        let word = |i: usize| {
            let mut w = [0u8; 8];
            w.copy_from_slice(&b[8 + 8 * i..16 + 8 * i]);
            u64::from_be_bytes(w)
        };
        Ok(Hello {
            process: word(0),
            processes: word(1),
            workers: word(2),
            fingerprint: word(3),
        })
    }

    /// Whether `other` (who says it is process `other.process`) belongs to the same
    /// run as `self`, expecting it to be process `expected` (if known).
    fn check(&self, other: &Hello, expected: Option<u64>) -> Result<(), String> {
        if let Some(e) = expected {
            if other.process != e {
                return Err(format!(
                    "the address of process {e} answered as process {}",
                    other.process
                ));
            }
        }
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

/// Opens one socket to every other process: process `i` connects to every `j < i`
/// and accepts every `j > i`, as timely does; each connection starts with a
/// handshake that checks both sides belong to the same run.
fn connect(cluster: &Cluster) -> Result<Vec<Option<TcpStream>>, DistError> {
    let me = cluster.process;
    let fail = |message: String| DistError::Connect {
        process: me,
        message,
    };
    let hello = Hello::of(cluster);
    let deadline = Instant::now() + cluster.connect_timeout;
    let own = &cluster.hosts[me];
    let addrs: Vec<_> = own
        .to_socket_addrs()
        .map_err(|e| fail(format!("cannot resolve its own address {own}: {e}")))?
        .collect();
    let listener =
        TcpListener::bind(&addrs[..]).map_err(|e| fail(format!("cannot listen on {own}: {e}")))?;
    listener
        .set_nonblocking(true)
        .map_err(|e| fail(format!("listening on {own}: {e}")))?;
    let mut sockets: Vec<Option<TcpStream>> = (0..cluster.processes).map(|_| None).collect();
    let handshake_time = |deadline: Instant| {
        deadline
            .saturating_duration_since(Instant::now())
            .max(Duration::from_millis(100))
    };
    // Connect to every earlier process.
    for (j, address) in cluster.hosts.iter().enumerate().take(me) {
        let mut stream = loop {
            let attempt = address
                .to_socket_addrs()
                .map_err(|e| e.to_string())
                .and_then(|mut a| {
                    a.find_map(|a| TcpStream::connect_timeout(&a, CONNECT_RETRY * 10).ok())
                        .ok_or_else(|| "connection refused".to_string())
                });
            match attempt {
                Ok(s) => break s,
                Err(e) if Instant::now() >= deadline => {
                    return Err(fail(format!(
                        "process {j} at {address} did not accept a connection within {} s ({e}); is it running?",
                        cluster.connect_timeout.as_secs()
                    )))
                }
                Err(_) => std::thread::sleep(CONNECT_RETRY),
            }
        };
        let io = |e: std::io::Error| fail(format!("process {j} at {address}: {e}"));
        stream.set_nodelay(true).map_err(io)?;
        stream
            .set_read_timeout(Some(handshake_time(deadline)))
            .map_err(io)?;
        stream.write_all(&hello.bytes()).map_err(io)?;
        let theirs =
            Hello::read(&mut stream).map_err(|e| fail(format!("process {j} at {address}: {e}")))?;
        hello
            .check(&theirs, Some(j as u64))
            .map_err(|e| fail(format!("{e} (at {address})")))?;
        stream.set_read_timeout(None).map_err(io)?;
        sockets[j] = Some(stream);
    }
    // Accept every later process.
    while (me + 1..cluster.processes).any(|j| sockets[j].is_none()) {
        match listener.accept() {
            Ok((mut stream, from)) => {
                let io = |e: std::io::Error| fail(format!("connection from {from}: {e}"));
                stream.set_nonblocking(false).map_err(io)?;
                stream.set_nodelay(true).map_err(io)?;
                stream
                    .set_read_timeout(Some(handshake_time(deadline)))
                    .map_err(io)?;
                let theirs = match Hello::read(&mut stream) {
                    Ok(h) => h,
                    // Not one of ours (a port scan, a stale client): keep waiting.
                    Err(_) => continue,
                };
                let j = theirs.process as usize;
                if j <= me || j >= cluster.processes || sockets[j].is_some() {
                    return Err(fail(format!(
                        "a connection from {from} says it is process {j}, which should not connect here"
                    )));
                }
                if let Err(e) = hello.check(&theirs, None) {
                    let _ = stream.write_all(&[0u8; 40]);
                    return Err(fail(format!("{e} (from {from})")));
                }
                stream.write_all(&hello.bytes()).map_err(io)?;
                stream.set_read_timeout(None).map_err(io)?;
                sockets[j] = Some(stream);
            }
            Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {
                if Instant::now() >= deadline {
                    let missing: Vec<String> = (me + 1..cluster.processes)
                        .filter(|&j| sockets[j].is_none())
                        .map(|j| format!("{j} ({})", cluster.hosts[j]))
                        .collect();
                    return Err(fail(format!(
                        "processes {} did not connect to {own} within {} s; are they running?",
                        missing.join(", "),
                        cluster.connect_timeout.as_secs()
                    )));
                }
                std::thread::sleep(CONNECT_RETRY / 4);
            }
            Err(e) => return Err(fail(format!("accepting on {own}: {e}"))),
        }
    }
    Ok(sockets)
}

/// The first message of a timely thread's panic, kept by the hook of
/// [`quiet_timely_panics`].
static TIMELY_PANIC: std::sync::Mutex<Option<String>> = std::sync::Mutex::new(None);

/// Installs a process-wide panic hook that keeps the panics of timely's threads
/// (named `timely:…`: a network thread whose peer is gone, the workers that then
/// find their queues poisoned) off standard error, keeping the first message for
/// [`DistError::PeerLost`]; every other panic goes to the hook that was installed
/// before. For programs (the command line) that report the run's failure as one
/// error; a library caller that wants timely's own reports simply does not call it.
pub fn quiet_timely_panics() {
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let timely = std::thread::current()
            .name()
            .is_some_and(|n| n.starts_with("timely:"));
        if !timely {
            return previous(info);
        }
        let payload = info.payload();
        let message = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a timely thread stopped".into());
        if let Ok(mut first) = TIMELY_PANIC.lock() {
            first.get_or_insert(message);
        }
    }));
}

/// What stopped a broken run: the first timely panic recorded, else what the
/// worker's join said.
fn panic_text(e: &str) -> String {
    let recorded = TIMELY_PANIC.lock().ok().and_then(|m| m.clone());
    recorded.unwrap_or_else(|| {
        if e.contains("Any") {
            "a timely thread stopped".into()
        } else {
            e.trim_matches('"').to_string()
        }
    })
}

/// Runs `func` on every worker of `cluster` (this process's share of them) as one
/// timely computation and returns what this process's workers returned, in worker
/// order. When another process stops or its connection breaks, timely's receive
/// thread fails and every worker that next exchanges data stops: that is returned as
/// [`DistError::PeerLost`], never a hang.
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
    let sockets = connect(cluster)?;
    let hooks = Hooks::default();
    let process_allocators =
        ProcessBuilder::new_typed_vector(cluster.workers, hooks.refill.clone(), None);
    let (builders, comms) =
        initialize_networking_from_sockets(process_allocators, sockets, me, cluster.workers, hooks)
            .map_err(|e| DistError::Connect {
                process: me,
                message: format!("starting timely's network threads: {e}"),
            })?;
    let builders: Vec<AllocatorBuilder> = builders.into_iter().map(AllocatorBuilder::Tcp).collect();
    let guards =
        timely::execute::execute_from(builders, Box::new(()), WorkerConfig::default(), func)
            .map_err(work)?;
    let results = guards.join();
    if results.iter().all(Result::is_ok) {
        // A clean end: the network threads send their last messages and close.
        drop(comms);
        return Ok(results.into_iter().flatten().collect());
    }
    // A broken run: the network threads have failed or are blocked on a peer that is
    // gone; joining them would panic or wait, and the process is about to report and
    // stop.
    std::mem::forget(comms);
    let cause = results
        .into_iter()
        .filter_map(Result::err)
        .map(|e| panic_text(&e))
        .next()
        .unwrap_or_default();
    Err(DistError::PeerLost { process: me, cause })
}
