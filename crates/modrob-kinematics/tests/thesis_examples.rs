//! The thesis' worked examples of Chapter 5, computed from the catalog geometry.

use modrob_aim::{Aim, Catalog};
use modrob_kinematics::equivalence::{check_equivalence, serial_chain};
use modrob_kinematics::se3::{exp_twist, transform_twist, Pose, Twist};
use modrob_kinematics::*;
use nalgebra::{Rotation3, Translation3, Vector3, Vector6};
use std::f64::consts::PI;

const A11: &str = "5 0 0 FB\n4 7 0 L\n0 7 8 L\n0 0 8 L\nR R R 0";
const A12: &str = "5 0 0 FB\n7 8 0 L\n0 7 8 L\n0 0 8 L\nR R R 0";
const A21: &str = "5 0 0 FB\n5 8 0 L\n0 7 8 L\n0 0 8 L\nR R R 0";
const A22: &str = "5 0 0 FB\n6 7 0 L\n0 7 8 L\n0 0 8 L\nR R R 0";

fn model(text: &str) -> Model {
    Model::new(&Aim::parse(text).unwrap(), &Catalog::thesis(), 0).unwrap()
}

/// Erratum 10c: the world frame of (5.45)–(5.51) is the base frame turned 180° about x.
fn world() -> Pose {
    Pose::from_parts(
        Translation3::identity(),
        Rotation3::from_axis_angle(&Vector3::x_axis(), PI),
    )
}

/// The printed twists (rows: joints) and end-link poses (top three rows) of Example
/// 5.14, read from `fixtures/thesis/example-5.14-printed.json` (the one copy).
fn printed(name: &str) -> ([[f64; 6]; 3], [[f64; 4]; 3]) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/thesis/example-5.14-printed.json"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).expect(path)).expect(path);
    let field = |k: &str| v[name][k].clone();
    (
        serde_json::from_value(field("twists")).expect("printed twists: 3 rows of 6"),
        serde_json::from_value(field("pose")).expect("printed pose: 3 rows of 4"),
    )
}

/// Example 5.14: in the frame of erratum 10c, the printed twists (5.45), (5.50) and
/// end-link poses (5.46), (5.51) are reproduced exactly at one posture whose joint
/// values are half turns: the thesis' zero postures differ from modrob's
/// key-aligned ones by half turns about the joint axes (Table 5.4's odd/even rule).
#[test]
fn example_5_14_twists_and_end_links_in_the_erratum_frame() {
    let w = world();
    for (name, text) in [("A11", A11), ("A12", A12), ("A21", A21), ("A22", A22)] {
        let m = model(text);
        let mut d = Data::new(&m);
        let (tw, te) = printed(name);
        let mut hits = Vec::new();
        for code in 0..8u32 {
            let q: Vec<f64> = (0..3)
                .map(|k| if code >> k & 1 == 1 { PI } else { 0.0 })
                .collect();
            forward_kinematics(&m, &mut d, &q).unwrap();
            let twists_ok = (0..3).all(|k| {
                let x: Twist = d.twists.column(k).into_owned();
                (transform_twist(&w, &x) - Vector6::from_row_slice(&tw[k])).norm() < 1e-9
            });
            let e = (w * d.poses[3]).to_homogeneous();
            let end_ok = (0..3).all(|i| (0..4).all(|j| (e[(i, j)] - te[i][j]).abs() < 1e-9));
            if twists_ok && end_ok {
                hits.push(code);
            }
        }
        assert_eq!(
            hits.len(),
            1,
            "{name}: postures reproducing the print: {hits:?}"
        );
    }
    // (5.47): e^{π ξ_e} for ξ_e = (0, 2, 0, −1, 0, 0).
    let xe = Vector6::new(0.0, 2.0, 0.0, -1.0, 0.0, 0.0);
    let g = exp_twist(&xe, PI).to_homogeneous();
    let printed_547 = [[1., 0., 0., 0.], [0., -1., 0., 0.], [0., 0., -1., -4.]];
    for i in 0..3 {
        for j in 0..4 {
            assert!((g[(i, j)] - printed_547[i][j]).abs() < 1e-12);
        }
    }
}

/// Example 5.14: A11 ~ A12 and A21 ~ A22 (Def. 5.12), and the proofs found check
/// out at random postures; A11 and A21 are not equivalent.
#[test]
fn example_5_14_equivalent_pairs() {
    let c = Catalog::thesis();
    for (x, y) in [(A11, A12), (A21, A22)] {
        let (a, b) = (model(x), model(y));
        let eq = kinematically_equivalent(&a, &b, &c)
            .unwrap()
            .expect("equivalent");
        assert!(check_equivalence(&a, &b, &c, &eq, 50, 1).unwrap() < 1e-9);
        // Symmetric: B ~ A.
        assert!(kinematically_equivalent(&b, &a, &c).unwrap().is_some());
        // The end-link rotation is a half turn (5.47), not the identity.
        assert!(
            (eq.end_rotation.trace() + 1.0).abs() < 1e-9,
            "{}",
            eq.end_rotation
        );
    }
    assert!(kinematically_equivalent(&model(A11), &model(A21), &c)
        .unwrap()
        .is_none());
    let classes = kinematic_classes(
        &[
            A11,
            A21,
            A12,
            A22,
            "1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0",
        ]
        .map(|t| Aim::parse(t).unwrap()),
        &c,
        0,
    )
    .unwrap();
    assert_eq!(classes, vec![vec![0, 2], vec![1, 3], vec![4]]);
}

/// Example 5.6, (5.23) and Table 5.4's row "6 → 1,3,5,7": T_23(0) and L_z.
#[test]
fn example_5_6_initial_position() {
    let m = model("1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0");
    let d = m.dyad_of_joint(1);
    assert_eq!((d.predecessor, d.successor), (1, 2));
    let h = d.initial.to_homogeneous();
    let printed = [
        [1., 0., 0., -2.],
        [0., 1., 0., 0.],
        [0., 0., 1., -3.],
        [0., 0., 0., 1.],
    ];
    for i in 0..4 {
        for j in 0..4 {
            assert!((h[(i, j)] - printed[i][j]).abs() < 1e-12);
        }
    }
    let lz = ports::z_axis_line(&d.initial).coordinates();
    for (x, y) in lz.iter().zip([0., 0., 1., 0., 2., 0.]) {
        assert!((x - y).abs() < 1e-12);
    }
    // ξ_23 = (0, l/2, 0, −1, 0, 0).
    assert!((d.twists[0] - Vector6::new(0.0, 1.5, 0.0, -1.0, 0.0, 0.0)).norm() < 1e-12);
}

/// Examples 5.3 and 5.4: twists from the port conversion tables.
#[test]
fn examples_5_3_and_5_4() {
    let c = Catalog::thesis();
    let pct = ports::port_conversion_table(c.link("L").unwrap());
    let x1 = ports::joint_twist(&pct[0], ports::Motion::Revolute);
    let x2 = ports::joint_twist(&pct[1], ports::Motion::Prismatic);
    assert_eq!(x1.as_slice(), &[0.0, 1.5, 0.0, 1.0, 0.0, 0.0]);
    assert_eq!(x2.as_slice(), &[1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let cube = ports::port_conversion_table(c.link("B").unwrap());
    assert_eq!(
        cube[1].coordinates().map(|x| x + 0.0),
        [0.0, 1.0, 0.0, 0.0, 0.0, 0.0]
    );
    let x = ports::joint_twist(&cube[1], ports::Motion::Revolute);
    assert_eq!(
        x.map(|x| x + 0.0).as_slice(),
        &[0.0, 0.0, 0.0, 0.0, 1.0, 0.0]
    );
}

/// Example 5.9: the quadruped of (5.28), base v2, four legs at ∓π/4.
#[test]
fn example_5_9_quadruped() {
    // (5.28) decoded by the printed rule (erratum 2): h = 4p
    let aim = Aim::example_5_9();
    let m = Model::new(&aim, &Catalog::thesis(), 1).unwrap();
    assert_eq!(m.end_links(), vec![0, 2, 3, 4]);
    let mut d = Data::new(&m);
    let q = [-PI / 4.0, -PI / 4.0, PI / 4.0, PI / 4.0];
    forward_kinematics(&m, &mut d, &q).unwrap();
    for leg in m.end_links() {
        let t = m.parent_dyad(leg).unwrap();
        let expected = d.poses[1] * dyad_transform(t, &q[t.first_variable..t.first_variable + 1]);
        assert!((expected.to_homogeneous() - d.poses[leg].to_homogeneous()).norm() < 1e-12);
    }
    let feet: Vec<Vector3<f64>> = m
        .end_links()
        .iter()
        .map(|&l| d.origin(l).unwrap())
        .collect();
    for i in 0..4 {
        for j in i + 1..4 {
            assert!((feet[i] - feet[j]).norm() > 1.0);
        }
    }
}

/// Example 5.10: (5.22) at {0, −π/6, 0}: the end link is where the dyad product
/// (5.13) puts it, and the chain is the one of Example 5.6.
#[test]
fn example_5_10_serial_arm() {
    let c = Catalog::thesis();
    let m = model("1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0");
    let mut d = Data::new(&m);
    let q = [0.0, -PI / 6.0, 0.0];
    forward_kinematics(&m, &mut d, &q).unwrap();
    let mut t = Pose::identity();
    for j in 0..3 {
        t *= dyad_transform(m.dyad_of_joint(j), &q[j..j + 1]);
    }
    assert!((t.to_homogeneous() - d.poses[3].to_homogeneous()).norm() < 1e-12);
    let chain = serial_chain(&m, &c).unwrap();
    assert_eq!(chain.end_link, 3);
    assert_eq!(chain.end_symmetries.len(), 8);
}
