//! Sharded exhaustive search benchmarks (`modrob-dist`, issue 17): the exhaustive
//! ACEF over the 4802 distinct 5-DOF configurations of Table 4.3
//! (`fixtures/tasks/table-4.3-5dof.toml`: different-ends, Table 6.2's points, the
//! thesis' capped NIK and first branch) on one timely worker and on two, with the
//! top 10 and a 16-bin histogram of Ψ reduced in the dataflow; and the one-process
//! search (rayon) beside them. The two-worker run is worth reading only on a machine
//! with two idle cores.
//!
//! Run: `cargo bench -p modrob-benches --bench dist`.

#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{criterion_group, criterion_main, Criterion};
use modrob_aim::Catalog;
use modrob_dist::{exhaustive, Cluster, Plan};
use modrob_task::search::summary::SummaryShape;
use modrob_task::search::{Exhaustive, Quiet, Search};
use modrob_task::space::Problem;
use modrob_task::spec::TaskFile;
use std::hint::black_box;
use std::sync::Arc;

fn dist(c: &mut Criterion) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../fixtures/tasks/table-4.3-5dof.toml"
    );
    let file: &'static TaskFile = Box::leak(Box::new(
        TaskFile::from_file(std::path::Path::new(path)).expect("the 5-DOF task file"),
    ));
    let catalog: &'static Catalog = Box::leak(Box::new(Catalog::thesis()));
    let make = move || Problem::new(file.acef(catalog)?, &file.structure);
    let problem = make().expect("valid problem");
    assert_eq!(problem.configurations().len(), 4802);
    let shape = SummaryShape { top: 10, bins: 16 };
    let plan = Plan {
        range: 64,
        resume: None,
    };
    let mut g = c.benchmark_group("dist");
    g.sample_size(10);
    for workers in [1, 2] {
        g.bench_function(format!("exhaustive_4802_5dof_{workers}_workers"), |b| {
            b.iter(|| {
                let got = exhaustive(
                    &Cluster::local(workers),
                    make,
                    "bench",
                    shape,
                    &plan,
                    Arc::new(Quiet),
                )
                .expect("runs")
                .expect("process 0");
                black_box(got.outcome.evaluations)
            })
        });
    }
    g.bench_function("exhaustive_4802_5dof_one_process_rayon", |b| {
        b.iter(|| black_box(Exhaustive.run(&problem).expect("runs").evaluations))
    });
    g.finish();
}

criterion_group!(benches, dist);
criterion_main!(benches);
