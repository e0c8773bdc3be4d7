//! Inverse dynamics (`modrob_kinematics::dynamics`): the recursive Newton–Euler
//! algorithm τ(q, q̇, q̈), the generalized gravity g(q) and the joint-space inertia
//! matrix M(q) by the composite-rigid-body algorithm, on the 6-DOF arm of the
//! kinematics benches over the catalog with masses (`arm-6r.aim`,
//! `thesis-masses.toml`) and on the 6-DOF IMPROV assembly
//! (`fixtures/modules/assemblies/improv-6dof.json`), over 256 seeded states cycled.
//! Pinocchio's figures for the same robots come from
//! `benches/reference/dyn_pinocchio.sh` (side by side in `docs/benchmarks.md`).
//!
//! Run: `cargo bench -p modrob-benches --bench dynamics`.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use modrob_benches::kin::{arm_6r_dynamics, improv_6dof_dynamics, samples};
use modrob_kinematics::dynamics::{crba, generalized_gravity, rnea, DynamicsData, DynamicsModel};
use nalgebra::Vector3;
use std::hint::black_box;

fn bench_robot(c: &mut Criterion, name: &str, model: &DynamicsModel) {
    let n = model.dof();
    let pi = std::f64::consts::PI;
    let qs = samples(&vec![(-pi, pi); n], 256, 3);
    let qds = samples(&vec![(-2.0, 2.0); n], 256, 5);
    let qdds = samples(&vec![(-3.0, 3.0); n], 256, 9);
    let g = Vector3::new(0.0, 0.0, -9.81);
    let mut data = DynamicsData::new(model);
    let mut i = 0usize;
    c.bench_function(&format!("dynamics/rnea_{name}"), |b| {
        b.iter(|| {
            i = (i + 1) % 256;
            let t = rnea(model, &mut data, black_box(&qs[i]), &qds[i], &qdds[i], &g);
            black_box(t.map(|t| t[0]).unwrap_or(0.0))
        })
    });
    c.bench_function(&format!("dynamics/gravity_{name}"), |b| {
        b.iter(|| {
            i = (i + 1) % 256;
            let t = generalized_gravity(model, &mut data, black_box(&qs[i]), &g);
            black_box(t.map(|t| t[0]).unwrap_or(0.0))
        })
    });
    c.bench_function(&format!("dynamics/crba_{name}"), |b| {
        b.iter(|| {
            i = (i + 1) % 256;
            let m = crba(model, &mut data, black_box(&qs[i]));
            black_box(m.map(|m| m[(0, 0)]).unwrap_or(0.0))
        })
    });
}

fn dynamics(c: &mut Criterion) {
    let (_, arm) = arm_6r_dynamics().expect("the arm with masses");
    bench_robot(c, "arm_6dof", &arm);
    let improv = improv_6dof_dynamics().expect("the IMPROV assembly");
    bench_robot(c, "improv_6dof", &improv);
}

criterion_group!(benches, dynamics);
criterion_main!(benches);
