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

/// A name in backquotes, or `(an empty name)` — never a bare pair of backquotes.
fn quoted(name: &str) -> String {
    if name.is_empty() {
        "(an empty name)".into()
    } else {
        format!("`{name}`")
    }
}

/// The most type names an unknown-name message lists.
const LISTED_NAMES: usize = 20;

/// `a, b, c` (the first [`LISTED_NAMES`], then how many more), or `none` when the
/// list is empty.
fn list_or_none(names: &[String], none: &str) -> String {
    if names.is_empty() {
        return none.to_string();
    }
    let shown = names[..names.len().min(LISTED_NAMES)].join(", ");
    if names.len() > LISTED_NAMES {
        format!("{shown} and {} more", names.len() - LISTED_NAMES)
    } else {
        shown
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
    /// A `[dimensions]` value is unusable.
    #[error("{location}: [dimensions] {field}: {problem}")]
    Dimension {
        /// Where the value is written.
        location: Location,
        /// The field's name.
        field: &'static str,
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
    #[error(
        "unknown link type {}; the catalog has {}",
        quoted(name),
        list_or_none(known, "no link types")
    )]
    UnknownLink {
        /// The name asked for.
        name: String,
        /// The names it has.
        known: Vec<String>,
    },
    /// A joint type name the catalog does not have.
    #[error(
        "unknown joint type {}; the catalog has {}",
        quoted(name),
        list_or_none(known, "no joint types")
    )]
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
        "listing the ORIENT patterns on link `{link}` generates {count} ordered placements, past the listing limit of {limit} (MAX_ORIENT_PATTERNS); `modrob patterns` without --list counts them without listing"
    )]
    TooManyOrientPatterns {
        /// The link's name.
        link: String,
        /// How many ordered placements the listing would generate.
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

/// An assembly incidence matrix that cannot be read, built or used (Defs. 4.4, 4.5,
/// 4.15). Rows and columns are 1-based as printed: rows `1..=m` are links, row `m+1`
/// the joint types; columns `1..=n` are joints, column `n+1` the link types.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum AimError {
    /// No rows at all.
    #[error("the AIM is empty: expected one row per link (port numbers, then the link type) and a last row of joint types closed by 0")]
    Empty,
    /// More links (rows) or joints (columns) than the text form reads.
    #[error("line {line}: more than {limit} {what} (MAX_AIM_LINKS); the text form is a dense matrix and reads robots of at most {limit} links")]
    TooLarge {
        /// `links` or `joints`.
        what: &'static str,
        /// The line where the limit was passed.
        line: usize,
        /// The limit.
        limit: usize,
    },
    /// Only one row: the joint-type row is missing.
    #[error("line {line}: only one row; expected the links' rows and then a last row of joint types closed by 0")]
    MissingTypeRow {
        /// The line of the only row.
        line: usize,
    },
    /// A row with a different number of entries than the first.
    #[error("row {row} (line {line}): {found} entries, but row 1 has {expected}; every row needs one entry per joint and then the link type")]
    Ragged {
        /// 1-based row.
        row: usize,
        /// 1-based line of the text.
        line: usize,
        /// Entries in this row.
        found: usize,
        /// Entries in row 1.
        expected: usize,
    },
    /// An entry that is not what its place requires.
    #[error("row {row}, column {column} (line {line}): expected {expected}, found `{found}`")]
    Entry {
        /// 1-based row.
        row: usize,
        /// 1-based column.
        column: usize,
        /// 1-based line of the text (0 when not read from text).
        line: usize,
        /// What belongs there.
        expected: String,
        /// What was there.
        found: String,
    },
    /// A joint column without exactly two non-zero entries.
    #[error("column {column} (joint e{column}): {} non-zero entries{}; a joint joins exactly two links, so its column needs exactly two", rows.len(), if rows.is_empty() { String::new() } else { format!(" (rows {})", join(rows)) })]
    JointEnds {
        /// 1-based column.
        column: usize,
        /// The 1-based rows with a non-zero entry.
        rows: Vec<usize>,
    },
    /// A type name that cannot be written in the text form.
    #[error("{what} {index}: the name `{name}` cannot be printed in an AIM; a name must be non-empty, start with no digit and contain no whitespace or `#`")]
    BadName {
        /// `link` or `joint`.
        what: &'static str,
        /// 1-based index of the link or joint.
        index: usize,
        /// The name.
        name: String,
    },
    /// An argument that does not fit the AIM (a link or joint index out of range,
    /// a permutation of the wrong degree).
    #[error("{0}")]
    Argument(String),
    /// A port the row's link type does not have.
    #[error("row {row}, column {column}: port {port} does not exist on link type `{link}`, which has ports 1 to {ports}")]
    NoSuchPort {
        /// 1-based row.
        row: usize,
        /// 1-based column.
        column: usize,
        /// The 1-based port given.
        port: usize,
        /// The row's link type.
        link: String,
        /// How many ports it has.
        ports: usize,
    },
    /// Two joints on one port of one link.
    #[error("row {row}: port {port} is used by the joints of columns {first} and {second}; a port takes at most one joint")]
    PortReused {
        /// 1-based row.
        row: usize,
        /// The 1-based port.
        port: usize,
        /// The first column using it.
        first: usize,
        /// The second column using it.
        second: usize,
    },
    /// A link type name the catalog does not have.
    #[error(
        "row {row}, column {column}: unknown link type `{name}`; the catalog has {}",
        list_or_none(known, "no link types")
    )]
    UnknownLinkType {
        /// 1-based row.
        row: usize,
        /// 1-based column (the last).
        column: usize,
        /// The name.
        name: String,
        /// The catalog's link types.
        known: Vec<String>,
    },
    /// A joint type name the catalog does not have.
    #[error(
        "row {row}, column {column}: unknown joint type `{name}`; the catalog has {}",
        list_or_none(known, "no joint types")
    )]
    UnknownJointType {
        /// 1-based row (the last).
        row: usize,
        /// 1-based column.
        column: usize,
        /// The name.
        name: String,
        /// The catalog's joint types.
        known: Vec<String>,
    },
    /// A keyed orientation (ORIENT, 4.1.3) that is missing, not allowed or out of range.
    #[error("row {row}, column {column}: {problem}")]
    Orientation {
        /// 1-based row.
        row: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong.
        problem: String,
    },
    /// The kinematic graph is not connected.
    #[error("row {row}: link v{row} is not connected to link v1; the kinematic graph of a robot is connected")]
    Disconnected {
        /// 1-based row of the first link not reached from link 1.
        row: usize,
    },
    /// The kinematic graph has a cycle: only trees are supported (4.3); a closed
    /// loop enters as one composite link type (4.4).
    #[error("column {column} (joint e{column}) closes a cycle through rows {}; this command takes tree-structured robots (4.3) — closed loops are read by `Aim::validate_loops` (4.4: `modrob enumerate --loops 1` lists them), or declare the closed-loop sub-assembly as one composite link type in the catalog", join(rows))]
    Cycle {
        /// 1-based column of the joint that closes the cycle.
        column: usize,
        /// 1-based rows of the links on the cycle.
        rows: Vec<usize>,
    },
    /// The kinematic graph has more independent cycles than allowed
    /// ([`crate::Aim::validate_loops`]).
    #[error("column {column} (joint e{column}) closes a cycle through rows {} beyond the {allowed} loop(s) allowed", join(rows))]
    TooManyLoops {
        /// 1-based column of the joint that closes the extra cycle.
        column: usize,
        /// 1-based rows of the links on that cycle.
        rows: Vec<usize>,
        /// The loops allowed.
        allowed: usize,
    },
    /// A hashed AIM entry that does not decode, or decodes inconsistently (Def. 4.15).
    #[error("hashed AIM row {row}, column {column}: entry {value}: {problem}")]
    Hashed {
        /// 1-based row.
        row: usize,
        /// 1-based column.
        column: usize,
        /// The entry.
        value: u64,
        /// What is wrong.
        problem: String,
    },
    /// A type numbering (4.13) that cannot be used.
    #[error("type numbering: {0}")]
    Numbering(String),
}

fn join(rows: &[usize]) -> String {
    rows.iter()
        .map(|r| r.to_string())
        .collect::<Vec<_>>()
        .join(", ")
}
