//! Sharded runs against the one-process code they shard: the exhaustive search of
//! Example 6.6 on 1 and 3 workers against `Exhaustive`, RobotEnumerate's counts and
//! listing with a predicate against `for_each_tuple`, and resuming from a resume
//! file (whole, cut short, or with a torn last line).

use modrob_aim::enumerate::{Enumeration, Inventory, Topology};
use modrob_aim::rules::builtin_rule;
use modrob_aim::Catalog;
use modrob_dist::{enumerate, exhaustive, Cluster, Plan, Share};
use modrob_task::search::summary::SummaryShape;
use modrob_task::search::{exhaustive_summary, Exhaustive, Quiet, Search};
use modrob_task::space::Problem;
use modrob_task::spec::TaskFile;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

fn catalog() -> &'static Catalog {
    Box::leak(Box::new(Catalog::thesis()))
}

fn example_6_6() -> impl Fn() -> Result<Problem<'static>, modrob_task::TaskError> + Send + Sync {
    let catalog = catalog();
    let file: &'static TaskFile = Box::leak(Box::new(TaskFile::example_6_6()));
    move || Problem::new(file.acef(catalog)?, &file.structure)
}

#[test]
fn any_worker_count_gives_the_one_process_outcome() {
    let make = example_6_6();
    let problem = make().unwrap();
    let one = Exhaustive.run(&problem).unwrap();
    let undecided = problem.acef().undecided_evaluations();
    for (workers, range) in [(1, 64), (3, 5), (2, 1)] {
        let plan = Plan {
            range,
            resume: None,
        };
        let got = exhaustive(
            &Cluster::local(workers),
            example_6_6(),
            "example 6.6",
            SummaryShape::default(),
            &plan,
            Arc::new(Quiet),
        )
        .unwrap()
        .expect("one process is process 0");
        assert_eq!(got.outcome, one, "{workers} workers, ranges of {range}");
        assert_eq!(got.undecided, undecided);
        // Bit for bit, not within a tolerance.
        assert_eq!(
            got.outcome.history[0].average.to_bits(),
            one.history[0].average.to_bits()
        );
    }
}

#[test]
fn top_k_and_histogram_are_the_one_process_ones() {
    let make = example_6_6();
    let problem = make().unwrap();
    let shape = SummaryShape { top: 7, bins: 6 };
    let (outcome, one) = exhaustive_summary(&problem, &Quiet, shape).unwrap();
    assert_eq!(one.top.entries().count(), 7);
    assert_eq!(
        one.histogram.counts.iter().sum::<u64>() + one.histogram.zero,
        72
    );
    for (workers, range) in [(4, 3), (2, 64)] {
        let plan = Plan {
            range,
            resume: None,
        };
        let got = exhaustive(
            &Cluster::local(workers),
            example_6_6(),
            "example 6.6",
            shape,
            &plan,
            Arc::new(Quiet),
        )
        .unwrap()
        .unwrap();
        assert_eq!(got.outcome, outcome);
        assert_eq!(got.summary.top, one.top);
        assert_eq!(got.summary.histogram, one.histogram);
        assert_eq!(got.summary.sum, one.sum);
    }
}

#[test]
fn counts_and_listings_match_robot_enumerate() {
    let catalog = catalog();
    let cases: Vec<(Inventory, Topology, Vec<&str>)> = vec![
        (Inventory::example_4_17(), Topology::All, vec![]),
        (
            Inventory::new(&["L", "L", "L", "L"], &["R", "R", "R", "R"], Some("FB")),
            Topology::Serial,
            vec!["different-ends"],
        ),
    ];
    for (inventory, topology, rules) in cases {
        let names: Vec<String> = rules.iter().map(|s| s.to_string()).collect();
        let make = move || {
            let rules: Vec<_> = names
                .iter()
                .map(|n| builtin_rule(n).expect("built-in rule"))
                .collect();
            Enumeration::new(catalog, &inventory, &topology, &rules, false)
        };
        let e = make().unwrap();
        // A predicate that depends on the tuple: an even pattern on the last link.
        let predicate =
            |_: &Enumeration, _: usize, t: &[usize]| t.last().is_some_and(|p| p % 2 == 0);
        let mut all = Vec::new();
        e.for_each_tuple(|k, t| all.push((k, t.to_vec())));
        let matching: Vec<(u64, usize, Vec<usize>)> = all
            .iter()
            .enumerate()
            .filter(|(_, (k, t))| predicate(&e, *k, t))
            .map(|(i, (k, t))| (i as u64, *k, t.clone()))
            .collect();
        let mut by_tree = vec![0u64; e.specialised_tree_count()];
        for (_, k, _) in &matching {
            by_tree[*k] += 1;
        }
        for workers in [1, 3] {
            let shares = Arc::new(AtomicU64::new(0));
            let seen = Arc::clone(&shares);
            let progress = Arc::new(move |s: Share| {
                seen.fetch_max(s.done, Ordering::Relaxed);
                assert!(s.done <= s.total);
            });
            let plan = Plan {
                range: 2,
                resume: None,
            };
            let tally = enumerate(
                &Cluster::local(workers),
                make.clone(),
                predicate,
                5,
                "enumeration",
                &plan,
                progress,
            )
            .unwrap()
            .unwrap();
            assert_eq!(tally.tuples, all.len() as u64);
            assert_eq!(tally.tuples, u64::try_from(&e.count().distinct).unwrap());
            assert_eq!(tally.matched, matching.len() as u64);
            let mut got_by_tree = tally.matched_by_tree.clone();
            got_by_tree.resize(by_tree.len(), 0);
            assert_eq!(got_by_tree, by_tree);
            let listed: Vec<(u64, usize, Vec<usize>)> = tally
                .listed
                .iter()
                .map(|l| (l.rank, l.tree, l.tuple.clone()))
                .collect();
            assert_eq!(listed, matching.iter().take(5).cloned().collect::<Vec<_>>());
            assert_eq!(shares.load(Ordering::Relaxed), e.blocks().len() as u64);
        }
    }
}

#[test]
fn a_resumed_run_evaluates_only_the_missing_ranges() {
    let dir = std::env::temp_dir().join(format!("modrob-dist-resume-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("run.resume");
    let _ = std::fs::remove_file(&file);
    let plan = Plan {
        range: 10,
        resume: Some(file.clone()),
    };
    let first = exhaustive(
        &Cluster::local(2),
        example_6_6(),
        "example 6.6",
        SummaryShape::default(),
        &plan,
        Arc::new(Quiet),
    )
    .unwrap()
    .unwrap();
    let text = std::fs::read_to_string(&file).unwrap();
    // A header and one line per range of 10 of the 72 configurations.
    assert_eq!(text.lines().count(), 1 + 8, "{text}");

    // Keep three ranges and tear the fourth line, as a process stopped mid-write.
    let lines: Vec<&str> = text.lines().collect();
    let mut cut = lines[..4].join("\n") + "\n";
    cut += &lines[4][..lines[4].len() / 2];
    std::fs::write(&file, cut).unwrap();
    let started = Arc::new(AtomicU64::new(u64::MAX));
    let s = Arc::clone(&started);
    let observer = Arc::new(move |p: modrob_task::search::Progress| {
        let _ = s.compare_exchange(u64::MAX, p.done, Ordering::Relaxed, Ordering::Relaxed);
    });
    let again = exhaustive(
        &Cluster::local(3),
        example_6_6(),
        "example 6.6",
        SummaryShape::default(),
        &plan,
        observer,
    )
    .unwrap()
    .unwrap();
    assert_eq!(again, first);
    // The first report is the three ranges read from the file.
    assert_eq!(started.load(Ordering::Relaxed), 30);
    assert_eq!(std::fs::read_to_string(&file).unwrap().lines().count(), 9);

    // Complete: nothing left to evaluate, the same outcome.
    let third = exhaustive(
        &Cluster::local(1),
        example_6_6(),
        "example 6.6",
        SummaryShape::default(),
        &plan,
        Arc::new(Quiet),
    )
    .unwrap()
    .unwrap();
    assert_eq!(third, first);

    // Another run's file is refused by name.
    let err = exhaustive(
        &Cluster::local(1),
        example_6_6(),
        "another run",
        SummaryShape::default(),
        &plan,
        Arc::new(Quiet),
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("line 1") && err.contains("another run"),
        "{err}"
    );
    let other = Plan {
        range: 7,
        resume: Some(file.clone()),
    };
    let err = exhaustive(
        &Cluster::local(1),
        example_6_6(),
        "example 6.6",
        SummaryShape::default(),
        &other,
        Arc::new(Quiet),
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("--range 10"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_clusters_and_plans_are_refused_by_name() {
    let plan = Plan {
        range: 8,
        resume: None,
    };
    let err = |c: Cluster, p: &Plan| {
        exhaustive(
            &c,
            example_6_6(),
            "x",
            SummaryShape::default(),
            p,
            Arc::new(Quiet),
        )
        .unwrap_err()
        .to_string()
    };
    assert!(err(Cluster::local(0), &plan).contains("--workers = 0"));
    let mut c = Cluster::local(1);
    c.processes = 2;
    c.process = 2;
    assert!(err(c.clone(), &plan).contains("--process = 2"));
    c.process = 1;
    assert!(err(c, &plan).contains("--hosts"));
    assert!(err(
        Cluster::local(1),
        &Plan {
            range: 0,
            resume: None
        }
    )
    .contains("--range = 0"));
}

#[test]
fn a_missing_partner_is_an_error_after_the_timeout() {
    let free = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let a = free.local_addr().unwrap().to_string();
    let free2 = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let b = free2.local_addr().unwrap().to_string();
    drop((free, free2));
    let cluster = Cluster {
        workers: 1,
        processes: 2,
        process: 1,
        hosts: vec![a.clone(), b],
        fingerprint: 7,
        connect_timeout: std::time::Duration::from_millis(500),
    };
    let start = std::time::Instant::now();
    let plan = Plan {
        range: 8,
        resume: None,
    };
    let err = exhaustive(
        &cluster,
        example_6_6(),
        "x",
        SummaryShape::default(),
        &plan,
        Arc::new(Quiet),
    )
    .unwrap_err()
    .to_string();
    assert!(start.elapsed() < std::time::Duration::from_secs(10));
    assert!(err.contains("process 0") && err.contains(&a), "{err}");
}

/// Two free localhost addresses.
fn two_addresses() -> Vec<String> {
    let a = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let b = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    vec![
        a.local_addr().unwrap().to_string(),
        b.local_addr().unwrap().to_string(),
    ]
}

/// Runs process 0 and 1 of a two-process exhaustive search of Example 6.6, as two
/// threads of this test connected by timely over localhost, with the fingerprints
/// given.
fn two_processes(
    fingerprints: [u64; 2],
) -> Vec<Result<Option<modrob_dist::Sharded>, modrob_dist::DistError>> {
    let hosts = two_addresses();
    let handles: Vec<_> = (0..2)
        .map(|process| {
            let cluster = Cluster {
                workers: 2,
                processes: 2,
                process,
                hosts: hosts.clone(),
                fingerprint: fingerprints[process],
                connect_timeout: std::time::Duration::from_secs(30),
            };
            std::thread::spawn(move || {
                let plan = Plan {
                    range: 4,
                    resume: None,
                };
                exhaustive(
                    &cluster,
                    example_6_6(),
                    "example 6.6",
                    SummaryShape { top: 3, bins: 4 },
                    &plan,
                    Arc::new(Quiet),
                )
            })
        })
        .collect();
    handles.into_iter().map(|h| h.join().unwrap()).collect()
}

#[test]
fn two_processes_on_timely_tcp_agree_with_one_or_refuse_another_task() {
    let make = example_6_6();
    let problem = make().unwrap();
    let shape = SummaryShape { top: 3, bins: 4 };
    let (outcome, one) = exhaustive_summary(&problem, &Quiet, shape).unwrap();
    let mut got = two_processes([9, 9]).into_iter();
    let zero = got
        .next()
        .unwrap()
        .unwrap()
        .expect("process 0 has the result");
    assert!(got.next().unwrap().unwrap().is_none(), "process 1 has none");
    assert_eq!(zero.outcome, outcome);
    assert_eq!(zero.summary.top, one.top);
    assert_eq!(zero.summary.histogram, one.histogram);
    assert_eq!(zero.summary.count, 72);

    for (process, r) in two_processes([9, 10]).into_iter().enumerate() {
        let err = r.unwrap_err().to_string();
        let other = 1 - process;
        assert!(
            err.starts_with(&format!(
                "process {process}: process {other} runs another task or space"
            )),
            "{err}"
        );
    }
}
