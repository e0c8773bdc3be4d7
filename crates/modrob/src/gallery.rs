//! `--gallery DIR` of `modrob enumerate` and `modrob optimize`: the cards
//! (`modrob_draw::gallery::CardMaker`) of the configurations to show, written by
//! `modrob_draw::gallery`.

use modrob_aim::Catalog;
use modrob_draw::gallery::{write_gallery, Card, CardMaker, Gallery};
use std::path::Path;

/// Default for `--gallery-max`: more cards than this are refused.
pub const DEFAULT_LIMIT: usize = 5000;

/// The card maker for configurations over `catalog` filtered by the rules `applied`.
pub fn card_maker<'c>(catalog: &'c Catalog, applied: &[String]) -> Result<CardMaker<'c>, String> {
    CardMaker::new(catalog, applied).map_err(|e| e.to_string())
}

/// Writes `gallery` into `dir` and says so on stderr (stdout may carry JSON).
pub fn write(dir: &Path, gallery: &Gallery) -> Result<(), String> {
    let pages = write_gallery(dir, gallery).map_err(|e| e.to_string())?;
    eprintln!(
        "modrob: wrote a gallery of {} configurations in {} ({} page{})",
        gallery.cards.len(),
        pages
            .first()
            .map_or_else(|| dir.display().to_string(), |p| p.display().to_string()),
        pages.len(),
        if pages.len() == 1 { "" } else { "s" }
    );
    Ok(())
}

/// `modrob optimize --gallery DIR`: the best `top` configurations the search kept
/// (`SearchOutcome::ranked`), best first, each card with its Ψ (eq. 6.5).
pub fn optimize_gallery(
    dir: &Path,
    problem: &modrob_task::space::Problem,
    outcome: &modrob_task::search::SearchOutcome,
    rules: &[String],
    task: &str,
    top: usize,
) -> Result<(), String> {
    let mut found = outcome.ranked(problem).map_err(|e| e.to_string())?;
    let total = found.len();
    found.truncate(top);
    let maker = card_maker(problem.acef().catalog(), rules)?;
    let cards = found
        .iter()
        .enumerate()
        .map(|(k, (c, v))| {
            let aim = problem.aim(c).map_err(|e| e.to_string())?;
            maker
                .card(&aim, format!("rank {}", k + 1), &[("Ψ", *v)])
                .map_err(|e| e.to_string())
        })
        .collect::<Result<Vec<Card>, String>>()?;
    let description = format!(
        "modrob optimize (thesis Ch. 6): the {} best of {total} configurations the {} search evaluated and kept, on {task}; Ψ = Φ·μ (6.5), best first. Drawn at the zero posture (iso view, base dark).",
        cards.len(),
        outcome.search
    );
    write(
        dir,
        &Gallery {
            title: "modrob optimize".into(),
            description,
            cards,
            sort: Some("Ψ".into()),
        },
    )
}
