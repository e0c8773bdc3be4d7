//! `modrob aim show|canon|equiv`: assembly incidence matrices (thesis 4.2).
//!
//! - `show FILE [--hashed]`: the eAIM (Def. 4.5), its EV-list (Def. 5.7) and, with
//!   `--hashed`, the hashed AIM (Def. 4.15) under the numbering of `--link-types` /
//!   `--joint-types` (catalog order by default).
//! - `canon FILE`: the canonical form (Defs. 4.10, 4.12), in the text form.
//! - `equiv A B`: `equivalent` or `not equivalent`; exit 0 either way.
//!
//! FILE is an AIM in the text form of `modrob_aim::text`; `-` reads stdin.

use crate::common::{print_json, CommonArgs};
use modrob_aim::hashed::{HashedAim, TypeNumbering};
use modrob_aim::{Aim, Catalog, TypeName};
use serde_json::json;
use std::path::{Path, PathBuf};

/// Arguments of `modrob aim`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(subcommand)]
    pub command: AimCommand,
}

/// The `modrob aim` subcommands.
#[derive(clap::Subcommand, Debug)]
pub enum AimCommand {
    /// Print an AIM: the matrix, the EV-list (Def. 5.7) and with --hashed the hashed AIM (Def. 4.15).
    Show {
        /// The AIM in text form (`-` for stdin).
        file: PathBuf,
        /// Also print the hashed AIM.
        #[arg(long)]
        hashed: bool,
        /// Link types in hash order, Type-0 first (eq. 4.13); default: catalog order.
        #[arg(long, value_delimiter = ',')]
        link_types: Option<Vec<TypeName>>,
        /// Joint types in hash order, Type-0 first (eq. 4.13); default: catalog order.
        #[arg(long, value_delimiter = ',')]
        joint_types: Option<Vec<TypeName>>,
        #[command(flatten)]
        common: CommonArgs,
    },
    /// The canonical form of a tree-structured AIM (Defs. 4.10, 4.12), in text form.
    Canon {
        /// The AIM in text form (`-` for stdin).
        file: PathBuf,
        #[command(flatten)]
        common: CommonArgs,
    },
    /// Whether two AIMs are equivalent (Defs. 4.10, 4.12).
    Equiv {
        /// The first AIM.
        a: PathBuf,
        /// The second AIM.
        b: PathBuf,
        #[command(flatten)]
        common: CommonArgs,
    },
}

/// Reads and validates an AIM file; errors name the file, the row and the column.
fn load(path: &Path, catalog: &Catalog) -> Result<Aim, String> {
    let text = crate::common::read_input(path)?;
    let aim = Aim::parse(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    aim.validate(catalog)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(aim)
}

/// Runs `modrob aim …`.
pub fn run(args: &Args) -> Result<(), String> {
    match &args.command {
        AimCommand::Show {
            file,
            hashed,
            link_types,
            joint_types,
            common,
        } => {
            let catalog = common.load_catalog()?;
            let aim = load(file, &catalog)?;
            let default = TypeNumbering::from_catalog(&catalog);
            let numbering = TypeNumbering::new(
                link_types.as_deref().unwrap_or(default.link_types()),
                joint_types.as_deref().unwrap_or(default.joint_types()),
            )
            .map_err(|e| e.to_string())?;
            show(&aim, *hashed, &numbering, common.json)
        }
        AimCommand::Canon { file, common } => {
            let catalog = common.load_catalog()?;
            let aim = load(file, &catalog)?;
            let canon = aim.canonical_form(&catalog).map_err(|e| e.to_string())?;
            if common.json {
                return print_json(&aim_json(&canon));
            }
            crate::out!("{}", canon.to_text().trim_end())
        }
        AimCommand::Equiv { a, b, common } => {
            let catalog = common.load_catalog()?;
            let (a, b) = (load(a, &catalog)?, load(b, &catalog)?);
            let eq = a.is_equivalent(&b, &catalog).map_err(|e| e.to_string())?;
            if common.json {
                return print_json(&json!({ "equivalent": eq }));
            }
            crate::out!("{}", if eq { "equivalent" } else { "not equivalent" })
        }
    }
}

/// The AIM as JSON: link and joint types, the 1-based port matrix, and keyed
/// orientations when any end has one.
fn aim_json(aim: &Aim) -> serde_json::Value {
    let mut v = json!({
        "links": aim.link_types(),
        "joints": aim.joint_types(),
        "matrix": aim.matrix(),
    });
    if aim.has_orientations() {
        let orient: Vec<Vec<Option<usize>>> = (0..aim.link_count())
            .map(|i| {
                (0..aim.joint_count())
                    .map(|j| aim.entry(i, j).and_then(|e| e.orientation).map(|s| s + 1))
                    .collect()
            })
            .collect();
        v["orientations"] = json!(orient);
    }
    v
}

fn show(aim: &Aim, hashed: bool, numbering: &TypeNumbering, as_json: bool) -> Result<(), String> {
    // The hashed AIM has no place for keyed orientations; say so only when asked.
    let h = HashedAim::from_aim(aim, numbering);
    if as_json {
        let mut v = aim_json(aim);
        v["hashed"] = match &h {
            Ok(h) => json!(h.matrix()),
            Err(_) if !hashed => serde_json::Value::Null,
            Err(e) => return Err(e.to_string()),
        };
        v["link_numbering"] = json!(numbering.link_types());
        v["joint_numbering"] = json!(numbering.joint_types());
        v["ev_list"] = json!(aim
            .ev_list()
            .lists
            .iter()
            .map(|l| l.iter().map(|(i, j)| [i + 1, j + 1]).collect::<Vec<_>>())
            .collect::<Vec<_>>());
        return print_json(&v);
    }
    crate::out!(
        "eAIM, {} links × {} joints{}:",
        aim.link_count(),
        aim.joint_count(),
        if aim.is_homogeneous() {
            " (homogeneous)"
        } else {
            ""
        }
    )?;
    crate::out!("{}", aim.to_text().trim_end())?;
    if hashed {
        let h = h.map_err(|e| e.to_string())?;
        let names = |v: &[TypeName]| {
            v.iter()
                .enumerate()
                .map(|(i, n)| format!("{n}={i}"))
                .collect::<Vec<_>>()
                .join(" ")
        };
        crate::out!(
            "\nhashed AIM (Def. 4.15, h = (p·N_e + j)·N_v + l; links {}; joints {}):",
            names(numbering.link_types()),
            names(numbering.joint_types())
        )?;
        crate::out!("{}", h.to_string().trim_end())?;
    }
    crate::out!("\nEV-list (Def. 5.7): {}", aim.ev_list())
}
