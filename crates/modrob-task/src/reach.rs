//! A sound reach bound for the workspace check (6.4.1): before the NIK is run at a
//! task point, prove — when it can be proved cheaply — that no joint values put the
//! end link's origin within the NIK's tolerance of the point, so the NIK would not
//! converge there and the ACEF is 0 (6.4: "there is no need to proceed").
//!
//! For a serial chain of revolute joints (R, limited R: the NIK ignores limits) with
//! dyads `T_{i−1,i}(θ_i) = e^{ξ̂_i θ_i} T_{i−1,i}(0)` (5.12), let `L_i(y)` be the
//! distance from a point `y` of frame `i` to the set of positions the end link's
//! origin can take when joints `i+1, …, n` move. Then
//!
//! - `L_n(y) = |y|` (the end link's frame), and `L_{n−1}(y)` is the distance from
//!   `y` to the circle the end link's origin runs over about joint `n`'s axis, in
//!   closed form;
//! - `L_{i−1}(y) = min_θ L_i(T_{i−1,i}(0)⁻¹ e^{−ξ̂_i θ} y)`: the argument runs over a
//!   circle of radius `ρ` = the distance of `y` from joint `i`'s axis;
//! - `L_i` is a distance to a set, so 1-Lipschitz: on an arc of half-width `h` the
//!   argument stays within the chord `2ρ sin(h/2)` of the arc's midpoint, and
//!   `L_{i−1}(y) > t` follows when `L_i(z_mid) > t + 2ρ sin(h/2)` on every arc;
//! - cheap shortcuts: `L_i(y) ≥ |y| − S_i` and `L_i(y) ≥ m_i − |y|`, with `S_i` an
//!   upper and `m_i` a lower bound on `|p_end|` in frame `i` (triangle inequality
//!   over the dyads: the origin of frame `i` seen from frame `i−1` runs over a circle
//!   about joint `i`'s axis, whose farthest and nearest points from the origin are
//!   exact).
//!
//! - axis boxes: the set reachable when joints `i, …, n` move is symmetric about
//!   joint `i`'s axis, so `L_i(y)` is at least the distance, in the half-plane of
//!   axial and radial coordinates about that axis, from `y` to a box bounding the
//!   set there; the boxes are computed once from the end link back (exact along
//!   parallel axes: a chain of parallel axes keeps the end link's origin in a plane
//!   normal to them), and tested at every node of the search;
//! - consecutive coaxial joints are merged into one (they turn the chain alike), and
//!   a last joint whose axis passes through the end link's origin is dropped (it
//!   does not move it);
//! - where the search can stop: from the first joint whose axis is parallel to all
//!   the later ones, the end link's origin moves in a plane and the axis box is the
//!   set itself (an annulus), so its distance is `L_i` exactly; where the last two
//!   axes meet at a point, the set of the last two joints is a zone of a sphere about
//!   it, whose distance is exact in closed form (`Zone`). Either way the branch and
//!   bound runs over one joint fewer (for most 5-DOF chains of Table 4.3, over three
//!   joint circles instead of four).
//!
//! [`ReachBound::proves_unreachable`] decides `L_0(p) > t` by branch and bound over
//! the arcs, depth first, with a fixed budget of arc evaluations; it answers `true`
//! only when the inequality is proved, so every point it rules out is one the NIK
//! cannot reach, and the ACEF is the same with and without it. Prismatic, helical
//! and cylindrical joints move the chain without bound, so chains with one have no
//! reach bound ([`ReachBound::new`] returns `None`).

use crate::tolerance;
use modrob_aim::JointKind;
use modrob_kinematics::assembly::{AssemblyModel, NodeKind};
use modrob_kinematics::ports::Motion;
use modrob_kinematics::{Model, Pose};
use nalgebra::{Matrix3, Vector3};

/// One revolute dyad of the chain, as the bound uses it.
#[derive(Clone, Debug)]
struct Joint {
    /// The point of the axis nearest the origin of the predecessor frame.
    q0: Vector3<f64>,
    /// The axis' unit direction (predecessor frame).
    w: Vector3<f64>,
    /// `T(0)`'s rotation transposed: maps predecessor-frame vectors to the successor frame.
    r0t: Matrix3<f64>,
    /// `T(0)`'s translation (predecessor frame).
    t0: Vector3<f64>,
    /// Bounds on the end link's origin over all values of this joint and those
    /// after it, in cylindrical coordinates about this joint's axis.
    cyl: AxisBox,
    /// The centre of the circle the successor's origin runs over about the axis
    /// (predecessor frame).
    centre: Vector3<f64>,
    /// Its radius.
    radius: f64,
}

impl Joint {
    /// The dyad of the axis through `q0` (its point nearest the predecessor's
    /// origin) along the unit `w`, with `T(0)` = `initial` (predecessor frame).
    fn new(q0: Vector3<f64>, w: Vector3<f64>, initial: &Pose) -> Self {
        Joint {
            q0,
            w,
            r0t: initial.rotation.matrix().transpose(),
            t0: initial.translation.vector,
            cyl: AxisBox {
                a: (0.0, 0.0),
                r: (0.0, 0.0),
            },
            centre: Vector3::zeros(),
            radius: 0.0,
        }
    }
}

/// Bounds on a set of points symmetric about an axis (the positions the end link's
/// origin can take when a joint and those after it move): every point `x` of the
/// set has axial coordinate `(x − q0)·w ∈ [a.0, a.1]` and distance from the axis
/// in `[r.0, r.1]`.
#[derive(Clone, Copy, Debug)]
struct AxisBox {
    a: (f64, f64),
    r: (f64, f64),
}

/// The set of positions of the end link's origin when the last two joints move and
/// their axes meet at a point (the predecessor frame of the second-last joint): a
/// zone of the sphere about the meeting point `c` of radius `radius`, the points
/// whose angle from the second-last axis `w` lies in `[lo, hi]`.
#[derive(Clone, Copy, Debug)]
struct Zone {
    c: Vector3<f64>,
    w: Vector3<f64>,
    radius: f64,
    lo: f64,
    hi: f64,
}

impl Zone {
    /// The zone of joint `a` (second-last) and `b` (last), and how far from a
    /// common point their axes pass (`None` when they are parallel or pass farther
    /// apart than [`tolerance::REACH_COAXIAL`]).
    ///
    /// In `a`'s predecessor frame at `a`'s zero, `b`'s axis is `R0 (q_b + s w_b) +
    /// t0` and the end link's origin (at `b`'s zero) `e = R0 t0_b + t0`; `b` turns
    /// `e` over a cone about `w_b'` = `R0 w_b` of half-angle `β` = ∠(e − c, w_b'),
    /// on the sphere of radius `|e − c|`, and the angle of its points from `w_a`
    /// runs over `[|γ − β|, min(γ + β, 2π − γ − β)]` with `γ` = ∠(w_a, w_b')
    /// (spherical triangle), every value between taken; turning about `w_a` sweeps
    /// the zone.
    fn of(a: &Joint, b: &Joint) -> Option<(Zone, f64)> {
        let r0 = a.r0t.transpose();
        let (wb, qb) = (r0 * b.w, r0 * b.q0 + a.t0);
        let e = r0 * b.t0 + a.t0;
        let n = a.w.cross(&wb);
        let sine = n.norm();
        if sine < tolerance::REACH_COAXIAL {
            return None;
        }
        // The points of the two axes nearest each other, and their midpoint.
        let d = qb - a.q0;
        let gap = d.dot(&n).abs() / sine;
        if gap >= tolerance::REACH_COAXIAL {
            return None;
        }
        let (wa_wb, d_wa, d_wb) = (a.w.dot(&wb), d.dot(&a.w), d.dot(&wb));
        let s = (d_wa - wa_wb * d_wb) / (sine * sine);
        let s2 = (wa_wb * d_wa - d_wb) / (sine * sine);
        let c = (a.q0 + a.w * s + qb + wb * s2) * 0.5;
        let v = e - c;
        let radius = v.norm();
        let angle = |x: &Vector3<f64>, y: &Vector3<f64>| x.cross(y).norm().atan2(x.dot(y));
        let gamma = angle(&a.w, &wb);
        let beta = if radius > 0.0 { angle(&v, &wb) } else { 0.0 };
        let tau = std::f64::consts::TAU;
        let zone = Zone {
            c,
            w: a.w,
            radius,
            lo: (gamma - beta).abs(),
            hi: (gamma + beta).min(tau - gamma - beta),
        };
        Some((zone, gap))
    }

    /// The squared distance from `y` to the zone: in the half-plane of `y` through
    /// the axis, from `y` to the arc of the circle of `radius` about `c` between the
    /// angles `lo` and `hi` from `w`, the nearest point at `y`'s angle clamped to
    /// them (the distance to a point of the circle grows with the angle between).
    #[inline(always)]
    fn distance2(&self, y: &Vector3<f64>) -> f64 {
        let d = y - self.c;
        let a = d.dot(&self.w);
        let rho = (d - self.w * a).norm();
        let r = d.norm();
        let theta = rho.atan2(a);
        let gap = theta - theta.clamp(self.lo, self.hi);
        let h = (0.5 * gap).sin();
        (r - self.radius).powi(2) + 4.0 * r * self.radius * h * h
    }
}

/// The reach bound of a serial revolute chain from the base to one end link.
#[derive(Clone, Debug)]
pub struct ReachBound {
    joints: Vec<Joint>,
    /// `outer[i]`: upper bound on `|p_end|` in frame `i` (`outer[n] = 0`).
    outer: Vec<f64>,
    /// `inner[i]`: lower bound on `|p_end|` in frame `i` (`inner[n] = 0`).
    inner: Vec<f64>,
    budget: usize,
    give_up: f64,
    arcs: ArcTable,
    /// How far the chain the bound searches may put the end link's origin from
    /// where the robot's chain puts it (dropped joints, [`ReachBound::from_joints`]):
    /// added to every threshold.
    slack: f64,
    /// The first joint from which on every axis is parallel to the next: there the
    /// end link's origin moves in a plane normal to them and its [`AxisBox`] is
    /// exact (the set is the whole annulus the box describes), so the box's distance
    /// is `L_i` itself and the search goes no deeper.
    exact: usize,
    /// Where the last two axes meet (and are not parallel): the set of the last two
    /// joints, exact, and the search stops at the second-last joint.
    zone: Option<Zone>,
}

/// Arc evaluations [`ReachBound::proves_unreachable`] may spend on one point before
/// it gives up (and the NIK decides).
pub const REACH_BUDGET: usize = 4096;

/// The search gives up when sampled joint values come this near the point (catalog
/// length units).
pub const GIVE_UP: f64 = 0.05;

/// Arcs the circle of a joint is first cut into.
const FIRST_ARCS: usize = 4;

/// How often an arc is halved at most: arcs of depth `k` have half-width
/// `π / (FIRST_ARCS·2^k)`, and those of this depth (`π/4096`) are not split.
const MAX_DEPTH: usize = 10;

/// The most arcs the depth-first search of one joint holds at once: the first arcs
/// and, per halving, one more.
const MAX_OPEN_ARCS: usize = FIRST_ARCS + MAX_DEPTH + 1;

/// An arc of a joint's circle in the search: its midpoint's angle by its cosine and
/// sine, and its depth.
#[derive(Clone, Copy, Debug, Default)]
struct Arc {
    cos: f64,
    sin: f64,
    depth: usize,
}

/// What the search needs of arcs of every depth, computed once: the chord factor
/// `2 sin(h/2)` of the half-width `h`, and `cos h`, `sin h` (an arc's halves have
/// their midpoints half its half-width to either side of its own: the rotation by
/// the half-width of their depth).
/// Midpoints are then rotated, not evaluated by sine and cosine; the rounding this
/// adds (a few ulps over [`MAX_DEPTH`] rotations) is far below
/// [`tolerance::REACH_MARGIN`].
#[derive(Clone, Debug)]
struct ArcTable {
    chord: [f64; MAX_DEPTH + 1],
    cos: [f64; MAX_DEPTH + 1],
    sin: [f64; MAX_DEPTH + 1],
    /// The first arcs' midpoints `(2k + 1)·π / FIRST_ARCS`, as (cos, sin).
    first: [(f64, f64); FIRST_ARCS],
}

impl ArcTable {
    fn new() -> Self {
        let mut t = ArcTable {
            chord: [0.0; MAX_DEPTH + 1],
            cos: [0.0; MAX_DEPTH + 1],
            sin: [0.0; MAX_DEPTH + 1],
            first: [(0.0, 0.0); FIRST_ARCS],
        };
        let h0 = std::f64::consts::PI / FIRST_ARCS as f64;
        let mut h = h0;
        for k in 0..=MAX_DEPTH {
            t.chord[k] = 2.0 * (h / 2.0).sin();
            (t.sin[k], t.cos[k]) = h.sin_cos();
            h /= 2.0;
        }
        for (k, f) in t.first.iter_mut().enumerate() {
            let (s, c) = ((2 * k + 1) as f64 * h0).sin_cos();
            *f = (c, s);
        }
        t
    }
}

/// Whether `√x > t`, as `x.sqrt() > t` decides it (`t` = 0 or `t ≥ 10⁻¹⁵⁰`, so
/// that `t²` is a normal number), with the square root taken only when `x` is within
/// a relative `10⁻¹⁴` of `t²`: `fl(t²)·(1 ± 10⁻¹⁴)`, rounded, lies beyond
/// `t²(1 ± 0.99·10⁻¹⁴)`, so an `x` past it has `√x` beyond `t(1 ± 0.49·10⁻¹⁴)`,
/// which the rounding of the square root (a relative `2⁻⁵³`) cannot bring back to
/// `t`: the answer is that of the rounded square root, bit for bit (a NaN `x` too).
#[inline(always)]
fn sqrt_exceeds(x: f64, t: f64) -> bool {
    let tt = t * t;
    if x > tt * (1.0 + 1e-14) {
        true
    } else if x < tt * (1.0 - 1e-14) {
        false
    } else {
        x.sqrt() > t
    }
}

/// Whether `√x ≤ t`, as `x.sqrt() <= t` decides it: [`sqrt_exceeds`]'s complement
/// but for a NaN `x` (false for both).
#[inline(always)]
fn sqrt_at_most(x: f64, t: f64) -> bool {
    let tt = t * t;
    if x > tt * (1.0 + 1e-14) {
        false
    } else if x < tt * (1.0 - 1e-14) {
        true
    } else {
        x.sqrt() <= t
    }
}

/// The distance from `x` to the interval `[lo, hi]` (0 inside).
fn outside(x: f64, (lo, hi): (f64, f64)) -> f64 {
    (lo - x).max(x - hi).max(0.0)
}

/// The [`AxisBox`] of joint `j` (its axis in the predecessor frame), from that of
/// the next joint of the chain (`None`: `j` is the last, and the set before `j`
/// moves is the end link's origin alone).
///
/// The set `W_j` is `{e^{ξ̂θ}T(0)x : x ∈ W_{j+1}, θ}` (5.12), and rotating about
/// the axis changes neither coordinate, so both ranges are those of `T(0)x` over
/// `W_{j+1}`: the axial one is that of the linear form `x·u` (`u = R0ᵀw`, the axis
/// in the successor frame) and the radial one that of the distance from `x` to the
/// axis seen in the successor frame, `L' = {c + s u}`. Writing `x = q1 + α w1 + ρ e`
/// about the next axis (`α`, `ρ` in its box, `e ⊥ w1` a unit vector),
///
/// - `x·u ∈ q1·u + α (w1·u) ± ρ |u_⊥|` with `u_⊥` the part of `u` normal to `w1`;
/// - with `P` the projection normal to `u`, the distance is `|g(α) + ρ P e|`, where
///   `g(α) = P(q1 − c) + α P w1` runs over a segment and `|w1·u| ≤ |P e| ≤ 1`; it lies
///   between the gap separating the ranges of `|g|` and `ρ|P e|` and the sum of
///   their maxima.
///
/// When the axes are parallel (`P w1 = 0`, `u_⊥ = 0`) both ranges are exact for the
/// box of the next joint; a chain whose axes are all parallel keeps the end link's
/// origin in a plane normal to them, and the axial range is that plane.
fn axis_box(j: &Joint, next: Option<&Joint>) -> AxisBox {
    let u = j.r0t * j.w;
    let k = (j.t0 - j.q0).dot(&j.w);
    let c = j.r0t * (j.q0 - j.t0);
    let perp = |z: Vector3<f64>| z - u * z.dot(&u);
    let Some(nx) = next else {
        let d = perp(-c).norm();
        return AxisBox {
            a: (k, k),
            r: (d, d),
        };
    };
    let (a1, r1) = (nx.cyl.a, nx.cyl.r);
    let cw = nx.w.dot(&u);
    let u_perp = (u - nx.w * cw).norm();
    let base = nx.q0.dot(&u) + k;
    let (lo, hi) = {
        let (x, y) = (a1.0 * cw, a1.1 * cw);
        (x.min(y), x.max(y))
    };
    let a = (base + lo - r1.1 * u_perp, base + hi + r1.1 * u_perp);
    // |g(α)| over α ∈ a1: the segment g0 + α g1.
    let (g0, g1) = (perp(nx.q0 - c), perp(nx.w));
    let (e0, e1) = (g0 + g1 * a1.0, g0 + g1 * a1.1);
    let g_max = e0.norm().max(e1.norm());
    let g_min = {
        let d = e1 - e0;
        let dd = d.norm_squared();
        let s = if dd > 0.0 {
            (-e0.dot(&d) / dd).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (e0 + d * s).norm()
    };
    let (p_min, p_max) = (r1.0 * cw.abs().min(1.0), r1.1);
    let r = ((g_min - p_max).max(p_min - g_max).max(0.0), g_max + p_max);
    AxisBox { a, r }
}

impl ReachBound {
    /// The bound of the chain from `model`'s base to link `end` (0-based); `None` when
    /// a joint on the way is not purely revolute (its translation is unbounded) or
    /// `end` is not reached from the base.
    pub fn new(model: &Model, end: usize) -> Option<Self> {
        let mut path = Vec::new();
        let mut at = end;
        while at != model.base() {
            let d = model.parent_dyad(at)?;
            if d.motions.as_slice() != [Motion::Revolute] {
                return None;
            }
            path.push(d);
            at = d.predecessor;
        }
        path.reverse();
        let joints: Vec<Joint> = path
            .iter()
            .map(|d| Joint::new(d.line.nearest_point(), d.line.direction, &d.initial))
            .collect();
        Some(Self::from_joints(joints))
    }

    /// The bound of an assembly of real modules from its base to its TCP
    /// ([`AssemblyModel`]): the dyads read off the zero posture — joint `k`'s
    /// predecessor frame is joint `k − 1`'s frame (the world's for the first), its
    /// successor joint `k`'s own frame (the TCP's for the last), its axis the `z` of
    /// its frame — with the joints' position limits left out (a larger set, so the
    /// bound stays sound). `None` when a joint on the way is not revolute or the
    /// TCP moves with no joint.
    pub fn of_assembly(model: &AssemblyModel) -> Option<Self> {
        let zero = vec![0.0; model.dof()];
        let poses = model.forward(&zero).ok()?;
        let mut path = Vec::new();
        let mut at = Some(model.tcp);
        while let Some(i) = at {
            if let NodeKind::Joint { kind, .. } = model.nodes[i].kind {
                if kind != JointKind::Revolute {
                    return None;
                }
                path.push(i);
            }
            at = model.nodes[i].parent;
        }
        path.reverse();
        if path.is_empty() {
            return None;
        }
        let mut before = Pose::identity();
        let mut joints = Vec::with_capacity(path.len());
        for (k, &i) in path.iter().enumerate() {
            let axis = before.inverse() * poses[i];
            let w = axis.rotation * Vector3::z();
            let p = axis.translation.vector;
            let successor = if k + 1 == path.len() {
                poses[model.tcp]
            } else {
                poses[i]
            };
            let initial = before.inverse() * successor;
            joints.push(Joint::new(p - w * p.dot(&w), w, &initial));
            before = poses[i];
        }
        Some(Self::from_joints(joints))
    }

    /// The bound from the chain's revolute dyads in order from the base.
    fn from_joints(mut joints: Vec<Joint>) -> Self {
        // Consecutive coaxial joints turn the chain as one joint does:
        // `e^{ξ̂θ}T(0)e^{ξ̂'φ} = e^{ξ̂(θ ± φ)}T(0)` when `T(0)` maps the second axis onto
        // the first, so the pair is one joint with `T(0)T'(0)`.
        let mut k = 0;
        while k + 1 < joints.len() {
            let (a, b) = (&joints[k], &joints[k + 1]);
            let r0 = a.r0t.transpose();
            let (w, q) = (r0 * b.w, r0 * b.q0 + a.t0);
            let off = q - a.q0;
            let coaxial = w.cross(&a.w).norm() < tolerance::REACH_COAXIAL
                && (off - a.w * off.dot(&a.w)).norm() < tolerance::REACH_COAXIAL;
            if coaxial {
                let (head, tail) = joints.split_at_mut(k + 1);
                absorb(&mut head[k], &tail[0]);
                joints.remove(k + 1);
            } else {
                k += 1;
            }
        }
        // A last joint whose axis passes through the end link's origin does not move
        // it: `e^{ξ̂θ}T(0)·0 = T(0)·0` when `T(0)·0` lies on the axis, so the joint
        // before it carries `T(0)` and the joint is dropped (the set of positions is
        // the same; a distance `d` from the axis below `REACH_COAXIAL` moves it by
        // at most `d`, which `slack` adds to every threshold).
        let mut slack = 0.0;
        while let [.., a, b] = joints.as_mut_slice() {
            let off = b.t0 - b.q0;
            let d = (off - b.w * off.dot(&b.w)).norm();
            if d >= tolerance::REACH_COAXIAL {
                break;
            }
            absorb(a, b);
            slack += d;
            joints.pop();
        }
        let n = joints.len();
        for i in (0..n).rev() {
            let cyl = axis_box(&joints[i], joints.get(i + 1));
            let j = &mut joints[i];
            j.cyl = cyl;
            j.centre = j.q0 + j.w * (j.t0 - j.q0).dot(&j.w);
            j.radius = (j.t0 - j.centre).norm();
        }
        let mut exact = n.saturating_sub(1);
        while exact > 0 {
            let (a, b) = (&joints[exact - 1], &joints[exact]);
            if (a.r0t * a.w).cross(&b.w).norm() >= tolerance::REACH_COAXIAL {
                break;
            }
            exact -= 1;
        }
        let mut zone = None;
        if n >= 2 && exact == n - 1 {
            if let Some((z, gap)) = Zone::of(&joints[n - 2], &joints[n - 1]) {
                // Moving the last axis by `gap` onto the meeting point moves the end
                // link's origin by at most `2·gap`.
                zone = Some(z);
                slack += 2.0 * gap;
                exact = n - 2;
            }
        }
        let (mut outer, mut inner) = (vec![0.0; n + 1], vec![0.0; n + 1]);
        for i in (0..n).rev() {
            // The successor's origin seen from the predecessor runs over a circle
            // about the axis: centre offset `a` along it, radius `r` from it.
            let j = &joints[i];
            let d = j.t0 - j.q0;
            let a = d.dot(&j.w);
            let r = (d - j.w * a).norm();
            let far = (a * a + (j.q0.norm() + r).powi(2)).sqrt();
            let near = (a * a + (j.q0.norm() - r).powi(2)).sqrt();
            outer[i] = far + outer[i + 1];
            inner[i] = (near - outer[i + 1]).max(inner[i + 1] - far).max(0.0);
        }
        ReachBound {
            joints,
            outer,
            inner,
            budget: REACH_BUDGET,
            give_up: GIVE_UP,
            arcs: ArcTable::new(),
            slack,
            exact,
            zone,
        }
    }

    /// The same bound with another budget of arc evaluations per point, and another
    /// give-up distance: the search stops, unproved, as soon as it meets joint values
    /// that put the end link within `give_up` of the point (a point that near is
    /// likely reachable and would need fine arcs to rule out).
    pub fn with_budget(mut self, budget: usize, give_up: f64) -> Self {
        self.budget = budget;
        self.give_up = give_up;
        self
    }

    /// An upper bound on the distance from the base frame's origin to the end link's
    /// origin, over all joint values.
    pub fn max_reach(&self) -> f64 {
        self.outer[0] + self.slack
    }

    /// A lower bound on that distance.
    pub fn min_reach(&self) -> f64 {
        (self.inner[0] - self.slack).max(0.0)
    }

    /// Whether it is proved that no joint values put the end link's origin within
    /// `tolerance` of `p` (base frame). `false` means "not proved", not "reachable".
    pub fn proves_unreachable(&self, p: &Vector3<f64>, tolerance: f64) -> bool {
        self.proves_unreachable_within(p, tolerance, self.budget, self.give_up)
    }

    /// [`ReachBound::proves_unreachable`] with another budget and give-up distance
    /// (see [`ReachBound::with_budget`]) for this one point, without a copy of the
    /// bound.
    pub fn proves_unreachable_within(
        &self,
        p: &Vector3<f64>,
        tolerance: f64,
        budget: usize,
        give_up: f64,
    ) -> bool {
        let mut budget = budget;
        self.prove(0, p, tolerance + self.slack, give_up, &mut budget)
    }

    /// A lower bound on `L_i(y)` from joint `i`'s [`AxisBox`]: the distance, in the
    /// half-plane of axial and radial coordinates about joint `i`'s axis, from `y` to
    /// the box.
    fn box_distance(&self, i: usize, y: &Vector3<f64>) -> f64 {
        let j = &self.joints[i];
        let d = y - j.q0;
        let a = d.dot(&j.w);
        let rho = (d - j.w * a).norm();
        let (x, y) = (outside(a, j.cyl.a), outside(rho, j.cyl.r));
        (x * x + y * y).sqrt()
    }

    /// `L_i(y) > t` by the shells and, for a joint, its [`AxisBox`].
    fn cheap_tests_prove(&self, i: usize, y: &Vector3<f64>, t: f64) -> bool {
        let r = y.norm();
        if r - self.outer[i] > t || self.inner[i] - r > t {
            return true;
        }
        i < self.joints.len() && self.box_distance(i, y) > t
    }

    /// `L_{n−1}(y) > t` for the last joint (`i = n − 1`): the end link's origin runs
    /// over a circle about its axis, and the distance from `y` to a circle is exact
    /// (so the shells and the box, lower bounds of it, are not needed). `y` is the
    /// target seen at the sampled values of the joints before, so a near circle
    /// means those values nearly reach it: give up (the budget is spent), unless the
    /// cheap tests prove it.
    #[inline(always)]
    fn prove_last(
        &self,
        i: usize,
        y: &Vector3<f64>,
        t: f64,
        give_up: f64,
        budget: &mut usize,
    ) -> bool {
        let j = &self.joints[i];
        let e = y - j.centre;
        let a = e.dot(&j.w);
        let rho = (e - j.w * a).norm();
        // The squared distance; its square root is compared with t and give_up.
        let dist2 = a * a + (rho - j.radius).powi(2);
        if sqrt_at_most(dist2, give_up) && !self.cheap_tests_prove(i, y, t) {
            *budget = 0;
        }
        sqrt_exceeds(dist2, t)
    }

    /// `L_i(y) > t`, proved within `budget` arc evaluations.
    fn prove(&self, i: usize, y: &Vector3<f64>, t: f64, give_up: f64, budget: &mut usize) -> bool {
        let n = self.joints.len();
        if i + 1 == n {
            return self.prove_last(i, y, t, give_up, budget);
        }
        let Some(j) = self.joints.get(i) else {
            // Frame n (a chain with no joint): |y| is the distance itself.
            return self.cheap_tests_prove(i, y, t) || y.norm() > t;
        };
        if let (Some(zone), true) = (&self.zone, i + 2 == n) {
            let dist2 = zone.distance2(y);
            if sqrt_at_most(dist2, give_up) {
                *budget = 0;
            }
            return sqrt_exceeds(dist2, t);
        }
        // The cheap tests of `cheap_tests_prove`, sharing y's coordinates about the
        // axis with the search below: y = q0 + a·w + u with u ⊥ w.
        let r = y.norm();
        if r - self.outer[i] > t || self.inner[i] - r > t {
            return true;
        }
        let d = y - j.q0;
        let a = d.dot(&j.w);
        let u = d - j.w * a;
        let rho = u.norm();
        let (bx, by) = (outside(a, j.cyl.a), outside(rho, j.cyl.r));
        let box_distance = (bx * bx + by * by).sqrt();
        if box_distance > t {
            return true;
        }
        if i >= self.exact {
            // The box is the set: y is within `box_distance` of it.
            if box_distance <= give_up {
                *budget = 0;
            }
            return false;
        }
        // Rotated by φ about the axis, y is q0 + a·w + u cos φ + (w × u) sin φ; in
        // the successor frame z(φ) = R0ᵀ(q0 + a·w − t0) + R0ᵀu cos φ + R0ᵀ(w × u) sin φ.
        let centre = j.r0t * (j.q0 + j.w * a - j.t0);
        if rho <= 1e-12 {
            if *budget == 0 {
                return false;
            }
            *budget -= 1;
            return self.prove(i + 1, &centre, t + rho, give_up, budget);
        }
        let (cu, cv) = (j.r0t * u, j.r0t * j.w.cross(&u));
        let table = &self.arcs;
        let last = i + 2 == n;
        // Depth first, the stack in a fixed array: the first arcs in order (the last
        // searched first), each arc that proves nothing replaced by its halves, the
        // upper one on top.
        let mut open = [Arc::default(); MAX_OPEN_ARCS];
        let mut len = 0;
        for &(cos, sin) in &table.first {
            open[len] = Arc { cos, sin, depth: 0 };
            len += 1;
        }
        while len > 0 {
            len -= 1;
            let arc = open[len];
            if *budget == 0 {
                return false;
            }
            *budget -= 1;
            let z = centre + cu * arc.cos + cv * arc.sin;
            let chord = rho * table.chord[arc.depth];
            let proved = if last {
                self.prove_last(i + 1, &z, t + chord, give_up, budget)
            } else {
                self.prove(i + 1, &z, t + chord, give_up, budget)
            };
            if proved {
                continue;
            }
            if arc.depth == MAX_DEPTH {
                return false;
            }
            let k = arc.depth + 1;
            let (c, s) = (table.cos[k], table.sin[k]);
            open[len] = Arc {
                cos: arc.cos * c + arc.sin * s,
                sin: arc.sin * c - arc.cos * s,
                depth: k,
            };
            open[len + 1] = Arc {
                cos: arc.cos * c - arc.sin * s,
                sin: arc.sin * c + arc.cos * s,
                depth: k,
            };
            len += 2;
        }
        true
    }
}

/// Joint `a` followed by joint `b` turning as one joint (`b` coaxial with `a`, or
/// `b` not moving the end link's origin): `a` takes on `b`'s zero-posture transform,
/// `T(0)T'(0)`.
fn absorb(a: &mut Joint, b: &Joint) {
    let r0 = a.r0t.transpose();
    a.t0 = r0 * b.t0 + a.t0;
    a.r0t = b.r0t * a.r0t;
}

#[cfg(test)]
mod tests {
    use super::*;
    use modrob_aim::{Aim, Catalog};
    use modrob_kinematics::{forward_kinematics, Data};
    use rand::{Rng, SeedableRng};

    fn model(text: &str) -> (Model, usize) {
        let aim = Aim::parse(text).unwrap();
        let m = Model::new(&aim, &Catalog::thesis(), 0).unwrap();
        let end = m.end_links()[0];
        (m, end)
    }

    /// The end link's origin at 300 random joint vectors in [-3.2, 3.2)ᵈᵒᶠ, with
    /// the vectors: points the chain reaches, which no bound may rule out.
    fn reached_points(m: &Model, end: usize, rng: &mut impl Rng) -> Vec<(Vec<f64>, Vector3<f64>)> {
        let mut data = Data::new(m);
        (0..300)
            .map(|_| {
                let q: Vec<f64> = (0..m.dof())
                    .map(|_| modrob_kinematics::sample::half_open(rng, -3.2, 3.2))
                    .collect();
                forward_kinematics(m, &mut data, &q).unwrap();
                let p = data.origin(end).unwrap();
                (q, p)
            })
            .collect()
    }

    /// The bound never rules out a point some joint values reach (soundness), and
    /// does rule out points far outside and deep inside the workspace.
    #[test]
    fn never_rules_out_a_reached_point() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for text in [
            "1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0",
            "1 0 0 FB\n1 4 0 L\n0 1 4 L\n0 0 1 L\nR R R 0",
            "1 0 0 0 FB\n1 10 0 0 L\n0 1 8 0 L\n0 0 1 10 L\n0 0 0 9 L\nR R R R 0",
        ] {
            let (m, end) = model(text);
            let b = ReachBound::new(&m, end).unwrap();
            for (q, p) in reached_points(&m, end, &mut rng) {
                assert!(!b.proves_unreachable(&p, 1e-6), "{text}: {q:?} reaches {p}");
                assert!(p.norm() <= b.max_reach() + 1e-9 && p.norm() >= b.min_reach() - 1e-9);
            }
            let far = Vector3::new(b.max_reach() + 0.1, 0.0, 0.0);
            assert!(b.proves_unreachable(&far, 1e-6));
        }
    }

    /// The axis boxes alone (budget 0) and the branch and bound never rule out a
    /// point some joint values reach, on 5-DOF chains of Table 4.3 with parallel and
    /// coaxial axes (the boxes are exact along parallel axes; coaxial joints merge).
    #[test]
    fn axis_boxes_and_merged_joints_are_sound() {
        const PLANAR: &str = "1 0 0 0 0 FB\n1 2 0 0 0 L\n0 1 2 0 0 L\n0 0 1 2 0 L\n0 0 0 1 2 L\n0 0 0 0 1 L\nR R R R R 0";
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for text in [
            // All axes parallel: a planar chain.
            PLANAR,
            // Three parallel axes, then two coaxial ones.
            "1 0 0 0  0 FB\n1 2 0 0  0 L\n0 1 2 0  0 L\n0 0 1 4  0 L\n0 0 0 9 10 L\n0 0 0 0  1 L\nR R R R  R 0",
            "1 0 0 0 0 FB\n1 2 0 0 0 L\n0 1 10 0 0 L\n0 0 1 10 0 L\n0 0 0 1 6 L\n0 0 0 0 9 L\nR R R R R 0",
        ] {
            let (m, end) = model(text);
            let b = ReachBound::new(&m, end).unwrap();
            for (q, p) in reached_points(&m, end, &mut rng) {
                for budget in [0, 64] {
                    let b = b.clone().with_budget(budget, GIVE_UP);
                    assert!(!b.proves_unreachable(&p, 1e-6), "{text}: {q:?} reaches {p}");
                }
            }
        }
        // The planar chain keeps the end link's origin in one plane normal to the
        // axes: the boxes alone rule out a point just off it.
        let (m, end) = model(PLANAR);
        let mut data = Data::new(&m);
        forward_kinematics(&m, &mut data, &[0.0; 5]).unwrap();
        let w = m.dyads()[0].line.direction;
        let p = data.origin(end).unwrap() + w * 0.01;
        let b = ReachBound::new(&m, end).unwrap().with_budget(0, GIVE_UP);
        assert!(b.proves_unreachable(&p, 1e-6));
    }

    /// The arc midpoints the search rotates down to the finest depth stay within a
    /// few ulps of the sine and cosine of their angles (the rounding that
    /// [`tolerance::REACH_MARGIN`] covers).
    #[test]
    fn rotated_midpoints_are_the_angles_midpoints() {
        let t = ArcTable::new();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let h0 = std::f64::consts::PI / FIRST_ARCS as f64;
        for (k, &(c0, s0)) in t.first.iter().enumerate() {
            for _ in 0..100 {
                let (mut c, mut s, mut phi, mut h) = (c0, s0, (2 * k + 1) as f64 * h0, h0);
                for d in 1..=MAX_DEPTH {
                    h /= 2.0;
                    let up = modrob_kinematics::sample::bit(&mut rng);
                    let (cd, sd) = (t.cos[d], if up { t.sin[d] } else { -t.sin[d] });
                    (c, s) = (c * cd - s * sd, s * cd + c * sd);
                    phi += if up { h } else { -h };
                    assert!((c - phi.cos()).abs() < 1e-14 && (s - phi.sin()).abs() < 1e-14);
                }
                assert!((t.chord[MAX_DEPTH] - 2.0 * (h / 2.0).sin()).abs() < 1e-18);
            }
        }
    }

    /// `sqrt_exceeds` and `sqrt_at_most` answer as the rounded square root does, at and near the
    /// boundary `x = t²` (every ulp around it) and far from it.
    #[test]
    fn sqrt_exceeds_is_the_rounded_square_roots_answer() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for _ in 0..2000 {
            let t: f64 = modrob_kinematics::sample::half_open(&mut rng, 0.0, 20.0);
            let mut x = t * t;
            for _ in 0..64 {
                x = f64::from_bits(x.to_bits() - 1);
            }
            for _ in 0..128 {
                assert_eq!(sqrt_exceeds(x, t), x.sqrt() > t, "x = {x:e}, t = {t:e}");
                assert_eq!(sqrt_at_most(x, t), x.sqrt() <= t, "x = {x:e}, t = {t:e}");
                x = f64::from_bits(x.to_bits() + 1);
            }
            for x in [0.0, t * t * 0.5, t * t * 2.0, 1e-300, 1e300] {
                assert_eq!(sqrt_exceeds(x, t), x.sqrt() > t);
            }
        }
        assert!(!sqrt_exceeds(0.0, 0.0) && sqrt_exceeds(1e-300, 0.0));
        assert!(!sqrt_exceeds(f64::NAN, 1.0) && !sqrt_at_most(f64::NAN, 1.0));
    }

    /// The exact levels: a last joint through the end link's origin is dropped, two
    /// last axes that meet give a sphere zone, two parallel ones an exact annulus;
    /// none rules out a point some joint values reach, at any budget, and the zone's
    /// distance is the distance to the positions of the last two joints (a lower
    /// bound on the distance to every sampled one, and within the sampling's spacing
    /// of the nearest).
    #[test]
    fn exact_levels_are_sound_and_the_zone_is_the_set() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(13);
        for (text, joints, zone, exact) in [
            // The last axis passes through the end link's origin (dropped), and the
            // two before it meet.
            (
                "5 0 0  0 0 FB\n1 2 0  0 0 L\n0 1 2  0 0 L\n0 0 1 10 0 L\n0 0 0  1 6 L\n0 0 0  0 9 L\nR R R  R R 0",
                4,
                true,
                2,
            ),
            // Five parallel axes: an exact annulus from the first joint on.
            (
                "1 0 0 0 0 FB\n1 2 0 0 0 L\n0 1 2 0 0 L\n0 0 1 2 0 L\n0 0 0 1 2 L\n0 0 0 0 1 L\nR R R R R 0",
                5,
                false,
                0,
            ),
            // The last three axes are parallel: an exact annulus from the third joint.
            (
                "5 0 0 0 0 FB\n1 2 0 0 0 L\n0 1 4 0 0 L\n0 0 1 6 0 L\n0 0 0 1 6 L\n0 0 0 0 1 L\nR R R R R 0",
                5,
                false,
                2,
            ),
            // 3-DOF, the last two axes parallel.
            ("5 0 0 FB\n1 4 0 L\n0 1 2 L\n0 0 1 L\nR R R 0", 3, false, 1),
        ] {
            let (m, end) = model(text);
            let b = ReachBound::new(&m, end).unwrap();
            assert_eq!(
                (b.joints.len(), b.zone.is_some(), b.exact),
                (joints, zone, exact),
                "{text}"
            );

            for (q, p) in reached_points(&m, end, &mut rng) {
                for budget in [0, 64, REACH_BUDGET] {
                    let b = b.clone().with_budget(budget, 0.0);
                    assert!(!b.proves_unreachable(&p, 1e-6), "{text}: {q:?} reaches {p}");
                }
            }
            let Some(z) = b.zone else { continue };
            // The positions of the last two joints, in the predecessor frame of the
            // second-last, on a grid of both angles.
            let n = b.joints.len();
            let (ja, jb) = (&b.joints[n - 2], &b.joints[n - 1]);
            let turn = |j: &Joint, x: Vector3<f64>, t: f64| {
                let r = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(j.w), t);
                j.q0 + r * (x - j.q0)
            };
            let r0 = ja.r0t.transpose();
            const K: usize = 360;
            let step = std::f64::consts::TAU / K as f64;
            let mut set = Vec::with_capacity(K * K);
            for u in 0..K {
                let e = r0 * turn(jb, jb.t0, u as f64 * step) + ja.t0;
                for v in 0..K {
                    set.push(turn(ja, e, v as f64 * step));
                }
            }
            let reach = b.outer[n - 2];
            for _ in 0..20 {
                let y = Vector3::from_fn(|_, _| {
                    modrob_kinematics::sample::half_open(&mut rng, -reach, reach)
                });
                let d = z.distance2(&y).sqrt();
                let sampled = set.iter().map(|x| (x - y).norm()).fold(f64::INFINITY, f64::min);
                assert!(d <= sampled + 1e-9, "{text}: zone {d} above sampled {sampled}");
                assert!(sampled - d < reach * step, "{text}: zone {d}, sampled {sampled}");
            }
        }
    }

    #[test]
    fn prismatic_chains_have_no_bound() {
        let (m, end) = model("1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR P R 0");
        assert!(ReachBound::new(&m, end).is_none());
    }
}
