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

/// `(sin x, cos x)`, for the joint rotations of forward kinematics (5.8), (5.12):
/// the argument reduction and polynomial kernels of FreeBSD's msun and musl
/// (`__rem_pio2`'s Cody–Waite reduction by π/2 in three parts, `__sin`, `__cos`),
/// with errors below one ulp. Inlined, and without the rounding-mode save and
/// restore of glibc's `sincos`, which made it a fifth of the time of an IK
/// iteration. Arguments beyond `1e5` in magnitude, infinities and NaN go to
/// [`f64::sin_cos`].
///
/// ```
/// use modrob_kinematics::se3::sin_cos;
/// let (s, c) = sin_cos(2.0);
/// assert!((s - 2f64.sin()).abs() < 2e-16 && (c - 2f64.cos()).abs() < 2e-16);
/// assert_eq!(sin_cos(0.0), (0.0, 1.0));
/// assert!(sin_cos(f64::NAN).0.is_nan());
/// ```
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let ax = x.abs();
    if ax <= std::f64::consts::FRAC_PI_4 {
        return (kernel_sin(x, 0.0), kernel_cos(x, 0.0));
    }
    // Not below 1e5: large, infinite or NaN.
    if ax.partial_cmp(&1e5) != Some(std::cmp::Ordering::Less) {
        return x.sin_cos();
    }
    // x = n π/2 + (y0 + y1), |y0 + y1| ≲ π/4 (musl's __rem_pio2, medium case; the
    // constants as musl gives them, by their bits: π/2 in three parts and tails).
    const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
    let pio2_1 = f64::from_bits(0x3FF9_21FB_5440_0000);
    let pio2_1t = f64::from_bits(0x3DD0_B461_1A62_6331);
    let pio2_2 = f64::from_bits(0x3DD0_B461_1A60_0000);
    let pio2_2t = f64::from_bits(0x3BA3_198A_2E03_7073);
    let pio2_3 = f64::from_bits(0x3BA3_198A_2E00_0000);
    let pio2_3t = f64::from_bits(0x397B_839A_2520_49C1);
    let exponent = |v: f64| ((v.to_bits() >> 52) & 0x7ff) as i64;
    // Round to the nearest integer, ties to even (musl's `toint` trick: no libm call
    // on baseline x86-64).
    const TOINT: f64 = 1.5 / f64::EPSILON;
    let n = (x * INV_PIO2 + TOINT) - TOINT;
    let mut r = x - n * pio2_1;
    let mut w = n * pio2_1t;
    let mut y0 = r - w;
    let ex = exponent(x);
    if ex - exponent(y0) > 16 {
        // Cancellation: a second part of π/2 (good to 118 bits).
        let t = r;
        w = n * pio2_2;
        r = t - w;
        w = n * pio2_2t - ((t - r) - w);
        y0 = r - w;
        if ex - exponent(y0) > 49 {
            // And a third (151 bits, every case).
            let t = r;
            w = n * pio2_3;
            r = t - w;
            w = n * pio2_3t - ((t - r) - w);
            y0 = r - w;
        }
    }
    let y1 = (r - y0) - w;
    let (s, c) = (kernel_sin(y0, y1), kernel_cos(y0, y1));
    match (n as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// `sin(x + y)` for `|x + y| ≤ π/4`, `y` the tail of `x` (msun's `__kernel_sin`).
#[inline(always)]
fn kernel_sin(x: f64, y: f64) -> f64 {
    let s1 = f64::from_bits(0xBFC5_5555_5555_5549);
    let s2 = f64::from_bits(0x3F81_1111_1110_F8A6);
    let s3 = f64::from_bits(0xBF2A_01A0_19C1_61D5);
    let s4 = f64::from_bits(0x3EC7_1DE3_57B1_FE7D);
    let s5 = f64::from_bits(0xBE5A_E5E6_8A2B_9CEB);
    let s6 = f64::from_bits(0x3DE5_D93A_5ACF_D57C);
    let z = x * x;
    let w = z * z;
    let r = s2 + z * (s3 + z * s4) + z * w * (s5 + z * s6);
    let v = z * x;
    x - ((z * (0.5 * y - v * r) - y) - v * s1)
}

/// `cos(x + y)` for `|x + y| ≤ π/4`, `y` the tail of `x` (msun's `__kernel_cos`).
#[inline(always)]
fn kernel_cos(x: f64, y: f64) -> f64 {
    let c1 = f64::from_bits(0x3FA5_5555_5555_554C);
    let c2 = f64::from_bits(0xBF56_C16C_16C1_5177);
    let c3 = f64::from_bits(0x3EFA_01A0_19CB_1590);
    let c4 = f64::from_bits(0xBE92_7E4F_809C_52AD);
    let c5 = f64::from_bits(0x3E21_EE9E_BDB4_B1C4);
    let c6 = f64::from_bits(0xBDA8_FAE9_BE88_38D4);
    let z = x * x;
    let w = z * z;
    let r = z * (c1 + z * (c2 + z * c3)) + w * w * (c4 + z * (c5 + z * c6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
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
    let (s, c) = sin_cos(theta);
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

    /// The msun kernels against the platform's `sin_cos` within 1.5 ulp of 1 (the
    /// argument is an angle; below π/4 also relative to the value), over the joint
    /// range, far turns, the edges of every reduction quadrant, near multiples of
    /// π/2 (where the reduction cancels) and the fallback range.
    #[test]
    fn sin_cos_matches_the_platform() {
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut xs: Vec<f64> = Vec::new();
        for scale in [1e-9, 0.5, 0.785, 4.0, 40.0, 4e3, 9e4, 2e5] {
            xs.extend((0..20_000).map(|_| (2.0 * next() - 1.0) * scale));
        }
        for k in -200..=200 {
            let m = k as f64 * std::f64::consts::FRAC_PI_2;
            for d in [0.0, 1e-12, -1e-12, 1e-300, 0.785, -0.785] {
                xs.push(m + d);
            }
            xs.push(f64::from_bits(m.to_bits() + 1));
        }
        for &x in &xs {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            let tol_s = 1.5 * f64::EPSILON * if x.abs() <= 0.785 { s0.abs() } else { 1.0 };
            assert!(
                (s - s0).abs() <= tol_s.max(f64::MIN_POSITIVE),
                "sin {x:e}: {s:e} against {s0:e}"
            );
            assert!(
                (c - c0).abs() <= 1.5 * f64::EPSILON,
                "cos {x:e}: {c:e} against {c0:e}"
            );
        }
        for x in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
            let (s, c) = sin_cos(x);
            assert!(s.is_nan() && c.is_nan());
        }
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
