//! Two-finger force closure on planar objects (7.2.1, Def. 7.3, eqs. 7.6–7.9).

use super::curve::{check_friction, check_grasp, PlanarCurve};
use super::PlanarError;
use nalgebra::Vector2;
use serde::Serialize;

/// The verdict of the two-finger test (Def. 7.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TwoFingerGrasp {
    /// (7.6) and (7.7): the segment `u_1u_2` lies inside both negative sectors.
    Squeezing,
    /// (7.8) and (7.9): the segment lies inside both positive sectors.
    Expanding,
    /// Neither: not force closure.
    NotForceClosure,
}

impl TwoFingerGrasp {
    /// Whether the grasp is force closure (squeezing or expanding).
    pub fn is_force_closure(self) -> bool {
        self != TwoFingerGrasp::NotForceClosure
    }
}

/// `c_f = cos(tan⁻¹ μ) = 1/√(1 + μ²)`, the cosine of the friction sector's half angle
/// (below 7.9). For μ so large that `1 + μ²` overflows (μ > ~1.3e154) this is `1/μ`,
/// which is then exact to the last bit; it tends to 0 (a half-plane) as μ → ∞.
pub fn friction_cosine(mu: f64) -> f64 {
    let s = 1.0 + mu * mu;
    if s.is_finite() {
        1.0 / s.sqrt()
    } else {
        1.0 / mu
    }
}

/// The four force-closure functions of a two-finger grasp, each positive where its
/// inequality holds: `[n⁺₁·d̂ − c_f, n⁺₂·(−d̂) − c_f, −c_f − n⁺₁·d̂, −c_f − n⁺₂·(−d̂)]`
/// with `d̂ = (p₁ − p₂)/‖p₁ − p₂‖`, i.e. (7.6), (7.7), (7.8), (7.9) in that order.
/// Their zero sets are the FC-curves bounding the FC-regions of C_2 (7.3.1.1).
pub(crate) fn fc_functions(
    p1: Vector2<f64>,
    n1: Vector2<f64>,
    p2: Vector2<f64>,
    n2: Vector2<f64>,
    cf: f64,
) -> [f64; 4] {
    // Halves: the difference of two points of a huge curve stays finite.
    let d = p1 / 2.0 - p2 / 2.0;
    if d == Vector2::zeros() {
        return [-1.0; 4];
    }
    let d = super::curve::unit(d);
    let a = n1.dot(&d);
    let b = -n2.dot(&d);
    [a - cf, b - cf, -cf - a, -cf - b]
}

pub(crate) fn classify(g: [f64; 4]) -> TwoFingerGrasp {
    if g[0] > 0.0 && g[1] > 0.0 {
        TwoFingerGrasp::Squeezing
    } else if g[2] > 0.0 && g[3] > 0.0 {
        TwoFingerGrasp::Expanding
    } else {
        TwoFingerGrasp::NotForceClosure
    }
}

/// Eqs. (7.6)–(7.9): classifies the two-finger grasp `(u1, u2)` with friction `mu`.
///
/// Uses the true outward normal (errata 10b), so squeezing grasps satisfy the
/// printed (7.6)–(7.7). The inequalities are strict: a grasp on an FC-curve is not
/// force closure.
///
/// ```
/// use modrob_grasp::planar::{Disk, two_finger_grasp, TwoFingerGrasp};
/// let d = Disk::new(1.0).unwrap();
/// assert_eq!(two_finger_grasp(&d, 0.0, 3.0, 0.3).unwrap(), TwoFingerGrasp::Squeezing);
/// // (7.49): FC iff |θ₁ − θ₂ − π| < 2 tan⁻¹ μ ≈ 0.583.
/// assert_eq!(two_finger_grasp(&d, 0.0, 2.5, 0.3).unwrap(), TwoFingerGrasp::NotForceClosure);
/// ```
pub fn two_finger_grasp<C: PlanarCurve + ?Sized>(
    curve: &C,
    u1: f64,
    u2: f64,
    mu: f64,
) -> Result<TwoFingerGrasp, PlanarError> {
    let mu = check_friction(mu)?;
    let q = check_grasp(curve, &[u1, u2])?;
    Ok(classify(fc_functions(
        curve.point(q[0]),
        curve.outward_normal(q[0]),
        curve.point(q[1]),
        curve.outward_normal(q[1]),
        friction_cosine(mu),
    )))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planar::{BSpline, Disk, Ellipse};
    use std::f64::consts::PI;

    #[test]
    fn disk_pairs_follow_7_49() {
        let d = Disk::new(2.0).unwrap();
        let mu: f64 = 0.3;
        let half = 2.0 * mu.atan();
        for k in 1..200 {
            let t2 = k as f64 * 2.0 * PI / 200.0;
            let v = two_finger_grasp(&d, 0.0, t2, mu).unwrap();
            let inside = ((2.0 * PI - t2) - PI).abs() < half;
            if ((2.0 * PI - t2 - PI).abs() - half).abs() > 1e-9 {
                assert_eq!(v.is_force_closure(), inside, "θ₂ = {t2}");
            }
            assert_ne!(v, TwoFingerGrasp::Expanding);
        }
    }

    #[test]
    fn convex_objects_have_no_expanding_grasps_but_a_waist_does() {
        let e = Ellipse::new(4.0, 2.5).unwrap();
        let mut expanding = 0;
        for i in 0..60 {
            for j in 0..60 {
                if i != j {
                    let v =
                        two_finger_grasp(&e, i as f64 * 0.1, j as f64 * 0.1 + 0.05, 0.3).unwrap();
                    expanding += (v == TwoFingerGrasp::Expanding) as usize;
                }
            }
        }
        assert_eq!(expanding, 0);
        // A U shape: the inner walls of its two prongs face each other, and two
        // fingers pushing them apart make an expanding grasp.
        let c = BSpline::closed(&[
            [-2.0, -1.0],
            [2.0, -1.0],
            [2.0, 2.0],
            [1.0, 2.0],
            [0.7, 0.0],
            [-0.7, 0.0],
            [-1.0, 2.0],
            [-2.0, 2.0],
        ])
        .unwrap();
        let mut found = false;
        for i in 0..80 {
            for j in 0..80 {
                let (u1, u2) = (i as f64 * 0.1, j as f64 * 0.1 + 0.05);
                if let Ok(TwoFingerGrasp::Expanding) = two_finger_grasp(&c, u1, u2, 0.5) {
                    found = true;
                }
            }
        }
        assert!(found, "a nonconvex object should admit an expanding grasp");
    }

    #[test]
    fn bad_input_is_an_error() {
        let d = Disk::new(1.0).unwrap();
        assert!(matches!(
            two_finger_grasp(&d, 0.0, 1.0, -0.1),
            Err(PlanarError::InvalidFriction { .. })
        ));
        assert!(matches!(
            two_finger_grasp(&d, 1.0, 1.0, 0.3),
            Err(PlanarError::CoincidentContacts { .. })
        ));
    }
}
