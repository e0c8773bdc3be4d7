//! `cargo xtask bench`: runs the criterion benches of `modrob-benches` (and, with
//! `--side-by-side`, the reference scripts under `benches/reference/`) and writes the
//! tables of `docs/benchmarks.md` from what it measured.
//!
//! Each area of `docs/benchmarks.md` has one generated table between the markers
//! `<!-- xtask bench: AREA -->` and `<!-- xtask bench: end -->`. A row is one piece of
//! work, keyed by the id in backticks at the end of its first cell (a criterion id, or
//! `script/figure` for a side-by-side row); a run replaces the rows it measured and
//! keeps the others, so `cargo xtask bench task` refreshes the task rows only.
//! Everything outside the markers (the method text) is written by hand.
//!
//! `--quick` runs a subset with short criterion measurement times and prints the drift
//! of every figure against the committed table without writing anything.

use serde_json::Value;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::SystemTime;

/// The usage line of `cargo xtask bench`.
pub const USAGE: &str = "usage: cargo xtask bench [--quick | --no-run] [--side-by-side] [AREA...]
  AREA: orbits enumerate canon kinematics dynamics collision task dist fc2d fc3d modules python
        (default: all; modules and python have side-by-side figures only)
  --quick         short criterion runs of a subset; report drift against docs/benchmarks.md, write nothing
  --no-run        run nothing: write the tables from the criterion results already under target/criterion
                  (from an earlier `cargo bench`; date from the files, load not recorded)
  --side-by-side  also run the reference scripts of benches/reference/ (installs GAP, nauty, Python venvs;
                  Timor's venv from ../shared/tools/timor-venv.sh)";

/// One area of `docs/benchmarks.md`: a criterion bench target and its reference scripts.
struct Area {
    /// The marker name (and, where `criterion` is true, the `cargo bench --bench` target).
    name: &'static str,
    /// Whether the area has a criterion bench of that name (the `modules` and `python`
    /// areas are side-by-side runs only).
    criterion: bool,
    /// The criterion filter of `--quick` (a regex; `None`: the whole bench).
    quick_filter: Option<&'static str>,
    /// The reference scripts under `benches/reference/` that `--side-by-side` runs.
    scripts: &'static [&'static str],
}

const AREAS: &[Area] = &[
    Area {
        name: "orbits",
        criterion: true,
        quick_filter: None,
        scripts: &["orbits.sh"],
    },
    Area {
        name: "enumerate",
        criterion: true,
        quick_filter: Some("count|star|trees"),
        scripts: &["trees.sh"],
    },
    Area {
        name: "canon",
        criterion: true,
        quick_filter: None,
        scripts: &[],
    },
    Area {
        name: "kinematics",
        criterion: true,
        quick_filter: None,
        scripts: &["kin_pinocchio.sh", "ik_many_pinocchio.sh"],
    },
    Area {
        name: "dynamics",
        criterion: true,
        quick_filter: None,
        scripts: &["dyn_pinocchio.sh"],
    },
    Area {
        name: "collision",
        criterion: true,
        quick_filter: None,
        scripts: &[],
    },
    Area {
        name: "task",
        criterion: true,
        quick_filter: Some("thesis_cap|example_6_6"),
        scripts: &[],
    },
    Area {
        name: "dist",
        criterion: true,
        quick_filter: Some("1_workers"),
        scripts: &[],
    },
    Area {
        name: "fc2d",
        criterion: true,
        quick_filter: Some("_x64/(3|8)$"),
        scripts: &[],
    },
    Area {
        name: "fc3d",
        criterion: true,
        quick_filter: None,
        scripts: &["fc3d_scipy.sh"],
    },
    Area {
        name: "modules",
        criterion: false,
        quick_filter: None,
        scripts: &["liu_timor.sh"],
    },
    Area {
        name: "python",
        criterion: false,
        quick_filter: None,
        scripts: &["py_overhead.sh"],
    },
];

/// What a criterion id measures, and which id in the same bench is its reference.
struct Known {
    id: &'static str,
    work: &'static str,
    /// `(criterion id of the reference, its name)`.
    reference: Option<(&'static str, &'static str)>,
}

const KNOWN: &[Known] = &[
    Known { id: "orbit_engine/prism_all_patterns_5_colours", work: "all 1,224,375 orbit representatives of the 5^10 colourings of the prism's ports (order-8 group), one core", reference: None },
    Known { id: "orbit_engine/prism_content_6_3_1", work: "the 106 representatives of content (6, 3, 1) (Example 4.3's kind)", reference: None },
    Known { id: "orbit_engine/prism_inventory_5_colours", work: "Pólya's pattern inventory of the prism, 5 colours (big integers)", reference: None },
    Known { id: "robot_enumerate/table_4_3_n10_stream_tuples", work: "Table 4.3, n = 10: stream all 80,707,214 pattern tuples, 1 thread", reference: None },
    Known { id: "robot_enumerate/table_4_3_n10_stream_tuples_rayon", work: "the same, `par_for_each_tuple` (rayon, 2 threads)", reference: None },
    Known { id: "robot_enumerate/table_4_3_n10_count", work: "Table 4.3, n = 10: count by the product formula", reference: None },
    Known { id: "robot_enumerate/star_5_prisms_list_aims", work: "free-flying star of 5 prisms, 4 R joints: list every distinct AIM", reference: None },
    Known { id: "robot_enumerate/star_5_prisms_setup", work: "the same: set-up (trees, specialisation, pattern tables, H(G̃) actions)", reference: None },
    Known { id: "robot_enumerate/free_trees_n18", work: "free trees, n = 18 (123,867), via the iterator", reference: None },
    Known { id: "robot_enumerate/rooted_trees_n16", work: "rooted trees, n = 16 (235,381), via the iterator", reference: None },
    Known { id: "canonical_form/random_tree/10", work: "canonical form, random tree AIM of 10 prisms", reference: None },
    Known { id: "canonical_form/random_tree/50", work: "canonical form, random tree AIM of 50 prisms", reference: None },
    Known { id: "canonical_form/random_tree/200", work: "canonical form, random tree AIM of 200 prisms", reference: None },
    Known { id: "canonical_form/prism_chain/10", work: "canonical form, chain of 10 prisms", reference: None },
    Known { id: "canonical_form/prism_chain/50", work: "canonical form, chain of 50 prisms", reference: None },
    Known { id: "canonical_form/prism_chain/200", work: "canonical form, chain of 200 prisms", reference: None },
    Known { id: "kinematics/fk_6dof", work: "FK of the 6-DOF arm `arm-6r.aim`", reference: Some(("kinematics/k/fk_6dof", "`k` 0.32 `update_transforms`")) },
    Known { id: "kinematics/fk_many_6dof_1024", work: "batch FK of 1024 postures, every link's pose into 4 × 4 rows, 1 thread", reference: Some(("kinematics/fk_loop_6dof_1024", "loop of `forward_kinematics` + the same writes")) },
    Known { id: "kinematics/fk_many_end_6dof_1024", work: "batch FK of 1024 postures, link v7's pose alone, 1 thread", reference: Some(("kinematics/fk_loop_end_6dof_1024", "loop of `end_link_kinematics` + the same writes")) },
    Known { id: "kinematics/fk_spatial_jacobian_6dof", work: "FK + spatial Jacobian (5.26)", reference: Some(("kinematics/k/fk_jacobian_6dof", "`k` 0.32 `k::jacobian` (J^E)")) },
    Known { id: "kinematics/fk_end_link_jacobian_6dof", work: "FK + end-link Jacobian J^E (5.69)", reference: Some(("kinematics/k/fk_jacobian_6dof", "`k` 0.32 `k::jacobian` (J^E)")) },
    Known { id: "kinematics/ik_position_6dof", work: "IK, a position, from the mid-range posture (tolerance 1e-5)", reference: None },
    Known { id: "kinematics/ik_pose_6dof", work: "IK, a full pose, from the mid-range posture (tolerance 1e-5)", reference: None },
    Known { id: "dynamics/rnea_arm_6dof", work: "RNEA τ(q, q̇, q̈) of the 6-DOF arm over `thesis-masses.toml`", reference: None },
    Known { id: "dynamics/gravity_arm_6dof", work: "generalized gravity g(q), the same arm", reference: None },
    Known { id: "dynamics/crba_arm_6dof", work: "CRBA M(q) (both triangles), the same arm", reference: None },
    Known { id: "dynamics/rnea_improv_6dof", work: "RNEA of the 6-DOF IMPROV assembly `improv-6dof.json`", reference: None },
    Known { id: "dynamics/gravity_improv_6dof", work: "generalized gravity, the same assembly", reference: None },
    Known { id: "dynamics/crba_improv_6dof", work: "CRBA, the same assembly", reference: None },
    Known { id: "collision/self_arm_6dof", work: "FK + self-collision check of the 6-DOF arm `arm-6r.aim` (13 bodies, 60 pairs, signed distances)", reference: None },
    Known { id: "collision/self_improv_6dof", work: "FK + self-collision check of the 6-DOF IMPROV assembly (meshes as convex hulls)", reference: None },
    Known { id: "task_optimal/exhaustive_acef_4802_5dof_table_6_2_thesis_cap_first", work: "exhaustive ACEF, 4802 5-DOF configurations × Table 6.2, `thesis-cap`, first branch", reference: None },
    Known { id: "task_optimal/exhaustive_acef_4802_5dof_table_6_2_decided_best", work: "the same, `decided`, best branch (the default)", reference: None },
    Known { id: "dist/exhaustive_4802_5dof_1_workers", work: "sharded exhaustive ACEF, 4802 5-DOF configurations × Table 6.2, `thesis-cap`, first branch, top 10 and a 16-bin histogram, 1 timely worker", reference: None },
    Known { id: "dist/exhaustive_4802_5dof_2_workers", work: "the same, 2 timely workers", reference: None },
    Known { id: "dist/exhaustive_4802_5dof_one_process_rayon", work: "the same space, the one-process search (rayon)", reference: None },
    Known { id: "task_optimal/exhaustive_example_6_6", work: "Example 6.6 exhaustive (72 configurations, decided, best)", reference: None },
    Known { id: "task_optimal/ga_example_6_6_seed_1", work: "Example 6.6, one GA run with the thesis' settings (seed 1)", reference: None },
    Known { id: "fc3d/dense_4x100", work: "3-D force closure, whole test, dense simplex (4 contacts × 100 wrenches)", reference: Some(("fc3d/clarabel_lp_4x100", "the same LP by clarabel")) },
    Known { id: "fc3d/exact_cones_4", work: "3-D force closure, exact cones (4 contacts), modrob's SOCP", reference: None },
    Known { id: "planar_c3_grid/disk_mu0.3_180^3", work: "contact modes of all 180³ grasps of C_3, disk of Example 7.14 (rayon)", reference: None },
];

/// Criterion ids that are only references of other rows, never rows themselves.
fn is_reference_only(id: &str) -> bool {
    KNOWN
        .iter()
        .any(|k| k.reference.is_some_and(|(r, _)| r == id))
}

fn describe(id: &str) -> String {
    if let Some(k) = KNOWN.iter().find(|k| k.id == id) {
        return k.work.to_string();
    }
    // Parametrised planar benches: the parameter is the number of fingers.
    if let Some(n) = id.strip_prefix("planar_force_closure/force_closure_7_31_x64/") {
        return format!("the n-finger test (7.31), 64 grasps of the ellipse, n = {n}");
    }
    if let Some(n) = id.strip_prefix("planar_force_closure/fcgraspid_x64/") {
        return format!("FCGRASPID on the same 64 grasps, n = {n}");
    }
    id.to_string()
}

/// One row of a generated table.
#[derive(Clone, Debug, PartialEq)]
struct Row {
    /// The id in backticks at the end of the work cell.
    key: String,
    /// The eight cells: work, modrob, reference tool, ratio, command, date, CPU, load.
    cells: [String; 8],
}

const HEADER: &str = "| work | modrob | reference tool | ratio | command | date | CPU | load |\n|---|---|---|---|---|---|---|---|\n";

/// What the machine is doing: the date, the CPU and the 1-minute load average.
struct Machine {
    cpu: String,
}

impl Machine {
    fn new() -> Machine {
        let info = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
        let model = info
            .lines()
            .find_map(|l| l.strip_prefix("model name"))
            .and_then(|l| l.split_once(':'))
            .map(|(_, m)| m.trim().to_string())
            .unwrap_or_else(|| "unknown CPU".to_string());
        let n = std::thread::available_parallelism().map_or(0, |n| n.get());
        Machine {
            cpu: format!("{model}, {n} cores"),
        }
    }

    fn load() -> String {
        std::fs::read_to_string("/proc/loadavg")
            .ok()
            .and_then(|s| s.split_whitespace().next().map(str::to_string))
            .unwrap_or_else(|| "?".to_string())
    }
}

/// The current UTC time as `YYYY-MM-DD HH:MM UTC` (no dependency: civil from days).
fn now_utc() -> String {
    let secs = SystemTime::now()
        .duration_since(SystemTime::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    civil(i64::try_from(secs).unwrap_or(0))
}

/// Seconds since 1970 as `YYYY-MM-DD HH:MM UTC`.
fn civil(secs: i64) -> String {
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Howard Hinnant's days-to-civil algorithm.
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02} {:02}:{:02} UTC",
        rem / 3600,
        (rem % 3600) / 60
    )
}

/// A duration in nanoseconds for people: three significant figures and a unit.
fn fmt_ns(ns: f64) -> String {
    let (v, unit) = if ns < 1e3 {
        (ns, "ns")
    } else if ns < 1e6 {
        (ns / 1e3, "µs")
    } else if ns < 1e9 {
        (ns / 1e6, "ms")
    } else {
        (ns / 1e9, "s")
    };
    if v >= 100.0 {
        format!("{v:.0} {unit}")
    } else if v >= 10.0 {
        format!("{v:.1} {unit}")
    } else {
        format!("{v:.2} {unit}")
    }
}

/// Reads back the first duration of a cell written by [`fmt_ns`] (`19.9 µs [...]`).
fn parse_ns(cell: &str) -> Option<f64> {
    let cell = cell.trim().trim_start_matches("**");
    let mut it = cell.split_whitespace();
    let v: f64 = it.next()?.replace(',', "").parse().ok()?;
    let unit = it.next()?.trim_end_matches("**");
    let scale = match unit {
        "ns" => 1.0,
        "µs" | "us" => 1e3,
        "ms" => 1e6,
        "s" => 1e9,
        _ => return None,
    };
    Some(v * scale)
}

fn fmt_ratio(r: f64) -> String {
    if r >= 100.0 {
        format!("{r:.0}×")
    } else {
        format!("{r:.2}×")
    }
}

/// The options of one `cargo xtask bench` call.
#[derive(Debug, Default)]
struct Options {
    quick: bool,
    no_run: bool,
    side_by_side: bool,
    areas: Vec<&'static Area>,
}

fn parse_args(args: &[String]) -> Result<Options, String> {
    let mut o = Options::default();
    for a in args {
        match a.as_str() {
            "--quick" => o.quick = true,
            "--no-run" => o.no_run = true,
            "--side-by-side" => o.side_by_side = true,
            s if s.starts_with('-') => return Err(format!("unknown flag `{s}`")),
            s => match AREAS.iter().find(|x| x.name == s) {
                Some(area) => o.areas.push(area),
                None => return Err(format!("unknown area `{s}`")),
            },
        }
    }
    if o.areas.is_empty() {
        o.areas = AREAS.iter().collect();
    }
    if o.no_run && (o.quick || o.side_by_side) {
        return Err("`--no-run` reads existing criterion results; it takes neither `--quick` nor `--side-by-side`".into());
    }
    Ok(o)
}

impl std::fmt::Debug for Area {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name)
    }
}

/// Runs `cargo xtask bench ARGS`.
pub fn run(root: &Path, args: &[String]) -> ExitCode {
    let opts = match parse_args(args) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("xtask bench: {e}\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    match run_opts(root, &opts) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask bench: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run_opts(root: &Path, opts: &Options) -> Result<(), String> {
    let doc_path = root.join("docs").join("benchmarks.md");
    let doc = std::fs::read_to_string(&doc_path)
        .map_err(|e| format!("cannot read {}: {e}", doc_path.display()))?;
    // Fail on a malformed page before spending minutes measuring.
    for area in &opts.areas {
        table_span(&doc, area.name)?;
    }
    let machine = Machine::new();
    let criterion_dir = criterion_dir(root)?;
    // A failing bench or script does not throw away what the others measured: its
    // rows stay as committed, each area's table is written as soon as it is measured,
    // and the run fails at the end.
    let mut measured: BTreeMap<&'static str, Vec<Row>> = BTreeMap::new();
    let mut failures = Vec::new();
    let mut doc = doc;
    for area in &opts.areas {
        let mut rows = Vec::new();
        if area.criterion {
            match run_criterion(root, &criterion_dir, area, opts, &machine) {
                Ok(r) => rows.extend(r),
                Err(e) => failures.push(e),
            }
        } else if !opts.side_by_side {
            println!(
                "== {}: side-by-side figures only; pass --side-by-side to measure them",
                area.name
            );
        }
        if opts.side_by_side {
            for script in area.scripts {
                match run_script(root, script, opts.quick, &machine) {
                    Ok(r) => rows.extend(r),
                    Err(e) => failures.push(e),
                }
            }
        }
        if !opts.quick && !rows.is_empty() {
            doc = merge_table(&doc, area.name, &rows)?;
            std::fs::write(&doc_path, &doc)
                .map_err(|e| format!("cannot write {}: {e}", doc_path.display()))?;
            println!("wrote the `{}` table of {}", area.name, doc_path.display());
        }
        measured.insert(area.name, rows);
    }
    if opts.quick {
        report_drift(&doc, &measured)?;
    }
    if failures.is_empty() {
        Ok(())
    } else {
        Err(failures.join("\nxtask bench: "))
    }
}

/// Where criterion writes its results: `$CRITERION_HOME` or `<target>/criterion`.
fn criterion_dir(root: &Path) -> Result<PathBuf, String> {
    if let Some(home) = std::env::var_os("CRITERION_HOME") {
        return Ok(PathBuf::from(home));
    }
    let out = Command::new(cargo())
        .args(["metadata", "--format-version", "1", "--no-deps"])
        .current_dir(root)
        .output()
        .map_err(|e| format!("cannot run cargo metadata: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "cargo metadata failed: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    let v: Value = serde_json::from_slice(&out.stdout)
        .map_err(|e| format!("cargo metadata printed no JSON: {e}"))?;
    let target = v["target_directory"]
        .as_str()
        .ok_or("cargo metadata names no target_directory")?;
    Ok(Path::new(target).join("criterion"))
}

fn cargo() -> String {
    std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string())
}

/// Runs one criterion bench and turns the estimates it wrote into rows.
fn run_criterion(
    root: &Path,
    criterion_dir: &Path,
    area: &Area,
    opts: &Options,
    machine: &Machine,
) -> Result<Vec<Row>, String> {
    let quick = opts.quick;
    let mut args: Vec<String> = ["bench", "-p", "modrob-benches", "--bench", area.name, "--"]
        .map(String::from)
        .to_vec();
    let mut command = format!("`cargo bench -p modrob-benches --bench {}`", area.name);
    if quick {
        args.extend(["--warm-up-time", "0.5", "--measurement-time", "1"].map(String::from));
        if let Some(f) = area.quick_filter {
            args.push(f.to_string());
        }
        command = format!("`cargo xtask bench --quick {}`", area.name);
    }
    let (start, mut date, load) = if opts.no_run {
        (
            SystemTime::UNIX_EPOCH,
            String::new(),
            "not recorded (`--no-run`)".to_string(),
        )
    } else {
        println!("== {}: cargo {}", area.name, args.join(" "));
        let start = SystemTime::now();
        let (date, load0) = (now_utc(), Machine::load());
        let status = Command::new(cargo())
            .args(&args)
            .current_dir(root)
            .status()
            .map_err(|e| format!("cannot run cargo bench: {e}"))?;
        if !status.success() {
            return Err(format!("`cargo {}` failed ({status})", args.join(" ")));
        }
        (start, date, format!("{load0}–{}", Machine::load()))
    };
    let estimates = read_estimates(criterion_dir, start)?;
    let own: Vec<(&String, &Estimate)> = estimates
        .iter()
        .filter(|(_, e)| e.bench == area.name)
        .collect();
    if opts.no_run {
        // The time the earliest of these results was written.
        let first = own.iter().map(|(_, e)| e.written).min();
        date = first.map_or_else(now_utc, |t| {
            let secs = t
                .duration_since(SystemTime::UNIX_EPOCH)
                .map_or(0, |d| d.as_secs());
            civil(i64::try_from(secs).unwrap_or(0))
        });
    }
    if own.is_empty() {
        return Err(format!(
            "no criterion results of bench `{}` written in this run under {} \
             (did the bench print any? is CRITERION_HOME or the target directory elsewhere?)",
            area.name,
            criterion_dir.display()
        ));
    }
    let mut rows = Vec::new();
    for (id, e) in &own {
        if is_reference_only(id) {
            continue;
        }
        let (reference, ratio) = match KNOWN
            .iter()
            .find(|k| k.id == id.as_str())
            .and_then(|k| k.reference)
        {
            Some((rid, name)) => match estimates.get(rid) {
                Some(r) => (
                    format!("{name}: {}", fmt_ns(r.median)),
                    fmt_ratio(r.median / e.median),
                ),
                None => (format!("{name}: not run"), "—".to_string()),
            },
            None => ("—".to_string(), "—".to_string()),
        };
        rows.push(Row {
            key: (*id).clone(),
            cells: [
                format!("{} `{id}`", describe(id)),
                format!(
                    "{} [{}, {}]",
                    fmt_ns(e.median),
                    fmt_ns(e.low),
                    fmt_ns(e.high)
                ),
                reference,
                ratio,
                command.clone(),
                date.clone(),
                machine.cpu.clone(),
                load.clone(),
            ],
        });
    }
    Ok(rows)
}

/// The bench target whose criterion group is `group` (for ids that name no bench).
fn bench_of(group: &str) -> Option<&'static str> {
    // `c.bench_function("kinematics/fk_6dof")` makes the group `kinematics/fk_6dof`.
    Some(match group.split('/').next().unwrap_or(group) {
        "orbit_engine" => "orbits",
        "robot_enumerate" => "enumerate",
        "canonical_form" => "canon",
        "kinematics" => "kinematics",
        "dynamics" => "dynamics",
        "collision" => "collision",
        "task_optimal" => "task",
        "planar_force_closure" | "planar_c3_grid" => "fc2d",
        "fc3d" => "fc3d",
        "liu_count" => "modules",
        "dist" => "dist",
        _ => return None,
    })
}

/// One criterion result: the median's point estimate and 95 % interval, in ns.
struct Estimate {
    bench: &'static str,
    /// When criterion wrote the estimate.
    written: SystemTime,
    median: f64,
    low: f64,
    high: f64,
}

/// Every `new/estimates.json` under `dir` written since `since`, by full id.
fn read_estimates(dir: &Path, since: SystemTime) -> Result<BTreeMap<String, Estimate>, String> {
    let mut out = BTreeMap::new();
    if !dir.is_dir() {
        return Err(format!(
            "no criterion results: {} does not exist",
            dir.display()
        ));
    }
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let entries =
            std::fs::read_dir(&d).map_err(|e| format!("cannot list {}: {e}", d.display()))?;
        for entry in entries.flatten() {
            let p = entry.path();
            if p.is_dir() {
                if p.file_name().is_some_and(|n| n == "new") {
                    if let Some((id, e)) = read_one(&p, since)? {
                        out.insert(id, e);
                    }
                } else if p.file_name() != Some(std::ffi::OsStr::new("report")) {
                    stack.push(p);
                }
            }
        }
    }
    Ok(out)
}

fn read_one(new: &Path, since: SystemTime) -> Result<Option<(String, Estimate)>, String> {
    let (bj, ej) = (new.join("benchmark.json"), new.join("estimates.json"));
    let written = match std::fs::metadata(&ej).and_then(|m| m.modified()) {
        Ok(t) if t >= since => t,
        _ => return Ok(None),
    };
    let read = |p: &Path| -> Result<Value, String> {
        let s =
            std::fs::read_to_string(p).map_err(|e| format!("cannot read {}: {e}", p.display()))?;
        serde_json::from_str(&s)
            .map_err(|e| format!("{} is not criterion's JSON: {e}", p.display()))
    };
    let (b, e) = (read(&bj)?, read(&ej)?);
    let id = b["full_id"]
        .as_str()
        .ok_or_else(|| format!("{} has no full_id", bj.display()))?
        .to_string();
    let group = b["group_id"].as_str().unwrap_or("").to_string();
    let m = &e["median"];
    let num = |v: &Value, what: &str| {
        v.as_f64()
            .ok_or_else(|| format!("{} has no {what}", ej.display()))
    };
    let bench = bench_of(&group).unwrap_or("");
    Ok(Some((
        id,
        Estimate {
            bench,
            written,
            median: num(&m["point_estimate"], "median.point_estimate")?,
            low: num(&m["confidence_interval"]["lower_bound"], "median interval")?,
            high: num(&m["confidence_interval"]["upper_bound"], "median interval")?,
        },
    )))
}

/// Runs one reference script with `BENCH_JSON` and turns its figures into rows.
fn run_script(
    root: &Path,
    script: &str,
    quick: bool,
    machine: &Machine,
) -> Result<Vec<Row>, String> {
    let path = root.join("benches").join("reference").join(script);
    let json =
        std::env::temp_dir().join(format!("modrob-bench-{}-{script}.json", std::process::id()));
    let _ = std::fs::remove_file(&json);
    let mut cmd = Command::new("bash");
    cmd.arg(&path).current_dir(root).env("BENCH_JSON", &json);
    let shown = match (script, quick) {
        ("orbits.sh", _) => {
            cmd.env("ORBITS_GAP_VARIANTS", "\"forall_permuted\"");
            "`ORBITS_GAP_VARIANTS='\"forall_permuted\"' bash benches/reference/orbits.sh`"
                .to_string()
        }
        ("trees.sh", true) => {
            cmd.args(["18", "20"]).env("TREES_CALLGRIND", "0");
            "`bash benches/reference/trees.sh 18 20`".to_string()
        }
        ("trees.sh", false) => {
            cmd.args(["18", "22"]);
            "`bash benches/reference/trees.sh 18 22`".to_string()
        }
        ("kin_pinocchio.sh", true) => {
            cmd.arg("50000");
            "`bash benches/reference/kin_pinocchio.sh 50000`".to_string()
        }
        ("fc3d_scipy.sh", true) => {
            cmd.env("SCIPY_REPEATS", "2");
            "`SCIPY_REPEATS=2 bash benches/reference/fc3d_scipy.sh`".to_string()
        }
        ("dyn_pinocchio.sh" | "py_overhead.sh", true) => {
            cmd.arg("20000");
            format!("`bash benches/reference/{script} 20000`")
        }
        ("liu_timor.sh", true) => {
            cmd.arg("1");
            "`bash benches/reference/liu_timor.sh 1`".to_string()
        }
        _ => format!("`bash benches/reference/{script}`"),
    };
    println!("== side by side: {shown}");
    let (date, load0) = (now_utc(), Machine::load());
    let status = cmd
        .status()
        .map_err(|e| format!("cannot run {}: {e}", path.display()))?;
    if !status.success() {
        return Err(format!("{} failed ({status})", path.display()));
    }
    let load = format!("{load0}–{}", Machine::load());
    let text = std::fs::read_to_string(&json)
        .map_err(|e| format!("{script} wrote no figures to {}: {e}", json.display()))?;
    let _ = std::fs::remove_file(&json);
    let v: Value = serde_json::from_str(&text)
        .map_err(|e| format!("{script} wrote figures that are not JSON: {e}"))?;
    script_rows(
        script,
        &v,
        &Stamp {
            shown,
            date,
            cpu: machine.cpu.clone(),
            load,
        },
    )
}

/// Where and when a side-by-side run was made: the last four cells of its rows.
struct Stamp {
    /// The command, as shown in the table.
    shown: String,
    date: String,
    cpu: String,
    load: String,
}

/// The rows of the figures `v` that `script` wrote (its `BENCH_JSON`).
fn script_rows(script: &str, v: &Value, stamp: &Stamp) -> Result<Vec<Row>, String> {
    let f = |v: &Value, what: &str| -> Result<f64, String> {
        v.as_f64()
            .ok_or_else(|| format!("{script}: no number `{what}` in its figures"))
    };
    let row = |key: String, work: String, modrob_ns: f64, reference: String, ref_ns: f64| Row {
        key: key.clone(),
        cells: [
            format!("{work} `{key}`"),
            fmt_ns(modrob_ns),
            format!("{reference}: {}", fmt_ns(ref_ns)),
            fmt_ratio(ref_ns / modrob_ns),
            stamp.shown.clone(),
            stamp.date.clone(),
            stamp.cpu.clone(),
            stamp.load.clone(),
        ],
    };
    let mut rows = Vec::new();
    match script {
        "fc3d_scipy.sh" => {
            let n = f(&v["grasps"], "grasps")?;
            let agree = f(&v["verdicts_identical"], "verdicts_identical")?;
            let scipy = format!(
                "scipy {} `linprog(highs)`, LP only",
                v["scipy_version"].as_str().unwrap_or("?")
            );
            let tail = format!(
                "{n:.0} random grasps, verdicts identical {agree:.0}/{n:.0}, max |Δz| {:.1e}",
                f(&v["max_dz"], "max_dz")?
            );
            rows.push(row(
                "fc3d_scipy/median".into(),
                format!("3-D force closure, whole dense test; median over {tail} of the per-grasp median"),
                f(&v["modrob_median_s"], "modrob_median_s")? * 1e9,
                scipy.clone(),
                f(&v["scipy_median_s"], "scipy_median_s")? * 1e9,
            ));
            rows.push(row(
                "fc3d_scipy/minimum".into(),
                "the same, per-grasp minimum".into(),
                f(&v["modrob_min_s"], "modrob_min_s")? * 1e9,
                scipy,
                f(&v["scipy_min_s"], "scipy_min_s")? * 1e9,
            ));
        }
        "orbits.sh" => {
            let gap = format!("GAP {}", v["gap_version"].as_str().unwrap_or("?"));
            let modrob = f(&v["modrob_wall_s"], "modrob_wall_s")? * 1e9;
            for var in v["variants"].as_array().into_iter().flatten() {
                let name = var["variant"].as_str().unwrap_or("?");
                rows.push(row(
                    format!("orbits/{name}"),
                    format!(
                        "all {} orbit representatives of 5^10 prism colourings, wall (modrob best of 5)",
                        var["orbits"]
                    ),
                    modrob,
                    format!("{gap} `{name}`"),
                    f(&var["wall_s"], "wall_s")? * 1e9,
                ));
            }
        }
        "trees.sh" => {
            for r in v["rows"].as_array().into_iter().flatten() {
                let n = f(&r["n"], "n")?;
                rows.push(row(
                    format!("trees/n{n:.0}"),
                    format!("free trees, n = {n:.0} ({} trees), best of 3", r["trees"]),
                    f(&r["modrob_s"], "modrob_s")? * 1e9,
                    "nauty `gentreeg -u` (process)".into(),
                    f(&r["gentreeg_s"], "gentreeg_s")? * 1e9,
                ));
            }
        }
        "kin_pinocchio.sh" => {
            let pv = v["pinocchio_version"].as_str().unwrap_or("?");
            let m = &v["modrob"];
            for (what, field) in [("FK", "fk"), ("FK + spatial Jacobian", "fk_jacobian")] {
                let mo = f(&m[field], field)?;
                if v["pinocchio_cpp"].is_object() {
                    rows.push(row(
                        format!("kin_pinocchio/cpp_{field}"),
                        format!("{what} of `arm-6r.aim`, median of 7 rounds"),
                        mo,
                        format!("Pinocchio {pv} C++"),
                        f(&v["pinocchio_cpp"][field], field)?,
                    ));
                }
                rows.push(row(
                    format!("kin_pinocchio/python_{field}"),
                    format!("{what}, same run"),
                    mo,
                    format!("Pinocchio {pv} from Python"),
                    f(&v["pinocchio_python"][field], field)?,
                ));
                rows.push(row(
                    format!("kin_pinocchio/k_{field}"),
                    format!("{what}, same run"),
                    mo,
                    "`k` 0.32".into(),
                    f(&v["k"][field], field)?,
                ));
            }
        }
        "ik_many_pinocchio.sh" => {
            let pin = format!(
                "Pinocchio {} Jacobians + numpy DLS step, from Python",
                v["pinocchio_version"].as_str().unwrap_or("?")
            );
            for r in v["rows"].as_array().into_iter().flatten() {
                let robot = r["robot"].as_str().unwrap_or("?");
                let name = Path::new(robot)
                    .file_stem()
                    .and_then(|s| s.to_str())
                    .unwrap_or(robot)
                    .to_string();
                let (m, p) = (&r["modrob"], &r["pinocchio"]);
                let cases = f(&r["cases"], "cases")?;
                let conv = |x: &Value, who: &str| -> Result<String, String> {
                    Ok(format!(
                        "{who} {:.0}/{cases:.0} converged in {:.1} it",
                        f(&x["converged"], "converged")?,
                        f(&x["iterations_per_solve"], "iterations_per_solve")?
                    ))
                };
                rows.push(row(
                    format!("ik_many/{name}_solve"),
                    format!(
                        "stacked IK of `{name}.aim` ({:.0} DOF) from the zero posture, per solve; {}, {}",
                        f(&r["dof"], "dof")?,
                        conv(m, "modrob")?,
                        conv(p, "Pinocchio")?
                    ),
                    f(&m["ns_per_solve"], "ns_per_solve")?,
                    pin.clone(),
                    f(&p["ns_per_solve"], "ns_per_solve")?,
                ));
                rows.push(row(
                    format!("ik_many/{name}_iteration"),
                    "the same, per iteration".into(),
                    f(&m["ns_per_iteration"], "ns_per_iteration")?,
                    pin.clone(),
                    f(&p["ns_per_iteration"], "ns_per_iteration")?,
                ));
            }
        }
        "dyn_pinocchio.sh" => {
            let pv = v["pinocchio_version"].as_str().unwrap_or("?");
            for r in v["rows"].as_array().into_iter().flatten() {
                let (robot, call) = (
                    r["robot"].as_str().unwrap_or("?"),
                    r["call"].as_str().unwrap_or("?"),
                );
                let what = match robot {
                    "arm" => "the 6-DOF arm over `thesis-masses.toml`",
                    "improv" => "the 6-DOF IMPROV assembly `improv-6dof.json`",
                    other => other,
                };
                let modrob = f(&r["modrob"], "modrob")?;
                if !r["cpp"].is_null() {
                    rows.push(row(
                        format!("dyn_pinocchio/cpp_{robot}_{call}"),
                        format!("`{call}` of {what}, median of 7 rounds"),
                        modrob,
                        format!("Pinocchio {pv} C++"),
                        f(&r["cpp"], "cpp")?,
                    ));
                }
                rows.push(row(
                    format!("dyn_pinocchio/python_{robot}_{call}"),
                    format!("`{call}` of {what}, same run"),
                    modrob,
                    format!("Pinocchio {pv} from Python"),
                    f(&r["python"], "python")?,
                ));
            }
        }
        "liu_timor.sh" => {
            let repeats = f(&v["repeats"], "repeats")?;
            for c in v["cases"].as_array().into_iter().flatten() {
                let db = c["db"].as_str().unwrap_or("?");
                let args = c["args"]
                    .as_object()
                    .ok_or("liu_timor.sh: a case without args")?;
                let rules = args
                    .iter()
                    .map(|(k, x)| format!("{k}={x}"))
                    .collect::<Vec<_>>()
                    .join(" ");
                let slug = args
                    .iter()
                    .map(|(k, x)| {
                        // `max_links_between_joints` → `maxlbj`: unambiguous for Timor's rules.
                        let mut words = k.split('_');
                        let mut short: String =
                            words.next().unwrap_or("").chars().take(3).collect();
                        short.extend(words.filter_map(|w| w.chars().next()));
                        format!("{short}{x}")
                    })
                    .collect::<Vec<_>>()
                    .join("_");
                let n = f(&c["count"], "count")?;
                rows.push(row(
                    format!("liu/{db}_{slug}_count"),
                    format!(
                        "Liu's rules on {db}, {rules}: count {n:.0} assemblies (whole release run; Timor in a running Python), best of {repeats:.0}"
                    ),
                    f(&c["modrob_count_s"], "modrob_count_s")? * 1e9,
                    "Timor-python `len(Science2019(...))`".into(),
                    f(&c["count_s"], "count_s")? * 1e9,
                ));
                if !c["modrob_count_in_process_s"].is_null() {
                    rows.push(row(
                        format!("liu/{db}_{slug}_count_in_process"),
                        "the same count in-process: `LiuRules::space` + `LiuSpace::count` over the database already read (criterion bench `modules`, median)"
                            .into(),
                        f(&c["modrob_count_in_process_s"], "modrob_count_in_process_s")? * 1e9,
                        "Timor-python `len(Science2019(...))`".into(),
                        f(&c["count_s"], "count_s")? * 1e9,
                    ));
                }
                if !c["list_s"].is_null() {
                    rows.push(row(
                        format!("liu/{db}_{slug}_list"),
                        "the same, list every assembly (modrob: CoBRA JSON lines to /dev/null)"
                            .into(),
                        f(&c["modrob_list_s"], "modrob_list_s")? * 1e9,
                        "Timor-python, iterate `Science2019(...)`".into(),
                        f(&c["list_s"], "list_s")? * 1e9,
                    ));
                }
            }
        }
        "py_overhead.sh" => {
            let pv = v["pinocchio_version"].as_str().unwrap_or("?");
            let cpu = &v["cpu_ns_per_call"];
            let pin = f(&cpu["pinocchio_fk"], "pinocchio_fk")?;
            for (key, what) in [
                ("modrob_fk", "`Model.fk(q)` → (7, 4, 4) array"),
                ("modrob_fk_link", "`Model.fk(q, link=7)` → (4, 4) array"),
            ] {
                rows.push(row(
                    format!("py_overhead/{key}"),
                    format!("{what}, per call from Python, process CPU time, median of 7 rounds (issue #16: ratio ≥ 0.5×)"),
                    f(&cpu[key], key)?,
                    format!("`pinocchio.forwardKinematics` {pv}"),
                    pin,
                ));
            }
            let n = f(&v["postures"], "postures")?;
            let secs = &v["seconds_1e5"];
            for (many, lp, what, call) in [
                (
                    "fk_many",
                    "fk_loop",
                    "`Model.fk_many(Q)` → (N, 7, 4, 4)",
                    "m.fk(q)",
                ),
                (
                    "fk_many_out",
                    "fk_loop",
                    "`Model.fk_many(Q, out=buf)` into a reused (N, 7, 4, 4) array",
                    "m.fk(q)",
                ),
                (
                    "fk_many_link",
                    "fk_loop_link",
                    "`Model.fk_many(Q, link=7)` → (N, 4, 4)",
                    "m.fk(q, link=7)",
                ),
                (
                    "fk_many_link_out",
                    "fk_loop_link",
                    "`Model.fk_many(Q, link=7, out=buf)` into a reused (N, 4, 4) array",
                    "m.fk(q, link=7)",
                ),
            ] {
                // Figures from before `out=` have no such rows.
                if secs[many].is_null() {
                    continue;
                }
                rows.push(row(
                    format!("py_overhead/{many}"),
                    format!("{what} over N = {n:.0} postures, per posture, median of 5 rounds (issue #16: ratio ≥ 20×)"),
                    f(&secs[many], many)? * 1e9 / n,
                    format!("the Python loop `[{call} for q in Q]`"),
                    f(&secs[lp], lp)? * 1e9 / n,
                ));
            }
        }
        other => return Err(format!("no reader for the figures of {other}")),
    }
    Ok(rows)
}

/// The byte range of the table of `area` (between its two markers) in `doc`.
fn table_span(doc: &str, area: &str) -> Result<(usize, usize), String> {
    let open = format!("<!-- xtask bench: {area} -->\n");
    let start = doc.find(&open).ok_or_else(|| {
        format!("docs/benchmarks.md has no marker `<!-- xtask bench: {area} -->`")
    })? + open.len();
    let end = doc[start..]
        .find("<!-- xtask bench: end -->")
        .ok_or_else(|| format!("docs/benchmarks.md: the table `{area}` has no end marker"))?
        + start;
    Ok((start, end))
}

/// The rows of the committed table of `area`.
fn parse_table(doc: &str, area: &str) -> Result<Vec<Row>, String> {
    let (s, e) = table_span(doc, area)?;
    let mut rows = Vec::new();
    for line in doc[s..e].lines().skip(2) {
        let cells: Vec<String> = line
            .trim()
            .trim_matches('|')
            .split('|')
            .map(|c| c.trim().to_string())
            .collect();
        let Ok(cells) = <[String; 8]>::try_from(cells) else {
            return Err(format!(
                "docs/benchmarks.md, table `{area}`: a row without eight cells: {line}"
            ));
        };
        let key = cells[0]
            .rsplit('`')
            .nth(1)
            .ok_or_else(|| {
                format!("docs/benchmarks.md, table `{area}`: a row without an id: {line}")
            })?
            .to_string();
        rows.push(Row { key, cells });
    }
    Ok(rows)
}

/// `doc` with the rows of `area` replaced by `new` where their keys match.
fn merge_table(doc: &str, area: &str, new: &[Row]) -> Result<String, String> {
    let mut rows = parse_table(doc, area)?;
    for n in new {
        match rows.iter_mut().find(|r| r.key == n.key) {
            Some(r) => *r = n.clone(),
            None => rows.push(n.clone()),
        }
    }
    let mut table = HEADER.to_string();
    for r in &rows {
        let _ = writeln!(table, "| {} |", r.cells.join(" | "));
    }
    let (s, e) = table_span(doc, area)?;
    Ok(format!("{}{table}{}", &doc[..s], &doc[e..]))
}

/// Prints each measured figure beside the committed one.
fn report_drift(doc: &str, measured: &BTreeMap<&'static str, Vec<Row>>) -> Result<(), String> {
    println!(
        "\n{:<72} {:>12} {:>12} {:>8}",
        "id", "committed", "now", "drift"
    );
    let mut large = 0;
    for (area, rows) in measured {
        let committed = parse_table(doc, area)?;
        for r in rows {
            let now = parse_ns(&r.cells[1]);
            let old = committed
                .iter()
                .find(|c| c.key == r.key)
                .and_then(|c| parse_ns(&c.cells[1]));
            match (old, now) {
                (Some(o), Some(n)) => {
                    let d = (n / o - 1.0) * 100.0;
                    let mark = if d.abs() > 20.0 {
                        large += 1;
                        " !"
                    } else {
                        ""
                    };
                    println!(
                        "{:<72} {:>12} {:>12} {:>+7.1}%{mark}",
                        r.key,
                        fmt_ns(o),
                        fmt_ns(n),
                        d
                    );
                }
                (None, Some(n)) => println!("{:<72} {:>12} {:>12}", r.key, "(none)", fmt_ns(n)),
                _ => println!("{:<72} (no figure)", r.key),
            }
        }
    }
    println!(
        "\n{large} figure(s) moved by more than 20 % (quick runs are short: read them as a smoke test, \
         and the load average beside the committed figure); nothing written"
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every criterion group of a bench file is read back into that file's area
    /// (a group missing from [`bench_of`] left the `dist` table empty).
    #[test]
    fn every_benchmark_group_has_its_area() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../benches/benches");
        let mut seen = 0;
        for e in std::fs::read_dir(dir).unwrap() {
            let path = e.unwrap().path();
            let stem = path.file_stem().unwrap().to_string_lossy().to_string();
            let src = std::fs::read_to_string(&path).unwrap();
            for part in src.split("benchmark_group(\"").skip(1) {
                let group = &part[..part.find('"').unwrap()];
                assert_eq!(
                    bench_of(group),
                    Some(stem.as_str()),
                    "group `{group}` of {stem}.rs"
                );
                seen += 1;
            }
        }
        assert!(seen >= 8, "{seen} groups");
    }

    #[test]
    fn durations_round_trip() {
        for ns in [316.0, 19_850.0, 694e6, 8.7e9] {
            let back = parse_ns(&fmt_ns(ns)).unwrap();
            assert!((back / ns - 1.0).abs() < 0.01, "{ns} -> {back}");
        }
    }

    #[test]
    fn flags_and_areas_are_checked() {
        assert!(parse_args(&["--fast".into()])
            .unwrap_err()
            .contains("--fast"));
        assert!(parse_args(&["nope".into()]).unwrap_err().contains("nope"));
        let o = parse_args(&["--quick".into(), "task".into()]).unwrap();
        assert!(o.quick && o.areas.len() == 1);
        assert!(parse_args(&["--no-run".into(), "--quick".into()]).is_err());
    }

    #[test]
    fn tables_merge_by_key() {
        let doc = format!("x\n<!-- xtask bench: task -->\n{HEADER}<!-- xtask bench: end -->\ny\n");
        let row = |k: &str, t: &str| Row {
            key: k.into(),
            cells: [
                format!("w `{k}`"),
                t.into(),
                "—".into(),
                "—".into(),
                "c".into(),
                "d".into(),
                "cpu".into(),
                "1.0–2.0".into(),
            ],
        };
        let doc = merge_table(&doc, "task", &[row("a", "1 ms"), row("b", "2 ms")]).unwrap();
        let doc = merge_table(&doc, "task", &[row("a", "3 ms")]).unwrap();
        let rows = parse_table(&doc, "task").unwrap();
        assert_eq!(rows, vec![row("a", "3 ms"), row("b", "2 ms")]);
        assert!(doc.starts_with("x\n") && doc.ends_with("y\n"));
        assert!(table_span(&doc, "fc2d").is_err());
    }

    /// Every script's reader, on figures in the shape the script writes.
    #[test]
    fn every_script_has_a_reader() {
        let stamp = Stamp {
            shown: "`c`".into(),
            date: "d".into(),
            cpu: "cpu".into(),
            load: "1–2".into(),
        };
        let samples: &[(&str, &str, &[&str])] = &[
            (
                "ik_many_pinocchio.sh",
                r#"{"pinocchio_version": "4.1.0", "rows": [{"robot": "fixtures/aims/hexapod-18.aim", "dof": 18, "cases": 50,
                   "pinocchio": {"converged": 50, "iterations_per_solve": 18.1, "ns_per_solve": 3046000.0, "ns_per_iteration": 168700.0},
                   "modrob": {"converged": 50, "iterations_per_solve": 12.0, "ns_per_solve": 81500.0, "ns_per_iteration": 6790.0}}]}"#,
                &["ik_many/hexapod-18_solve", "ik_many/hexapod-18_iteration"],
            ),
            (
                "dyn_pinocchio.sh",
                r#"{"pinocchio_version": "4.1.0", "rows": [
                   {"robot": "arm", "call": "rnea", "modrob": 470.0, "cpp": 959.0, "python": 1680.0, "python_minus_overhead": 945.0},
                   {"robot": "improv", "call": "crba", "modrob": 650.0, "cpp": null, "python": 1220.0, "python_minus_overhead": 627.0}]}"#,
                &[
                    "dyn_pinocchio/cpp_arm_rnea",
                    "dyn_pinocchio/python_arm_rnea",
                    "dyn_pinocchio/python_improv_crba",
                ],
            ),
            (
                "liu_timor.sh",
                r#"{"repeats": 3, "cases": [
                   {"db": "IMPROV", "args": {"min_dof": 1, "max_dof": 3}, "count": 16, "count_s": 0.018, "list_s": 0.02, "count_only": false,
                    "modrob_count_s": 0.0095, "modrob_list_s": 0.013},
                   {"db": "IMPROV", "args": {"min_dof": 0, "max_dof": 8}, "count": 65576985620, "count_s": 0.19, "list_s": null, "count_only": true,
                    "modrob_count_s": 0.0168, "modrob_count_in_process_s": 0.00002, "modrob_list_s": null}]}"#,
                &[
                    "liu/IMPROV_maxd3_mind1_count",
                    "liu/IMPROV_maxd3_mind1_list",
                    "liu/IMPROV_maxd8_mind0_count",
                    "liu/IMPROV_maxd8_mind0_count_in_process",
                ],
            ),
            (
                "py_overhead.sh",
                r#"{"pinocchio_version": "4.1.0", "ns_per_call": {"pinocchio_fk": 1260.0, "modrob_fk": 2040.0, "modrob_fk_link": 1800.0},
                   "cpu_ns_per_call": {"pinocchio_fk": 489.0, "modrob_fk": 815.0, "modrob_fk_link": 711.0}, "cpu_fraction": 0.5, "postures": 100000,
                   "seconds_1e5": {"fk_many": 0.115, "fk_loop": 0.373, "fk_many_link": 0.078, "fk_loop_link": 0.356,
                                   "fk_many_out": 0.09, "fk_many_link_out": 0.02}}"#,
                &[
                    "py_overhead/modrob_fk",
                    "py_overhead/modrob_fk_link",
                    "py_overhead/fk_many",
                    "py_overhead/fk_many_out",
                    "py_overhead/fk_many_link",
                    "py_overhead/fk_many_link_out",
                ],
            ),
        ];
        for (script, json, keys) in samples {
            let v: Value = serde_json::from_str(json).unwrap();
            let rows = script_rows(script, &v, &stamp).unwrap();
            let got: Vec<&str> = rows.iter().map(|r| r.key.as_str()).collect();
            assert_eq!(&got, keys, "{script}");
            for r in &rows {
                assert!(
                    r.cells[0].ends_with(&format!("`{}`", r.key)),
                    "{:?}",
                    r.cells
                );
                assert!(parse_ns(&r.cells[1]).is_some(), "{:?}", r.cells);
                assert!(r.cells[3].ends_with('×'), "{:?}", r.cells);
            }
        }
        // 3046 µs against 81.5 µs.
        let v: Value = serde_json::from_str(samples[0].1).unwrap();
        assert_eq!(
            script_rows("ik_many_pinocchio.sh", &v, &stamp).unwrap()[0].cells[3],
            "37.37×"
        );
        // A missing figure is named, not read as zero.
        let bad: Value = serde_json::from_str(
            r#"{"pinocchio_version": "4", "rows": [{"robot": "a", "call": "rnea", "cpp": null}]}"#,
        )
        .unwrap();
        assert!(script_rows("dyn_pinocchio.sh", &bad, &stamp)
            .unwrap_err()
            .contains("modrob"));
        for area in AREAS {
            for script in area.scripts {
                assert!(
                    !script_rows(script, &Value::Null, &stamp)
                        .err()
                        .unwrap_or_default()
                        .contains("no reader"),
                    "{script} has no reader"
                );
            }
        }
    }

    #[test]
    fn dates_are_civil() {
        assert_eq!(civil(0), "1970-01-01 00:00 UTC");
        assert_eq!(civil(951_782_400), "2000-02-29 00:00 UTC");
        assert_eq!(civil(1_797_500_000), "2026-12-17 09:33 UTC");
        assert_eq!(now_utc().len(), "2026-12-17 10:05 UTC".len());
    }
}
