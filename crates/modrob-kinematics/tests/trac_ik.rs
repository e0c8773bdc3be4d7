//! The TRAC-IK protocol, small: random reachable full poses of a 6-DOF modular arm
//! (FK of joint values drawn uniformly within the joint ranges), each solved by the
//! NIK of 5.3 from the mid-range posture to 1e-5, with the default restarts; every
//! answer is checked by forward kinematics. The timed 10,000-pose run is the
//! example `kin_trac_ik` in `benches/`.

use modrob_aim::{Aim, Catalog};
use modrob_kinematics::sample;
use modrob_kinematics::se3::rotation_log;
use modrob_kinematics::*;
use rand::SeedableRng;

#[test]
fn trac_ik_protocol_300_poses() {
    let c = Catalog::thesis();
    let aim = Aim::parse(include_str!("../../../fixtures/aims/arm-6r.aim")).unwrap();
    let m = Model::new(&aim, &c, 0).unwrap();
    let mut d = Data::new(&m);
    let ranges = m.variable_ranges();
    let mid: Vec<f64> = ranges.iter().map(|&(lo, hi)| 0.5 * (lo + hi)).collect();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(300);
    let tolerance = 1e-5;
    let mut ok = 0;
    for i in 0..300u64 {
        let q: Vec<f64> = ranges
            .iter()
            .map(|&(lo, hi)| sample::closed(&mut rng, lo, hi))
            .collect();
        forward_kinematics(&m, &mut d, &q).unwrap();
        let goal = d.poses[6];
        let opts = IkOptions {
            tolerance,
            seed: i,
            ..IkOptions::default()
        };
        let s = solve_ik(&m, &mut d, 6, &IkTarget::Pose(goal), Some(&mid), &opts).unwrap();
        if !s.converged {
            continue;
        }
        // Rotation angles come back wrapped into (−π, π].
        assert!(s
            .angles
            .iter()
            .all(|a| a.abs() <= std::f64::consts::PI + 1e-12));
        forward_kinematics(&m, &mut d, &s.angles).unwrap();
        let g = d.poses[6];
        let dp = (goal.translation.vector - g.translation.vector).norm();
        let dr = rotation_log(&(goal.rotation * g.rotation.inverse())).norm();
        assert!(
            (dp * dp + dr * dr).sqrt() < tolerance,
            "pose {i}: {dp:e}, {dr:e}"
        );
        ok += 1;
    }
    // Goal of the full protocol: 99.5 %; here at least 297 of 300.
    assert!(ok >= 297, "{ok} of 300 solved");
}
