//! One timed run of the orbit engine on the thesis prism with five attachment states
//! `{0, R, P, H, C}`, for side-by-side comparisons with reference tools
//! (`benches/reference/orbits.sh`). Prints the orbit count and the best of `N` runs.
//!
//! Run: `cargo run --release -p modrob-benches --example orbits_all [-- N]`.

use modrob_aim::Catalog;
use modrob_groups::{for_each_representative, Content};
use std::time::Instant;

fn main() {
    let runs: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    let catalog = Catalog::thesis();
    let Ok(link) = catalog.link("L") else {
        eprintln!("the built-in catalog has no link L");
        std::process::exit(1);
    };
    let group = link.rotation_group().port_group();
    let mut best = f64::INFINITY;
    let mut count = 0;
    for _ in 0..runs.max(1) {
        let t = Instant::now();
        let mut sum = 0u64;
        count = match for_each_representative(group, &Content::Any { colours: 5 }, |f| {
            sum = sum.wrapping_add(f.iter().map(|&c| c as u64).sum::<u64>());
        }) {
            Ok(n) => n,
            Err(e) => {
                eprintln!("{e}");
                std::process::exit(1);
            }
        };
        best = best.min(t.elapsed().as_secs_f64());
        std::hint::black_box(sum);
    }
    println!("modrob orbits={count} best_seconds={best:.4}");
}
