//! URDF export read back with `urdf-rs`: the file's own forward kinematics, composed
//! here from the parsed joints' origins, types and axes as a URDF loader does (not
//! from modrob's twists), equals the model's (5.12), (5.13) at random angles.

mod common;

use modrob_aim::Catalog;
use modrob_kinematics::se3::Pose;
use modrob_kinematics::*;
use nalgebra::{Rotation3, Translation3, Unit, Vector3};
use std::collections::HashMap;

/// URDF's `rpy`: fixed-axis roll about x, then pitch about y, then yaw about z,
/// `R = Rz(y) Ry(p) Rx(r)`.
fn rpy(r: &[f64; 3]) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Vector3::z_axis(), r[2])
        * Rotation3::from_axis_angle(&Vector3::y_axis(), r[1])
        * Rotation3::from_axis_angle(&Vector3::x_axis(), r[0])
}

/// The pose of `link` in the root link's frame: the product, root to `link`, of
/// each joint's `origin · motion(value)`.
fn urdf_pose(robot: &urdf_rs::Robot, link: &str, value: &HashMap<String, f64>) -> Pose {
    let mut g = Pose::identity();
    let mut at = link.to_string();
    let mut guard = 0;
    while let Some(j) = robot.joints.iter().find(|j| j.child.link == at) {
        guard += 1;
        assert!(guard <= robot.joints.len(), "the URDF has a cycle at {at}");
        let o = Pose::from_parts(
            Translation3::new(j.origin.xyz[0], j.origin.xyz[1], j.origin.xyz[2]),
            rpy(&j.origin.rpy),
        );
        let axis = Vector3::new(j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]);
        let motion = match j.joint_type {
            urdf_rs::JointType::Fixed => Pose::identity(),
            urdf_rs::JointType::Prismatic => Pose::from_parts(
                Translation3::from(axis.normalize() * value[&j.name]),
                Rotation3::identity(),
            ),
            urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => Pose::from_parts(
                Translation3::identity(),
                Rotation3::from_axis_angle(&Unit::new_normalize(axis), value[&j.name]),
            ),
            ref t => panic!("unexpected joint type {t:?} in {}", j.name),
        };
        g = o * motion * g;
        at = j.parent.link.clone();
    }
    assert_eq!(at, "v1", "every link hangs from the base link v1");
    g
}

#[test]
fn urdf_forward_kinematics_matches() {
    let c = Catalog::thesis();
    for seed in 0..40u64 {
        let aim = common::random_tree(seed, 7, &["R", "P", "C", "Rl"], false);
        let m = Model::new(&aim, &c, 0).unwrap();
        let text = to_urdf(&m, &c, "robot").unwrap();
        assert!(text.starts_with("<?xml") && text.trim_end().ends_with("</robot>"));
        let robot = urdf_rs::read_from_string(&text).expect("urdf-rs reads the export");
        assert_eq!(robot.name, "robot");
        // One URDF link per module, one per joint motion; one URDF joint per motion
        // and one mount per AIM joint.
        assert_eq!(robot.links.len(), m.link_count() + m.dof());
        assert_eq!(robot.joints.len(), m.dof() + m.joint_count());
        let mut names = HashMap::new();
        for d in m.dyads() {
            for n in 0..d.motions.len() {
                names.insert(
                    urdf_joint_name(d.joint, n, d.motions.len()),
                    d.first_variable + n,
                );
            }
        }
        for j in &robot.joints {
            let movable = j.joint_type != urdf_rs::JointType::Fixed;
            assert_eq!(movable, names.contains_key(&j.name), "joint {}", j.name);
        }
        let base = "v1".to_string();
        for trial in 0..5u64 {
            let q = common::random_angles(seed * 7 + trial, m.dof());
            let value: HashMap<String, f64> =
                names.iter().map(|(n, &c)| (n.clone(), q[c])).collect();
            let mut d = Data::new(&m);
            forward_kinematics(&m, &mut d, &q).unwrap();
            for i in 0..m.link_count() {
                let name = format!("v{}", i + 1);
                let g = if name == base {
                    Pose::identity()
                } else {
                    urdf_pose(&robot, &name, &value)
                };
                assert!(
                    (g.to_homogeneous() - d.poses[i].to_homogeneous()).norm() < 1e-9,
                    "seed {seed} trial {trial} link {name}\n{aim}"
                );
            }
        }
    }
}

/// Links are boxes of the module dimensions (Section 2.3): the prism L is
/// a box bounding its ports; P joints are limited to ±JointLength.
#[test]
fn urdf_links_are_module_boxes_and_limits_are_written() {
    let c = Catalog::thesis();
    let aim = modrob_aim::Aim::parse("1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR P R 0").unwrap();
    let m = Model::new(&aim, &c, 0).unwrap();
    let robot = urdf_rs::read_from_string(&to_urdf(&m, &c, "arm").unwrap()).unwrap();
    let l2 = robot.links.iter().find(|l| l.name == "v2").unwrap();
    let lt = c.link("L").unwrap();
    let mut half = [0.0f64; 3];
    for p in &lt.ports {
        for (h, x) in half.iter_mut().zip(p.position.iter()) {
            *h = h.max(x.abs());
        }
    }
    match &l2.visual[0].geometry {
        urdf_rs::Geometry::Box { size } => {
            for (s, h) in size.iter().zip(&half) {
                assert!((s - 2.0 * h).abs() < 1e-12);
            }
        }
        g => panic!("v2 is drawn as {g:?}"),
    }
    let e2 = robot.joints.iter().find(|j| j.name == "e2").unwrap();
    assert_eq!(e2.joint_type, urdf_rs::JointType::Prismatic);
    let len = c.joint("P").unwrap().length;
    assert!((e2.limit.lower + len).abs() < 1e-12 && (e2.limit.upper - len).abs() < 1e-12);
    let e1 = robot.joints.iter().find(|j| j.name == "e1").unwrap();
    assert_eq!(e1.joint_type, urdf_rs::JointType::Continuous);
    // Axes are unit vectors.
    for j in robot
        .joints
        .iter()
        .filter(|j| j.joint_type != urdf_rs::JointType::Fixed)
    {
        let a = Vector3::new(j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]);
        assert!((a.norm() - 1.0).abs() < 1e-12, "{}", j.name);
    }
}

/// A helical joint cannot be written: the file says so in a comment.
#[test]
fn urdf_notes_lost_pitch() {
    let c = Catalog::thesis();
    let aim = modrob_aim::Aim::parse("1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR H R 0").unwrap();
    let m = Model::new(&aim, &c, 0).unwrap();
    let text = to_urdf(&m, &c, "screw").unwrap();
    assert!(text.contains("e2 is helical"), "{text}");
    let robot = urdf_rs::read_from_string(&text).unwrap();
    let e2 = robot.joints.iter().find(|j| j.name == "e2").unwrap();
    assert_eq!(e2.joint_type, urdf_rs::JointType::Continuous);
}

/// A catalog with masses and joint limits (`fixtures/catalogs/thesis-masses.toml`)
/// puts them into the URDF; the same AIM over the thesis catalog keeps its file.
#[test]
fn masses_and_limits_reach_the_urdf() {
    let root = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    let masses = Catalog::from_file(&root.join("fixtures/catalogs/thesis-masses.toml")).unwrap();
    let aim = modrob_aim::Aim::parse("5/1 0 0 FB\n1/1 2 0 B\n0 1 9 L\n0 0 10 L\nRl P R 0").unwrap();
    let model = Model::new(&aim, &masses, 0).unwrap();
    let text = to_urdf(&model, &masses, "m").unwrap();
    let robot = urdf_rs::read_from_string(&text).unwrap();
    let link = |n: &str| robot.links.iter().find(|l| l.name == n).unwrap();
    assert_eq!(link("v2").inertial.mass.value, 1.0);
    assert_eq!(link("v3").inertial.mass.value, 2.0);
    assert_eq!(link("v3").inertial.origin.xyz.0, [0.0, 0.0, 0.1]);
    assert_eq!(link("v3").inertial.inertia.izz, 1.0 / 3.0);
    let joint = |n: &str| robot.joints.iter().find(|j| j.name == n).unwrap();
    let e1 = joint("e1");
    assert_eq!(e1.joint_type, urdf_rs::JointType::Revolute);
    assert_eq!(
        (
            e1.limit.lower,
            e1.limit.upper,
            e1.limit.velocity,
            e1.limit.effort
        ),
        (-2.5, 2.5, 3.0, 40.0)
    );
    let e2 = joint("e2");
    assert_eq!(
        (e2.limit.lower, e2.limit.upper, e2.limit.effort),
        (-0.5, 0.5, 200.0)
    );
    assert_eq!(joint("e3").joint_type, urdf_rs::JointType::Continuous);
    // over the thesis catalog: no inertia, the default limits
    let thesis = Catalog::thesis();
    let plain = to_urdf(&Model::new(&aim, &thesis, 0).unwrap(), &thesis, "m").unwrap();
    let robot = urdf_rs::read_from_string(&plain).unwrap();
    assert!(robot.links.iter().all(|l| l.inertial.mass.value == 0.0));
    let e1 = robot.joints.iter().find(|j| j.name == "e1").unwrap();
    assert_eq!(
        (e1.limit.lower, e1.limit.upper),
        (-std::f64::consts::PI, std::f64::consts::PI)
    );
}
