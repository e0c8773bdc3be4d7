//! Regeneration of `docs/thesis/`: every page is computed by the library crates.
//!
//! Each submodule contributes pages through a `pages()` function; [`all_pages`]
//! lists them. A page is Markdown; the tables put the computed value beside the
//! printed one and mark misprints (see `../shared/docs/errata.md`).

use std::path::Path;
use std::process::ExitCode;

mod chapter3;
mod chapter4_aim;
mod chapter5;
mod chapter6;
mod chapter7;
mod figures;
mod manipulation;
mod section4_3;
mod section4_4;
mod zheng_qian;

/// The 1-based port of the fixed base FB that the thesis' robots stand on: the
/// mounting port RobotEnumerate uses for an inventory on FB (port 1 if none is set).
fn mounting_port(c: &modrob_aim::Catalog) -> usize {
    modrob_aim::enumerate::Inventory::new(&[], &[], Some("FB"))
        .mounting_port(c)
        .ok()
        .flatten()
        .map_or(1, |p| p + 1)
}

/// One generated file under `docs/thesis/`.
pub struct Page {
    /// File name relative to `docs/thesis/`.
    pub name: String,
    /// Full Markdown content.
    pub content: String,
}

/// Every page, in a fixed order.
fn all_pages() -> Result<Vec<Page>, String> {
    let mut pages = Vec::new();
    pages.extend(chapter3::pages()?);
    pages.extend(chapter4_aim::pages()?);
    pages.extend(section4_3::pages()?);
    pages.extend(section4_4::pages()?);
    pages.extend(chapter5::pages()?);
    pages.extend(chapter6::pages()?);
    pages.extend(chapter7::pages()?);
    pages.extend(manipulation::pages()?);
    pages.extend(zheng_qian::pages()?);
    pages.extend(figures::pages()?);
    Ok(pages)
}

/// Writes the pages (or, with `check`, compares them with what is committed).
pub fn run(root: &Path, check: bool) -> ExitCode {
    let pages = match all_pages() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("xtask thesis: {e}");
            return ExitCode::FAILURE;
        }
    };
    let dir = root.join("docs").join("thesis");
    let mut stale = Vec::new();
    let files: Vec<(std::path::PathBuf, &String)> = pages
        .iter()
        .map(|p| (dir.join(&p.name), &p.content))
        .collect();
    for (path, content) in files {
        if check {
            match std::fs::read_to_string(&path) {
                Ok(old) if &old == content => {}
                Ok(_) => stale.push(format!(
                    "{} differs from what the code computes",
                    path.display()
                )),
                Err(e) => stale.push(format!("{}: {e}", path.display())),
            }
        } else {
            let parent = path
                .parent()
                .map(std::path::Path::to_path_buf)
                .unwrap_or_else(|| dir.clone());
            if let Err(e) =
                std::fs::create_dir_all(&parent).and_then(|_| std::fs::write(&path, content))
            {
                eprintln!("xtask thesis: cannot write {}: {e}", path.display());
                return ExitCode::FAILURE;
            }
            println!("wrote {}", path.display());
        }
    }
    if stale.is_empty() {
        if check {
            println!("xtask thesis --check: {} pages up to date", pages.len());
        }
        ExitCode::SUCCESS
    } else {
        for s in &stale {
            eprintln!("xtask thesis --check: {s}");
        }
        eprintln!("run `cargo xtask thesis` and commit docs/thesis/");
        ExitCode::FAILURE
    }
}
