//! Shared test helpers: random tree AIMs and joint values from a seed, Example 4.18's
//! configurations, and random link turns (Def. 4.9).
#![allow(dead_code)]

use modrob_aim::{Aim, Catalog, End};
use modrob_kinematics::sample;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A random valid tree AIM of `2..=max_links` links: link 1 is `FB` or a random
/// link, every other link hangs from a random earlier link by a random joint type
/// from `joints`, on free ports.
pub fn random_tree(seed: u64, max_links: usize, joints: &[&str], serial: bool) -> Aim {
    let c = Catalog::thesis();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let m = 2 + sample::below(&mut rng, max_links - 1);
    let kinds = ["L", "B"];
    // A fair coin, as `rand` 0.8 drew `gen_bool(0.5)`: the top bit of a 64-bit word.
    let mut links: Vec<String> = vec![if rng.next_u64() < 1 << 63 {
        "FB".into()
    } else {
        kinds[sample::below(&mut rng, 2)].into()
    }];
    let mut free: Vec<Vec<usize>> = vec![(0..c.link(&links[0]).unwrap().port_count()).collect()];
    let mut ends = Vec::new();
    let mut jt = Vec::new();
    for i in 1..m {
        let t = kinds[sample::below(&mut rng, 2)].to_string();
        free.push((0..c.link(&t).unwrap().port_count()).collect());
        links.push(t);
        let p = if serial {
            i - 1
        } else {
            sample::below(&mut rng, i)
        };
        let ka = sample::below(&mut rng, free[p].len());
        let pa = free[p].remove(ka);
        let kb = sample::below(&mut rng, free[i].len());
        let pb = free[i].remove(kb);
        let j = joints[sample::below(&mut rng, joints.len())];
        if j == "Rl" {
            // A limited revolute joint is always attached in a keyed orientation (4.1.3).
            ends.push([
                End::keyed(p, pa, sample::below(&mut rng, 4)),
                End::keyed(i, pb, sample::below(&mut rng, 4)),
            ]);
        } else {
            ends.push([End::new(p, pa), End::new(i, pb)]);
        }
        jt.push(j.to_string());
    }
    let aim = Aim::new(links, jt, ends).unwrap();
    aim.validate(&c).unwrap();
    aim
}

/// Seeded joint values in `[-π, π]`.
pub fn random_angles(seed: u64, n: usize) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x9e37_79b9);
    (0..n)
        .map(|_| sample::half_open(&mut rng, -3.0, 3.0))
        .collect()
}

/// Example 4.18's 98 distinct configurations, in RobotEnumerate's order: a fixed base
/// and three prisms in series, three R joints, the rule `different-ends`.
pub fn example_4_18(c: &Catalog) -> Vec<Aim> {
    let rules = vec![modrob_aim::rules::builtin_rule("different-ends").unwrap()];
    let inv = modrob_aim::enumerate::Inventory::new(&["L"; 3], &["R"; 3], Some("FB"));
    let e = modrob_aim::enumerate::Enumeration::new(
        c,
        &inv,
        &modrob_aim::enumerate::Topology::Serial,
        &rules,
        false,
    )
    .unwrap();
    e.aims().collect()
}

/// `aim` with every link but the first turned by a random symmetric rotation of its
/// type (Def. 4.9): an equivalent assembly.
pub fn turn_links(aim: &Aim, c: &Catalog, rng: &mut impl Rng) -> Aim {
    let mut turned = aim.clone();
    for link in 1..aim.link_count() {
        let g = c.link(&aim.link_types()[link]).unwrap().rotation_group();
        let r = &g.rotations()[sample::below(rng, g.order())];
        turned.rotate_link(link, r).unwrap();
    }
    turned
}
