//! Planar force closure (thesis 7.4): the qualitative n-finger test (7.31) for
//! n = 3 … 8 on the ellipse of Example 7.11, FCGRASPID on the same grasps, and the
//! contact-mode grid of C_3 for the disk of Example 7.14 at 180³ grasps (rayon,
//! all cores; goal: under 2 s on 2 cores).
//!
//! Run: `cargo bench -p modrob-benches --bench fc2d`.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use modrob_grasp::planar::{fc_grasp_id, Disk, Ellipse, GraspMap, ModeGrid3};
use std::hint::black_box;

/// A fixed, well-spread family of grasps: finger k of grasp g at a golden-ratio step.
fn grasps(n: usize, count: usize) -> Vec<Vec<f64>> {
    let phi = 0.618_033_988_749_895_f64;
    (0..count)
        .map(|g| {
            (0..n)
                .map(|k| {
                    (((g * n + k) as f64 * phi).fract() * std::f64::consts::TAU + 1e-3 * k as f64)
                        % std::f64::consts::TAU
                })
                .collect()
        })
        .collect()
}

fn n_finger(c: &mut Criterion) {
    let e = Ellipse::new(4.0, 2.5).expect("valid");
    let mut g = c.benchmark_group("planar_force_closure");
    for n in 3..=8 {
        let qs = grasps(n, 64);
        let maps: Vec<GraspMap> = qs
            .iter()
            .map(|q| GraspMap::new(&e, q, 0.3).expect("distinct contacts"))
            .collect();
        g.bench_with_input(
            BenchmarkId::new("force_closure_7_31_x64", n),
            &maps,
            |b, maps| b.iter(|| maps.iter().filter(|w| black_box(w).force_closure()).count()),
        );
        g.bench_with_input(BenchmarkId::new("fcgraspid_x64", n), &qs, |b, qs| {
            b.iter(|| {
                qs.iter()
                    .map(|q| fc_grasp_id(&e, black_box(q), 0.3).expect("valid").len())
                    .sum::<usize>()
            })
        });
    }
    g.finish();
}

fn c3_grid(c: &mut Criterion) {
    let d = Disk::new(1.0).expect("valid");
    let mut g = c.benchmark_group("planar_c3_grid");
    g.sample_size(10);
    g.bench_function("disk_mu0.3_180^3", |b| {
        b.iter(|| black_box(ModeGrid3::compute(&d, 0.3, 180).expect("valid")).shares())
    });
    g.finish();
}

criterion_group!(benches, n_finger, c3_grid);
criterion_main!(benches);
