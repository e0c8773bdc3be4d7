//! Errors of modrob-task: values that name the bad input.

use modrob_aim::enumerate::EnumerateError;
use modrob_kinematics::KinematicsError;

/// Why a task, a structure, a search or a task file is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TaskError {
    /// A task with no points (6.2.1 needs at least one working point).
    #[error("the task has no points; give at least one working point (6.2.1)")]
    NoPoints,
    /// A NaN or infinite coordinate.
    #[error("task point {point}: coordinate {coordinate} is {value}, not a finite number")]
    NotFinite {
        /// 1-based point.
        point: usize,
        /// 1-based coordinate (x, y, z, θ, φ, ψ).
        coordinate: usize,
        /// The value.
        value: f64,
    },
    /// A point with the wrong number of coordinates.
    #[error("task point {point} has {found} coordinates; a point has 3 (x, y, z) and a pose 6 (x, y, z, θ, φ, ψ)")]
    PointArity {
        /// 1-based point.
        point: usize,
        /// Coordinates given.
        found: usize,
    },
    /// A DOF that the inventory's joints do not add up to.
    #[error("dof = {dof}, but the joints {joints:?} give {inventory} degrees of freedom")]
    Dof {
        /// DOF asked for.
        dof: usize,
        /// DOF of the inventory.
        inventory: usize,
        /// The joints.
        joints: Vec<String>,
    },
    /// A structure the serial ACEF (6.4) is not defined for.
    #[error("the ACEF of 6.4 is defined for fixed-base serial robots: {0}")]
    Structure(String),
    /// An unknown rule (module assembly preference) name.
    #[error("unknown rule `{0}`; the built-in rules are different-ends and no-collinear")]
    UnknownRule(String),
    /// An unknown or unusable criterion name.
    #[error("criterion {0}")]
    Criterion(String),
    /// The enumeration cannot be set up (unknown module names, joint count, …).
    #[error(transparent)]
    Enumerate(#[from] EnumerateError),
    /// The kinematic model of a configuration cannot be built.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// A search parameter out of range.
    #[error("search parameter {name} = {value}: {expected}")]
    Parameter {
        /// Parameter name as in the task file.
        name: &'static str,
        /// The value given.
        value: String,
        /// What is allowed.
        expected: &'static str,
    },
    /// An unknown search name.
    #[error("unknown search `{0}`; expected exhaustive, ga, sa or nsga2")]
    UnknownSearch(String),
    /// A task file that does not parse.
    #[error("task file {file}: {message}")]
    File {
        /// The file name.
        file: String,
        /// What is wrong (with the line where TOML knows it).
        message: String,
    },
    /// A search whose size, estimated before it starts, exceeds a named limit.
    #[error("{what}: {size} exceeds the limit of {limit} ({name}); {hint}")]
    TooLarge {
        /// What would be too large.
        what: String,
        /// How large it would be.
        size: String,
        /// The limit.
        limit: u64,
        /// The limit's constant.
        name: &'static str,
        /// What to do instead.
        hint: &'static str,
    },
    /// The search space is empty (the rules leave a link no pattern).
    #[error("no assembly configuration satisfies the structure specification (the rules leave some link no joint pattern)")]
    EmptySpace,
}
