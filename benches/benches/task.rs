//! Task-optimal configuration benchmarks (thesis Chapter 6): the exhaustive ACEF
//! over all 4802 distinct 5-DOF configurations of Table 4.3 (different-ends) at the
//! 6 task points of Table 6.2 with the default workspace check (decided, best IK
//! branch) and with the thesis' (capped NIK, first branch), Example 6.6
//! exhaustive, and one run of the thesis' GA with Example 6.6's settings.
//!
//! Run: `cargo bench -p modrob-benches --bench task`.

#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{criterion_group, criterion_main, Criterion};
use modrob_aim::Catalog;
use modrob_task::acef::{Acef, WorkspaceCheck};
use modrob_task::preference::Preference;
use modrob_task::search::{Exhaustive, Ga, GaParams, Search};
use modrob_task::space::{Problem, Structure};
use modrob_task::task::{Criterion as Tec, TaskSpec};
use std::hint::black_box;

fn problem<'c>(
    catalog: &'c Catalog,
    dof: usize,
    rules: &[&str],
    check: WorkspaceCheck,
) -> Problem<'c> {
    let map = Preference::builtin(rules).expect("built-in rules");
    let acef = Acef::new(
        catalog,
        TaskSpec::table_6_2(),
        Tec::Manipulability,
        map,
        check,
    )
    .expect("valid ACEF");
    Problem::new(acef, &Structure::serial_r(dof)).expect("valid structure")
}

fn task(c: &mut Criterion) {
    let catalog = Catalog::thesis();
    let mut g = c.benchmark_group("task_optimal");
    g.sample_size(10);
    for (name, check) in [
        (
            "exhaustive_acef_4802_5dof_table_6_2_thesis_cap_first",
            WorkspaceCheck::thesis(),
        ),
        (
            "exhaustive_acef_4802_5dof_table_6_2_decided_best",
            WorkspaceCheck::default(),
        ),
    ] {
        let table_4_3 = problem(&catalog, 5, &["different-ends"], check);
        assert_eq!(table_4_3.configurations().len(), 4802);
        g.bench_function(name, |b| {
            b.iter(|| black_box(Exhaustive.run(&table_4_3).expect("runs").evaluations))
        });
    }
    let example = problem(
        &catalog,
        3,
        &["different-ends", "no-collinear"],
        WorkspaceCheck::default(),
    );
    g.bench_function("exhaustive_example_6_6", |b| {
        b.iter(|| black_box(Exhaustive.run(&example).expect("runs").best))
    });
    g.bench_function("ga_example_6_6_seed_1", |b| {
        b.iter(|| {
            black_box(
                Ga(GaParams::example_6_6(1))
                    .run(&example)
                    .expect("runs")
                    .best,
            )
        })
    });
    g.finish();
}

criterion_group!(benches, task);
criterion_main!(benches);
