//! An independent brute-force check of the thesis' claim (Example 5.14) that the 98
//! distinct configurations of Example 4.18 contain exactly two kinematically
//! equivalent pairs, and of `kinematic_classes` on them.
//!
//! Def. 5.12 keeps the joints in order (joint `i` of `A` against joint `i` of `B`,
//! base to end) and allows a sign `±` per joint, joint offsets `φ` and a symmetric
//! rotation `G` of `B`'s end link (5.34), (5.35): `f_A(θ) = f_B(sθ + φ) G` for all `θ`.
//! Here, for every pair of the 98 AIMs, with no use of the `(d, α)` pre-test
//! (5.40)–(5.43) nor of the axis-by-axis construction of the offsets in
//! `equivalence.rs`:
//!
//! 1. a necessary condition prunes pairs: `θ ↦ sθ + φ` preserves the uniform measure
//!    on the torus and the base is fixed, so equivalent robots' end-link origins
//!    `p(θ)` have the same mean, second moments `E[p pᵀ]` and `E|p|⁴`; `p` is a
//!    trigonometric polynomial of degree 1 in each angle, so these moments are exact
//!    on a 9 × 9 × 9 grid of angles;
//! 2. for each remaining pair and each symmetric rotation `G` of `B`'s end link (8
//!    for the prism), every offset vector `φ` with `f_B(φ) G = f_A(0)` is sought by
//!    Levenberg–Marquardt from a 6 × 6 × 6 grid of starts;
//! 3. for each solution and each of the 2³ sign vectors, `f_A(θ) = f_B(sθ + φ) G` is
//!    checked at 12 seeded random postures (to 1e-4: see the note at the check).

mod common;
use common::example_4_18;
use modrob_aim::Catalog;
use modrob_kinematics::sample;
use modrob_kinematics::se3::{rotation_log, Pose};
use modrob_kinematics::*;
use nalgebra::{Matrix3, Rotation3, Translation3, Vector3, Vector6};
use rand::SeedableRng;
use std::f64::consts::PI;

fn wrap(x: f64) -> f64 {
    let y = (x + PI).rem_euclid(2.0 * PI) - PI;
    if y <= -PI + 1e-12 {
        y + 2.0 * PI
    } else {
        y
    }
}

/// Levenberg–Marquardt on the end-link origin (3 rows) or pose (6 rows).
fn solve(m: &Model, d: &mut Data, end: usize, q: &mut [f64], target: &Pose, full: bool) -> bool {
    let rows = if full { 6 } else { 3 };
    for _ in 0..60 {
        forward_kinematics(m, d, q).unwrap();
        let g = d.poses[end];
        let dp = target.translation.vector - g.translation.vector;
        let dr = if full {
            rotation_log(&(target.rotation * g.rotation.inverse()))
        } else {
            Vector3::zeros()
        };
        let e = Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z);
        if e.norm() < 1e-12 {
            return true;
        }
        let j = end_link_jacobian_6(m, d, q, end).unwrap().clone();
        let j = j.rows(0, rows);
        let jtj = j.transpose() * j;
        let jte = j.transpose() * e.rows(0, rows);
        let mu = 1e-10 * (1.0 + jtj.trace());
        let a = jtj + nalgebra::DMatrix::identity(q.len(), q.len()) * mu;
        let Some(dq) = a.cholesky().map(|c| c.solve(&jte)) else {
            return false;
        };
        let n = dq.norm();
        let s = if n > 1.0 { 1.0 / n } else { 1.0 };
        for (x, y) in q.iter_mut().zip(dq.iter()) {
            *x += s * y;
        }
    }
    forward_kinematics(m, d, q).unwrap();
    let g = d.poses[end];
    let dp = (target.translation.vector - g.translation.vector).norm();
    let dr = if full {
        rotation_log(&(target.rotation * g.rotation.inverse())).norm()
    } else {
        0.0
    };
    dp + dr < 1e-9
}

struct Robot {
    model: Model,
    end: usize,
    symmetries: Vec<Matrix3<f64>>,
}

/// Step 1: `E[p]`, `E[p pᵀ]`, `E|p|⁴` of the end-link origin over the torus.
fn moments(r: &Robot) -> Vec<f64> {
    let n = r.model.dof();
    let k = 9usize;
    let mut d = Data::new(&r.model);
    let mut out = [0.0; 3 + 6 + 1];
    let mut q = vec![0.0; n];
    let total = k.pow(n as u32);
    for idx in 0..total {
        let mut x = idx;
        for v in q.iter_mut() {
            *v = 2.0 * PI * (x % k) as f64 / k as f64;
            x /= k;
        }
        forward_kinematics(&r.model, &mut d, &q).unwrap();
        let p = d.poses[r.end].translation.vector;
        let second = [
            p.x * p.x,
            p.x * p.y,
            p.x * p.z,
            p.y * p.y,
            p.y * p.z,
            p.z * p.z,
        ];
        for (o, v) in out.iter_mut().zip(p.iter().chain(second.iter())) {
            *o += v;
        }
        out[9] += p.norm_squared().powi(2);
    }
    out.iter().map(|x| x / total as f64).collect()
}

/// Steps 2 and 3: whether `a ~ b`.
fn brute_force_equivalent(a: &Robot, b: &Robot, postures: &[Vec<f64>]) -> bool {
    let (ma, mb) = (&a.model, &b.model);
    if ma.dof() != mb.dof() {
        return false;
    }
    let n = ma.dof();
    let (mut da, mut db) = (Data::new(ma), Data::new(mb));
    forward_kinematics(ma, &mut da, &vec![0.0; n]).unwrap();
    let ta = da.poses[a.end];
    let k = 6usize;
    for g in &b.symmetries {
        let gp = Pose::from_parts(
            Translation3::identity(),
            Rotation3::from_matrix_unchecked(*g),
        );
        let target = ta * gp.inverse();
        let mut found: Vec<Vec<f64>> = Vec::new();
        for idx in 0..k.pow(n as u32) {
            let mut x = idx;
            let mut phi: Vec<f64> = (0..n)
                .map(|_| {
                    let v = -PI + 2.0 * PI * ((x % k) as f64 + 0.5) / k as f64;
                    x /= k;
                    v
                })
                .collect();
            if !solve(mb, &mut db, b.end, &mut phi, &target, true) {
                continue;
            }
            let phi: Vec<f64> = phi.into_iter().map(wrap).collect();
            if found
                .iter()
                .any(|p| p.iter().zip(&phi).all(|(x, y)| wrap(x - y).abs() < 1e-6))
            {
                continue;
            }
            found.push(phi.clone());
            for signs in 0..(1u32 << n) {
                let s: Vec<f64> = (0..n)
                    .map(|i| if signs >> i & 1 == 1 { -1.0 } else { 1.0 })
                    .collect();
                let holds = postures.iter().all(|theta| {
                    forward_kinematics(ma, &mut da, theta).unwrap();
                    let qb: Vec<f64> = (0..n).map(|i| s[i] * theta[i] + phi[i]).collect();
                    forward_kinematics(mb, &mut db, &qb).unwrap();
                    let fb = db.poses[b.end] * gp;
                    // Where the solution is singular (a direction of φ that moves the
                    // end link only to second order, as for [0, 28]), LM pins the pose
                    // to 1e-10 but φ only to ~1e-5; a wrong sign or offset is off by
                    // O(1) at random postures, so 1e-4 separates the two.
                    (da.poses[a.end].to_homogeneous() - fb.to_homogeneous()).norm() < 1e-4
                });
                if holds {
                    return true;
                }
            }
        }
    }
    false
}

#[test]
fn example_4_18_has_exactly_two_equivalent_pairs_by_brute_force() {
    let c = Catalog::thesis();
    let aims = example_4_18(&c);
    assert_eq!(aims.len(), 98, "Example 4.18");
    let robots: Vec<Robot> = aims
        .iter()
        .map(|aim| {
            let model = Model::new(aim, &c, 0).unwrap();
            let end = *model.end_links().last().unwrap();
            let symmetries = c
                .link(&model.link_types()[end])
                .unwrap()
                .rotation_group()
                .rotations()
                .iter()
                .filter_map(|r| r.matrix)
                .collect();
            Robot {
                model,
                end,
                symmetries,
            }
        })
        .collect();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let postures: Vec<Vec<f64>> = (0..12)
        .map(|_| {
            (0..3)
                .map(|_| sample::half_open(&mut rng, -PI, PI))
                .collect()
        })
        .collect();
    let mut parent: Vec<usize> = (0..aims.len()).collect();
    fn find(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            x = p[x];
        }
        x
    }
    let mom: Vec<Vec<f64>> = robots.iter().map(moments).collect();
    let mut pairs = Vec::new();
    let mut candidates = 0;
    for i in 0..robots.len() {
        for j in i + 1..robots.len() {
            if mom[i]
                .iter()
                .zip(&mom[j])
                .any(|(x, y)| (x - y).abs() > 1e-7 * (1.0 + x.abs()))
            {
                continue;
            }
            candidates += 1;
            if brute_force_equivalent(&robots[i], &robots[j], &postures) {
                pairs.push((i, j));
                // Symmetry of the relation, checked the other way round.
                assert!(
                    brute_force_equivalent(&robots[j], &robots[i], &postures),
                    "{i} ~ {j} but not {j} ~ {i}"
                );
                let (ri, rj) = (find(&mut parent, i), find(&mut parent, j));
                parent[ri.max(rj)] = ri.min(rj);
            }
        }
    }
    let mut brute: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
    for i in 0..aims.len() {
        let r = find(&mut parent, i);
        brute.entry(r).or_default().push(i);
    }
    let brute: Vec<Vec<usize>> = brute.into_values().collect();
    println!(
        "brute force: {candidates} of {} pairs pass the moment test; {} equivalent pairs {:?}, {} classes",
        robots.len() * (robots.len() - 1) / 2,
        pairs.len(),
        pairs,
        brute.len()
    );
    let classes = kinematic_classes(&aims, &c, 0).unwrap();
    for k in classes.iter().filter(|k| k.len() > 1) {
        let (a, b) = (&robots[k[0]].model, &robots[k[1]].model);
        let eq = kinematically_equivalent(a, b, &c).unwrap().unwrap();
        let err = equivalence::check_equivalence(a, b, &c, &eq, 50, 3).unwrap();
        println!(
            "kinematic_classes pairs {k:?}: signs {:?}, offsets {:?}, G trace {}, sampled error {err:e}; moments equal: {}",
            eq.signs,
            eq.offsets,
            eq.end_rotation.trace(),
            mom[k[0]].iter().zip(&mom[k[1]]).all(|(x, y)| (x - y).abs() <= 1e-7 * (1.0 + x.abs()))
        );
    }
    // The thesis' claim: exactly two equivalent pairs, so 96 classes.
    assert_eq!(pairs.len(), 2, "{pairs:?}");
    assert_eq!(brute.len(), 96);
    assert!(brute.iter().all(|k| k.len() <= 2));
    // kinematic_classes (pre-test + construction) finds the same partition.
    assert_eq!(classes, brute);
}
