//! Property tests: forward kinematics against composed dyad transforms, Jacobians
//! against finite differences, IK round trips, and kinematic equivalence of AIMs
//! that are equivalent as assemblies (Def. 4.12).

mod common;

use common::{random_angles, random_tree, turn_links};
use modrob_aim::Catalog;
use modrob_kinematics::equivalence::check_equivalence;
use modrob_kinematics::se3::{Pose, Twist};
use modrob_kinematics::tolerance::FINITE_DIFFERENCE_STEP;
use modrob_kinematics::*;
use nalgebra::{Matrix4, Vector6};
use proptest::prelude::*;
use rand::SeedableRng;

const ALL: &[&str] = &["R", "P", "H", "C", "Rl"];

fn vee(m: &Matrix4<f64>) -> Twist {
    // ξ̂ = [[S(w), v], [0, 0]] → (v, w).
    Vector6::new(
        m[(0, 3)],
        m[(1, 3)],
        m[(2, 3)],
        m[(2, 1)],
        m[(0, 2)],
        m[(1, 0)],
    )
}

fn pose_at(model: &Model, data: &mut Data, q: &[f64], link: usize) -> Pose {
    forward_kinematics(model, data, q).unwrap();
    data.poses[link]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// (5.12), (5.13): every link's pose is the product of the dyad transforms on its
    /// path from the base.
    #[test]
    fn fk_is_the_product_of_dyads(seed in any::<u64>()) {
        let aim = random_tree(seed, 7, ALL, false);
        let c = Catalog::thesis();
        let base = (seed % aim.link_count() as u64) as usize;
        let m = Model::new(&aim, &c, base).unwrap();
        let q = random_angles(seed, m.dof());
        let mut d = Data::new(&m);
        forward_kinematics(&m, &mut d, &q).unwrap();
        prop_assert!(d.poses[base].to_homogeneous() == Matrix4::identity());
        for link in 0..m.link_count() {
            let mut path = Vec::new();
            let mut l = link;
            while let Some(dy) = m.parent_dyad(l) {
                path.push(dy);
                l = dy.predecessor;
            }
            prop_assert_eq!(l, base);
            let mut t = Pose::identity();
            for dy in path.iter().rev() {
                let n = dy.motions.len();
                t *= dyad_transform(dy, &q[dy.first_variable..dy.first_variable + n]);
            }
            prop_assert!((t.to_homogeneous() - d.poses[link].to_homogeneous()).norm() < 1e-9);
        }
    }

    /// The IK's one-link forward kinematics (one product per joint) agrees with the
    /// whole tree's: the end link's pose and the base-frame twists of its path, for
    /// every link of random trees of every joint kind and base.
    #[test]
    fn end_link_kinematics_is_forward_kinematics(seed in any::<u64>()) {
        let aim = random_tree(seed, 7, ALL, false);
        let c = Catalog::thesis();
        let base = (seed % aim.link_count() as u64) as usize;
        let m = Model::new(&aim, &c, base).unwrap();
        let q = random_angles(seed ^ 0x5eed, m.dof());
        let mut full = Data::new(&m);
        forward_kinematics(&m, &mut full, &q).unwrap();
        for link in 0..m.link_count() {
            let mut one = Data::new(&m);
            end_link_kinematics(&m, &mut one, &q, link).unwrap();
            let d = one.poses[link].to_homogeneous() - full.poses[link].to_homogeneous();
            prop_assert!(d.norm() < 1e-12, "link {}: {:e}", link + 1, d.norm());
            for &v in m.support(link) {
                let e = one.twists.column(v) - full.twists.column(v);
                prop_assert!(e.norm() < 1e-12, "link {}, variable {}: {:e}", link + 1, v + 1, e.norm());
            }
        }
        prop_assert!(end_link_kinematics(&m, &mut full, &q, m.link_count()).is_err());
        prop_assert!(end_link_kinematics(&m, &mut full, &q[1..], 0).is_err());
    }

    /// (5.25)–(5.27), (5.62), (5.69)–(5.71): the spatial, body and end-link Jacobians
    /// of every link equal central finite differences of forward kinematics.
    #[test]
    fn jacobians_are_derivatives(seed in any::<u64>()) {
        let aim = random_tree(seed, 6, ALL, false);
        let c = Catalog::thesis();
        let m = Model::new(&aim, &c, 0).unwrap();
        let q = random_angles(seed, m.dof());
        let mut d = Data::new(&m);
        let h = FINITE_DIFFERENCE_STEP;
        for end in 0..m.link_count() {
            let js = spatial_jacobian(&m, &mut d, &q, end).unwrap().clone();
            let jb = body_jacobian(&m, &mut d, &q, end).unwrap().clone();
            let je = end_link_jacobian_6(&m, &mut d, &q, end).unwrap().clone();
            let j3 = end_link_jacobian(&m, &mut d, &q, end).unwrap().into_owned();
            let g = pose_at(&m, &mut d, &q, end).to_homogeneous();
            let ginv = g.try_inverse().unwrap();
            for col in 0..m.dof() {
                let (mut qp, mut qm) = (q.clone(), q.clone());
                qp[col] += h;
                qm[col] -= h;
                let dg = (pose_at(&m, &mut d, &qp, end).to_homogeneous()
                    - pose_at(&m, &mut d, &qm, end).to_homogeneous()) / (2.0 * h);
                let spatial = vee(&(dg * ginv));
                let body = vee(&(ginv * dg));
                prop_assert!((js.column(col) - spatial).norm() < 1e-6, "spatial col {col}");
                prop_assert!((jb.column(col) - body).norm() < 1e-6, "body col {col}");
                let dp = Vector6::new(dg[(0, 3)], dg[(1, 3)], dg[(2, 3)], spatial[3], spatial[4], spatial[5]);
                prop_assert!((je.column(col) - dp).norm() < 1e-6, "end-link col {col}");
                prop_assert!((j3.column(col) - dp.fixed_rows::<3>(0)).norm() < 1e-6);
            }
        }
    }

    /// 5.3: IK of the end-link position of FK at random angles converges back to a
    /// posture with the same end-link position.
    #[test]
    fn ik_round_trip_position(seed in any::<u64>()) {
        let aim = random_tree(seed, 7, &["R", "R", "R", "P", "H"], true);
        let c = Catalog::thesis();
        let m = Model::new(&aim, &c, 0).unwrap();
        let end = *m.end_links().last().unwrap();
        let q = random_angles(seed, m.dof());
        let mut d = Data::new(&m);
        forward_kinematics(&m, &mut d, &q).unwrap();
        let goal = d.origin(end).unwrap();
        let opts = IkOptions { seed, ..IkOptions::default() };
        let s = solve_ik(&m, &mut d, end, &IkTarget::Position(goal), None, &opts).unwrap();
        prop_assert!(s.converged, "residual {} after {} starts", s.residual, s.starts);
        forward_kinematics(&m, &mut d, &s.angles).unwrap();
        prop_assert!((d.origin(end).unwrap() - goal).norm() < 1e-5);
    }

    /// Def. 4.12 ⇒ Def. 5.12 for R joints: turning intermediate and end links by
    /// their symmetric rotations (an equivalent AIM) gives a kinematically equivalent
    /// robot, and the proof found holds at random postures. (Not for H, P or C joints:
    /// turning a link about a screw axis shifts the screw's phase, and about a
    /// prismatic axis leaves a fixed relative rotation no joint absorbs; the
    /// unit test `turned_screws_are_not_equivalent` shows the first.)
    #[test]
    fn equivalent_assemblies_are_kinematically_equivalent(seed in any::<u64>()) {
        let aim = random_tree(seed, 5, &["R"], true);
        let c = Catalog::thesis();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let turned = turn_links(&aim, &c, &mut rng);
        let (a, b) = (Model::new(&aim, &c, 0).unwrap(), Model::new(&turned, &c, 0).unwrap());
        let eq = kinematically_equivalent(&a, &b, &c).unwrap();
        prop_assert!(eq.is_some(), "{aim}\n{turned}");
        let err = check_equivalence(&a, &b, &c, &eq.unwrap(), 20, seed).unwrap();
        prop_assert!(err < 1e-8, "{err}");
    }
}

/// A 6-R arm: full-pose IK from FK of random postures.
#[test]
fn ik_round_trip_full_pose() {
    let c = Catalog::thesis();
    let aim = modrob_aim::Aim::parse(SIX_R).unwrap();
    let m = Model::new(&aim, &c, 0).unwrap();
    let mut d = Data::new(&m);
    let mut ok = 0;
    for seed in 0..40u64 {
        let q = random_angles(seed, 6);
        forward_kinematics(&m, &mut d, &q).unwrap();
        let goal = d.poses[6];
        let s = solve_ik(
            &m,
            &mut d,
            6,
            &IkTarget::Pose(goal),
            None,
            &IkOptions {
                seed,
                ..IkOptions::default()
            },
        )
        .unwrap();
        if s.converged {
            forward_kinematics(&m, &mut d, &s.angles).unwrap();
            assert!((d.poses[6].to_homogeneous() - goal.to_homogeneous()).norm() < 1e-5);
            ok += 1;
        }
    }
    assert!(ok >= 38, "{ok} of 40 converged");
}

/// A 6-DOF modular arm: fixed base and six prisms, axes alternating.
pub const SIX_R: &str = "5 0 0 0 0 0 FB\n4 1 0 0 0 0 L\n0 9 1 0 0 0 L\n0 0 3 9 0 0 L\n0 0 0 10 2 0 L\n0 0 0 0 4 9 L\n0 0 0 0 0 10 L\nR R R R R R 0";

/// Bad input: answers or errors, never panics.
#[test]
fn bad_input_is_an_error_or_an_answer() {
    let c = Catalog::thesis();
    let aim = modrob_aim::Aim::parse(SIX_R).unwrap();
    assert!(matches!(
        Model::new(&aim, &c, 9),
        Err(KinematicsError::NoSuchLink { link: 10, links: 7 })
    ));
    let m = Model::new(&aim, &c, 0).unwrap();
    let mut d = Data::new(&m);
    assert!(matches!(
        forward_kinematics(&m, &mut d, &[0.0; 5]),
        Err(KinematicsError::WrongDof {
            found: 5,
            expected: 6,
            ..
        })
    ));
    assert!(matches!(
        forward_kinematics(&m, &mut d, &[0.0, 0.0, f64::INFINITY, 0.0, 0.0, 0.0]),
        Err(KinematicsError::NotFinite { index: 3, .. })
    ));
    assert!(spatial_jacobian(&m, &mut d, &[0.0; 6], 7).is_err());
    let far = IkTarget::Position(nalgebra::Vector3::new(100.0, 0.0, 0.0));
    let s = solve_ik(
        &m,
        &mut d,
        6,
        &far,
        None,
        &IkOptions {
            restarts: 2,
            ..IkOptions::default()
        },
    )
    .unwrap();
    assert!(!s.converged && s.residual > 50.0);
    let nan = IkTarget::Position(nalgebra::Vector3::new(f64::NAN, 0.0, 0.0));
    assert!(solve_ik(&m, &mut d, 6, &nan, None, &IkOptions::default()).is_err());
    assert!(matches!(
        solve_ik(&m, &mut d, 0, &far, None, &IkOptions::default()),
        Err(KinematicsError::BaseLink { link: 1 })
    ));
    // A singular posture (all axes parallel at zero in a planar arm) still answers.
    let planar = modrob_aim::Aim::parse("5 0 0 FB\n4 7 0 L\n0 7 8 L\n0 0 8 L\nR R R 0").unwrap();
    let pm = Model::new(&planar, &c, 0).unwrap();
    let mut pd = Data::new(&pm);
    let out_of_plane = IkTarget::Position(nalgebra::Vector3::new(1.0, 1.0, 5.0));
    let s = solve_ik(
        &pm,
        &mut pd,
        3,
        &out_of_plane,
        None,
        &IkOptions {
            restarts: 1,
            ..IkOptions::default()
        },
    )
    .unwrap();
    assert!(!s.converged);
    // A tree is refused by the serial-only equivalence test with the branching link
    // (trees go through `tree_equivalent`).
    let tree = modrob_aim::Aim::parse("1 2 FB\n3 0 L\n0 4 L\nR R 0").unwrap();
    let tm = Model::new(&tree, &c, 0).unwrap();
    assert!(matches!(
        kinematically_equivalent(&tm, &tm, &c),
        Err(KinematicsError::NotSerial {
            link: 1,
            children: 2,
            ..
        })
    ));
    assert!(tree_equivalent(&tm, &tm, &c).unwrap().is_some());
}

/// A two-finger hand (5.3): both fingertips at once by the stacked Jacobian.
#[test]
fn hand_ik_with_stacked_jacobians() {
    let c = Catalog::thesis();
    let hand =
        modrob_aim::Aim::parse("1 3 0 0 B\n4 0 9 0 L\n0 4 0 9 L\n0 0 1 0 L\n0 0 0 1 L\nR R R R 0")
            .unwrap();
    let m = Model::new(&hand, &c, 0).unwrap();
    assert_eq!(m.end_links(), vec![3, 4]);
    let mut d = Data::new(&m);
    let q = [0.4, -0.3, 0.7, 1.1];
    forward_kinematics(&m, &mut d, &q).unwrap();
    let targets = [
        (3, IkTarget::Position(d.origin(3).unwrap())),
        (4, IkTarget::Position(d.origin(4).unwrap())),
    ];
    let s = solve_ik_many(&m, &mut d, &targets, None, &IkOptions::default()).unwrap();
    assert!(s.converged, "{}", s.residual);
    // both fingertips where they were asked, at the answer left in `d`
    for (end, t) in &targets {
        let IkTarget::Position(p) = t else {
            unreachable!()
        };
        assert!((d.origin(*end).unwrap() - p).norm() < 1e-6);
    }
    // no target is an error, not an answer
    assert!(matches!(
        solve_ik_many(&m, &mut d, &[], None, &IkOptions::default()),
        Err(KinematicsError::NoTargets)
    ));
}

/// One IK scheme (5.3): with a single target, `solve_ik_many` (the stacked system in
/// general buffers) takes the steps of `solve_ik` (the fixed 6 × 6 path) and reaches
/// the same posture, for position and full-pose targets of a 4R chain.
#[test]
fn stacked_ik_of_one_target_is_solve_ik() {
    let c = Catalog::thesis();
    let aim = modrob_aim::Aim::parse(
        "1 0 0 0 FB\n1 10 0 0 L\n0 1 8 0 L\n0 0 1 10 L\n0 0 0 9 L\nR R R R 0",
    )
    .unwrap();
    let m = Model::new(&aim, &c, 0).unwrap();
    let mut d = Data::new(&m);
    let options = IkOptions::default();
    for seed in 0..10 {
        let q = random_angles(seed, m.dof());
        let g = pose_at(&m, &mut d, &q, 4);
        for t in [IkTarget::Position(g.translation.vector), IkTarget::Pose(g)] {
            let one = solve_ik(&m, &mut d, 4, &t, None, &options).unwrap();
            let many = solve_ik_many(&m, &mut d, &[(4, t)], None, &options).unwrap();
            assert_eq!(one.converged, many.converged);
            assert_eq!(one.starts, many.starts);
            if one.converged {
                let gap = one
                    .angles
                    .iter()
                    .zip(&many.angles)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                assert!(gap < 1e-6, "{gap}");
            }
        }
    }
}

/// A hexapod of 18 R joints (a cube with a three-prism leg on each face): all six
/// feet put back where forward kinematics at random postures put them, by one
/// stacked solve from the zero posture and its restarts.
#[test]
fn hexapod_feet_by_one_stacked_solve() {
    let c = Catalog::thesis();
    let aim = modrob_aim::shapes::legged(6, 3).unwrap();
    let m = Model::new(&aim, &c, 0).unwrap();
    assert_eq!((m.dof(), m.end_links().len()), (18, 6));
    let mut d = Data::new(&m);
    for seed in 0..3 {
        let q: Vec<f64> = random_angles(seed, 18).iter().map(|x| 0.5 * x).collect();
        forward_kinematics(&m, &mut d, &q).unwrap();
        let targets: Vec<(usize, IkTarget)> = m
            .end_links()
            .into_iter()
            .map(|e| (e, IkTarget::Position(d.origin(e).unwrap())))
            .collect();
        let s = solve_ik_many(&m, &mut d, &targets, None, &IkOptions::default()).unwrap();
        assert!(s.converged, "{}", s.residual);
        for (end, t) in &targets {
            let IkTarget::Position(p) = t else {
                unreachable!()
            };
            assert!((d.origin(*end).unwrap() - p).norm() < 1e-6);
        }
    }
}

/// A 60-DOF snake of prisms (`shapes::snake(60)`): the end link's pose, and the
/// poses of links 20, 40 and 61 at once (three targets sharing joints: one block of
/// 18 rows), reached from the zero posture.
#[test]
fn snake_of_sixty_joints() {
    let c = Catalog::thesis();
    let m = Model::new(&modrob_aim::shapes::snake(60).unwrap(), &c, 0).unwrap();
    assert_eq!(m.dof(), 60);
    let mut d = Data::new(&m);
    for seed in 0..2 {
        let q: Vec<f64> = random_angles(seed, 60).iter().map(|x| 0.3 * x).collect();
        forward_kinematics(&m, &mut d, &q).unwrap();
        let one = [(60, IkTarget::Pose(d.poses[60]))];
        let three: Vec<(usize, IkTarget)> = [19, 39, 60]
            .into_iter()
            .map(|e| (e, IkTarget::Pose(d.poses[e])))
            .collect();
        for targets in [&one[..], &three[..]] {
            let s = solve_ik_many(&m, &mut d, targets, None, &IkOptions::default()).unwrap();
            assert!(s.converged, "{} targets: {}", targets.len(), s.residual);
            for (end, t) in targets {
                let IkTarget::Pose(g) = t else { unreachable!() };
                assert!((d.poses[*end].translation.vector - g.translation.vector).norm() < 1e-5);
            }
        }
    }
}

/// Turning a prism by a quarter turn about a helical joint's axis changes the
/// screw's phase: no longer kinematically equivalent (the pre-test passes, the
/// offsets cannot absorb the translation).
#[test]
fn turned_screws_are_not_equivalent() {
    let c = Catalog::thesis();
    let a = modrob_aim::Aim::parse("5 0 FB\n9 1 L\n0 9 L\nH R 0").unwrap();
    let b = modrob_aim::Aim::parse("5 0 FB\n9 3 L\n0 9 L\nH R 0").unwrap();
    let r = modrob_aim::Aim::parse("5 0 FB\n9 3 L\n0 9 L\nR R 0").unwrap();
    let r0 = modrob_aim::Aim::parse("5 0 FB\n9 1 L\n0 9 L\nR R 0").unwrap();
    let m = |x: &modrob_aim::Aim| Model::new(x, &c, 0).unwrap();
    assert!(kinematically_equivalent(&m(&a), &m(&b), &c)
        .unwrap()
        .is_none());
    assert!(kinematically_equivalent(&m(&r0), &m(&r), &c)
        .unwrap()
        .is_some());
}

/// A small version of the TRAC-IK protocol: 300 full poses of the 6-R arm reached
/// from FK of seeded random postures, solved from the zero posture with tolerance
/// 1e-5 and seeded restarts; at least 99 % must converge.
#[test]
fn ik_full_pose_success_rate() {
    let c = Catalog::thesis();
    let m = Model::new(&modrob_aim::Aim::parse(SIX_R).unwrap(), &c, 0).unwrap();
    let mut d = Data::new(&m);
    let opts = IkOptions {
        tolerance: 1e-5,
        ..IkOptions::default()
    };
    let mut ok = 0;
    for s in 0..300u64 {
        forward_kinematics(&m, &mut d, &random_angles(s, 6)).unwrap();
        let goal = d.poses[6];
        let r = solve_ik(&m, &mut d, 6, &IkTarget::Pose(goal), Some(&[0.0; 6]), &opts).unwrap();
        ok += usize::from(r.converged);
    }
    assert!(ok >= 297, "{ok} of 300 converged");
}

/// A VRML convex decomposition as the tools write it: one `Shape` per piece.
fn vrml_of(pieces: &[Vec<[f64; 3]>]) -> String {
    let mut s = String::from("#VRML V2.0 utf8\n\n#Created by a test\n\n");
    for piece in pieces {
        s.push_str("Shape {\n\tappearance Appearance { material Material { diffuseColor 1 1 1 } }\ngeometry IndexedFaceSet {\n\tcoord Coordinate {\n\t\tpoint [\n");
        for p in piece {
            s.push_str(&format!("\t\t\t{:?} {:?} {:?}, \n", p[0], p[1], p[2]));
        }
        s.push_str("\t\t]\n\t}\n\tcoordIndex [ 0, 1, 2, -1, ]\n}\n}\n");
    }
    s
}

proptest! {
    /// The convex pieces of a VRML decomposition read back as written.
    #[test]
    fn vrml_pieces_read_back(pieces in proptest::collection::vec(
        proptest::collection::vec(proptest::array::uniform3(-10.0f64..10.0), 1..12), 1..5)) {
        let read = modrob_kinematics::mesh::parse_vrml_pieces(&vrml_of(&pieces), "t.wrl").unwrap();
        prop_assert_eq!(read.len(), pieces.len());
        for (r, p) in read.iter().zip(&pieces) {
            prop_assert_eq!(r.len(), p.len());
            for (a, b) in r.iter().zip(p) {
                prop_assert_eq!([a.x, a.y, a.z], *b);
            }
        }
    }

    /// Any text, and any cut or altered decomposition, is read or refused with an
    /// error naming the file; never a panic.
    #[test]
    fn vrml_reader_never_panics(text in "\\PC{0,200}", cut in 0usize..400, junk in "[\\[\\]{},#a-z0-9. -]{0,12}") {
        let _ = modrob_kinematics::mesh::parse_vrml_pieces(&text, "any.wrl");
        let good = vrml_of(&[vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]]);
        let mut at = cut.min(good.len());
        while !good.is_char_boundary(at) {
            at -= 1;
        }
        for t in [good[..at].to_string(), format!("{}{junk}{}", &good[..at], &good[at..])] {
            if let Err(e) = modrob_kinematics::mesh::parse_vrml_pieces(&t, "cut.wrl") {
                prop_assert!(e.to_string().starts_with("cut.wrl"), "{}", e);
            }
        }
    }
}
