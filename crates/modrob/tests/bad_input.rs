//! The bad-input corpus (`tests/bad_input/*.toml`): every case runs the built
//! `modrob` with its arguments under a memory cap and a time limit, and checks the
//! exit code and that the message names what is wrong (and, for answers that were
//! once silently wrong, the right verdict).
//!
//! A case file:
//!
//! ```toml
//! what = "one line: what the case is about"
//! args = ["patterns", "--link", "L", "--joints", "{dir}/x.toml"]   # {dir}: the case's scratch folder, {root}: the workspace's
//! stdin = "text fed to standard input"          # optional
//! exit = 1                                      # 0 success, 1 user error, 2 usage
//! stderr = ["substring", "another"]             # each must appear in stderr
//! stdout = ["substring"]                        # each must appear in stdout
//! not_stdout = ["substring"]                    # none may appear in stdout
//! memory_mib = 1024                             # address-space cap (default 1024)
//! seconds = 60                                  # wall-clock limit (default 60)
//! [files]                                       # written into {dir} before the run
//! "x.toml" = "file content"
//! ```
//!
//! The memory cap is the process's own accounting: the run is `ulimit -v` under
//! `sh`, so an allocation past it fails and the case fails with it.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Case {
    what: String,
    args: Vec<String>,
    stdin: Option<String>,
    exit: i32,
    #[serde(default)]
    stderr: Vec<String>,
    #[serde(default)]
    stdout: Vec<String>,
    #[serde(default)]
    not_stdout: Vec<String>,
    memory_mib: Option<u64>,
    seconds: Option<u64>,
    #[serde(default)]
    files: std::collections::BTreeMap<String, String>,
}

/// Runs one case; returns what went wrong, if anything.
fn run_case(path: &Path, scratch: &Path) -> Result<(), String> {
    let text = std::fs::read_to_string(path).map_err(|e| e.to_string())?;
    let case: Case = toml::from_str(&text).map_err(|e| format!("bad case file: {e}"))?;
    let dir = scratch.join(path.file_stem().unwrap_or_default());
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    for (name, content) in &case.files {
        std::fs::write(dir.join(name), content).map_err(|e| e.to_string())?;
    }
    let d = dir.display().to_string();
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let args: Vec<String> = case
        .args
        .iter()
        .map(|a| a.replace("{dir}", &d).replace("{root}", root))
        .collect();
    let kib = case.memory_mib.unwrap_or(1024) * 1024;
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {kib} && exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_modrob"))
        .args(&args)
        .current_dir(&dir)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| e.to_string())?;
    let mut stdin = child.stdin.take().expect("piped");
    let input = case.stdin.clone().unwrap_or_default();
    let feeder = std::thread::spawn(move || {
        let _ = stdin.write_all(input.as_bytes());
    });
    let limit = Duration::from_secs(case.seconds.unwrap_or(60));
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().map_err(|e| e.to_string())? {
            break s;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            return Err(format!("{}: still running after {limit:?}", case.what));
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let _ = feeder.join();
    let out = child.wait_with_output().map_err(|e| e.to_string())?;
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let mut faults = Vec::new();
    if status.code() != Some(case.exit) {
        faults.push(format!("exit {:?}, expected {}", status.code(), case.exit));
    }
    for s in &case.stderr {
        if !stderr.contains(s.as_str()) {
            faults.push(format!("stderr lacks {s:?}"));
        }
    }
    for s in &case.stdout {
        if !stdout.contains(s.as_str()) {
            faults.push(format!("stdout lacks {s:?}"));
        }
    }
    for s in &case.not_stdout {
        if stdout.contains(s.as_str()) {
            faults.push(format!("stdout has {s:?}"));
        }
    }
    if faults.is_empty() {
        Ok(())
    } else {
        let cut = |s: &str| s.chars().take(2000).collect::<String>();
        Err(format!(
            "{}: {}\n  args: {args:?}\n  stdout: {}\n  stderr: {}",
            case.what,
            faults.join("; "),
            cut(&stdout),
            cut(&stderr)
        ))
    }
}

#[test]
fn every_bad_input_case() {
    let corpus = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/bad_input");
    let mut cases: Vec<PathBuf> = std::fs::read_dir(&corpus)
        .expect("the corpus folder")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    cases.sort();
    assert!(!cases.is_empty(), "no cases in {}", corpus.display());
    let scratch = std::env::temp_dir().join(format!("modrob-bad-input-{}", std::process::id()));
    let failures: Vec<String> = cases
        .iter()
        .filter_map(|p| {
            run_case(p, &scratch).err().map(|e| {
                format!(
                    "{}: {e}",
                    p.file_name().unwrap_or_default().to_string_lossy()
                )
            })
        })
        .collect();
    let _ = std::fs::remove_dir_all(&scratch);
    assert!(
        failures.is_empty(),
        "{} of {} bad-input cases failed:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}
