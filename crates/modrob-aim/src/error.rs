//! Errors of this crate: each names what is wrong and where.

use std::fmt;

/// Where in a catalog file something was found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The file name as given (or `<built-in>` / `<string>`).
    pub file: String,
    /// 1-based line number.
    pub line: usize,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.file, self.line)
    }
}

/// A catalog that cannot be used, or a name it does not have.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CatalogError {
    /// The file is not valid TOML, or does not have the catalog's shape.
    #[error("{location}: {message}")]
    Syntax {
        /// Where the parser stopped.
        location: Location,
        /// The parser's message.
        message: String,
    },
    /// A port is unusable.
    #[error("{location}: link `{link}`, port {port}: {problem}")]
    Port {
        /// Where the port is written.
        location: Location,
        /// The link's name.
        link: String,
        /// The 1-based port number.
        port: usize,
        /// What is wrong.
        problem: String,
    },
    /// A link type is unusable as a whole.
    #[error("{location}: link `{link}`: {problem}")]
    Link {
        /// Where the link is written.
        location: Location,
        /// The link's name.
        link: String,
        /// What is wrong.
        problem: String,
    },
    /// A joint type is unusable.
    #[error("{location}: joint `{joint}`: {problem}")]
    Joint {
        /// Where the joint is written.
        location: Location,
        /// The joint's name.
        joint: String,
        /// What is wrong.
        problem: String,
    },
    /// A link type name the catalog does not have.
    #[error("unknown link type `{name}`; the catalog has {}", known.join(", "))]
    UnknownLink {
        /// The name asked for.
        name: String,
        /// The names it has.
        known: Vec<String>,
    },
    /// A joint type name the catalog does not have.
    #[error("unknown joint type `{name}`; the catalog has {}", known.join(", "))]
    UnknownJoint {
        /// The name asked for.
        name: String,
        /// The names it has.
        known: Vec<String>,
    },
    /// The file could not be read.
    #[error("cannot read catalog {file}: {message}")]
    Io {
        /// The path.
        file: String,
        /// The system's message.
        message: String,
    },
}

/// A joint-pattern request that cannot be answered.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PatternError {
    /// More joints than the link has ports.
    #[error("{joints} joints do not fit on link `{link}`, which has {ports} ports")]
    TooManyJoints {
        /// The link's name.
        link: String,
        /// Number of joints asked for.
        joints: usize,
        /// Number of ports.
        ports: usize,
    },
    /// A joint list that is empty.
    #[error("no joints given")]
    NoJoints,
    /// The ORIENT listing would be too large to materialise.
    #[error(
        "{count} realisable ORIENT patterns on link `{link}` exceed the listing limit of {limit}"
    )]
    TooManyOrientPatterns {
        /// The link's name.
        link: String,
        /// How many there would be.
        count: String,
        /// The limit.
        limit: usize,
    },
    /// An error from the group engine.
    #[error(transparent)]
    Group(#[from] modrob_groups::GroupError),
    /// A name the catalog does not have.
    #[error(transparent)]
    Catalog(#[from] CatalogError),
}
