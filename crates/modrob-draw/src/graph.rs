//! Drawings of kinematic graphs (Section 3.5, Figs. 3.5, 3.6, 4.9): links as
//! vertices labelled `v_i` and their type, joints as edges labelled `e_j` and
//! their type in the joint's colour, the port at each end (the AIM entry `a_ij`,
//! Def. 4.4) beside it; the tree laid out in levels from its root (the base).
//!
//! ```
//! use modrob_aim::Aim;
//! use modrob_draw::graph::{draw_graph, GraphOptions};
//! // The hybrid robot of Fig. 3.6 / (3.17), as the eAIM of Example 4.6.
//! let aim = Aim::parse("10 5 1 L\n0 1 0 B\n9 0 0 L\n0 0 2 B\nC C R 0").unwrap();
//! let svg = draw_graph(&aim, 0, &GraphOptions::default()).unwrap().to_svg();
//! assert_eq!(svg.matches("<circle").count(), 4);
//! assert_eq!(svg.matches("<g class=\"edge").count(), 3);
//! ```

use crate::colour::{self, Rgb, INK, PAPER};
use crate::error::DrawError;
use crate::picture::{Anchor, Item, Picture, Text};
use modrob_aim::{Aim, AimError, Catalog};

/// How a kinematic graph is drawn.
#[derive(Clone, Debug, Default)]
pub struct GraphOptions {
    /// A caption under the graph.
    pub caption: Option<String>,
    /// Leave out the port numbers at the edge ends (a plain specialised graph, as
    /// Fig. 4.9).
    pub hide_ports: bool,
    /// Colour edges by joint kind from this catalog (black when absent or unknown).
    pub catalog: Option<Catalog>,
}

const SLOT: f64 = 96.0;
const LEVEL: f64 = 104.0;
const RADIUS: f64 = 17.0;

/// Draws the kinematic graph of `aim` rooted at link `root` (0-based). Fails when
/// the AIM is not a connected tree or `root` does not exist.
pub fn draw_graph(aim: &Aim, root: usize, options: &GraphOptions) -> Result<Picture, DrawError> {
    aim.check_tree()?;
    let m = aim.link_count();
    if root >= m {
        return Err(DrawError::Aim(AimError::Argument(format!(
            "link {} does not exist; the AIM has {m} links",
            root + 1
        ))));
    }
    let mut adj: Vec<Vec<(usize, usize)>> = vec![Vec::new(); m];
    for (j, pair) in aim.all_ends().iter().enumerate() {
        adj[pair[0].link].push((pair[1].link, j));
        adj[pair[1].link].push((pair[0].link, j));
    }
    // Depth-first from the root: levels, and leaf slots left to right.
    let mut level = vec![0usize; m];
    let mut x = vec![0.0f64; m];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); m];
    let mut order = Vec::with_capacity(m);
    let mut stack = vec![(root, usize::MAX)];
    while let Some((v, parent)) = stack.pop() {
        order.push(v);
        for &(w, _) in adj[v].iter().rev() {
            if w != parent {
                level[w] = level[v] + 1;
                children[v].push(w);
                stack.push((w, v));
            }
        }
    }
    for c in &mut children {
        c.reverse();
    }
    let mut next_slot = 0.0;
    fn place(v: usize, children: &[Vec<usize>], x: &mut [f64], next: &mut f64) {
        if children[v].is_empty() {
            x[v] = *next;
            *next += 1.0;
        } else {
            for &c in &children[v] {
                place(c, children, x, next);
            }
            let cs = &children[v];
            x[v] = (x[cs[0]] + x[cs[cs.len() - 1]]) / 2.0;
        }
    }
    place(root, &children, &mut x, &mut next_slot);
    let depth = level.iter().copied().max().unwrap_or(0);
    let caption_h = if options.caption.is_some() { 22.0 } else { 0.0 };
    let width = (next_slot * SLOT + 40.0).max(160.0);
    let height = depth as f64 * LEVEL + 2.0 * RADIUS + 56.0 + caption_h;
    let pos = |v: usize| {
        (
            width / 2.0 + (x[v] - (next_slot - 1.0) / 2.0) * SLOT,
            RADIUS + 20.0 + level[v] as f64 * LEVEL,
        )
    };
    let kind_colour = |name: &str| -> Rgb {
        options
            .catalog
            .as_ref()
            .and_then(|c| c.joint(name).ok())
            .map_or(INK, |j| colour::joint(j.kind))
    };
    let mut items = Vec::new();
    for (j, pair) in aim.all_ends().iter().enumerate() {
        let (a, b) = (pos(pair[0].link), pos(pair[1].link));
        let name = &aim.joint_types()[j];
        let c = kind_colour(name);
        let mut g = vec![Item::Line {
            from: a,
            to: b,
            stroke: c,
            width: 2.5,
        }];
        // The label 60% of the way from the vertex nearer the root, so that the
        // labels of sibling edges stand apart.
        let (near, far) = if level[pair[0].link] <= level[pair[1].link] {
            (a, b)
        } else {
            (b, a)
        };
        let mid = (
            near.0 + 0.6 * (far.0 - near.0),
            near.1 + 0.6 * (far.1 - near.1),
        );
        let label = format!("e{} {name}", j + 1);
        let lw = crate::font::text_width(&label, 11.0) + 6.0;
        g.push(Item::Polygon {
            points: vec![
                (mid.0 - lw / 2.0, mid.1 - 8.0),
                (mid.0 + lw / 2.0, mid.1 - 8.0),
                (mid.0 + lw / 2.0, mid.1 + 8.0),
                (mid.0 - lw / 2.0, mid.1 + 8.0),
            ],
            fill: PAPER,
            stroke: c,
            stroke_width: 1.0,
        });
        g.push(Item::Text(Text {
            at: mid,
            text: label,
            size: 11.0,
            fill: INK,
            anchor: Anchor::Middle,
            vertical: false,
        }));
        if !options.hide_ports {
            for (end, (p, q)) in pair.iter().zip([(a, b), (b, a)]) {
                let len = ((q.0 - p.0).powi(2) + (q.1 - p.1).powi(2)).sqrt().max(1.0);
                let (ux, uy) = ((q.0 - p.0) / len, (q.1 - p.1) / len);
                let t = RADIUS + 11.0;
                // Beside the edge, on its right as seen from the vertex.
                let at = (p.0 + ux * t - uy * 9.0, p.1 + uy * t + ux * 9.0);
                let text = match end.entry.orientation {
                    Some(o) => format!("{}/{}", end.entry.port + 1, o + 1),
                    None => format!("{}", end.entry.port + 1),
                };
                g.push(Item::Text(Text {
                    at,
                    text,
                    size: 9.0,
                    fill: INK,
                    anchor: Anchor::Middle,
                    vertical: false,
                }));
            }
        }
        items.push(Item::Group {
            class: format!("edge {name}"),
            title: format!(
                "e{}: {name}, v{} port {} – v{} port {}",
                j + 1,
                pair[0].link + 1,
                pair[0].entry.port + 1,
                pair[1].link + 1,
                pair[1].entry.port + 1
            ),
            items: g,
        });
    }
    for &v in &order {
        let p = pos(v);
        let root_vertex = v == root;
        let (fill, ink) = if root_vertex {
            (colour::BASE, PAPER)
        } else {
            (colour::LINK, INK)
        };
        let name = &aim.link_types()[v];
        items.push(Item::Group {
            class: if root_vertex {
                "vertex root".into()
            } else {
                "vertex".into()
            },
            title: format!("v{}: {name}", v + 1),
            items: vec![
                Item::Circle {
                    centre: p,
                    radius: RADIUS,
                    fill,
                    stroke: INK,
                    stroke_width: 1.2,
                },
                Item::Text(Text {
                    at: (p.0, p.1 - 4.0),
                    text: format!("v{}", v + 1),
                    size: 10.0,
                    fill: ink,
                    anchor: Anchor::Middle,
                    vertical: false,
                }),
                Item::Text(Text {
                    at: (p.0, p.1 + 7.0),
                    text: name.to_string(),
                    size: 10.0,
                    fill: ink,
                    anchor: Anchor::Middle,
                    vertical: false,
                }),
            ],
        });
    }
    if let Some(c) = &options.caption {
        items.push(Picture::caption((width / 2.0, height - 14.0), c, 12.0));
    }
    Ok(Picture {
        width: width.ceil() as u32,
        height: height.ceil() as u32,
        items,
    })
}
