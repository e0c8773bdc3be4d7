//! Counts free trees of `n` vertices with modrob's WROM generator and prints the best
//! of three timings, for the side-by-side run against nauty's `gentreeg`
//! (`benches/reference/trees.sh`).
//!
//! Run: `cargo run --release -p modrob-benches --example free_trees -- N [RUNS]`
//! (RUNS defaults to 3; the side-by-side script uses 1 under callgrind).

use modrob_aim::trees::FreeTrees;
use std::time::Instant;

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(18);
    let runs: usize = std::env::args()
        .nth(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(3);
    let mut best = f64::INFINITY;
    let mut count = 0;
    for _ in 0..runs {
        let t = Instant::now();
        let mut trees = FreeTrees::new(n);
        count = 0;
        while trees.next_ref().is_some() {
            count += 1;
        }
        best = best.min(t.elapsed().as_secs_f64());
    }
    println!("modrob n={n} trees={count} best_seconds={best:.4}");
}
