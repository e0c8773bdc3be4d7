//! A small progress bar on stderr for long searches (`modrob optimize`): it draws
//! the [`Progress`] a search reports through its [`Observer`] (thesis 6.5: the
//! evaluations of the ACEF are the long part). Drawing never changes a result.

use modrob_task::search::{Observer, Progress};
use std::io::Write as _;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Width of the bar in characters.
const WIDTH: usize = 30;

/// Least time between two redraws.
const REDRAW: Duration = Duration::from_millis(100);

/// A progress bar on stderr: `label [#####·····] 45% 2150/4802 configurations, best Ψ 2.3486, 1.2 s`.
pub struct Bar {
    label: Mutex<String>,
    start: Instant,
    /// When the bar was last drawn and how wide the line was.
    last: Mutex<(Option<Instant>, usize)>,
}

impl Bar {
    /// A bar that starts now, each line prefixed with `label`.
    pub fn new(label: impl Into<String>) -> Self {
        Bar {
            label: Mutex::new(label.into()),
            start: Instant::now(),
            last: Mutex::new((None, 0)),
        }
    }

    /// Changes the label (a new round of the same work, e.g. a DOF escalation step).
    pub fn set_label(&self, label: impl Into<String>) {
        if let Ok(mut l) = self.label.lock() {
            *l = label.into();
        }
    }

    /// The current label.
    fn label(&self) -> String {
        self.label.lock().map(|l| l.clone()).unwrap_or_default()
    }

    /// The line drawn for `p` after `elapsed`.
    pub fn line(&self, p: &Progress, elapsed: Duration) -> String {
        let label = self.label();
        let frac = if p.total == 0 {
            1.0
        } else {
            (p.done as f64 / p.total as f64).clamp(0.0, 1.0)
        };
        let filled = (frac * WIDTH as f64).round() as usize;
        format!(
            "{} [{}{}] {:3.0}% {}/{} {}, best Ψ {:.4}, {:.1} s",
            label,
            "#".repeat(filled),
            "·".repeat(WIDTH - filled),
            frac * 100.0,
            p.done,
            p.total,
            p.unit,
            p.best,
            elapsed.as_secs_f64()
        )
    }

    /// The line drawn for `done` of `total` `unit` after `elapsed`, for work that has
    /// no best value to show (`modrob enumerate` preparing its trees).
    pub fn plain_line(&self, done: u64, total: u64, unit: &str, elapsed: Duration) -> String {
        let frac = if total == 0 {
            1.0
        } else {
            (done as f64 / total as f64).clamp(0.0, 1.0)
        };
        let filled = (frac * WIDTH as f64).round() as usize;
        let label = self.label();
        format!(
            "{} [{}{}] {:3.0}% {done}/{total} {unit}, {:.1} s",
            label,
            "#".repeat(filled),
            "·".repeat(WIDTH - filled),
            frac * 100.0,
            elapsed.as_secs_f64()
        )
    }

    /// Draws [`Bar::plain_line`] for `done` of `total`, at most every 100 ms (and at
    /// the end).
    pub fn plain(&self, done: u64, total: u64, unit: &str) {
        let Ok(mut last) = self.last.lock() else {
            return;
        };
        let now = Instant::now();
        let due = last.0.is_none_or(|t| now.duration_since(t) >= REDRAW);
        if !due && done < total {
            return;
        }
        let line = self.plain_line(done, total, unit, now.duration_since(self.start));
        let width = line.chars().count();
        let pad = last.1.saturating_sub(width);
        eprint!("\r{line}{}", " ".repeat(pad));
        let _ = std::io::stderr().flush();
        *last = (Some(now), width.max(last.1));
    }

    /// Erases the bar's line.
    pub fn finish(&self) {
        if let Ok(last) = self.last.lock() {
            if last.1 > 0 {
                eprint!("\r{}\r", " ".repeat(last.1));
                let _ = std::io::stderr().flush();
            }
        }
    }
}

impl Observer for Bar {
    fn progress(&self, p: Progress) {
        let Ok(mut last) = self.last.lock() else {
            return;
        };
        let now = Instant::now();
        let due = last.0.is_none_or(|t| now.duration_since(t) >= REDRAW);
        if !due && p.done < p.total {
            return;
        }
        let line = self.line(&p, now.duration_since(self.start));
        let width = line.chars().count();
        let pad = last.1.saturating_sub(width);
        eprint!("\r{line}{}", " ".repeat(pad));
        let _ = std::io::stderr().flush();
        *last = (Some(now), width.max(last.1));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_line_shows_the_fraction_done() {
        let bar = Bar::new("ga");
        let p = Progress {
            done: 5,
            total: 11,
            unit: "generations",
            best: 2.34856,
            evaluations: 20,
        };
        let line = bar.line(&p, Duration::from_millis(1500));
        assert!(line.starts_with("ga ["), "{line}");
        assert!(
            line.contains(" 45% 5/11 generations, best Ψ 2.3486, 1.5 s"),
            "{line}"
        );
        assert_eq!(line.matches('#').count(), 14);
        let plain = bar.plain_line(3, 12, "tree shapes", Duration::from_millis(2500));
        assert!(plain.contains(" 25% 3/12 tree shapes, 2.5 s"), "{plain}");
        let full = bar.line(&Progress { done: 11, ..p }, Duration::ZERO);
        assert!(full.contains("100%") && !full.contains('·'), "{full}");
    }
}
