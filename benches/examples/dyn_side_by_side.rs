//! Timed inverse dynamics of the 6-DOF arm over the catalog with masses and of the
//! 6-DOF IMPROV assembly, for the side-by-side run against Pinocchio
//! (`benches/reference/dyn_pinocchio.sh`, which calls this in the same script run).
//!
//! Measured per call, over 256 seeded states cycled: [`rnea`] (τ for q, q̇, q̈ and
//! gravity), [`generalized_gravity`] and [`crba`] (both triangles of M). Each figure
//! is the median over `ROUNDS` rounds of the mean of `CALLS` calls; `cpu_fraction` is
//! the share of the timing's wall time the thread was on a CPU.
//!
//! Run: `cargo run --release -p modrob-benches --example dyn_side_by_side [-- CALLS]`.
//! Prints one JSON object.

use modrob_benches::kin::{arm_6r_dynamics, improv_6dof_dynamics, samples, thread_cpu_ns};
use modrob_kinematics::dynamics::{crba, generalized_gravity, rnea, DynamicsData, DynamicsModel};
use nalgebra::Vector3;
use std::hint::black_box;
use std::time::Instant;

const ROUNDS: usize = 7;

/// Median over rounds of the mean time per call (ns) of `f(i)`.
fn time(calls: usize, f: impl FnMut(usize)) -> f64 {
    modrob_benches::kin::median_ns(ROUNDS, calls, f)
}

/// `{"rnea": ns, "gravity": ns, "crba": ns}` of one robot.
fn robot(model: &DynamicsModel, calls: usize) -> String {
    let n = model.dof();
    let pi = std::f64::consts::PI;
    let qs = samples(&vec![(-pi, pi); n], 256, 3);
    let qds = samples(&vec![(-2.0, 2.0); n], 256, 5);
    let qdds = samples(&vec![(-3.0, 3.0); n], 256, 9);
    let g = Vector3::new(0.0, 0.0, -9.81);
    let mut data = DynamicsData::new(model);
    let tau = time(calls, |i| {
        let k = i & 255;
        let t = rnea(model, &mut data, black_box(&qs[k]), &qds[k], &qdds[k], &g);
        black_box(t.map(|t| t[0]).unwrap_or(0.0));
    });
    let grav = time(calls, |i| {
        let t = generalized_gravity(model, &mut data, black_box(&qs[i & 255]), &g);
        black_box(t.map(|t| t[0]).unwrap_or(0.0));
    });
    let m = time(calls, |i| {
        let m = crba(model, &mut data, black_box(&qs[i & 255]));
        black_box(m.map(|m| m[(0, 0)]).unwrap_or(0.0));
    });
    format!("{{\"dof\": {n}, \"rnea\": {tau:.1}, \"gravity\": {grav:.1}, \"crba\": {m:.1}}}")
}

fn run() -> Result<(), String> {
    let calls: usize = match std::env::args().nth(1) {
        Some(s) => s
            .parse()
            .map_err(|_| format!("CALLS must be a number, not {s:?}"))?,
        None => 200_000,
    };
    let (_, arm) = arm_6r_dynamics()?;
    let improv = improv_6dof_dynamics()?;
    let (wall0, cpu0) = (Instant::now(), thread_cpu_ns());
    let a = robot(&arm, calls);
    let b = robot(&improv, calls);
    let wall = wall0.elapsed().as_secs_f64() * 1e9;
    let cpu_fraction = match (cpu0, thread_cpu_ns()) {
        (Some(x), Some(y)) => (y.saturating_sub(x) as f64 / wall).min(1.0),
        _ => f64::NAN,
    };
    println!(
        "{{\"cpu_fraction\": {cpu_fraction:.3}, \"calls\": {calls}, \"rounds\": {ROUNDS}, \"modrob_ns\": {{\"arm\": {a}, \"improv\": {b}}}}}"
    );
    Ok(())
}

fn main() {
    if let Err(e) = run() {
        eprintln!("dyn_side_by_side: {e}");
        std::process::exit(1);
    }
}
