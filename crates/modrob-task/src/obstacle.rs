//! The task file's workcell obstacles, `[[obstacle]]` (issue #22): boxes, cylinders
//! and spheres at poses in the world frame of the task points, for the collision
//! checks of `modrob_kinematics::collision`.
//!
//! ```toml
//! [[obstacle]]
//! name = "table"                  # optional: obstacle1, obstacle2, … by position
//! shape = "box"                   # box | cylinder | sphere
//! size = [4.0, 4.0, 0.1]          # box: its three sides
//! radius = 0.5                    # cylinder and sphere
//! length = 1.0                    # cylinder: its length along the obstacle's z
//! pose = [0, 0, -0.6, 0, 0, 0]    # x, y, z, roll, pitch, yaw, or a 4×4 matrix (default: identity)
//! ```
//!
//! Every error names the obstacle, its line and the key: a missing or unknown shape,
//! a key the shape does not take, a size that is not a finite positive length at most
//! [`MAX_OBSTACLE_SIZE`], more than [`MAX_OBSTACLES`] obstacles, two of one name.

use crate::spec::RawPose;
use modrob_aim::catalog::Lines;
use modrob_aim::module::{Geometry, Shape};
use modrob_kinematics::collision::Obstacle;
use modrob_kinematics::Pose;
use nalgebra::Vector3;
use serde::Deserialize;
use toml::Spanned;

/// The most obstacles a task file may give (each is checked against every body of
/// every posture).
pub const MAX_OBSTACLES: usize = 1000;

/// The largest side, radius or length of an obstacle (length units; the thesis'
/// modules are of size 1–10).
pub const MAX_OBSTACLE_SIZE: f64 = 1e6;

/// One `[[obstacle]]` table as written.
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawObstacle {
    name: Option<String>,
    shape: Option<String>,
    size: Option<Vec<f64>>,
    radius: Option<f64>,
    length: Option<f64>,
    pose: Option<RawPose>,
}

fn length(key: &str, x: Option<f64>, shape: &str) -> Result<f64, String> {
    match x {
        None => Err(format!("a {shape} needs `{key}`")),
        Some(x) if x.is_finite() && x > 0.0 && x <= MAX_OBSTACLE_SIZE => Ok(x),
        Some(x) => Err(format!(
            "`{key}` = {x} is not a positive length of at most {MAX_OBSTACLE_SIZE}"
        )),
    }
}

fn refuse(key: &str, given: bool, shape: &str) -> Result<(), String> {
    if given {
        Err(format!("a {shape} takes no `{key}`"))
    } else {
        Ok(())
    }
}

impl RawObstacle {
    fn obstacle(self, index: usize) -> Result<Obstacle, String> {
        let name = self
            .name
            .clone()
            .unwrap_or_else(|| format!("obstacle{}", index + 1));
        if name.is_empty() || name.chars().any(char::is_control) {
            return Err(format!("name {name:?} is empty or has control characters"));
        }
        let shape = self
            .shape
            .as_deref()
            .ok_or("`shape` is missing: one of box, cylinder, sphere")?;
        let shape = match shape {
            "box" => {
                refuse("radius", self.radius.is_some(), shape)?;
                refuse("length", self.length.is_some(), shape)?;
                let size = self
                    .size
                    .as_deref()
                    .ok_or("a box needs `size` = [x, y, z]")?;
                if size.len() != 3 {
                    return Err(format!(
                        "`size` has {} numbers; a box needs its three sides [x, y, z]",
                        size.len()
                    ));
                }
                let mut s = Vector3::zeros();
                for k in 0..3 {
                    s[k] = length("size", Some(size[k]), "box")?;
                }
                Shape::Box { size: s }
            }
            "cylinder" => {
                refuse("size", self.size.is_some(), shape)?;
                Shape::Cylinder {
                    radius: length("radius", self.radius, shape)?,
                    length: length("length", self.length, shape)?,
                }
            }
            "sphere" => {
                refuse("size", self.size.is_some(), shape)?;
                refuse("length", self.length.is_some(), shape)?;
                Shape::Sphere {
                    radius: length("radius", self.radius, shape)?,
                }
            }
            other => {
                return Err(format!(
                    "`shape` = \"{other}\" is none of box, cylinder, sphere"
                ))
            }
        };
        let pose = match &self.pose {
            None => Pose::identity(),
            Some(p) => p.pose("pose")?,
        };
        Ok(Obstacle {
            name,
            geometry: Geometry { shape, pose },
        })
    }
}

/// The obstacles of a task file's `[[obstacle]]` tables, checked; errors name the
/// obstacle's table and line.
pub(crate) fn obstacles(
    lines: &Lines,
    raw: Vec<Spanned<RawObstacle>>,
) -> Result<Vec<Obstacle>, String> {
    if raw.len() > MAX_OBSTACLES {
        return Err(format!(
            "{} [[obstacle]] tables; at most {MAX_OBSTACLES}",
            raw.len()
        ));
    }
    let mut out: Vec<Obstacle> = Vec::with_capacity(raw.len());
    for (i, r) in raw.into_iter().enumerate() {
        let line = lines.line_of(r.span().start);
        let o = r
            .into_inner()
            .obstacle(i)
            .map_err(|e| format!("[[obstacle]] {} (line {line}): {e}", i + 1))?;
        if out.iter().any(|p| p.name == o.name) {
            return Err(format!(
                "[[obstacle]] {} (line {line}): a second obstacle named `{}`",
                i + 1,
                o.name
            ));
        }
        out.push(o);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use crate::spec::TaskFile;
    use proptest::prelude::*;

    #[test]
    fn obstacles_read_and_bad_ones_are_named() {
        let t = TaskFile::parse(
            "[[obstacle]]\nshape = \"box\"\nsize = [1, 2, 3]\npose = [0, 0, -1, 0, 0, 0]\n\n[[obstacle]]\nname = \"post\"\nshape = \"cylinder\"\nradius = 0.5\nlength = 2\n",
            "t.toml",
        )
        .unwrap();
        assert_eq!(t.obstacles.len(), 2);
        assert_eq!(t.obstacles[0].name, "obstacle1");
        assert_eq!(t.obstacles[1].name, "post");
        assert!((t.obstacles[0].geometry.pose.translation.vector.z + 1.0).abs() < 1e-15);
        assert!(TaskFile::example_6_6().obstacles.is_empty());
        for (src, words) in [
            ("[[obstacle]]\nsize = [1, 1, 1]\n", vec!["line 1", "`shape` is missing"]),
            ("[[obstacle]]\nshape = \"cone\"\n", vec!["cone", "none of box"]),
            ("[[obstacle]]\nshape = \"box\"\nsize = [1, 1]\n", vec!["three sides"]),
            ("[[obstacle]]\nshape = \"box\"\nsize = [1, -1, 1]\n", vec!["`size` = -1"]),
            ("\n\n[[obstacle]]\nshape = \"sphere\"\n", vec!["line 3", "needs `radius`"]),
            ("[[obstacle]]\nshape = \"sphere\"\nradius = 1\nlength = 2\n", vec!["takes no `length`"]),
            ("[[obstacle]]\nshape = \"sphere\"\nradius = nan\n", vec!["`radius` = NaN"]),
            ("[[obstacle]]\nshape = \"sphere\"\nradius = 1\ncolour = 3\n", vec!["colour"]),
            ("[[obstacle]]\nshape = \"sphere\"\nradius = 1\npose = [0, 0, inf, 0, 0, 0]\n", vec!["pose", "finite"]),
            ("[[obstacle]]\nname = \"a\"\nshape = \"sphere\"\nradius = 1\n[[obstacle]]\nname = \"a\"\nshape = \"sphere\"\nradius = 1\n", vec!["line 5", "second obstacle named `a`"]),
        ] {
            let e = TaskFile::parse(src, "t.toml").unwrap_err().to_string();
            assert!(e.contains("t.toml"), "{e}");
            for w in words {
                assert!(e.contains(w), "{src:?}: `{w}` not in: {e}");
            }
        }
    }

    proptest! {
        /// Any values in an obstacle table give an obstacle or an error naming
        /// `[[obstacle]]`, never a panic; valid boxes read back their sides.
        #[test]
        fn obstacle_tables_never_panic(
            shape in prop::sample::select(vec!["box", "cylinder", "sphere", "cone", ""]),
            size in prop::collection::vec(prop::num::f64::ANY, 0..5),
            radius in prop::option::of(prop::num::f64::ANY),
            length in prop::option::of(-10.0..10.0f64),
            pose in prop::collection::vec(-1e3..1e3f64, 0..8),
        ) {
            let fmt = |x: f64| if x.is_nan() { "nan".to_string() } else if x.is_infinite() { if x > 0.0 { "inf".into() } else { "-inf".into() } } else { format!("{x:?}") };
            let list = |v: &[f64]| v.iter().map(|x| fmt(*x)).collect::<Vec<_>>().join(", ");
            let mut src = format!("[[obstacle]]\nshape = \"{shape}\"\n");
            if !size.is_empty() { src += &format!("size = [{}]\n", list(&size)); }
            if let Some(r) = radius { src += &format!("radius = {}\n", fmt(r)); }
            if let Some(l) = length { src += &format!("length = {}\n", fmt(l)); }
            if !pose.is_empty() { src += &format!("pose = [{}]\n", list(&pose)); }
            match TaskFile::parse(&src, "p.toml") {
                Ok(t) => {
                    prop_assert_eq!(t.obstacles.len(), 1);
                    if let modrob_aim::module::Shape::Box { size: s } = &t.obstacles[0].geometry.shape {
                        for k in 0..3 { prop_assert_eq!(s[k], size[k]); }
                    }
                }
                Err(e) => {
                    let e = e.to_string();
                    prop_assert!(e.contains("p.toml"), "{}", e);
                }
            }
        }
    }
}
