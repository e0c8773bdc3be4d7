//! Errors of modrob-kinematics: values that name the offending link, joint or input.

use modrob_aim::{AimError, CatalogError};

/// Why a kinematic model cannot be built or evaluated. Links and joints are named
/// 1-based, as the thesis prints them (`v3`, `e2`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KinematicsError {
    /// The AIM does not validate against the catalog.
    #[error("the AIM is not valid for this catalog: {0}")]
    Aim(#[from] AimError),
    /// A name the catalog does not have.
    #[error(transparent)]
    Catalog(#[from] CatalogError),
    /// A link number out of range.
    #[error("link v{link} does not exist; the robot has links v1 to v{links}")]
    NoSuchLink {
        /// The 1-based link asked for.
        link: usize,
        /// How many links the robot has.
        links: usize,
    },
    /// The wrong number of joint variables.
    #[error("{found} joint values given, but the robot has {expected} degrees of freedom ({joints} joints; a C joint takes two values, rotation then translation)")]
    WrongDof {
        /// Values given.
        found: usize,
        /// Degrees of freedom.
        expected: usize,
        /// Joints (columns of the AIM).
        joints: usize,
    },
    /// The wrong number of joint values for an assembly of real modules.
    #[error("{found} joint values given; the assembly has {expected} joints")]
    AssemblyDof {
        /// Values given.
        found: usize,
        /// Joint variables of the assembly.
        expected: usize,
    },
    /// A NaN or infinite input value.
    #[error("{what} {index} is {value}, not a finite number")]
    NotFinite {
        /// Which input (`joint value`, `target coordinate`).
        what: &'static str,
        /// 1-based position in that input.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A posture of a batch that cannot be evaluated
    /// ([`crate::batch::forward_kinematics_many`]).
    #[error("row {row}: {error}")]
    Row {
        /// 0-based row of the batch, as an array indexes it.
        row: usize,
        /// What is wrong with it.
        error: Box<KinematicsError>,
    },
    /// A batch of postures whose joint values do not fill its rows
    /// ([`crate::batch::forward_kinematics_many`]).
    #[error("{values} joint values given for {rows} postures of {dof} degrees of freedom")]
    BatchLength {
        /// Joint values given.
        values: usize,
        /// Postures the output holds.
        rows: usize,
        /// Degrees of freedom.
        dof: usize,
    },
    /// A joint whose two ports cannot be put face to face.
    #[error("joint e{joint}: {problem}")]
    Joint {
        /// 1-based joint.
        joint: usize,
        /// What is wrong.
        problem: String,
    },
    /// An inverse kinematics of several end links given none.
    #[error("no target given: the inverse kinematics needs at least one end link and its target")]
    NoTargets,
    /// Target weights of a weighted inverse kinematics that do not fit its targets.
    #[error("bad target weights: {problem}")]
    Weights {
        /// What is wrong.
        problem: String,
    },
    /// An operation that needs a link other than the base.
    #[error("link v{link} is the base: no joint moves it")]
    BaseLink {
        /// 1-based link.
        link: usize,
    },
    /// An operation defined for serial chains only (Def. 5.12 is stated for serial
    /// robots, 5.2.1).
    #[error(
        "link v{link} has {children} successors: {operation} needs a serial chain from the base"
    )]
    NotSerial {
        /// 1-based branching link.
        link: usize,
        /// Its number of successors.
        children: usize,
        /// What was asked.
        operation: &'static str,
    },
    /// A vector of the wrong length for the dynamics (joint velocities, accelerations).
    #[error(
        "{found} values given for the {what}s, but the robot has {expected} degrees of freedom"
    )]
    WrongLength {
        /// Which input (`joint velocity`, `joint acceleration`).
        what: &'static str,
        /// Values given.
        found: usize,
        /// Degrees of freedom.
        expected: usize,
    },
    /// An AIM whose loop cannot be closed as asked (a tree where a loop was meant).
    #[error("loop closure: {problem}")]
    Loop {
        /// What is wrong.
        problem: String,
    },
    /// A dynamics model that cannot be built (no masses, a malformed body list).
    #[error("dynamics: {problem}")]
    Dynamics {
        /// What is wrong.
        problem: String,
    },
    /// A collision model that cannot be built or checked (a shape with a
    /// non-positive size, a mesh with no solid hull, too few frame poses).
    #[error("collision check: {problem}")]
    Collision {
        /// What is wrong.
        problem: String,
    },
    /// The URDF writer failed.
    #[error("cannot write the URDF: {problem}")]
    Urdf {
        /// The writer's message.
        problem: String,
    },
}
