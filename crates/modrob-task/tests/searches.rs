//! The searches against the exhaustive ground truth (Example 6.6), determinism
//! across thread counts, the assembly-string coding, DOF escalation and bad input.

use modrob_aim::enumerate::Inventory;
use modrob_aim::{Aim, Catalog};
use modrob_task::acef::{Acef, Branch, PointStatus, WorkspaceCheck};
use modrob_task::escalate::escalate;
use modrob_task::preference::Preference;
use modrob_task::search::{
    exhaustive_all, same_fitness, Exhaustive, Ga, GaParams, Nsga2, Nsga2Params, Sa, SaParams,
    Search,
};
use modrob_task::space::{Configuration, Problem, Structure};
use modrob_task::spec::TaskFile;
use modrob_task::task::{Criterion, TaskPoint, TaskSpec};
use modrob_task::TaskError;
use std::collections::HashMap;

fn acef(c: &Catalog, task: TaskSpec) -> Acef<'_> {
    Acef::new(
        c,
        task,
        Criterion::Manipulability,
        Preference::example_6_4(),
        WorkspaceCheck::default(),
    )
    .unwrap()
}

/// The ACEF of the dense-sampling tests: the default workspace check over `task`,
/// the manipulability, Table 4.3's `different-ends` MAP.
fn different_ends(c: &Catalog, task: TaskSpec) -> Acef<'_> {
    Acef::new(
        c,
        task,
        Criterion::Manipulability,
        Preference::builtin(&["different-ends"]).unwrap(),
        WorkspaceCheck::default(),
    )
    .unwrap()
}

fn example_6_6(c: &Catalog, prune: bool) -> Problem<'_> {
    let mut s = Structure::example_6_6();
    s.prune = prune;
    Problem::new(acef(c, TaskSpec::table_6_2()), &s).unwrap()
}

#[test]
fn every_search_returns_a_configuration_the_exhaustive_search_agrees_with() {
    let c = Catalog::thesis();
    let p = example_6_6(&c, true);
    let truth: HashMap<Configuration, f64> = exhaustive_all(&p).unwrap().into_iter().collect();
    let optimum = truth.values().copied().fold(0.0, f64::max);
    assert!(optimum > 0.0, "some configuration reaches Table 6.2");
    let ex = Exhaustive.run(&p).unwrap();
    assert_eq!(ex.evaluations, truth.len() as u64);
    assert!(same_fitness(ex.best.as_ref().unwrap().fitness, optimum));
    let searches: Vec<Box<dyn Search>> = vec![
        Box::new(Ga(GaParams {
            generations: 30,
            ..GaParams::example_6_6(3)
        })),
        Box::new(Sa(SaParams {
            seed: 3,
            ..SaParams::default()
        })),
        Box::new(Nsga2(Nsga2Params {
            seed: 3,
            ..Nsga2Params::default()
        })),
    ];
    for s in &searches {
        let out = s.run(&p).unwrap();
        let best = out.best.expect("a best configuration");
        let exact = truth[&best.configuration];
        assert!(
            same_fitness(best.fitness, exact),
            "{}: Ψ {} vs exhaustive {exact}",
            s.name(),
            best.fitness
        );
        assert!(best.fitness <= optimum * (1.0 + 1e-9));
        assert_eq!(best.aim, p.aim(&best.configuration).unwrap().to_text());
        // GA and NSGA-II share one memo; SA's chains each keep their own (so that
        // they run in parallel without locks), at most one evaluation per move.
        let bound = if s.name() == "sa" {
            let d = SaParams::default();
            (d.chains * (d.iterations + 1)) as u64
        } else {
            truth.len() as u64
        };
        assert!(
            out.evaluations > 0 && out.evaluations <= bound,
            "{}: {}",
            s.name(),
            out.evaluations
        );
    }
    // SA with these settings reaches the optimum of this small space.
    let sa = Sa(SaParams {
        seed: 3,
        ..SaParams::default()
    })
    .run(&p)
    .unwrap();
    assert!(same_fitness(sa.best.unwrap().fitness, optimum));
}

#[test]
fn nsga2_front_is_non_dominated_and_exact() {
    let c = Catalog::thesis();
    let p = example_6_6(&c, true);
    let out = Nsga2(Nsga2Params {
        seed: 5,
        ..Nsga2Params::default()
    })
    .run(&p)
    .unwrap();
    assert!(!out.front.is_empty());
    for (a, va) in &out.front {
        for (b, vb) in &out.front {
            assert!(a == b || !modrob_task::search::nsga2_dominates(va, vb));
        }
        // the first objective is the worst manipulability: Ψ itself
        assert!(same_fitness(va[0], p.fitness(a).unwrap()));
    }
}

#[test]
fn ga_is_identical_at_one_and_two_threads() {
    let c = Catalog::thesis();
    let p = example_6_6(&c, false);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| Ga(GaParams::example_6_6(11)).run(&p).unwrap())
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one, two);
    assert_eq!(one.history.len(), 11);
    let sa = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            Sa(SaParams {
                seed: 2,
                ..SaParams::default()
            })
            .run(&p)
            .unwrap()
        })
    };
    assert_eq!(sa(1), sa(2));
    // another seed gives another run
    let other = Ga(GaParams::example_6_6(12)).run(&p).unwrap();
    assert_ne!(one.population, other.population);
}

#[test]
fn assembly_strings_code_every_configuration_and_some_strings_no_aim() {
    let c = Catalog::thesis();
    for prune in [true, false] {
        let p = example_6_6(&c, prune);
        let configs = p.configurations();
        for cfg in &configs {
            let s = p.encode(cfg).unwrap();
            assert_eq!(s.len(), p.string_length());
            assert_eq!(p.decode(&s).as_ref(), Some(cfg));
        }
        let len = p.string_length();
        let decodable = (0u32..1 << len)
            .filter(|x| {
                p.decode(
                    &(0..len)
                        .map(|b| (x >> (len - 1 - b)) & 1 == 1)
                        .collect::<Vec<_>>(),
                )
                .is_some()
            })
            .count();
        assert_eq!(decodable, configs.len());
        assert!(decodable < 1 << len, "6.5.1: some strings map to no AIM");
    }
    // Without pruning, 12 labelled patterns per intermediate prism (erratum 9):
    // 4 + 4 + 1 bits, as the thesis' 2·l₃ + l₄.
    assert_eq!(example_6_6(&c, false).string_length(), 9);
}

#[test]
fn pruned_and_filtered_spaces_agree_on_the_optimum() {
    let c = Catalog::thesis();
    let best = |prune| {
        Exhaustive
            .run(&example_6_6(&c, prune))
            .unwrap()
            .best
            .unwrap()
    };
    let (a, b) = (best(true), best(false));
    assert!(same_fitness(a.fitness, b.fitness));
    assert_eq!(a.aim, b.aim);
}

#[test]
fn example_6_4_structural_preference() {
    let c = Catalog::thesis();
    let map = Preference::example_6_4();
    let a1 = Aim::parse("1 0 0 FB\n1 2 0 L\n0 5 2 L\n0 0 2 L\nR R R 0").unwrap();
    let a2 = Aim::parse("1 0 0 FB\n1 2 0 L\n0 1 9 L\n0 0 2 L\nR R R 0").unwrap();
    assert_eq!(map.structural_preference(&c, &a1).unwrap(), 1);
    assert_eq!(map.structural_preference(&c, &a2).unwrap(), 0);
    let e = acef(&c, TaskSpec::table_6_2()).evaluate(&a2).unwrap();
    assert_eq!((e.phi, e.psi), (0, 0.0));
    assert!(e.points.is_empty(), "Φ = 0: no IK is run");
}

#[test]
fn unreachable_points_give_zero_and_escalation_adds_a_dof() {
    let c = Catalog::thesis();
    let far = TaskSpec::positions(&[[100.0, 0.0, 0.0]]).unwrap();
    let p = Problem::new(acef(&c, far.clone()), &Structure::example_6_6()).unwrap();
    let out = Exhaustive.run(&p).unwrap();
    assert_eq!(out.best.unwrap().fitness, 0.0);
    let e = escalate(
        || Ok(acef(&c, far.clone())),
        &Structure::serial_r(2),
        3,
        &Exhaustive,
    )
    .unwrap();
    assert!(!e.solved);
    assert_eq!(
        e.steps.iter().map(|s| s.dof).collect::<Vec<_>>(),
        vec![2, 3]
    );
    // Table 6.2 is out of reach of 2 DOF and within reach of 3.
    let e = escalate(
        || Ok(acef(&c, TaskSpec::table_6_2())),
        &Structure::serial_r(2),
        4,
        &Exhaustive,
    )
    .unwrap();
    assert!(e.solved);
    assert_eq!(
        e.steps.iter().map(|s| s.dof).collect::<Vec<_>>(),
        vec![2, 3]
    );
    assert_eq!(e.steps[0].best.as_ref().unwrap().fitness, 0.0);
}

#[test]
fn bad_input_is_an_error_naming_it() {
    let c = Catalog::thesis();
    assert_eq!(TaskSpec::new(vec![]), Err(TaskError::NoPoints));
    assert!(matches!(
        TaskSpec::positions(&[[1.0, f64::NAN, 0.0]]),
        Err(TaskError::NotFinite {
            point: 1,
            coordinate: 2,
            ..
        })
    ));
    assert!(matches!(
        TaskPoint::from_coordinates(4, &[1.0, 2.0]),
        Err(TaskError::PointArity { point: 5, found: 2 })
    ));
    let mut s = Structure::example_6_6();
    s.dof = Some(4);
    assert!(matches!(
        Problem::new(acef(&c, TaskSpec::table_6_2()), &s),
        Err(TaskError::Dof {
            dof: 4,
            inventory: 3,
            ..
        })
    ));
    let s = Structure {
        inventory: Inventory {
            links: vec!["L".into(), "Q".into()],
            joints: vec!["R".into(); 2],
            base: Some("FB".into()),
            base_port: None,
        },
        dof: None,
        prune: true,
    };
    let e = Problem::new(acef(&c, TaskSpec::table_6_2()), &s)
        .err()
        .unwrap();
    assert!(e.to_string().contains('Q'), "{e}");
    let s = Structure {
        inventory: Inventory {
            links: vec!["L".into(); 2],
            joints: vec!["X".into(); 2],
            base: Some("FB".into()),
            base_port: None,
        },
        dof: None,
        prune: true,
    };
    assert!(Problem::new(acef(&c, TaskSpec::table_6_2()), &s)
        .err()
        .unwrap()
        .to_string()
        .contains('X'));
    assert!(
        matches!(Preference::builtin(&["sideways"]), Err(TaskError::UnknownRule(r)) if r == "sideways")
    );
    let p = example_6_6(&c, true);
    for bad in [
        GaParams {
            p_cross: 1.5,
            ..GaParams::example_6_6(0)
        },
        GaParams {
            p_mutate: -0.1,
            ..GaParams::example_6_6(0)
        },
        GaParams {
            p_mutate: f64::NAN,
            ..GaParams::example_6_6(0)
        },
        GaParams {
            population: 0,
            ..GaParams::example_6_6(0)
        },
    ] {
        assert!(matches!(Ga(bad).run(&p), Err(TaskError::Parameter { .. })));
    }
    assert!(Sa(SaParams {
        chains: 0,
        ..SaParams::default()
    })
    .run(&p)
    .is_err());
    assert!(Nsga2(Nsga2Params {
        objectives: vec![],
        ..Nsga2Params::default()
    })
    .run(&p)
    .is_err());
    assert!(Criterion::parse("condition-number")
        .unwrap_err()
        .to_string()
        .contains("conditioning-index"));
    assert!(WorkspaceCheck {
        max_iterations: 0,
        ..WorkspaceCheck::default()
    }
    .validate()
    .is_err());
}

#[test]
fn task_files() {
    let fixture = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/tasks/example-6.6.toml"
    );
    let f = TaskFile::from_file(std::path::Path::new(fixture)).unwrap();
    let d = TaskFile::example_6_6();
    assert_eq!(f.task, d.task);
    assert_eq!(f.task, TaskSpec::table_6_2());
    assert_eq!(f.rules, d.rules);
    assert_eq!(f.search, d.search);
    assert_eq!(f.check, d.check);
    assert_eq!(f.structure.inventory.joints, d.structure.inventory.joints);
    let err = |src: &str| TaskFile::parse(src, "t.toml").unwrap_err().to_string();
    assert!(err("[task]\npoints = []").contains("no points"));
    assert!(err("[task]\npoints = [[1.0, nan, 2.0]]").contains("point 1: coordinate 2"));
    assert!(err("[structure]\nlinkz = [\"L\"]").contains("linkz"));
    assert!(err("[search]\nmethod = \"tabu\"").contains("tabu"));
    assert!(err("[search]\nmethod = \"ga\"\np_cross = 2.0").contains("p_cross"));
    assert!(err("[search]\nmethod = \"ga\"\npopulation = 0").contains("population"));
    assert!(err("[structure]\nrules = [\"nope\"]").contains("nope"));
    assert!(err("[structure]\ntopology = \"star\"").contains("serial"));
    assert!(err("[task\n").contains("t.toml"));
    let mut f = TaskFile::example_6_6();
    f.with_search(Some("ga"), Some(7)).unwrap();
    assert_eq!(f.search.name(), "ga");
    assert!(f.with_search(Some("annealing"), None).is_err());
}

#[test]
fn the_reach_bound_changes_no_psi_and_decides_points() {
    let c = Catalog::thesis();
    let map = || Preference::builtin(&["different-ends"]).unwrap();
    // A point beyond every 3-DOF chain, then Table 6.2: Ψ with and without the bound
    // must agree on every configuration, and the bound must prove the far point out
    // of reach where the NIK alone leaves it undecided.
    let mut pts: Vec<TaskPoint> = TaskSpec::table_6_2().points().to_vec();
    pts.insert(
        0,
        TaskPoint::from_coordinates(0, &[0.0, 0.0, 30.0]).unwrap(),
    );
    let far = TaskSpec::new(pts).unwrap();
    for (dof, task) in [
        (3, TaskSpec::table_6_2()),
        (3, TaskSpec::table_6_3()),
        (3, far.clone()),
        (4, TaskSpec::table_6_2()),
    ] {
        for branch in [Branch::First, Branch::Best] {
            let problem = |prune: bool| {
                let check = WorkspaceCheck {
                    prune,
                    branch,
                    ..WorkspaceCheck::default()
                };
                let a =
                    Acef::new(&c, task.clone(), Criterion::Manipulability, map(), check).unwrap();
                Problem::new(a, &Structure::serial_r(dof)).unwrap()
            };
            let bits = |p: &Problem| -> Vec<(Configuration, u64)> {
                exhaustive_all(p)
                    .unwrap()
                    .into_iter()
                    .map(|(c, v)| (c, v.to_bits()))
                    .collect()
            };
            let (with, without) = (problem(true), problem(false));
            let psi = bits(&with);
            assert_eq!(
                psi,
                bits(&without),
                "{dof}-DOF {branch:?}: Ψ with and without the bound"
            );
            if dof == 4 {
                // Ψ alone (lazy refinement, early stops) is the detailed evaluation's Ψ.
                for (cfg, v) in &psi {
                    let e = with.acef().evaluate(&with.aim(cfg).unwrap()).unwrap();
                    assert_eq!(e.psi.to_bits(), *v, "{cfg:?} {branch:?}");
                }
            }
            if task == far {
                for cfg in with.configurations() {
                    let aim = with.aim(&cfg).unwrap();
                    let e = with.acef().evaluate(&aim).unwrap();
                    assert_eq!(e.points.len(), 7, "evaluate checks every point");
                    assert_eq!(e.points[0].status, PointStatus::Unreachable, "{cfg:?}");
                    assert!(e.points[0].angles.is_empty() && !e.undecided());
                    let e = without.acef().evaluate(&aim).unwrap();
                    assert_eq!(e.points[0].status, PointStatus::Undecided, "{cfg:?}");
                    assert!(
                        e.undecided()
                            || e.points
                                .iter()
                                .any(|p| p.status == PointStatus::Unreachable)
                    );
                }
            }
        }
    }
}

/// Ψ* with the best branch is the robot's, not the NIK's path's: another damping λ
/// or longest step of the NIK (5.60), other seeds of the starts, another number of
/// restarts (each moves the NIK's iterates and which branch it meets first) leave
/// the exhaustive optimum unchanged, on Tables 6.2 and 6.3 at 3 DOF and Table 6.3 at
/// 4 DOF, where the robot is redundant and a branch is a local extremum on the
/// self-motion manifold. The first branch (the thesis' μ_i) moves with them.
#[test]
fn the_best_branch_optimum_does_not_move_with_the_ik() {
    let c = Catalog::thesis();
    let d = WorkspaceCheck::default();
    let variants = [
        (1, 8, (d.damping.0, 0.5)),
        (7, 12, (d.damping.0, d.damping.1)),
        (0, 8, (0.02, 1.0)),
        (3, 8, (0.3, 3.0)),
    ];
    let mut first_moved = false;
    for (dof, task) in [
        (3, TaskSpec::table_6_2()),
        (3, TaskSpec::table_6_3()),
        (4, TaskSpec::table_6_3()),
    ] {
        let optimum = |branch: Branch, seed: u64, restarts: usize, damping: (f64, f64)| {
            let check = WorkspaceCheck {
                seed,
                restarts,
                damping,
                branch,
                ..WorkspaceCheck::default()
            };
            let a = Acef::new(
                &c,
                task.clone(),
                Criterion::Manipulability,
                Preference::example_6_4(),
                check,
            )
            .unwrap();
            let p = Problem::new(a, &Structure::serial_r(dof)).unwrap();
            Exhaustive.run(&p).unwrap().best.unwrap().fitness
        };
        let reference = optimum(Branch::Best, 0, 8, d.damping);
        let first = optimum(Branch::First, 0, 8, d.damping);
        assert!(reference > 0.0);
        for (seed, restarts, damping) in variants {
            let v = optimum(Branch::Best, seed, restarts, damping);
            assert!(
                same_fitness(v, reference),
                "{dof}-DOF: Ψ* {v} with seed {seed}, {restarts} restarts, damping {damping:?}; {reference} by default"
            );
            first_moved |= !same_fitness(optimum(Branch::First, seed, restarts, damping), first);
        }
    }
    assert!(
        first_moved,
        "the first branch's optimum moves with the NIK's path somewhere"
    );
}

/// Whether the NIK from the sampled posture `q` (one start, 200 iterations) reaches
/// the position `x` with the end link `end`: the dense-sampling tests' witness that
/// a point is in reach.
fn pulled_in(
    model: &modrob_kinematics::Model,
    data: &mut modrob_kinematics::Data,
    end: usize,
    x: nalgebra::Vector3<f64>,
    q: &[f64],
) -> bool {
    use modrob_kinematics::{solve_ik, IkOptions, IkTarget};
    let options = IkOptions {
        restarts: 0,
        max_iterations: 200,
        ..IkOptions::default()
    };
    solve_ik(model, data, end, &IkTarget::Position(x), Some(q), &options)
        .unwrap()
        .converged
}

/// The decided check against a dense sampling of postures: on every 3-DOF
/// configuration with Tables 6.1–6.3 (a grid of joint angles) and on a sample of the
/// 4- and 5-DOF configurations (random postures), a point whose nearest sampled
/// posture the NIK then pulls onto it is reachable, so its status must be reached;
/// a point proved unreachable must have no sampled posture within the tolerance.
#[test]
fn the_decided_check_agrees_with_dense_sampling() {
    use modrob_kinematics::{forward_kinematics, Data, Model};
    use rand::SeedableRng;
    let c = Catalog::thesis();
    let tables = [
        TaskSpec::positions(&modrob_task::task::TABLE_6_1).unwrap(),
        TaskSpec::table_6_2(),
        TaskSpec::table_6_3(),
    ];
    let mut checked = [0usize; 3];
    for dof in [3usize, 4, 5] {
        let a = different_ends(&c, TaskSpec::table_6_2());
        let space = Problem::new(a, &Structure::serial_r(dof)).unwrap();
        let configs = space.configurations();
        let stride = match dof {
            3 => 1,
            4 => 23,
            _ => 301,
        };
        for cfg in configs.iter().step_by(stride) {
            let aim = space.aim(cfg).unwrap();
            let model = Model::new(&aim, &c, 0).unwrap();
            let end = model.link_count() - 1;
            let mut data = Data::new(&model);
            // The sampled end positions.
            let mut samples: Vec<(Vec<f64>, nalgebra::Vector3<f64>)> = Vec::new();
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
            let count = if dof == 3 { 24usize.pow(3) } else { 6000 };
            for k in 0..count {
                let q: Vec<f64> = if dof == 3 {
                    let step = std::f64::consts::TAU / 24.0;
                    vec![
                        (k % 24) as f64 * step,
                        (k / 24 % 24) as f64 * step,
                        (k / 576) as f64 * step,
                    ]
                } else {
                    (0..dof)
                        .map(|_| {
                            modrob_kinematics::sample::half_open(
                                &mut rng,
                                -std::f64::consts::PI,
                                std::f64::consts::PI,
                            )
                        })
                        .collect()
                };
                forward_kinematics(&model, &mut data, &q).unwrap();
                samples.push((q, data.origin(end).unwrap()));
            }
            for task in &tables {
                let check = different_ends(&c, task.clone());
                let e = check.evaluate(&aim).unwrap();
                for (pt, p) in task.points().iter().zip(&e.points) {
                    let x = pt.position();
                    let (q, y) = samples
                        .iter()
                        .min_by(|a, b| (a.1 - x).norm().total_cmp(&(b.1 - x).norm()))
                        .unwrap();
                    if p.status == PointStatus::Unreachable {
                        assert!(
                            (y - x).norm() > WorkspaceCheck::default().tolerance,
                            "{cfg:?}: {x:?} proved unreachable, sampled within the tolerance"
                        );
                    }
                    if pulled_in(&model, &mut data, end, x, q) {
                        assert_eq!(
                            p.status,
                            PointStatus::Reached,
                            "{cfg:?}: {x:?} is reached from a sampled posture"
                        );
                        checked[dof - 3] += 1;
                    }
                }
            }
        }
    }
    assert!(
        checked.iter().all(|&n| n > 0),
        "reachable points checked per DOF: {checked:?}"
    );
}

/// Every point the reach bound proves out of reach is out of reach of a dense
/// sampling of postures: on the 3-, 4- and 5-DOF spaces of Table 4.3 with Table 6.2
/// (every 3-DOF configuration, every 7th 4-DOF and every 29th 5-DOF one), no
/// sampled posture comes within the tolerance of such a point, and the NIK pulled
/// from the three nearest sampled postures (200 iterations each) converges from none.
/// (The bound's exact levels — a dropped last joint, a planar annulus, a sphere zone
/// — decide most such points on the 5-DOF space.)
#[test]
fn every_point_the_bound_rules_out_is_out_of_reach_of_dense_sampling() {
    use modrob_kinematics::{forward_kinematics, Data, Model};
    use rand::SeedableRng;
    let c = Catalog::thesis();
    let task = TaskSpec::table_6_2();
    let tolerance = WorkspaceCheck::default().tolerance;
    let mut ruled_out = [0usize; 3];
    for (dof, stride) in [(3usize, 1), (4, 7), (5, 29)] {
        let a = different_ends(&c, task.clone());
        let space = Problem::new(a, &Structure::serial_r(dof)).unwrap();
        for cfg in space.configurations().iter().step_by(stride) {
            let aim = space.aim(cfg).unwrap();
            let e = space.acef().evaluate(&aim).unwrap();
            let out: Vec<usize> = (0..e.points.len())
                .filter(|&i| e.points[i].status == PointStatus::Unreachable)
                .collect();
            if out.is_empty() {
                continue;
            }
            let model = Model::new(&aim, &c, 0).unwrap();
            let end = model.link_count() - 1;
            let mut data = Data::new(&model);
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
            let samples: Vec<(Vec<f64>, nalgebra::Vector3<f64>)> = (0..4000)
                .map(|_| {
                    let q: Vec<f64> = (0..dof)
                        .map(|_| {
                            modrob_kinematics::sample::half_open(
                                &mut rng,
                                -std::f64::consts::PI,
                                std::f64::consts::PI,
                            )
                        })
                        .collect();
                    forward_kinematics(&model, &mut data, &q).unwrap();
                    (q, data.origin(end).unwrap())
                })
                .collect();
            for i in out {
                let x = task.points()[i].position();
                let mut near: Vec<&(Vec<f64>, nalgebra::Vector3<f64>)> = samples.iter().collect();
                near.sort_by(|a, b| (a.1 - x).norm().total_cmp(&(b.1 - x).norm()));
                assert!(
                    (near[0].1 - x).norm() > tolerance,
                    "{cfg:?}: point {} proved unreachable, sampled within the tolerance",
                    i + 1
                );
                for (q, _) in near.iter().take(3) {
                    assert!(
                        !pulled_in(&model, &mut data, end, x, q),
                        "{cfg:?}: point {} proved unreachable, reached from a sampled posture",
                        i + 1
                    );
                }
                ruled_out[dof - 3] += 1;
            }
        }
    }
    assert!(
        ruled_out.iter().all(|&n| n > 0),
        "points proved unreachable per DOF: {ruled_out:?}"
    );
}

#[test]
fn observers_see_progress_and_change_nothing() {
    use modrob_task::search::Progress;
    use std::sync::Mutex;
    let c = Catalog::thesis();
    let p = example_6_6(&c, true);
    let searches: Vec<Box<dyn Search>> = vec![
        Box::new(Exhaustive),
        Box::new(Ga(GaParams::example_6_6(4))),
        Box::new(Sa(SaParams {
            seed: 4,
            ..SaParams::default()
        })),
        Box::new(Nsga2(Nsga2Params {
            seed: 4,
            ..Nsga2Params::default()
        })),
    ];
    for s in &searches {
        let seen: Mutex<Vec<Progress>> = Mutex::new(Vec::new());
        let watch = |x: Progress| seen.lock().unwrap().push(x);
        let observed = s.run_observed(&p, &watch).unwrap();
        assert_eq!(observed, s.run(&p).unwrap(), "{}", s.name());
        let seen = seen.into_inner().unwrap();
        let last = seen.last().expect("some progress");
        assert_eq!(last.done, last.total, "{}", s.name());
        assert!(seen
            .windows(2)
            .all(|w| w[0].done <= w[1].done && w[0].best <= w[1].best));
        assert!(same_fitness(
            last.best,
            observed.best.as_ref().map_or(0.0, |b| b.fitness)
        ));
        assert_eq!(last.evaluations, observed.evaluations, "{}", s.name());
    }
}

#[test]
fn task_files_with_bad_modules_or_dof_are_refused() {
    let c = Catalog::thesis();
    let problem = |src: &str| -> Result<(), TaskError> {
        let f = TaskFile::parse(src, "t.toml")?;
        Problem::new(f.acef(&c)?, &f.structure).map(|_| ())
    };
    let e = problem("[structure]\nlinks = [\"L\", \"Q\", \"L\"]").unwrap_err();
    assert!(e.to_string().contains('Q'), "{e}");
    let e = problem("[structure]\njoints = [\"R\", \"R\", \"Z\"]").unwrap_err();
    assert!(e.to_string().contains('Z'), "{e}");
    assert!(matches!(
        problem("[structure]\ndof = 5"),
        Err(TaskError::Dof {
            dof: 5,
            inventory: 3,
            ..
        })
    ));
    assert!(problem("[workspace_check]\nbranch = \"worst\"\nmode = \"thesis-cap\"").is_ok());
    let bad = |src: &str| {
        problem(src)
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default()
    };
    assert!(bad("[workspace_check]\nbranch = \"all\"").contains("branch"));
    assert!(bad("[workspace_check]\nmode = \"exact\"").contains("mode"));
    assert!(bad("[workspace_check]\nrestarts = 1000000000").contains("restarts"));
    assert!(bad("[structure]\nmax_dof = 2").contains("below"));
    assert!(bad("[structure]\nmax_dof = 40").contains("max_dof"));
    assert!(bad("[structure]\nbase_pose = [0, 0, 0, 0, 0]").contains("base_pose"));
    assert!(bad("[search]\nmethod = \"ga\"\npopulation = 100000000").contains("population"));
}

/// `base_pose` places the base in the world frame of the task points: moving and
/// turning the base and the points alike changes no Ψ (Example 6.6's space), and a
/// base moved alone changes which robots reach.
#[test]
fn the_base_pose_moves_the_robot_in_the_world() {
    let c = Catalog::thesis();
    let optimum = |src: &str| {
        let f = TaskFile::parse(src, "t.toml").unwrap();
        let p = Problem::new(f.acef(&c).unwrap(), &f.structure).unwrap();
        exhaustive_all(&p).unwrap()
    };
    let at_origin = optimum("");
    // Rz(π/2) then a shift of (10, −2, 3): the points of Table 6.2 mapped alike.
    let points: Vec<String> = TaskSpec::table_6_2()
        .points()
        .iter()
        .map(|p| {
            let x = p.position();
            format!("[{}, {}, {}]", 10.0 - x.y, -2.0 + x.x, 3.0 + x.z)
        })
        .collect();
    let moved = optimum(&format!(
        "[structure]\nbase_pose = [10.0, -2.0, 3.0, 0.0, 0.0, {}]\n[task]\npoints = [{}]\n",
        std::f64::consts::FRAC_PI_2,
        points.join(", ")
    ));
    assert_eq!(at_origin.len(), moved.len());
    for (a, b) in at_origin.iter().zip(&moved) {
        assert_eq!(a.0, b.0);
        assert!(same_fitness(a.1, b.1), "{:?}: {} against {}", a.0, a.1, b.1);
    }
    let matrix = optimum(&format!(
        "[structure]\nbase_pose = [[0.0, -1.0, 0.0, 10.0], [1.0, 0.0, 0.0, -2.0], [0.0, 0.0, 1.0, 3.0], [0.0, 0.0, 0.0, 1.0]]\n[task]\npoints = [{}]\n",
        points.join(", ")
    ));
    assert!(
        matrix
            .iter()
            .zip(&moved)
            .all(|(a, b)| same_fitness(a.1, b.1)),
        "the 4×4 form is the same pose"
    );
    let shifted = optimum("[structure]\nbase_pose = [0.0, 0.0, 50.0, 0.0, 0.0, 0.0]\n");
    assert!(
        shifted.iter().all(|x| x.1 == 0.0),
        "a base 50 above the points reaches none"
    );
}
