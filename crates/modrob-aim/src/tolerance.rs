//! Every floating-point tolerance of this crate, in one place.
//!
//! Geometry is the only floating-point part of modrob-aim (architecture choice 4);
//! counts and groups are exact. Lengths are compared relative to the size of the link
//! (`max(1, largest port distance from the centre)`), so a catalog in millimetres
//! behaves like one in metres.

/// Two positions or directions are equal when they differ by less than this, relative
/// to the link's size.
pub const GEOMETRY: f64 = 1e-9;

/// A port normal (or key) is accepted, and normalised, when its length is within this
/// of 1; beyond it the catalog is refused.
pub const UNIT_LENGTH: f64 = 1e-6;

/// A key counts as perpendicular to its normal when `|key · normal|` is below this.
pub const PERPENDICULAR: f64 = 1e-6;

/// Two ports closer than this (relative to the link's size) are coincident.
pub const COINCIDENT: f64 = 1e-6;

/// Vectors with a cross product smaller than this (relative) are treated as parallel
/// when building candidate rotations.
pub const PARALLEL: f64 = 1e-6;

/// An inertia tensor counts as symmetric when its asymmetric entries differ by less
/// than this, relative to `1 + |I|` (catalogs and module databases alike).
pub const INERTIA_SYMMETRY: f64 = 1e-9;

/// An inertia tensor counts as positive semi-definite when no eigenvalue is below
/// minus this, relative to `1 + |I|`.
pub const INERTIA_DEFINITE: f64 = 1e-12;
