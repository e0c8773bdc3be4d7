//! Kinematics of a 6-DOF modular arm built from an AIM (thesis Chapter 5): forward
//! kinematics, FK + spatial Jacobian (5.25)–(5.26), and numerical IK (5.3) for a
//! position and a full pose reached from FK of seeded random postures.
//!
//! Run: `cargo bench -p modrob-benches --bench kinematics`.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use modrob_aim::{Aim, Catalog};
use modrob_kinematics::{
    forward_kinematics, solve_ik, spatial_jacobian, Data, IkOptions, IkTarget, Model,
};
use std::hint::black_box;

/// A fixed base and six prisms, axes alternating (the arm of the kinematics tests).
const SIX_R: &str = "5 0 0 0 0 0 FB\n4 1 0 0 0 0 L\n0 9 1 0 0 0 L\n0 0 3 9 0 0 L\n0 0 0 10 2 0 L\n0 0 0 0 4 9 L\n0 0 0 0 0 10 L\nR R R R R R 0";

fn postures(n: usize) -> Vec<[f64; 6]> {
    // A fixed linear congruential sequence: reproducible without extra dependencies.
    let mut x: u64 = 0x2545_f491_4f6c_dd1d;
    (0..n)
        .map(|_| {
            let mut q = [0.0; 6];
            for v in &mut q {
                x = x
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                *v = ((x >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2.0 * std::f64::consts::PI;
            }
            q
        })
        .collect()
}

fn kinematics(c: &mut Criterion) {
    let catalog = Catalog::thesis();
    let aim = Aim::parse(SIX_R).expect("the bench arm parses");
    let model = Model::new(&aim, &catalog, 0).expect("the bench arm is valid");
    let mut data = Data::new(&model);
    let qs = postures(64);
    let mut i = 0;
    c.bench_function("kinematics/fk_6dof", |b| {
        b.iter(|| {
            i = (i + 1) % qs.len();
            forward_kinematics(&model, &mut data, black_box(&qs[i])).expect("finite angles");
            black_box(data.poses[6].translation.vector.x)
        })
    });
    c.bench_function("kinematics/fk_spatial_jacobian_6dof", |b| {
        b.iter(|| {
            i = (i + 1) % qs.len();
            let j =
                spatial_jacobian(&model, &mut data, black_box(&qs[i]), 6).expect("finite angles");
            black_box(j[(0, 0)])
        })
    });
    let targets: Vec<_> = qs
        .iter()
        .map(|q| {
            forward_kinematics(&model, &mut data, q).expect("finite angles");
            data.poses[6]
        })
        .collect();
    let opts = IkOptions {
        tolerance: 1e-5,
        ..IkOptions::default()
    };
    let mid = [0.0; 6];
    c.bench_function("kinematics/ik_position_6dof", |b| {
        b.iter(|| {
            i = (i + 1) % targets.len();
            let t = IkTarget::Position(targets[i].translation.vector);
            black_box(
                solve_ik(&model, &mut data, 6, &t, Some(&mid), &opts)
                    .expect("valid input")
                    .residual,
            )
        })
    });
    c.bench_function("kinematics/ik_pose_6dof", |b| {
        b.iter(|| {
            i = (i + 1) % targets.len();
            let t = IkTarget::Pose(targets[i]);
            black_box(
                solve_ik(&model, &mut data, 6, &t, Some(&mid), &opts)
                    .expect("valid input")
                    .residual,
            )
        })
    });
}

criterion_group!(benches, kinematics);
criterion_main!(benches);
