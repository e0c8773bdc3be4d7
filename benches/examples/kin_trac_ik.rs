//! The TRAC-IK protocol on the 6-DOF modular arm (`fixtures/aims/arm-6r.aim`):
//! `N` (default 10,000) random reachable full poses — FK of joint values drawn
//! uniformly within the joint ranges ([−π, π] for the arm's R joints) — each solved
//! by modrob's NIK (5.3, (5.55)–(5.60)) from the mid-range posture, tolerance 1e-5
//! on `|x_d − x_k|` (position error and orientation error as a rotation vector,
//! stacked), with the default iteration cap and seeded restarts. Success is checked
//! independently: FK of the answer must match the target pose to the tolerance.
//!
//! Reports the success rate and the wall time per solve (median, mean, 90th and 99th
//! percentiles, worst), failures included, iterations (mean, and median and 90th
//! percentile per pose) and starts, and the share of
//! the wall time the thread was on a CPU (`cpu_fraction`; 1 on a quiet machine). Goal of
//! issue 5: ≥ 99.5 % success, median ≤ 20 µs.
//!
//! Run: `cargo run --release -p modrob-benches --example kin_trac_ik [-- N [ITERATIONS [RESTARTS [STALL [MAX_STEP]]]]]`
//! (iteration cap per start, restarts, stall window, longest joint step; default
//! [`IkOptions::default`]).
//! Prints one JSON object.

use modrob_benches::kin::{arm_6r, samples, thread_cpu_ns};
use modrob_kinematics::se3::rotation_log;
use modrob_kinematics::{forward_kinematics, solve_ik, Data, IkOptions, IkTarget};
use std::time::Instant;

fn percentile(sorted: &[f64], p: f64) -> f64 {
    let i = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

fn run() -> Result<(), String> {
    let n: usize = match std::env::args().nth(1) {
        Some(s) => s
            .parse()
            .map_err(|_| format!("N must be a number, not {s:?}"))?,
        None => 10_000,
    };
    let mut base = IkOptions::default();
    if let Some(x) = std::env::args().nth(2) {
        base.max_iterations = x
            .parse()
            .map_err(|_| format!("ITERATIONS must be a number, not {x:?}"))?;
    }
    if let Some(x) = std::env::args().nth(3) {
        base.restarts = x
            .parse()
            .map_err(|_| format!("RESTARTS must be a number, not {x:?}"))?;
    }
    if let Some(x) = std::env::args().nth(4) {
        base.stall_window = x
            .parse()
            .map_err(|_| format!("STALL must be a number, not {x:?}"))?;
    }
    if let Some(x) = std::env::args().nth(5) {
        base.max_step = x
            .parse()
            .map_err(|_| format!("MAX_STEP must be a number, not {x:?}"))?;
    }
    let (_, model) = arm_6r()?;
    let end = 6;
    let mut data = Data::new(&model);
    let ranges = model.variable_ranges();
    let mid: Vec<f64> = ranges.iter().map(|&(lo, hi)| 0.5 * (lo + hi)).collect();
    let tolerance = 1e-5;
    let goals: Vec<_> = samples(&ranges, n, 2026)
        .iter()
        .map(|q| forward_kinematics(&model, &mut data, q).map(|()| data.poses[end]))
        .collect::<Result<_, _>>()
        .map_err(|e| e.to_string())?;
    let mut times = Vec::with_capacity(n);
    let mut pose_iterations = Vec::with_capacity(n);
    let (wall0, cpu0) = (Instant::now(), thread_cpu_ns());
    let (mut ok, mut iterations, mut starts, mut disagree) = (0usize, 0usize, 0usize, 0usize);
    let mut first = 0usize;
    for (i, goal) in goals.iter().enumerate() {
        let opts = IkOptions {
            tolerance,
            seed: i as u64,
            ..base.clone()
        };
        let t = Instant::now();
        let s = solve_ik(
            &model,
            &mut data,
            end,
            &IkTarget::Pose(*goal),
            Some(&mid),
            &opts,
        )
        .map_err(|e| e.to_string())?;
        times.push(t.elapsed().as_secs_f64() * 1e6);
        iterations += s.iterations;
        pose_iterations.push(s.iterations);
        starts += s.starts;
        if s.converged && s.starts == 1 {
            first += 1;
        }
        if s.converged {
            // Independent check of the answer.
            forward_kinematics(&model, &mut data, &s.angles).map_err(|e| e.to_string())?;
            let g = data.poses[end];
            let dp = (goal.translation.vector - g.translation.vector).norm();
            let dr = rotation_log(&(goal.rotation * g.rotation.inverse())).norm();
            if (dp * dp + dr * dr).sqrt() < tolerance {
                ok += 1;
            } else {
                disagree += 1;
                if std::env::var_os("KIN_TRAC_IK_DEBUG").is_some() {
                    eprintln!("pose {i}: solver residual {:e}, recomputed {:e} ({dp:e}, {dr:e}), angles {:?}", s.residual, (dp * dp + dr * dr).sqrt(), s.angles);
                }
            }
        }
    }
    let wall = wall0.elapsed().as_secs_f64() * 1e9;
    let cpu_fraction = match (cpu0, thread_cpu_ns()) {
        (Some(a), Some(b)) => (b.saturating_sub(a) as f64 / wall).min(1.0),
        _ => f64::NAN,
    };
    let mut sorted = times.clone();
    sorted.sort_by(f64::total_cmp);
    let mean = times.iter().sum::<f64>() / n as f64;
    pose_iterations.sort_unstable();
    println!(
        "{{\"arm\": \"fixtures/aims/arm-6r.aim\", \"poses\": {n}, \"tolerance\": {tolerance:e}, \
         \"seed_posture\": \"mid-range\", \"max_iterations\": {}, \"restarts\": {}, \"stall_window\": {}, \"success\": {ok}, \"success_rate\": {:.4}, \
         \"converged_but_wrong\": {disagree}, \"solved_from_the_seed\": {first}, \
         \"time_us\": {{\"median\": {:.2}, \"mean\": {mean:.2}, \"p90\": {:.2}, \"p99\": {:.2}, \"max\": {:.1}}}, \
         \"mean_iterations\": {:.2}, \"median_iterations\": {}, \"p90_iterations\": {}, \"mean_starts\": {:.3}, \"cpu_fraction\": {cpu_fraction:.3}}}",
        base.max_iterations,
        base.restarts,
        base.stall_window,
        ok as f64 / n as f64,
        percentile(&sorted, 0.5),
        percentile(&sorted, 0.9),
        percentile(&sorted, 0.99),
        sorted[n - 1],
        iterations as f64 / n as f64,
        pose_iterations[n / 2],
        pose_iterations[n * 9 / 10],
        starts as f64 / n as f64,
    );
    Ok(())
}

fn main() {
    if let Err(e) = run() {
        eprintln!("kin_trac_ik: {e}");
        std::process::exit(1);
    }
}
