//! The grasp map (7.10)–(7.13) and the qualitative n-finger test (7.29)–(7.31).

use super::curve::{check_friction, check_grasp, unit, PlanarCurve};
use super::{tolerance, PlanarError};
use nalgebra::{Matrix3xX, Vector2, Vector3};

/// The two edge wrenches `[w_{2i−1}(u_i), w_{2i}(u_i)]` of one contact (7.13).
pub type EdgeWrenches = [Vector3<f64>; 2];

/// `a ⊗ b = a₁b₂ − a₂b₁` (below 7.11).
pub fn planar_cross(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// The edge wrenches of a contact at `u`: `f± = n⁻(u) ± μ t(u)` and their moments
/// `p(u) ⊗ f±` about the object frame's origin (7.10)–(7.13).
pub fn edge_wrenches<C: PlanarCurve + ?Sized>(curve: &C, u: f64, mu: f64) -> EdgeWrenches {
    let p = curve.point(u);
    let t = curve.tangent(u);
    let n = curve.inward_normal(u);
    let fp = n + t * mu;
    let fm = n - t * mu;
    [
        Vector3::new(fp.x, fp.y, planar_cross(&p, &fp)),
        Vector3::new(fm.x, fm.y, planar_cross(&p, &fm)),
    ]
}

/// The unit edge wrenches that every force-closure decision uses: the edges
/// `c_f n⁻(u) ± s_f t(u)` of the friction sector (`c_f = cos tan⁻¹ μ`,
/// `s_f = sin tan⁻¹ μ`, μ capped at [`tolerance::FRICTION_SATURATION`]), their moments
/// about the curve's [`centre`](PlanarCurve::centre) in units of its
/// [`size`](PlanarCurve::size), each wrench scaled to unit length.
///
/// These are W (7.13) after a positive scale of each column and an invertible
/// linear change of the moment coordinate, so they decide force closure exactly
/// as W does — but the same way for every scale and position of the object and
/// for every μ (W's own columns overflow, or lose the force part against huge
/// moments, long before the mathematics changes).
pub(crate) fn unit_edge_wrenches<C: PlanarCurve + ?Sized>(
    curve: &C,
    u: f64,
    mu: f64,
) -> EdgeWrenches {
    let (c, s) = friction_edge(mu);
    let size = curve.size();
    let r = curve.point(u) / size - curve.centre() / size;
    let t = curve.tangent(u);
    let n = curve.inward_normal(u);
    let fp = n * c + t * s;
    let fm = n * c - t * s;
    [
        Vector3::new(fp.x, fp.y, planar_cross(&r, &fp)).normalize(),
        Vector3::new(fm.x, fm.y, planar_cross(&r, &fm)).normalize(),
    ]
}

/// `(cos tan⁻¹ μ, sin tan⁻¹ μ)` for the decisions of the grasp-map test, with μ
/// capped at [`tolerance::FRICTION_SATURATION`].
fn friction_edge(mu: f64) -> (f64, f64) {
    let mu = mu.min(tolerance::FRICTION_SATURATION);
    let c = super::two_finger::friction_cosine(mu);
    (c, mu * c)
}

/// Unit columns for the decisions of a grasp map given by its columns: the moment
/// row scaled so that its largest entry matches the largest force entry (a
/// positive scale of a coordinate changes no verdict), then each column scaled to
/// unit length.
fn balanced_unit_columns(cols: &[Vector3<f64>]) -> Vec<Vector3<f64>> {
    let force = cols
        .iter()
        .map(|w| w.x.abs().max(w.y.abs()))
        .fold(0.0, f64::max);
    let moment = cols.iter().map(|w| w.z.abs()).fold(0.0, f64::max);
    let k = if force > 0.0 && moment > 0.0 && (force / moment).is_normal() {
        force / moment
    } else {
        1.0
    };
    cols.iter()
        .map(|w| unit(Vector3::new(w.x, w.y, w.z * k)))
        .collect()
}

/// Eq. (7.29): `SameSignQ[x₁, …, x_n]` — true iff every `x_i ≥ 0` or every `x_i ≤ 0`
/// (exact comparisons; the test below applies [`tolerance::TRIPLE_PRODUCT`] first).
pub fn same_sign_q(xs: &[f64]) -> bool {
    xs.iter().all(|&x| x >= 0.0) || xs.iter().all(|&x| x <= 0.0)
}

/// The grasp map `W(q)` (7.13): the 3 × 2n matrix whose columns are the edge
/// wrenches `w_1(u_1), w_2(u_1), …, w_{2n−1}(u_n), w_{2n}(u_n)`.
#[derive(Debug, Clone, PartialEq)]
pub struct GraspMap {
    cols: Vec<Vector3<f64>>,
    /// The columns the verdicts are computed from (unit, normalised moments).
    unit: Vec<Vector3<f64>>,
}

impl GraspMap {
    /// Eq. (7.13) for the grasp `q` on `curve` with friction `mu`; checks the input
    /// (μ, the domain, distinct contacts).
    pub fn new<C: PlanarCurve + ?Sized>(
        curve: &C,
        q: &[f64],
        mu: f64,
    ) -> Result<Self, PlanarError> {
        let mu = check_friction(mu)?;
        let q = check_grasp(curve, q)?;
        Ok(GraspMap {
            cols: q
                .iter()
                .flat_map(|&u| edge_wrenches(curve, u, mu))
                .collect(),
            unit: q
                .iter()
                .flat_map(|&u| unit_edge_wrenches(curve, u, mu))
                .collect(),
        })
    }
    /// A grasp map from given columns (any wrenches of R³). The verdicts rescale
    /// the moment row to the size of the force rows first (see
    /// [`face`](Self::face)).
    pub fn from_columns(cols: Vec<Vector3<f64>>) -> Self {
        let unit = balanced_unit_columns(&cols);
        GraspMap { cols, unit }
    }
    /// The columns `w_1 … w_{2n}`.
    pub fn columns(&self) -> &[Vector3<f64>] {
        &self.cols
    }
    /// W as a 3 × 2n matrix.
    pub fn matrix(&self) -> Matrix3xX<f64> {
        Matrix3xX::from_columns(&self.cols)
    }
    /// Eq. (7.30): `FACE_ij(q)` for 0-based columns `i ≠ j` — whether the plane
    /// `E_ij` through the origin, `w_i` and `w_j` supports `CO(W)`.
    ///
    /// The test runs on normalised columns: for a map of a curve, the unit edge
    /// wrenches with moments about the curve's centre in units of its size (and μ
    /// capped at [`tolerance::FRICTION_SATURATION`]); for [`from_columns`](Self::from_columns),
    /// the columns with the moment row scaled to the force rows' magnitude, each
    /// scaled to unit length. Neither changes the verdict of exact arithmetic.
    /// Triple products within [`tolerance::TRIPLE_PRODUCT`] of zero count as zero. A pair
    /// with (nearly) parallel wrenches spans no plane; it returns `None` and is
    /// skipped by [`force_closure`](Self::force_closure) (if W spans R³, some
    /// supporting plane through two *independent* columns exists whenever any does).
    pub fn face(&self, i: usize, j: usize) -> Option<bool> {
        face_unit(&self.unit, i, j)
    }
    /// Eqs. (7.31)/(7.34): `ForceClosure(q) = ¬ ⋁_{i<j} FACE_ij(q)`, with the
    /// degenerate pairs skipped (see [`face`](Self::face)); false when no pair spans
    /// a plane at all.
    pub fn force_closure(&self) -> bool {
        fc_unit(&self.unit)
    }
}

fn face_unit(cols: &[Vector3<f64>], i: usize, j: usize) -> Option<bool> {
    let n = cols[i].cross(&cols[j]);
    let nn = n.norm();
    if nn <= tolerance::PARALLEL {
        return None;
    }
    let eps = tolerance::TRIPLE_PRODUCT * nn;
    let (mut pos, mut neg) = (false, false);
    for (k, w) in cols.iter().enumerate() {
        if k == i || k == j {
            continue;
        }
        let x = n.dot(w);
        pos |= x > eps;
        neg |= x < -eps;
        if pos && neg {
            return Some(false);
        }
    }
    Some(true)
}

/// (7.31) on unit columns.
pub(crate) fn fc_unit(cols: &[Vector3<f64>]) -> bool {
    let mut any_plane = false;
    for i in 0..cols.len() {
        for j in i + 1..cols.len() {
            match face_unit(cols, i, j) {
                None => {}
                Some(true) => return false,
                Some(false) => any_plane = true,
            }
        }
    }
    any_plane
}

/// (7.31) for the contacts of `mask` (bit i = contact i) among per-contact unit
/// edge wrenches; at most 16 contacts.
pub(crate) fn fc_subset(ws: &[EdgeWrenches], mask: u32) -> bool {
    let mut buf = [Vector3::zeros(); 32];
    let mut m = 0;
    for (i, w) in ws.iter().enumerate() {
        if mask & (1 << i) != 0 {
            buf[m] = w[0];
            buf[m + 1] = w[1];
            m += 2;
        }
    }
    fc_unit(&buf[..m])
}

/// Def. 7.10: whether the n-finger grasp `q` on `curve` with friction `mu` is force
/// closure (the qualitative test (7.29)–(7.31)).
///
/// ```
/// use modrob_grasp::planar::{Disk, force_closure};
/// let d = Disk::new(1.0).unwrap();
/// // Three fingers 120° apart on a disk: force closure for μ = 0.3 (an FC-3 grasp).
/// let q = [0.0, 2.0944, 4.1888];
/// assert!(force_closure(&d, &q, 0.3).unwrap());
/// assert!(!force_closure(&d, &[0.0, 0.3, 0.6], 0.3).unwrap());
/// ```
pub fn force_closure<C: PlanarCurve + ?Sized>(
    curve: &C,
    q: &[f64],
    mu: f64,
) -> Result<bool, PlanarError> {
    Ok(GraspMap::new(curve, q, mu)?.force_closure())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planar::{two_finger_grasp, Disk, Ellipse};

    #[test]
    fn same_sign_q_treats_zero_as_either_sign() {
        assert!(same_sign_q(&[1.0, 0.0, 2.0]));
        assert!(same_sign_q(&[-1.0, 0.0]));
        assert!(same_sign_q(&[]));
        assert!(!same_sign_q(&[-1.0, 1.0]));
    }

    #[test]
    fn disk_grasp_map_is_the_bracket_of_7_48() {
        let r = 2.0;
        let mu = 0.3;
        let d = Disk::new(r).unwrap();
        let q = [0.4, 2.1, 4.4];
        let w = GraspMap::new(&d, &q, mu).unwrap().matrix();
        for (i, &t) in q.iter().enumerate() {
            let (c, s) = (t.cos(), t.sin());
            let printed = [
                [-c - mu * s, -c + mu * s],
                [mu * c - s, -mu * c - s],
                [r * mu, -r * mu],
            ];
            for (row, pr) in printed.iter().enumerate() {
                for e in 0..2 {
                    // The bracket of (7.48) is W itself; the printed leading factor r
                    // is a positive scale (it changes no verdict).
                    assert!((w[(row, 2 * i + e)] - pr[e]).abs() < 1e-12);
                }
            }
        }
    }

    #[test]
    fn n_equal_two_is_the_two_finger_test() {
        // Example 7.11 on the ellipse of Fig. 7.10.
        let e = Ellipse::new(4.0, 2.5).unwrap();
        let mut fc = 0;
        for i in 0..50 {
            for j in 0..50 {
                let (u1, u2) = (i as f64 * 0.125, j as f64 * 0.125 + 0.06);
                let a = force_closure(&e, &[u1, u2], 0.3).unwrap();
                let b = two_finger_grasp(&e, u1, u2, 0.3)
                    .unwrap()
                    .is_force_closure();
                assert_eq!(a, b, "({u1}, {u2})");
                fc += a as usize;
            }
        }
        assert!(fc > 0);
    }

    #[test]
    fn degenerate_maps_are_not_force_closure() {
        let w = Vector3::new(1.0, 0.0, 0.0);
        assert!(!GraspMap::from_columns(vec![w, w, -w, -w]).force_closure());
        assert_eq!(GraspMap::from_columns(vec![w, w * 2.0]).face(0, 1), None);
        let basis = vec![
            Vector3::x(),
            Vector3::y(),
            Vector3::z(),
            -Vector3::x() - Vector3::y() - Vector3::z(),
        ];
        assert!(GraspMap::from_columns(basis).force_closure());
        assert!(!GraspMap::from_columns(vec![
            Vector3::x(),
            Vector3::y(),
            -Vector3::x(),
            -Vector3::y()
        ])
        .force_closure());
    }

    /// The verdict of (7.31) and FCGRASPID of a grasp on an ellipse and on a
    /// B-spline, at the object's scale `k` about the centre `(k·dx, k·dy)`.
    fn verdicts(a: f64, b: f64, k: f64, q: &[f64], mu: f64) -> (bool, Vec<Vec<usize>>, bool) {
        use crate::planar::{fc_grasp_id, BSpline};
        let e = Ellipse::new(a * k, b * k).unwrap();
        let pts: Vec<[f64; 2]> = [[a, 0.0], [0.3, b], [-a, 0.2], [-0.1, -b], [0.5, -0.4 * b]]
            .iter()
            .map(|p| [(p[0] + 3.0) * k, (p[1] - 7.0) * k])
            .collect();
        let s = BSpline::closed(&pts).unwrap();
        let qs: Vec<f64> = q.iter().map(|u| u / std::f64::consts::TAU * 5.0).collect();
        (
            force_closure(&e, q, mu).unwrap(),
            fc_grasp_id(&e, q, mu).unwrap(),
            force_closure(&s, &qs, mu).unwrap(),
        )
    }

    fn grasp3() -> impl proptest::strategy::Strategy<Value = [f64; 3]> {
        use proptest::prelude::*;
        prop::array::uniform3(0.0f64..std::f64::consts::TAU).prop_filter("distinct", |q| {
            (0..3).all(|i| (i + 1..3).all(|j| (q[i] - q[j]).abs() > 1e-3))
        })
    }

    proptest::proptest! {
        /// Scaling and moving the object changes no verdict, from 1e-20 to 1e20.
        #[test]
        fn verdicts_are_scale_invariant(
            a in 0.5f64..5.0, b in 0.5f64..5.0, q in grasp3(), mu in 0.05f64..1.5,
        ) {
            let at_one = verdicts(a, b, 1.0, &q, mu);
            for e in [-20, -14, -7, 7, 14, 20] {
                let k = 10f64.powi(e);
                proptest::prop_assert_eq!(&verdicts(a, b, k, &q, mu), &at_one, "scale 1e{}", e);
            }
        }

        /// More friction never removes force closure, up to μ = 1e300.
        #[test]
        fn verdicts_are_monotone_in_mu(a in 0.5f64..5.0, b in 0.5f64..5.0, q in grasp3()) {
            let mut last = (false, false);
            for mu in [0.01, 0.1, 0.3, 1.0, 3.0, 30.0, 1e3, 1e6, 1e9, 1e15, 1e100, 1e154, 1e200, 1e300, f64::MAX] {
                let (fc, sets, fc_s) = verdicts(a, b, 1.0, &q, mu);
                proptest::prop_assert!(fc >= last.0 && fc_s >= last.1, "mu = {}", mu);
                // FCGRASPID agrees with (7.31): some FC set iff force closure.
                proptest::prop_assert_eq!(fc, !sets.is_empty(), "mu = {}", mu);
                last = (fc, fc_s);
            }
        }
    }

    #[test]
    fn huge_friction_is_a_half_plane_not_nan() {
        // Example of the issue: an FC-2 pair on the ellipse stays FC-2 for every μ.
        let e = Ellipse::new(4.0, 2.5).unwrap();
        for mu in [0.3, 1e15, 1e154, 1e300, f64::MAX] {
            let sets = crate::planar::fc_grasp_id(&e, &[0.0, 3.1, 1.2], mu).unwrap();
            assert!(sets.contains(&vec![0, 1]), "mu = {mu}: {sets:?}");
            let [w1, w2] = unit_edge_wrenches(&e, 1.2, mu);
            assert!(w1.iter().chain(w2.iter()).all(|x| x.is_finite()));
        }
        // Huge and tiny disks: the FC-3 grasp of the issue.
        for r in [1e-300, 1e-20, 1.0, 1e14, 1e300, f64::MAX] {
            let d = Disk::new(r).unwrap();
            assert!(force_closure(&d, &[0.0, 2.0, 4.0], 0.3).unwrap(), "r = {r}");
        }
        assert_eq!(super::super::two_finger::friction_cosine(1e300), 1e-300);
    }

    #[test]
    fn from_columns_balances_the_moment_row() {
        // The three-finger disk grasp of radius 1e14, given as raw columns.
        let d = Disk::new(1e14).unwrap();
        let cols: Vec<_> = [0.0, 2.0, 4.0]
            .iter()
            .flat_map(|&u| edge_wrenches(&d, u, 0.3))
            .collect();
        assert!(GraspMap::from_columns(cols).force_closure());
    }
}
