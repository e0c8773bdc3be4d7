//! Joint limits of AIM robots (#22 item 2): a TOML catalog's `lower`/`upper` of a
//! joint type become the position limits of every variable of that type in the
//! `Model`; the NIK (`solve_ik`, `solve_ik_many`) projects its starts and steps into
//! them and holds the joints a projection stops (an active set, as for assemblies);
//! FK reports violations; the dynamics model reports positions, speeds and joint
//! forces beyond their limits. Without limits (the thesis' modules) nothing changes:
//! the thesis pages, checked byte for byte by `cargo xtask thesis --check`, say so.

use modrob_aim::{Aim, Catalog};
use modrob_kinematics::dynamics::{rnea, DynamicsData, DynamicsModel};
use modrob_kinematics::{
    forward_kinematics, solve_ik, solve_ik_many, Data, IkOptions, IkTarget, Model,
};
use nalgebra::Vector3;
use rand::SeedableRng;
use std::path::Path;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// The catalog with masses and limits, with a revolute joint type `Rb` (a plain R
/// joint with limits: no keyed forbidden sector as the thesis' `Rl` needs) in
/// [−2.5, 2.5], speed 3 and torque 40.
fn catalog() -> Catalog {
    let file = root().join("fixtures/catalogs/thesis-masses.toml");
    let text = std::fs::read_to_string(&file).unwrap();
    let rb = "[[joint]]\nname = \"Rb\"\nkind = \"revolute\"\nlength = 1.0\nlower = -2.5\nupper = 2.5\nvelocity = 3.0\ntorque = 40.0\n\n";
    let at = text.find("[[link]]").unwrap();
    let text = format!("{}{rb}{}", &text[..at], &text[at..]);
    Catalog::from_toml_str(&text, "thesis-masses.toml + Rb").unwrap()
}

/// The 6-DOF arm of the kinematics benches with its joints of type `joint`.
fn arm(joint: &str) -> Aim {
    let text = std::fs::read_to_string(root().join("fixtures/aims/arm-6r.aim")).unwrap();
    let last = format!("{} 0", [joint; 6].join(" "));
    Aim::parse(&text.replace("R R R R R R 0", &last)).unwrap()
}

const LIMIT: f64 = 2.5;

#[test]
fn limits_come_from_the_catalog() {
    let cat = catalog();
    let limited = Model::new(&arm("Rb"), &cat, 0).unwrap();
    assert!(limited.has_limits());
    assert_eq!(limited.position_limits(), &[(-LIMIT, LIMIT); 6]);
    // Starts are drawn within the limits.
    assert!(limited
        .variable_ranges()
        .iter()
        .all(|&(lo, hi)| lo == -LIMIT && hi == LIMIT));
    let q = [0.0, 2.6, 0.0, -3.0, 0.0, 0.0];
    assert_eq!(
        limited.limit_violations(&q),
        vec![(1, 2.6, -LIMIT, LIMIT), (3, -3.0, -LIMIT, LIMIT)]
    );
    // R joints have none: nothing is a violation, the ranges are the thesis' [−π, π].
    let free = Model::new(&arm("R"), &cat, 0).unwrap();
    assert!(!free.has_limits());
    assert!(free.limit_violations(&q).is_empty());
    assert!(free
        .variable_ranges()
        .iter()
        .all(|&(lo, hi)| lo == -std::f64::consts::PI && hi == std::f64::consts::PI));
}

/// Pose targets that the arm reaches inside its limits (FK at seeded postures within
/// them), solved from postures at the far side of the limits: every answer stays
/// within the limits, and (with the default restarts) nearly all converge.
#[test]
fn ik_answers_stay_within_the_limits() {
    let cat = catalog();
    let model = Model::new(&arm("Rb"), &cat, 0).unwrap();
    let end = 6;
    let mut data = Data::new(&model);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(22);
    let (mut converged, mut cases, mut pushed) = (0, 0, 0);
    for _ in 0..40 {
        let q: Vec<f64> = (0..6)
            .map(|_| modrob_kinematics::sample::closed(&mut rng, -LIMIT, LIMIT))
            .collect();
        forward_kinematics(&model, &mut data, &q).unwrap();
        let target = IkTarget::Pose(data.poses[end]);
        // A start across the limits from the answer, so that the unconstrained
        // Newton step would leave them.
        let start: Vec<f64> = q.iter().map(|x| -x.signum() * 2.4).collect();
        let s = solve_ik(
            &model,
            &mut data,
            end,
            &target,
            Some(&start),
            &IkOptions::default(),
        )
        .unwrap();
        cases += 1;
        assert!(
            model.limit_violations(&s.angles).is_empty(),
            "answer {:?} leaves the limits",
            s.angles
        );
        if s.converged {
            converged += 1;
            forward_kinematics(&model, &mut data, &s.angles).unwrap();
            let e = (data.poses[end].translation.vector - target_position(&target)).norm();
            assert!(e < 1e-4, "FK of the answer misses the target by {e}");
        }
        // The same target without limits: how often would the answer leave them?
        let free = Model::new(&arm("R"), &cat, 0).unwrap();
        let mut fd = Data::new(&free);
        let f = solve_ik(
            &free,
            &mut fd,
            end,
            &target,
            Some(&start),
            &IkOptions::default(),
        )
        .unwrap();
        if f.angles.iter().any(|x| x.abs() > LIMIT) {
            pushed += 1;
        }
    }
    // Measured: 37 of 40 (the other three stall at residuals 0.014–0.6 from all 21
    // starts: a projected Newton scheme is local, and the limits cut the basins).
    assert!(converged >= cases - 4, "{converged} of {cases} converged");
    // The test means something only if the unconstrained IK leaves the limits often.
    assert!(
        pushed >= 5,
        "only {pushed} unconstrained answers leave the limits"
    );
}

fn target_position(t: &IkTarget) -> Vector3<f64> {
    match t {
        IkTarget::Position(p) => *p,
        IkTarget::Pose(g) => g.translation.vector,
    }
}

/// A joint pushed against its limit: the target is reachable only with joint 2 at
/// its bound; the active set holds it there and moves the others.
#[test]
fn a_target_at_the_limit_is_reached_with_the_joint_held() {
    let cat = catalog();
    let model = Model::new(&arm("Rb"), &cat, 0).unwrap();
    let mut data = Data::new(&model);
    let q = [0.3, LIMIT, -0.7, 0.4, 1.1, -0.2];
    forward_kinematics(&model, &mut data, &q).unwrap();
    let target = IkTarget::Pose(data.poses[6]);
    let opts = IkOptions {
        restarts: 0,
        ..IkOptions::default()
    };
    let s = solve_ik(
        &model,
        &mut data,
        6,
        &target,
        Some(&[0.2, 2.0, -0.5, 0.3, 1.0, 0.0]),
        &opts,
    )
    .unwrap();
    assert!(s.converged, "residual {}", s.residual);
    assert!(model.limit_violations(&s.angles).is_empty());
    assert!((s.angles[1] - LIMIT).abs() < 1e-4, "{:?}", s.angles);
}

/// The stacked IK of several end links takes the same limits.
#[test]
fn stacked_ik_stays_within_the_limits() {
    let cat = catalog();
    let text = std::fs::read_to_string(root().join("fixtures/aims/hexapod-18.aim")).unwrap();
    let lines: Vec<&str> = text.lines().filter(|l| !l.trim().is_empty()).collect();
    let n = lines[lines.len() - 1].split_whitespace().count() - 1;
    let joints = format!("{} 0", vec!["Rb"; n].join(" "));
    let aim_text = format!("{}\n{joints}", lines[..lines.len() - 1].join("\n"));
    let model = Model::new(&Aim::parse(&aim_text).unwrap(), &cat, 0).unwrap();
    assert!(model.has_limits());
    let ends = model.end_links();
    let mut data = Data::new(&model);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let mut solved = 0;
    for _ in 0..5 {
        let q: Vec<f64> = (0..model.dof())
            .map(|_| modrob_kinematics::sample::closed(&mut rng, -LIMIT, LIMIT))
            .collect();
        forward_kinematics(&model, &mut data, &q).unwrap();
        let targets: Vec<(usize, IkTarget)> = ends
            .iter()
            .map(|&e| (e, IkTarget::Position(data.poses[e].translation.vector)))
            .collect();
        for start in [vec![0.0; model.dof()], vec![2.4; model.dof()]] {
            let s = solve_ik_many(
                &model,
                &mut data,
                &targets,
                Some(&start),
                &IkOptions::default(),
            )
            .unwrap();
            assert!(
                model.limit_violations(&s.angles).is_empty(),
                "{:?}",
                s.angles
            );
            if s.converged {
                solved += 1;
            }
        }
    }
    // Each leg (a block of its own) gets its own restarts when one start does not
    // meet all six feet: all converge.
    assert_eq!(solved, 10);
}
/// The dynamics model carries the joints' velocity and torque limits and reports the
/// values beyond them.
#[test]
fn dynamics_reports_speeds_and_forces_beyond_the_limits() {
    let cat = catalog();
    let model = Model::new(&arm("Rb"), &cat, 0).unwrap();
    let dynamics = DynamicsModel::from_model(&model, &cat).unwrap();
    assert!(dynamics
        .limits()
        .iter()
        .all(|l| l.torque == 40.0 && l.velocity == 3.0));
    let mut data = DynamicsData::new(&dynamics);
    let q = [0.0, 2.7, 0.0, 0.0, 0.0, 0.0];
    let qd = [0.0, 0.0, -3.5, 0.0, 0.0, 0.0];
    let qdd = [0.0, 50.0, 0.0, 0.0, 0.0, 0.0];
    let tau = rnea(
        &dynamics,
        &mut data,
        &q,
        &qd,
        &qdd,
        &Vector3::new(0.0, 0.0, -9.81),
    )
    .unwrap()
    .to_vec();
    let v = dynamics.limit_violations(&q, &qd, &tau);
    assert!(v
        .iter()
        .any(|x| x.variable == 1 && x.kind == "position" && x.limit == LIMIT));
    assert!(v
        .iter()
        .any(|x| x.variable == 2 && x.kind == "velocity" && x.value == -3.5));
    for x in v.iter().filter(|x| x.kind == "torque") {
        assert!(tau[x.variable].abs() > 40.0);
    }
    assert!(v.iter().any(|x| x.kind == "torque"), "τ = {tau:?}");
    // Without limits in the catalog nothing is reported.
    let free = Model::new(&arm("R"), &cat, 0).unwrap();
    let fd = DynamicsModel::from_model(&free, &cat).unwrap();
    assert!(fd.limit_violations(&q, &qd, &tau).is_empty());
}

/// Weights between tasks (#22 item 3): two targets on one chain that cannot both be
/// met (the 60-DOF snake's link 31 at a posture's position, its end far beyond its
/// reach); the heavier the first target's weight, the nearer it is met.
#[test]
fn weights_trade_conflicting_targets() {
    use modrob_kinematics::solve_ik_weighted;
    let text = std::fs::read_to_string(root().join("fixtures/aims/snake-60.aim")).unwrap();
    let model = Model::new(&Aim::parse(&text).unwrap(), &Catalog::thesis(), 0).unwrap();
    let (mid, end) = (30, model.link_count() - 1);
    let mut data = Data::new(&model);
    let q: Vec<f64> = (0..model.dof())
        .map(|i| 0.3 * ((i as f64) * 0.7).sin())
        .collect();
    forward_kinematics(&model, &mut data, &q).unwrap();
    let targets = [
        (mid, IkTarget::Position(data.poses[mid].translation.vector)),
        (end, IkTarget::Position(Vector3::new(1000.0, 0.0, 0.0))),
    ];
    let opts = IkOptions {
        restarts: 0,
        ..IkOptions::default()
    };
    let miss = |w: f64, data: &mut Data| {
        let s = solve_ik_weighted(&model, data, &targets, &[w, 1.0], None, &opts).unwrap();
        assert!(!s.converged);
        forward_kinematics(&model, data, &s.angles).unwrap();
        (data.poses[mid].translation.vector - target_position(&targets[0].1)).norm()
    };
    let (light, heavy) = (miss(1.0, &mut data), miss(100.0, &mut data));
    assert!(
        heavy < 0.5 * light,
        "weight 100: {heavy}, weight 1: {light}"
    );
    // Weights 1 are solve_ik_many.
    let a = solve_ik_weighted(&model, &mut data, &targets, &[1.0, 1.0], None, &opts).unwrap();
    let b = solve_ik_many(&model, &mut data, &targets, None, &opts).unwrap();
    assert_eq!(a.angles, b.angles);
    // Bad weights are refused, naming what is wrong.
    for (w, says) in [
        (&[1.0][..], "1 weights given for 2 targets"),
        (&[1.0, -2.0][..], "target 2 is -2"),
    ] {
        let e = solve_ik_weighted(&model, &mut data, &targets, w, None, &opts).unwrap_err();
        assert!(e.to_string().contains(says), "{e}");
    }
}
