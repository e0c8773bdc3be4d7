//! The one floating-point tolerance of the bindings themselves (every numerical
//! decision is the crates' own, with their tolerances).

/// A target pose handed to `Model.ik` is accepted when its rotation block `R` has
/// `|RᵀR − I|_F` at most this (and `det R > 0`): a pose printed to 15 digits passes,
/// a scaled or sheared matrix does not.
pub const POSE_ROTATION: f64 = 1e-9;
