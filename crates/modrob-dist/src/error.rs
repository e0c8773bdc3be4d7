//! Errors of modrob-dist: values that say what was wrong and where.

use std::path::PathBuf;

/// Why a sharded run could not start or did not finish.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DistError {
    /// A run parameter out of range.
    #[error("{name} = {value}: {expected}")]
    Parameter {
        /// The parameter (as on the command line).
        name: &'static str,
        /// The value given.
        value: String,
        /// What is allowed.
        expected: String,
    },
    /// A hosts file that does not parse.
    #[error("hosts file {file}, line {line}: {message}")]
    Hosts {
        /// The file.
        file: String,
        /// 1-based line (0: the file as a whole).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A resume file that does not parse or belongs to another run.
    #[error("resume file {}, line {line}: {message}", file.display())]
    Resume {
        /// The file.
        file: PathBuf,
        /// 1-based line (0: the file as a whole).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// Reading or writing a file failed.
    #[error("{}: {message}", file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// The processes of a run could not all be connected.
    #[error("process {process}: {message}")]
    Connect {
        /// This process.
        process: usize,
        /// What failed, naming the other process and its address.
        message: String,
    },
    /// Another process of the run stopped (or its connection broke) while the run
    /// was going on.
    #[error("process {process}: the run stopped because another process stopped or its connection to it broke ({cause}); no result")]
    PeerLost {
        /// This process.
        process: usize,
        /// Timely's message.
        cause: String,
    },
    /// The work itself failed (the task or the enumeration refused, an evaluation
    /// error), with the worker that saw it first.
    #[error("{0}")]
    Work(String),
}
