//! Collision checks (`modrob_kinematics::collision`): forward kinematics and the
//! self-collision check of every checked pair (its signed distance, the colliding
//! pairs) of the 6-DOF arm (`arm-6r.aim`: 13 bodies, 60 pairs) and of the 6-DOF
//! IMPROV assembly (`fixtures/modules/assemblies/improv-6dof.json`, meshes as convex
//! hulls), over 256 seeded postures cycled. Pinocchio + coal's verdicts on the same
//! robots are checked by `tests/coal_collisions.rs` (`benches/reference/collide_coal.sh`).
//!
//! Run: `cargo bench -p modrob-benches --bench collision`.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use modrob_benches::kin::{arm_6r, samples, ARM_6R};
use modrob_kinematics::collision::{check, CollisionData, CollisionModel};
use modrob_kinematics::{forward_kinematics, Data};
use std::hint::black_box;

fn collision(c: &mut Criterion) {
    let pi = std::f64::consts::PI;
    let (catalog, model) = arm_6r().expect("the arm");
    let aim = modrob_aim::Aim::parse(ARM_6R).expect("arm-6r.aim");
    let cm = CollisionModel::from_aim(&aim, &catalog, &model).expect("its collision model");
    let qs = samples(&vec![(-pi, pi); model.dof()], 256, 3);
    let (mut data, mut cd) = (Data::new(&model), CollisionData::new(&cm));
    let mut i = 0usize;
    c.bench_function("collision/self_arm_6dof", |b| {
        b.iter(|| {
            i = (i + 1) % 256;
            forward_kinematics(&model, &mut data, black_box(&qs[i])).expect("fk");
            let r = check(&cm, &mut cd, &data.poses).expect("check");
            black_box(r.min_distance)
        })
    });
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let db = modrob_aim::ModuleDb::from_file(&root.join("fixtures/modules/IMPROV/modules.json"))
        .expect("IMPROV");
    let text = std::fs::read_to_string(root.join("fixtures/modules/assemblies/improv-6dof.json"))
        .expect("improv-6dof.json");
    let assembly = modrob_aim::cobra::Assembly::from_json_str(&text, "improv-6dof.json", &db)
        .expect("the assembly");
    let model = modrob_kinematics::assembly::AssemblyModel::new(&db, &assembly).expect("its model");
    let cm = CollisionModel::from_assembly(&db, &model).expect("its collision model");
    let qs = samples(&vec![(-pi, pi); model.dof()], 256, 3);
    let (mut data, mut cd) = (Data::new(&model), CollisionData::new(&cm));
    c.bench_function("collision/self_improv_6dof", |b| {
        b.iter(|| {
            i = (i + 1) % 256;
            model
                .forward_data(&mut data, black_box(&qs[i]))
                .expect("fk");
            let r = check(&cm, &mut cd, &data.poses).expect("check");
            black_box(r.min_distance)
        })
    });
}

criterion_group!(benches, collision);
criterion_main!(benches);
