//! Every floating-point tolerance of this crate, in one place (architecture choice 4).
//!
//! Drawings are geometry only; these decide which faces are seen and which solid
//! hides which. Lengths are in the catalog's units (the thesis' modules are of size
//! 1–10).

/// A face is seen when the cosine between its outward normal and the direction
/// towards the viewer exceeds this; faces edge-on to the viewer are left out.
pub const FACING: f64 = 1e-9;

/// A point lies on the outer side of a face's plane (or on it) when its signed
/// distance is at least `-SEPARATION`: a joint's end cap on a link's port face
/// counts as outside the link.
pub const SEPARATION: f64 = 1e-6;

/// The longest edge of a triangle painted in an assembly drawing, as a fraction of
/// the robot's extent (the diagonal of its bounding box): faces are cut finer so
/// that ordering triangles by the depth of their centroids hides surfaces right
/// where pieces meet.
pub const PAINTER_EDGE: f64 = 1.0 / 60.0;

/// The most triangles an assembly drawing cuts its faces into; past it faces are
/// painted as they are.
pub const MAX_TRIANGLES: usize = 4_000_000;

/// The width, in pixels, of the outline a triangle is drawn with in its own
/// colour, which closes the anti-aliased seams between neighbours.
pub const SEAM: f64 = 1.0;
