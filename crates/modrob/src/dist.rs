//! `modrob optimize --search exhaustive` sharded over threads and processes
//! (`--workers W`, `--processes N --process I --hosts FILE`, `--resume FILE`): the
//! flags, and the call into `modrob-dist`. Every process of a run is started with
//! the same task, catalog and `--workers`; process 0 prints the result.

use crate::common::read_input;
use modrob_aim::Catalog;
use modrob_dist::{Cluster, Plan, Sharded};
use modrob_task::search::summary::SummaryShape;
use modrob_task::search::Observer;
use modrob_task::space::Problem;
use modrob_task::spec::TaskFile;
use std::path::PathBuf;
use std::sync::Arc;

/// The flags that shard a search (see `modrob-dist`).
#[derive(clap::Args, Debug, Default)]
pub struct DistArgs {
    /// Worker threads per process (timely's -w); every process of a run needs the same.
    #[arg(long, value_name = "W")]
    pub workers: Option<usize>,
    /// Processes of the run (timely's -n); each is started with --process I.
    #[arg(long, value_name = "N", requires = "hosts")]
    pub processes: Option<usize>,
    /// This process's index, 0 to N − 1 (timely's -p); process 0 prints the result.
    #[arg(long, value_name = "I", requires = "processes")]
    pub process: Option<usize>,
    /// Timely's hosts file: line i + 1 is process i's host:port.
    #[arg(long, value_name = "FILE", requires = "processes")]
    pub hosts: Option<PathBuf>,
    /// Process 0's file of completed ranges: read when it exists (those ranges are
    /// not evaluated again) and appended to as ranges complete.
    #[arg(long, value_name = "FILE")]
    pub resume: Option<PathBuf>,
    /// Configurations per range (each range is one message to process 0 and one
    /// line of the resume file).
    #[arg(long, value_name = "N", default_value_t = modrob_dist::tolerance::DEFAULT_RANGE)]
    pub range: u64,
    /// Seconds a process waits for the others to connect.
    #[arg(long, value_name = "SECONDS", default_value_t = modrob_dist::tolerance::CONNECT_TIMEOUT.as_secs())]
    pub connect_timeout: u64,
}

impl DistArgs {
    /// Whether the search is sharded (any of the flags but the defaults given).
    pub fn sharded(&self) -> bool {
        self.workers.is_some() || self.processes.is_some() || self.resume.is_some()
    }
}

/// The cluster the flags describe, for a run that every process describes by
/// `description` (its fingerprint is checked in the roll call, the run's first
/// dataflow), with timely's connection reports and thread panics kept off the
/// command's output ([`modrob_dist::quiet_timely`]: standard output holds the result,
/// a failure is one error).
pub fn cluster(d: &DistArgs, description: &[u8]) -> Result<Cluster, String> {
    let processes = d.processes.unwrap_or(1);
    let process = d.process.unwrap_or(0);
    let workers = d.workers.unwrap_or(1);
    let hosts = match &d.hosts {
        Some(path) if processes > 1 => {
            let name = path.display().to_string();
            modrob_dist::parse_hosts(&read_input(path)?, processes, &name)
                .map_err(|e| e.to_string())?
        }
        _ => Vec::new(),
    };
    let cluster = Cluster {
        workers,
        processes,
        process,
        hosts,
        fingerprint: modrob_dist::fingerprint(description),
        connect_timeout: std::time::Duration::from_secs(d.connect_timeout),
    };
    cluster.validate().map_err(|e| e.to_string())?;
    modrob_dist::quiet_timely();
    Ok(cluster)
}

/// The exhaustive search of `args`' task, sharded as its flags say; `None` on every
/// process but process 0.
pub fn exhaustive(
    args: &crate::optimize::Args,
    shape: SummaryShape,
    observer: Arc<dyn Observer + Send + Sync>,
) -> Result<Option<Sharded>, String> {
    let d = &args.dist;
    // What every process must agree on: the task file's and the catalog's bytes,
    // the search and the cut.
    let mut description = Vec::new();
    match &args.task {
        Some(p) => description.extend(read_input(p)?.into_bytes()),
        None => description.extend(b"Example 6.6"),
    }
    description.push(0);
    match &args.common.catalog {
        Some(p) => description.extend(read_input(p)?.into_bytes()),
        None => description.extend(b"thesis catalog"),
    }
    description.extend(
        format!(
            "\0{:?}\0{:?}\0{}\0{}\0{}",
            args.search, args.seed, d.range, shape.top, shape.bins
        )
        .bytes(),
    );
    let cluster = cluster(d, &description)?;
    let fingerprint = cluster.fingerprint;
    // Every worker builds its own problem from one copy of the task and catalog
    // that lives as long as the process (the workers are threads of it).
    let catalog: &'static Catalog = Box::leak(Box::new(args.common.load_catalog()?));
    let (mut file, _) = crate::evaluate::load_task(args.task.as_ref())?;
    file.with_search(args.search.as_deref(), args.seed)
        .map_err(|e| e.to_string())?;
    let file: &'static TaskFile = Box::leak(Box::new(file));
    let make = move || Problem::new(file.acef(catalog)?, &file.structure);
    let run = format!("modrob optimize --search exhaustive, task {fingerprint:016x}");
    let plan = Plan {
        range: d.range,
        resume: d.resume.clone(),
    };
    modrob_dist::exhaustive(&cluster, make, &run, shape, &plan, observer).map_err(|e| e.to_string())
}
