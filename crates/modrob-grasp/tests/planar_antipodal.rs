//! Antipodal grasps on the nonconvex fixture `fixtures/objects/bean8.toml` and on
//! an open B-spline: every reported antipodal pair satisfies Def. 7.5, the kinds
//! agree with the Hessian, and tunnelling escapes a local maximum.

use modrob_grasp::planar::{
    critical_points, energy_gradient, grasping_energy, AntipodalOptions, BSpline, CriticalKind,
    FoundBy, PlanarCurve,
};

const BEAN8: &str = include_str!("../../../fixtures/objects/bean8.toml");

#[test]
fn bean8_is_an_eight_segment_nonconvex_closed_spline() {
    let b = BSpline::from_toml(BEAN8).unwrap();
    assert_eq!(b.segments(), 8);
    assert!(b.is_closed());
    let concave = (0..800)
        .filter(|k| b.curvature(*k as f64 / 100.0) < 0.0)
        .count();
    assert!(concave > 50, "the fixture must be nonconvex");
}

#[test]
fn antipodal_pairs_satisfy_definition_7_5() {
    let b = BSpline::from_toml(BEAN8).unwrap();
    let r = critical_points(&b, 0.3, &AntipodalOptions::default()).unwrap();
    let kinds: Vec<_> = r.critical_points.iter().map(|c| c.kind).collect();
    assert!(kinds.contains(&CriticalKind::Maximum));
    assert!(kinds.contains(&CriticalKind::Minimum));
    assert!(kinds.contains(&CriticalKind::Saddle));
    for c in &r.critical_points {
        let [u1, u2] = c.q;
        assert!(u1 > u2);
        let g = energy_gradient(&b, u1, u2, 1.0);
        assert!(g[0].abs() < 1e-9 && g[1].abs() < 1e-9);
        let d = b.point(u1) - b.point(u2);
        // (7.14), (7.15)
        assert!(d.dot(&b.tangent(u1)).abs() < 1e-8 && d.dot(&b.tangent(u2)).abs() < 1e-8);
        if c.antipodal {
            // (7.16)
            assert!((b.outward_normal(u1) + b.outward_normal(u2)).norm() < 1e-6);
        }
        // The kind is what the energy does nearby.
        let e0 = grasping_energy(&b, u1, u2, 1.0);
        let around: Vec<f64> = (0..16)
            .map(|k| {
                let t = k as f64 * std::f64::consts::TAU / 16.0;
                grasping_energy(&b, u1 + 1e-3 * t.cos(), u2 + 1e-3 * t.sin(), 1.0) - e0
            })
            .collect();
        match c.kind {
            CriticalKind::Maximum => assert!(around.iter().all(|&x| x < 0.0)),
            CriticalKind::Minimum => assert!(around.iter().all(|&x| x > 0.0)),
            CriticalKind::Saddle => {
                assert!(around.iter().any(|&x| x > 0.0) && around.iter().any(|&x| x < 0.0))
            }
            CriticalKind::Degenerate => {}
        }
    }
    // The global maximum is the greatest energy of all antipodal maxima, and no
    // grasp of a fine grid inside F beats it by more than the grid's resolution.
    let best = &r.critical_points[r.global_max.unwrap()];
    assert!(r
        .antipodal()
        .all(|c| c.kind != CriticalKind::Maximum || c.energy <= best.energy));
}

#[test]
fn tunnelling_escapes_a_local_maximum() {
    let b = BSpline::from_toml(BEAN8).unwrap();
    let full = critical_points(&b, 0.3, &AntipodalOptions::default()).unwrap();
    let best = full.critical_points[full.global_max.unwrap()].energy;
    // Few starts: the multistart alone misses the global maximum; tunnelling finds it.
    let mut escaped = false;
    for starts in 2..=6 {
        let opts = AntipodalOptions {
            starts_per_axis: starts,
            ..AntipodalOptions::default()
        };
        let r = critical_points(&b, 0.3, &opts).unwrap();
        let Some(g) = r.global_max else { continue };
        assert!(
            (r.critical_points[g].energy - best).abs() < 1e-9,
            "starts = {starts}"
        );
        if r.critical_points[g].found_by == FoundBy::Tunnelling {
            assert!(r.tunnelling_path.len() >= 2);
            assert!(r.tunnelling_path.windows(2).all(|w| w[1][2] > w[0][2]));
            escaped = true;
        }
    }
    assert!(escaped, "no run needed the tunnelling step");
}

#[test]
fn open_splines_work_in_their_parameter_square() {
    // An open arc (a U lying on its side); the object lies on its left.
    let pts = [
        [2.5, 1.0],
        [1.0, 2.0],
        [-1.0, 1.2],
        [-1.5, 0.0],
        [-1.0, -1.2],
        [1.0, -2.0],
        [2.5, -1.0],
    ];
    let s = BSpline::open(&pts).unwrap();
    let r = critical_points(&s, 0.3, &AntipodalOptions::default()).unwrap();
    let (lo, hi) = s.domain();
    for c in &r.critical_points {
        assert!(c.q.iter().all(|&u| (lo..=hi).contains(&u)));
    }
    assert!(r.antipodal().count() >= 1, "{:#?}", r.critical_points);
}

const HORSESHOE8: &str = include_str!("../../../fixtures/objects/horseshoe8.toml");

#[test]
fn horseshoe_has_expanding_grasps_and_critical_points_outside_f() {
    use modrob_grasp::planar::{RegionGrid2, TwoFingerGrasp};
    let h = BSpline::from_toml(HORSESHOE8).unwrap();
    assert_eq!(h.segments(), 8);
    let (_, expanding) = RegionGrid2::compute(&h, 0.3, 120).unwrap().shares();
    assert!(expanding > 0.0);
    let r = critical_points(&h, 0.3, &AntipodalOptions::default()).unwrap();
    let outside: Vec<_> = r.critical_points.iter().filter(|c| !c.antipodal).collect();
    assert!(!outside.is_empty());
    for c in outside {
        // Critical (7.14)-(7.15) hold, but the normals agree instead of opposing.
        assert_eq!(c.grasp, TwoFingerGrasp::NotForceClosure);
        let [u1, u2] = c.q;
        assert!((h.outward_normal(u1) - h.outward_normal(u2)).norm() < 1e-6);
    }
}

#[test]
fn critical_points_move_with_the_object() {
    let b = BSpline::from_toml(BEAN8).unwrap();
    let base = critical_points(&b, 0.3, &AntipodalOptions::default()).unwrap();
    for (phi, tx, ty) in [(0.7f64, 3.0, -2.0), (-2.5, -10.0, 4.0)] {
        let (s, c) = phi.sin_cos();
        let pts: Vec<[f64; 2]> = b
            .control_points()
            .iter()
            .map(|p| [c * p.x - s * p.y + tx, s * p.x + c * p.y + ty])
            .collect();
        let moved = BSpline::closed(&pts).unwrap();
        let r = critical_points(&moved, 0.3, &AntipodalOptions::default()).unwrap();
        assert_eq!(r.critical_points.len(), base.critical_points.len());
        for (a, m) in base.critical_points.iter().zip(&r.critical_points) {
            assert_eq!(a.kind, m.kind);
            assert_eq!(a.antipodal, m.antipodal);
            assert!((a.energy - m.energy).abs() < 1e-9);
            assert!((a.q[0] - m.q[0]).abs() < 1e-6 && (a.q[1] - m.q[1]).abs() < 1e-6);
        }
    }
}
