//! Tests of spherical-product surfaces and 3-D antipodal grasps.

use super::*;
use nalgebra::Vector3;

fn ellipsoid(a: f64, b: f64, c: f64) -> SphericalProduct {
    SphericalProduct::new(
        Curve::Superquadric {
            axes: [1.0, c],
            epsilon: 1.0,
        },
        Curve::Superquadric {
            axes: [a, b],
            epsilon: 1.0,
        },
    )
    .unwrap()
}

pub(crate) fn shipped() -> SphericalProduct {
    let path = format!(
        "{}/../../fixtures/grasps/surface-peanut.json",
        env!("CARGO_MANIFEST_DIR")
    );
    SphericalProduct::from_json(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn quick() -> AntipodalOptions {
    AntipodalOptions {
        starts_u: 3,
        starts_v: 4,
        ..AntipodalOptions::default()
    }
}

#[test]
fn ellipsoid_points_and_normals_including_the_poles() {
    let s = ellipsoid(3.0, 2.0, 1.0);
    let north = s.point(0.0, 1.3);
    assert!((north.position - Vector3::new(0.0, 0.0, 1.0)).norm() < 1e-12);
    assert!(
        (north.normal - Vector3::z()).norm() < 1e-12,
        "{}",
        north.normal
    );
    let south = s.point(s.u_max(), 0.4);
    assert!((south.normal + Vector3::z()).norm() < 1e-12);
    // Elsewhere the normal is the gradient of x²/a² + y²/b² + z²/c², outward.
    for (u, v) in [(0.7, 0.3), (1.9, 4.0), (2.5, 2.2)] {
        let p = s.point(u, v);
        let grad = Vector3::new(p.position.x / 9.0, p.position.y / 4.0, p.position.z).normalize();
        assert!(
            (p.normal - grad).norm() < 1e-10,
            "({u}, {v}): {} vs {grad}",
            p.normal
        );
        // (7.28): parallel to s_u × s_v.
        assert!(p.su.cross(&p.sv).normalize().cross(&p.normal).norm() < 1e-10);
    }
    // The contact frame is a rotation with the inward normal first.
    let c = s.contact(0.0, 0.0);
    assert!((c.frame.transpose() * c.frame - nalgebra::Matrix3::identity()).amax() < 1e-12);
    assert!((c.normal() + Vector3::z()).norm() < 1e-12);
}

#[test]
fn ellipsoid_antipodal_grasp_is_the_major_axis() {
    let s = ellipsoid(3.0, 2.0, 1.0);
    let grasps = antipodal_grasps(&s, quick());
    let top = &grasps[0];
    assert!(top.global_max && top.extremum == Extremum::Max);
    assert!((top.energy - 18.0).abs() < 1e-8, "{top:?}"); // ½ (2·3)²
    assert!((top.p1[0].abs() - 3.0).abs() < 1e-5 && top.squeezing);
    // The B and C axes (the C axis is the pole pair of D*_26) are saddles of E_3:
    // the only grasp listed is the major axis, once.
    assert_eq!(grasps.len(), 1, "{grasps:#?}");
    assert!(is_antipodal(&s, top.q) && two_finger_fc(&s, top.q, 0.2).force_closure());
}

#[test]
fn two_finger_fc_regions() {
    let s = ellipsoid(3.0, 2.0, 1.0);
    // Poles: the chord is the z-axis, inside both inward cones (D*_26).
    let q = [0.0, 0.0, s.u_max(), 0.0];
    assert_eq!(Subset::of(q, s.u_max()), Subset::D26);
    let fc = two_finger_fc(&s, q, 0.1);
    assert!(fc.squeezing && !fc.expanding && fc.g1_minus > 0.0 && fc.g2_minus > 0.0);
    // Two points on the same side are not force closure.
    let q = [1.0, 0.0, 1.2, 0.3];
    assert_eq!(Subset::of(q, s.u_max()), Subset::D21);
    assert!(!two_finger_fc(&s, q, 0.3).force_closure());
    // Finger 1 at the north pole, finger 2 near the south pole: FC for large μ only.
    let q = [0.0, 0.0, 2.9, 0.0];
    assert_eq!(Subset::of(q, s.u_max()), Subset::D22);
    assert!(two_finger_fc(&s, q, 1.0).force_closure());
    assert!(!two_finger_fc(&s, q, 0.01).force_closure());
    assert_eq!(
        Subset::of([1.0, 0.0, s.u_max(), 0.0], s.u_max()),
        Subset::D25
    );
}

#[test]
fn smoothness_conditions_are_checked() {
    // ε ≠ 1: the superquadric's derivative vanishes or blows up on the axes.
    let e = SphericalProduct::new(
        Curve::Superquadric {
            axes: [1.0, 1.0],
            epsilon: 1.0,
        },
        Curve::Superquadric {
            axes: [1.0, 1.0],
            epsilon: 0.5,
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("(R-1)"), "{e}");
    // A profile that does not start on the axis.
    let e = SphericalProduct::new(
        Curve::Bspline {
            control: vec![[0.2, 1.0], [0.5, 0.5], [0.5, -0.5], [0.2, -1.0]],
        },
        Curve::Superquadric {
            axes: [1.0, 1.0],
            epsilon: 1.0,
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("(R-2)"), "{e}");
    // A section that is not star-shaped about the axis: a circle off the origin.
    let e = SphericalProduct::new(
        Curve::Superquadric {
            axes: [1.0, 1.0],
            epsilon: 1.0,
        },
        Curve::Bspline {
            control: vec![[3.0, 0.0], [4.0, 1.0], [5.0, 0.0], [4.0, -1.0]],
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("(R-3)"), "{e}");
    assert!(matches!(
        SphericalProduct::from_json("{\"profile\": 3}"),
        Err(SpatialError::Parse(_))
    ));
}

#[test]
fn shipped_surface_has_local_maxima() {
    let s = shipped();
    let grasps = antipodal_grasps(&s, quick());
    let maxima = grasps
        .iter()
        .filter(|g| g.extremum == Extremum::Max)
        .count();
    assert!(maxima >= 2, "{grasps:#?}");
    for g in &grasps {
        assert!(is_antipodal(&s, g.q), "{g:?}");
        // Away from the poles a critical point of E_3: the gradient vanishes.
        if g.subset == Subset::D21 {
            let grad = antipodal::grasping_energy_gradient(&s, g.q);
            assert!(grad.iter().all(|x| x.abs() < 1e-5), "{g:?}: {grad:?}");
        }
    }
}
