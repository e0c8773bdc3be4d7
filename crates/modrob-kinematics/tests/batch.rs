//! The batch forward kinematics (`batch::forward_kinematics_many`) against the
//! one-posture functions: every pose of every posture the same to the bit (negative
//! zeros apart), on random trees of every joint kind and base, on a catalog whose
//! ports are not at right angles (rotations that are no signed permutations), for
//! batches that do and do not fill their last block, and far turns.

mod common;

use common::random_tree;
use modrob_aim::{Aim, Catalog, End};
use modrob_kinematics::batch::{forward_kinematics_many, BatchData, Links, LANES};
use modrob_kinematics::se3::Pose;
use modrob_kinematics::*;
use proptest::prelude::*;

const ALL: &[&str] = &["R", "P", "H", "C", "Rl"];

/// The numbers `batch` writes for pose `g`: row-major, negative zeros positive.
fn rows(g: &Pose) -> [f64; 16] {
    let m = g.to_homogeneous();
    let mut out = [0.0; 16];
    for i in 0..4 {
        for j in 0..4 {
            out[4 * i + j] = m[(i, j)] + 0.0;
        }
    }
    out
}

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

/// `forward_kinematics_many` for every link and for each link alone equals
/// `forward_kinematics` and `end_link_kinematics` row by row, to the bit.
fn check(model: &Model, qs: &[f64]) -> Result<(), TestCaseError> {
    let (n, links) = (model.dof(), model.link_count());
    // Random trees and the hexagonal tree have joints: n ≥ 1.
    let rows_ = qs.len() / n.max(1);
    let mut batch = BatchData::new(model);
    let mut data = Data::new(model);
    let mut all = vec![0.0; rows_ * links * 16];
    forward_kinematics_many(model, &mut batch, qs, Links::All, &mut all).unwrap();
    for r in 0..rows_ {
        let q = &qs[r * n..(r + 1) * n];
        forward_kinematics(model, &mut data, q).unwrap();
        for (l, g) in data.poses.iter().enumerate() {
            let at = (r * links + l) * 16;
            prop_assert_eq!(
                bits(&all[at..at + 16]),
                bits(&rows(g)),
                "row {}, link {}",
                r,
                l + 1
            );
        }
    }
    for link in 0..links {
        let mut one = vec![0.0; rows_ * 16];
        forward_kinematics_many(model, &mut batch, qs, Links::One(link), &mut one).unwrap();
        for r in 0..rows_ {
            end_link_kinematics(model, &mut data, &qs[r * n..(r + 1) * n], link).unwrap();
            let g = rows(&data.poses[link]);
            prop_assert_eq!(
                bits(&one[r * 16..(r + 1) * 16]),
                bits(&g),
                "row {}, link {} alone",
                r,
                link + 1
            );
        }
    }
    Ok(())
}

/// `rows` postures of `n` values in `[-scale, scale]` from a seed.
fn postures(seed: u64, rows: usize, n: usize, scale: f64) -> Vec<f64> {
    let mut state = seed | 1;
    (0..rows * n)
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (2.0 * ((state >> 11) as f64 / (1u64 << 53) as f64) - 1.0) * scale
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Random trees of every joint kind, from a random base, 1 to 3 blocks of
    /// postures (full and partial last blocks), joint values of a few turns.
    #[test]
    fn batch_is_forward_kinematics(seed in any::<u64>(), rows in 1..3 * LANES + 2, scale in prop::sample::select(vec![0.5, 3.2, 40.0])) {
        let aim = random_tree(seed, 8, ALL, false);
        let c = Catalog::thesis();
        let base = (seed % aim.link_count() as u64) as usize;
        let model = Model::new(&aim, &c, base).unwrap();
        check(&model, &postures(seed, rows, model.dof(), scale))?;
    }
}

/// A hexagonal prism (ports at 60°): axis frames and initial positions that are not
/// signed permutations, so every product is a full one; every joint kind.
#[test]
fn batch_is_forward_kinematics_on_oblique_ports() {
    let mut ports = String::new();
    for i in 0..6 {
        let a = std::f64::consts::PI / 3.0 * i as f64;
        let (c, s) = (a.cos(), a.sin());
        for z in [1.5, -1.5] {
            ports.push_str(&format!(
                "{{ position = [{c}, {s}, {z}], normal = [{c}, {s}, 0.0] }},\n"
            ));
        }
    }
    let joints = [
        ("R", "revolute", ""),
        ("P", "prismatic", ""),
        ("H", "helical", "pitch = 0.3\n"),
        ("C", "cylindrical", ""),
    ];
    let mut src = String::new();
    for (name, kind, extra) in joints {
        src.push_str(&format!(
            "[[joint]]\nname = \"{name}\"\nkind = \"{kind}\"\nlength = 1.0\n{extra}\n"
        ));
    }
    src.push_str(&format!("[[link]]\nname = \"HEX\"\nports = [\n{ports}]\n"));
    let c = Catalog::from_toml_str(&src, "hex.toml").unwrap();
    // A tree of five hexagonal links: 1–2 R, 1–3 C, 2–4 H, 4–5 P, on ports at
    // various angles.
    let ends = vec![
        [End::new(0, 0), End::new(1, 3)],
        [End::new(0, 4), End::new(2, 7)],
        [End::new(1, 10), End::new(3, 2)],
        [End::new(3, 9), End::new(4, 5)],
    ];
    let aim = Aim::new(vec!["HEX"; 5], vec!["R", "C", "H", "P"], ends).unwrap();
    aim.validate(&c).unwrap();
    for base in [0, 3] {
        let model = Model::new(&aim, &c, base).unwrap();
        for (seed, scale) in [(1, 0.5), (2, 3.2), (3, 2e5)] {
            check(&model, &postures(seed, 2 * LANES + 1, model.dof(), scale)).unwrap();
        }
    }
}

/// Errors name the first row that cannot be evaluated, a link out of range, and
/// buffers that do not match; nothing is written then.
#[test]
fn batch_errors() {
    let aim = Aim::parse("1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0").unwrap();
    let model = Model::new(&aim, &Catalog::thesis(), 0).unwrap();
    let mut batch = BatchData::new(&model);
    let mut qs = vec![0.1; 5 * 3];
    qs[3 * 3 + 1] = f64::NAN;
    qs[4 * 3] = f64::INFINITY;
    let mut out = vec![7.0; 5 * 16];
    let e = forward_kinematics_many(&model, &mut batch, &qs, Links::One(3), &mut out).unwrap_err();
    assert_eq!(
        e.to_string(),
        "row 3: joint value 2 is NaN, not a finite number"
    );
    assert!(out.iter().all(|&x| x == 7.0));
    let e = forward_kinematics_many(&model, &mut batch, &qs[..14], Links::One(3), &mut out)
        .unwrap_err();
    assert!(
        matches!(
            e,
            KinematicsError::BatchLength {
                values: 14,
                rows: 5,
                dof: 3
            }
        ),
        "{e}"
    );
    let e =
        forward_kinematics_many(&model, &mut batch, &qs, Links::All, &mut out[..79]).unwrap_err();
    assert!(matches!(e, KinematicsError::BatchLength { .. }), "{e}");
    let e = forward_kinematics_many(&model, &mut batch, &qs, Links::One(4), &mut out).unwrap_err();
    assert!(
        matches!(e, KinematicsError::NoSuchLink { link: 5, links: 4 }),
        "{e}"
    );
    // No rows: nothing to do.
    forward_kinematics_many(&model, &mut batch, &[], Links::All, &mut []).unwrap();
}
