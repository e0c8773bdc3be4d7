//! The orbit engine on the thesis prism: every orbit representative of every pattern
//! `f: PORT(L) → {0, R, P, H, C}` (5^10 = 9,765,625 patterns, 1,224,375 orbits), on one
//! core; and the small contents of Example 4.3.
//!
//! Run: `cargo bench -p modrob-benches --bench orbits`.

#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{criterion_group, criterion_main, Criterion};
use modrob_aim::Catalog;
use modrob_groups::{for_each_representative, Content, PatternInventory};
use std::hint::black_box;

fn orbits(c: &mut Criterion) {
    let catalog = Catalog::thesis();
    let group = catalog
        .link("L")
        .expect("built-in")
        .rotation_group()
        .port_group()
        .clone();
    let mut g = c.benchmark_group("orbit_engine");
    g.sample_size(10);
    g.bench_function("prism_all_patterns_5_colours", |b| {
        b.iter(|| {
            let mut checksum = 0u64;
            let n = for_each_representative(&group, &Content::Any { colours: 5 }, |f| {
                checksum = checksum.wrapping_add(f[9] as u64);
            })
            .expect("valid");
            assert_eq!(n, 1_224_375);
            black_box(checksum)
        })
    });
    g.bench_function("prism_content_6_3_1", |b| {
        b.iter(|| {
            let n = for_each_representative(&group, &Content::Exact(vec![3, 1, 6]), |f| {
                black_box(f);
            })
            .expect("valid");
            assert_eq!(n, 106);
        })
    });
    g.bench_function("prism_inventory_5_colours", |b| {
        b.iter(|| black_box(PatternInventory::new(&group.cycle_index(), 5).total()))
    });
    g.finish();
}

criterion_group!(benches, orbits);
criterion_main!(benches);
