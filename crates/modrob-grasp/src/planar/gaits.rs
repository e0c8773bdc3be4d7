//! Finger gaits planned automatically (thesis 7.4.5.2–7.4.5.3): rolling phases and
//! finger relocations that turn an object to a goal angle, found by an exhaustive
//! search of a discretised graph of grasps that proves the plan uses the fewest
//! relocations.
//!
//! # The graph
//!
//! A *grasp* of the three fingers at object angle ψ is a node when it is force
//! closure (Def. 7.10) and every finger reaches its contact without leaving its
//! fingertip's usable surface or touching the object or another finger
//! ([`Manipulation::state`]). Two kinds of edges:
//!
//! - **roll** (no cost): the object turns by one angle step while every fingertip
//!   rolls without sliding or spinning ((7.52)–(7.53) with `v_t = 0`, `α̇ = 0`); the
//!   grasp must stay a node at every sub-step (the points where the integrator
//!   checks it). In the rolling coordinate τ of [`RollingChart`] each contact obeys
//!   `τ(u_i) + ψ = σ_i` = const, so a roll keeps the *rolling labels* σ_i.
//! - **relocation** (cost 1, one *gait* phase): at a fixed object angle, finger j
//!   is lifted and put down elsewhere. The other two fingers must be an FC-2
//!   contact (FCGRASPID, 7.4.3.2) — the grasp lies in F_ab and, once finger j is
//!   down again, the new grasp is again a node. A relocation that lets a second
//!   one follow passes through a gait transition region F_ab ∩ F_bc (7.4.4).
//!
//! # The discretisation
//!
//! - Object angles `ψ_m = m·Δψ`, `m = 0..=M`, `Δψ = turn / M` with M the least
//!   integer making Δψ ≤ the requested step (2° by default: M = 60 for 120°); each
//!   roll edge is checked at [`PlanOptions::sub_steps`] points.
//! - A finger's contact is named by its rolling label `σ ∈ {k·T/N : k < N}`
//!   (T the period of τ, N = [`PlanOptions::grid`], 72 by default): at angle ψ it
//!   touches `u = τ⁻¹(σ − ψ)`. Rolling maps labels to themselves exactly, so the
//!   graph is finite — at most `(M + 1)·(N F)³` nodes, of which only grasps whose
//!   three fingers each reach their contacts are stored — and no contact is ever
//!   snapped.
//! - A finger's fingertip posture is one of F *families* ([`PlanOptions::families`],
//!   3 by default), at the angles `ψ_f = f·turn/F`: in family f a finger with label
//!   σ holds its fingertip at the world angle `α_f(σ) = ψ_f + γ(u_f) + π − φ_p`,
//!   `u_f = τ⁻¹(σ − ψ_f)` (γ the angle of n⁺, φ_p = [`Hand::placement_tip_angle`]):
//!   the posture it has after rolling from a placement at ψ_f touching at
//!   `φ_f = φ_p`. Rolling keeps α (no spin), so a finger's *label* (σ, f) is
//!   constant between relocations; a relocation puts the finger down with any
//!   label. (One family would force a finger put down late in the turn into the
//!   posture of one put down at ψ = 0.)
//! - The initial grasp is free: every node at ψ = 0 is a start.
//! - The object turns one way only (ψ never decreases).
//!
//! # Fewest
//!
//! A plan's cost is its number of relocations (gait phases). The search is a 0-1
//! breadth-first search (roll edges cost 0, relocations 1) from all start nodes;
//! it expands every node in nondecreasing cost and stops at the first node at the
//! goal angle, so every node reachable with fewer relocations has been expanded
//! and none is at the goal: no plan of the graph uses fewer. (Ties are broken by
//! the search order; the number of rolling phases and of *gaiting motions* —
//! maximal runs of relocations between rolls, the thesis' count — are reported but
//! not minimised.)

use super::curve::PlanarCurve;
use super::grasp_map::{fc_unit, unit_edge_wrenches, EdgeWrenches};
use super::hand::{Hand, Violation};
use super::rolling::{HandState, Manipulation, ObjectMotion, RollEnd, RollingChart};
use super::PlanarError;
use nalgebra::Vector2;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::VecDeque;

/// The discretisation of the search (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PlanOptions {
    /// The goal: the object's turn (radians, positive: counter-clockwise).
    pub turn: f64,
    /// The largest angle step Δψ (radians).
    pub angle_step: f64,
    /// Integration and check points per angle step.
    pub sub_steps: usize,
    /// Rolling labels per finger N.
    pub grid: usize,
    /// Fingertip posture families F.
    pub families: usize,
}

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            turn: 120f64.to_radians(),
            angle_step: 2f64.to_radians(),
            sub_steps: 4,
            grid: 72,
            families: 3,
        }
    }
}

/// A phase of a plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PhaseKind {
    /// The object turns while the fingertips roll.
    Roll,
    /// One finger is lifted and put down elsewhere; the object stands still.
    Gait,
}

/// One phase: its states (for a gait, the grasp before the lift and after the
/// placement) and, for a gait, the lifted finger (0-based).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Phase {
    /// Roll or gait.
    pub kind: PhaseKind,
    /// The states, in order.
    pub states: Vec<HandState>,
    /// The relocated finger of a gait.
    pub lifted: Option<usize>,
}

/// What the search did: the size of the graph and the proof of the optimum.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SearchStats {
    /// Object angles M + 1.
    pub angles: usize,
    /// The angle step Δψ (radians).
    pub angle_step: f64,
    /// Rolling labels per finger N.
    pub grid: usize,
    /// Fingertip posture families F.
    pub families: usize,
    /// The period T of the rolling coordinate.
    pub period: f64,
    /// Nodes of the graph: grasps whose fingers each reach their contacts.
    pub nodes: u64,
    /// Start nodes (valid grasps at ψ = 0).
    pub starts: u64,
    /// Nodes expanded before the goal was reached (all with fewer relocations
    /// than the plan, and some with as many).
    pub expanded: u64,
    /// Nodes expanded with strictly fewer relocations than the plan.
    pub expanded_below: u64,
}

/// A manipulation plan (7.4.5.3): phases that turn the object by
/// [`turned`](Self::turned) with the fewest relocations of the graph.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ManipulationPlan {
    /// The object's total turn (radians).
    pub turned: f64,
    /// The phases.
    pub phases: Vec<Phase>,
    /// The number of relocations (gait phases): the minimum of the graph.
    pub relocations: usize,
    /// Rolling phases.
    pub rolls: usize,
    /// Maximal runs of relocations between rolls (the thesis' "gaiting motions").
    pub gaiting_motions: usize,
    /// The search.
    pub stats: SearchStats,
}

/// The pairs of three fingers, and for finger j the pair that holds the object
/// while j is lifted.
const PAIRS: [(usize, usize); 3] = [(0, 1), (0, 2), (1, 2)];
const OTHERS: [usize; 3] = [2, 1, 0];

/// The most rolling labels per finger N.
pub const MAX_GRID: usize = 256;
/// The most posture families F.
pub const MAX_FAMILIES: usize = 8;
/// The most object angles M.
pub const MAX_ANGLES: usize = 720;
/// The most nodes the search stores (two bytes each).
pub const MAX_NODES: usize = 1 << 28;
/// The most entries of the pair table (`3 · samples · (N F)²` flags, built before
/// the search), 128 Mi.
pub const MAX_PAIR_TABLE: usize = 1 << 27;

/// The precomputed checks of the graph. A label `l = f·N + k` is family f with
/// rolling label σ_k; samples `s` are the object angles `s·Δψ/S`.
struct Tables {
    n: usize,
    labels: usize,
    samples: usize,
    /// u[s·N + k]: the contact of rolling label k at sample s.
    u: Vec<f64>,
    /// Fingertip angle of label l.
    alpha: Vec<f64>,
    /// finger_ok[(j·samples + s)·L + l].
    finger_ok: Vec<bool>,
    /// apart[((p·samples + s)·L + la)·L + lb]: pair p's fingers keep clear.
    apart: Vec<bool>,
    /// fc2[(s·N + ka)·N + kb]: the two contacts form an FC-2 contact.
    fc2: Vec<bool>,
    ws: Vec<EdgeWrenches>,
}

impl Tables {
    fn f(&self, j: usize, s: usize, l: usize) -> bool {
        self.finger_ok[(j * self.samples + s) * self.labels + l]
    }
    fn apart(&self, p: usize, s: usize, a: usize, b: usize) -> bool {
        self.apart[((p * self.samples + s) * self.labels + a) * self.labels + b]
    }
    fn fc2(&self, s: usize, la: usize, lb: usize) -> bool {
        let n = self.n;
        self.fc2[(s * n + la % n) * n + lb % n]
    }
    /// Whether labels `l` form a grasp of the graph at sample `s`.
    fn valid(&self, s: usize, l: [usize; 3]) -> bool {
        if !(0..3).all(|j| self.f(j, s, l[j])) {
            return false;
        }
        let mut any_fc2 = false;
        for (p, &(a, b)) in PAIRS.iter().enumerate() {
            if !self.apart(p, s, l[a], l[b]) {
                return false;
            }
            any_fc2 |= self.fc2(s, l[a], l[b]);
        }
        any_fc2 || {
            let w = |j: usize| &self.ws[s * self.n + l[j] % self.n];
            let (a, b, c) = (w(0), w(1), w(2));
            fc_unit(&[a[0], a[1], b[0], b[1], c[0], c[1]])
        }
    }
}

fn build_tables<C: PlanarCurve + ?Sized>(
    m: &Manipulation<'_, C>,
    chart: &RollingChart<'_, C>,
    n: usize,
    families: &[f64],
    psis: &[f64],
) -> Tables {
    let hand: &Hand = m.hand;
    let samples = psis.len();
    let labels = n * families.len();
    let t = chart.period();
    let sigma: Vec<f64> = (0..n).map(|k| k as f64 * t / n as f64).collect();
    let u: Vec<f64> = (0..samples * n)
        .into_par_iter()
        .map(|i| chart.u_at(sigma[i % n] - psis[i / n]))
        .collect();
    let alpha: Vec<f64> = (0..labels)
        .map(|l| {
            let psi = families[l / n];
            let nn = nalgebra::Rotation2::new(psi)
                * m.curve.outward_normal(chart.u_at(sigma[l % n] - psi));
            (-nn.y).atan2(-nn.x) - hand.placement_tip_angle
        })
        .collect();
    let outline = super::hand::Outline::new(m.curve);
    let polys: Vec<Vec<Vector2<f64>>> = psis
        .iter()
        .map(|&p| outline.placed(p, Vector2::zeros()))
        .collect();
    // Per finger: the posture, if allowed.
    let postures: Vec<Option<[f64; 3]>> = (0..3 * samples * labels)
        .into_par_iter()
        .map(|i| {
            let (j, s, l) = (i / (samples * labels), (i / labels) % samples, i % labels);
            let (psi, uu) = (psis[s], u[s * n + l % n]);
            if m.tip_contact(psi, uu, alpha[l]).abs() > hand.tip_arc {
                return None;
            }
            let q = hand.ik(j, m.tip_centre(psi, Vector2::zeros(), uu), alpha[l])?;
            hand.finger_object_ok(j, &q, &polys[s]).then_some(q)
        })
        .collect();
    let finger_ok: Vec<bool> = postures.iter().map(Option::is_some).collect();
    let ws: Vec<EdgeWrenches> = u
        .iter()
        .map(|&uu| unit_edge_wrenches(m.curve, uu, m.mu))
        .collect();
    let coincident = super::tolerance::COINCIDENT * m.curve.size();
    let fc2: Vec<bool> = (0..samples * n * n)
        .into_par_iter()
        .map(|i| {
            let (s, ka, kb) = (i / (n * n), (i / n) % n, i % n);
            let (ua, ub) = (u[s * n + ka], u[s * n + kb]);
            if ka == kb || (m.curve.point(ua) - m.curve.point(ub)).norm() <= coincident {
                return false;
            }
            let (wa, wb) = (&ws[s * n + ka], &ws[s * n + kb]);
            fc_unit(&[wa[0], wa[1], wb[0], wb[1]])
        })
        .collect();
    let apart: Vec<bool> = (0..3 * samples * labels * labels)
        .into_par_iter()
        .map(|i| {
            let (p, s) = (
                i / (samples * labels * labels),
                (i / (labels * labels)) % samples,
            );
            let (la, lb) = ((i / labels) % labels, i % labels);
            let (a, b) = PAIRS[p];
            let pa = postures[(a * samples + s) * labels + la];
            let pb = postures[(b * samples + s) * labels + lb];
            let (Some(qa), Some(qb)) = (pa, pb) else {
                return false;
            };
            let (ua, ub) = (u[s * n + la % n], u[s * n + lb % n]);
            la % n != lb % n
                && (m.curve.point(ua) - m.curve.point(ub)).norm() > coincident
                && hand.fingers_apart(a, &qa, b, &qb)
        })
        .collect();
    Tables {
        n,
        labels,
        samples,
        u,
        alpha,
        finger_ok,
        apart,
        fc2,
        ws,
    }
}

fn plan_error(reason: String) -> PlanarError {
    PlanarError::InvalidOption {
        what: "manipulation plan",
        reason,
    }
}

/// The nodes of one object angle: the labels each finger can take there (its
/// posture allowed), and the mixed-radix numbering of their triples.
struct Layer {
    /// The allowed labels of each finger, ascending.
    labels: [Vec<u16>; 3],
    /// index[j][l]: the position of label l in `labels[j]`, or `u16::MAX`.
    index: [Vec<u16>; 3],
    /// The first node id of this angle.
    base: usize,
    /// The first line id of this angle for each lifted finger.
    line_base: [usize; 3],
}

impl Layer {
    fn size(&self) -> usize {
        self.labels.iter().map(Vec::len).product()
    }
    fn id(&self, i: [usize; 3]) -> usize {
        self.base + (i[0] * self.labels[1].len() + i[1]) * self.labels[2].len() + i[2]
    }
    fn decode(&self, x: usize) -> [usize; 3] {
        let r = x - self.base;
        let (v1, v2) = (self.labels[1].len(), self.labels[2].len());
        [r / (v1 * v2), (r / v2) % v1, r % v2]
    }
    fn index_of(&self, l: [usize; 3]) -> Option<[usize; 3]> {
        let mut i = [0; 3];
        for j in 0..3 {
            let k = self.index[j][l[j]];
            if k == u16::MAX {
                return None;
            }
            i[j] = k as usize;
        }
        Some(i)
    }
    fn labels_of(&self, i: [usize; 3]) -> [usize; 3] {
        [0, 1, 2].map(|j| self.labels[j][i[j]] as usize)
    }
}

/// Plans the manipulation of [`PlanOptions::turn`] with the fewest relocations of
/// the discretised graph (see the module docs) and executes it: the rolling phases
/// by [`Manipulation::roll`] (the integrated (7.52)–(7.53), every step checked),
/// the relocations by placing the finger at its new label.
///
/// Three fingers only. Errors when the options are unusable, or when no plan of
/// the graph reaches the goal (the message gives the largest angle reached).
pub fn plan_manipulation<C: PlanarCurve + ?Sized>(
    m: &Manipulation<'_, C>,
    opts: &PlanOptions,
) -> Result<ManipulationPlan, PlanarError> {
    if m.hand.len() != 3 {
        return Err(plan_error(format!(
            "the gait planner needs three fingers, the hand has {}",
            m.hand.len()
        )));
    }
    if !(opts.turn.is_finite() && opts.turn > 0.0 && opts.turn <= 4.0 * std::f64::consts::PI) {
        return Err(plan_error(format!(
            "the turn must lie in (0°, 720°], got {}°",
            opts.turn.to_degrees()
        )));
    }
    if !(opts.angle_step.is_finite() && opts.angle_step > 0.0) {
        return Err(plan_error(format!(
            "the angle step must be positive, got {}°",
            opts.angle_step.to_degrees()
        )));
    }
    if !(4..=MAX_GRID).contains(&opts.grid) {
        return Err(plan_error(format!(
            "the grid must have 4 to {MAX_GRID} rolling labels per finger, got {}",
            opts.grid
        )));
    }
    if !(1..=MAX_FAMILIES).contains(&opts.families) {
        return Err(plan_error(format!(
            "there must be 1 to {MAX_FAMILIES} posture families, got {}",
            opts.families
        )));
    }
    if !(1..=64).contains(&opts.sub_steps) {
        return Err(plan_error(format!(
            "sub-steps must lie in 1..=64, got {}",
            opts.sub_steps
        )));
    }
    let steps = (opts.turn / opts.angle_step - 1e-9).ceil().max(1.0);
    if steps > MAX_ANGLES as f64 {
        return Err(plan_error(format!(
            "{steps} angle steps is more than {MAX_ANGLES}; take a larger step"
        )));
    }
    let steps = steps as usize;
    let dpsi = opts.turn / steps as f64;
    let sub = opts.sub_steps;
    let n = opts.grid;
    let chart = RollingChart::new(m.curve, m.hand.tip_radius)?;
    let psis: Vec<f64> = (0..=steps * sub)
        .map(|s| s as f64 * dpsi / sub as f64)
        .collect();
    let pair_table = 3 * psis.len() * (n * opts.families).pow(2);
    if pair_table > MAX_PAIR_TABLE {
        return Err(plan_error(format!(
            "{} angle samples and {} labels per finger need a pair table of {pair_table} entries, more than {MAX_PAIR_TABLE}; take fewer labels, families or sub-steps, or a larger step",
            psis.len(),
            n * opts.families
        )));
    }
    let families: Vec<f64> = (0..opts.families)
        .map(|f| f as f64 * opts.turn / opts.families as f64)
        .collect();
    let t = build_tables(m, &chart, n, &families, &psis);
    let nl = t.labels;
    // The layers: per angle, the labels each finger may take.
    let mut layers: Vec<Layer> = Vec::with_capacity(steps + 1);
    let (mut base, mut line_base) = (0usize, 0usize);
    for mm in 0..=steps {
        let s = mm * sub;
        let labels: [Vec<u16>; 3] = [0, 1, 2].map(|j| {
            (0..nl)
                .filter(|&l| t.f(j, s, l))
                .map(|l| l as u16)
                .collect()
        });
        let index = [0, 1, 2].map(|j| {
            let mut ix = vec![u16::MAX; nl];
            for (i, &l) in labels[j].iter().enumerate() {
                ix[l as usize] = i as u16;
            }
            ix
        });
        let mut lb = [0; 3];
        for j in 0..3 {
            let (a, b) = PAIRS[OTHERS[j]];
            lb[j] = line_base;
            line_base += labels[a].len() * labels[b].len();
        }
        let layer = Layer {
            labels,
            index,
            base,
            line_base: lb,
        };
        base += layer.size();
        layers.push(layer);
        if base > MAX_NODES {
            return Err(plan_error(format!(
                "the graph has more than {MAX_NODES} nodes; take fewer labels or families, or a larger step"
            )));
        }
    }
    let total = base;
    let layer_of = |x: usize| layers.partition_point(|l| l.base <= x) - 1;
    const UNSEEN: u8 = u8::MAX;
    let mut level = vec![UNSEEN; total];
    let mut how = vec![0u8; total];
    let mut line_src = vec![u16::MAX; line_base];
    let mut queue: VecDeque<(u32, u8)> = VecDeque::new();
    let l0 = &layers[0];
    let starts: Vec<usize> = (0..l0.size())
        .into_par_iter()
        .filter(|&r| t.valid(0, l0.labels_of(l0.decode(r))))
        .collect();
    for &x in &starts {
        level[x] = 0;
        queue.push_back((x as u32, 0));
    }
    let (mut expanded, mut best_m) = (0u64, 0usize);
    let mut goal = None;
    while let Some((x, d)) = queue.pop_front() {
        let x = x as usize;
        if level[x] != d {
            continue;
        }
        let mm = layer_of(x);
        if mm == steps {
            goal = Some(x);
            break;
        }
        expanded += 1;
        best_m = best_m.max(mm);
        let layer = &layers[mm];
        let i = layer.decode(x);
        let l = layer.labels_of(i);
        // Roll one angle step, checked at every sub-step.
        if let Some(ni) = layers[mm + 1].index_of(l) {
            let y = layers[mm + 1].id(ni);
            if level[y] > d && (1..=sub).all(|k| t.valid(mm * sub + k, l)) {
                level[y] = d;
                how[y] = 1;
                queue.push_front((y as u32, d));
            }
        }
        // Relocate finger j while the other two hold the object (FC-2).
        let s = mm * sub;
        if d >= UNSEEN - 1 {
            continue;
        }
        for j in 0..3 {
            let (a, b) = PAIRS[OTHERS[j]];
            if !t.fc2(s, l[a], l[b]) {
                continue;
            }
            let line = layer.line_base[j] + i[a] * layer.labels[b].len() + i[b];
            if line_src[line] != u16::MAX {
                continue;
            }
            line_src[line] = i[j] as u16;
            for (kk, &lj) in layer.labels[j].iter().enumerate() {
                let (mut i2, mut l2) = (i, l);
                i2[j] = kk;
                l2[j] = lj as usize;
                let y = layer.id(i2);
                if kk != i[j] && level[y] > d + 1 && t.valid(s, l2) {
                    level[y] = d + 1;
                    how[y] = 2 + j as u8;
                    queue.push_back((y as u32, d + 1));
                }
            }
        }
    }
    let Some(goal) = goal else {
        return Err(plan_error(format!(
            "no plan of the graph turns the object by {:.1}°: the largest angle reached is {:.1}° ({} start grasps, {n} rolling labels, {} families, step {:.3}°)",
            opts.turn.to_degrees(),
            (best_m as f64 * dpsi).to_degrees(),
            starts.len(),
            opts.families,
            dpsi.to_degrees()
        )));
    };
    let cost = level[goal];
    // 0-1 BFS: every node of a level below the goal's was expanded before it.
    let below = level.iter().filter(|&&l| l < cost).count() as u64;
    // Walk back from the goal: labels per angle.
    let mut path: Vec<(usize, [usize; 3])> = Vec::new();
    let mut x = goal;
    loop {
        let mm = layer_of(x);
        let layer = &layers[mm];
        let i = layer.decode(x);
        path.push((mm, layer.labels_of(i)));
        match how[x] {
            0 => break,
            1 => {
                let prev = &layers[mm - 1];
                let pi = prev
                    .index_of(layer.labels_of(i))
                    .ok_or_else(|| plan_error("internal: a roll without its start".into()))?;
                x = prev.id(pi);
            }
            h => {
                let j = (h - 2) as usize;
                let (a, b) = PAIRS[OTHERS[j]];
                let mut i2 = i;
                i2[j] = line_src[layer.line_base[j] + i[a] * layer.labels[b].len() + i[b]] as usize;
                x = layer.id(i2);
            }
        }
    }
    path.reverse();
    let stats = SearchStats {
        angles: steps + 1,
        angle_step: dpsi,
        grid: n,
        families: opts.families,
        period: chart.period(),
        nodes: total as u64,
        starts: starts.len() as u64,
        expanded,
        expanded_below: below,
    };
    execute(m, &t, &path, dpsi, sub, cost as usize, stats)
}

fn execute<C: PlanarCurve + ?Sized>(
    m: &Manipulation<'_, C>,
    t: &Tables,
    path: &[(usize, [usize; 3])],
    dpsi: f64,
    sub: usize,
    relocations: usize,
    stats: SearchStats,
) -> Result<ManipulationPlan, PlanarError> {
    let n = t.n;
    let (_, l0) = path[0];
    let u0: Vec<f64> = l0.iter().map(|&l| t.u[l % n]).collect();
    let a0: Vec<f64> = l0.iter().map(|&l| t.alpha[l]).collect();
    let describe = |(v, f): (Violation, Option<usize>)| {
        format!(
            "{}{}",
            v.describe(),
            f.map_or(String::new(), |f| format!(" (finger {})", f + 1))
        )
    };
    let mut state = m
        .grasp(0.0, &u0, &a0)
        .map_err(|e| plan_error(format!("the start grasp fails: {}", describe(e))))?;
    let mut phases: Vec<Phase> = Vec::new();
    let mut i = 0;
    while i + 1 < path.len() {
        let (ma, la) = path[i];
        let (mb, lb) = path[i + 1];
        if mb == ma + 1 {
            // A run of rolls.
            let mut e = i + 1;
            while e + 1 < path.len() && path[e + 1].0 == path[e].0 + 1 {
                e += 1;
            }
            let me = path[e].0;
            let turn = (me - ma) as f64 * dpsi;
            let out = m.roll(&state, &ObjectMotion::rotation(), turn, (me - ma) * sub);
            if let RollEnd::Stopped { violation, finger } = out.end {
                return Err(plan_error(format!(
                    "executing the roll from {:.2}° to {:.2}° stopped at {:.2}°: {}",
                    (ma as f64 * dpsi).to_degrees(),
                    (me as f64 * dpsi).to_degrees(),
                    out.states.last().map_or(0.0, |s| s.psi.to_degrees()),
                    describe((violation, finger))
                )));
            }
            state = out.states[out.states.len() - 1].clone();
            phases.push(Phase {
                kind: PhaseKind::Roll,
                states: out.states,
                lifted: None,
            });
            i = e;
        } else {
            let j = (0..3).find(|&j| la[j] != lb[j]).unwrap_or(0);
            let s = ma * sub;
            let mut u = state.contacts.clone();
            let mut alpha = state.tip_angles.clone();
            let mut tip = state.tip_contacts.clone();
            u[j] = t.u[s * n + lb[j] % n];
            alpha[j] = t.alpha[lb[j]];
            tip[j] = m.tip_contact(state.psi, u[j], alpha[j]);
            let c = Vector2::new(state.centre[0], state.centre[1]);
            let next = m
                .state(state.psi, c, &u, &tip, &alpha, Some(&state.joints))
                .map_err(|e| plan_error(format!("relocating finger {}: {}", j + 1, describe(e))))?;
            phases.push(Phase {
                kind: PhaseKind::Gait,
                states: vec![state.clone(), next.clone()],
                lifted: Some(j),
            });
            state = next;
            i += 1;
        }
    }
    let rolls = phases.iter().filter(|p| p.kind == PhaseKind::Roll).count();
    let gaiting_motions = phases
        .iter()
        .enumerate()
        .filter(|(i, p)| {
            p.kind == PhaseKind::Gait && (*i == 0 || phases[i - 1].kind == PhaseKind::Roll)
        })
        .count();
    Ok(ManipulationPlan {
        turned: state.psi,
        phases,
        relocations,
        rolls,
        gaiting_motions,
        stats,
    })
}

/// The force-closure finger sets of a state as the reports print them, 1-based:
/// `{1,2} {1,2,3}`.
pub fn finger_sets_text(sets: &[Vec<usize>]) -> String {
    let s: Vec<String> = sets
        .iter()
        .map(|f| {
            let n: Vec<String> = f.iter().map(|i| (i + 1).to_string()).collect();
            format!("{{{}}}", n.join(","))
        })
        .collect();
    s.join(" ")
}

/// Contact parameters as the reports print them: `(0.125, 1.571, 3.000)`.
pub fn contacts_text(u: &[f64]) -> String {
    let s: Vec<String> = u.iter().map(|x| format!("{x:.3}")).collect();
    format!("({})", s.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planar::hand::wrap_pi;
    use crate::planar::Ellipse;

    const HAND: &str = include_str!("../../../../fixtures/hands/fig7-14-three-fingers.toml");

    /// A coarse graph of the thesis' example (4° steps, 36 labels).
    fn coarse() -> PlanOptions {
        PlanOptions {
            angle_step: 4f64.to_radians(),
            grid: 36,
            ..PlanOptions::default()
        }
    }

    #[test]
    fn the_example_plan_keeps_force_closure_at_every_instant() {
        let e = Ellipse::new(4.0, 2.5).unwrap();
        let hand = Hand::from_toml(HAND).unwrap();
        let m = Manipulation::new(&e, 0.3, &hand).unwrap();
        let plan = plan_manipulation(&m, &coarse()).unwrap();
        assert!((plan.turned - 120f64.to_radians()).abs() < 1e-9);
        let gaits = plan
            .phases
            .iter()
            .filter(|p| p.kind == PhaseKind::Gait)
            .count();
        assert_eq!(gaits, plan.relocations);
        assert!(plan.relocations >= 1, "rolling alone cannot turn it 120°");
        let mut last: Option<&HandState> = None;
        for p in &plan.phases {
            // Phases join up.
            if let Some(l) = last {
                assert_eq!(l, &p.states[0]);
            }
            last = p.states.last();
            for st in &p.states {
                assert!(!st.fc_sets.is_empty(), "FC lost at ψ = {}", st.psi);
            }
            match p.kind {
                PhaseKind::Roll => {
                    for w in p.states.windows(2) {
                        assert!(w[1].psi > w[0].psi);
                        for i in 0..3 {
                            // Continuous contacts and joints; no spin.
                            assert!(wrap_pi(w[1].contacts[i] - w[0].contacts[i]).abs() < 0.05);
                            assert_eq!(w[1].tip_angles[i], w[0].tip_angles[i]);
                            for k in 0..3 {
                                assert!((w[1].joints[i][k] - w[0].joints[i][k]).abs() < 0.2);
                            }
                        }
                    }
                }
                PhaseKind::Gait => {
                    let j = p.lifted.unwrap();
                    let (a, b) = (&p.states[0], &p.states[1]);
                    assert_eq!(a.psi, b.psi);
                    // While finger j is in the air the other two are an FC-2 contact.
                    let pair: Vec<usize> = (0..3).filter(|&i| i != j).collect();
                    assert!(a.fc_sets.contains(&pair), "{:?} lifting {j}", a.fc_sets);
                    for i in pair {
                        assert_eq!(a.contacts[i], b.contacts[i]);
                    }
                    assert_ne!(a.contacts[j], b.contacts[j]);
                }
            }
        }
    }

    #[test]
    fn no_start_grasp_rolls_through_the_turn() {
        // Independently of the search: integrate (7.52)–(7.53) from every start
        // grasp of the graph; none reaches 120° without a relocation, so a plan
        // needs at least one.
        let e = Ellipse::new(4.0, 2.5).unwrap();
        let hand = Hand::from_toml(HAND).unwrap();
        let m = Manipulation::new(&e, 0.3, &hand).unwrap();
        let o = coarse();
        let chart = RollingChart::new(&e, hand.tip_radius).unwrap();
        let fam: Vec<f64> = (0..3).map(|f| f as f64 * o.turn / 3.0).collect();
        let psis = [0.0];
        let t = build_tables(&m, &chart, o.grid, &fam, &psis);
        let mut starts = 0;
        let nl = t.labels;
        for a in 0..nl {
            for b in 0..nl {
                for c in 0..nl {
                    let l = [a, b, c];
                    if !t.valid(0, l) {
                        continue;
                    }
                    starts += 1;
                    let u: Vec<f64> = l.iter().map(|&x| t.u[x % t.n]).collect();
                    let al: Vec<f64> = l.iter().map(|&x| t.alpha[x]).collect();
                    let s0 = m.grasp(0.0, &u, &al).unwrap();
                    let out = m.roll(&s0, &ObjectMotion::rotation(), o.turn, 60);
                    assert_ne!(out.end, RollEnd::Completed, "{l:?}");
                }
            }
        }
        let plan = plan_manipulation(&m, &o).unwrap();
        assert_eq!(plan.stats.starts, starts);
    }

    /// The fewest relocations by a plain 0-1 BFS over every triple of labels with
    /// every edge listed (no layers, no line closure), on the same checks.
    fn naive_fewest(m: &Manipulation<'_, Ellipse>, o: &PlanOptions) -> Option<u8> {
        let chart = RollingChart::new(m.curve, m.hand.tip_radius).unwrap();
        let steps = (o.turn / o.angle_step - 1e-9).ceil() as usize;
        let dpsi = o.turn / steps as f64;
        let psis: Vec<f64> = (0..=steps * o.sub_steps)
            .map(|s| s as f64 * dpsi / o.sub_steps as f64)
            .collect();
        let fam: Vec<f64> = (0..o.families)
            .map(|f| f as f64 * o.turn / o.families as f64)
            .collect();
        let t = build_tables(m, &chart, o.grid, &fam, &psis);
        let nl = t.labels;
        let id = |mm: usize, l: [usize; 3]| ((mm * nl + l[0]) * nl + l[1]) * nl + l[2];
        let mut level = vec![u8::MAX; (steps + 1) * nl * nl * nl];
        let mut q = VecDeque::new();
        for a in 0..nl {
            for b in 0..nl {
                for c in 0..nl {
                    if t.valid(0, [a, b, c]) {
                        level[id(0, [a, b, c])] = 0;
                        q.push_back((0, [a, b, c]));
                    }
                }
            }
        }
        while let Some((mm, l)) = q.pop_front() {
            let d = level[id(mm, l)];
            if mm == steps {
                return Some(d);
            }
            let s = mm * o.sub_steps;
            if (1..=o.sub_steps).all(|k| t.valid(s + k, l)) && level[id(mm + 1, l)] > d {
                level[id(mm + 1, l)] = d;
                q.push_front((mm + 1, l));
            }
            for j in 0..3 {
                let (a, b) = PAIRS[OTHERS[j]];
                if !t.fc2(s, l[a], l[b]) {
                    continue;
                }
                for x in 0..nl {
                    let mut l2 = l;
                    l2[j] = x;
                    if x != l[j] && t.valid(s, l2) && level[id(mm, l2)] > d + 1 {
                        level[id(mm, l2)] = d + 1;
                        q.push_back((mm, l2));
                    }
                }
            }
        }
        None
    }

    #[test]
    fn the_search_agrees_with_a_plain_bfs() {
        let e = Ellipse::new(4.0, 2.5).unwrap();
        let hand = Hand::from_toml(HAND).unwrap();
        let m = Manipulation::new(&e, 0.3, &hand).unwrap();
        let mut found = 0;
        for (grid, families, step) in [(12, 2, 8.0), (24, 1, 8.0), (36, 1, 6.0), (18, 2, 6.0)] {
            let o = PlanOptions {
                grid,
                families,
                angle_step: f64::to_radians(step),
                ..PlanOptions::default()
            };
            let plain = naive_fewest(&m, &o);
            match plan_manipulation(&m, &o) {
                Ok(p) => {
                    found += 1;
                    assert_eq!(Some(p.relocations as u8), plain, "{o:?}");
                }
                Err(err) => {
                    assert!(err.to_string().contains("no plan"), "{err}");
                    assert_eq!(plain, None, "{o:?}");
                }
            }
        }
        assert!(found > 0);
    }

    #[test]
    fn bad_options_are_errors() {
        let e = Ellipse::new(4.0, 2.5).unwrap();
        let hand = Hand::from_toml(HAND).unwrap();
        let m = Manipulation::new(&e, 0.3, &hand).unwrap();
        for (o, says) in [
            (
                PlanOptions {
                    grid: 2,
                    ..coarse()
                },
                "grid",
            ),
            (
                PlanOptions {
                    families: 0,
                    ..coarse()
                },
                "families",
            ),
            (
                PlanOptions {
                    turn: 0.0,
                    ..coarse()
                },
                "turn",
            ),
            (
                PlanOptions {
                    angle_step: f64::NAN,
                    ..coarse()
                },
                "step",
            ),
            (
                PlanOptions {
                    sub_steps: 0,
                    ..coarse()
                },
                "sub-steps",
            ),
        ] {
            let e = plan_manipulation(&m, &o).unwrap_err().to_string();
            assert!(e.contains(says), "{e}");
        }
        let mut two = hand.clone();
        two.fingers.pop();
        let m2 = Manipulation::new(&e, 0.3, &two).unwrap();
        assert!(plan_manipulation(&m2, &coarse())
            .unwrap_err()
            .to_string()
            .contains("three fingers"));
    }
}
