//! `modrob optimize --search exhaustive` sharded (issue 17): one process, four
//! worker threads and two processes on localhost print the same result on the 4802
//! configurations of Table 4.3's 5-DOF space (the run's own time apart); a process
//! that is killed makes its partner stop with an error within seconds; a run killed
//! half way and started again with its resume file prints the one-process result; a
//! partner that never comes is named after `--connect-timeout`, with nothing on
//! standard output; processes of different tasks or worker counts are refused by
//! name; a stray connection is one clear error.

mod common;
use common::modrob;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn fixture(name: &str) -> String {
    format!("{}/../../fixtures/tasks/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// A scratch directory of this test.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("modrob-cli-dist-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).expect("scratch directory");
    d
}

/// A hosts file of `n` free localhost ports (bound, read and released).
fn hosts(dir: &Path, n: usize) -> String {
    let listeners: Vec<std::net::TcpListener> = (0..n)
        .map(|_| std::net::TcpListener::bind("127.0.0.1:0").expect("a free port"))
        .collect();
    let text: String = listeners
        .iter()
        .map(|l| format!("{}\n", l.local_addr().expect("address")))
        .collect();
    let path = dir.join("hosts.txt");
    std::fs::write(&path, text).expect("hosts file");
    path.display().to_string()
}

fn spawn(args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_modrob"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("runs")
}

/// The addresses of a hosts file, one per process.
fn addresses(hosts: &str) -> Vec<String> {
    std::fs::read_to_string(hosts)
        .expect("hosts")
        .lines()
        .map(str::to_string)
        .collect()
}

/// Process `me` of a two-process `optimize` of `task` started alone, waiting for
/// its partner at most `timeout` seconds.
fn lone(task: &str, hosts: &str, me: &str, timeout: &str) -> Child {
    spawn(&[
        "optimize",
        "--task",
        task,
        "--processes",
        "2",
        "--process",
        me,
        "--hosts",
        hosts,
        "--connect-timeout",
        timeout,
    ])
}

/// Waits for `child` at most `limit`; (success, stdout, stderr, time), or kills it
/// and fails the test.
fn wait(mut child: Child, limit: Duration, what: &str) -> (bool, String, String, Duration) {
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().expect("waits") {
            let mut out = String::new();
            let mut err = String::new();
            child
                .stdout
                .take()
                .expect("stdout")
                .read_to_string(&mut out)
                .expect("reads");
            child
                .stderr
                .take()
                .expect("stderr")
                .read_to_string(&mut err)
                .expect("reads");
            return (status.success(), out, err, start.elapsed());
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("{what} still running after {} s: a hang", limit.as_secs());
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// The output without the run's own time (`search: …; 1.234 s`).
fn untimed(out: &str) -> String {
    out.lines()
        .map(|l| match (l.starts_with("search: "), l.rfind("; ")) {
            (true, Some(i)) if l.ends_with(" s") => &l[..i],
            _ => l,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The JSON output without its `seconds`.
fn untimed_json(out: &str) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_str(out).expect("JSON");
    v.as_object_mut().expect("an object").remove("seconds");
    v
}

/// Runs process 0 (drawing its progress) and 1 of a two-process `optimize` run with
/// `args`; their outputs.
fn two_processes(args: &[&str], hosts: &str) -> [(bool, String, String, Duration); 2] {
    two_processes_with(args, hosts, &["--progress"])
}

/// Runs process 0 and 1 of a two-process run with `args` (and `extra0` on process 0
/// only); their outputs.
fn two_processes_with(
    args: &[&str],
    hosts: &str,
    extra0: &[&str],
) -> [(bool, String, String, Duration); 2] {
    let mut a1 = args.to_vec();
    a1.extend(["--processes", "2", "--process", "1", "--hosts", hosts]);
    let p1 = spawn(&a1);
    let mut a0 = args.to_vec();
    a0.extend(["--processes", "2", "--process", "0", "--hosts", hosts]);
    a0.extend(extra0);
    let p0 = spawn(&a0);
    let r0 = wait(p0, Duration::from_secs(300), "process 0");
    let r1 = wait(p1, Duration::from_secs(30), "process 1");
    [r0, r1]
}

#[test]
fn one_process_four_workers_and_two_processes_print_the_same() {
    let task = fixture("table-4.3-5dof.toml");
    let dir = scratch("same");
    let hosts = hosts(&dir, 2);
    let base = ["optimize", "--task", task.as_str()];
    let (ok, one, err) = modrob(&base);
    assert!(ok, "{err}");
    assert!(one.contains("4802 ACEF evaluations"), "{one}");

    let mut four = base.to_vec();
    four.extend(["--workers", "4"]);
    let (ok, out, err) = modrob(&four);
    assert!(ok, "{err}");
    assert_eq!(untimed(&out), untimed(&one));

    let [(ok0, out0, err0, _), (ok1, out1, err1, _)] = two_processes(&base, &hosts);
    assert!(ok0 && ok1, "{err0}\n{err1}");
    assert_eq!(untimed(&out0), untimed(&one));
    assert_eq!(out1, "", "only process 0 prints the result");
    // Process 0's progress counts every worker's configurations.
    assert!(err0.contains("4802/4802 configurations"), "{err0}");

    // The top K and the histogram, reduced in the dataflow, are the one-process ones.
    let mut json = base.to_vec();
    json.extend(["--json", "--top", "5", "--histogram", "8"]);
    let (ok, one_json, err) = modrob(&json);
    assert!(ok, "{err}");
    let one_json = untimed_json(&one_json);
    assert_eq!(one_json["top"].as_array().map(Vec::len), Some(5));
    let h = &one_json["histogram"];
    let binned: u64 = h["counts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_u64().unwrap())
        .sum();
    assert_eq!(binned + h["zero"].as_u64().unwrap(), 4802);
    let mut four = json.clone();
    four.extend(["--workers", "4", "--range", "16"]);
    let (ok, out, err) = modrob(&four);
    assert!(ok, "{err}");
    assert_eq!(untimed_json(&out), one_json);
    let [(ok0, out0, err0, _), (ok1, _, err1, _)] = two_processes(&json, &hosts);
    assert!(ok0 && ok1, "{err0}\n{err1}");
    assert_eq!(untimed_json(&out0), one_json);
    let _ = std::fs::remove_dir_all(&dir);
}

/// `enumerate` sharded prints what one process prints: RobotEnumerate's counts and
/// listing, and Liu's counts and CoBRA listing over the IMPROV modules.
#[test]
fn sharded_enumerations_print_the_one_process_output() {
    let dir = scratch("enumerate");
    let improv = format!(
        "{}/../../fixtures/modules/IMPROV/modules.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let robot_count = [
        "enumerate",
        "--links",
        "L,L,L,L",
        "--joints",
        "R,R,R,R",
        "--base",
        "FB",
        "--rule",
        "different-ends",
        "--count",
        "--json",
    ];
    let robot_list = [
        "enumerate",
        "--links",
        "L,L,L",
        "--joints",
        "R,R,R",
        "--base",
        "FB",
        "--topology",
        "serial",
        "--rule",
        "different-ends",
        "--list",
    ];
    let liu_count = [
        "enumerate",
        "--catalog",
        improv.as_str(),
        "--liu",
        "--max-dof",
        "3",
        "--count",
        "--json",
    ];
    let liu_list = [
        "enumerate",
        "--catalog",
        improv.as_str(),
        "--liu",
        "--max-dof",
        "3",
        "--list",
    ];
    for (args, two) in [
        (&robot_count[..], true),
        (&robot_list[..], false),
        (&liu_count[..], false),
        (&liu_list[..], true),
    ] {
        let (ok, one, err) = modrob(args);
        assert!(ok, "{args:?}: {err}");
        assert!(one.len() > 100, "{args:?}: {one}");
        let mut four = args.to_vec();
        four.extend(["--workers", "4", "--range", "3"]);
        let (ok, out, err) = modrob(&four);
        assert!(ok, "{four:?}: {err}");
        assert_eq!(out, one, "{four:?}");
        if two {
            let hosts = hosts(&dir, 2);
            let [(ok0, out0, err0, _), (ok1, out1, err1, _)] =
                two_processes_with(args, &hosts, &[]);
            assert!(ok0 && ok1, "{err0}\n{err1}");
            assert_eq!(out0, one, "{args:?} on two processes");
            assert_eq!(out1, "");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The slow form of the 5-DOF space: the default decided workspace check.
fn slow_task(dir: &Path, dof: usize) -> String {
    let text = std::fs::read_to_string(fixture("table-4.3-5dof.toml")).expect("fixture");
    let l = vec!["\"L\""; dof].join(", ");
    let r = vec!["\"R\""; dof].join(", ");
    let text = text
        .replace("mode = \"thesis-cap\"", "mode = \"decided\"")
        .replace("branch = \"first\"", "branch = \"best\"")
        .replace(r#"["L", "L", "L", "L", "L"]"#, &format!("[{l}]"))
        .replace(r#"["R", "R", "R", "R", "R"]"#, &format!("[{r}]"))
        .replace("dof = 5", &format!("dof = {dof}"))
        .replace("max_dof = 5", &format!("max_dof = {dof}"));
    let path = dir.join(format!("slow-{dof}.toml"));
    std::fs::write(&path, text).expect("task file");
    path.display().to_string()
}

#[test]
fn a_killed_process_stops_its_partner_within_seconds() {
    let dir = scratch("kill");
    // 6 DOF: far longer than the 3 s before the kill on any machine (the 5-DOF
    // search, halved, can end within 3 s on a quiet one)
    let task = slow_task(&dir, 6);
    for victim in ["1", "0"] {
        let hosts = hosts(&dir, 2);
        let other = if victim == "1" { "0" } else { "1" };
        let args = |me: &'static str| {
            vec![
                "optimize".to_string(),
                "--task".into(),
                task.clone(),
                "--processes".into(),
                "2".into(),
                "--process".into(),
                me.into(),
                "--hosts".into(),
                hosts.clone(),
                "--range".into(),
                "8".into(),
            ]
        };
        let a: Vec<String> = args(victim);
        let b: Vec<String> = args(other);
        let mut killed = spawn(&a.iter().map(String::as_str).collect::<Vec<_>>());
        let partner = spawn(&b.iter().map(String::as_str).collect::<Vec<_>>());
        // Well into the search (it takes tens of seconds here), then gone.
        std::thread::sleep(Duration::from_secs(3));
        assert!(
            killed.try_wait().expect("waits").is_none(),
            "process {victim} ended early"
        );
        killed.kill().expect("kills");
        let _ = killed.wait();
        let stopped = Instant::now();
        let (ok, out, err, _) = wait(partner, Duration::from_secs(20), "the partner");
        assert!(
            stopped.elapsed() < Duration::from_secs(10),
            "{:?}",
            stopped.elapsed()
        );
        assert!(!ok, "process {other} succeeded without its partner: {out}");
        assert!(
            err.contains(&format!(
                "process {other}: the run stopped because another process stopped"
            )),
            "{err}"
        );
        assert!(
            !err.contains("panicked"),
            "one clear error, not timely's panics: {err}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_run_killed_half_way_resumes_from_its_file() {
    let dir = scratch("resume");
    let task = slow_task(&dir, 4);
    let (ok, one, err) = modrob(&["optimize", "--task", &task]);
    assert!(ok, "{err}");
    let resume = dir.join("run.resume").display().to_string();
    let hosts = hosts(&dir, 2);
    let common = [
        "optimize",
        "--task",
        task.as_str(),
        "--range",
        "4",
        "--resume",
        resume.as_str(),
    ];
    let mut a0 = common.to_vec();
    a0.extend(["--processes", "2", "--process", "0", "--hosts", &hosts]);
    let mut a1 = common.to_vec();
    a1.extend(["--processes", "2", "--process", "1", "--hosts", &hosts]);
    let mut p0 = spawn(&a0);
    let p1 = spawn(&a1);
    // Kill process 0 as soon as it has written its first completed range.
    let start = Instant::now();
    while std::fs::read_to_string(&resume).map_or(0, |t| t.lines().count()) < 2 {
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no range completed"
        );
        assert!(
            p0.try_wait().expect("waits").is_none(),
            "process 0 ended before a range"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    p0.kill().expect("kills");
    let _ = p0.wait();
    let (ok1, _, err1, _) = wait(p1, Duration::from_secs(20), "process 1");
    assert!(!ok1, "process 1 went on without process 0");
    assert!(err1.contains("another process stopped"), "{err1}");
    let written = std::fs::read_to_string(&resume).expect("process 0 wrote its resume file");
    let ranges = written.lines().count() - 1;
    assert!(ranges < 686 / 4, "the run was cut short ({ranges} ranges)");
    // Started again, the run evaluates the rest and prints the one-process result,
    // from two processes or from one.
    let [(ok0, out0, err0, _), (ok1, _, err1, _)] = two_processes(&common, &hosts);
    assert!(ok0 && ok1, "{err0}\n{err1}");
    assert_eq!(
        untimed(&out0),
        untimed(&one),
        "{ranges} ranges were resumed"
    );
    let mut alone = common.to_vec();
    alone.extend(["--workers", "2"]);
    let (ok, out, err) = modrob(&alone);
    assert!(ok, "{err}");
    assert_eq!(untimed(&out), untimed(&one));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_sharding_flags_are_refused_by_name() {
    let dir = scratch("bad");
    let task = fixture("table-4.3-5dof.toml");
    let bad_hosts = dir.join("bad-hosts.txt");
    std::fs::write(&bad_hosts, "localhost:2101\nlocalhost\n").expect("file");
    let bh = bad_hosts.display().to_string();
    for (args, words) in [
        (vec!["--workers", "0"], "--workers = 0"),
        (
            vec!["--processes", "2", "--process", "0", "--hosts", bh.as_str()],
            "line 2",
        ),
        (
            vec!["--search", "ga", "--workers", "2"],
            "shard the exhaustive search",
        ),
        (vec!["--workers", "2", "--gallery", "x"], "--gallery"),
        (vec!["--workers", "2", "--range", "0"], "--range = 0"),
        (
            vec!["--search", "ga", "--top", "3"],
            "summarise the exhaustive search",
        ),
        (vec!["--top", "1000000"], "MAX_TOP"),
        (vec!["--histogram", "0"], "at least one bin"),
    ] {
        let mut all = vec!["optimize", "--task", task.as_str()];
        all.extend(args.iter().copied());
        let (ok, _, err) = modrob(&all);
        assert!(!ok, "{args:?} succeeded");
        assert!(err.contains(words), "{args:?}: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A partner that never comes: timely's own connector waits, the deadline names the
/// missing process and its address, and standard output stays empty (timely prints
/// its retries there; they are kept off it).
#[test]
fn a_missing_partner_is_named_and_standard_output_stays_empty() {
    let dir = scratch("missing");
    let task = fixture("table-4.3-5dof.toml");
    let hosts = hosts(&dir, 2);
    let addresses = addresses(&hosts);
    for (me, other) in [("1", 0), ("0", 1)] {
        let child = lone(&task, &hosts, me, "2");
        let (ok, out, err, took) = wait(child, Duration::from_secs(30), "a lone process");
        assert!(!ok, "process {me} succeeded alone: {out}");
        assert!(took < Duration::from_secs(15), "{took:?}");
        assert_eq!(out, "", "standard output is for the result only");
        assert!(
            err.contains(&format!(
                "process {me}: process {other} at {} did not connect within 2 s",
                addresses[other]
            )),
            "{err}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Two processes started with different tasks, or different worker counts, both
/// stop before any work with an error that says what differs.
#[test]
fn processes_of_different_runs_are_refused_by_name() {
    let dir = scratch("mismatch");
    let task = fixture("table-4.3-5dof.toml");
    let other_task = slow_task(&dir, 4);
    let cases: [([&str; 2], [&str; 2], &str); 2] = [
        (
            [task.as_str(), other_task.as_str()],
            ["1", "1"],
            "runs another task or space",
        ),
        ([task.as_str(), task.as_str()], ["1", "2"], "--workers"),
    ];
    for (tasks, workers, words) in cases {
        let hosts = hosts(&dir, 2);
        let args = |i: usize| {
            let me = i.to_string();
            vec![
                "optimize".to_string(),
                "--task".into(),
                tasks[i].to_string(),
                "--workers".into(),
                workers[i].to_string(),
                "--processes".into(),
                "2".into(),
                "--process".into(),
                me,
                "--hosts".into(),
                hosts.clone(),
            ]
        };
        let a1 = args(1);
        let a0 = args(0);
        let p1 = spawn(&a1.iter().map(String::as_str).collect::<Vec<_>>());
        let p0 = spawn(&a0.iter().map(String::as_str).collect::<Vec<_>>());
        let r0 = wait(p0, Duration::from_secs(30), "process 0");
        let r1 = wait(p1, Duration::from_secs(30), "process 1");
        for (i, (ok, out, err, took)) in [r0.clone(), r1.clone()].into_iter().enumerate() {
            assert!(!ok, "{words}: process {i} ran: {out}");
            assert_eq!(out, "", "{words}: process {i}");
            assert!(took < Duration::from_secs(20), "{took:?}");
            assert!(
                !err.contains("panicked"),
                "{words}: process {i}: one clear error, not timely's panics: {err}"
            );
            assert!(err.contains(&format!("process {i}: ")), "{err}");
        }
        if words == "--workers" {
            // Timely routes by worker index: a peer with another count fails the
            // receive thread of at least one side on its first message, which names
            // it; the other side may instead see its partner stop.
            assert!(
                r0.2.contains(words) || r1.2.contains(words),
                "{}\n{}",
                r0.2,
                r1.2
            );
        } else {
            assert!(
                r0.2.contains(words) && r1.2.contains(words),
                "{}\n{}",
                r0.2,
                r1.2
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A connection that is not one of the run's processes (a port scan) stops timely's
/// connector; the process says so in one line, without timely's panics.
#[test]
fn a_stray_connection_is_one_clear_error() {
    let dir = scratch("stray");
    let task = fixture("table-4.3-5dof.toml");
    let hosts = hosts(&dir, 2);
    let address = addresses(&hosts)[0].clone();
    let child = lone(&task, &hosts, "0", "20");
    // Connect as soon as process 0 listens, send nothing, and close.
    let start = Instant::now();
    while std::net::TcpStream::connect(&address).is_err() {
        assert!(start.elapsed() < Duration::from_secs(20), "never listened");
        std::thread::sleep(Duration::from_millis(20));
    }
    let (ok, out, err, took) = wait(child, Duration::from_secs(30), "process 0");
    assert!(!ok && out.is_empty(), "{out}");
    assert!(took < Duration::from_secs(15), "{took:?}");
    assert!(
        err.contains("process 0: timely's connecting thread stopped"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
