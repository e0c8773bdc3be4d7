//! Progress bars on stderr for long work (`modrob optimize`, `modrob enumerate`),
//! drawn by indicatif: the [`Progress`] a search reports through its [`Observer`]
//! (thesis 6.5: the evaluations of the ACEF are the long part) and plain counts of
//! work done. Drawing never changes a result.
//!
//! indicatif hides a bar whose stderr is not a terminal; `--progress` asks for one
//! anyway (a log, a pipe, a test), so that case draws through [`PlainLines`], a
//! [`TermLike`] that writes each redraw as a carriage return and the line.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle, TermLike};
use modrob_task::search::{Observer, Progress};
use std::io::{IsTerminal, Write as _};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Width of the bar in characters.
const WIDTH: usize = 30;

/// Least time between two redraws (the last, at 100 %, is always drawn).
const REDRAW: Duration = Duration::from_millis(100);

/// The line: `label [#####·····]  45% 2150/4802 configurations, best Ψ 2.3486, 1.2 s`
/// (the message carries the unit, the best value and the time).
const TEMPLATE: &str = "{prefix} [{bar:30}] {percent:>3}% {pos}/{len} {msg}";

/// A progress bar on stderr: the terminal when stderr is one, else plain lines.
pub struct Bar {
    bar: ProgressBar,
    /// Where to draw, set on the first update (a bar drawn at creation would show
    /// `100% 0/0` before the work has a size).
    target: Mutex<Option<ProgressDrawTarget>>,
    /// When the bar was last updated.
    last: Mutex<Option<Instant>>,
    /// Least time between two redraws.
    every: Duration,
    start: Instant,
}

impl Bar {
    /// A bar that starts now, each line prefixed with `label`, drawn on stderr.
    pub fn new(label: impl Into<String>) -> Self {
        let target = if std::io::stderr().is_terminal() {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::term_like(Box::new(PlainLines::stderr()))
        };
        Bar::to(label, target, REDRAW)
    }

    /// A bar drawn to `target`, redrawn at most once per `every`.
    fn to(label: impl Into<String>, target: ProgressDrawTarget, every: Duration) -> Self {
        let style = ProgressStyle::with_template(TEMPLATE)
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("#·");
        debug_assert_eq!(TEMPLATE.matches(&format!("bar:{WIDTH}")).count(), 1);
        let bar =
            ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::hidden()).with_style(style);
        bar.set_prefix(label.into());
        Bar {
            bar,
            target: Mutex::new(Some(target)),
            last: Mutex::new(None),
            every,
            start: Instant::now(),
        }
    }

    /// Sets `done` of `total` with `message`, drawing from the first update on.
    fn update(&self, done: u64, total: u64, message: String) {
        let Ok(mut last) = self.last.lock() else {
            return;
        };
        let now = Instant::now();
        if last.is_some_and(|t| now.duration_since(t) < self.every) && done < total {
            return;
        }
        *last = Some(now);
        self.bar.set_length(total);
        self.bar.set_position(done);
        self.bar.set_message(message);
        if let Some(target) = self.target.lock().ok().and_then(|mut t| t.take()) {
            self.bar.set_draw_target(target);
        }
        // indicatif rate-limits redraws on position changes by itself; this bar
        // already has (and must draw the last update, at 100 %)
        self.bar.tick();
    }

    /// Changes the label (a new round of the same work, e.g. a DOF escalation step).
    pub fn set_label(&self, label: impl Into<String>) {
        self.bar.set_prefix(label.into());
    }

    /// Seconds since the bar started, as the line shows them.
    fn seconds(&self) -> String {
        format!("{:.1} s", self.start.elapsed().as_secs_f64())
    }

    /// Shows `done` of `total` `unit`, for work that has no best value to show
    /// (`modrob enumerate` preparing its trees or listing).
    pub fn plain(&self, done: u64, total: u64, unit: &str) {
        self.update(done, total, format!("{unit}, {}", self.seconds()));
    }

    /// Erases the bar's line.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

impl Observer for Bar {
    fn progress(&self, p: Progress) {
        let message = format!("{}, best Ψ {:.4}, {}", p.unit, p.best, self.seconds());
        self.update(p.done, p.total, message);
    }
}

/// A [`TermLike`] with no cursor to move: each redraw is a carriage return and the
/// line, padded over the last one, and clearing blanks the last line, on stderr
/// (or, in tests, into a buffer).
#[derive(Debug)]
pub struct PlainLines {
    /// Where the lines go; `None`: stderr.
    sink: Option<Arc<Mutex<String>>>,
    /// Characters of the last line, to pad over.
    last: Mutex<usize>,
}

impl PlainLines {
    /// Lines on stderr.
    fn stderr() -> Self {
        PlainLines {
            sink: None,
            last: Mutex::new(0),
        }
    }

    fn put(&self, s: &str) -> std::io::Result<()> {
        match &self.sink {
            Some(buf) => {
                if let Ok(mut b) = buf.lock() {
                    b.push_str(s);
                }
                Ok(())
            }
            None => std::io::stderr().write_all(s.as_bytes()),
        }
    }
}

impl TermLike for PlainLines {
    fn width(&self) -> u16 {
        160
    }
    fn move_cursor_up(&self, _: usize) -> std::io::Result<()> {
        Ok(())
    }
    fn move_cursor_down(&self, _: usize) -> std::io::Result<()> {
        Ok(())
    }
    fn move_cursor_right(&self, _: usize) -> std::io::Result<()> {
        Ok(())
    }
    fn move_cursor_left(&self, _: usize) -> std::io::Result<()> {
        Ok(())
    }
    fn write_line(&self, s: &str) -> std::io::Result<()> {
        self.write_str(s)
    }
    fn write_str(&self, s: &str) -> std::io::Result<()> {
        // indicatif pads a line to the terminal's width and blanks what it leaves
        // behind; here the last line's length is padded over instead
        let s = s.trim_end();
        if s.is_empty() {
            return Ok(());
        }
        let width = s.chars().count();
        let mut last = self
            .last
            .lock()
            .map_err(|_| std::io::Error::other("poisoned"))?;
        let pad = last.saturating_sub(width);
        *last = width;
        self.put(&format!("\r{s}{}", " ".repeat(pad)))
    }
    fn clear_line(&self) -> std::io::Result<()> {
        let mut last = self
            .last
            .lock()
            .map_err(|_| std::io::Error::other("poisoned"))?;
        let width = std::mem::take(&mut *last);
        if width == 0 {
            return Ok(());
        }
        self.put(&format!("\r{}\r", " ".repeat(width)))
    }
    fn flush(&self) -> std::io::Result<()> {
        match &self.sink {
            Some(_) => Ok(()),
            None => std::io::stderr().flush(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bar drawn into a buffer shows the label, the fraction, the counts, the
    /// unit and the best value, and a finished bar is wiped.
    #[test]
    fn the_line_shows_the_fraction_done() {
        let buf = Arc::new(Mutex::new(String::new()));
        let lines = PlainLines {
            sink: Some(buf.clone()),
            last: Mutex::new(0),
        };
        let bar = Bar::to(
            "ga",
            ProgressDrawTarget::term_like(Box::new(lines)),
            Duration::ZERO,
        );
        let p = Progress {
            done: 5,
            total: 11,
            unit: "generations",
            best: 2.34856,
            evaluations: 20,
        };
        bar.progress(p);
        bar.bar.tick();
        let drawn = buf.lock().unwrap().clone();
        let line = drawn.rsplit('\r').next().unwrap().trim_end();
        assert!(line.starts_with("ga ["), "{drawn:?}");
        assert!(
            line.contains(" 45% 5/11 generations, best Ψ 2.3486, "),
            "{line}"
        );
        assert_eq!(line.matches('#').count(), 13, "{line}");
        bar.plain(3, 12, "tree shapes");
        bar.bar.tick();
        let drawn = buf.lock().unwrap().clone();
        let line = drawn.rsplit('\r').next().unwrap().trim_end();
        assert!(line.contains(" 25% 3/12 tree shapes, "), "{line}");
        bar.progress(Progress { done: 11, ..p });
        bar.bar.tick();
        let drawn = buf.lock().unwrap().clone();
        let full = drawn.rsplit('\r').next().unwrap().trim_end();
        assert!(full.contains("100%") && !full.contains('·'), "{full}");
    }
}
