use thiserror::Error;

/// What can be wrong with the input of a planar grasp computation.
///
/// Every variant names the offending input; contacts and control points are
/// numbered from 1 in messages, as the thesis numbers fingers.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlanarError {
    /// μ ≤ 0, or not finite.
    #[error("friction coefficient μ = {mu} must be positive and finite")]
    InvalidFriction {
        /// The offending value.
        mu: f64,
    },
    /// No contacts at all.
    #[error("the contact list is empty")]
    EmptyContacts,
    /// Fewer contacts than the computation needs.
    #[error("{what} needs at least {min} contacts, got {got}")]
    TooFewContacts {
        /// The computation.
        what: &'static str,
        /// The minimum.
        min: usize,
        /// What was given.
        got: usize,
    },
    /// More contacts than the computation supports.
    #[error("{what} supports at most {max} contacts, got {got}")]
    TooManyContacts {
        /// The computation.
        what: &'static str,
        /// The maximum.
        max: usize,
        /// What was given.
        got: usize,
    },
    /// A contact parameter is NaN or infinite.
    #[error("contact {index}: parameter {u} is not finite")]
    NonFiniteContact {
        /// 1-based contact number.
        index: usize,
        /// The offending value.
        u: f64,
    },
    /// A contact parameter lies outside the curve's domain.
    #[error("contact {index}: parameter {u} is outside the curve's domain [{lo}, {hi}]")]
    ContactOutOfDomain {
        /// 1-based contact number.
        index: usize,
        /// The offending value.
        u: f64,
        /// Lower end of the domain.
        lo: f64,
        /// Upper end of the domain.
        hi: f64,
    },
    /// Two contacts at the same place on the object (Def. 7.1 requires `u_i ≠ u_j`).
    #[error("contacts {i} (u = {u_i}) and {j} (u = {u_j}) coincide")]
    CoincidentContacts {
        /// 1-based number of the first contact.
        i: usize,
        /// 1-based number of the second contact.
        j: usize,
        /// Its parameter.
        u_i: f64,
        /// Its parameter.
        u_j: f64,
    },
    /// The curve has no usable tangent or point at a contact (a user curve whose
    /// `p′(u)` vanishes or is not finite there).
    #[error(
        "contact {index}: the curve's point or tangent at u = {u} is zero-length or not finite"
    )]
    DegenerateContact {
        /// 1-based contact number.
        index: usize,
        /// Its parameter.
        u: f64,
    },
    /// A shape parameter (radius, semi-axis, size) is not positive and finite.
    #[error("{what} = {value} must be positive and finite")]
    InvalidShape {
        /// Which parameter.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A uniform cubic B-spline needs at least four control points.
    #[error("a cubic B-spline needs at least 4 control points, got {got}")]
    TooFewControlPoints {
        /// How many were given.
        got: usize,
    },
    /// A control point has a NaN or infinite coordinate.
    #[error("control point {index} ({x}, {y}) is not finite")]
    NonFiniteControlPoint {
        /// 1-based control point number.
        index: usize,
        /// Its x.
        x: f64,
        /// Its y.
        y: f64,
    },
    /// The B-spline's tangent vanishes somewhere, so the normal is undefined.
    #[error("the B-spline's tangent has zero length in segment {segment} at local parameter t = {t:.4} (global u = {u:.4}); repeated control points?")]
    ZeroTangent {
        /// 1-based segment number.
        segment: usize,
        /// Local parameter in [0, 1].
        t: f64,
        /// Global parameter.
        u: f64,
    },
    /// An object specification that cannot be read.
    #[error("object `{spec}`: {reason}")]
    InvalidSpec {
        /// The specification as given.
        spec: String,
        /// What is wrong.
        reason: String,
    },
    /// A grid or option value that cannot be used.
    #[error("{what}: {reason}")]
    InvalidOption {
        /// Which option.
        what: &'static str,
        /// What is wrong.
        reason: String,
    },
}
