//! `modrob patterns --link L --joints R,H`: distinct joint assembly patterns (4.1).

use crate::common::{big_json, print_json, CommonArgs};
use modrob_aim::patterns::{CountMethod, Labelling, PatternRequest};
use serde_json::json;

/// The most patterns `--list` prints (and holds: the list is gathered before
/// printing).
pub const MAX_LISTED: u64 = modrob_aim::patterns::MAX_LISTED_PATTERNS;

/// Arguments of `modrob patterns`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The link type.
    #[arg(long, default_value = "L")]
    pub link: String,
    /// The joints, comma separated (e.g. `R,H` or `R,R`).
    #[arg(long, default_value = "R,H", value_delimiter = ',')]
    pub joints: Vec<String>,
    /// Treat every joint as distinct (as on a link of a serial chain).
    #[arg(long)]
    pub labelled: bool,
    /// Attach P joints in keyed orientations too (Remark of 4.2); R_l joints always are.
    #[arg(long)]
    pub keyed_p: bool,
    /// List one representative per distinct pattern.
    #[arg(long)]
    pub list: bool,
    #[command(flatten)]
    pub common: CommonArgs,
}

/// Counts (Pólya, or Burnside over the keyed orientations) and optionally lists.
pub fn run(args: &Args) -> Result<(), String> {
    let catalog = args.common.load_catalog()?;
    if args.link.trim().is_empty() {
        return Err("--link: the link type's name is empty".into());
    }
    if let Some(i) = args.joints.iter().position(|j| j.trim().is_empty()) {
        return Err(format!(
            "--joints: joint {} of {} has an empty name; name a joint type of the catalog",
            i + 1,
            args.joints.len()
        ));
    }
    let link = catalog.link(&args.link).map_err(|e| e.to_string())?;
    let joints = args
        .joints
        .iter()
        .map(|j| catalog.joint(j.trim()))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| e.to_string())?;
    let labelling = if args.labelled {
        Labelling::Labelled
    } else {
        Labelling::Identical
    };
    let request = PatternRequest::with_keyed_prismatic(link, joints, labelling, args.keyed_p)
        .map_err(|e| e.to_string())?;
    let count = request.count();
    let method = match count.method {
        CountMethod::Polya => "polya",
        CountMethod::Burnside => "burnside (keyed orientations, 4.1.3)",
    };
    if args.list && count.distinct > num_bigint::BigUint::from(MAX_LISTED) {
        return Err(format!(
            "{} distinct patterns exceed the listing limit of {MAX_LISTED}; omit --list for the count",
            count.distinct
        ));
    }
    let reps: Option<Vec<_>> = if args.list {
        Some(
            request
                .representatives()
                .map_err(|e| e.to_string())?
                .collect(),
        )
    } else {
        None
    };
    let names: Vec<&str> = request.joints().iter().map(|j| j.name.as_str()).collect();
    if args.common.json {
        let mut out = json!({
            "link": link.name,
            "joints": names,
            "labelled": args.labelled,
            "distinct": big_json(&count.distinct),
            "placements": big_json(&count.placements),
            "method": method,
        });
        if let Some(reps) = &reps {
            out["representatives"] = json!(reps
                .iter()
                .map(|p| p.ports.iter().map(|x| x + 1).collect::<Vec<_>>())
                .collect::<Vec<_>>());
            if request.uses_orientations() {
                out["orientations"] = json!(reps
                    .iter()
                    .map(|p| p
                        .orientations
                        .iter()
                        .map(|o| o.map(|s| s + 1))
                        .collect::<Vec<_>>())
                    .collect::<Vec<_>>());
            }
        }
        return print_json(&out);
    }
    crate::out!(
        "link {}, joints {} ({}): {} distinct patterns, {} placements with symmetry ignored [{method}]",
        link.name,
        names.join(","),
        if args.labelled { "labelled" } else { "identical joints of a type" },
        count.distinct,
        count.placements
    )?;
    if let Some(reps) = reps {
        for (i, p) in reps.iter().enumerate() {
            let cells: Vec<String> = names
                .iter()
                .zip(p.ports.iter().zip(&p.orientations))
                .map(|(n, (port, o))| match o {
                    Some(s) => format!("{n}@{}/{}", port + 1, s + 1),
                    None => format!("{n}@{}", port + 1),
                })
                .collect();
            crate::out!("  {:>4}  {}", i + 1, cells.join("  "))?;
        }
    }
    Ok(())
}
