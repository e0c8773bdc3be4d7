//! `--gallery DIR` of `modrob enumerate` and `modrob optimize`: one card per
//! configuration (drawing at the zero posture, AIM, hashed AIM, the verdict of
//! every built-in rule, scores) written by `modrob_draw::gallery`.

use modrob_aim::hashed::{HashedAim, TypeNumbering};
use modrob_aim::rules::BUILTIN_RULES;
use modrob_aim::{Aim, Catalog};
use modrob_draw::gallery::{write_gallery, Card, Gallery, Verdict};
use modrob_draw::{draw_posed, DrawOptions};
use modrob_kinematics::{forward_kinematics, Data, Model};
use modrob_task::preference::Preference;
use std::path::Path;

/// Default for `--gallery-max`: more cards than this are refused.
pub const DEFAULT_LIMIT: usize = 5000;

/// The farthest any link's origin is from the base's at the zero posture.
fn reach(model: &Model, data: &Data) -> f64 {
    (0..model.link_count())
        .filter_map(|i| data.origin(i))
        .map(|o| o.norm())
        .fold(0.0, f64::max)
}

/// Builds cards for AIMs and writes them.
pub struct CardMaker<'c> {
    catalog: &'c Catalog,
    numbering: TypeNumbering,
    rules: Vec<(String, Preference, bool)>,
    options: DrawOptions,
}

impl<'c> CardMaker<'c> {
    /// Cards for configurations over `catalog`; `applied` are the rules the
    /// configurations were filtered by (every built-in rule gets a verdict).
    pub fn new(catalog: &'c Catalog, applied: &[String]) -> Result<Self, String> {
        let rules = BUILTIN_RULES
            .iter()
            .map(|r| {
                Preference::builtin(&[*r])
                    .map(|p| (r.to_string(), p, applied.iter().any(|a| a.trim() == *r)))
                    .map_err(|e| e.to_string())
            })
            .collect::<Result<_, _>>()?;
        Ok(CardMaker {
            catalog,
            numbering: TypeNumbering::from_catalog(catalog),
            rules,
            options: DrawOptions {
                width: 300,
                height: 240,
                labels: true,
                legend: true,
                margin: 8.0,
                ..DrawOptions::default()
            },
        })
    }

    /// The card of `aim` (base link 1), titled `title`, with `scores` before its
    /// reach.
    pub fn card(&self, aim: &Aim, title: String, scores: &[(&str, f64)]) -> Result<Card, String> {
        let model = Model::new(aim, self.catalog, 0).map_err(|e| e.to_string())?;
        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, &vec![0.0; model.dof()])
            .map_err(|e| e.to_string())?;
        let drawing = draw_posed(aim, self.catalog, &model, &data, &self.options)
            .map_err(|e| e.to_string())?
            .to_svg();
        let hashed = HashedAim::from_aim(aim, &self.numbering)
            .map(|h| h.to_string())
            .unwrap_or_default();
        let verdicts = self
            .rules
            .iter()
            .map(|(name, p, applied)| {
                Ok(Verdict {
                    rule: name.clone(),
                    passed: p
                        .structural_preference(self.catalog, aim)
                        .map_err(|e| e.to_string())?
                        == 1,
                    applied: *applied,
                })
            })
            .collect::<Result<_, String>>()?;
        let mut s: Vec<(String, f64)> = scores.iter().map(|(k, v)| (k.to_string(), *v)).collect();
        s.push(("reach".into(), (reach(&model, &data) * 1e4).round() / 1e4));
        Ok(Card {
            title,
            drawing,
            aim: aim.to_text(),
            hashed,
            verdicts,
            scores: s,
        })
    }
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

/// `modrob optimize --gallery DIR`: the best `top` configurations the search found
/// (its best, a GA's final best, its final population and non-dominated set; every
/// configuration for an exhaustive search, whose Ψ are computed again for the
/// ranking), best first, each card with its Ψ (eq. 6.5).
pub fn optimize_gallery(
    dir: &Path,
    problem: &modrob_task::space::Problem,
    outcome: &modrob_task::search::SearchOutcome,
    rules: &[String],
    task: &str,
    top: usize,
) -> Result<(), String> {
    use modrob_task::space::Configuration;
    let mut found: Vec<(Configuration, f64)> = Vec::new();
    fn push(found: &mut Vec<(Configuration, f64)>, c: &Configuration, v: f64) {
        if !found.iter().any(|(x, _)| x == c) {
            found.push((c.clone(), v));
        }
    }
    if outcome.search == "exhaustive" {
        for (c, v) in modrob_task::search::exhaustive_all(problem).map_err(|e| e.to_string())? {
            push(&mut found, &c, v);
        }
    }
    for s in [&outcome.best, &outcome.final_best].into_iter().flatten() {
        push(&mut found, &s.configuration, s.fitness);
    }
    for m in &outcome.population {
        if let Some(c) = &m.configuration {
            push(&mut found, c, m.fitness);
        }
    }
    for (c, _) in &outcome.front {
        if !found.iter().any(|(x, _)| x == c) {
            let v = problem.fitness(c).map_err(|e| e.to_string())?;
            push(&mut found, c, v);
        }
    }
    found.sort_by(|a, b| b.1.total_cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
    let total = found.len();
    found.truncate(top);
    let maker = CardMaker::new(problem.acef().catalog(), rules)?;
    let cards = found
        .iter()
        .enumerate()
        .map(|(k, (c, v))| {
            let aim = problem.aim(c).map_err(|e| e.to_string())?;
            maker.card(&aim, format!("rank {}", k + 1), &[("Ψ", *v)])
        })
        .collect::<Result<Vec<_>, String>>()?;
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
