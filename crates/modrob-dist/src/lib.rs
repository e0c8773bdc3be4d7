#![doc = include_str!("../README.md")]
//!
//! ## Modules
//!
//! - [`cluster`]: where the workers are (threads, processes and timely's hosts
//!   file), connecting them with timely's own networking within a deadline, the
//!   roll call that checks they run the same task, and running a timely
//!   computation on them.
//! - [`shard`]: the one dataflow of every sharded run — ranges of ranks to workers,
//!   results exchanged to worker 0 in rank order, the resume file.
//! - [`mod@exhaustive`]: the exhaustive ACEF search (thesis 6.5) by configuration rank.
//! - [`mod@enumerate`]: RobotEnumerate (thesis 4.3) counted and listed with a
//!   predicate, by block.
//! - [`mod@liu`]: Liu's serial rules over a module database listed and counted, by
//!   block.
//! - [`resume`]: the resume file's format.
//! - [`tolerance`]: limits and time-outs.

pub mod cluster;
pub mod enumerate;
pub mod error;
pub mod exhaustive;
pub mod liu;
pub mod resume;
pub mod shard;
pub mod tolerance;

pub use cluster::{execute, fingerprint, parse_hosts, quiet_timely, Cluster};
pub use enumerate::{enumerate, Listed, Tally};
pub use error::DistError;
pub use exhaustive::{exhaustive, RangeSummary, Sharded};
pub use liu::{liu, LiuBlockTally, LiuTally};
pub use shard::{Plan, RangeItem, Share};
