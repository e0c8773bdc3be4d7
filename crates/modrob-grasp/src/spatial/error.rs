//! Errors of the spatial grasp code: values that name the offending contact or field.

use thiserror::Error;

/// What was wrong with a spatial grasp, its input file, or a solver run.
///
/// Contacts are numbered from 1 in messages, as in the paper.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SpatialError {
    /// The friction coefficient μ is negative or not finite.
    #[error("friction coefficient mu = {0} must be finite and non-negative")]
    Friction(f64),
    /// The torsional friction coefficient γ of a soft finger is negative or not finite.
    #[error("torsional friction coefficient gamma = {0} must be finite and non-negative")]
    Torsion(f64),
    /// The friction pyramid has fewer than 3 or absurdly many sides.
    #[error("sides = {0}: a friction pyramid needs between 3 and {max} sides", max = super::contact::MAX_SIDES)]
    Sides(usize),
    /// The grasp has no contacts.
    #[error("the grasp has no contacts")]
    NoContacts,
    /// A number of a contact is NaN or infinite.
    #[error("contact {contact}: {field} contains a non-finite number")]
    NotFinite {
        /// 1-based contact number.
        contact: usize,
        /// `position` or `frame`.
        field: &'static str,
    },
    /// A contact frame is not a rotation matrix within the stated tolerance.
    #[error(
        "contact {contact}: frame is not a rotation (max |RᵀR − I| = {deviation:.2e}, det R = {det:.4}; \
         tolerance {tolerance:.0e})"
    )]
    NotRotation {
        /// 1-based contact number.
        contact: usize,
        /// Largest absolute entry of RᵀR − I.
        deviation: f64,
        /// Determinant of R.
        det: f64,
        /// [`super::tolerance::FRAME_ORTHONORMALITY`].
        tolerance: f64,
    },
    /// A frame or position has the wrong shape.
    #[error("contact {contact}: {field} must be {expected}")]
    Shape {
        /// 1-based contact number.
        contact: usize,
        /// `position` or `frame`.
        field: &'static str,
        /// What was expected, e.g. "3 rows of 3 numbers".
        expected: &'static str,
    },
    /// The input file is not valid JSON of the expected form.
    #[error("malformed grasp input: {0}")]
    Parse(String),
    /// Exact Coulomb cones were asked for with unit-length wrenches.
    #[error(
        "exact cones are defined with raw wrenches only: scaling a continuum of wrenches to unit \
         length gives a set that is not a second-order cone (use --wrenches raw)"
    )]
    ExactNeedsRaw,
    /// A surface definition violates –(R-3) or is otherwise unusable.
    #[error("surface: {0}")]
    Surface(String),
    /// More contacts or primitive wrenches than the test accepts.
    #[error("{what} = {got}: at most {max} are accepted")]
    TooLarge {
        /// What was counted, e.g. `contacts` or `primitive wrenches (contacts × sides)`.
        what: &'static str,
        /// The count.
        got: usize,
        /// The cap.
        max: usize,
    },
    /// Two contacts are distinct but closer than the grasp's size can resolve.
    #[error(
        "contacts {i} and {j} are {distance:e} apart, less than {resolution:e} of the grasp's \
         size {size:e}: their moments cannot be told apart in double precision, so force \
         closure cannot be decided (merge them, or give the grasp in units that fit it)"
    )]
    Resolution {
        /// 1-based number of the first contact.
        i: usize,
        /// 1-based number of the second contact.
        j: usize,
        /// Their distance.
        distance: f64,
        /// The grasp's size (largest distance of a contact from the centroid).
        size: f64,
        /// [`super::tolerance::POSITION_RESOLUTION`].
        resolution: f64,
    },
    /// The contact positions span more than floating point can hold.
    #[error("the contact positions span more than {max:e}: the grasp's size is not finite")]
    Span {
        /// `f64::MAX`.
        max: f64,
    },
    /// The LP or SOCP solver failed to reach a verdict.
    #[error("solver failed: {0}")]
    Solver(String),
}
