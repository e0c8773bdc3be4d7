//! AIMs of two robots of the thesis' modules that exercise the many-joint cases:
//! a snake (a serial chain of prisms on a fixed base) and a legged robot (a cube
//! with a chain of prisms on each of its faces). Both use the port pattern of
//! Example 5.9's arm: each prism is entered at port 1 and left at port 6 or 8 in
//! turn, so that consecutive joint axes are not parallel. The kinematics tests, the
//! IK benchmarks and `cargo xtask fixtures` (which writes them under
//! `fixtures/aims/` for the reference scripts) take them from here.

use crate::{Aim, AimError};

/// The port the `k`-th prism of a chain (0-based) is left by: 6 and 8 in turn.
fn exit_port(k: usize) -> usize {
    if k.is_multiple_of(2) {
        6
    } else {
        8
    }
}

/// The AIM of `rows` (one per link: its cells and type) and `joints` R joints.
fn aim(rows: &[(Vec<usize>, &str)], joints: usize) -> Result<Aim, AimError> {
    let mut t = String::new();
    for (cells, ty) in rows {
        let cells: Vec<String> = cells.iter().map(usize::to_string).collect();
        t += &format!("{} {ty}\n", cells.join(" "));
    }
    t += &format!("{} 0", vec!["R"; joints].join(" "));
    Aim::parse(&t)
}

/// A snake of `n` R joints (the base alone for `n = 0`): the fixed base `FB`, then `n` prisms `L`; joint `k`
/// (1-based) joins link `k` (the base at port 1, a prism at port 6 or 8) to port 1
/// of prism `k + 1`.
pub fn snake(n: usize) -> Result<Aim, AimError> {
    if n == 0 {
        // the base alone
        return aim(&[(vec![], "FB")], 0);
    }
    let mut rows = vec![(vec![0; n], "L"); n + 1];
    rows[0] = (vec![0; n], "FB");
    rows[0].0[0] = 1;
    for (k, (cells, _)) in rows.iter_mut().enumerate().skip(1) {
        cells[k - 1] = 1;
        if k < n {
            cells[k] = exit_port(k - 1);
        }
    }
    aim(&rows, n)
}

/// A legged robot: the cube `B` (link 1, the base) with a leg of `per_leg ≥ 1`
/// prisms on each of its faces 1 to `legs ≤ 6`, `legs × per_leg` R joints; leg `l`'s
/// first joint joins face `l + 1` of the cube to port 1 of its first prism, its
/// next joints a prism's port 6 or 8 to port 1 of the next. Its end links are the
/// legs' last prisms (the feet). Six legs of three prisms: the 18-DOF hexapod. (More
/// than six legs name ports the cube does not have: the AIM parses, and building its
/// kinematic model over the thesis catalog refuses it.)
pub fn legged(legs: usize, per_leg: usize) -> Result<Aim, AimError> {
    let joints = legs * per_leg;
    if joints == 0 {
        // the cube alone
        return aim(&[(vec![], "B")], 0);
    }
    let mut rows = vec![(vec![0; joints], "L"); joints + 1];
    rows[0].1 = "B";
    for leg in 0..legs {
        let (first_link, first_joint) = (1 + per_leg * leg, per_leg * leg);
        rows[0].0[first_joint] = leg + 1;
        for k in 0..per_leg {
            rows[first_link + k].0[first_joint + k] = 1;
            if k + 1 < per_leg {
                rows[first_link + k].0[first_joint + k + 1] = exit_port(k);
            }
        }
    }
    aim(&rows, joints)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_as_typed() {
        let s = snake(60).unwrap();
        assert_eq!((s.link_count(), s.joint_count()), (61, 60));
        assert_eq!(
            snake(3).unwrap(),
            Aim::parse("1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 1 L\nR R R 0").unwrap()
        );
        let h = legged(6, 3).unwrap();
        assert_eq!((h.link_count(), h.joint_count()), (19, 18));
        assert_eq!(
            legged(2, 2).unwrap(),
            Aim::parse("1 0 2 0 B\n1 6 0 0 L\n0 1 0 0 L\n0 0 1 6 L\n0 0 0 1 L\nR R R R 0").unwrap()
        );
        for a in [
            snake(0).unwrap(),
            legged(0, 3).unwrap(),
            legged(2, 0).unwrap(),
        ] {
            assert_eq!((a.link_count(), a.joint_count()), (1, 0));
        }
    }
}
