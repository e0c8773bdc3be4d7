//! The searches against the exhaustive ground truth (Example 6.6), determinism
//! across thread counts, the assembly-string coding, DOF escalation and bad input.

use modrob_aim::enumerate::Inventory;
use modrob_aim::{Aim, Catalog};
use modrob_task::acef::{Acef, WorkspaceCheck};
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
fn the_reach_bound_changes_no_psi_and_rules_points_out() {
    let c = Catalog::thesis();
    let map = || Preference::builtin(&["different-ends"]).unwrap();
    // A point beyond every 3-DOF chain, then Table 6.2: the NIK and the bound must
    // agree on every configuration's Ψ, and the bound must rule the far point out.
    let mut pts: Vec<TaskPoint> = TaskSpec::table_6_2().points().to_vec();
    pts.insert(
        0,
        TaskPoint::from_coordinates(0, &[0.0, 0.0, 30.0]).unwrap(),
    );
    for task in [TaskSpec::table_6_2(), TaskSpec::new(pts).unwrap()] {
        let values = |reach_bound: bool| {
            let check = WorkspaceCheck {
                reach_bound,
                prune: false,
                ..WorkspaceCheck::default()
            };
            let a = Acef::new(&c, task.clone(), Criterion::Manipulability, map(), check).unwrap();
            let p = Problem::new(a, &Structure::serial_r(3)).unwrap();
            let all = exhaustive_all(&p).unwrap();
            let ruled_out = p
                .configurations()
                .iter()
                .filter(|cfg| {
                    let e = p.acef().evaluate(&p.aim(cfg).unwrap()).unwrap();
                    e.points.iter().any(|x| x.ruled_out)
                })
                .count();
            (all, ruled_out)
        };
        let ((with, ruled), (without, none)) = (values(true), values(false));
        assert_eq!(with.len(), 98);
        assert_eq!(with, without, "Ψ with and without the reach bound");
        assert_eq!(none, 0);
        if task.points().len() == 7 {
            assert!(with.iter().all(|x| x.1 == 0.0));
            assert_eq!(
                ruled, 98,
                "the point at height 30 is out of every chain's reach"
            );
            let a = Acef::new(
                &c,
                task.clone(),
                Criterion::Manipulability,
                map(),
                WorkspaceCheck {
                    reach_bound: true,
                    ..WorkspaceCheck::default()
                },
            )
            .unwrap();
            let p = Problem::new(a, &Structure::serial_r(3)).unwrap();
            let e = p
                .acef()
                .evaluate(&p.aim(&p.configurations()[0]).unwrap())
                .unwrap();
            assert_eq!(e.points.len(), 1, "no NIK after a point ruled out");
            assert!(e.points[0].ruled_out && e.points[0].angles.is_empty());
        }
    }
}

/// The pruning of Ψ (`WorkspaceCheck::prune`, on by default) against the NIK alone:
/// every configuration's Ψ bit for bit, at 3 DOF on Table 6.2, Table 6.3 and Table
/// 6.2 behind a point out of every chain's reach, and at 4 DOF on Table 6.2 (686
/// configurations); the pruning must also prove some misses, before the NIK and
/// after its first start.
#[test]
fn pruning_changes_no_psi() {
    use modrob_task::acef::PsiTrace;
    let c = Catalog::thesis();
    let map = || Preference::builtin(&["different-ends"]).unwrap();
    let mut far: Vec<TaskPoint> = TaskSpec::table_6_2().points().to_vec();
    far.push(TaskPoint::from_coordinates(6, &[0.0, 0.0, 30.0]).unwrap());
    let cases = [
        (3, TaskSpec::table_6_2()),
        (3, TaskSpec::table_6_3()),
        (3, TaskSpec::new(far).unwrap()),
        (4, TaskSpec::table_6_2()),
    ];
    for (dof, task) in cases {
        let problem = |prune: bool, branches: usize| {
            let check = WorkspaceCheck {
                prune,
                branches,
                ..WorkspaceCheck::default()
            };
            let a = Acef::new(&c, task.clone(), Criterion::Manipulability, map(), check).unwrap();
            Problem::new(a, &Structure::serial_r(dof)).unwrap()
        };
        let bits = |p: &Problem| -> Vec<(Configuration, u64)> {
            exhaustive_all(p)
                .unwrap()
                .into_iter()
                .map(|(c, v)| (c, v.to_bits()))
                .collect()
        };
        let (pruned, plain) = (problem(true, 1), problem(false, 1));
        assert!(WorkspaceCheck::default().prune);
        assert_eq!(
            bits(&pruned),
            bits(&plain),
            "{dof}-DOF: Ψ with and without pruning"
        );
        let mut before = 0;
        let mut after = 0;
        for cfg in pruned.configurations() {
            let aim = pruned.aim(&cfg).unwrap();
            let (psi, trace) = pruned.acef().psi_traced(&aim).unwrap();
            let e = plain.acef().evaluate(&aim).unwrap();
            assert_eq!(psi.to_bits(), e.psi.to_bits());
            match trace {
                PsiTrace::Proved { after_first_start } => {
                    assert!(
                        e.points.iter().any(|p| !p.reached),
                        "{cfg:?} proved, NIK reached"
                    );
                    if after_first_start {
                        after += 1;
                    } else {
                        before += 1;
                    }
                }
                PsiTrace::Reached => assert!(e.points.iter().all(|p| p.reached)),
                PsiTrace::Missed => assert!(e.points.iter().any(|p| !p.reached)),
                PsiTrace::Unpreferred => assert_eq!(e.phi, 0),
            }
        }
        assert!(
            before > 0,
            "{dof}-DOF: some configuration ruled out before the NIK"
        );
        if dof == 4 {
            assert!(
                after > 0,
                "some configuration ruled out after a failed first start"
            );
        }
        if dof == 3 && task == TaskSpec::table_6_2() {
            // Several IK branches (6.4.1) take the TEC from the same NIK answers.
            assert_eq!(bits(&problem(true, 3)), bits(&problem(false, 3)));
        }
    }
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
    assert!(problem("[workspace_check]\nreach_bound = true").is_ok());
}
