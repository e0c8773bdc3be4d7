//! Property tests of the planar force-closure code against independent methods:
//! an LP (clarabel) on the same edge wrenches, rigid motions of the object, and the
//! exact gap rule of a disk (7.49)–(7.51).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use modrob_grasp::planar::grasp_map::edge_wrenches;
use modrob_grasp::planar::{
    fc_grasp_id, force_closure, two_finger_grasp, BSpline, Disk, Ellipse, GraspMap, PlanarCurve,
};
use nalgebra::{Matrix3xX, Vector2};
use proptest::prelude::*;
use std::f64::consts::{PI, TAU};

/// The independent test: W positively spans R³ iff rank W = 3 and some c > 0 has
/// W c = 0. Returns (verdict, margin) where the margin is how far from the boundary
/// the LP's answer is (max t with Wc = 0, Σc = 1, c ≥ t; and the least singular value).
fn lp_force_closure(w: &Matrix3xX<f64>) -> (bool, f64) {
    let m = w.ncols();
    let cols: Vec<_> = w.column_iter().map(|c| c / c.norm()).collect();
    let wn = Matrix3xX::from_columns(&cols);
    let sv = wn.clone().svd(false, false).singular_values;
    let smin = sv.iter().cloned().fold(f64::INFINITY, f64::min);
    // Variables x = [c_1..c_m, t]; minimise −t.
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut b = Vec::new();
    for r in 0..3 {
        let mut row: Vec<f64> = (0..m).map(|k| wn[(r, k)]).collect();
        row.push(0.0);
        rows.push(row);
        b.push(0.0);
    }
    let mut row = vec![1.0; m];
    row.push(0.0);
    rows.push(row);
    b.push(1.0);
    for k in 0..m {
        let mut row = vec![0.0; m + 1];
        row[k] = -1.0;
        row[m] = 1.0;
        rows.push(row);
        b.push(0.0);
    }
    let a = CscMatrix::from(&rows);
    let p = CscMatrix::<f64>::zeros((m + 1, m + 1));
    let mut q = vec![0.0; m + 1];
    q[m] = -1.0;
    let cones = [
        SupportedConeT::ZeroConeT(4),
        SupportedConeT::NonnegativeConeT(m),
    ];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .build()
        .unwrap();
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).unwrap();
    solver.solve();
    let t = match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => solver.solution.x[m],
        _ => -1.0,
    };
    (smin > 1e-9 && t > 0.0, t.abs().min(smin))
}

fn star_spline(radii: &[f64], jitter: &[f64]) -> Option<BSpline> {
    let m = radii.len();
    let pts: Vec<[f64; 2]> = (0..m)
        .map(|k| {
            let th = (k as f64 + 0.4 * jitter[k]) * TAU / m as f64;
            [radii[k] * th.cos() + 0.3, radii[k] * th.sin() - 0.2]
        })
        .collect();
    BSpline::closed(&pts).ok()
}

/// A user curve: another curve moved rigidly (rotation `phi`, translation `t`).
struct Moved<C> {
    inner: C,
    phi: f64,
    t: Vector2<f64>,
}

impl<C: PlanarCurve> Moved<C> {
    fn rot(&self, v: Vector2<f64>) -> Vector2<f64> {
        let (s, c) = self.phi.sin_cos();
        Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
    }
}

impl<C: PlanarCurve> PlanarCurve for Moved<C> {
    fn domain(&self) -> (f64, f64) {
        self.inner.domain()
    }
    fn is_closed(&self) -> bool {
        self.inner.is_closed()
    }
    fn point(&self, u: f64) -> Vector2<f64> {
        self.rot(self.inner.point(u)) + self.t
    }
    fn derivative(&self, u: f64) -> Vector2<f64> {
        self.rot(self.inner.derivative(u))
    }
    fn second_derivative(&self, u: f64) -> Vector2<f64> {
        self.rot(self.inner.second_derivative(u))
    }
    fn size(&self) -> f64 {
        self.inner.size()
    }
    fn orientation(&self) -> f64 {
        self.inner.orientation()
    }
}

fn curve_strategy() -> impl Strategy<Value = (u8, Vec<f64>, Vec<f64>, f64, f64)> {
    (
        0u8..3,
        prop::collection::vec(0.45f64..1.5, 8),
        prop::collection::vec(-1.0f64..1.0, 8),
        0.5f64..5.0,
        0.5f64..5.0,
    )
}

fn sample_grasp(curve: &dyn PlanarCurve, fr: &[f64]) -> Vec<f64> {
    let (lo, hi) = curve.domain();
    fr.iter().map(|f| lo + f * (hi - lo)).collect()
}

/// The exact rule of the disk, from the gaps g between cyclically consecutive
/// contacts: a pair is FC-2 iff its gap is within 2·atan μ of π (7.49)–(7.51), and the
/// grasp is force closure iff some pair is, or every gap is below π.
fn disk_rule(q: &[f64; 3], mu: f64) -> (bool, [bool; 3]) {
    let two_alpha = 2.0 * mu.atan();
    let pair = |a: f64, b: f64| ((a - b).rem_euclid(TAU) - PI).abs() < two_alpha;
    let pairs = [pair(q[0], q[1]), pair(q[0], q[2]), pair(q[1], q[2])];
    let mut s = q.to_vec();
    s.sort_by(f64::total_cmp);
    let gaps = [s[1] - s[0], s[2] - s[1], TAU - (s[2] - s[0])];
    let all_below_pi = gaps.iter().all(|&g| g < PI);
    (pairs.iter().any(|&p| p) || all_below_pi, pairs)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn n_finger_test_agrees_with_lp(
        (kind, radii, jitter, a, b) in curve_strategy(),
        n in 2usize..7,
        fr in prop::collection::vec(0.0f64..1.0, 7),
        mu in 0.05f64..1.5,
    ) {
        let curve: Box<dyn PlanarCurve> = match kind {
            0 => Box::new(Ellipse::new(a, b).unwrap()),
            1 => Box::new(Disk::new(a).unwrap()),
            _ => match star_spline(&radii[..(4 + n % 5)], &jitter) {
                Some(s) => Box::new(s),
                None => return Ok(()),
            },
        };
        let q = sample_grasp(curve.as_ref(), &fr[..n]);
        let Ok(w) = GraspMap::new(curve.as_ref(), &q, mu) else { return Ok(()) };
        let (lp, margin) = lp_force_closure(&w.matrix());
        prop_assume!(margin > 1e-6);
        prop_assert_eq!(w.force_closure(), lp, "q = {:?}, mu = {}", q, mu);
        if n == 2 {
            let two = two_finger_grasp(curve.as_ref(), q[0], q[1], mu).unwrap();
            prop_assert_eq!(two.is_force_closure(), lp);
        }
    }

    #[test]
    fn verdicts_are_invariant_under_rigid_motions(
        (_, radii, jitter, _, _) in curve_strategy(),
        n in 2usize..6,
        fr in prop::collection::vec(0.0f64..1.0, 6),
        mu in 0.05f64..1.5,
        phi in -PI..PI,
        tx in -10.0f64..10.0,
        ty in -10.0f64..10.0,
    ) {
        let Some(s) = star_spline(&radii, &jitter) else { return Ok(()) };
        let q = sample_grasp(&s, &fr[..n]);
        let Ok(w) = GraspMap::new(&s, &q, mu) else { return Ok(()) };
        prop_assume!(lp_force_closure(&w.matrix()).1 > 1e-6);
        let moved = Moved { inner: s.clone(), phi, t: Vector2::new(tx, ty) };
        // The same object as a B-spline of moved control points.
        let (sn, cs) = phi.sin_cos();
        let pts: Vec<[f64; 2]> = s.control_points().iter()
            .map(|p| [cs * p.x - sn * p.y + tx, sn * p.x + cs * p.y + ty]).collect();
        let s2 = BSpline::closed(&pts).unwrap();
        let base = fc_grasp_id(&s, &q, mu).unwrap();
        prop_assert_eq!(&fc_grasp_id(&moved, &q, mu).unwrap(), &base);
        prop_assert_eq!(&fc_grasp_id(&s2, &q, mu).unwrap(), &base);
        prop_assert_eq!(force_closure(&moved, &q, mu).unwrap(), !base.is_empty());
    }

    #[test]
    fn disk_follows_the_exact_rule(
        r in 0.1f64..10.0,
        q in prop::array::uniform3(0.0f64..TAU),
        mu in 0.05f64..1.5,
    ) {
        let two_alpha = 2.0 * mu.atan();
        // Stay clear of the FC-surfaces and of the gap-π lines.
        for (a, b) in [(q[0], q[1]), (q[0], q[2]), (q[1], q[2])] {
            let d = (a - b).rem_euclid(TAU);
            prop_assume!(((d - PI).abs() - two_alpha).abs() > 1e-6);
            prop_assume!((d - PI).abs() > 1e-6 && d > 1e-6 && TAU - d > 1e-6);
        }
        let d = Disk::new(r).unwrap();
        let (fc, pairs) = disk_rule(&q, mu);
        let sets = fc_grasp_id(&d, &q, mu).unwrap();
        prop_assert_eq!(!sets.is_empty(), fc);
        let expect: Vec<Vec<usize>> = if pairs.iter().any(|&p| p) {
            [(pairs[0], vec![0, 1]), (pairs[1], vec![0, 2]), (pairs[2], vec![1, 2])]
                .into_iter().filter(|(p, _)| *p).map(|(_, s)| s).collect()
        } else if fc {
            vec![vec![0, 1, 2]]
        } else {
            vec![]
        };
        prop_assert_eq!(sets, expect);
        // FC-3 needs every gap below π − 2 atan μ, so it vanishes once μ ≥ tan 30°.
        if mu > (PI / 6.0).tan() {
            prop_assert!(fc_grasp_id(&d, &q, mu).unwrap().iter().all(|s| s.len() == 2));
        }
    }
}

#[test]
fn edge_wrenches_are_the_friction_sector_edges() {
    // f± = n⁻ ± μ t at the top of the unit disk: n⁻ = (0, −1), t = (−1, 0).
    let d = Disk::new(1.0).unwrap();
    let [wp, wm] = edge_wrenches(&d, PI / 2.0, 0.5);
    assert!((wp - nalgebra::Vector3::new(-0.5, -1.0, 0.5)).norm() < 1e-12);
    assert!((wm - nalgebra::Vector3::new(0.5, -1.0, -0.5)).norm() < 1e-12);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 500, ..ProptestConfig::default() })]

    /// Object specs, B-spline files and grasps from arbitrary input never panic and
    /// never give a NaN verdict: either an error or a boolean.
    #[test]
    fn arbitrary_input_is_an_error_or_a_verdict(
        spec in "(disk|ellipse|bspline|cube)?:?[-0-9.,eNaIf]{0,12}",
        toml_text in "closed = (true|false)\ncontrol_points = \\[(\\[[-0-9.]{1,4}, [-0-9.]{1,4}\\],? ?){0,6}\\]\n",
        q in prop::collection::vec(prop_oneof![-10.0f64..20.0, Just(f64::NAN), Just(f64::INFINITY)], 0..5),
        mu in prop_oneof![-1.0f64..2.0, Just(f64::NAN), Just(0.0)],
    ) {
        if !spec.starts_with("bspline") {
            if let Ok(o) = modrob_grasp::planar::Object::parse(&spec) {
                let _ = fc_grasp_id(&o, &q, mu);
            }
        }
        if let Ok(s) = BSpline::from_toml(&toml_text) {
            match fc_grasp_id(&s, &q, mu) {
                Ok(sets) => prop_assert!(sets.iter().all(|x| !x.is_empty())),
                Err(e) => prop_assert!(!e.to_string().is_empty()),
            }
            let _ = modrob_grasp::planar::two_finger_grasp(&s, q.first().copied().unwrap_or(0.0), 1.0, mu);
        }
    }
}
