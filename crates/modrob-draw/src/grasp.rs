//! Pictures of planar grasps (thesis Chapter 7), drawn from the data that
//! `modrob_grasp::planar` computes: the force-closure regions of C₂ with their
//! FC-curves (Figs. 7.6, 7.10), a u₃-slice of C₃ with the FC-2 and FC-3 sets told
//! apart (Figs. 7.12, 7.13), and the object with its antipodal grasps (Fig. 7.5).
//!
//! ```
//! use modrob_draw::grasp::c2_regions;
//! use modrob_grasp::planar::{Ellipse, RegionGrid2};
//! let e = Ellipse::new(4.0, 2.5).unwrap();
//! let grid = RegionGrid2::compute(&e, 0.3, 40).unwrap();
//! let picture = c2_regions(&e, 0.3, &grid, "FC-regions", (400, 400)).unwrap();
//! assert!(picture.to_svg().contains("squeezing"));
//! ```

use crate::chart::{backdrop, square, Axes, Chart, Swatch};
use crate::colour::{Rgb, INK};
use crate::error::DrawError;
use crate::picture::{Anchor, Item, Picture, Text};
use modrob_grasp::planar::modes::{F12, F123, F13, F23, OUTSIDE};
use modrob_grasp::planar::{
    fc_curves, AntipodalReport, CriticalKind, FcCurveFamily, ModeSlice, PlanarCurve, RegionGrid2,
    TwoFingerGrasp,
};

/// Squeezing grasps of C₂.
pub const SQUEEZE: Rgb = Rgb(120, 160, 220);
/// Expanding grasps of C₂.
pub const EXPAND: Rgb = Rgb(235, 150, 90);
/// The FC-2 set F¹² of a C₃ slice.
pub const C12: Rgb = Rgb(230, 120, 120);
/// The FC-2 set F¹³.
pub const C13: Rgb = Rgb(120, 200, 120);
/// The FC-2 set F²³.
pub const C23: Rgb = Rgb(120, 150, 230);
/// Two FC-2 sets at once: a gait transition region (7.4.4).
pub const GAIT: Rgb = Rgb(90, 60, 120);
/// The FC-3 set F¹²³.
pub const C123: Rgb = Rgb(240, 200, 60);
/// A critical point that is not an antipodal grasp.
const GREY: Rgb = Rgb(170, 170, 170);

/// The most grid cells per axis along which the FC-curves are traced.
const CURVE_GRID: usize = 240;

fn slice_colour(code: u8) -> Option<Rgb> {
    match code {
        0 | OUTSIDE => None,
        F12 => Some(C12),
        F13 => Some(C13),
        F23 => Some(C23),
        F123 => Some(C123),
        _ => Some(GAIT),
    }
}

/// Fills the `n × n` cells of `[lo, hi]²` by `colour(i, j)` (cell `(i, j)` is
/// `(u_i, u_j)`), one rectangle per run of equal colour along each row `j`.
fn fill_cells(
    chart: &mut Chart,
    (lo, hi): (f64, f64),
    n: usize,
    colour: impl Fn(usize, usize) -> Option<Rgb>,
) {
    let h = (hi - lo) / n as f64;
    for j in 0..n {
        let mut i = 0;
        while i < n {
            let c = colour(i, j);
            let mut k = i + 1;
            while k < n && colour(k, j) == c {
                k += 1;
            }
            if let Some(c) = c {
                chart.cell(
                    (lo + i as f64 * h, lo + j as f64 * h),
                    (lo + k as f64 * h, lo + (j + 1) as f64 * h),
                    c,
                );
            }
            i = k;
        }
    }
}

fn param_axes(title: &str, domain: (f64, f64)) -> Axes {
    Axes {
        equal: true,
        ..Axes::new(title, "u1", "u2", domain, domain)
    }
}

/// Figs. 7.6 / 7.10: the FC-regions of C₂ in `grid` (squeezing and expanding told
/// apart) with the FC-curves of Example 7.11 (where one of (7.6)–(7.9) vanishes,
/// traced on at most a 240² grid) over them, `size` pixels.
pub fn c2_regions<C: PlanarCurve + ?Sized>(
    curve: &C,
    mu: f64,
    grid: &RegionGrid2,
    title: &str,
    size: (u32, u32),
) -> Result<Picture, DrawError> {
    let labels = ("u1".to_string(), "u2".to_string());
    Ok(c2_chart(curve, mu, grid, title, labels, Vec::new(), size)?.finish())
}

/// The chart of [`c2_regions`] before it is finished, its axes titled `labels`
/// and `extra` legend entries after its own, for pictures that draw over it
/// ([`crate::manipulation::contact_paths`]).
pub fn c2_chart<C: PlanarCurve + ?Sized>(
    curve: &C,
    mu: f64,
    grid: &RegionGrid2,
    title: &str,
    labels: (String, String),
    extra: Vec<(String, Swatch)>,
    size: (u32, u32),
) -> Result<Chart, DrawError> {
    let domain = curve.domain();
    let n = grid.size();
    let curves = fc_curves(curve, mu, n.min(CURVE_GRID), FcCurveFamily::TripleProducts)?;
    let mut legend = vec![
        ("squeezing".to_string(), Swatch::Fill(SQUEEZE)),
        ("expanding".to_string(), Swatch::Fill(EXPAND)),
        ("FC-curves (7.6)–(7.9)".to_string(), Swatch::line(INK)),
    ];
    legend.extend(extra);
    let axes = Axes {
        equal: true,
        ..Axes::new(title, labels.0, labels.1, domain, domain)
    };
    let mut chart = Chart::new(size.0, size.1, axes, legend);
    fill_cells(&mut chart, domain, n, |i, j| match grid.cell(i, j) {
        TwoFingerGrasp::Squeezing => Some(SQUEEZE),
        TwoFingerGrasp::Expanding => Some(EXPAND),
        TwoFingerGrasp::NotForceClosure => None,
    });
    for s in &curves {
        let item = Item::Line {
            from: chart.at(s.a[0], s.a[1]),
            to: chart.at(s.b[0], s.b[1]),
            stroke: INK,
            width: 1.0,
        };
        chart.push(item);
    }
    Ok(chart)
}

/// Fig. 7.12: the slice `u₃ = slice.u3` of C₃ of `curve`: the FC-2 sets F¹², F¹³,
/// F²³, their overlaps (gait transition regions) and the FC-3 set F¹²³ in
/// different colours, `size` pixels.
pub fn c3_slice<C: PlanarCurve + ?Sized>(
    curve: &C,
    slice: &ModeSlice,
    title: &str,
    size: (u32, u32),
) -> Picture {
    let domain = curve.domain();
    let n = slice.params.len();
    let legend = [
        ("FC-2 {1,2}", C12),
        ("FC-2 {1,3}", C13),
        ("FC-2 {2,3}", C23),
        ("two FC-2 sets (gait)", GAIT),
        ("FC-3 {1,2,3}", C123),
    ]
    .iter()
    .map(|(name, c)| (name.to_string(), Swatch::Fill(*c)))
    .collect();
    let mut chart = Chart::new(size.0, size.1, param_axes(title, domain), legend);
    fill_cells(&mut chart, domain, n, |i, j| {
        slice_colour(slice.codes[i * n + j])
    });
    chart.finish()
}

/// The colour of a critical point of the grasping energy.
fn critical_colour(kind: CriticalKind, antipodal: bool) -> Rgb {
    if !antipodal {
        return GREY;
    }
    match kind {
        CriticalKind::Maximum => Rgb(200, 40, 40),
        CriticalKind::Minimum => Rgb(40, 120, 40),
        CriticalKind::Saddle => Rgb(40, 60, 200),
        CriticalKind::Degenerate => Rgb(120, 120, 120),
    }
}

/// Fig. 7.5: the object `curve` with the critical points of `report` as lines
/// between their contacts (▲ the global maximum, labelled `max`; × other maxima;
/// ● minima; ■ saddles and degenerate points; light grey: not antipodal;
/// antipodal ones numbered by their 1-based index in the report; a legend of the
/// kinds drawn), `size` pixels, one unit as long on both axes.
pub fn antipodal<C: PlanarCurve + ?Sized>(
    curve: &C,
    report: &AntipodalReport,
    title: &str,
    size: (u32, u32),
) -> Picture {
    let (lo, hi) = curve.domain();
    let outline: Vec<(f64, f64)> = (0..=800)
        .map(|k| {
            let p = curve.point(lo + (hi - lo) * k as f64 / 800.0);
            (p.x, p.y)
        })
        .collect();
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in &outline {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    let half = 0.6 * (x1 - x0).max(y1 - y0);
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let axes = Axes {
        grid: true,
        equal: true,
        ..Axes::new(
            title,
            "x",
            "y",
            (cx - half, cx + half),
            (cy - half, cy + half),
        )
    };
    // The legend names the kinds drawn, in this order.
    let legend = [
        (CriticalKind::Maximum, true, "maxima (▲ global)"),
        (CriticalKind::Minimum, true, "minima"),
        (CriticalKind::Saddle, true, "saddles"),
        (CriticalKind::Degenerate, true, "degenerate"),
        (CriticalKind::Maximum, false, "not antipodal"),
    ]
    .iter()
    .filter(|(kind, antipodal, _)| {
        report
            .critical_points
            .iter()
            .any(|c| c.antipodal == *antipodal && (!antipodal || c.kind == *kind))
    })
    .map(|(kind, antipodal, name)| {
        (
            name.to_string(),
            Swatch::line(critical_colour(*kind, *antipodal)),
        )
    })
    .collect();
    let mut chart = Chart::new(size.0, size.1, axes, legend);
    let points = outline.iter().map(|&(x, y)| chart.at(x, y)).collect();
    chart.polyline(points, INK, 2.0, false);
    let mut labels = Vec::new();
    for (i, c) in report.critical_points.iter().enumerate() {
        let colour = critical_colour(c.kind, c.antipodal);
        let global = Some(i) == report.global_max;
        let a = chart.at(c.points[0][0], c.points[0][1]);
        let b = chart.at(c.points[1][0], c.points[1][1]);
        chart.push(Item::Line {
            from: a,
            to: b,
            stroke: colour,
            width: 1.0,
        });
        for p in [a, b] {
            let marker = match (global, c.kind) {
                (true, _) => Item::Polygon {
                    points: vec![
                        (p.0, p.1 - 8.0),
                        (p.0 + 7.0, p.1 + 5.0),
                        (p.0 - 7.0, p.1 + 5.0),
                    ],
                    fill: colour,
                    stroke: colour,
                    stroke_width: 0.0,
                },
                (_, CriticalKind::Maximum) => Item::Group {
                    class: "cross".into(),
                    title: String::new(),
                    items: vec![
                        Item::Line {
                            from: (p.0 - 5.0, p.1 - 5.0),
                            to: (p.0 + 5.0, p.1 + 5.0),
                            stroke: colour,
                            width: 2.0,
                        },
                        Item::Line {
                            from: (p.0 - 5.0, p.1 + 5.0),
                            to: (p.0 + 5.0, p.1 - 5.0),
                            stroke: colour,
                            width: 2.0,
                        },
                    ],
                },
                (_, CriticalKind::Minimum) => Item::Circle {
                    centre: p,
                    radius: 5.0,
                    fill: colour,
                    stroke: colour,
                    stroke_width: 0.0,
                },
                _ => square(p, 4.5, colour),
            };
            chart.push(marker);
        }
        if c.antipodal {
            // Near the first contact, where lines rarely cross, on a white backdrop.
            let at = (a.0 + 0.12 * (b.0 - a.0) + 4.0, a.1 + 0.12 * (b.1 - a.1));
            let text = if global {
                "max".to_string()
            } else {
                (i + 1).to_string()
            };
            labels.push(backdrop(at, &text, 13.0));
            labels.push(Item::Text(Text::new(at, text, 13.0, colour, Anchor::Start)));
        }
    }
    for l in labels {
        chart.push(l);
    }
    chart.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use modrob_grasp::planar::{critical_points, AntipodalOptions, Disk, Ellipse};

    #[test]
    fn draws_all_three_kinds() {
        let e = Ellipse::new(4.0, 2.5).unwrap();
        let grid = RegionGrid2::compute(&e, 0.3, 40).unwrap();
        let svg = c2_regions(&e, 0.3, &grid, "FC-regions", (400, 400))
            .unwrap()
            .to_svg();
        assert!(svg.contains("<svg") && svg.contains("squeezing"));
        let d = Disk::new(1.0).unwrap();
        let slice = ModeSlice::compute(&d, 0.3, 0.0, 40).unwrap();
        let svg = c3_slice(&d, &slice, "slice", (400, 400)).to_svg();
        assert!(svg.contains("FC-3"));
        let r = critical_points(&e, 0.3, &AntipodalOptions::default()).unwrap();
        let p = antipodal(&e, &r, "antipodal", (400, 400));
        assert!(p.to_svg().contains(">max<"));
        assert!(p.to_png().unwrap().starts_with(b"\x89PNG"));
    }
}
