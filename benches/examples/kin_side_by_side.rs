//! Timed forward kinematics and FK + Jacobian of the 6-DOF modular arm
//! (`fixtures/aims/arm-6r.aim`) in modrob and in the `k` crate, for the side-by-side
//! run against Pinocchio (`benches/reference/kin_pinocchio.sh`), which calls this in
//! the same script run.
//!
//! Measured per call, over the same 256 seeded postures cycled: modrob's
//! [`forward_kinematics`] (every link's pose and every joint's base-frame twist,
//! (5.25)), [`spatial_jacobian`] (FK + (5.26)), [`end_link_jacobian_6`] (FK + `J^E` of
//! (5.69)); `k`'s `update_transforms` and `k::jacobian` (which is `J^E`) on the URDF
//! modrob exports. Before timing, both libraries' end-link poses and Jacobians are
//! compared. Each figure is the median over `ROUNDS` rounds of the mean of `CALLS`
//! calls. `cpu_fraction` is the share of the timing's wall time the thread was on a
//! CPU (1 on a quiet machine); the script also prints `uptime`.
//!
//! Run: `cargo run --release -p modrob-benches --example kin_side_by_side [-- CALLS]`.
//! Prints one JSON object.

use modrob_benches::kin::{arm_6r, samples, thread_cpu_ns};
use modrob_kinematics::{end_link_jacobian_6, forward_kinematics, spatial_jacobian, to_urdf, Data};
use std::hint::black_box;
use std::time::Instant;

const ROUNDS: usize = 7;

/// Median over rounds of the mean time per call (ns) of `f(i)`.
fn time(calls: usize, f: impl FnMut(usize)) -> f64 {
    modrob_benches::kin::median_ns(ROUNDS, calls, f)
}

fn run() -> Result<(), String> {
    let calls: usize = match std::env::args().nth(1) {
        Some(s) => s
            .parse()
            .map_err(|_| format!("CALLS must be a number, not {s:?}"))?,
        None => 200_000,
    };
    let (catalog, model) = arm_6r()?;
    let mut data = Data::new(&model);
    let qs = samples(&model.variable_ranges(), 256, 7);
    let n = qs.len();

    let text = to_urdf(&model, &catalog, "arm_6r").map_err(|e| e.to_string())?;
    let path = std::env::temp_dir().join(format!("modrob-kin-side-{}.urdf", std::process::id()));
    std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
    let chain = k::Chain::<f64>::from_urdf_file(&path).map_err(|e| format!("k: {e}"))?;
    let _ = std::fs::remove_file(&path);
    let end = chain
        .find("e6_mount")
        .ok_or("k: no joint e6_mount")?
        .clone();
    let arm = k::SerialChain::from_end(&end);
    if arm.dof() != model.dof() {
        return Err(format!(
            "k sees {} movable joints, modrob {}",
            arm.dof(),
            model.dof()
        ));
    }
    let (mut dpose, mut djac) = (0.0f64, 0.0f64);
    for q in &qs {
        arm.set_joint_positions(q).map_err(|e| format!("k: {e}"))?;
        arm.update_transforms();
        let tk = arm.end_transform().to_homogeneous();
        let jk = k::jacobian(&arm);
        let j = end_link_jacobian_6(&model, &mut data, q, 6)
            .map_err(|e| e.to_string())?
            .clone();
        let tm = data.poses[6].to_homogeneous();
        for r in 0..4 {
            for c in 0..4 {
                dpose = dpose.max((tk[(r, c)] - tm[(r, c)]).abs());
            }
        }
        for r in 0..6 {
            for c in 0..6 {
                djac = djac.max((jk[(r, c)] - j[(r, c)]).abs());
            }
        }
    }
    if dpose > 1e-9 || djac > 1e-9 {
        return Err(format!(
            "modrob and k disagree: pose by {dpose:e}, J^E by {djac:e}"
        ));
    }

    let (wall0, cpu0) = (Instant::now(), thread_cpu_ns());
    let fk = time(calls, |i| {
        let _ = forward_kinematics(&model, &mut data, black_box(&qs[i % n]));
        black_box(data.poses[6].translation.vector.x);
    });
    let fk_js = time(calls, |i| {
        if let Ok(j) = spatial_jacobian(&model, &mut data, black_box(&qs[i % n]), 6) {
            black_box(j[(0, 0)]);
        }
    });
    let fk_je = time(calls, |i| {
        if let Ok(j) = end_link_jacobian_6(&model, &mut data, black_box(&qs[i % n]), 6) {
            black_box(j[(0, 0)]);
        }
    });
    let k_calls = (calls / 10).max(1);
    let k_fk = time(k_calls, |i| {
        arm.set_joint_positions_unchecked(black_box(&qs[i % n]));
        black_box(arm.update_transforms().len());
    });
    let k_fk_j = time(k_calls, |i| {
        arm.set_joint_positions_unchecked(black_box(&qs[i % n]));
        black_box(k::jacobian(&arm)[(0, 0)]);
    });
    let wall = wall0.elapsed().as_secs_f64() * 1e9;
    let cpu_fraction = match (cpu0, thread_cpu_ns()) {
        (Some(a), Some(b)) => (b.saturating_sub(a) as f64 / wall).min(1.0),
        _ => f64::NAN,
    };
    println!(
        "{{\"cpu_fraction\": {cpu_fraction:.3}, \"arm\": \"fixtures/aims/arm-6r.aim\", \"dof\": {}, \"postures\": {n}, \"calls\": {calls}, \"rounds\": {ROUNDS}, \
         \"agreement_k\": {{\"pose\": {dpose:e}, \"jacobian\": {djac:e}}}, \
         \"modrob_ns\": {{\"fk\": {fk:.1}, \"fk_spatial_jacobian\": {fk_js:.1}, \"fk_end_link_jacobian\": {fk_je:.1}}}, \
         \"k_ns\": {{\"fk\": {k_fk:.1}, \"fk_jacobian\": {k_fk_j:.1}}}}}",
        model.dof()
    );
    Ok(())
}

fn main() {
    if let Err(e) = run() {
        eprintln!("kin_side_by_side: {e}");
        std::process::exit(1);
    }
}
