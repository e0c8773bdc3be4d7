//! Charts drawn straight into a [`Picture`]: a title, a plot area with labelled
//! axes and ticks at round numbers (1, 2 or 5 × 10ᵏ), optional grid lines, and a
//! legend in rows below the axes, where it covers no data. The force-closure
//! regions, contact-mode maps, antipodal grasps ([`crate::grasp`]) and fitness
//! curves ([`crate::search`]) are all drawn on one.
//!
//! ```
//! use modrob_draw::chart::{Axes, Chart, Swatch};
//! use modrob_draw::colour::INK;
//! let axes = Axes::new("y = x²", "x", "y", (0.0, 1.0), (0.0, 1.0));
//! let mut chart = Chart::new(320, 240, axes, vec![("x²".into(), Swatch::line(INK))]);
//! let points = (0..=10).map(|k| chart.at(k as f64 / 10.0, (k * k) as f64 / 100.0)).collect();
//! chart.polyline(points, INK, 2.0, false);
//! let svg = chart.finish().to_svg();
//! assert!(svg.contains("polyline") && svg.contains(">0.5<"));
//! ```

use crate::colour::{Rgb, INK, PAPER};
use crate::font::text_width;
use crate::picture::{Anchor, Item, Picture, Text};

/// Text sizes of a chart, in pixels.
const TITLE: f64 = 16.0;
const TICK: f64 = 12.0;
const LABEL: f64 = 14.0;
const LEGEND: f64 = 12.0;
/// A legend row's height and a swatch's width.
const ROW: f64 = 18.0;
const SWATCH: f64 = 16.0;
/// The light grey of grid lines.
const GRID: Rgb = Rgb(0xdd, 0xdd, 0xdd);

/// What a chart shows: its title, the axes' titles and ranges.
#[derive(Clone, Debug, PartialEq)]
pub struct Axes {
    /// The chart's title, above the plot area.
    pub title: String,
    /// The title of the x axis, below it.
    pub x_label: String,
    /// The title of the y axis, beside it (read bottom to top).
    pub y_label: String,
    /// The range of x, left to right.
    pub x: (f64, f64),
    /// The range of y, bottom to top.
    pub y: (f64, f64),
    /// Light grid lines at the ticks, under the data.
    pub grid: bool,
    /// One unit as long on both axes (the plot area shrinks to keep shapes true).
    pub equal: bool,
}

impl Axes {
    /// Axes titled `title` with these axis titles and ranges; no grid, scales free.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        x: (f64, f64),
        y: (f64, f64),
    ) -> Self {
        Axes {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x,
            y,
            grid: false,
            equal: false,
        }
    }
}

/// How a legend entry is marked.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Swatch {
    /// A filled square: a region's colour.
    Fill(Rgb),
    /// A short line: a series.
    Line {
        /// Its colour.
        stroke: Rgb,
        /// Dashed as the series.
        dashed: bool,
    },
}

impl Swatch {
    /// A solid line in `stroke`.
    pub fn line(stroke: Rgb) -> Self {
        Swatch::Line {
            stroke,
            dashed: false,
        }
    }
}

/// Ticks at round numbers in `[lo, hi]`, at most about `most` of them, with the
/// number of decimals their labels need.
pub fn ticks(lo: f64, hi: f64, most: usize) -> (Vec<f64>, usize) {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return (vec![lo], 0);
    }
    let raw = span / most.max(1) as f64;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|s| *s >= raw * (1.0 - 1e-9))
        .unwrap_or(10.0 * magnitude);
    let decimals = (-(step.log10() + 1e-9).floor()).max(0.0) as usize;
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    let ticks = (first..=last)
        .map(|k| {
            let t = k as f64 * step;
            if t.abs() < step * 1e-9 {
                0.0
            } else {
                t
            }
        })
        .collect();
    (ticks, decimals)
}

/// A chart being drawn: data items go into the plot area through [`Chart::at`],
/// which maps data coordinates to pixels; [`Chart::finish`] adds the axes, the
/// legend and the title.
#[derive(Clone, Debug)]
pub struct Chart {
    width: u32,
    height: u32,
    axes: Axes,
    legend: Vec<(String, Swatch)>,
    /// The plot area in pixels: left, top, right, bottom.
    area: (f64, f64, f64, f64),
    x_ticks: (Vec<f64>, usize),
    y_ticks: (Vec<f64>, usize),
    data: Vec<Item>,
}

/// The legend's entries laid out in rows no wider than `width`: each entry's x
/// offset from the row's start and its row.
fn legend_layout(legend: &[(String, Swatch)], width: f64) -> Vec<(f64, usize)> {
    let mut out = Vec::with_capacity(legend.len());
    let (mut x, mut row) = (0.0, 0);
    for (name, _) in legend {
        let w = SWATCH + 6.0 + text_width(name, LEGEND);
        if x > 0.0 && x + w > width {
            x = 0.0;
            row += 1;
        }
        out.push((x, row));
        x += w + 18.0;
    }
    out
}

fn label(t: f64, decimals: usize) -> String {
    format!("{t:.decimals$}")
}

impl Chart {
    /// A chart of `width × height` pixels over `axes`, with `legend` entries below
    /// the axes.
    pub fn new(width: u32, height: u32, axes: Axes, legend: Vec<(String, Swatch)>) -> Self {
        let (w, h) = (f64::from(width), f64::from(height));
        let y_ticks = ticks(axes.y.0, axes.y.1, 8);
        let widest = y_ticks
            .0
            .iter()
            .map(|t| text_width(&label(*t, y_ticks.1), TICK))
            .fold(0.0, f64::max);
        let left = 8.0 + LABEL + 10.0 + widest + 8.0;
        let right = w - 24.0;
        let rows = legend_layout(&legend, right - left)
            .last()
            .map_or(0, |(_, r)| r + 1);
        let top = 14.0 + TITLE + 12.0;
        let mut bottom = h
            - 52.0
            - if rows > 0 {
                rows as f64 * ROW + 8.0
            } else {
                0.0
            };
        let (mut left, mut right) = (left, right.max(left + 1.0));
        let mut top = top;
        bottom = bottom.max(top + 1.0);
        if axes.equal {
            let sx = (right - left) / (axes.x.1 - axes.x.0);
            let sy = (bottom - top) / (axes.y.1 - axes.y.0);
            if sx > sy {
                let cut = (right - left) - sy * (axes.x.1 - axes.x.0);
                left += cut / 2.0;
                right -= cut / 2.0;
            } else {
                let cut = (bottom - top) - sx * (axes.y.1 - axes.y.0);
                top += cut / 2.0;
                bottom -= cut / 2.0;
            }
        }
        let most = (((right - left) / 60.0).floor() as usize).clamp(2, 10);
        let x_ticks = ticks(axes.x.0, axes.x.1, most);
        Chart {
            width,
            height,
            axes,
            legend,
            area: (left, top, right, bottom),
            x_ticks,
            y_ticks,
            data: Vec::new(),
        }
    }

    /// The pixel of the data point `(x, y)`.
    pub fn at(&self, x: f64, y: f64) -> (f64, f64) {
        let (l, t, r, b) = self.area;
        let (x0, x1) = self.axes.x;
        let (y0, y1) = self.axes.y;
        (
            l + (x - x0) / (x1 - x0) * (r - l),
            b - (y - y0) / (y1 - y0) * (b - t),
        )
    }

    /// Pixels per unit of x (and of y when the axes are equal).
    pub fn scale(&self) -> f64 {
        (self.area.2 - self.area.0) / (self.axes.x.1 - self.axes.x.0)
    }

    /// Adds a data item (in pixels; see [`Chart::at`]), painted in order.
    pub fn push(&mut self, item: Item) {
        self.data.push(item);
    }

    /// Fills the data rectangle `[x0, x1] × [y0, y1]` with `fill`, its edges on
    /// whole pixels so that neighbouring cells leave no seams.
    pub fn cell(&mut self, (x0, y0): (f64, f64), (x1, y1): (f64, f64), fill: Rgb) {
        let a = self.at(x0, y0);
        let b = self.at(x1, y1);
        let (l, r) = (a.0.min(b.0).round(), a.0.max(b.0).round());
        let (t, d) = (a.1.min(b.1).round(), a.1.max(b.1).round());
        if r > l && d > t {
            self.push(Item::Polygon {
                points: vec![(l, t), (r, t), (r, d), (l, d)],
                fill,
                stroke: fill,
                stroke_width: 0.0,
            });
        }
    }

    /// Adds a polyline through `points` (pixels).
    pub fn polyline(&mut self, points: Vec<(f64, f64)>, stroke: Rgb, width: f64, dashed: bool) {
        self.push(Item::Polyline {
            points,
            stroke,
            width,
            dashed,
        });
    }

    /// The finished picture: grid, data, axes with ticks and titles, legend, title.
    pub fn finish(self) -> Picture {
        let (l, t, r, b) = self.area;
        let line = |from, to, stroke, width| Item::Line {
            from,
            to,
            stroke,
            width,
        };
        let text = |at, s: &str, size, anchor| Item::Text(Text::new(at, s, size, INK, anchor));
        let xs: Vec<(f64, String)> = self
            .x_ticks
            .0
            .iter()
            .map(|&x| (self.at(x, self.axes.y.0).0, label(x, self.x_ticks.1)))
            .collect();
        let ys: Vec<(f64, String)> = self
            .y_ticks
            .0
            .iter()
            .map(|&y| (self.at(self.axes.x.0, y).1, label(y, self.y_ticks.1)))
            .collect();
        let mut items = Vec::new();
        if self.axes.grid {
            let mut grid = Vec::new();
            for (x, _) in &xs {
                grid.push(line((*x, t), (*x, b), GRID, 1.0));
            }
            for (y, _) in &ys {
                grid.push(line((l, *y), (r, *y), GRID, 1.0));
            }
            items.push(group("grid", grid));
        }
        items.push(group("data", self.data));
        let mut axes = vec![
            line((l, b), (r, b), INK, 1.0),
            line((l, t), (l, b), INK, 1.0),
        ];
        for (x, s) in &xs {
            axes.push(line((*x, b), (*x, b + 5.0), INK, 1.0));
            axes.push(text((*x, b + 16.0), s, TICK, Anchor::Middle));
        }
        for (y, s) in &ys {
            axes.push(line((l - 5.0, *y), (l, *y), INK, 1.0));
            axes.push(text((l - 8.0, *y), s, TICK, Anchor::End));
        }
        axes.push(text(
            ((l + r) / 2.0, b + 38.0),
            &self.axes.x_label,
            LABEL,
            Anchor::Middle,
        ));
        let mut y_title = Text::new(
            (8.0 + LABEL / 2.0, (t + b) / 2.0),
            self.axes.y_label.as_str(),
            LABEL,
            INK,
            Anchor::Middle,
        );
        y_title.vertical = true;
        axes.push(Item::Text(y_title));
        items.push(group("axes", axes));
        if !self.legend.is_empty() {
            let mut legend = Vec::new();
            let layout = legend_layout(&self.legend, r - l);
            for ((name, swatch), (dx, row)) in self.legend.iter().zip(layout) {
                let (x, y) = (l + dx, b + 60.0 + row as f64 * ROW);
                match *swatch {
                    Swatch::Fill(c) => legend.push(Item::Polygon {
                        points: vec![
                            (x, y - 6.0),
                            (x + SWATCH, y - 6.0),
                            (x + SWATCH, y + 6.0),
                            (x, y + 6.0),
                        ],
                        fill: c,
                        stroke: INK,
                        stroke_width: 0.5,
                    }),
                    Swatch::Line { stroke, dashed } => legend.push(Item::Polyline {
                        points: vec![(x, y), (x + SWATCH, y)],
                        stroke,
                        width: 2.0,
                        dashed,
                    }),
                }
                legend.push(text((x + SWATCH + 6.0, y), name, LEGEND, Anchor::Start));
            }
            items.push(group("legend", legend));
        }
        // A long title is set smaller rather than cut at the edges.
        let room = f64::from(self.width) - 16.0;
        let size = TITLE.min(room / text_width(&self.axes.title, 1.0).max(1e-9));
        items.push(text(
            (f64::from(self.width) / 2.0, 14.0 + TITLE / 2.0),
            &self.axes.title,
            size,
            Anchor::Middle,
        ));
        Picture {
            width: self.width,
            height: self.height,
            items,
        }
    }
}

fn group(class: &str, items: Vec<Item>) -> Item {
    Item::Group {
        class: class.into(),
        title: String::new(),
        items,
    }
}

/// A filled square marker of half-side `r` pixels at `p`.
pub(crate) fn square(p: (f64, f64), r: f64, fill: Rgb) -> Item {
    Item::Polygon {
        points: vec![
            (p.0 - r, p.1 - r),
            (p.0 + r, p.1 - r),
            (p.0 + r, p.1 + r),
            (p.0 - r, p.1 + r),
        ],
        fill,
        stroke: fill,
        stroke_width: 0.0,
    }
}

/// A paper-white backdrop for a label of `text` at `at` (anchored at its start).
pub(crate) fn backdrop(at: (f64, f64), text: &str, size: f64) -> Item {
    let w = text_width(text, size);
    Item::Polygon {
        points: vec![
            (at.0 - 2.0, at.1 - size * 0.6),
            (at.0 + w + 2.0, at.1 - size * 0.6),
            (at.0 + w + 2.0, at.1 + size * 0.6),
            (at.0 - 2.0, at.1 + size * 0.6),
        ],
        fill: PAPER,
        stroke: PAPER,
        stroke_width: 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round() {
        let (t, d) = ticks(0.0, 2.0 * std::f64::consts::PI, 8);
        assert_eq!(t, vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert_eq!(d, 0);
        let (t, d) = ticks(-4.8, 4.8, 8);
        assert_eq!(
            (t.first().copied(), t.last().copied(), d),
            (Some(-4.0), Some(4.0), 0)
        );
        let (t, d) = ticks(0.0, 0.033, 6);
        assert_eq!((t.len(), d), (4, 2));
        assert_eq!(label(t[1], d), "0.01");
        let (t, d) = ticks(0.0, 0.033, 8);
        assert_eq!((t.len(), d), (7, 3));
        assert_eq!(label(t[1], d), "0.005");
    }

    #[test]
    fn legends_wrap_and_stay_inside() {
        let legend: Vec<(String, Swatch)> = (0..6)
            .map(|k| (format!("a long legend entry {k}"), Swatch::Fill(INK)))
            .collect();
        let p = Chart::new(
            400,
            400,
            Axes::new("t", "x", "y", (0.0, 1.0), (0.0, 1.0)),
            legend,
        )
        .finish();
        for i in p.flat_items() {
            if let Item::Text(t) = i {
                let w = text_width(&t.text, t.size);
                let x0 = match t.anchor {
                    Anchor::Start => t.at.0,
                    Anchor::Middle => t.at.0 - w / 2.0,
                    Anchor::End => t.at.0 - w,
                };
                if !t.vertical {
                    assert!(x0 >= 0.0 && x0 + w <= 400.0, "{}", t.text);
                }
                assert!(t.at.1 > 0.0 && t.at.1 < 400.0, "{}", t.text);
            }
        }
    }
}
