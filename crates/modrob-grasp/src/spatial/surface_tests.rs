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

fn superquadric(profile: [f64; 2], e1: f64, section: [f64; 2], e2: f64) -> SphericalProduct {
    SphericalProduct::new(
        Curve::Superquadric {
            axes: profile,
            epsilon: e1,
        },
        Curve::Superquadric {
            axes: section,
            epsilon: e2,
        },
    )
    .unwrap()
}

/// Barr's inside-outside function of the superquadric f ⊗ g with profile axes
/// [b_1, b_2], exponent ε_1 and section axes [a_1, a_2], exponent ε_2:
/// F = (|x/(a_1 b_1)|^{2/ε_2} + |y/(a_2 b_1)|^{2/ε_2})^{ε_2/ε_1} + |z/b_2|^{2/ε_1},
/// and its gradient (the outward normal direction).
fn inside_outside(
    p: Vector3<f64>,
    b: [f64; 2],
    e1: f64,
    a: [f64; 2],
    e2: f64,
) -> (f64, Vector3<f64>) {
    let (sx, sy) = (a[0] * b[0], a[1] * b[0]);
    let (x, y, z) = (p.x / sx, p.y / sy, p.z / b[1]);
    let q = 2.0 / e2;
    let h = x.abs().powf(q) + y.abs().powf(q);
    let r = e2 / e1;
    let f = h.powf(r) + z.abs().powf(2.0 / e1);
    let dh = |t: f64, scale: f64| q * t.abs().powf(q - 1.0) * t.signum() / scale;
    let outer = if h > 0.0 { r * h.powf(r - 1.0) } else { 0.0 };
    let grad = Vector3::new(
        outer * dh(x, sx),
        outer * dh(y, sy),
        (2.0 / e1) * z.abs().powf(2.0 / e1 - 1.0) * z.signum() / b[1],
    );
    (f, grad)
}

#[test]
fn superquadrics_with_any_exponent_below_two_are_regular_with_true_normals() {
    for (b, e1, a, e2) in [
        ([1.0, 1.0], 0.5, [1.0, 1.0], 0.5),
        ([1.2, 0.8], 0.3, [1.0, 0.7], 0.6),
        ([1.0, 1.5], 1.5, [2.0, 1.0], 0.25),
        ([0.9, 1.1], 1.0, [1.3, 0.6], 1.8),
    ] {
        let s = superquadric(b, e1, a, e2);
        assert_eq!(
            (s.u_max(), s.v_max()),
            (std::f64::consts::PI, std::f64::consts::TAU)
        );
        // The poles (7.28): n⁺ = ±[0, 0, 1].
        assert!((s.point(0.0, 0.7).normal - Vector3::z()).norm() < 1e-12);
        assert!((s.point(s.u_max(), 2.0).normal + Vector3::z()).norm() < 1e-12);
        assert!((s.point(0.0, 0.7).position - Vector3::new(0.0, 0.0, b[1])).norm() < 1e-12);
        for i in 1..24 {
            for j in 0..24 {
                let (u, v) = (
                    s.u_max() * i as f64 / 24.0,
                    s.v_max() * (j as f64 + 0.1) / 24.0,
                );
                let p = s.point(u, v);
                // On Barr's surface F = 1 ...
                let (f, grad) = inside_outside(p.position, b, e1, a, e2);
                assert!((f - 1.0).abs() < 1e-9, "F = {f} at ({u}, {v})");
                // ... with the normal (7.28) along ∇F, outward, and s_u, s_v tangent.
                let grad = grad.normalize();
                assert!(
                    (p.normal - grad).norm() < 1e-7,
                    "({u}, {v}): {} vs {grad}",
                    p.normal
                );
                assert!(p.su.dot(&p.normal).abs() < 1e-9 && p.sv.dot(&p.normal).abs() < 1e-9);
                // (R-1): the tangents do not vanish off the poles.
                assert!(p.su.norm() > 1e-3 && p.sv.norm() > 1e-3, "({u}, {v})");
            }
        }
    }
}

#[test]
fn superquadric_reduces_to_barrs_ellipse_at_epsilon_one() {
    let s = superquadric([1.0, 0.5], 1.0, [2.0, 3.0], 1.0);
    let (u, v) = (0.9_f64, 2.1_f64);
    let p = s.point(u, v).position;
    let barr = Vector3::new(
        2.0 * u.sin() * v.cos(),
        3.0 * u.sin() * v.sin(),
        0.5 * u.cos(),
    );
    assert!((p - barr).norm() < 1e-15, "{p} vs {barr}");
}

#[test]
fn rounded_cube_has_antipodal_pairs_through_its_face_centres() {
    // ε = 0.5 in both curves: x⁴ + y⁴ + z⁴ = 1.
    let s = superquadric([1.0, 1.0], 0.5, [1.0, 1.0], 0.5);
    let options = AntipodalOptions {
        saddles: true,
        ..quick()
    };
    let grasps = antipodal_grasps(&s, options);
    for g in &grasps {
        assert!(is_antipodal(&s, g.q), "{g:?}");
        assert!(two_finger_fc(&s, g.q, options.mu).squeezing, "{g:?}");
    }
    // The three face-centre pairs (±x, ±y through D*_21, ±z the poles of D*_26):
    // E_3 = ½ · 2², saddles of E_3 (flat faces: the pair slides without changing E_3
    // to second order, and opens when the fingers move apart).
    for axis in 0..3 {
        let face = grasps.iter().find(|g| {
            let (a, b) = (Vector3::from(g.p1), Vector3::from(g.p2));
            (a[axis].abs() - 1.0).abs() < 1e-6 && (a + b).norm() < 1e-6 && a.norm() < 1.0 + 1e-6
        });
        let face = face.unwrap_or_else(|| panic!("no face pair on axis {axis}: {grasps:#?}"));
        assert!((face.energy - 2.0).abs() < 1e-9, "{face:?}");
        assert_eq!(face.extremum, Extremum::Saddle, "{face:?}");
        if axis == 2 {
            assert_eq!(face.subset, Subset::D26);
        } else {
            assert_eq!(face.subset, Subset::D21);
            // A critical point; a degenerate one (E_3 changes at fourth order along
            // the face), so the search stops where ∇E_3 ~ δ³ is small, not at 1e-12.
            let grad = antipodal::grasping_energy_gradient(&s, face.q);
            assert!(grad.iter().all(|x| x.abs() < 1e-6), "{grad:?}");
        }
    }
    // The global maxima are the four body diagonals: |p| = 3^{1/4}, E_3 = 2√3.
    let top: Vec<_> = grasps.iter().filter(|g| g.global_max).collect();
    assert!(!top.is_empty());
    for g in &top {
        assert!((g.energy - 2.0 * 3f64.sqrt()).abs() < 1e-8, "{g:?}");
        assert!(
            g.p1.iter()
                .all(|x| (x.abs() - 3f64.powf(-0.25)).abs() < 1e-5),
            "{g:?}"
        );
    }
    // Without saddles only the maxima remain, as in Table 7.2.
    let table = antipodal_grasps(&s, quick());
    assert!(table.iter().all(|g| g.extremum != Extremum::Saddle));
    assert!(table.iter().any(|g| g.global_max));
}

#[test]
fn shipped_rounded_box_fixture() {
    let path = format!(
        "{}/../../fixtures/grasps/surface-rounded-box.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let s = SphericalProduct::from_json(&std::fs::read_to_string(path).unwrap()).unwrap();
    let options = AntipodalOptions {
        saddles: true,
        ..quick()
    };
    let grasps = antipodal_grasps(&s, options);
    // Box half-widths 1.2, 1.0, 0.8: one face-centre pair per axis, E_3 = 2 a².
    for (axis, half) in [(0, 1.2), (1, 1.0), (2, 0.8)] {
        assert!(
            grasps.iter().any(|g| {
                let a = Vector3::from(g.p1);
                (a[axis].abs() - half).abs() < 1e-6 && (g.energy - 2.0 * half * half).abs() < 1e-8
            }),
            "axis {axis}: {grasps:#?}"
        );
    }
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
    // ε ≥ 2: the superellipse has corners on its axes, no regular parameterisation (R-1).
    for epsilon in [2.0, 3.5] {
        let e = SphericalProduct::new(
            Curve::Superquadric {
                axes: [1.0, 1.0],
                epsilon: 1.0,
            },
            Curve::Superquadric {
                axes: [1.0, 1.0],
                epsilon,
            },
        )
        .unwrap_err();
        assert!(e.to_string().contains("(R-1)"), "{e}");
        assert!(e.to_string().starts_with("surface: section:"), "{e}");
    }
    for epsilon in [0.0, -1.0, f64::NAN] {
        assert!(SphericalProduct::new(
            Curve::Superquadric {
                axes: [1.0, 1.0],
                epsilon,
            },
            Curve::Superquadric {
                axes: [1.0, 1.0],
                epsilon: 1.0,
            },
        )
        .is_err());
    }
    // A profile that does not start on the axis (R-2).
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
    // A section that is not star-shaped about the axis (R-3): a circle off the origin.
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
        Err(SpatialError::Surface(_))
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

#[test]
fn antipodal_grasps_do_not_depend_on_the_units() {
    // The rounded box of the issue and the shipped peanut (a B-spline profile),
    // scaled from 1e-20 to 1e20: the same grasps, scaled.
    let boxy = superquadric([1.0, 0.8], 0.5, [1.2, 1.0], 0.5);
    for s in [boxy, shipped()] {
        let base = antipodal_grasps(&s, quick());
        assert!(!base.is_empty());
        for k in [1e-20, 1e-7, 1e7, 1e20] {
            let big = s.scaled(k).unwrap();
            let got = antipodal_grasps(&big, quick());
            assert_eq!(got.len(), base.len(), "k = {k}");
            // The public tests agree at every scale too.
            for b in &base {
                assert!(is_antipodal(&big, b.q), "k = {k}");
                assert!(
                    two_finger_fc(&big, b.q, quick().mu).force_closure(),
                    "k = {k}"
                );
            }
            let near = |x: [f64; 3], y: [f64; 3]| {
                x.iter()
                    .zip(&y)
                    .all(|(a, b)| (a / k - b).abs() <= 1e-6 * s.size())
            };
            for (g, b) in got.iter().zip(&base) {
                // Listed by decreasing E_3; mirror images share it, in any order.
                assert!(
                    (g.energy / (k * k) - b.energy).abs() <= 1e-6 * b.energy,
                    "k = {k}"
                );
                assert!(
                    base.iter().any(|b| (near(g.p1, b.p1) && near(g.p2, b.p2))
                        || (near(g.p1, b.p2) && near(g.p2, b.p1))),
                    "k = {k}: {g:?}"
                );
            }
        }
    }
}

#[test]
fn unusable_numbers_are_refused_naming_the_field() {
    let surface = |profile: &str| {
        SphericalProduct::from_json(&format!(
            r#"{{"profile": {profile}, "section": {{"kind": "superquadric", "axes": [1, 1], "epsilon": 1}}}}"#
        ))
        .unwrap_err()
        .to_string()
    };
    let e = surface(r#"{"kind": "superquadric", "axes": [1e308, 1], "epsilon": 1}"#);
    assert!(
        e.contains("profile") && e.contains("axes[0] = 1e308"),
        "{e}"
    );
    let e = surface(r#"{"kind": "superquadric", "axes": [1e20, 1], "epsilon": 0.5}"#);
    assert!(e.contains("aspect ratio 1e20"), "{e}");
    let e = surface(r#"{"kind": "superquadric", "axes": [1, 1, 3], "epsilon": 1}"#);
    assert!(e.contains("profile") && e.contains("3 numbers"), "{e}");
    for bad in ["[0, 1, 7]", "[0, 1, 7, 8, 9]", "[0]"] {
        let e = surface(&format!(
            r#"{{"kind": "bspline", "control": [[0, 1], {bad}, [1, -1], [0, -1]]}}"#
        ));
        assert!(e.contains("profile: control point 2"), "{e}");
    }
    // The surface itself: a profile × section product beyond the energy's range.
    let e = SphericalProduct::new(
        Curve::Superquadric {
            axes: [1e100, 1e100],
            epsilon: 1.0,
        },
        Curve::Superquadric {
            axes: [1e100, 1e100],
            epsilon: 1.0,
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("surface's size"), "{e}");
}
