//! Pictures of a planned dextrous manipulation (thesis 7.4.5.3): snapshots of the
//! hand and the object (Fig. 7.16), the contact trajectories over the FC-2
//! regions (Fig. 7.15), and a self-contained HTML player of the snapshots.
//!
//! ```
//! use modrob_draw::manipulation::player_html;
//! use modrob_draw::Picture;
//! let frames = vec![Picture { width: 10, height: 10, items: vec![] }; 2];
//! let html = player_html(&frames, "two frames", 200);
//! assert!(html.contains("<svg") && html.contains("setInterval"));
//! ```

use crate::chart::{Axes, Chart, Swatch};
use crate::colour::{Rgb, INK, PAPER};
use crate::error::DrawError;
use crate::grasp::c2_chart;
use crate::picture::{escape, Anchor, Item, Picture, Text};
use modrob_grasp::planar::rolling::HandState;
use modrob_grasp::planar::{Hand, ManipulationPlan, PhaseKind, PlanarCurve, RegionGrid2};
use nalgebra::{Rotation2, Vector2};

/// The fingers' colours, finger 1 first (repeated beyond three).
pub const FINGERS: [Rgb; 3] = [Rgb(200, 60, 60), Rgb(50, 130, 60), Rgb(50, 90, 200)];
/// The object's fill.
const OBJECT: Rgb = Rgb(235, 225, 200);

fn finger_colour(i: usize) -> Rgb {
    FINGERS[i % FINGERS.len()]
}

/// The square world window that holds the object at any angle and every finger
/// base: centred at the origin, half-side 1.1 × the farthest of them plus the
/// longest finger.
fn window<C: PlanarCurve + ?Sized>(curve: &C, hand: &Hand) -> f64 {
    let (lo, hi) = curve.domain();
    let obj = (0..360)
        .map(|k| curve.point(lo + (hi - lo) * k as f64 / 360.0).norm())
        .fold(0.0, f64::max);
    let base = hand
        .fingers
        .iter()
        .map(|f| Vector2::new(f.base[0], f.base[1]).norm())
        .fold(0.0, f64::max);
    1.08 * obj.max(base) + hand.tip_radius
}

/// Fig. 7.16: one snapshot of `state` — the object at its pose, every finger's
/// links (as wide as [`Hand::link_width`]), joints and fingertip, the contacts
/// marked, fingers numbered at their bases; `lifted` (0-based) drawn dashed, as a
/// finger in the air. `size` pixels square.
pub fn snapshot<C: PlanarCurve + ?Sized>(
    curve: &C,
    hand: &Hand,
    state: &HandState,
    lifted: Option<usize>,
    title: &str,
    size: u32,
) -> Picture {
    let h = window(curve, hand);
    let axes = Axes {
        equal: true,
        ..Axes::new(title, "x", "y", (-h, h), (-h, h))
    };
    let mut chart = Chart::new(size, size, axes, Vec::new());
    let px = chart.scale();
    let rot = Rotation2::new(state.psi);
    let c = Vector2::new(state.centre[0], state.centre[1]);
    let (lo, hi) = curve.domain();
    let outline: Vec<(f64, f64)> = (0..240)
        .map(|k| {
            let p = rot * curve.point(lo + (hi - lo) * k as f64 / 240.0) + c;
            chart.at(p.x, p.y)
        })
        .collect();
    chart.push(Item::Polygon {
        points: outline,
        fill: OBJECT,
        stroke: INK,
        stroke_width: 1.5,
    });
    // The object frame's x axis shows its turn.
    let (o, x) = (c, c + rot * Vector2::new(1.0, 0.0) * 1.5);
    chart.push(Item::Line {
        from: chart.at(o.x, o.y),
        to: chart.at(x.x, x.y),
        stroke: INK,
        width: 1.5,
    });
    for (i, q) in state.joints.iter().enumerate() {
        let colour = finger_colour(i);
        let (pts, alpha) = hand.joint_points(i, q);
        let air = lifted == Some(i);
        let link = if air {
            colour.lighter(0.6)
        } else {
            colour.lighter(0.3)
        };
        let mut items = Vec::new();
        for (a, b) in hand.link_axes(&pts) {
            items.push(Item::Line {
                from: chart.at(a.x, a.y),
                to: chart.at(b.x, b.y),
                stroke: link,
                width: (hand.link_width * px).max(1.0),
            });
        }
        for p in &pts[..3] {
            items.push(Item::Circle {
                centre: chart.at(p.x, p.y),
                radius: (0.3 * hand.link_width * px).max(1.5),
                fill: PAPER,
                stroke: INK,
                stroke_width: 1.0,
            });
        }
        let tip = pts[3];
        items.push(Item::Circle {
            centre: chart.at(tip.x, tip.y),
            radius: hand.tip_radius * px,
            fill: link,
            stroke: colour,
            stroke_width: 1.5,
        });
        // The fingertip frame's x axis, so that rolling shows.
        let ax = tip + Vector2::new(alpha.cos(), alpha.sin()) * hand.tip_radius;
        items.push(Item::Line {
            from: chart.at(tip.x, tip.y),
            to: chart.at(ax.x, ax.y),
            stroke: colour,
            width: 1.0,
        });
        if !air {
            let p = rot * curve.point(state.contacts[i]) + c;
            items.push(Item::Circle {
                centre: chart.at(p.x, p.y),
                radius: 3.0,
                fill: INK,
                stroke: INK,
                stroke_width: 0.0,
            });
        }
        let b = chart.at(pts[0].x, pts[0].y);
        items.push(Item::Text(Text::new(
            (b.0, b.1 + 18.0),
            format!("{}", i + 1),
            14.0,
            colour,
            Anchor::Middle,
        )));
        chart.push(Item::Group {
            class: format!("finger finger{}", i + 1),
            title: format!("finger {}", i + 1),
            items,
        });
    }
    chart.finish()
}

/// The snapshots of a plan, in order: the first state, then the last state of
/// every phase (for a gait, the lifted finger drawn in the air first), with titles
/// `frame k: ψ = …°`. For a movie pass `every_roll_step = true` to add every
/// `stride`-th state of each rolling phase.
pub fn plan_frames<C: PlanarCurve + ?Sized>(
    curve: &C,
    hand: &Hand,
    plan: &ManipulationPlan,
    stride: Option<usize>,
    size: u32,
) -> Vec<Picture> {
    let mut out = Vec::new();
    let mut push = |st: &HandState, lifted: Option<usize>, what: &str| {
        let k = out.len() + 1;
        let title = format!("frame {k}: psi = {:.1} deg, {what}", st.psi.to_degrees());
        out.push(snapshot(curve, hand, st, lifted, &title, size));
    };
    if let Some(first) = plan.phases.first().and_then(|p| p.states.first()) {
        push(first, None, "start");
    }
    for (n, p) in plan.phases.iter().enumerate() {
        match p.kind {
            PhaseKind::Roll => {
                if let Some(s) = stride {
                    let k = p.states.len();
                    for st in p.states.iter().take(k - 1).skip(1).step_by(s.max(1)) {
                        push(st, None, &format!("phase {} roll", n + 1));
                    }
                }
                if let Some(last) = p.states.last() {
                    push(last, None, &format!("phase {} roll", n + 1));
                }
            }
            PhaseKind::Gait => {
                let j = p.lifted;
                let f = j.map_or(0, |j| j + 1);
                push(&p.states[0], j, &format!("phase {} lift {f}", n + 1));
                if let Some(last) = p.states.last() {
                    push(last, None, &format!("phase {} place {f}", n + 1));
                }
            }
        }
    }
    out
}

/// Fig. 7.15: the contact trajectory of a plan in the (u_a, u_b) plane of the pair
/// `(a, b)` (0-based) over the FC-regions of C₂ in `grid` — which are the FC-2 set
/// F_ab of C₃ seen along the third contact's axis — rolling phases as lines (cut
/// where they wrap round the torus), the grasps of gait phases as dots.
pub fn contact_paths<C: PlanarCurve + ?Sized>(
    curve: &C,
    mu: f64,
    grid: &RegionGrid2,
    plan: &ManipulationPlan,
    (a, b): (usize, usize),
    title: &str,
    size: (u32, u32),
) -> Result<Picture, DrawError> {
    let legend = vec![
        ("rolling".to_string(), Swatch::line(ROLL)),
        ("grasps of gaits".to_string(), Swatch::Fill(GAIT_DOT)),
    ];
    let labels = (format!("u{}", a + 1), format!("u{}", b + 1));
    let mut chart = c2_chart(curve, mu, grid, title, labels, legend, size)?;
    let (lo, hi) = curve.domain();
    let half = (hi - lo) / 2.0;
    for p in &plan.phases {
        match p.kind {
            PhaseKind::Roll => {
                let mut run: Vec<(f64, f64)> = Vec::new();
                let mut last: Option<(f64, f64)> = None;
                for st in &p.states {
                    let q = (st.contacts[a], st.contacts[b]);
                    if let Some(l) = last {
                        if (q.0 - l.0).abs() > half || (q.1 - l.1).abs() > half {
                            chart.polyline(std::mem::take(&mut run), ROLL, 2.5, false);
                        }
                    }
                    run.push(chart.at(q.0, q.1));
                    last = Some(q);
                }
                chart.polyline(run, ROLL, 2.5, false);
            }
            PhaseKind::Gait => {
                for st in &p.states {
                    chart.push(Item::Circle {
                        centre: chart.at(st.contacts[a], st.contacts[b]),
                        radius: 4.0,
                        fill: GAIT_DOT,
                        stroke: INK,
                        stroke_width: 0.5,
                    });
                }
            }
        }
    }
    Ok(chart.finish())
}

/// The rolling trajectories of [`contact_paths`].
const ROLL: Rgb = Rgb(20, 20, 20);
/// The gait grasps of [`contact_paths`].
const GAIT_DOT: Rgb = Rgb(250, 200, 40);

/// A self-contained HTML page that plays `frames` (their SVGs inline) every
/// `interval_ms` milliseconds, with play/pause, step and a slider.
pub fn player_html(frames: &[Picture], title: &str, interval_ms: u32) -> String {
    let mut body = String::new();
    for (k, f) in frames.iter().enumerate() {
        body.push_str(&format!(
            "<div class=\"frame\" id=\"f{k}\"{}>{}</div>\n",
            if k == 0 { "" } else { " hidden" },
            f.to_svg()
        ));
    }
    let n = frames.len();
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{t}</title>
<style>body{{font-family:monospace;margin:1em}} .frame svg{{max-width:100%;height:auto}}</style>
</head><body>
<h1>{t}</h1>
<p><button id="play">pause</button> <button id="prev">&lt;</button> <button id="next">&gt;</button>
<input id="at" type="range" min="0" max="{max}" value="0"> <span id="k">1</span>/{n}</p>
{body}<script>
let k = 0, n = {n}, timer = null;
function show(j) {{
  document.getElementById('f' + k).hidden = true;
  k = (j + n) % n;
  document.getElementById('f' + k).hidden = false;
  document.getElementById('at').value = k;
  document.getElementById('k').textContent = k + 1;
}}
function play() {{ timer = setInterval(() => show(k + 1), {interval_ms}); document.getElementById('play').textContent = 'pause'; }}
function pause() {{ clearInterval(timer); timer = null; document.getElementById('play').textContent = 'play'; }}
document.getElementById('play').onclick = () => timer ? pause() : play();
document.getElementById('prev').onclick = () => {{ pause(); show(k - 1); }};
document.getElementById('next').onclick = () => {{ pause(); show(k + 1); }};
document.getElementById('at').oninput = (e) => {{ pause(); show(+e.target.value); }};
if (n > 1) play(); else pause();
</script></body></html>
"#,
        t = escape(title),
        max = n.saturating_sub(1),
    )
}
