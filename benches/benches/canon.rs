//! Canonical forms of tree AIMs (Defs. 4.10, 4.12; `Canonizer::canonical_form`, which
//! validates the AIM, computes the codes and builds the canonical AIM): random
//! 10-, 50- and 200-link trees of thesis prisms and cubes with R, H and C joints, and
//! serial chains of prisms end to end (the deepest trees, and bicentral when the
//! number of links is even). Goal (issue 3): linear growth, under 20 µs for 50 links.
//!
//! Run: `cargo bench -p modrob-benches --bench canon`.

#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use modrob_aim::canon::Canonizer;
use modrob_aim::{Aim, Catalog, End};
use std::hint::black_box;

/// SplitMix64, so the trees are the same on every run.
struct Rng(u64);

impl Rng {
    fn below(&mut self, n: usize) -> usize {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) % n as u64) as usize
    }
}

/// A random tree: link `i > 0` hangs from a random earlier link with a free port.
fn random_tree(m: usize, seed: u64) -> Aim {
    let mut rng = Rng(seed);
    let links: Vec<String> = (0..m)
        .map(|_| if rng.below(3) == 0 { "B" } else { "L" }.to_string())
        .collect();
    let mut free: Vec<Vec<usize>> = links
        .iter()
        .map(|t| (0..if t == "L" { 10 } else { 6 }).collect())
        .collect();
    let (mut joints, mut ends) = (Vec::new(), Vec::new());
    for child in 1..m {
        let open: Vec<usize> = (0..child).filter(|&p| !free[p].is_empty()).collect();
        let parent = open[rng.below(open.len())];
        let mut take = |link: usize, rng: &mut Rng| {
            let i = rng.below(free[link].len());
            End::new(link, free[link].swap_remove(i))
        };
        let a = take(parent, &mut rng);
        let b = take(child, &mut rng);
        joints.push(["R", "H", "C"][rng.below(3)].to_string());
        ends.push([a, b]);
    }
    Aim::new(links, joints, ends).expect("a random tree is well formed")
}

/// A serial chain of prisms joined end face to end face.
fn chain(m: usize) -> Aim {
    let ends = (1..m)
        .map(|i| [End::new(i - 1, 8), End::new(i, 9)])
        .collect();
    Aim::new(vec!["L"; m], vec!["R"; m - 1], ends).expect("well formed")
}

fn canon(c: &mut Criterion) {
    let catalog = Catalog::thesis();
    let canonizer = Canonizer::new(&catalog);
    let mut g = c.benchmark_group("canonical_form");
    for m in [10usize, 50, 200] {
        let trees: Vec<Aim> = (0..8).map(|s| random_tree(m, s)).collect();
        for t in &trees {
            t.validate(&catalog).expect("valid");
        }
        g.throughput(Throughput::Elements(m as u64));
        g.bench_with_input(BenchmarkId::new("random_tree", m), &trees, |b, trees| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % trees.len();
                black_box(canonizer.canonical_form(&trees[i]).expect("valid"))
            })
        });
        let ch = chain(m);
        g.bench_with_input(BenchmarkId::new("prism_chain", m), &ch, |b, ch| {
            b.iter(|| black_box(canonizer.canonical_form(ch).expect("valid")))
        });
    }
    g.finish();
}

criterion_group!(benches, canon);
criterion_main!(benches);
