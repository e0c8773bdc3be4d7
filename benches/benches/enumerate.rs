//! RobotEnumerate benchmarks: Table 4.3 at n = 10 streamed (2·7⁹ = 80,707,214
//! configurations), a symmetric free-flying star of 5 prisms, and free-tree generation.
//!
//! Run: `cargo bench -p modrob-benches --bench enumerate`.

#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{criterion_group, criterion_main, Criterion};
use modrob_aim::enumerate::{Enumeration, Inventory, Topology};
use modrob_aim::rules::{builtin_rule, PatternRule};
use modrob_aim::trees::{FreeTrees, RootedTrees};
use modrob_aim::Catalog;
use std::hint::black_box;

fn inventory(links: usize, joints: usize, base: Option<&str>) -> Inventory {
    Inventory {
        links: vec!["L".to_string(); links],
        joints: vec!["R".to_string(); joints],
        base: base.map(str::to_string),
        base_port: None,
    }
}

fn enumerate(c: &mut Criterion) {
    let catalog = Catalog::thesis();
    let rules: Vec<Box<dyn PatternRule>> = vec![builtin_rule("different-ends").expect("built in")];
    let mut g = c.benchmark_group("robot_enumerate");
    g.sample_size(10);
    let table = Enumeration::new(
        &catalog,
        &inventory(10, 10, Some("FB")),
        &Topology::Serial,
        &rules,
        false,
    )
    .expect("valid");
    g.bench_function("table_4_3_n10_stream_tuples", |b| {
        b.iter(|| {
            let n = table.for_each_tuple(|_, t| {
                black_box(t);
            });
            assert_eq!(n, 2 * 7u64.pow(9));
        })
    });
    g.bench_function("table_4_3_n10_stream_tuples_rayon", |b| {
        b.iter(|| {
            let n = table.par_for_each_tuple(|_, t| {
                black_box(t);
            });
            assert_eq!(n, 2 * 7u64.pow(9));
        })
    });
    g.bench_function("table_4_3_n10_count", |b| {
        b.iter(|| black_box(table.count().distinct))
    });
    let star = Enumeration::new(
        &catalog,
        &inventory(5, 4, None),
        &Topology::Star,
        &[],
        false,
    )
    .expect("valid");
    g.bench_function("star_5_prisms_list_aims", |b| {
        b.iter(|| black_box(star.aims().count()))
    });
    g.bench_function("star_5_prisms_setup", |b| {
        b.iter(|| {
            black_box(
                Enumeration::new(
                    &catalog,
                    &inventory(5, 4, None),
                    &Topology::Star,
                    &[],
                    false,
                )
                .expect("valid")
                .specialised_tree_count(),
            )
        })
    });
    g.bench_function("free_trees_n18", |b| {
        b.iter(|| assert_eq!(FreeTrees::new(18).count(), 123_867))
    });
    g.bench_function("rooted_trees_n16", |b| {
        b.iter(|| assert_eq!(RootedTrees::new(16).count(), 235_381))
    });
    g.finish();
}

criterion_group!(benches, enumerate);
criterion_main!(benches);
