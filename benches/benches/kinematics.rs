//! Kinematics of a 6-DOF modular arm built from an AIM (thesis Chapter 5), side by
//! side with the `k` crate in the same run: forward kinematics, FK + spatial Jacobian
//! (5.25)–(5.26), FK + the end-link Jacobian `J^E` of (5.69) (the quantity `k::jacobian`
//! computes), and numerical IK (5.3) for a position and a full pose reached from FK
//! of seeded random postures; and the stacked IK of the 18-DOF hexapod and the 60-DOF
//! snake (`many_joints`); and the batch FK of 1024 postures (`batch::forward_kinematics_many`)
//! against the loop of one-posture FK it replaces.
//!
//! `k` loads the URDF that modrob exports for the same arm (`modrob_kinematics::to_urdf`,
//! written to a temporary file and read by `k::Chain::from_urdf_file`); before any
//! timing, both libraries' end-link poses and Jacobians are compared at 256 postures
//! and the bench stops if they differ by more than 1e-9.
//!
//! Run: `cargo bench -p modrob-benches --bench kinematics`.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use modrob_benches::kin::{arm_6r, samples};
use modrob_kinematics::batch::{forward_kinematics_many, BatchData, Links};
use modrob_kinematics::{
    end_link_jacobian_6, end_link_kinematics, forward_kinematics, solve_ik, solve_ik_many,
    spatial_jacobian, to_urdf, Data, IkOptions, IkTarget, Model,
};
use std::hint::black_box;

/// The arm's URDF as `k` reads it, and its serial chain to the end link `v7`.
fn k_arm(model: &Model, catalog: &modrob_aim::Catalog) -> k::SerialChain<f64> {
    let text = to_urdf(model, catalog, "arm_6r").expect("the arm exports");
    let path =
        std::env::temp_dir().join(format!("modrob-bench-arm-6r-{}.urdf", std::process::id()));
    std::fs::write(&path, text).expect("a temporary file can be written");
    let chain = k::Chain::<f64>::from_urdf_file(&path).expect("k reads modrob's URDF");
    let _ = std::fs::remove_file(&path);
    // The end link v7 hangs from the fixed joint e6_mount.
    let end = chain
        .find("e6_mount")
        .expect("the URDF has e6_mount")
        .clone();
    k::SerialChain::from_end(&end)
}

/// Largest differences between modrob and `k`: end-link pose (4×4) and Jacobian `J^E`.
fn agreement(
    model: &Model,
    data: &mut Data,
    arm: &k::SerialChain<f64>,
    qs: &[Vec<f64>],
) -> (f64, f64) {
    let (mut pose, mut jac) = (0.0f64, 0.0f64);
    for q in qs {
        arm.set_joint_positions(q)
            .expect("k accepts the arm's joint values");
        arm.update_transforms();
        let tk = arm.end_transform().to_homogeneous();
        let jk = k::jacobian(arm);
        let j = end_link_jacobian_6(model, data, q, 6)
            .expect("finite angles")
            .clone();
        let tm = data.poses[6].to_homogeneous();
        for r in 0..4 {
            for c in 0..4 {
                pose = pose.max((tk[(r, c)] - tm[(r, c)]).abs());
            }
        }
        for r in 0..6 {
            for c in 0..6 {
                jac = jac.max((jk[(r, c)] - j[(r, c)]).abs());
            }
        }
    }
    (pose, jac)
}

/// `g` as a row-major homogeneous 4 × 4 matrix into `out[..16]`, negative zeros
/// positive (what the batch FK writes).
fn write_rows(g: &modrob_kinematics::Pose, out: &mut [f64]) {
    let m = g.to_homogeneous();
    for i in 0..4 {
        for j in 0..4 {
            out[4 * i + j] = m[(i, j)] + 0.0;
        }
    }
}

fn kinematics(c: &mut Criterion) {
    let (catalog, model) = arm_6r().expect("the bench arm is valid");
    let mut data = Data::new(&model);
    let qs = samples(&model.variable_ranges(), 256, 7);
    let arm = k_arm(&model, &catalog);
    assert_eq!(arm.dof(), 6, "k sees six movable joints");
    let (dp, dj) = agreement(&model, &mut data, &arm, &qs);
    println!(
        "modrob vs k at {} postures: end-link pose differs by {dp:.2e}, J^E by {dj:.2e}",
        qs.len()
    );
    assert!(
        dp < 1e-9 && dj < 1e-9,
        "modrob and k disagree: pose {dp:e}, Jacobian {dj:e}"
    );

    let mut i = 0;
    c.bench_function("kinematics/fk_6dof", |b| {
        b.iter(|| {
            i = (i + 1) % qs.len();
            forward_kinematics(&model, &mut data, black_box(&qs[i])).expect("finite angles");
            black_box(data.poses[6].translation.vector.x)
        })
    });
    // A batch of 1024 postures on one thread, written as row-major 4 × 4 matrices
    // (what `Model.fk_many` hands numpy): the batch FK, and the loop of one-posture
    // FK it replaces, for every link and for the end link v7 alone.
    let batch_q: Vec<f64> = samples(&model.variable_ranges(), 1024, 8).concat();
    let mut batch = BatchData::new(&model);
    let mut out = vec![0.0; 1024 * model.link_count() * 16];
    c.bench_function("kinematics/fk_many_6dof_1024", |b| {
        b.iter(|| {
            forward_kinematics_many(
                &model,
                &mut batch,
                black_box(&batch_q),
                Links::All,
                &mut out,
            )
            .expect("finite angles");
            black_box(out[16 * 7 - 5])
        })
    });
    c.bench_function("kinematics/fk_loop_6dof_1024", |b| {
        b.iter(|| {
            for (q, o) in black_box(&batch_q)
                .chunks_exact(6)
                .zip(out.chunks_exact_mut(7 * 16))
            {
                forward_kinematics(&model, &mut data, q).expect("finite angles");
                for (g, o) in data.poses.iter().zip(o.chunks_exact_mut(16)) {
                    write_rows(g, o);
                }
            }
            black_box(out[16 * 7 - 5])
        })
    });
    c.bench_function("kinematics/fk_many_end_6dof_1024", |b| {
        b.iter(|| {
            forward_kinematics_many(
                &model,
                &mut batch,
                black_box(&batch_q),
                Links::One(6),
                &mut out[..1024 * 16],
            )
            .expect("finite angles");
            black_box(out[11])
        })
    });
    c.bench_function("kinematics/fk_loop_end_6dof_1024", |b| {
        b.iter(|| {
            for (q, o) in black_box(&batch_q)
                .chunks_exact(6)
                .zip(out.chunks_exact_mut(16))
            {
                end_link_kinematics(&model, &mut data, q, 6).expect("finite angles");
                write_rows(&data.poses[6], o);
            }
            black_box(out[11])
        })
    });
    c.bench_function("kinematics/k/fk_6dof", |b| {
        b.iter(|| {
            i = (i + 1) % qs.len();
            arm.set_joint_positions_unchecked(black_box(&qs[i]));
            // Every node's world transform, as modrob's FK gives every link's pose.
            let t = arm.update_transforms();
            black_box(t.last().map(|g| g.translation.vector.x))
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
    c.bench_function("kinematics/fk_end_link_jacobian_6dof", |b| {
        b.iter(|| {
            i = (i + 1) % qs.len();
            let j = end_link_jacobian_6(&model, &mut data, black_box(&qs[i]), 6)
                .expect("finite angles");
            black_box(j[(0, 0)])
        })
    });
    c.bench_function("kinematics/k/fk_jacobian_6dof", |b| {
        b.iter(|| {
            i = (i + 1) % qs.len();
            arm.set_joint_positions_unchecked(black_box(&qs[i]));
            // k::jacobian updates the transforms itself.
            let j = k::jacobian(&arm);
            black_box(j[(0, 0)])
        })
    });

    let targets: Vec<_> = qs
        .iter()
        .take(64)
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

/// The stacked IK (5.3, `solve_ik_many`) of the many-joint robots of
/// `modrob_aim::shapes`: the 18-DOF hexapod's six foot positions (six blocks of 3 × 3)
/// and the 60-DOF snake's end pose, targets from forward kinematics at seeded random
/// postures, solved from the zero posture without restarts.
fn many_joints(c: &mut Criterion) {
    let catalog = modrob_aim::Catalog::thesis();
    let hexapod = Model::new(&modrob_aim::shapes::legged(6, 3).unwrap(), &catalog, 0).unwrap();
    let snake = Model::new(&modrob_aim::shapes::snake(60).unwrap(), &catalog, 0).unwrap();
    let opts = IkOptions {
        restarts: 0,
        ..IkOptions::default()
    };
    for (name, model, ends, pose) in [
        (
            "kinematics/ik_many_hexapod_18dof",
            &hexapod,
            hexapod.end_links(),
            false,
        ),
        ("kinematics/ik_pose_snake_60dof", &snake, vec![60], true),
    ] {
        let mut data = Data::new(model);
        let half: Vec<(f64, f64)> = model
            .variable_ranges()
            .iter()
            .map(|&(lo, hi)| (0.5 * lo, 0.5 * hi))
            .collect();
        let cases: Vec<Vec<(usize, IkTarget)>> = samples(&half, 32, 3)
            .iter()
            .map(|q| {
                forward_kinematics(model, &mut data, q).expect("valid posture");
                ends.iter()
                    .map(|&e| {
                        let g = data.poses[e];
                        let t = if pose {
                            IkTarget::Pose(g)
                        } else {
                            IkTarget::Position(g.translation.vector)
                        };
                        (e, t)
                    })
                    .collect()
            })
            .collect();
        let zero = vec![0.0; model.dof()];
        let mut i = 0;
        c.bench_function(name, |b| {
            b.iter(|| {
                i = (i + 1) % cases.len();
                black_box(
                    solve_ik_many(model, &mut data, &cases[i], Some(&zero), &opts)
                        .expect("valid input")
                        .residual,
                )
            })
        });
    }
}

criterion_group!(benches, kinematics, many_joints);
criterion_main!(benches);
