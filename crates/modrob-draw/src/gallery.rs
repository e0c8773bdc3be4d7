//! A browsable gallery of configurations: static, self-contained HTML pages
//! (`index.html`, `page-2.html`, …, [`PAGE_SIZE`] cards a page), no network and no
//! framework: each card has an inline SVG drawing, the AIM in the thesis' text form,
//! the hashed AIM (Def. 4.15), rule verdicts and scores (e.g. the ACEF Ψ of 6.4);
//! a small inline script sorts the cards by a score and filters them by text or
//! by the rules they pass.
//!
//! ```
//! use modrob_draw::gallery::{Card, Gallery, Verdict, write_gallery};
//! let dir = std::env::temp_dir().join(format!("modrob-gallery-doc-{}", std::process::id()));
//! let card = Card {
//!     title: "configuration 1".into(),
//!     drawing: "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"10\" height=\"10\"></svg>".into(),
//!     aim: "1 0 FB\n1 1 L\nR 0\n".into(),
//!     hashed: "".into(),
//!     verdicts: vec![Verdict { rule: "different-ends".into(), passed: true, applied: true }],
//!     scores: vec![("reach".into(), 2.5)],
//! };
//! let g = Gallery { title: "One robot".into(), description: "A test.".into(), cards: vec![card], sort: None };
//! let pages = write_gallery(&dir, &g).unwrap();
//! assert_eq!(pages.len(), 1);
//! let html = std::fs::read_to_string(&pages[0]).unwrap();
//! assert!(html.contains("class=\"card\"") && html.contains("<svg"));
//! std::fs::remove_dir_all(&dir).unwrap();
//! ```

use crate::error::DrawError;
use crate::picture::escape;
use crate::robot::{draw_posed, DrawOptions};
use modrob_aim::hashed::{HashedAim, TypeNumbering};
use modrob_aim::rules::BUILTIN_RULES;
use modrob_aim::{Aim, Catalog};
use modrob_kinematics::{forward_kinematics, Data, Model};
use modrob_task::preference::Preference;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Cards on one page.
pub const PAGE_SIZE: usize = 1000;

/// What a rule says of one configuration.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Verdict {
    /// The rule's name (`different-ends`, `no-collinear`, …).
    pub rule: String,
    /// Whether every link's joint pattern passes it.
    pub passed: bool,
    /// Whether the enumeration was filtered by it (then it passes by construction).
    pub applied: bool,
}

/// One configuration's card.
#[derive(Clone, Debug, PartialEq)]
pub struct Card {
    /// Heading, e.g. `configuration 12`.
    pub title: String,
    /// A standalone SVG document, inlined.
    pub drawing: String,
    /// The AIM in the thesis' text form.
    pub aim: String,
    /// The hashed AIM (Def. 4.15), printed; empty to leave out.
    pub hashed: String,
    /// Rule verdicts.
    pub verdicts: Vec<Verdict>,
    /// Named scores the cards can be sorted by (every card the same names, in
    /// the same order), e.g. `("Ψ", 0.53)`.
    pub scores: Vec<(String, f64)>,
}

/// A gallery: a title, a description and the cards in their natural order.
#[derive(Clone, Debug, PartialEq)]
pub struct Gallery {
    /// Page title.
    pub title: String,
    /// A paragraph under the title (plain text).
    pub description: String,
    /// The cards, in order (card `k` is numbered `k + 1`).
    pub cards: Vec<Card>,
    /// The initial sort: a score name, largest first; `None` for card order.
    pub sort: Option<String>,
}

/// The farthest any link's origin is from the base's in the posture of `data`.
fn reach(model: &Model, data: &Data) -> f64 {
    (0..model.link_count())
        .filter_map(|i| data.origin(i))
        .map(|o| o.norm())
        .fold(0.0, f64::max)
}

/// Makes the cards of configurations over one catalog: each drawn at its zero
/// posture (iso view, 300 × 240, labels and joint legend), with its AIM, hashed
/// AIM, the verdict of every built-in rule and its scores.
///
/// ```
/// use modrob_aim::{Aim, Catalog};
/// use modrob_draw::gallery::CardMaker;
/// let catalog = Catalog::thesis();
/// let maker = CardMaker::new(&catalog, &["different-ends".to_string()]).unwrap();
/// let aim = Aim::parse("1 0 0 FB\n1 2 0 L\n0 1 2 L\n0 0 1 L\nR R R 0").unwrap();
/// let card = maker.card(&aim, "configuration 1".into(), &[("Ψ", 0.5)]).unwrap();
/// assert_eq!(card.scores[0], ("Ψ".to_string(), 0.5));
/// assert!(card.verdicts.iter().any(|v| v.rule == "different-ends" && v.applied));
/// ```
pub struct CardMaker<'c> {
    catalog: &'c Catalog,
    numbering: TypeNumbering,
    rules: Vec<(String, Preference, bool)>,
    options: DrawOptions,
}

impl<'c> CardMaker<'c> {
    /// Cards for configurations over `catalog`; `applied` are the rules the
    /// configurations were filtered by (every built-in rule gets a verdict).
    pub fn new(catalog: &'c Catalog, applied: &[String]) -> Result<Self, DrawError> {
        let rules = BUILTIN_RULES
            .iter()
            .map(|r| {
                Preference::builtin(&[*r])
                    .map(|p| (r.to_string(), p, applied.iter().any(|a| a.trim() == *r)))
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
    /// reach (the farthest link origin from the base's at the zero posture).
    pub fn card(
        &self,
        aim: &Aim,
        title: String,
        scores: &[(&str, f64)],
    ) -> Result<Card, DrawError> {
        let model = Model::new(aim, self.catalog, 0)?;
        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, &vec![0.0; model.dof()])?;
        let drawing = draw_posed(aim, self.catalog, &model, &data, &self.options)?.to_svg();
        let hashed = HashedAim::from_aim(aim, &self.numbering)
            .map(|h| h.to_string())
            .unwrap_or_default();
        let verdicts = self
            .rules
            .iter()
            .map(|(name, p, applied)| {
                Ok(Verdict {
                    rule: name.clone(),
                    passed: p.structural_preference(self.catalog, aim)? == 1,
                    applied: *applied,
                })
            })
            .collect::<Result<_, DrawError>>()?;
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

/// Fails with [`DrawError::TooMany`] when `count` exceeds `limit`, saying `hint`.
pub fn check_limit(count: u128, limit: usize, hint: &str) -> Result<(), DrawError> {
    if count > limit as u128 {
        Err(DrawError::TooMany {
            count: count.to_string(),
            limit,
            hint: hint.to_string(),
        })
    } else {
        Ok(())
    }
}

const STYLE: &str = "body{font-family:sans-serif;margin:1.5em;color:#222;background:#f6f7f9}\
h1{font-size:1.4em;margin:0 0 .3em}\
.bar{position:sticky;top:0;background:#f6f7f9;padding:.5em 0;border-bottom:1px solid #ccc;margin-bottom:1em}\
.bar label{margin-right:1em}\
#cards{display:grid;grid-template-columns:repeat(auto-fill,minmax(260px,1fr));gap:12px}\
.card{background:#fff;border:1px solid #ccd;border-radius:6px;padding:8px}\
.card[hidden]{display:none}\
.card h2{font-size:1em;margin:0 0 4px}\
.card svg{width:100%;height:auto;display:block}\
.card pre{font-size:12px;background:#f3f3f3;padding:4px;margin:4px 0;overflow-x:auto}\
.ok{color:#1b7a1b}.no{color:#b22}.scores{font-size:13px}\
details summary{cursor:pointer;font-size:12px;color:#555}\
nav a{margin-right:.6em}";

const SCRIPT: &str = "(function(){\
var grid=document.getElementById('cards');var cards=Array.prototype.slice.call(grid.children);\
function num(c,k){return parseFloat(c.getAttribute('data-'+k));}\
function update(){\
var q=document.getElementById('q').value.trim().toLowerCase();\
var need=Array.prototype.map.call(document.querySelectorAll('input.rule:checked'),function(e){return e.value;});\
var s=document.getElementById('sort').value.split(':');var k=s[0],desc=s[1]==='desc';\
cards.sort(function(a,b){var d=num(a,k)-num(b,k);if(desc)d=-d;return d||num(a,'n')-num(b,'n');});\
var shown=0;\
cards.forEach(function(c){var fail=(c.getAttribute('data-fail')||'').split(' ');\
var ok=(!q||c.querySelector('pre.aim').textContent.toLowerCase().indexOf(q)>=0)&&need.every(function(r){return fail.indexOf(r)<0;});\
c.hidden=!ok;if(ok)shown++;grid.appendChild(c);});\
document.getElementById('shown').textContent=shown;}\
document.getElementById('q').addEventListener('input',update);\
document.getElementById('sort').addEventListener('change',update);\
Array.prototype.forEach.call(document.querySelectorAll('input.rule'),function(e){e.addEventListener('change',update);});\
update();})();";

fn page_name(k: usize) -> String {
    if k == 0 {
        "index.html".into()
    } else {
        format!("page-{}.html", k + 1)
    }
}

/// Writes the gallery's pages into `dir` (created if missing) and returns their
/// paths, `index.html` first. An empty gallery still gets an `index.html` saying so.
pub fn write_gallery(dir: &Path, gallery: &Gallery) -> Result<Vec<PathBuf>, DrawError> {
    std::fs::create_dir_all(dir).map_err(|e| DrawError::io(dir, &e))?;
    let chunks: Vec<&[Card]> = if gallery.cards.is_empty() {
        vec![&[]]
    } else {
        gallery.cards.chunks(PAGE_SIZE).collect()
    };
    let mut paths = Vec::with_capacity(chunks.len());
    for (k, chunk) in chunks.iter().enumerate() {
        let html = page(gallery, k, chunks.len(), chunk, k * PAGE_SIZE);
        let path = dir.join(page_name(k));
        std::fs::write(&path, html).map_err(|e| DrawError::io(&path, &e))?;
        paths.push(path);
    }
    Ok(paths)
}

fn page(g: &Gallery, k: usize, pages: usize, cards: &[Card], first: usize) -> String {
    let mut s = String::new();
    let _ = write!(
        s,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<h1>{}</h1>\n<p>{}</p>\n",
        escape(&g.title),
        escape(&g.title),
        escape(&g.description)
    );
    if pages > 1 {
        s.push_str("<nav>pages: ");
        for p in 0..pages {
            let lo = p * PAGE_SIZE + 1;
            let hi = ((p + 1) * PAGE_SIZE).min(g.cards.len());
            if p == k {
                let _ = write!(s, "<b>{lo}–{hi}</b> ");
            } else {
                let _ = write!(s, "<a href=\"{}\">{lo}–{hi}</a> ", page_name(p));
            }
        }
        s.push_str("</nav>\n");
    }
    let score_names: Vec<&str> = cards
        .first()
        .map(|c| c.scores.iter().map(|x| x.0.as_str()).collect())
        .unwrap_or_default();
    let rules: Vec<&str> = cards
        .first()
        .map(|c| c.verdicts.iter().map(|v| v.rule.as_str()).collect())
        .unwrap_or_default();
    s.push_str("<div class=\"bar\"><label>filter AIM text <input id=\"q\" type=\"search\" placeholder=\"e.g. FB or R R\"></label>");
    for r in &rules {
        let _ = write!(
            s,
            "<label><input type=\"checkbox\" class=\"rule\" value=\"{}\"> passes {}</label>",
            escape(r),
            escape(r)
        );
    }
    s.push_str("<label>sort <select id=\"sort\"><option value=\"n:asc\">number</option>");
    for (i, name) in score_names.iter().enumerate() {
        let selected = |desc: bool| {
            if desc && g.sort.as_deref() == Some(*name) {
                " selected"
            } else {
                ""
            }
        };
        let _ = write!(
            s,
            "<option value=\"s{i}:desc\"{}>{} (largest first)</option><option value=\"s{i}:asc\">{} (smallest first)</option>",
            selected(true),
            escape(name),
            escape(name)
        );
    }
    let _ = writeln!(
        s,
        "</select></label> <span id=\"shown\">{}</span> of {} shown</div>",
        cards.len(),
        cards.len()
    );
    s.push_str("<div id=\"cards\">\n");
    if cards.is_empty() {
        s.push_str("<p>No configurations.</p>\n");
    }
    for (i, c) in cards.iter().enumerate() {
        let n = first + i + 1;
        let fail: Vec<&str> = c
            .verdicts
            .iter()
            .filter(|v| !v.passed)
            .map(|v| v.rule.as_str())
            .collect();
        let _ = write!(
            s,
            "<div class=\"card\" id=\"c{n}\" data-n=\"{n}\" data-fail=\"{}\"",
            escape(&fail.join(" "))
        );
        for (k, (_, v)) in c.scores.iter().enumerate() {
            let _ = write!(s, " data-s{k}=\"{v}\"");
        }
        let _ = write!(s, ">\n<h2>{}</h2>\n", escape(&c.title));
        s.push_str(c.drawing.trim_end());
        s.push('\n');
        if !c.scores.is_empty() {
            let parts: Vec<String> = c
                .scores
                .iter()
                .map(|(k, v)| format!("{} = {v:.4}", escape(k)))
                .collect();
            let _ = writeln!(s, "<div class=\"scores\">{}</div>", parts.join(", "));
        }
        if !c.verdicts.is_empty() {
            s.push_str("<div class=\"scores\">");
            for v in &c.verdicts {
                let _ = write!(
                    s,
                    "<span class=\"{}\">{} {}{}</span> ",
                    if v.passed { "ok" } else { "no" },
                    if v.passed { "✓" } else { "✗" },
                    escape(&v.rule),
                    if v.applied { " (filter)" } else { "" }
                );
            }
            s.push_str("</div>\n");
        }
        let _ = writeln!(s, "<pre class=\"aim\">{}</pre>", escape(c.aim.trim_end()));
        if !c.hashed.is_empty() {
            let _ = writeln!(
                s,
                "<details><summary>hashed AIM (Def. 4.15)</summary><pre>{}</pre></details>",
                escape(c.hashed.trim_end())
            );
        }
        s.push_str("</div>\n");
    }
    s.push_str("</div>\n");
    let _ = writeln!(s, "<script>{SCRIPT}</script>\n</body>\n</html>");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn card(k: usize) -> Card {
        Card {
            title: format!("configuration {k}"),
            drawing: "<svg xmlns=\"http://www.w3.org/2000/svg\"></svg>".into(),
            aim: "1 0 FB\n1 1 L\nR 0\n".into(),
            hashed: "3 0\n".into(),
            verdicts: vec![Verdict {
                rule: "no-collinear".into(),
                passed: k.is_multiple_of(2),
                applied: false,
            }],
            scores: vec![("Ψ".into(), k as f64 / 10.0)],
        }
    }

    #[test]
    fn large_galleries_are_paged() {
        let dir = std::env::temp_dir().join(format!("modrob-gallery-test-{}", std::process::id()));
        let g = Gallery {
            title: "t".into(),
            description: "d <b>".into(),
            cards: (0..PAGE_SIZE + 5).map(card).collect(),
            sort: Some("Ψ".into()),
        };
        let pages = write_gallery(&dir, &g).unwrap();
        assert_eq!(pages.len(), 2);
        let first = std::fs::read_to_string(&pages[0]).unwrap();
        let second = std::fs::read_to_string(&pages[1]).unwrap();
        assert_eq!(first.matches("<div class=\"card\"").count(), PAGE_SIZE);
        assert_eq!(second.matches("<div class=\"card\"").count(), 5);
        assert!(second.contains("data-n=\"1005\""));
        assert!(first.contains("href=\"page-2.html\"") && second.contains("href=\"index.html\""));
        assert!(first.contains("d &lt;b&gt;"));
        assert!(first.contains("data-fail=\"no-collinear\""));
        assert!(first.contains("<option value=\"s0:desc\" selected>"));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn limits_and_unwritable_directories_are_errors() {
        let e = check_limit(4802, 1000, "add --rule different-ends").unwrap_err();
        assert!(e.to_string().contains("4802") && e.to_string().contains("--rule"));
        assert!(check_limit(1000, 1000, "").is_ok());
        let file = std::env::temp_dir().join(format!("modrob-gallery-file-{}", std::process::id()));
        std::fs::write(&file, "x").unwrap();
        let g = Gallery {
            title: "t".into(),
            description: String::new(),
            cards: vec![card(1)],
            sort: None,
        };
        let e = write_gallery(&file.join("sub"), &g).unwrap_err();
        assert!(matches!(e, DrawError::Io { .. }), "{e}");
        std::fs::remove_file(&file).unwrap();
    }
}
