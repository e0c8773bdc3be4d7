//! Pictures of task-optimal searches (thesis Chapter 6): the average and maximum
//! fitness per generation of a GA (Fig. 6.10).
//!
//! ```
//! use modrob_draw::search::fitness_curve;
//! use modrob_task::search::GenerationStats;
//! let history: Vec<GenerationStats> = (0..=10)
//!     .map(|g| GenerationStats { generation: g, average: 0.001 * g as f64, maximum: 0.002 * g as f64 })
//!     .collect();
//! let svg = fitness_curve(&history, "ga on Example 6.6").to_svg();
//! assert!(svg.contains("maximum") && svg.contains("average"));
//! ```

use crate::chart::{Axes, Chart, Swatch};
use crate::colour::Rgb;
use crate::picture::Picture;
use modrob_task::search::GenerationStats;

/// The maximum fitness's colour.
const MAXIMUM: Rgb = Rgb(0xc0, 0x39, 0x2b);
/// The average fitness's colour (dashed).
const AVERAGE: Rgb = Rgb(0x24, 0x71, 0xa3);

/// Fig. 6.10: the average (dashed) and maximum fitness Ψ of each generation in
/// `history`, 640 × 400 pixels, titled by `title` (e.g. `ga on Example 6.6`). An
/// empty history (a search without generations) draws empty axes.
pub fn fitness_curve(history: &[GenerationStats], title: &str) -> Picture {
    let gmax = history.last().map_or(1, |s| s.generation.max(1)) as f64;
    let ymax = history.iter().map(|s| s.maximum).fold(0.0, f64::max);
    let ymax = if ymax > 0.0 { ymax * 1.1 } else { 1.0 };
    let axes = Axes {
        grid: true,
        ..Axes::new(
            format!("Average and maximum fitness per generation: {title}"),
            "generation",
            "fitness Ψ",
            (0.0, gmax),
            (0.0, ymax),
        )
    };
    let legend = vec![
        ("maximum".to_string(), Swatch::line(MAXIMUM)),
        (
            "average".to_string(),
            Swatch::Line {
                stroke: AVERAGE,
                dashed: true,
            },
        ),
    ];
    let mut chart = Chart::new(640, 400, axes, legend);
    for (colour, dashed, value) in [
        (
            MAXIMUM,
            false,
            (|s: &GenerationStats| s.maximum) as fn(&GenerationStats) -> f64,
        ),
        (AVERAGE, true, |s: &GenerationStats| s.average),
    ] {
        if !history.is_empty() {
            let points = history
                .iter()
                .map(|s| chart.at(s.generation as f64, value(s)))
                .collect();
            chart.polyline(points, colour, 2.0, dashed);
        }
    }
    chart.finish()
}
