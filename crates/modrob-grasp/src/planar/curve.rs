//! Boundary curves of planar objects (7.1)–(7.2) and contact spaces (Defs. 7.1, 7.2).

use super::{tolerance, PlanarError};
use nalgebra::Vector2;
use std::f64::consts::TAU;

/// A smooth planar boundary curve `p(u)`, `u` in [`domain`](Self::domain) (7.1).
///
/// Implement the three derivatives; tangents, normals, curvature and contact
/// checks follow. The curve must be regular (`p′(u) ≠ 0`) and 1-to-1. By default
/// the object lies to the *left* of increasing `u` (a closed curve runs
/// counter-clockwise); return `-1.0` from [`orientation`](Self::orientation)
/// otherwise. Closed curves are periodic: the library wraps `u` into the domain
/// before calling the three required methods.
pub trait PlanarCurve: Sync {
    /// The parameter interval `[lo, hi]`. For a closed curve `p(lo) = p(hi)`.
    fn domain(&self) -> (f64, f64);
    /// Whether the curve is closed (`u ∈ S¹`) or an open arc.
    fn is_closed(&self) -> bool;
    /// `p(u)` (7.1).
    fn point(&self, u: f64) -> Vector2<f64>;
    /// `p′(u)`.
    fn derivative(&self, u: f64) -> Vector2<f64>;
    /// `p″(u)`.
    fn second_derivative(&self, u: f64) -> Vector2<f64>;
    /// A length that sets the curve's scale (for relative tolerances and the
    /// normalised moments of the force-closure tests), e.g. the radius of a disk
    /// about [`centre`](Self::centre) that bounds the curve. Must be positive and
    /// finite.
    fn size(&self) -> f64;
    /// A point that sets the curve's position: moments are taken about it, in units
    /// of [`size`](Self::size), before any sign test (so a grasp is decided the same
    /// wherever the object lies and however large it is). The origin by default.
    fn centre(&self) -> Vector2<f64> {
        Vector2::zeros()
    }
    /// `+1` if the object lies to the left of increasing `u`, `-1` if to the right.
    fn orientation(&self) -> f64 {
        1.0
    }

    /// The period of a closed curve (`hi − lo`), `None` for an open one.
    fn period(&self) -> Option<f64> {
        let (lo, hi) = self.domain();
        self.is_closed().then_some(hi - lo)
    }
    /// `u` wrapped into `[lo, hi)` for a closed curve, unchanged for an open one.
    fn wrap(&self, u: f64) -> f64 {
        let (lo, hi) = self.domain();
        if self.is_closed() {
            lo + (u - lo).rem_euclid(hi - lo)
        } else {
            u
        }
    }
    /// Eq. (7.2): the unit tangent `t(u) = p′(u)/‖p′(u)‖ = [x̂, ŷ]`.
    fn tangent(&self, u: f64) -> Vector2<f64> {
        unit(self.derivative(u))
    }
    /// The unit outward normal `n⁺(u) = [ŷ, −x̂]` (errata 10b; the thesis' `[−ŷ, x̂]`
    /// points inward for a counter-clockwise curve), times [`orientation`](Self::orientation).
    fn outward_normal(&self, u: f64) -> Vector2<f64> {
        let t = self.tangent(u);
        Vector2::new(t.y, -t.x) * self.orientation()
    }
    /// The unit inward normal `n⁻(u) = −n⁺(u)`.
    fn inward_normal(&self, u: f64) -> Vector2<f64> {
        -self.outward_normal(u)
    }
    /// Signed curvature, positive where the object is locally convex.
    fn curvature(&self, u: f64) -> f64 {
        let d = self.derivative(u);
        let dd = self.second_derivative(u);
        let n = norm(d);
        if (NORM_SAFE_MIN..=NORM_SAFE_MAX).contains(&n) {
            self.orientation() * (d.x * dd.y - d.y * dd.x) / n.powi(3)
        } else {
            // ((d/n) ⊗ (dd/n)) / n: no overflow or underflow of n³.
            let (t, k) = (d / n, dd / n);
            self.orientation() * (t.x * k.y - t.y * k.x) / n
        }
    }
    /// Checks one contact parameter (1-based `index` for messages) and returns it
    /// wrapped into the domain.
    fn check_contact(&self, index: usize, u: f64) -> Result<f64, PlanarError> {
        if !u.is_finite() {
            return Err(PlanarError::NonFiniteContact { index, u });
        }
        let (lo, hi) = self.domain();
        let slack = tolerance::DOMAIN * (hi - lo).abs().max(1.0);
        if u < lo - slack || u > hi + slack {
            return Err(PlanarError::ContactOutOfDomain { index, u, lo, hi });
        }
        Ok(if self.is_closed() {
            self.wrap(u)
        } else {
            u.clamp(lo, hi)
        })
    }
}

impl<C: PlanarCurve + ?Sized> PlanarCurve for &C {
    fn domain(&self) -> (f64, f64) {
        (**self).domain()
    }
    fn is_closed(&self) -> bool {
        (**self).is_closed()
    }
    fn point(&self, u: f64) -> Vector2<f64> {
        (**self).point(u)
    }
    fn derivative(&self, u: f64) -> Vector2<f64> {
        (**self).derivative(u)
    }
    fn second_derivative(&self, u: f64) -> Vector2<f64> {
        (**self).second_derivative(u)
    }
    fn size(&self) -> f64 {
        (**self).size()
    }
    fn centre(&self) -> Vector2<f64> {
        (**self).centre()
    }
    fn orientation(&self) -> f64 {
        (**self).orientation()
    }
}

/// Norms in this range are computed directly; outside it the vector is first
/// scaled by its largest component, so that squaring neither overflows (lengths
/// above ~1e154) nor underflows (below ~1e-154).
const NORM_SAFE_MIN: f64 = 1e-150;
/// See [`NORM_SAFE_MIN`].
const NORM_SAFE_MAX: f64 = 1e150;

/// `‖v‖` without overflow or underflow (`v` finite).
pub(crate) fn norm<const D: usize>(v: nalgebra::SVector<f64, D>) -> f64 {
    let n = v.norm();
    if (NORM_SAFE_MIN..=NORM_SAFE_MAX).contains(&n) {
        return n;
    }
    let m = v.amax();
    if m == 0.0 || !m.is_finite() {
        return n;
    }
    (v / m).norm() * m
}

/// `v / ‖v‖` without overflow or underflow in `‖v‖`; NaN for a zero vector.
pub(crate) fn unit<const D: usize>(v: nalgebra::SVector<f64, D>) -> nalgebra::SVector<f64, D> {
    let n = v.norm();
    if (NORM_SAFE_MIN..=NORM_SAFE_MAX).contains(&n) {
        return v / n;
    }
    let m = v.amax();
    if m == 0.0 || !m.is_finite() {
        return v / n;
    }
    let s = v / m;
    s / s.norm()
}

/// Checks a friction coefficient: μ must be positive and finite.
pub fn check_friction(mu: f64) -> Result<f64, PlanarError> {
    if mu.is_finite() && mu > 0.0 {
        Ok(mu)
    } else {
        Err(PlanarError::InvalidFriction { mu })
    }
}

fn check_positive(what: &'static str, value: f64) -> Result<f64, PlanarError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(PlanarError::InvalidShape { what, value })
    }
}

/// A disk of radius `r` about the origin: `θ ↦ (r cos θ, r sin θ)`, `θ ∈ [0, 2π]`
/// (Example 7.14).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Disk {
    r: f64,
}

impl Disk {
    /// A disk of radius `r > 0`.
    pub fn new(r: f64) -> Result<Self, PlanarError> {
        Ok(Disk {
            r: check_positive("disk radius", r)?,
        })
    }
    /// The radius.
    pub fn radius(&self) -> f64 {
        self.r
    }
}

impl PlanarCurve for Disk {
    fn domain(&self) -> (f64, f64) {
        (0.0, TAU)
    }
    fn is_closed(&self) -> bool {
        true
    }
    fn point(&self, u: f64) -> Vector2<f64> {
        Vector2::new(self.r * u.cos(), self.r * u.sin())
    }
    fn derivative(&self, u: f64) -> Vector2<f64> {
        Vector2::new(-self.r * u.sin(), self.r * u.cos())
    }
    fn second_derivative(&self, u: f64) -> Vector2<f64> {
        -self.point(u)
    }
    fn size(&self) -> f64 {
        self.r
    }
}

/// An ellipse `u ↦ (a cos u, b sin u)`, `u ∈ [0, 2π]` (Example 7.11 uses a = 4, b = 2.5).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Ellipse {
    a: f64,
    b: f64,
}

impl Ellipse {
    /// An ellipse with semi-axes `a, b > 0` along x and y.
    pub fn new(a: f64, b: f64) -> Result<Self, PlanarError> {
        Ok(Ellipse {
            a: check_positive("ellipse semi-axis a", a)?,
            b: check_positive("ellipse semi-axis b", b)?,
        })
    }
    /// The semi-axes `(a, b)`.
    pub fn semi_axes(&self) -> (f64, f64) {
        (self.a, self.b)
    }
}

impl PlanarCurve for Ellipse {
    fn domain(&self) -> (f64, f64) {
        (0.0, TAU)
    }
    fn is_closed(&self) -> bool {
        true
    }
    fn point(&self, u: f64) -> Vector2<f64> {
        Vector2::new(self.a * u.cos(), self.b * u.sin())
    }
    fn derivative(&self, u: f64) -> Vector2<f64> {
        Vector2::new(-self.a * u.sin(), self.b * u.cos())
    }
    fn second_derivative(&self, u: f64) -> Vector2<f64> {
        -self.point(u)
    }
    fn size(&self) -> f64 {
        self.a.max(self.b)
    }
}

/// The n-contact configuration space C_n of a curve (Def. 7.2, eq. 7.3): n-tuples of
/// contact parameters off the diagonals Δ_ij.
#[derive(Debug, Clone, Copy)]
pub struct ContactSpace<'c, C: PlanarCurve + ?Sized> {
    curve: &'c C,
    n: usize,
}

impl<'c, C: PlanarCurve + ?Sized> ContactSpace<'c, C> {
    /// C_n of `curve`, `n ≥ 1`.
    pub fn new(curve: &'c C, n: usize) -> Result<Self, PlanarError> {
        if n == 0 {
            return Err(PlanarError::EmptyContacts);
        }
        Ok(ContactSpace { curve, n })
    }
    /// The number of contacts n.
    pub fn fingers(&self) -> usize {
        self.n
    }
    /// The curve.
    pub fn curve(&self) -> &'c C {
        self.curve
    }
    /// Def. 7.1: checks that `q` is a contact configuration — `n` finite parameters
    /// in the domain, pairwise distinct (off every Δ_ij) — and returns it wrapped.
    pub fn check(&self, q: &[f64]) -> Result<Vec<f64>, PlanarError> {
        if q.is_empty() {
            return Err(PlanarError::EmptyContacts);
        }
        if q.len() != self.n {
            return Err(PlanarError::InvalidOption {
                what: "contact configuration",
                reason: format!("C_{} needs {} contacts, got {}", self.n, self.n, q.len()),
            });
        }
        check_grasp(self.curve, q)
    }
    /// Whether `q` lies in C_n (see [`check`](Self::check)).
    pub fn contains(&self, q: &[f64]) -> bool {
        self.check(q).is_ok()
    }
}

/// Checks a grasp of any size on `curve`: finite, in the domain, pairwise distinct
/// contacts (Def. 7.1). Returns the parameters wrapped into the domain.
pub(crate) fn check_grasp<C: PlanarCurve + ?Sized>(
    curve: &C,
    q: &[f64],
) -> Result<Vec<f64>, PlanarError> {
    if q.is_empty() {
        return Err(PlanarError::EmptyContacts);
    }
    let w = q
        .iter()
        .enumerate()
        .map(|(i, &u)| curve.check_contact(i + 1, u))
        .collect::<Result<Vec<_>, _>>()?;
    let pts: Vec<_> = w.iter().map(|&u| curve.point(u)).collect();
    for (i, (&u, p)) in w.iter().zip(&pts).enumerate() {
        let d = curve.derivative(u);
        let ok = p.iter().all(|x| x.is_finite())
            && d.iter().all(|x| x.is_finite())
            && norm(d) > tolerance::ZERO_TANGENT * curve.size();
        if !ok {
            return Err(PlanarError::DegenerateContact {
                index: i + 1,
                u: q[i],
            });
        }
    }
    let eps = tolerance::COINCIDENT * curve.size();
    for i in 0..w.len() {
        for j in i + 1..w.len() {
            // Halves: the difference of two points of a huge curve stays finite.
            if norm(pts[i] / 2.0 - pts[j] / 2.0) <= eps / 2.0 {
                return Err(PlanarError::CoincidentContacts {
                    i: i + 1,
                    j: j + 1,
                    u_i: q[i],
                    u_j: q[j],
                });
            }
        }
    }
    Ok(w)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fd<C: PlanarCurve>(c: &C, u: f64) -> (Vector2<f64>, Vector2<f64>) {
        let h = 1e-5;
        (
            (c.point(u + h) - c.point(u - h)) / (2.0 * h),
            (c.derivative(u + h) - c.derivative(u - h)) / (2.0 * h),
        )
    }

    #[test]
    fn disk_normal_points_outward_and_curvature_is_one_over_r() {
        let d = Disk::new(2.0).unwrap();
        for k in 0..12 {
            let u = k as f64 * 0.5;
            let n = d.outward_normal(u);
            assert!((n - d.point(u) / 2.0).norm() < 1e-12);
            assert!((d.curvature(u) - 0.5).abs() < 1e-12);
        }
    }

    #[test]
    fn ellipse_derivatives_match_finite_differences() {
        let e = Ellipse::new(4.0, 2.5).unwrap();
        for k in 0..20 {
            let u = 0.31 * k as f64;
            let (d1, d2) = fd(&e, u);
            assert!((d1 - e.derivative(u)).norm() < 1e-8);
            assert!((d2 - e.second_derivative(u)).norm() < 1e-8);
            assert!(e.curvature(u) > 0.0);
        }
    }

    /// A user curve with a cusp at u = 0: `p(u) = (u³, u²)`.
    struct Cusp;
    impl PlanarCurve for Cusp {
        fn domain(&self) -> (f64, f64) {
            (-1.0, 1.0)
        }
        fn is_closed(&self) -> bool {
            false
        }
        fn point(&self, u: f64) -> Vector2<f64> {
            Vector2::new(u * u * u, u * u)
        }
        fn derivative(&self, u: f64) -> Vector2<f64> {
            Vector2::new(3.0 * u * u, 2.0 * u)
        }
        fn second_derivative(&self, u: f64) -> Vector2<f64> {
            Vector2::new(6.0 * u, 2.0)
        }
        fn size(&self) -> f64 {
            1.0
        }
    }

    #[test]
    fn a_user_curve_without_tangent_is_an_error_not_a_nan() {
        assert_eq!(
            crate::planar::force_closure(&Cusp, &[0.0, 0.5], 0.3),
            Err(PlanarError::DegenerateContact { index: 1, u: 0.0 })
        );
        assert!(crate::planar::force_closure(&Cusp, &[-0.5, 0.5], 0.3).is_ok());
    }

    #[test]
    fn bad_shapes_and_contacts_are_errors() {
        assert!(matches!(
            Disk::new(0.0),
            Err(PlanarError::InvalidShape { .. })
        ));
        assert!(Ellipse::new(1.0, f64::NAN).is_err());
        let d = Disk::new(1.0).unwrap();
        assert!(matches!(
            d.check_contact(2, 7.0),
            Err(PlanarError::ContactOutOfDomain { index: 2, .. })
        ));
        assert!(matches!(
            d.check_contact(1, f64::NAN),
            Err(PlanarError::NonFiniteContact { index: 1, .. })
        ));
        // 0 and 2π are the same point of S¹.
        assert!(matches!(
            check_grasp(&d, &[0.0, TAU]),
            Err(PlanarError::CoincidentContacts { i: 1, j: 2, .. })
        ));
        assert!(matches!(
            check_grasp(&d, &[]),
            Err(PlanarError::EmptyContacts)
        ));
        let c3 = ContactSpace::new(&d, 3).unwrap();
        assert!(c3.contains(&[0.0, 1.0, 2.0]));
        assert!(!c3.contains(&[0.0, 1.0, 1.0]));
        assert!(!c3.contains(&[0.0, 1.0]));
        assert!(check_friction(0.0).is_err() && check_friction(f64::INFINITY).is_err());
    }
}
