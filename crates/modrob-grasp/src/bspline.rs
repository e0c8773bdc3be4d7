//! The one uniform cubic B-spline evaluator of the crate (thesis 7.3.1.4, eq. 7.23),
//! shared by the planar boundaries ([`crate::planar::BSpline`]) and the profile and
//! section curves of spherical-product surfaces ([`crate::spatial::Curve::Bspline`],
//! eqs. 7.25–7.27).
//!
//! A spline of k control points P_0 … P_{k−1} has one global parameter u that
//! accumulates the local parameters t ∈ [0, 1] of its segments. An *open* spline has
//! k − 3 segments on u ∈ [0, k − 3] (segment i uses P_i … P_{i+3}); a *closed* one has
//! k segments on the period [0, k) (indices modulo k). Segment i is the cubic
//! p_i(t) = a_i t³ + b_i t² + c_i t + d_i of eq. (7.23), with
//!
//! ```text
//! a = (−P_i + 3P_{i+1} − 3P_{i+2} + P_{i+3}) / 6,   b = (3P_i − 6P_{i+1} + 3P_{i+2}) / 6,
//! c = (P_{i+2} − P_i) / 2,                           d = (P_i + 4P_{i+1} + P_{i+2}) / 6.
//! ```

use nalgebra::Vector2;

/// Why a control polygon cannot make a uniform cubic B-spline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BsplineError {
    /// Fewer control points than a cubic segment needs.
    TooFewControlPoints {
        /// Control points given.
        got: usize,
        /// The least number accepted (4 open, 3 closed).
        need: usize,
    },
    /// A control point has a NaN or infinite coordinate.
    NonFinite {
        /// 1-based index of the control point.
        index: usize,
        /// Its coordinates.
        x: f64,
        /// See `x`.
        y: f64,
    },
    /// A control point so large that the segment coefficients of (7.23), sums of up
    /// to eight times its coordinates, overflow.
    TooLarge {
        /// 1-based index of the control point.
        index: usize,
        /// Its coordinates.
        x: f64,
        /// See `x`.
        y: f64,
    },
}

/// The largest control-point coordinate magnitude accepted: the coefficients of
/// (7.23) combine up to eight coordinates (`|−p₀ + 3p₁ − 3p₂ + p₃| ≤ 8 max`).
pub const MAX_COORDINATE: f64 = f64::MAX / 8.0;

impl std::fmt::Display for BsplineError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BsplineError::TooFewControlPoints { got, need } => write!(
                f,
                "a uniform cubic B-spline needs at least {need} control points, got {got}"
            ),
            BsplineError::NonFinite { index, x, y } => {
                write!(f, "control point {index} = ({x}, {y}) is not finite")
            }
            BsplineError::TooLarge { index, x, y } => write!(
                f,
                "control point {index} = ({x:e}, {y:e}) is too large: the spline's coefficients \
                 would overflow (at most {MAX_COORDINATE:e} per coordinate)"
            ),
        }
    }
}

impl std::error::Error for BsplineError {}

/// Serde helper for control polygons written as `[[x, y], …]`: every point must
/// have exactly two numbers. (A `[f64; 2]` field alone would let some formats drop a
/// third number silently.) The error names the 1-based point and what it holds.
pub fn deserialize_points<'de, D>(deserializer: D) -> Result<Vec<[f64; 2]>, D::Error>
where
    D: serde::Deserializer<'de>,
{
    use serde::de::Error;
    let rows: Vec<Vec<f64>> = serde::Deserialize::deserialize(deserializer)?;
    rows.iter()
        .enumerate()
        .map(|(i, r)| match r.as_slice() {
            [x, y] => Ok([*x, *y]),
            _ => Err(D::Error::custom(format!(
                "control point {} is {r:?}: {} numbers, expected 2 ([x, y])",
                i + 1,
                r.len()
            ))),
        })
        .collect()
}

/// A uniform cubic B-spline curve in the plane, open or closed, with the segment
/// coefficients of eq. (7.23) precomputed.
#[derive(Debug, Clone, PartialEq)]
pub struct UniformCubic {
    control: Vec<Vector2<f64>>,
    closed: bool,
    coeffs: Vec<[Vector2<f64>; 4]>,
}

impl UniformCubic {
    /// Builds the spline of the control polygon `points`: open (at least 4 points,
    /// `points.len() − 3` segments) or closed (at least 3 points, `points.len()`
    /// segments). Control points must be finite.
    pub fn new(points: &[[f64; 2]], closed: bool) -> Result<Self, BsplineError> {
        let need = if closed { 3 } else { 4 };
        if points.len() < need {
            return Err(BsplineError::TooFewControlPoints {
                got: points.len(),
                need,
            });
        }
        for (i, p) in points.iter().enumerate() {
            if !(p[0].is_finite() && p[1].is_finite()) {
                return Err(BsplineError::NonFinite {
                    index: i + 1,
                    x: p[0],
                    y: p[1],
                });
            }
            if p[0].abs() > MAX_COORDINATE || p[1].abs() > MAX_COORDINATE {
                return Err(BsplineError::TooLarge {
                    index: i + 1,
                    x: p[0],
                    y: p[1],
                });
            }
        }
        let control: Vec<Vector2<f64>> = points.iter().map(|p| Vector2::new(p[0], p[1])).collect();
        let k = control.len();
        let segments = if closed { k } else { k - 3 };
        let coeffs = (0..segments)
            .map(|i| {
                let p = |j: usize| control[(i + j) % k];
                let (p0, p1, p2, p3) = (p(0), p(1), p(2), p(3));
                [
                    (-p0 + p1 * 3.0 - p2 * 3.0 + p3) / 6.0,
                    (p0 * 3.0 - p1 * 6.0 + p2 * 3.0) / 6.0,
                    (p2 - p0) / 2.0,
                    (p0 + p1 * 4.0 + p2) / 6.0,
                ]
            })
            .collect();
        Ok(Self {
            control,
            closed,
            coeffs,
        })
    }

    /// Whether the spline is closed (periodic).
    pub fn is_closed(&self) -> bool {
        self.closed
    }

    /// The number of segments, which is also the length of the parameter domain.
    pub fn segments(&self) -> usize {
        self.coeffs.len()
    }

    /// The control points, in order.
    pub fn control_points(&self) -> &[Vector2<f64>] {
        &self.control
    }

    /// Eq. (7.23): `[a_i, b_i, c_i, d_i]` of every segment, in order.
    pub fn coefficients(&self) -> &[[Vector2<f64>; 4]] {
        &self.coeffs
    }

    /// Eq. (7.23): `[a_i, b_i, c_i, d_i]` of segment `i` (0-based).
    pub fn segment_coefficients(&self, i: usize) -> Option<[Vector2<f64>; 4]> {
        self.coeffs.get(i).copied()
    }

    /// The segment and local parameter t ∈ [0, 1] of a global u: clamped to the
    /// domain of an open spline, wrapped onto the period of a closed one.
    pub fn locate(&self, u: f64) -> (usize, f64) {
        let n = self.coeffs.len();
        let u = if self.closed {
            u.rem_euclid(n as f64)
        } else {
            u.clamp(0.0, n as f64)
        };
        let i = (u.floor() as usize).min(n - 1);
        (i, u - i as f64)
    }

    /// p(u).
    pub fn point(&self, u: f64) -> Vector2<f64> {
        let (i, t) = self.locate(u);
        let [a, b, c, d] = &self.coeffs[i];
        ((a * t + b) * t + c) * t + d
    }

    /// p′(u).
    pub fn derivative(&self, u: f64) -> Vector2<f64> {
        let (i, t) = self.locate(u);
        let [a, b, c, _] = &self.coeffs[i];
        (a * (3.0 * t) + b * 2.0) * t + c
    }

    /// p″(u).
    pub fn second_derivative(&self, u: f64) -> Vector2<f64> {
        let (i, t) = self.locate(u);
        let [a, b, _, _] = &self.coeffs[i];
        a * (6.0 * t) + b * 2.0
    }

    /// p(u) and p′(u) together (one segment lookup).
    pub fn point_and_derivative(&self, u: f64) -> (Vector2<f64>, Vector2<f64>) {
        let (i, t) = self.locate(u);
        let [a, b, c, d] = &self.coeffs[i];
        (
            ((a * t + b) * t + c) * t + d,
            (a * (3.0 * t) + b * 2.0) * t + c,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The coefficient form (7.23) agrees with the basis-function form
    /// Σ_k B_k(t) P_{i+k} of the uniform cubic B-spline, and its derivative with a
    /// central difference.
    #[test]
    fn coefficients_match_the_basis_functions() {
        let pts = [[0.0, 0.0], [1.0, 2.0], [3.0, 1.5], [4.0, -1.0], [2.0, -2.0]];
        for closed in [false, true] {
            let s = UniformCubic::new(&pts, closed).unwrap();
            assert_eq!(s.segments(), if closed { 5 } else { 2 });
            for step in 0..40 {
                // Cell centres: the differences below stay inside the domain.
                let u = s.segments() as f64 * (step as f64 + 0.5) / 40.0;
                let (i, t) = s.locate(u);
                let b = [
                    (1.0 - t).powi(3) / 6.0,
                    (3.0 * t.powi(3) - 6.0 * t * t + 4.0) / 6.0,
                    (-3.0 * t.powi(3) + 3.0 * t * t + 3.0 * t + 1.0) / 6.0,
                    t.powi(3) / 6.0,
                ];
                let mut p = Vector2::zeros();
                for (k, bk) in b.iter().enumerate() {
                    let c = pts[(i + k) % pts.len()];
                    p += Vector2::new(c[0], c[1]) * *bk;
                }
                assert!((s.point(u) - p).norm() < 1e-12, "u = {u}");
                let h = 1e-6;
                let fd = (s.point(u + h) - s.point(u - h)) / (2.0 * h);
                assert!((s.derivative(u) - fd).norm() < 1e-6, "u = {u}");
                let fd2 = (s.derivative(u + h) - s.derivative(u - h)) / (2.0 * h);
                assert!((s.second_derivative(u) - fd2).norm() < 1e-5, "u = {u}");
                let (q, d) = s.point_and_derivative(u);
                assert_eq!((q, d), (s.point(u), s.derivative(u)));
            }
        }
    }

    #[test]
    fn domain_is_clamped_or_wrapped() {
        let pts = [[0.0, 0.0], [1.0, 1.0], [2.0, 0.0], [3.0, 1.0]];
        let open = UniformCubic::new(&pts, false).unwrap();
        assert_eq!(open.point(-1.0), open.point(0.0));
        assert_eq!(open.point(7.0), open.point(1.0));
        let closed = UniformCubic::new(&pts, true).unwrap();
        assert!((closed.point(4.25) - closed.point(0.25)).norm() < 1e-12);
        assert!((closed.point(-0.75) - closed.point(3.25)).norm() < 1e-12);
    }

    #[test]
    fn bad_polygons_are_errors() {
        assert_eq!(
            UniformCubic::new(&[[0.0, 0.0]; 3], false),
            Err(BsplineError::TooFewControlPoints { got: 3, need: 4 })
        );
        assert_eq!(
            UniformCubic::new(&[[0.0, 0.0]; 2], true),
            Err(BsplineError::TooFewControlPoints { got: 2, need: 3 })
        );
        let e = UniformCubic::new(&[[0.0, 0.0], [1.0, f64::NAN], [2.0, 0.0]], true).unwrap_err();
        assert!(matches!(e, BsplineError::NonFinite { index: 2, .. }));
        assert!(e.to_string().contains("control point 2"));
    }
}
