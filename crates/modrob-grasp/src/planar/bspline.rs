//! Uniform cubic B-spline boundaries (7.3.1.4, eq. 7.23), closed and open: the
//! planar object boundary over the crate's one evaluator [`crate::bspline::UniformCubic`].

use super::{curve::PlanarCurve, tolerance, PlanarError};
use crate::bspline::{BsplineError, UniformCubic};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// A uniform cubic B-spline curve of `n` segments with one global parameter
/// `u ∈ [0, n]` accumulating the local parameters `t_i ∈ [0, 1]` (7.3.1.4).
///
/// A closed spline of `m ≥ 4` control points has `m` segments (segment `i` uses
/// points `i, …, i+3` modulo `m`); an open one has `m − 3`. Segment `i` is the cubic
/// `p_i(t) = a_i t³ + b_i t² + c_i t + d_i` (7.23).
///
/// The object lies to the left of increasing `u`: for a closed spline the
/// orientation is read off its signed area (clockwise control polygons are fine);
/// for an open arc it is given ([`BSpline::open_with_side`]).
#[derive(Debug, Clone, PartialEq)]
pub struct BSpline {
    /// The curve itself (control points and the coefficients of 7.23).
    spline: UniformCubic,
    orientation: f64,
    size: f64,
    centre: Vector2<f64>,
}

/// The TOML form of a B-spline object (`bspline:FILE.toml` on the command line).
///
/// ```toml
/// closed = true
/// control_points = [[0.0, -1.0], [0.9, -0.8], [0.3, 0.0], [0.9, 0.8]]
/// # open arcs only: which side of increasing u the object lies on
/// object_side = "left"
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BSplineFile {
    /// Whether the curve is closed.
    pub closed: bool,
    /// Control points `[x, y]`, in order (exactly two numbers each).
    #[serde(deserialize_with = "crate::bspline::deserialize_points")]
    pub control_points: Vec<[f64; 2]>,
    /// `"left"` (default) or `"right"`: the side of an open arc the object lies on.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub object_side: Option<String>,
}

impl BSpline {
    /// A closed uniform cubic B-spline through the control polygon `points`.
    pub fn closed(points: &[[f64; 2]]) -> Result<Self, PlanarError> {
        Self::build(points, true, 1.0)
    }
    /// An open uniform cubic B-spline; the object lies to the left of increasing `u`.
    pub fn open(points: &[[f64; 2]]) -> Result<Self, PlanarError> {
        Self::build(points, false, 1.0)
    }
    /// An open B-spline with the object on the left (`true`) or right of increasing `u`.
    pub fn open_with_side(points: &[[f64; 2]], object_on_left: bool) -> Result<Self, PlanarError> {
        Self::build(points, false, if object_on_left { 1.0 } else { -1.0 })
    }
    /// Reads the TOML form ([`BSplineFile`]).
    pub fn from_toml(text: &str) -> Result<Self, PlanarError> {
        let file: BSplineFile = toml::from_str(text).map_err(|e| {
            // The parser's own text quotes the offending line, which in a one-line
            // file of megabytes is megabytes: give its message and the line number.
            let line = e.span().map_or(1, |s| {
                1 + text.as_bytes()[..s.start.min(text.len())]
                    .iter()
                    .filter(|&&b| b == b'\n')
                    .count()
            });
            PlanarError::InvalidSpec {
                spec: "bspline".into(),
                reason: format!("line {line}: {}", e.message().trim()),
            }
        })?;
        Self::from_file(&file)
    }
    /// Builds from the deserialised file form.
    pub fn from_file(file: &BSplineFile) -> Result<Self, PlanarError> {
        let left = match file.object_side.as_deref() {
            None | Some("left") => true,
            Some("right") => false,
            Some(other) => {
                return Err(PlanarError::InvalidSpec {
                    spec: "bspline".into(),
                    reason: format!("object_side must be \"left\" or \"right\", got \"{other}\""),
                })
            }
        };
        if file.closed {
            Self::closed(&file.control_points)
        } else {
            Self::open_with_side(&file.control_points, left)
        }
    }
    /// The file form of this spline.
    pub fn to_file(&self) -> BSplineFile {
        BSplineFile {
            closed: self.spline.is_closed(),
            control_points: self.control_points().iter().map(|p| [p.x, p.y]).collect(),
            object_side: (!self.spline.is_closed() && self.orientation < 0.0)
                .then(|| "right".to_string()),
        }
    }

    fn build(points: &[[f64; 2]], closed: bool, side: f64) -> Result<Self, PlanarError> {
        // The planar boundary asks for four control points either way.
        if points.len() < 4 {
            return Err(PlanarError::TooFewControlPoints { got: points.len() });
        }
        let spline = UniformCubic::new(points, closed).map_err(|e| match e {
            BsplineError::TooFewControlPoints { got, .. } => {
                PlanarError::TooFewControlPoints { got }
            }
            BsplineError::NonFinite { index, x, y } => {
                PlanarError::NonFiniteControlPoint { index, x, y }
            }
            e @ BsplineError::TooLarge { .. } => PlanarError::InvalidSpec {
                spec: "bspline".into(),
                reason: e.to_string(),
            },
        })?;
        let control = spline.control_points();
        let (mut lo, mut hi) = (control[0], control[0]);
        for p in control {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        // The bounding box's centre and half diagonal, in halves so that a box of
        // any finite extent has a finite size.
        let centre = lo / 2.0 + hi / 2.0;
        let size = super::curve::norm(hi / 2.0 - lo / 2.0).max(f64::MIN_POSITIVE);
        let mut s = BSpline {
            spline,
            orientation: 1.0,
            size,
            centre,
        };
        s.check_regular()?;
        s.orientation = if closed {
            if s.signed_area() >= 0.0 {
                1.0
            } else {
                -1.0
            }
        } else {
            side
        };
        Ok(s)
    }

    /// Rejects a spline whose tangent vanishes anywhere (a cusp or repeated points).
    fn check_regular(&self) -> Result<(), PlanarError> {
        let eps = tolerance::ZERO_TANGENT * self.size;
        for (i, [a, b, c, _]) in self.spline.coefficients().iter().enumerate() {
            // p'(t) = 3a t² + 2b t + c; look at the ends, the roots of each
            // component, and a dense sample.
            let mut ts: Vec<f64> = (0..=32).map(|k| k as f64 / 32.0).collect();
            for comp in 0..2 {
                ts.extend(quadratic_roots(3.0 * a[comp], 2.0 * b[comp], c[comp]));
            }
            for t in ts.into_iter().filter(|t| (0.0..=1.0).contains(t)) {
                let d = a * (3.0 * t * t) + b * (2.0 * t) + c;
                if super::curve::norm(d) <= eps {
                    return Err(PlanarError::ZeroTangent {
                        segment: i + 1,
                        t,
                        u: i as f64 + t,
                    });
                }
            }
        }
        Ok(())
    }

    /// Signed area enclosed (positive for a counter-clockwise closed curve), by
    /// Gauss–Legendre quadrature of `½∮(x dy − y dx)`, exact for the cubic pieces.
    pub fn signed_area(&self) -> f64 {
        const G: [(f64, f64); 4] = [
            (0.069_431_844_202_973_71, 0.173_927_422_568_726_93),
            (0.330_009_478_207_571_9, 0.326_072_577_431_273_07),
            (0.669_990_521_792_428_1, 0.326_072_577_431_273_07),
            (0.930_568_155_797_026_3, 0.173_927_422_568_726_93),
        ];
        let mut area = 0.0;
        for s in 0..self.segments() {
            for &(t, w) in &G {
                let p = self.point(s as f64 + t);
                let d = self.derivative(s as f64 + t);
                area += w * 0.5 * (p.x * d.y - p.y * d.x);
            }
        }
        area
    }

    /// The number of segments `n` (the domain is `[0, n]`).
    pub fn segments(&self) -> usize {
        self.spline.segments()
    }
    /// The control points.
    pub fn control_points(&self) -> &[Vector2<f64>] {
        self.spline.control_points()
    }
    /// Eq. (7.23): the coefficients `[a_i, b_i, c_i, d_i]` of segment `i` (0-based).
    pub fn segment_coefficients(&self, i: usize) -> Option<[Vector2<f64>; 4]> {
        self.spline.segment_coefficients(i)
    }
    /// The shared evaluator underneath.
    pub fn spline(&self) -> &UniformCubic {
        &self.spline
    }
}

fn quadratic_roots(a: f64, b: f64, c: f64) -> Vec<f64> {
    if a.abs() < 1e-300 {
        if b.abs() < 1e-300 {
            return vec![];
        }
        return vec![-c / b];
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        // The component has no root, but its extremum is where |p'| can be least.
        return vec![-b / (2.0 * a)];
    }
    let s = disc.sqrt();
    vec![(-b - s) / (2.0 * a), (-b + s) / (2.0 * a)]
}

impl PlanarCurve for BSpline {
    fn domain(&self) -> (f64, f64) {
        (0.0, self.segments() as f64)
    }
    fn is_closed(&self) -> bool {
        self.spline.is_closed()
    }
    fn point(&self, u: f64) -> Vector2<f64> {
        self.spline.point(u)
    }
    fn derivative(&self, u: f64) -> Vector2<f64> {
        self.spline.derivative(u)
    }
    fn second_derivative(&self, u: f64) -> Vector2<f64> {
        self.spline.second_derivative(u)
    }
    fn size(&self) -> f64 {
        self.size
    }
    fn centre(&self) -> Vector2<f64> {
        self.centre
    }
    fn orientation(&self) -> f64 {
        self.orientation
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SQUARE: [[f64; 2]; 4] = [[1.0, -1.0], [1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0]];

    #[test]
    fn closed_spline_is_c2_at_knots_and_periodic() {
        let s = BSpline::closed(&SQUARE).unwrap();
        assert_eq!(s.domain(), (0.0, 4.0));
        for k in 0..4 {
            let u = k as f64;
            let e = 1e-9;
            assert!((s.point(u - e) - s.point(u + e)).norm() < 1e-8);
            assert!((s.derivative(u - e) - s.derivative(u + e)).norm() < 1e-7);
            assert!((s.second_derivative(u - e) - s.second_derivative(u + e)).norm() < 1e-6);
        }
        assert!((s.point(0.0) - s.point(4.0)).norm() < 1e-12);
        // The knot point is (P0 + 4 P1 + P2) / 6.
        let p = s.point(0.0);
        assert!(
            (p - (Vector2::new(1.0, -1.0) + Vector2::new(4.0, 4.0) + Vector2::new(-1.0, 1.0))
                / 6.0)
                .norm()
                < 1e-12
        );
        assert!(s.signed_area() > 0.0);
        assert_eq!(s.orientation(), 1.0);
    }

    #[test]
    fn clockwise_polygon_flips_orientation_so_normals_stay_outward() {
        let mut cw = SQUARE;
        cw.reverse();
        let s = BSpline::closed(&cw).unwrap();
        assert_eq!(s.orientation(), -1.0);
        for k in 0..16 {
            let u = k as f64 * 0.25;
            // Outward: the normal points away from the centroid (origin).
            assert!(s.outward_normal(u).dot(&s.point(u)) > 0.0);
            assert!(s.curvature(u) > 0.0);
        }
    }

    #[test]
    fn open_spline_has_m_minus_3_segments() {
        let pts = [[0.0, 0.0], [1.0, 1.0], [2.0, 0.0], [3.0, 1.0], [4.0, 0.0]];
        let s = BSpline::open(&pts).unwrap();
        assert_eq!(s.segments(), 2);
        assert!(!s.is_closed());
        assert!(s.check_contact(1, 2.5).is_err());
        assert!(s.check_contact(1, 2.0).is_ok());
    }

    #[test]
    fn bad_splines_are_errors() {
        assert_eq!(
            BSpline::closed(&SQUARE[..3]),
            Err(PlanarError::TooFewControlPoints { got: 3 })
        );
        assert!(matches!(
            BSpline::closed(&[[0.0, 0.0], [f64::NAN, 1.0], [1.0, 1.0], [1.0, 0.0]]),
            Err(PlanarError::NonFiniteControlPoint { index: 2, .. })
        ));
        // Three equal control points in a row give a zero tangent.
        let rep = [[0.0, 0.0], [1.0, 1.0], [1.0, 1.0], [1.0, 1.0], [2.0, 0.0]];
        assert!(matches!(
            BSpline::open(&rep),
            Err(PlanarError::ZeroTangent { .. })
        ));
        assert!(BSpline::from_toml("closed = true\ncontrol_points = [[0,0]]").is_err());
        assert!(BSpline::from_toml("closed = 3").is_err());
        // Three or five numbers per point are refused, not truncated.
        for bad in ["[1, 1, 5]", "[1, 1, 5, 6, 7]", "[1]"] {
            let e = BSpline::from_toml(&format!(
                "closed = true\ncontrol_points = [[1, -1], {bad}, [-1, 1], [-1, -1]]"
            ))
            .unwrap_err()
            .to_string();
            assert!(
                e.contains("control point 2") && e.contains("expected 2"),
                "{e}"
            );
        }
    }

    #[test]
    fn toml_round_trip() {
        let s = BSpline::closed(&SQUARE).unwrap();
        let text = toml::to_string(&s.to_file()).unwrap();
        assert_eq!(BSpline::from_toml(&text).unwrap(), s);
    }
}
