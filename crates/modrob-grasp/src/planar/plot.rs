//! Pictures (plotters; SVG and PNG with a bundled DejaVu Sans Mono, so no system
//! font libraries are needed): FC-regions of C_2 (Figs. 7.6, 7.10), θ₃-slices of
//! C_3 with the FC-2 and FC-3 sets told apart (Fig. 7.12), and the object with its
//! antipodal grasps (Fig. 7.5).

use super::antipodal::{AntipodalReport, CriticalKind};
use super::modes::{ModeSlice, F12, F123, F13, F23, OUTSIDE};
use super::regions::{fc_curves, FcCurveFamily, FcCurveSegment, RegionGrid2};
use super::{PlanarCurve, PlanarError, TwoFingerGrasp};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use std::sync::OnceLock;

const FONT: &[u8] = include_bytes!("../../assets/DejaVuSansMono.ttf");
const FAMILY: &str = "sans-serif";

fn register_font() -> Result<(), PlanarError> {
    static DONE: OnceLock<Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        plotters::style::register_font(FAMILY, FontStyle::Normal, FONT)
            .map_err(|_| "the bundled font is invalid".to_string())
    })
    .clone()
    .map_err(PlanarError::Plot)
}

fn perr<E: std::fmt::Display>(e: E) -> PlanarError {
    PlanarError::Plot(e.to_string())
}

/// A picture, computed once and drawn to any backend.
#[derive(Debug, Clone)]
pub struct Figure {
    title: String,
    kind: Kind,
}

#[derive(Debug, Clone)]
enum Kind {
    C2 {
        domain: (f64, f64),
        grid: RegionGrid2,
        curves: Vec<FcCurveSegment>,
    },
    Slice {
        domain: (f64, f64),
        slice: ModeSlice,
    },
    Object {
        outline: Vec<(f64, f64)>,
        grasps: Vec<GraspMark>,
    },
}

/// One critical point to draw: its two contacts, kind, whether antipodal, and its
/// label (0 for the global maximum, else its 1-based index).
type GraspMark = ((f64, f64), (f64, f64), CriticalKind, bool, usize);

const SQUEEZE: RGBColor = RGBColor(120, 160, 220);
const EXPAND: RGBColor = RGBColor(235, 150, 90);
const C12: RGBColor = RGBColor(230, 120, 120);
const C13: RGBColor = RGBColor(120, 200, 120);
const C23: RGBColor = RGBColor(120, 150, 230);
const GAIT: RGBColor = RGBColor(90, 60, 120);
const C123: RGBColor = RGBColor(240, 200, 60);
const GREY: RGBColor = RGBColor(200, 200, 200);

fn slice_colour(code: u8) -> Option<RGBColor> {
    match code {
        0 | OUTSIDE => None,
        F12 => Some(C12),
        F13 => Some(C13),
        F23 => Some(C23),
        F123 => Some(C123),
        _ => Some(GAIT),
    }
}

impl Figure {
    /// Figs. 7.6 / 7.10: the FC-regions of C_2 (squeezing and expanding told apart)
    /// on an `n × n` grid, with the four FC-curves of Example 7.11 traced over them.
    pub fn c2_regions<C: PlanarCurve + ?Sized>(
        curve: &C,
        mu: f64,
        n: usize,
        title: &str,
    ) -> Result<Self, PlanarError> {
        Ok(Figure {
            title: title.to_string(),
            kind: Kind::C2 {
                domain: curve.domain(),
                grid: RegionGrid2::compute(curve, mu, n)?,
                curves: fc_curves(curve, mu, n.min(240), FcCurveFamily::TripleProducts)?,
            },
        })
    }
    /// Fig. 7.12: the slice `u₃ = u3` of C_3, FC-2 sets F¹², F¹³, F²³, their overlaps
    /// (gait transition regions) and the FC-3 set F¹²³ in different colours.
    pub fn c3_slice<C: PlanarCurve + ?Sized>(
        curve: &C,
        mu: f64,
        u3: f64,
        n: usize,
        title: &str,
    ) -> Result<Self, PlanarError> {
        Ok(Figure {
            title: title.to_string(),
            kind: Kind::Slice {
                domain: curve.domain(),
                slice: ModeSlice::compute(curve, mu, u3, n)?,
            },
        })
    }
    /// Fig. 7.5: the object with the antipodal critical points of `report`
    /// (▲ global maximum, ◆ other maxima, ● minima, ■ saddles, grey: not antipodal).
    pub fn antipodal<C: PlanarCurve + ?Sized>(
        curve: &C,
        report: &AntipodalReport,
        title: &str,
    ) -> Self {
        let (lo, hi) = curve.domain();
        let outline = (0..=800)
            .map(|k| {
                let p = curve.point(lo + (hi - lo) * k as f64 / 800.0);
                (p.x, p.y)
            })
            .collect();
        let grasps = report
            .critical_points
            .iter()
            .enumerate()
            .map(|(i, c)| {
                (
                    (c.points[0][0], c.points[0][1]),
                    (c.points[1][0], c.points[1][1]),
                    c.kind,
                    c.antipodal,
                    if Some(i) == report.global_max {
                        0
                    } else {
                        i + 1
                    },
                )
            })
            .collect();
        Figure {
            title: title.to_string(),
            kind: Kind::Object { outline, grasps },
        }
    }

    /// Checks that `path` names an SVG or PNG file (before any work is done).
    pub fn check_path(path: &Path) -> Result<(), PlanarError> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("svg") | Some("png") => Ok(()),
            _ => Err(PlanarError::Plot(format!(
                "`{}`: the file name must end in .svg or .png",
                path.display()
            ))),
        }
    }

    /// Writes the picture; the format follows the extension (`.svg` or `.png`).
    pub fn write(&self, path: &Path, size: (u32, u32)) -> Result<(), PlanarError> {
        register_font()?;
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("svg") => {
                let root = SVGBackend::new(path, size).into_drawing_area();
                self.draw(&root)?;
                root.present().map_err(perr)
            }
            Some("png") => {
                let root = BitMapBackend::new(path, size).into_drawing_area();
                self.draw(&root)?;
                root.present().map_err(perr)
            }
            _ => Err(PlanarError::Plot(format!(
                "`{}`: the file name must end in .svg or .png",
                path.display()
            ))),
        }
    }

    /// The picture as an SVG document.
    pub fn to_svg(&self, size: (u32, u32)) -> Result<String, PlanarError> {
        register_font()?;
        let mut s = String::new();
        {
            let root = SVGBackend::with_string(&mut s, size).into_drawing_area();
            self.draw(&root)?;
            root.present().map_err(perr)?;
        }
        Ok(s)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlanarError>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE).map_err(perr)?;
        match &self.kind {
            Kind::C2 {
                domain,
                grid,
                curves,
            } => {
                let mut chart = param_chart(root, &self.title, *domain, "u1", "u2")?;
                let n = grid.size();
                let h = (domain.1 - domain.0) / n as f64;
                let runs = row_runs(n, |i, j| match grid.cell(i, j) {
                    TwoFingerGrasp::Squeezing => Some(SQUEEZE),
                    TwoFingerGrasp::Expanding => Some(EXPAND),
                    TwoFingerGrasp::NotForceClosure => None,
                });
                draw_runs(&mut chart, &runs, domain.0, h)?;
                chart
                    .draw_series(curves.iter().map(|s| {
                        PathElement::new(
                            vec![(s.a[0], s.a[1]), (s.b[0], s.b[1])],
                            BLACK.stroke_width(1),
                        )
                    }))
                    .map_err(perr)?;
                legend(&mut chart, &[("squeezing", SQUEEZE), ("expanding", EXPAND)])?;
            }
            Kind::Slice { domain, slice } => {
                let mut chart = param_chart(root, &self.title, *domain, "u1", "u2")?;
                let n = slice.params.len();
                let h = (domain.1 - domain.0) / n as f64;
                let runs = row_runs(n, |i, j| slice_colour(slice.codes[i * n + j]));
                draw_runs(&mut chart, &runs, domain.0, h)?;
                legend(
                    &mut chart,
                    &[
                        ("FC-2 {1,2}", C12),
                        ("FC-2 {1,3}", C13),
                        ("FC-2 {2,3}", C23),
                        ("two FC-2 sets (gait)", GAIT),
                        ("FC-3 {1,2,3}", C123),
                    ],
                )?;
            }
            Kind::Object { outline, grasps } => {
                let (mut x0, mut x1, mut y0, mut y1) = (
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                );
                for &(x, y) in outline {
                    x0 = x0.min(x);
                    x1 = x1.max(x);
                    y0 = y0.min(y);
                    y1 = y1.max(y);
                }
                let half = 0.6 * (x1 - x0).max(y1 - y0);
                let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
                let mut chart = ChartBuilder::on(root)
                    .caption(&self.title, (FAMILY, 20))
                    .margin(10)
                    .x_label_area_size(30)
                    .y_label_area_size(40)
                    .build_cartesian_2d(cx - half..cx + half, cy - half..cy + half)
                    .map_err(perr)?;
                chart
                    .configure_mesh()
                    .light_line_style(WHITE)
                    .label_style((FAMILY, 12))
                    .draw()
                    .map_err(perr)?;
                chart
                    .draw_series(LineSeries::new(
                        outline.iter().copied(),
                        BLACK.stroke_width(2),
                    ))
                    .map_err(perr)?;
                for &(a, b, kind, antipodal, label) in grasps {
                    let colour = if !antipodal {
                        GREY
                    } else {
                        match kind {
                            CriticalKind::Maximum => RGBColor(200, 40, 40),
                            CriticalKind::Minimum => RGBColor(40, 120, 40),
                            CriticalKind::Saddle => RGBColor(40, 60, 200),
                            CriticalKind::Degenerate => RGBColor(120, 120, 120),
                        }
                    };
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            vec![a, b],
                            colour.stroke_width(1),
                        )))
                        .map_err(perr)?;
                    for p in [a, b] {
                        let style = colour.filled();
                        match (label, kind) {
                            (0, _) => {
                                chart.draw_series(std::iter::once(TriangleMarker::new(p, 8, style)))
                            }
                            (_, CriticalKind::Maximum) => chart.draw_series(std::iter::once(
                                Cross::new(p, 6, colour.stroke_width(2)),
                            )),
                            (_, CriticalKind::Minimum) => {
                                chart.draw_series(std::iter::once(Circle::new(p, 5, style)))
                            }
                            _ => chart.draw_series(std::iter::once(Rectangle::new(
                                [
                                    (p.0 - 0.012 * half, p.1 - 0.012 * half),
                                    (p.0 + 0.012 * half, p.1 + 0.012 * half),
                                ],
                                style,
                            ))),
                        }
                        .map_err(perr)?;
                    }
                    if antipodal {
                        // Label near the first contact, where lines rarely cross.
                        let mid = (a.0 + 0.12 * (b.0 - a.0), a.1 + 0.12 * (b.1 - a.1));
                        let text = if label == 0 {
                            "max".to_string()
                        } else {
                            label.to_string()
                        };
                        chart
                            .draw_series(std::iter::once(Text::new(
                                text,
                                mid,
                                (FAMILY, 13).into_font().color(&colour),
                            )))
                            .map_err(perr)?;
                    }
                }
            }
        }
        Ok(())
    }
}

type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

fn param_chart<'a, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, Shift>,
    title: &str,
    (lo, hi): (f64, f64),
    xd: &str,
    yd: &str,
) -> Result<Chart<'a, DB>, PlanarError>
where
    DB::ErrorType: 'static,
{
    let mut chart = ChartBuilder::on(root)
        .caption(title, (FAMILY, 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(lo..hi, lo..hi)
        .map_err(perr)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(xd)
        .y_desc(yd)
        .label_style((FAMILY, 13))
        .axis_desc_style((FAMILY, 15))
        .draw()
        .map_err(perr)?;
    Ok(chart)
}

/// Runs of equal colour along each row j (u₂ fixed), `(i_start, i_end, j, colour)`.
fn row_runs(
    n: usize,
    colour: impl Fn(usize, usize) -> Option<RGBColor>,
) -> Vec<(usize, usize, usize, RGBColor)> {
    let mut runs = Vec::new();
    for j in 0..n {
        let mut i = 0;
        while i < n {
            let c = colour(i, j);
            let mut k = i + 1;
            while k < n && colour(k, j) == c {
                k += 1;
            }
            if let Some(c) = c {
                runs.push((i, k, j, c));
            }
            i = k;
        }
    }
    runs
}

fn draw_runs<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    runs: &[(usize, usize, usize, RGBColor)],
    lo: f64,
    h: f64,
) -> Result<(), PlanarError>
where
    DB::ErrorType: 'static,
{
    chart
        .draw_series(runs.iter().map(|&(i0, i1, j, c)| {
            Rectangle::new(
                [
                    (lo + i0 as f64 * h, lo + j as f64 * h),
                    (lo + i1 as f64 * h, lo + (j + 1) as f64 * h),
                ],
                c.filled(),
            )
        }))
        .map_err(perr)?;
    Ok(())
}

fn legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    items: &[(&str, RGBColor)],
) -> Result<(), PlanarError>
where
    DB::ErrorType: 'static,
{
    for &(name, c) in items {
        chart
            .draw_series(std::iter::empty::<Rectangle<(f64, f64)>>())
            .map_err(perr)?
            .label(name)
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], c.filled()));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FAMILY, 13))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(perr)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planar::{critical_points, AntipodalOptions, Disk, Ellipse};

    #[test]
    fn draws_all_three_kinds() {
        let e = Ellipse::new(4.0, 2.5).unwrap();
        let svg = Figure::c2_regions(&e, 0.3, 40, "FC-regions")
            .unwrap()
            .to_svg((400, 400))
            .unwrap();
        assert!(svg.contains("<svg") && svg.contains("squeezing"));
        let d = Disk::new(1.0).unwrap();
        let svg = Figure::c3_slice(&d, 0.3, 0.0, 40, "slice")
            .unwrap()
            .to_svg((400, 400))
            .unwrap();
        assert!(svg.contains("FC-3"));
        let r = critical_points(&e, 0.3, &AntipodalOptions::default()).unwrap();
        let svg = Figure::antipodal(&e, &r, "antipodal")
            .to_svg((400, 400))
            .unwrap();
        assert!(svg.contains("max"));
        let dir = std::env::temp_dir().join(format!("modrob-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let png = dir.join("a.png");
        Figure::antipodal(&e, &r, "antipodal")
            .write(&png, (300, 300))
            .unwrap();
        assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
        assert!(Figure::antipodal(&e, &r, "x")
            .write(&dir.join("a.jpg"), (300, 300))
            .is_err());
        std::fs::remove_dir_all(&dir).ok();
    }
}
