//! Rigid motions and twists (thesis 5.1, eqs. (5.1)–(5.8), (5.18), (5.67)–(5.68)).
//!
//! Positions/orientations `g = (R, p)` are [`Pose`]s (nalgebra's `IsometryMatrix3`,
//! a rotation matrix and a translation, fixed size); twists are [`Twist`]s, 6-vectors
//! `ξ = (v, w)` ordered as eq. (5.7). Nothing here allocates.

use nalgebra::{IsometryMatrix3, Matrix3, Matrix6, Rotation3, Translation3, Vector3, Vector6};

/// A position/orientation `g ∈ SE(3)` (5.1).
pub type Pose = IsometryMatrix3<f64>;

/// Twist coordinates `ξ = (v, w)` (5.7).
pub type Twist = Vector6<f64>;

/// The linear part `v` of a twist (5.7).
#[inline]
pub fn linear(xi: &Twist) -> Vector3<f64> {
    Vector3::new(xi[0], xi[1], xi[2])
}

/// The angular part `w` of a twist (5.7).
#[inline]
pub fn angular(xi: &Twist) -> Vector3<f64> {
    Vector3::new(xi[3], xi[4], xi[5])
}

/// The twist `(v, w)` (5.7).
#[inline]
pub fn twist(v: Vector3<f64>, w: Vector3<f64>) -> Twist {
    Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
}

/// Eq. (5.6): the skew-symmetric matrix `S(w)` with `S(w) x = w × x`.
///
/// ```
/// use modrob_kinematics::se3::skew;
/// use nalgebra::Vector3;
/// let (a, b) = (Vector3::new(1.0, 2.0, 3.0), Vector3::new(-1.0, 0.5, 2.0));
/// assert!((skew(&a) * b - a.cross(&b)).norm() < 1e-15);
/// ```
#[inline]
pub fn skew(w: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
}

/// Eqs. (5.18), (5.67): the adjoint `Ad_g = [[R, S(p)R], [0, R]]` of `g = (R, p)`,
/// which maps twists written in the frame of `g` to the reference frame.
pub fn adjoint(g: &Pose) -> Matrix6<f64> {
    let r = g.rotation.matrix();
    let sr = skew(&g.translation.vector) * r;
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(r);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&sr);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(r);
    m
}

/// Eq. (5.68): `Ad_g⁻¹ = [[Rᵀ, −RᵀS(p)], [0, Rᵀ]]`.
pub fn adjoint_inverse(g: &Pose) -> Matrix6<f64> {
    let rt = g.rotation.matrix().transpose();
    let m01 = -rt * skew(&g.translation.vector);
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&rt);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&m01);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&rt);
    m
}

/// `Ad_g ξ` without forming the 6×6 matrix: `(R v + p × R w, R w)` (5.18), (5.25).
#[inline]
pub fn transform_twist(g: &Pose, xi: &Twist) -> Twist {
    let w = g.rotation * angular(xi);
    let v = g.rotation * linear(xi) + g.translation.vector.cross(&w);
    twist(v, w)
}

/// `Ad_g⁻¹ ξ`: the twist `ξ` (written in the reference frame) written in the frame
/// of `g` (5.62), (5.68).
#[inline]
pub fn transform_twist_inverse(g: &Pose, xi: &Twist) -> Twist {
    let w = angular(xi);
    let v = linear(xi) - g.translation.vector.cross(&w);
    twist(
        g.rotation.inverse_transform_vector(&v),
        g.rotation.inverse_transform_vector(&w),
    )
}

/// The exponential `e^{ξ̂θ}` of a twist (5.8), (5.12), for `w` a unit vector (R, H
/// joints: rotation `θ` about the axis with translation `(w·v)θ` along it) or `w = 0`
/// (P joints: translation `vθ`). Rodrigues' formula for the rotation and
/// `p = (I − R)(w × v) + w wᵀ v θ` for the translation.
///
/// ```
/// use modrob_kinematics::se3::{exp_twist, twist};
/// use nalgebra::Vector3;
/// // A revolute axis along z through (1, 0, 0): v = −w × q = (0, −1, 0).
/// let xi = twist(Vector3::new(0.0, -1.0, 0.0), Vector3::z());
/// let g = exp_twist(&xi, std::f64::consts::PI);
/// // The origin turns half way round the axis, to (2, 0, 0).
/// assert!((g.translation.vector - Vector3::new(2.0, 0.0, 0.0)).norm() < 1e-12);
/// ```
pub fn exp_twist(xi: &Twist, theta: f64) -> Pose {
    let v = linear(xi);
    let w = angular(xi);
    let wn = w.norm();
    if wn < crate::tolerance::PARALLEL {
        return Pose::from_parts(Translation3::from(v * theta), Rotation3::identity());
    }
    let w = w / wn;
    let v = v / wn;
    let theta = theta * wn;
    let (s, c) = crate::trig::sin_cos(theta);
    let k = skew(&w);
    let r = Matrix3::identity() + k * s + k * k * (1.0 - c);
    let p = (Matrix3::identity() - r) * w.cross(&v) + w * (w.dot(&v) * theta);
    Pose::from_parts(Translation3::from(p), Rotation3::from_matrix_unchecked(r))
}

/// The rotation vector `ω` (axis times angle, `|ω| ≤ π`) with `exp(S(ω)) = R`, the
/// inverse of Rodrigues' formula in (5.8): the orientation error of the full-pose
/// IK (5.3). The angle is `atan2(|vee(R − Rᵀ)|/2, (tr R − 1)/2)`, accurate near 0
/// (where `acos` of the trace loses half the digits) and finite for matrices a
/// rounding error away from orthogonal; near π the axis comes from `R + I`.
///
/// ```
/// use modrob_kinematics::se3::rotation_log;
/// use nalgebra::{Rotation3, Vector3};
/// let w = Vector3::new(0.3, -1.2, 0.5);
/// assert!((rotation_log(&Rotation3::new(w)) - w).norm() < 1e-14);
/// let tiny = Vector3::new(1e-9, 0.0, 0.0);
/// assert!((rotation_log(&Rotation3::new(tiny)) - tiny).norm() < 1e-20);
/// ```
pub fn rotation_log(r: &Rotation3<f64>) -> Vector3<f64> {
    let m = r.matrix();
    // sin θ · axis.
    let v = Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    ) * 0.5;
    let c = ((m.trace() - 1.0) * 0.5).clamp(-1.0, 1.0);
    let s = v.norm();
    let theta = s.atan2(c);
    if s > 1e-6 || c > 0.0 {
        // θ/sin θ → 1 as θ → 0.
        return if s > 0.0 { v * (theta / s) } else { v };
    }
    // Near a half turn: R + I ≈ 2 a aᵀ (1 + cos θ ≈ 0 apart).
    let b = (m + nalgebra::Matrix3::identity()) * 0.5;
    let k = (0..3)
        .max_by(|&i, &j| b[(i, i)].total_cmp(&b[(j, j)]))
        .unwrap_or(0);
    let mut a = b.column(k) / b[(k, k)].max(f64::MIN_POSITIVE).sqrt();
    let an = a.norm();
    if an > 0.0 {
        a /= an;
    }
    if a.dot(&v) < 0.0 {
        a = -a;
    }
    a * theta
}

/// The 4×4 homogeneous matrix of `g` (5.1), row-major rows.
pub fn homogeneous_rows(g: &Pose) -> [[f64; 4]; 4] {
    let m = g.to_homogeneous();
    let mut out = [[0.0; 4]; 4];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            let v = m[(i, j)];
            *x = if v == 0.0 { 0.0 } else { v };
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn adjoint_and_inverse_agree_with_fast_forms() {
        let g = Pose::from_parts(
            Translation3::new(1.0, -2.0, 0.5),
            Rotation3::from_euler_angles(0.3, -1.1, 2.0),
        );
        let xi = Twist::new(0.2, -0.4, 1.0, 0.5, 0.1, -0.7);
        assert!((adjoint(&g) * xi - transform_twist(&g, &xi)).norm() < 1e-12);
        assert!((adjoint_inverse(&g) * xi - transform_twist_inverse(&g, &xi)).norm() < 1e-12);
        assert!((adjoint(&g) * adjoint_inverse(&g) - Matrix6::identity()).norm() < 1e-12);
    }

    #[test]
    fn exponential_is_a_one_parameter_group() {
        let xi = twist(Vector3::new(0.3, 1.0, -0.2), Vector3::new(0.0, 0.6, 0.8));
        let a = exp_twist(&xi, 0.4) * exp_twist(&xi, 0.9);
        let b = exp_twist(&xi, 1.3);
        assert!((a.to_homogeneous() - b.to_homogeneous()).norm() < 1e-12);
        let p = exp_twist(&twist(Vector3::new(1.0, 0.0, 0.0), Vector3::zeros()), 2.0);
        assert!((p.translation.vector - Vector3::new(2.0, 0.0, 0.0)).norm() < 1e-15);
    }
}
