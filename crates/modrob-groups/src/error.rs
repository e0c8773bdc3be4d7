//! Errors of this crate.

/// What went wrong with a permutation, a group or a colouring request.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum GroupError {
    /// An image list that is not a permutation of `0..n`.
    #[error("not a permutation of 1..{degree}: {reason}")]
    NotAPermutation {
        /// The number of points.
        degree: usize,
        /// Which image is out of range or repeated.
        reason: String,
    },
    /// A generator acts on a different number of points than the group.
    #[error("generator {} acts on {found} points, the group on {expected}", index + 1)]
    DegreeMismatch {
        /// 0-based index of the generator (printed 1-based).
        index: usize,
        /// The group's degree.
        expected: usize,
        /// The generator's degree.
        found: usize,
    },
    /// A content whose parts do not add up to the number of points.
    #[error("content {content:?} has {sum} points, the group acts on {degree}")]
    ContentSize {
        /// The content as given.
        content: Vec<usize>,
        /// Its sum.
        sum: usize,
        /// The number of points.
        degree: usize,
    },
    /// More colours than a [`crate::Colour`] can hold, or none at all.
    #[error("{colours} colours requested; between 1 and 256 are supported")]
    Colours {
        /// The number of colours asked for.
        colours: usize,
    },
    /// A colouring of the wrong length or with a colour out of range.
    #[error("colouring {}: {reason}", index + 1)]
    BadColouring {
        /// 0-based index of the colouring in the input (printed 1-based).
        index: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// The group would exceed the element limit of the closure algorithm.
    #[error("the group has more than {limit} elements; closure by listing stops there")]
    TooLarge {
        /// The limit.
        limit: usize,
    },
}
