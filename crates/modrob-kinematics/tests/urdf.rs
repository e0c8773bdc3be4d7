//! URDF export read back: the file's own forward kinematics (composed from its joint
//! origins and axes, as a URDF loader does) equals the model's at random angles.

mod common;

use modrob_aim::Catalog;
use modrob_kinematics::se3::Pose;
use modrob_kinematics::*;
use nalgebra::{Rotation3, Translation3, Unit, Vector3};
use std::collections::HashMap;

fn attr(s: &str, tag: &str, name: &str) -> Option<String> {
    let t = s.find(&format!("<{tag} "))?;
    let rest = &s[t..];
    let a = rest.find(&format!("{name}=\""))? + name.len() + 2;
    Some(rest[a..a + rest[a..].find('"')?].to_string())
}

fn vec3(s: &str) -> Vector3<f64> {
    let v: Vec<f64> = s.split_whitespace().map(|x| x.parse().unwrap()).collect();
    Vector3::new(v[0], v[1], v[2])
}

#[test]
fn urdf_forward_kinematics_matches() {
    let c = Catalog::thesis();
    for seed in 0..30u64 {
        let aim = common::random_tree(seed, 6, &["R", "P", "C", "Rl"], false);
        let m = Model::new(&aim, &c, 0).unwrap();
        let urdf = to_urdf(&m, &c, "robot");
        assert!(urdf.starts_with("<?xml") && urdf.trim_end().ends_with("</robot>"));
        let q = common::random_angles(seed, m.dof());
        // name -> (parent, child, origin, type, axis)
        let mut by_child: HashMap<String, (String, String, Pose, String, Vector3<f64>)> =
            HashMap::new();
        for line in urdf
            .lines()
            .filter(|l| l.trim_start().starts_with("<joint "))
        {
            let name = attr(line, "joint", "name").unwrap();
            let ty = attr(line, "joint", "type").unwrap();
            let parent = attr(line, "parent", "link").unwrap();
            let child = attr(line, "child", "link").unwrap();
            let xyz = vec3(&attr(line, "origin", "xyz").unwrap());
            let rpy = vec3(&attr(line, "origin", "rpy").unwrap());
            let o = Pose::from_parts(
                Translation3::from(xyz),
                Rotation3::from_euler_angles(rpy.x, rpy.y, rpy.z),
            );
            let axis = attr(line, "axis", "xyz").map_or(Vector3::z(), |a| vec3(&a));
            by_child.insert(child.clone(), (name, parent, o, ty, axis));
        }
        let value = |name: &str| -> f64 {
            let rest = &name[1..];
            let (k, n) = match rest.split_once('_') {
                Some((k, n)) => (k.parse::<usize>().unwrap(), n.parse::<usize>().unwrap()),
                None => (rest.parse().unwrap(), 0),
            };
            q[m.dyad_of_joint(k - 1).first_variable + n]
        };
        fn pose_of(
            link: &str,
            by_child: &HashMap<String, (String, String, Pose, String, Vector3<f64>)>,
            value: &dyn Fn(&str) -> f64,
        ) -> Pose {
            let Some((name, parent, o, ty, axis)) = by_child.get(link) else {
                return Pose::identity();
            };
            let motion = match ty.as_str() {
                "fixed" => Pose::identity(),
                "prismatic" => Pose::from_parts(
                    Translation3::from(axis * value(name)),
                    Rotation3::identity(),
                ),
                _ => Pose::from_parts(
                    Translation3::identity(),
                    Rotation3::from_axis_angle(&Unit::new_normalize(*axis), value(name)),
                ),
            };
            pose_of(parent, by_child, value) * o * motion
        }
        let mut d = Data::new(&m);
        forward_kinematics(&m, &mut d, &q).unwrap();
        for i in 0..m.link_count() {
            let g = pose_of(&format!("v{}", i + 1), &by_child, &value);
            assert!(
                (g.to_homogeneous() - d.poses[i].to_homogeneous()).norm() < 1e-9,
                "seed {seed} link v{}",
                i + 1
            );
        }
    }
}
