//! Unit tests of the spatial force-closure test: the paper's examples, degenerate
//! verdicts and bad input.

use super::*;
use nalgebra::Vector3;

fn fixture_text(name: &str) -> String {
    let path = format!(
        "{}/../../fixtures/grasps/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

pub(crate) fn fixture(name: &str) -> GraspInput {
    GraspInput::from_json(&fixture_text(name)).unwrap()
}

fn bottle_fixture(name: &str) -> BottleGraspInput {
    BottleGraspInput::from_json(&fixture_text(name)).unwrap()
}

fn options(scaling: WrenchScaling, solver: LpSolver) -> Options {
    Options { scaling, solver }
}

fn z_of(grasp: &Grasp, scaling: WrenchScaling, solver: LpSolver) -> f64 {
    force_closure(grasp, options(scaling, solver))
        .unwrap()
        .z_max
        .unwrap()
}

#[test]
fn example1_unit_wrenches_reproduce_printed_values() {
    for (name, printed, fc) in [
        ("zq-example1-mu03.json", 1.1926, false),
        ("zq-example1-mu05.json", 0.7421, true),
    ] {
        let input = fixture(name);
        let grasp = input.to_grasp().unwrap();
        let r = force_closure(&grasp, Options::default()).unwrap();
        let z = r.z_max.unwrap();
        assert!(
            (z - printed).abs() < 5e-5,
            "{name}: {z} vs printed {printed}"
        );
        assert_eq!(r.force_closure, fc);
        assert_eq!(r.reason, Reason::RayShooting);
        assert_eq!(r.wrenches, WrenchScaling::Unit);
        assert_eq!(r.primitive_wrenches, 400);
        // Erratum 11: P is printed with five components; ours has a zero among
        // components 4 and 5, and the other five match the print.
        let p = r.centroid;
        let printed_p = input.printed.unwrap().centroid;
        assert_eq!(printed_p.len(), 5);
        let five = [p[0], p[1], p[2], p[3], p[5]];
        assert!(p[4].abs() < 1e-12);
        for (a, b) in five.iter().zip(&printed_p) {
            assert!(
                (a - b).abs() < 6e-5,
                "{name}: P {p:?} vs printed {printed_p:?}"
            );
        }
    }
}

#[test]
fn example1_raw_wrenches_give_erratum_13_values_and_same_verdicts() {
    for (name, expected, fc) in [
        ("zq-example1-mu03.json", 1.1705, false),
        ("zq-example1-mu05.json", 0.7493, true),
    ] {
        let grasp = fixture(name).to_grasp().unwrap();
        let r = force_closure(&grasp, options(WrenchScaling::Raw, LpSolver::Dense)).unwrap();
        let z = r.z_max.unwrap();
        assert!((z - expected).abs() < 5e-5, "{name}: raw {z} vs {expected}");
        assert_eq!(r.force_closure, fc);
        assert_eq!(r.wrenches, WrenchScaling::Raw);
    }
}

#[test]
fn example2_printed_frames_match_erratum_14() {
    // Printed frames: 8.0602 (three fingers) and 0.5161 (four fingers), erratum 14.
    for (name, expected, fc) in [
        ("zq-example2-three-fingers.json", 8.0602, false),
        ("zq-example2-four-fingers.json", 0.5161, true),
    ] {
        let input = fixture(name);
        let grasp = input.to_grasp().unwrap();
        let r = force_closure(&grasp, Options::default()).unwrap();
        let z = r.z_max.unwrap();
        assert!((z - expected).abs() < 5e-4, "{name}: {z} vs {expected}");
        assert_eq!(r.force_closure, fc);
        let printed = input.printed.unwrap();
        assert!((z - printed.z_max).abs() < 5e-3, "erratum 14 tolerance");
        for (a, b) in r.centroid.iter().zip(&printed.centroid) {
            // The print rounds (or truncates) to four decimals.
            assert!(
                (a - b).abs() < 1e-4,
                "{name}: P {:?} vs {:?}",
                r.centroid,
                printed.centroid
            );
        }
    }
}

#[test]
fn example2_frames_rebuilt_from_surface_parameters() {
    let three = bottle_fixture("zq-example2-three-fingers-bottle.json");
    let g3 = three.to_grasp().unwrap();
    let z3 = z_of(&g3, WrenchScaling::Unit, LpSolver::Dense);
    assert!((z3 - 8.0629).abs() < 5e-4, "three fingers rebuilt: {z3}");
    let four = bottle_fixture("zq-example2-four-fingers-bottle.json");
    let g4 = four.to_grasp().unwrap();
    let z4 = z_of(&g4, WrenchScaling::Unit, LpSolver::Dense);
    assert!(
        (z4 - 0.5159).abs() < 5e-3 && z4 < 1.0,
        "four fingers rebuilt: {z4}"
    );
    // The rebuilt frames agree with the printed ones to the printed four decimals.
    for (bottle, printed) in [
        (&g3, "zq-example2-three-fingers.json"),
        (&g4, "zq-example2-four-fingers.json"),
    ] {
        let printed = fixture(printed).to_grasp().unwrap();
        for (a, b) in bottle.contacts().iter().zip(printed.contacts()) {
            assert!(
                (a.frame - b.frame).amax() < 2e-4,
                "{} vs {}",
                a.frame,
                b.frame
            );
            assert!((a.position - b.position).amax() < 1e-4);
        }
    }
}

#[test]
fn dense_simplex_agrees_with_clarabel_on_the_examples() {
    for name in [
        "zq-example1-mu03.json",
        "zq-example1-mu05.json",
        "zq-example2-three-fingers.json",
        "zq-example2-four-fingers.json",
    ] {
        let grasp = fixture(name).to_grasp().unwrap();
        for scaling in [WrenchScaling::Unit, WrenchScaling::Raw] {
            let dense = z_of(&grasp, scaling, LpSolver::Dense);
            let ipm = z_of(&grasp, scaling, LpSolver::Clarabel);
            assert!(
                (dense - ipm).abs() < 1e-6 * dense.max(1.0),
                "{name} {scaling}: {dense} vs {ipm}"
            );
        }
    }
}

#[test]
fn liu_steps_agree_with_the_shortcut() {
    for name in [
        "zq-example1-mu03.json",
        "zq-example1-mu05.json",
        "zq-example2-four-fingers.json",
    ] {
        let grasp = fixture(name).to_grasp().unwrap();
        let r = force_closure(&grasp, Options::default()).unwrap();
        let liu = r.liu.unwrap();
        // Eq. (6): z_max = d_2 / d_1; Thm. 1 and Thm. 2 give the same verdict.
        assert!((liu.d2 / liu.d1 - r.z_max.unwrap()).abs() < 1e-9);
        assert_eq!(liu.force_closure, r.force_closure);
        // Q lies on the facet hyperplane (3), which holds at least six wrenches.
        let e = Vector6::from_column_slice(&liu.facet);
        let q = Vector6::from_column_slice(&liu.q);
        let p = Vector6::from_column_slice(&r.centroid);
        assert!(((q - p).dot(&e) - 1.0).abs() < 1e-9);
        assert!(liu.facet_wrenches >= 6, "{name}: {}", liu.facet_wrenches);
    }
}

use nalgebra::Vector6;

fn contact(position: [f64; 3], normal: [f64; 3]) -> Contact {
    Contact::from_normal(Vector3::from(position), Vector3::from(normal).normalize())
}

#[test]
fn too_few_wrenches_is_a_verdict() {
    // Two contacts of three-sided pyramids: six wrenches.
    let g = Grasp::new(
        0.5,
        3,
        ContactModel::PointWithFriction,
        vec![
            contact([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]),
            contact([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
        ],
    )
    .unwrap();
    let r = force_closure(&g, Options::default()).unwrap();
    assert_eq!(r.reason, Reason::TooFewWrenches { count: 6 });
    assert!(!r.force_closure);
    assert_eq!(r.z_max, None);
}

#[test]
fn two_point_contacts_are_rank_deficient() {
    // Two antipodal point contacts cannot resist a moment about their common line.
    let g = Grasp::new(
        0.5,
        8,
        ContactModel::PointWithFriction,
        vec![
            contact([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]),
            contact([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
        ],
    )
    .unwrap();
    for solver in [LpSolver::Dense, LpSolver::Clarabel] {
        let r = force_closure(&g, options(WrenchScaling::Unit, solver)).unwrap();
        assert!(!r.force_closure, "{solver:?}");
        assert_eq!(r.reason, Reason::RankDeficient { rank: 5 }, "{solver:?}");
        assert_eq!(r.z_max, None);
    }
    let exact = force_closure_exact(&g).unwrap();
    assert_eq!(exact.reason, Reason::RankDeficient { rank: 5 });
}

#[test]
fn two_soft_fingers_can_be_force_closure() {
    // Thesis 7.2.3 (Nguyen): two soft fingers whose connecting line lies inside
    // both friction cones are force closure.
    let contacts = vec![
        contact([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]),
        contact([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
    ];
    let soft = Grasp::new(
        0.5,
        16,
        ContactModel::SoftFinger { gamma: 0.1 },
        contacts.clone(),
    )
    .unwrap();
    for scaling in [WrenchScaling::Unit, WrenchScaling::Raw] {
        let r = force_closure(&soft, options(scaling, LpSolver::Dense)).unwrap();
        assert!(r.force_closure, "{r:?}");
        assert_eq!(r.primitive_wrenches, 64);
    }
    let exact = force_closure_exact(&soft).unwrap();
    assert!(exact.force_closure);
    // The line between the contacts outside the cones: tilt both normals by 60°.
    let tilted = vec![
        contact([1.0, 0.0, 0.0], [-0.5, 0.866, 0.0]),
        contact([-1.0, 0.0, 0.0], [0.5, 0.866, 0.0]),
    ];
    let soft = Grasp::new(0.5, 16, ContactModel::SoftFinger { gamma: 0.1 }, tilted).unwrap();
    assert!(
        !force_closure(&soft, Options::default())
            .unwrap()
            .force_closure
    );
    assert!(!force_closure_exact(&soft).unwrap().force_closure);
}

#[test]
fn centroid_at_origin_is_force_closure_without_lp() {
    // Six contacts at the face centres of a cube, normals inward, μ > 0: the raw
    // centroid is exactly the origin by symmetry.
    let mut cs = Vec::new();
    for k in 0..3 {
        for s in [1.0, -1.0] {
            let mut p = [0.0; 3];
            p[k] = s;
            let mut n = [0.0; 3];
            n[k] = -s;
            cs.push(contact(p, n));
        }
    }
    let g = Grasp::new(0.3, 4, ContactModel::PointWithFriction, cs.clone()).unwrap();
    let r = force_closure(&g, options(WrenchScaling::Raw, LpSolver::Dense)).unwrap();
    assert!(r.force_closure);
    assert_eq!(r.reason, Reason::CentroidAtOrigin);
    assert_eq!(r.z_max, Some(0.0));
    assert_eq!(r.solver, None);
    // P near (not at) the origin: the LP runs with t = −P/‖P‖ and z_max is tiny.
    cs[0].position.y += 1e-7;
    let near = Grasp::new(0.3, 4, ContactModel::PointWithFriction, cs).unwrap();
    for solver in [LpSolver::Dense, LpSolver::Clarabel] {
        let r = force_closure(&near, options(WrenchScaling::Raw, solver)).unwrap();
        assert_eq!(r.reason, Reason::RayShooting);
        let z = r.z_max.unwrap();
        assert!(r.force_closure && z > 0.0 && z < 1e-6, "{solver:?}: {z}");
    }
    assert!(force_closure_exact(&near).unwrap().force_closure);
}

#[test]
fn frictionless_contacts_three_is_never_force_closure() {
    // μ = 0 with three contacts: every pyramid collapses to its normal.
    let g = Grasp::new(
        0.0,
        10,
        ContactModel::PointWithFriction,
        vec![
            contact([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]),
            contact([0.0, 1.0, 0.0], [0.0, -1.0, 0.0]),
            contact([0.0, 0.0, 1.0], [0.0, 0.0, -1.0]),
        ],
    )
    .unwrap();
    let r = force_closure(&g, Options::default()).unwrap();
    assert!(!r.force_closure);
    // Three normal forces span (at most) three dimensions of wrench space.
    assert!(matches!(r.reason, Reason::RankDeficient { rank } if rank <= 3));
}

#[test]
fn one_sided_grasp_is_unbounded_not_force_closure() {
    // Four contacts all pushing in +z: the wrench set spans ℝ⁶ but misses the
    // origin by far; z_max is finite and > 1, or the LP is unbounded.
    let cs = vec![
        contact([1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        contact([0.0, 1.0, 0.0], [0.0, 0.0, 1.0]),
        contact([-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        contact([0.0, -1.0, 0.5], [0.1, 0.0, 1.0]),
    ];
    let g = Grasp::new(0.5, 12, ContactModel::PointWithFriction, cs).unwrap();
    for solver in [LpSolver::Dense, LpSolver::Clarabel] {
        let r = force_closure(&g, options(WrenchScaling::Raw, solver)).unwrap();
        assert!(!r.force_closure);
        match r.reason {
            Reason::RayShooting => assert!(r.z_max.unwrap() > 1.0),
            Reason::Unbounded => assert_eq!(r.z_max, None),
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn exact_cones_bracket_the_pyramid() {
    let grasp = fixture("zq-example1-mu05.json").to_grasp().unwrap();
    let exact = force_closure_exact(&grasp).unwrap().z_max.unwrap();
    let pyramid = z_of(&grasp, WrenchScaling::Raw, LpSolver::Dense);
    let m = grasp.sides() as f64;
    let shrunk = grasp
        .with_mu(grasp.mu() * (std::f64::consts::PI / m).cos())
        .unwrap();
    let outer = force_closure_exact(&shrunk).unwrap().z_max.unwrap();
    assert!(
        exact <= pyramid + 1e-7 && pyramid <= outer + 1e-7,
        "{exact} {pyramid} {outer}"
    );
    assert!(pyramid - exact < 1e-3);
    // Coarse pyramids are further from the cone but still above it.
    let coarse = z_of(
        &grasp.with_sides(4).unwrap(),
        WrenchScaling::Raw,
        LpSolver::Dense,
    );
    assert!(coarse >= pyramid - 1e-9);
    assert!(matches!(
        ForceClosureTest::new().test_exact(&grasp, WrenchScaling::Unit),
        Err(SpatialError::ExactNeedsRaw)
    ));
}

fn bad(json: &str) -> SpatialError {
    match GraspInput::from_json(json).and_then(|i| i.to_grasp()) {
        Ok(_) => panic!("accepted {json}"),
        Err(e) => e,
    }
}

const GOOD_CONTACT: &str =
    r#"{"position": [2, 0, 0], "frame": [[-1, 0, 0], [0, 0, 1], [0, 1, 0]]}"#;

/// The error for a grasp of [`GOOD_CONTACT`] and `second` (a contact's JSON),
/// asserted to match `pattern`.
macro_rules! bad_second {
    ($second:expr, $pattern:pat) => {{
        let e = bad(&format!(
            r#"{{"mu": 0.3, "sides": 10, "contacts": [{GOOD_CONTACT}, {}]}}"#,
            $second
        ));
        assert!(matches!(e, $pattern), "{e}");
        e
    }};
}

#[test]
fn bad_input_is_an_error_naming_the_contact() {
    assert_eq!(
        bad(&format!(
            r#"{{"mu": -0.1, "sides": 10, "contacts": [{GOOD_CONTACT}]}}"#
        )),
        SpatialError::Friction(-0.1)
    );
    assert_eq!(
        bad(&format!(
            r#"{{"mu": 0.1, "sides": 2, "contacts": [{GOOD_CONTACT}]}}"#
        )),
        SpatialError::Sides(2)
    );
    assert_eq!(
        bad(r#"{"mu": 0.1, "sides": 5, "contacts": []}"#),
        SpatialError::NoContacts
    );
    let e = bad_second!(
        r#"{"position": [0, 0, 0], "frame": [[1, 0, 0], [0, 2, 0], [0, 0, 1]]}"#,
        SpatialError::NotRotation { contact: 2, .. }
    );
    assert!(
        e.to_string()
            .starts_with("contact 2: frame is not a rotation"),
        "{e}"
    );
    // A reflection is orthogonal but not a rotation.
    bad_second!(
        r#"{"position": [0, 0, 0], "frame": [[1, 0, 0], [0, 1, 0], [0, 0, -1]]}"#,
        SpatialError::NotRotation { contact: 2, .. }
    );
    bad_second!(
        r#"{"position": [0, 0], "frame": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}"#,
        SpatialError::Shape {
            contact: 2,
            field: "position",
            ..
        }
    );
    bad_second!(
        r#"{"position": [0, 0, 0], "frame": [[1, 0, 0], [0, 1, 0]]}"#,
        SpatialError::Shape {
            contact: 2,
            field: "frame",
            ..
        }
    );
    // JSON has no NaN literal; a huge exponent parses to infinity in serde_json or
    // fails: either way an error, not a panic.
    bad_second!(
        r#"{"position": [1e999, 0, 0], "frame": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}"#,
        SpatialError::Parse(_) | SpatialError::NotFinite { contact: 2, .. }
    );
    assert!(matches!(bad("{\"mu\": 0.3,"), SpatialError::Parse(_)));
    // A malformed contact is named.
    for second in [
        r#"{"position": "here", "frame": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}"#,
        r#"{"frame": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}"#,
        r#"{"position": [0, 0, 0], "frame": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "normal": 1}"#,
        r#"{"position": [0, null, 0], "frame": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}"#,
    ] {
        let e = bad_second!(second, SpatialError::Parse(_));
        assert!(
            e.to_string()
                .starts_with("malformed grasp input: contact 2: "),
            "{e}"
        );
    }
    // NaN is not JSON: a parse error, never a panic.
    bad_second!(
        r#"{"position": [NaN, 0, 0], "frame": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}"#,
        SpatialError::Parse(_)
    );
    assert!(matches!(
        bad(r#"{"mu": 0.3, "sides": 10, "contacts": [], "extra": 1}"#),
        SpatialError::Parse(_)
    ));
    assert!(matches!(
        bad(r#"{"mu": 0.3, "sides": -4, "contacts": []}"#),
        SpatialError::Parse(_)
    ));
    // The rotation tolerance is stated (FRAME_ORTHONORMALITY) and applied both ways:
    // a frame off by a third of it is used as given, one off by three times is refused.
    let tilted = |eps: f64| {
        let mut c = contact([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]);
        c.frame[(0, 0)] *= 1.0 + eps;
        Grasp::new(0.3, 10, ContactModel::PointWithFriction, vec![c])
    };
    let tol = tolerance::FRAME_ORTHONORMALITY;
    assert!(tilted(tol / 3.0 / 2.0).is_ok());
    match tilted(3.0 * tol / 2.0) {
        Err(SpatialError::NotRotation {
            contact: 1,
            deviation,
            tolerance,
            ..
        }) => {
            assert!(deviation > tol && tolerance == tol, "{deviation}");
        }
        other => panic!("{other:?}"),
    }
    // NaN in a frame through the library API.
    let mut c = contact([0.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
    c.frame[(2, 1)] = f64::NAN;
    assert_eq!(
        Grasp::new(0.3, 10, ContactModel::PointWithFriction, vec![c]),
        Err(SpatialError::NotFinite {
            contact: 1,
            field: "frame"
        })
    );
    // Infinite μ and absurd pyramid sides.
    assert!(matches!(
        Grasp::new(f64::INFINITY, 10, ContactModel::PointWithFriction, vec![c]),
        Err(SpatialError::Friction(_))
    ));
    assert_eq!(
        Grasp::new(
            0.3,
            contact::MAX_SIDES + 1,
            ContactModel::PointWithFriction,
            vec![c]
        ),
        Err(SpatialError::Sides(contact::MAX_SIDES + 1))
    );
    assert_eq!(
        Grasp::new(0.3, 10, ContactModel::PointWithFriction, vec![]),
        Err(SpatialError::NoContacts)
    );
    // NaN through the library API.
    let mut c = contact([0.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
    c.position.y = f64::NAN;
    assert_eq!(
        Grasp::new(
            0.3,
            10,
            ContactModel::PointWithFriction,
            vec![contact([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]), c]
        ),
        Err(SpatialError::NotFinite {
            contact: 2,
            field: "position"
        })
    );
    assert_eq!(
        Grasp::new(f64::NAN, 10, ContactModel::PointWithFriction, vec![c])
            .unwrap_err()
            .to_string(),
        "friction coefficient mu = NaN must be finite and non-negative"
    );
    assert!(matches!(
        Grasp::new(
            0.3,
            10,
            ContactModel::SoftFinger { gamma: -1.0 },
            vec![contact([0.0; 3], [1.0, 0.0, 0.0])]
        ),
        Err(SpatialError::Torsion(_))
    ));
}

#[test]
fn json_round_trip() {
    let g = fixture("zq-example2-four-fingers.json").to_grasp().unwrap();
    let text = serde_json::to_string(&GraspInput::from_grasp(&g)).unwrap();
    assert_eq!(GraspInput::from_json(&text).unwrap().to_grasp().unwrap(), g);
}

#[test]
fn soft_finger_json_and_bad_gamma() {
    let text = r#"{"mu": 0.5, "sides": 16, "gamma": 0.1, "contacts": [
            {"position": [1, 0, 0], "frame": [[-1, 0, 0], [0, 1, 0], [0, 0, -1]]},
            {"position": [-1, 0, 0], "frame": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}]}"#;
    let g = GraspInput::from_json(text).unwrap().to_grasp().unwrap();
    assert_eq!(g.model(), ContactModel::SoftFinger { gamma: 0.1 });
    let r = force_closure(&g, Options::default()).unwrap();
    assert!(r.force_closure && r.primitive_wrenches == 64);
    // The same contacts as point contacts are rank deficient.
    let point = GraspInput::from_json(&text.replace(r#""gamma": 0.1, "#, ""))
        .unwrap()
        .to_grasp()
        .unwrap();
    assert!(
        !force_closure(&point, Options::default())
            .unwrap()
            .force_closure
    );
    let bad = text.replace("0.1", "-0.1");
    assert_eq!(bad_gamma(&bad), SpatialError::Torsion(-0.1));
}

fn bad_gamma(text: &str) -> SpatialError {
    GraspInput::from_json(text).unwrap().to_grasp().unwrap_err()
}

#[test]
fn one_workspace_gives_the_results_of_fresh_ones() {
    // The workspace keeps its buffers and its clarabel SOCP between grasps of
    // different sizes and contact models; each result must equal a fresh test's.
    let mut grasps: Vec<Grasp> = [
        "zq-example1-mu03.json",
        "zq-example2-four-fingers.json",
        "zq-example1-mu05.json",
        "zq-example2-three-fingers.json",
    ]
    .iter()
    .map(|f| fixture(f).to_grasp().unwrap())
    .collect();
    let soft = GraspInput::from_json(
        r#"{"mu": 0.5, "sides": 16, "gamma": 0.1, "contacts": [
            {"position": [1, 0, 0], "frame": [[-1, 0, 0], [0, 1, 0], [0, 0, -1]]},
            {"position": [-1, 0, 0], "frame": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}]}"#,
    )
    .unwrap()
    .to_grasp()
    .unwrap();
    grasps.push(soft);
    grasps.push(grasps[1].clone());
    let mut shared = ForceClosureTest::new();
    for g in &grasps {
        for scaling in [WrenchScaling::Unit, WrenchScaling::Raw] {
            let options = Options {
                scaling,
                solver: LpSolver::Dense,
            };
            assert_eq!(
                shared.test(g, options).unwrap(),
                ForceClosureTest::new().test(g, options).unwrap()
            );
        }
        let reused = shared.test_exact(g, WrenchScaling::Raw).unwrap();
        let fresh = ForceClosureTest::new()
            .test_exact(g, WrenchScaling::Raw)
            .unwrap();
        assert_eq!(reused.force_closure, fresh.force_closure);
        let (a, b) = (reused.z_max.unwrap(), fresh.z_max.unwrap());
        assert!((a - b).abs() <= 1e-9 * a.max(1.0), "{a} vs {b}");
    }
}

#[test]
fn liu_facet_count_of_the_dense_simplex_matches_a_direct_count() {
    // The dense simplex counts the wrenches on the facet during its last pricing pass;
    // clarabel's path counts them directly from E. Both name the same facet F.
    for f in ["zq-example1-mu05.json", "zq-example2-four-fingers.json"] {
        let g = fixture(f).to_grasp().unwrap();
        let dense = force_closure(&g, options(WrenchScaling::Unit, LpSolver::Dense)).unwrap();
        let mut w = Vec::new();
        primitive_wrenches(&g, WrenchScaling::Unit, &mut w);
        let p = centroid(&w);
        let e = Vector6::from(dense.liu.unwrap().facet);
        let direct = w
            .iter()
            .filter(|x| ((*x - p).dot(&e) - 1.0).abs() < tolerance::FACET)
            .count();
        assert_eq!(dense.liu.unwrap().facet_wrenches, direct, "{f}");
        assert!(
            direct >= 6,
            "{f}: a facet of a 6-D hull has at least 6 vertices"
        );
    }
}

#[test]
fn huge_scales_and_friction_are_decided_like_normal_ones() {
    let g = fixture("zq-example1-mu05.json").to_grasp().unwrap();
    let base = force_closure(&g, Options::default()).unwrap();
    assert!(base.force_closure && base.normalised.is_none());
    // The same grasp in other units and far away: normalised, same verdict, and
    // raw z_max is the same number (an invertible linear change of coordinates).
    let raw = z_of(&g, WrenchScaling::Raw, LpSolver::Dense);
    for k in [1e-300, 1e-20, 1e20, 1e300] {
        let contacts = g
            .contacts()
            .iter()
            .map(|c| Contact {
                position: (c.position + Vector3::new(3.0, -1.0, 2.0)) * k,
                frame: c.frame,
            })
            .collect();
        let moved = Grasp::new(g.mu(), g.sides(), g.model(), contacts).unwrap();
        for scaling in [WrenchScaling::Unit, WrenchScaling::Raw] {
            let r = force_closure(&moved, options(scaling, LpSolver::Dense)).unwrap();
            assert!(r.force_closure, "k = {k}, {scaling}: {r:?}");
            assert!(r.centroid.iter().all(|x| x.is_finite() && x.abs() < 10.0));
            assert!(r.normalised.is_some());
        }
        assert!((z_of(&moved, WrenchScaling::Raw, LpSolver::Dense) - raw).abs() < 1e-9);
        assert!(force_closure_exact(&moved).unwrap().force_closure);
    }
    // μ up to f64::MAX: finite P, capped μ, still force closure.
    for mu in [1e153, 1e154, 1e308, f64::MAX] {
        for scaling in [WrenchScaling::Unit, WrenchScaling::Raw] {
            let r =
                force_closure(&g.with_mu(mu).unwrap(), options(scaling, LpSolver::Dense)).unwrap();
            assert!(r.force_closure, "mu = {mu}: {r:?}");
            assert!(r.centroid.iter().all(|x| x.is_finite()));
            assert_eq!(r.normalised.unwrap().mu, tolerance::FRICTION_SATURATION);
        }
    }
}

#[test]
fn unresolvable_and_oversized_grasps_are_refused() {
    let g = fixture("zq-example1-mu05.json").to_grasp().unwrap();
    let mut contacts = g.contacts().to_vec();
    contacts.push(contact([1e100, 0.0, 0.0], [-1.0, 0.0, 0.0]));
    let far = Grasp::new(0.5, 100, ContactModel::PointWithFriction, contacts).unwrap();
    for scaling in [WrenchScaling::Unit, WrenchScaling::Raw] {
        let e = force_closure(&far, options(scaling, LpSolver::Dense)).unwrap_err();
        assert!(
            matches!(e, SpatialError::Resolution { i: 1, j: 2, .. }),
            "{e}"
        );
    }
    assert!(matches!(
        force_closure_exact(&far),
        Err(SpatialError::Resolution { .. })
    ));
    // Two contacts at exactly the same point are fine (two fingers, one spot).
    let mut twice = g.contacts().to_vec();
    twice.push(g.contacts()[0]);
    let twice = Grasp::new(0.5, 100, ContactModel::PointWithFriction, twice).unwrap();
    assert!(
        force_closure(&twice, Options::default())
            .unwrap()
            .force_closure
    );
    // Caps on contacts and wrenches.
    let many = vec![g.contacts()[0]; contact::MAX_CONTACTS + 1];
    assert!(matches!(
        Grasp::new(0.5, 3, ContactModel::PointWithFriction, many),
        Err(SpatialError::TooLarge {
            what: "contacts",
            ..
        })
    ));
    let e = Grasp::new(
        0.5,
        100_000,
        ContactModel::PointWithFriction,
        vec![g.contacts()[0]; 11],
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("1100000") && e.to_string().contains("at most 1000000"),
        "{e}"
    );
}

#[test]
fn both_grasp_forms_are_read() {
    for name in [
        "zq-example2-three-fingers-bottle.json",
        "zq-example2-four-fingers-bottle.json",
    ] {
        let (grasp, printed) = grasp_from_json(&fixture_text(name)).unwrap();
        assert_eq!(grasp, bottle_fixture(name).to_grasp().unwrap());
        assert!(printed.is_some());
    }
    let (grasp, _) = grasp_from_json(&fixture_text("zq-example1-mu05.json")).unwrap();
    assert_eq!(grasp, fixture("zq-example1-mu05.json").to_grasp().unwrap());
    let e = grasp_from_json(
        r#"{"mu": 0.2, "sides": 8, "bottle": {"a": 7.5, "b1": -1, "b2": 35}, "contacts": [{"alpha_over_pi": 0.1, "beta_over_pi": 0.2}]}"#,
    )
    .unwrap_err();
    assert!(e.to_string().contains("b1 = -1"), "{e}");
}

/// z_max(−P) of LP (2) for the raw m-sided pyramids of friction `mu`, solved by the
/// dense simplex directly (no normalisation, so μ is not capped).
fn raw_pyramid_z(g: &Grasp, mu: f64, sides: usize) -> f64 {
    let h = Grasp::new(mu, sides, g.model(), g.contacts().to_vec()).unwrap();
    let mut w = Vec::new();
    primitive_wrenches(&h, WrenchScaling::Raw, &mut w);
    let p = raw_centroid(&h);
    let cols: Vec<Vector6<f64>> = w.iter().map(|x| x - p).collect();
    match simplex::solve_ray_lp(&cols, &(-p / p.norm())) {
        simplex::DenseOutcome::Optimal { z, .. } => z * p.norm(),
        other => panic!("mu = {mu}, m = {sides}: {other:?}"),
    }
}

#[test]
fn two_soft_fingers_at_saturated_friction_regression() {
    // Found by `verdict_is_monotone_in_mu`: at μ = 1e3 (decided at the saturated
    // μ = 100) both exact-cone solvers stalled (the dedicated method failed, clarabel
    // ended with InsufficientProgress). The optimal hyperplane contains the whole
    // section of the first contact (both of its cones at the apex), and the raw rows
    // are 100 times longer along the tangents than along the normals. Frames are
    // given by their columns (normal, tangent, tangent), as the failure printed them.
    let c = |p: [f64; 3], cols: [[f64; 3]; 3]| Contact {
        position: Vector3::from(p),
        frame: nalgebra::Matrix3::from_columns(&cols.map(Vector3::from)),
    };
    let g = Grasp::new(
        1000.0,
        4,
        ContactModel::SoftFinger {
            gamma: 0.2579032547448545,
        },
        vec![
            c(
                [0.7157528359199008, 0.6757733788518923, -0.472892613010242],
                [
                    [-0.7053104285872317, -0.5801892206754914, 0.4073299246778485],
                    [-0.6459849604418656, 0.2893750652545773, -0.7063749022239042],
                    [
                        0.29195998049221905,
                        -0.7613425903106139,
                        -0.5788927620640183,
                    ],
                ],
            ),
            c(
                [0.468854942521864, 0.6827421731485873, -0.11698560742602256],
                [
                    [
                        -0.9811473426465035,
                        -0.1610400111992544,
                        0.10684571498496577,
                    ],
                    [0.19325491282246993, -0.8220003617142668, 0.5356938902130525],
                    [0.0015590662859791783, 0.5462430961893784, 0.837625243875659],
                ],
            ),
        ],
    )
    .unwrap();
    // The exact cone lies between the inscribed pyramid of friction μ and the
    // circumscribed one of friction μ / cos(π/m), which share the raw centroid:
    // z_outer ≤ z_exact ≤ z_inner, within 5e-8 of each other here for m = 4096.
    let m = 4096;
    let mu = tolerance::FRICTION_SATURATION;
    let inner = raw_pyramid_z(&g, mu, m);
    let outer = raw_pyramid_z(&g, mu / (std::f64::consts::PI / m as f64).cos(), m);
    assert!(outer <= inner && inner - outer < 1e-7, "{outer} {inner}");
    for mu in [1e3, 100.0, 1e300] {
        let r = force_closure_exact(&g.with_mu(mu).unwrap()).unwrap();
        assert_eq!(r.solver, Some(LpSolver::ConeIpm), "mu = {mu}: {r:?}");
        assert_eq!(r.reason, Reason::RayShooting);
        let z = r.z_max.unwrap();
        assert!(
            outer - 1e-9 <= z && z <= inner + 1e-9,
            "mu = {mu}: {outer} ≤ {z} ≤ {inner} fails"
        );
        // z_max ≈ 16.7 ≫ 1: not force closure.
        assert!(!r.force_closure);
        if mu > tolerance::FRICTION_SATURATION {
            assert_eq!(r.normalised.unwrap().mu, tolerance::FRICTION_SATURATION);
        }
    }
    // The fallback, clarabel, solves the whitened problem too, to the same z_max.
    let h = g.with_mu(mu).unwrap();
    let p = raw_centroid(&h);
    let mut rows = Vec::new();
    conic::exact_cone_rows(&h, &p, &mut rows);
    let whitening = conic::ConeWhitening::new(&rows).unwrap();
    whitening.apply(&mut rows);
    let pw = whitening.wrench(&p);
    let out = conic::ExactConeSolver::default()
        .solve_rows(&rows, &(-pw / pw.norm()))
        .unwrap();
    let conic::ConicOutcome::Optimal { z, x } = out else {
        panic!("{out:?}");
    };
    let z = z * pw.norm();
    assert!(outer - 1e-9 <= z && z <= inner + 1e-9, "clarabel {z}");
    // x back in the original coordinates is the original problem's optimum.
    assert!((-p.dot(&whitening.facet(&x)) - z).abs() < 1e-9 * z);
}

#[test]
fn two_point_contacts_where_the_simplex_fails_are_rank_deficient_regression() {
    // Found by `verdict_is_monotone_in_mu` (seed in proptest-regressions): at μ = 30
    // the dense simplex failed on the raw wrenches of these two point contacts and the
    // clarabel fallback, which does not see the rank, returned z_max ≈ 0.042, "force
    // closure". Two point contacts never are: their wrenches span 5 dimensions (no
    // moment about the line through the contacts). Frames are given by their columns.
    let c = |p: [f64; 3], cols: [[f64; 3]; 3]| Contact {
        position: Vector3::from(p),
        frame: nalgebra::Matrix3::from_columns(&cols.map(Vector3::from)),
    };
    let g = Grasp::new(
        0.05,
        9,
        ContactModel::PointWithFriction,
        vec![
            c(
                [
                    -0.8997720515360448,
                    -0.9076983909904001,
                    0.39472445712417137,
                ],
                [
                    [0.6673495636883955, 0.7392462013443315, -0.09033057977719514],
                    [
                        -0.1231428743317264,
                        -0.0100901326912273,
                        -0.9923376550970914,
                    ],
                    [-0.7344932895174934, 0.6733596683944246, 0.08429925642330255],
                ],
            ),
            c(
                [-0.8995224745295113, 0.9738336303663194, 0.43545111167944145],
                [
                    [
                        0.43281595133893014,
                        -0.7121267604085242,
                        -0.5527620006627061,
                    ],
                    [0.8170003096398868, 0.5690282740081376, -0.0933665755377656],
                    [0.3810260441425315, -0.411196182483958, 0.8280922975101953],
                ],
            ),
        ],
    )
    .unwrap();
    for mu in [0.05, 3.0, 30.0, 100.0, 1e3] {
        let h = g.with_mu(mu).unwrap();
        for scaling in [WrenchScaling::Unit, WrenchScaling::Raw] {
            for solver in [LpSolver::Dense, LpSolver::Clarabel] {
                let r = force_closure(&h, options(scaling, solver)).unwrap();
                assert_eq!(
                    r.reason,
                    Reason::RankDeficient { rank: 5 },
                    "mu = {mu}: {r:?}"
                );
                assert!(!r.force_closure);
            }
        }
        let r = force_closure_exact(&h).unwrap();
        assert_eq!(
            r.reason,
            Reason::RankDeficient { rank: 5 },
            "mu = {mu}: {r:?}"
        );
    }
}
