//! Chapter 7 (planar part): Examples 7.7 (Table 7.1, on our own fixture), 7.11 and
//! 7.14, the friction trend of Fig. 7.13 and the count (7.47), with pictures.

use super::Page;
use modrob_draw::{grasp, Picture};
use modrob_grasp::planar::{
    critical_points, fc_surface_count, fc_surfaces, force_closure, two_finger_grasp,
    AntipodalOptions, AntipodalReport, BSpline, CriticalKind, Disk, Ellipse, GraspMap, ModeGrid3,
    ModeSlice, PlanarCurve, RegionGrid2,
};
use std::f64::consts::PI;
use std::fmt::Write as _;

/// The nonconvex fixture of our Example 7.7 (one source of truth: the TOML file).
const BEAN8: &str = include_str!("../../../fixtures/objects/bean8.toml");
/// The deeply nonconvex second fixture.
const HORSESHOE8: &str = include_str!("../../../fixtures/objects/horseshoe8.toml");

/// Table 7.1 as printed (for a different object whose control points the thesis
/// does not give): extremum, (u₁, u₂), p(u₁), p(u₂).
/// A printed row of Table 7.1: extremum, (u₁, u₂), p(u₁), p(u₂).
type PrintedExtremum = (&'static str, [f64; 2], [f64; 2], [f64; 2]);

const TABLE_7_1: &[PrintedExtremum] = &[
    (
        "Global Max",
        [3.999, 0.071],
        [-0.100, -0.900],
        [0.020, 0.801],
    ),
    ("Local Max", [6.070, 2.003], [-0.704, 0.023], [0.700, 0.098]),
    (
        "Local Min",
        [5.245, 1.027],
        [-0.407, -0.272],
        [0.312, 0.488],
    ),
    (
        "Local Min",
        [7.005, 2.875],
        [-0.398, 0.403],
        [0.370, -0.322],
    ),
];

const SVG: (u32, u32) = (640, 640);
const PICTURE_GRID: usize = 120;

/// Writes a Table 7.1-style list of the critical points of `report`.
fn extrema_table(w: &mut String, report: &AntipodalReport) {
    writeln!(w, "| extremum | contact config. (u₁, u₂) | p(u₁) | p(u₂) | E | FC | ‖n⁺₁ + n⁺₂‖ | antipodal |").ok();
    writeln!(w, "|---|---|---|---|---|---|---|---|").ok();
    for (i, c) in report.critical_points.iter().enumerate() {
        let best = report.global_max.map(|g| report.critical_points[g].energy);
        let is_global = Some(i) == report.global_max
            || (c.antipodal
                && c.kind == CriticalKind::Maximum
                && best.is_some_and(|b| (c.energy - b).abs() <= 1e-9 * b.abs()));
        let kind = match (is_global, c.kind) {
            (true, _) => "Global Max",
            (_, CriticalKind::Maximum) => "Local Max",
            (_, CriticalKind::Minimum) => "Local Min",
            (_, CriticalKind::Saddle) => "Saddle",
            (_, CriticalKind::Degenerate) => "Degenerate",
        };
        writeln!(
            w,
            "| {kind} | ({:.3}, {:.3}) | ({:.3}, {:.3}) | ({:.3}, {:.3}) | {:.4} | {:?} | {:.1e} | {} |",
            c.q[0],
            c.q[1],
            c.points[0][0],
            c.points[0][1],
            c.points[1][0],
            c.points[1][1],
            c.energy,
            c.grasp,
            c.normal_residual,
            if c.antipodal { "yes" } else { "no" }
        )
        .ok();
    }
}

/// Exact shares of C_3 for a disk from the gap rule (derived here, not printed):
/// with α = atan μ and c = ½ − α/π, the three gaps between consecutive contacts
/// (as fractions of 2π) are Dirichlet(1, 1, 1); a pair is FC-2 iff its gap lies in
/// (c, 1 − c), and a grasp with no FC-2 pair is FC-3 iff every gap is below c.
/// Returns (FC-2, FC-3, two-or-more FC-2 sets).
fn disk_shares_exact(mu: f64) -> (f64, f64, f64) {
    let c = 0.5 - mu.atan() / PI;
    let pos = |x: f64| x.max(0.0);
    let one = 1.0 - 2.0 * c;
    let two = one * one;
    let three = pos(1.0 - 3.0 * c).powi(2);
    let fc2 = 3.0 * one - 3.0 * two + three;
    let fc3 = (1.0 - 3.0 * (1.0 - c).powi(2) + 3.0 * two - three).max(0.0);
    let gait = 3.0 * two - 2.0 * three;
    (fc2, fc3, gait)
}

/// The gap rule of [`disk_shares_exact`] counted on the cell centres of an n³ grid.
fn disk_shares_on_grid(mu: f64, n: usize) -> (f64, f64, f64) {
    let two_alpha = 2.0 * mu.atan();
    let tau = 2.0 * PI;
    let u: Vec<f64> = (0..n).map(|i| (i as f64 + 0.5) * tau / n as f64).collect();
    let pair = |a: f64, b: f64| ((a - b).rem_euclid(tau) - PI).abs() < two_alpha;
    let (mut inside, mut fc2, mut fc3, mut gait) = (0usize, 0usize, 0usize, 0usize);
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                if i == j || j == k || i == k {
                    continue;
                }
                inside += 1;
                let pairs = [pair(u[i], u[j]), pair(u[i], u[k]), pair(u[j], u[k])];
                let np = pairs.iter().filter(|&&p| p).count();
                let mut s = [u[i], u[j], u[k]];
                s.sort_by(f64::total_cmp);
                let gaps = [s[1] - s[0], s[2] - s[1], tau - (s[2] - s[0])];
                fc2 += (np >= 1) as usize;
                gait += (np >= 2) as usize;
                fc3 += (np == 0 && gaps.iter().all(|&g| g < PI)) as usize;
            }
        }
    }
    let f = |c: usize| c as f64 / inside as f64;
    (f(fc2), f(fc3), f(gait))
}

fn e(err: impl std::fmt::Display) -> String {
    err.to_string()
}

/// The FC-regions of C_2 of `curve` on an `n × n` grid, drawn by modrob-draw.
fn c2_picture<C: PlanarCurve + ?Sized>(
    curve: &C,
    mu: f64,
    n: usize,
    title: &str,
) -> Result<Picture, String> {
    let grid = RegionGrid2::compute(curve, mu, n).map_err(e)?;
    grasp::c2_regions(curve, mu, &grid, title, SVG).map_err(e)
}

/// The `u₃` slice of C_3 of `curve` on an `n × n` grid, drawn by modrob-draw.
fn slice_picture<C: PlanarCurve + ?Sized>(
    curve: &C,
    mu: f64,
    u3: f64,
    n: usize,
    title: &str,
) -> Result<Picture, String> {
    let slice = ModeSlice::compute(curve, mu, u3, n).map_err(e)?;
    Ok(grasp::c3_slice(curve, &slice, title, SVG))
}

/// The Chapter 7 pages: `chapter7.md` and its pictures under `chapter7/`.
pub fn pages() -> Result<Vec<Page>, String> {
    let mut md = String::new();
    let mut pics = Vec::new();
    let mut svg = |name: &str, fig: Picture| -> Result<String, String> {
        pics.push(Page {
            name: format!("chapter7/{name}"),
            content: fig.to_svg(),
        });
        Ok(format!("chapter7/{name}"))
    };
    let w = &mut md;
    writeln!(
        w,
        "# Chapter 7 (planar): force closure, contact modes, antipodal grasps\n"
    )
    .ok();
    writeln!(
        w,
        "Generated by `cargo xtask thesis` from `modrob_grasp::planar`. Outward normals are \
         `n⁺ = [ŷ, −x̂]` (erratum 10b: the printed `[−ŷ, x̂]` points inward for a \
         counter-clockwise curve); with it the printed (7.6)–(7.7) are the squeezing grasps. \
         Force-closure sets do not depend on the choice.\n"
    )
    .ok();

    // (7.47)
    writeln!(w, "## The number of FC-surfaces (7.47)\n").ok();
    writeln!(
        w,
        "| n | Type I 4·C(n,2) | Type II 8·C(n,3) | sum | C(2n,3) | enumerated |"
    )
    .ok();
    writeln!(w, "|---|---|---|---|---|---|").ok();
    for n in 3..=8u64 {
        let (t1, t2, total) = fc_surface_count(n);
        let listed = fc_surfaces(n as usize).len();
        writeln!(
            w,
            "| {n} | {t1} | {t2} | {} | {total} | {listed} |",
            t1 + t2
        )
        .ok();
    }
    writeln!(w).ok();

    // Example 7.11
    let ellipse = Ellipse::new(4.0, 2.5).map_err(e)?;
    let grid = RegionGrid2::compute(&ellipse, 0.3, 180).map_err(e)?;
    let p = grid.params().to_vec();
    let (mut agree, mut total) = (0usize, 0usize);
    for (i, &a) in p.iter().enumerate() {
        for (j, &b) in p.iter().enumerate() {
            if i != j {
                total += 1;
                let two = two_finger_grasp(&ellipse, a, b, 0.3)
                    .map_err(e)?
                    .is_force_closure();
                agree += (two == force_closure(&ellipse, &[a, b], 0.3).map_err(e)?) as usize;
            }
        }
    }
    let (sq, ex) = grid.shares();
    let f710 = svg(
        "fig7_10_ellipse_c2.svg",
        c2_picture(
            &ellipse,
            0.3,
            PICTURE_GRID,
            "Fig. 7.10: ellipse (4cos u, 2.5sin u), mu = 0.3",
        )
        .map_err(e)?,
    )?;
    writeln!(
        w,
        "## Example 7.11: two fingers on the ellipse (4 cos u, 2.5 sin u), μ = 0.3\n"
    )
    .ok();
    writeln!(
        w,
        "On a 180 × 180 grid of C_2 the qualitative test (7.34) and the two-finger test \
         (7.6)–(7.9) agree on {agree} of {total} grasps. Squeezing grasps: {:.2} % of C_2; \
         expanding: {:.2} % (a convex object has none). The thesis prints only the picture.\n",
        100.0 * sq,
        100.0 * ex
    )
    .ok();
    writeln!(w, "![FC-regions of the ellipse]({f710})\n").ok();

    // Example 7.14
    let disk = Disk::new(1.0).map_err(e)?;
    let q = [0.4, 2.1, 4.4];
    let wm = GraspMap::new(&disk, &q, 0.3).map_err(e)?.matrix();
    let mut dev: f64 = 0.0;
    for (i, &t) in q.iter().enumerate() {
        let (c, s) = (t.cos(), t.sin());
        let printed = [
            [-c - 0.3 * s, -c + 0.3 * s],
            [0.3 * c - s, -0.3 * c - s],
            [0.3, -0.3],
        ];
        for (r, row) in printed.iter().enumerate() {
            for k in 0..2 {
                dev = dev.max((wm[(r, 2 * i + k)] - row[k]).abs());
            }
        }
    }
    writeln!(w, "## Example 7.14: three fingers on a disk, μ = 0.3\n").ok();
    writeln!(
        w,
        "Grasp map (7.48): the bracket agrees with the computed W(q) to {dev:.1e} at \
         q = (0.4, 2.1, 4.4), r = 1. (The printed leading factor r makes the printed matrix \
         r·W; a positive scale, so no verdict changes.) The FC-surfaces are the planes \
         (7.49)–(7.51), θ_i − θ_j = ±(π − 2 atan μ); the Type II surfaces degenerate onto them.\n"
    )
    .ok();
    let n3 = 120;
    let shares = ModeGrid3::compute(&disk, 0.3, n3).map_err(e)?.shares();
    let (x2, x3, xg) = disk_shares_exact(0.3);
    writeln!(
        w,
        "Shares of C_3 ({n3}³ grid of cell centres; the thesis prints none). \"Exact\" is the \
         gap rule derived for this page (a pair is FC-2 iff its gap is within 2 atan μ of π; \
         a grasp without an FC-2 pair is FC-3 iff every gap is below π − 2 atan μ), which \
         the property tests check grasp by grasp:\n"
    )
    .ok();
    let (r2, r3, rg) = disk_shares_on_grid(0.3, n3);
    writeln!(
        w,
        "| set | grid (FCGRASPID) | gap rule on the same grid | exact (continuum) |"
    )
    .ok();
    writeln!(w, "|---|---|---|---|").ok();
    writeln!(
        w,
        "| in some FC-2 set (F¹², F¹³ or F²³) | {:.4} | {r2:.4} | {x2:.4} |",
        shares.fc2
    )
    .ok();
    writeln!(
        w,
        "| FC-3 set F¹²³ | {:.4} | {r3:.4} | {x3:.4} |",
        shares.fc3
    )
    .ok();
    writeln!(
        w,
        "| two FC-2 sets (2-finger gait transition regions) | {:.4} | {rg:.4} | {xg:.4} |",
        shares.gait_transition
    )
    .ok();
    writeln!(
        w,
        "| not force closure | {:.4} | {:.4} | {:.4} |\n",
        shares.not_fc,
        1.0 - r2 - r3,
        1.0 - x2 - x3
    )
    .ok();
    writeln!(
        w,
        "The grid and the continuum differ by lattice aliasing: the FC-surfaces are planes \
         θ_i − θ_j = const, parallel to lattice diagonals, and differences of cell centres \
         are multiples of the cell width, so a band's share on the grid is a count of whole \
         diagonals.\n"
    )
    .ok();
    for (label, u3) in [("0", 0.0), ("pi/2", PI / 2.0)] {
        let name = format!(
            "fig7_12_disk_slice_{}.svg",
            if u3 == 0.0 { "0" } else { "pi2" }
        );
        let f = svg(
            &name,
            slice_picture(
                &disk,
                0.3,
                u3,
                240,
                &format!("Fig. 7.12: disk, theta3 = {label}, mu = 0.3"),
            )
            .map_err(e)?,
        )?;
        writeln!(w, "![θ₃ = {label} slice of C_3]({f})\n").ok();
    }

    // Fig. 7.13
    writeln!(w, "## Fig. 7.13: the friction trend on the disk\n").ok();
    writeln!(
        w,
        "FC-2 sets grow with μ while FC-3 shrinks and vanishes once π − 2 atan μ ≤ 2π/3, \
         i.e. μ ≥ tan 30° ≈ 0.577 (60³ grid; exact by the gap rule).\n"
    )
    .ok();
    writeln!(
        w,
        "| μ | FC-2 grid | FC-2 exact | FC-3 grid | FC-3 exact | all FC exact |"
    )
    .ok();
    writeln!(w, "|---|---|---|---|---|---|").ok();
    for mu in [0.1, 0.2, 0.3, 0.4, 0.5, 0.55, 0.6, 0.8, 1.0] {
        let s = ModeGrid3::compute(&disk, mu, 60).map_err(e)?.shares();
        let (a, b, _) = disk_shares_exact(mu);
        writeln!(
            w,
            "| {mu} | {:.4} | {a:.4} | {:.4} | {b:.4} | {:.4} |",
            s.fc2,
            s.fc3,
            a + b
        )
        .ok();
    }
    let f713 = svg(
        "fig7_13_disk_slice_0_mu0.6.svg",
        slice_picture(
            &disk,
            0.6,
            0.0,
            240,
            "Fig. 7.13: disk, theta3 = 0, mu = 0.6 (no FC-3)",
        )
        .map_err(e)?,
    )?;
    writeln!(w, "\n![θ₃ = 0 slice at μ = 0.6]({f713})\n").ok();

    // Example 7.7 / Table 7.1
    let bean = BSpline::from_toml(BEAN8).map_err(e)?;
    let report = critical_points(&bean, 0.3, &AntipodalOptions::default()).map_err(e)?;
    writeln!(w, "## Example 7.7 and Table 7.1 on our own object\n").ok();
    writeln!(
        w,
        "The thesis does not print the control points of its Example 7.7 object, so its \
         Table 7.1 cannot be reproduced. `fixtures/objects/bean8.toml` is our nonconvex \
         closed uniform cubic B-spline of 8 segments (u ∈ [0, 8]); μ = 0.3, κ = 1. Critical \
         points of E (7.17) from {} local searches (multistart on a 24 × 24 grid plus \
         tunnelling), listed with u₁ > u₂; {} of the {} lie in F and are therefore antipodal \
         pairs (Prop. 7.6).\n",
        report.local_searches,
        report.antipodal().count(),
        report.critical_points.len()
    )
    .ok();
    extrema_table(w, &report);
    writeln!(
        w,
        "\nThe tunnelling phase started from the best multistart maximum and escaped to a \
         higher maximum {} time(s); `tests/planar_antipodal.rs` shows it reaching the global \
         maximum from too few starts.\n",
        report.tunnelling_path.len().saturating_sub(1)
    )
    .ok();
    writeln!(
        w,
        "Table 7.1 as printed (the thesis' object, for comparison of form only):\n"
    )
    .ok();
    writeln!(w, "| extremum | contact config. | p(u₁) | p(u₂) |").ok();
    writeln!(w, "|---|---|---|---|").ok();
    for (k, q, a, b) in TABLE_7_1 {
        writeln!(
            w,
            "| {k} | ({:.3}, {:.3}) | ({:.3}, {:.3}) | ({:.3}, {:.3}) |",
            q[0], q[1], a[0], a[1], b[0], b[1]
        )
        .ok();
    }
    let f75 = svg(
        "fig7_5_bean8_antipodal.svg",
        grasp::antipodal(
            &bean,
            &report,
            "Fig. 7.5: bean8 with its antipodal grasps",
            SVG,
        ),
    )?;
    let f76 = svg(
        "fig7_6_bean8_c2.svg",
        c2_picture(
            &bean,
            0.3,
            PICTURE_GRID,
            "Fig. 7.6: FC-regions of bean8, mu = 0.3",
        )
        .map_err(e)?,
    )?;
    writeln!(
        w,
        "\n![bean8 and its antipodal grasps]({f75})\n\n![FC-regions of bean8]({f76})"
    )
    .ok();

    // A second fixture: expanding grasps and critical points outside F.
    let shoe = BSpline::from_toml(HORSESHOE8).map_err(e)?;
    let report = critical_points(&shoe, 0.3, &AntipodalOptions::default()).map_err(e)?;
    let (sq, ex) = RegionGrid2::compute(&shoe, 0.3, 180).map_err(e)?.shares();
    writeln!(
        w,
        "\n## A deeper concavity: `fixtures/objects/horseshoe8.toml`\n"
    )
    .ok();
    writeln!(
        w,
        "Another closed 8-segment uniform cubic B-spline, μ = 0.3, κ = 1. Its prongs' inner \
         walls face each other, so it has expanding grasps (Def. 7.3): {:.2} % of C_2 \
         (squeezing {:.2} %, 180 × 180 grid). {} of its {} critical points of E lie outside F: \
         the chord is normal to both tangents ((7.14), (7.15)) but the normals point the same \
         way, so (7.16) fails and they are not antipodal — the converse of Prop. 7.6 fails \
         for nonconvex objects, as the thesis says.\n",
        100.0 * ex,
        100.0 * sq,
        report.critical_points.len() - report.antipodal().count(),
        report.critical_points.len()
    )
    .ok();
    extrema_table(w, &report);
    let fa = svg(
        "fig7_5_horseshoe8_antipodal.svg",
        grasp::antipodal(
            &shoe,
            &report,
            "horseshoe8: critical points of E (grey: not antipodal)",
            SVG,
        ),
    )?;
    let fb = svg(
        "fig7_6_horseshoe8_c2.svg",
        c2_picture(
            &shoe,
            0.3,
            PICTURE_GRID,
            "FC-regions of horseshoe8, mu = 0.3",
        )
        .map_err(e)?,
    )?;
    writeln!(
        w,
        "\n![horseshoe8 and its critical points]({fa})\n\n![FC-regions of horseshoe8]({fb})"
    )
    .ok();

    let mut pages = vec![Page {
        name: "chapter7.md".to_string(),
        content: md,
    }];
    pages.extend(pics);
    Ok(pages)
}
