//! `modrob group --link L`: a link's rotation group as a permutation group on ports.

use crate::common::{print_json, CommonArgs};
use serde_json::json;

/// Arguments of `modrob group`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The link type.
    #[arg(long, default_value = "L")]
    pub link: String,
    #[command(flatten)]
    pub common: CommonArgs,
}

/// Prints the group's elements (1-based port images) and its cycle index (Def. 3.11).
pub fn run(args: &Args) -> Result<(), String> {
    let catalog = args.common.load_catalog()?;
    let link = catalog.link(&args.link).map_err(|e| e.to_string())?;
    let group = link.rotation_group().port_group();
    let ci = group.cycle_index();
    let elements: Vec<Vec<usize>> = group.elements().iter().map(|p| p.one_based()).collect();
    if args.common.json {
        let mut sorted = elements.clone();
        sorted.sort();
        return print_json(&json!({
            "link": link.name,
            "order": group.order(),
            "elements": sorted,
            "cycle_index": ci.terms().iter().map(|t| json!({"count": t.count, "cycle_type": t.cycle_type})).collect::<Vec<_>>(),
        }));
    }
    crate::out!(
        "rotation group of link {} ({} ports): order {}",
        link.name,
        link.port_count(),
        group.order()
    )?;
    let mut perms: Vec<_> = group.elements().to_vec();
    perms.sort();
    for p in perms {
        crate::out!("  {:?}  {}", p.one_based(), p)?;
    }
    crate::out!("cycle index: {ci}")?;
    Ok(())
}
