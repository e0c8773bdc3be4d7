//! Benchmarks of the 3-D force-closure test (`modrob_grasp::spatial`).
//!
//! `cargo bench --bench fc3d` runs the criterion benches on random 4-contact grasps
//! with m = 100 (dense simplex, clarabel LP, exact cones). With
//! `FC3D_SIDE_BY_SIDE=FILE` it instead times modrob on 1,000 random grasps and writes
//! them, with modrob's z_max, verdicts and per-call times, to FILE for
//! `benches/reference/fc3d_scipy.py`, which solves the same LPs with
//! `scipy.optimize.linprog(method="highs")` (see `benches/reference/fc3d_scipy.sh`).
//! With `FC3D_PROFILE=dense|exact` it runs each of the same 1,000 grasps once through
//! one test and exits: a fixed workload for
//! `valgrind --tool=callgrind`, whose instruction counts do not depend on the load.

use criterion::Criterion;
use modrob_grasp::spatial::{
    Contact, ContactModel, ForceClosureTest, Grasp, LpSolver, Options, WrenchScaling,
};
use nalgebra::Vector3;
use std::fmt::Write as _;
use std::hint::black_box;
use std::time::Instant;

/// xorshift64*: a small deterministic generator, so every run sees the same grasps.
struct Rng(u64);

impl Rng {
    fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
}

/// A random contact: position in [−1, 1]³, normal pointing roughly at the origin,
/// frame spun about the normal by a random angle.
fn random_contact(rng: &mut Rng) -> Contact {
    loop {
        let p = Vector3::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        );
        let noise = Vector3::new(
            rng.uniform(-0.9, 0.9),
            rng.uniform(-0.9, 0.9),
            rng.uniform(-0.9, 0.9),
        );
        let n = -p + noise;
        if n.norm() < 1e-3 {
            continue;
        }
        return Contact::from_normal(p, n.normalize())
            .spun(rng.uniform(0.0, std::f64::consts::TAU));
    }
}

fn random_grasp(rng: &mut Rng, contacts: usize, sides: usize) -> Grasp {
    let mu = rng.uniform(0.1, 1.0);
    let cs = (0..contacts).map(|_| random_contact(rng)).collect();
    Grasp::new(mu, sides, ContactModel::PointWithFriction, cs).expect("valid random grasp")
}

fn dense() -> Options {
    Options {
        scaling: WrenchScaling::Unit,
        solver: LpSolver::Dense,
    }
}

fn benches(c: &mut Criterion) {
    let mut rng = Rng(0x5EED_F0C3_D000_0001);
    let grasps: Vec<Grasp> = (0..64).map(|_| random_grasp(&mut rng, 4, 100)).collect();
    let mut test = ForceClosureTest::new();
    let mut group = c.benchmark_group("fc3d");
    let mut k = 0;
    group.bench_function("dense_4x100", |b| {
        b.iter(|| {
            k = (k + 1) % grasps.len();
            black_box(
                test.test(black_box(&grasps[k]), dense())
                    .unwrap()
                    .force_closure,
            )
        })
    });
    group.bench_function("clarabel_lp_4x100", |b| {
        let options = Options {
            solver: LpSolver::Clarabel,
            ..dense()
        };
        b.iter(|| {
            k = (k + 1) % grasps.len();
            black_box(
                test.test(black_box(&grasps[k]), options)
                    .unwrap()
                    .force_closure,
            )
        })
    });
    group.bench_function("exact_cones_4", |b| {
        b.iter(|| {
            k = (k + 1) % grasps.len();
            black_box(
                test.test_exact(black_box(&grasps[k]), WrenchScaling::Raw)
                    .unwrap()
                    .force_closure,
            )
        })
    });
    group.finish();
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Times modrob on 1,000 random 4 × 100 grasps and writes them for the scipy script.
fn side_by_side(path: &str) {
    let mut rng = Rng(0xF00D_0000_0000_1000);
    let grasps: Vec<Grasp> = (0..1000).map(|_| random_grasp(&mut rng, 4, 100)).collect();
    let mut test = ForceClosureTest::new();
    let mut json = String::from("{\"wrenches\": \"unit\", \"grasps\": [\n");
    let (mut dense_times, mut dense_fastest) = (Vec::new(), Vec::new());
    let (mut exact_times, mut exact_fastest) = (Vec::new(), Vec::new());
    for (i, g) in grasps.iter().enumerate() {
        // Per grasp: median and minimum of 21 calls of the whole test (wrenches, P,
        // LP); the minimum is the figure least disturbed by other load on the machine.
        let mut times = Vec::with_capacity(21);
        let mut report = None;
        for _ in 0..21 {
            let start = Instant::now();
            let r = test.test(black_box(g), dense()).expect("test");
            times.push(start.elapsed().as_secs_f64());
            report = Some(r);
        }
        let report = report.expect("ran");
        let fastest = times.iter().copied().fold(f64::INFINITY, f64::min);
        let t = median(&mut times);
        dense_times.push(t);
        dense_fastest.push(fastest);
        // Exact cones: median and minimum of 5 calls.
        let mut times = Vec::with_capacity(5);
        let mut exact = None;
        for _ in 0..5 {
            let start = Instant::now();
            let r = test
                .test_exact(black_box(g), WrenchScaling::Raw)
                .expect("exact");
            times.push(start.elapsed().as_secs_f64());
            exact = Some(r);
        }
        let exact = exact.expect("ran");
        exact_fastest.push(times.iter().copied().fold(f64::INFINITY, f64::min));
        exact_times.push(median(&mut times));
        let z = report
            .z_max
            .map_or("null".to_string(), |z| format!("{z:.12e}"));
        let contacts: Vec<String> = g
            .contacts()
            .iter()
            .map(|c| {
                let rows: Vec<String> = (0..3)
                    .map(|r| {
                        format!(
                            "[{:.17e}, {:.17e}, {:.17e}]",
                            c.frame[(r, 0)],
                            c.frame[(r, 1)],
                            c.frame[(r, 2)]
                        )
                    })
                    .collect();
                format!(
                    "{{\"position\": [{:.17e}, {:.17e}, {:.17e}], \"frame\": [{}]}}",
                    c.position.x,
                    c.position.y,
                    c.position.z,
                    rows.join(", ")
                )
            })
            .collect();
        let _ = writeln!(
            json,
            "{}{{\"mu\": {:.17e}, \"sides\": {}, \"contacts\": [{}], \"modrob\": {{\"z_max\": {z}, \"force_closure\": {}, \"exact_force_closure\": {}, \"seconds\": {t:.9e}, \"fastest_seconds\": {fastest:.9e}}}}}",
            if i == 0 { "" } else { "," },
            g.mu(),
            g.sides(),
            contacts.join(", "),
            report.force_closure,
            exact.force_closure,
        );
    }
    json.push_str("]}\n");
    std::fs::write(path, json).expect("write side-by-side file");
    let fc = grasps
        .iter()
        .filter(|g| {
            test.test(g, dense())
                .map(|r| r.force_closure)
                .unwrap_or(false)
        })
        .count();
    println!(
        "modrob: 1000 grasps (4 contacts, m = 100, unit wrenches), {fc} force closure\n\
         modrob dense simplex, whole test (21 calls per grasp): median over grasps of the \
         per-grasp median {:.2} us, of the per-grasp minimum {:.2} us\n\
         modrob exact cones, dedicated SOCP interior point (5 calls per grasp): median over grasps of the \
         per-grasp median {:.1} us, of the per-grasp minimum {:.1} us",
        median(&mut dense_times) * 1e6,
        median(&mut dense_fastest) * 1e6,
        median(&mut exact_times) * 1e6,
        median(&mut exact_fastest) * 1e6,
    );
}

/// One pass over the side-by-side grasps through one test, for callgrind.
fn profile(which: &str) {
    let mut rng = Rng(0xF00D_0000_0000_1000);
    let grasps: Vec<Grasp> = (0..1000).map(|_| random_grasp(&mut rng, 4, 100)).collect();
    let mut test = ForceClosureTest::new();
    let (mut fc, mut sum) = (0, 0.0);
    for g in &grasps {
        let r = match which {
            "dense" => test.test(black_box(g), dense()),
            "exact" => test.test_exact(black_box(g), WrenchScaling::Raw),
            other => panic!("FC3D_PROFILE must be dense or exact, not {other}"),
        }
        .expect("test");
        fc += usize::from(r.force_closure);
        sum += r.z_max.unwrap_or(0.0);
    }
    println!("FC3D_PROFILE={which}: {fc} of 1000 force closure, sum of z_max {sum:.12}");
}

fn main() {
    if let Ok(which) = std::env::var("FC3D_PROFILE") {
        profile(&which);
        return;
    }
    if let Ok(path) = std::env::var("FC3D_SIDE_BY_SIDE") {
        side_by_side(&path);
        return;
    }
    let mut c = Criterion::default().configure_from_args();
    benches(&mut c);
    c.final_summary();
}
