//! The limits and time-outs of modrob-dist, named in one place.

use std::time::Duration;

/// How long a process waits for timely to connect it to every other process of a
/// run before it gives up with an error naming the missing ones.
pub const CONNECT_TIMEOUT: Duration = Duration::from_secs(60);

/// How long a process whose roll call refused the run waits for timely's network
/// threads to send what is left and close, so that the other processes receive its
/// hello and refuse the run by name too.
pub const CLOSE_GRACE: Duration = Duration::from_secs(5);

/// The longest a worker parks waiting for messages before it looks at its
/// connections again: a process that died is noticed within about this time once
/// the worker has finished its share (while it evaluates, it looks after every
/// configuration).
pub const PARK: Duration = Duration::from_millis(50);

/// The most worker threads per process.
pub const MAX_WORKERS: usize = 1024;

/// The most processes of one run.
pub const MAX_PROCESSES: usize = 4096;

/// Configurations (or enumeration blocks) per range when none is given: each range
/// is one message to process 0 and one line of the resume file, and a run that
/// stops loses at most the ranges in progress.
pub const DEFAULT_RANGE: u64 = 64;

/// The largest range.
pub const MAX_RANGE: u64 = 1 << 20;

/// The longest line of a hosts file or of a resume file that is read.
pub const MAX_LINE: usize = 1 << 24;

/// The largest resume file that is read: one summary per range, about 0.4 kB plus
/// 60 bytes per `--top` configuration and 8 per `--histogram` bin (1.2 kB per range
/// of 64 with `--top 10 --histogram 16`, 16 bytes per configuration), so the file of
/// a search at `MAX_EXHAUSTIVE_CONFIGURATIONS` (10⁶) is a few MiB to tens of MiB.
pub const MAX_RESUME_BYTES: u64 = 512 << 20;
