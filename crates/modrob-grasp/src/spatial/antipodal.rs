//! Two-finger grasps of spherical-product surfaces (thesis 7.2.3, 7.3.2): the
//! force-closure regions of D*_2 on its six subsets D*_21 … D*_26, and antipodal
//! grasps as critical points of the grasping energy E_3 (7.24).

use super::surface::SphericalProduct;
use nalgebra::{Matrix4, Vector3, Vector4};
use serde::Serialize;

/// The six subsets of D*_2 = I_u × I_v × I_u × I_v (thesis 7.3.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum Subset {
    /// D*_21: neither finger at a pole.
    D21,
    /// D*_22: finger 1 at the north pole (u_1 = 0), finger 2 not at a pole.
    D22,
    /// D*_23: finger 1 at the south pole (u_1 = m), finger 2 not at a pole.
    D23,
    /// D*_24: finger 2 at the north pole, finger 1 not at a pole.
    D24,
    /// D*_25: finger 2 at the south pole, finger 1 not at a pole.
    D25,
    /// D*_26: both fingers at poles.
    D26,
}

impl Subset {
    /// The subset of a grasp q = (u_1, v_1, u_2, v_2) on a profile domain [0, u_max].
    pub fn of(q: [f64; 4], u_max: f64) -> Subset {
        let pole = |u: f64| {
            if u <= POLE * u_max {
                Some(false)
            } else if u >= (1.0 - POLE) * u_max {
                Some(true)
            } else {
                None
            }
        };
        match (pole(q[0]), pole(q[2])) {
            (None, None) => Subset::D21,
            (Some(false), None) => Subset::D22,
            (Some(true), None) => Subset::D23,
            (None, Some(false)) => Subset::D24,
            (None, Some(true)) => Subset::D25,
            (Some(_), Some(_)) => Subset::D26,
        }
    }

    /// `"D*_21"` … `"D*_26"`.
    pub fn name(self) -> &'static str {
        match self {
            Subset::D21 => "D*_21",
            Subset::D22 => "D*_22",
            Subset::D23 => "D*_23",
            Subset::D24 => "D*_24",
            Subset::D25 => "D*_25",
            Subset::D26 => "D*_26",
        }
    }
}

use super::tolerance::{
    ANTIPODAL, CLASSIFY_ENERGY, CLASSIFY_STEP, CRITICAL_GRADIENT, GEOMETRIC_ZERO,
    NEWTON_DIFFERENCE, POLE, SAME_GRASP, SIZE_RANGE,
};

/// The two-finger force-closure functions of a grasp (thesis 7.2.3 and 7.3.2): with
/// d̂ = (p_2 − p_1)/‖p_2 − p_1‖, n⁻ = −n⁺ the inward normals and c = cos(atan μ),
/// g_1⁻ = d̂·n⁻_1 − c, g_2⁻ = −d̂·n⁻_2 − c (the line inside both inward cones S⁻
/// iff both > 0, a squeezing grasp) and g_1⁺ = d̂·n⁻_1 + c, g_2⁺ = −d̂·n⁻_2 + c
/// (inside both outward cones S⁺ iff both < 0, an expanding grasp). With soft
/// fingers, either makes the grasp force closure (Nguyen).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TwoFingerFc {
    /// g_1⁻.
    pub g1_minus: f64,
    /// g_2⁻.
    pub g2_minus: f64,
    /// g_1⁺.
    pub g1_plus: f64,
    /// g_2⁺.
    pub g2_plus: f64,
    /// q ∈ G⁻ (squeezing force closure).
    pub squeezing: bool,
    /// q ∈ G⁺ (expanding force closure).
    pub expanding: bool,
}

impl TwoFingerFc {
    /// q ∈ G = G⁻ ∪ G⁺.
    pub fn force_closure(&self) -> bool {
        self.squeezing || self.expanding
    }
}

/// The two-finger FC functions at q = (u_1, v_1, u_2, v_2); coincident points
/// (closer than [`GEOMETRIC_ZERO`] times the surface's size) are never force
/// closure.
pub fn two_finger_fc(surface: &SphericalProduct, q: [f64; 4], mu: f64) -> TwoFingerFc {
    let a = surface.point(q[0], q[1]);
    let b = surface.point(q[2], q[3]);
    let d = b.position - a.position;
    let len = d.norm();
    let c = mu.atan().cos();
    if len <= GEOMETRIC_ZERO * surface.size() {
        return TwoFingerFc {
            g1_minus: -c,
            g2_minus: -c,
            g1_plus: c,
            g2_plus: c,
            squeezing: false,
            expanding: false,
        };
    }
    let d = d / len;
    let (n1, n2) = (-a.normal, -b.normal);
    let (x1, x2) = (d.dot(&n1), -d.dot(&n2));
    let fc = TwoFingerFc {
        g1_minus: x1 - c,
        g2_minus: x2 - c,
        g1_plus: x1 + c,
        g2_plus: x2 + c,
        squeezing: false,
        expanding: false,
    };
    TwoFingerFc {
        squeezing: fc.g1_minus > 0.0 && fc.g2_minus > 0.0,
        expanding: fc.g1_plus < 0.0 && fc.g2_plus < 0.0,
        ..fc
    }
}

/// Eq. (7.24) with κ = 1: E_3(q) = ½ ‖s(u_1, v_1) − s(u_2, v_2)‖².
pub fn grasping_energy(surface: &SphericalProduct, q: [f64; 4]) -> f64 {
    let d = surface.point(q[0], q[1]).position - surface.point(q[2], q[3]).position;
    0.5 * d.norm_squared()
}

/// ∇E_3 = [(s_1 − s_2)·s_u1, (s_1 − s_2)·s_v1, −(s_1 − s_2)·s_u2, −(s_1 − s_2)·s_v2]
/// (the 3-D form of (7.20), (7.21)).
pub fn grasping_energy_gradient(surface: &SphericalProduct, q: [f64; 4]) -> [f64; 4] {
    let a = surface.point(q[0], q[1]);
    let b = surface.point(q[2], q[3]);
    let d = a.position - b.position;
    [d.dot(&a.su), d.dot(&a.sv), -d.dot(&b.su), -d.dot(&b.sv)]
}

/// The kind of critical point of E_3, decided by sampling E_3 around it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Extremum {
    /// A local maximum of E_3 (the global one is marked by [`AntipodalGrasp::global_max`]).
    Max,
    /// A local minimum of E_3 other than the trivial p_1 = p_2.
    Min,
    /// Neither: E_3 rises in some directions and falls in others.
    Saddle,
}

/// One antipodal grasp: a critical point of E_3 in G* satisfying (7.14)–(7.16).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AntipodalGrasp {
    /// q = (u_1, v_1, u_2, v_2), with u_1 ≤ u_2 (the grasp and its swap are one);
    /// v is 0 at a pole, where it is immaterial.
    pub q: [f64; 4],
    /// The subset of D*_2 holding q.
    pub subset: Subset,
    /// s(u_1, v_1).
    pub p1: [f64; 3],
    /// s(u_2, v_2).
    pub p2: [f64; 3],
    /// E_3(q) with κ = 1.
    pub energy: f64,
    /// Found as a maximum or a minimum of E_3.
    pub extremum: Extremum,
    /// Whether this has the largest E_3 found (mirror-image grasps share it).
    pub global_max: bool,
    /// Squeezing (G⁻) or expanding (G⁺).
    pub squeezing: bool,
}

/// Options of [`antipodal_grasps`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AntipodalOptions {
    /// Friction coefficient for the FC regions (any μ > 0 contains antipodal grasps).
    pub mu: f64,
    /// Starting values per parameter and finger: starts on a grid of `starts_u`
    /// interior u values × `starts_v` v values for each finger.
    pub starts_u: usize,
    /// See `starts_u`.
    pub starts_v: usize,
    /// Iteration limit of each local search.
    pub max_iterations: usize,
    /// Also list saddles of E_3. Prop. 7.8 makes every critical point of E_3 in G*
    /// an antipodal pair, saddles included (the face-centre pairs of a box are
    /// saddles); Table 7.2 lists maxima and minima only, so the default is `false`.
    /// Saddles are found by a damped Newton search for ∇E_3 = 0 from the same starts.
    pub saddles: bool,
}

impl Default for AntipodalOptions {
    fn default() -> Self {
        Self {
            mu: 0.2,
            starts_u: 5,
            starts_v: 6,
            max_iterations: 3000,
            saddles: false,
        }
    }
}

/// Iteration cap of one Newton search for a critical point (it converges in tens of
/// steps, linearly at the degenerate saddles of flat faces).
const NEWTON_ITERATIONS: usize = 200;

/// Which coordinates of q a local search may move (the others stay at a pole).
#[derive(Clone, Copy)]
struct Free([bool; 4]);

/// Projected gradient ascent (sign = 1) or descent (sign = −1) with backtracking,
/// u clamped to [0, u_max], v periodic.
fn local_search(
    s: &SphericalProduct,
    mut q: [f64; 4],
    free: Free,
    sign: f64,
    max_iterations: usize,
) -> [f64; 4] {
    let (um, vm) = (s.u_max(), s.v_max());
    let project = |mut q: [f64; 4]| {
        for k in [0, 2] {
            q[k] = q[k].clamp(0.0, um);
        }
        for k in [1, 3] {
            q[k] = q[k].rem_euclid(vm);
        }
        q
    };
    let mut e = sign * grasping_energy(s, q);
    let mut step = 0.1;
    for _ in 0..max_iterations {
        let g = grasping_energy_gradient(s, q);
        let mut dir = [0.0; 4];
        for k in 0..4 {
            if free.0[k] {
                dir[k] = sign * g[k];
            }
        }
        // A finger at a pole may only move inward along u.
        for k in [0, 2] {
            if (q[k] <= 0.0 && dir[k] < 0.0) || (q[k] >= um && dir[k] > 0.0) {
                dir[k] = 0.0;
            }
        }
        let norm2: f64 = dir.iter().map(|x| x * x).sum();
        if norm2 < 1e-24 {
            break;
        }
        let mut accepted = false;
        while step > 1e-14 {
            let mut trial = q;
            for k in 0..4 {
                trial[k] += step * dir[k];
            }
            let trial = project(trial);
            let et = sign * grasping_energy(s, trial);
            if et > e {
                q = trial;
                e = et;
                step *= 2.0;
                accepted = true;
                break;
            }
            step *= 0.5;
        }
        if !accepted {
            break;
        }
    }
    q
}

/// Damped Newton (Levenberg–Marquardt) search for ∇E_3 = 0 over the free
/// coordinates, which finds critical points of every kind, saddles included. The
/// Hessian is the central difference of the analytic gradient
/// [`grasping_energy_gradient`]; the merit is ‖∇E_3‖². A free finger must stay off
/// the poles (those are the subsets D*_22 … D*_26, searched with the finger held
/// there). Returns the point when ‖∇E_3‖ ≤ [`CRITICAL_GRADIENT`] · size².
fn newton_critical(
    s: &SphericalProduct,
    mut q: [f64; 4],
    free: Free,
    size2: f64,
    max_iterations: usize,
) -> Option<[f64; 4]> {
    let (um, vm) = (s.u_max(), s.v_max());
    let grad = |q: [f64; 4]| {
        let g = grasping_energy_gradient(s, q);
        Vector4::from_fn(|k, _| if free.0[k] { g[k] } else { 0.0 })
    };
    let inside = |q: &[f64; 4]| {
        [0, 2]
            .iter()
            .all(|&k| !free.0[k] || (q[k] > POLE * um && q[k] < (1.0 - POLE) * um))
    };
    let step = |k: usize| if k.is_multiple_of(2) { um } else { vm } * NEWTON_DIFFERENCE;
    let mut f = grad(q);
    let mut phi = f.norm_squared();
    let mut lambda = 1e-6;
    for _ in 0..max_iterations {
        if phi.sqrt() <= CRITICAL_GRADIENT * size2 {
            return Some(q);
        }
        let mut h = Matrix4::identity();
        for k in (0..4).filter(|&k| free.0[k]) {
            let (mut a, mut b) = (q, q);
            a[k] += step(k);
            b[k] -= step(k);
            h.set_column(k, &((grad(a) - grad(b)) / (2.0 * step(k))));
        }
        for k in (0..4).filter(|&k| !free.0[k]) {
            h.set_row(k, &Vector4::zeros().transpose());
            h[(k, k)] = 1.0;
        }
        let jtj = h.transpose() * h;
        let jtf = h.transpose() * f;
        let scale = jtj.diagonal().amax().max(f64::MIN_POSITIVE);
        let mut accepted = false;
        while lambda < 1e12 {
            let Some(d) = (jtj + Matrix4::identity() * (lambda * scale))
                .lu()
                .solve(&(-jtf))
            else {
                lambda *= 10.0;
                continue;
            };
            let mut trial = q;
            for k in 0..4 {
                trial[k] += d[k];
            }
            for k in [1, 3] {
                trial[k] = trial[k].rem_euclid(vm);
            }
            if inside(&trial) {
                let ft = grad(trial);
                let pt = ft.norm_squared();
                if pt < phi {
                    q = trial;
                    f = ft;
                    phi = pt;
                    lambda = (lambda / 10.0).max(1e-12);
                    accepted = true;
                    break;
                }
            }
            lambda *= 10.0;
        }
        if !accepted {
            return None;
        }
    }
    (phi.sqrt() <= CRITICAL_GRADIENT * size2).then_some(q)
}

/// Classifies a critical point by E_3 on its neighbours: each free coordinate moved by
/// −δ, 0, +δ (u clamped to the domain); a finger at a pole moves off it by δ in
/// twelve directions v, since there v is immaterial.
fn classify(s: &SphericalProduct, q: [f64; 4]) -> Extremum {
    let (um, vm) = (s.u_max(), s.v_max());
    let (du, dv) = (CLASSIFY_STEP * um, CLASSIFY_STEP * vm);
    let e0 = grasping_energy(s, q);
    let tol = CLASSIFY_ENERGY * e0.max(1.0);
    let moves = |u: f64, v: f64| -> Vec<(f64, f64)> {
        if at_pole(u, um) {
            let inward = if u <= um / 2.0 { du } else { um - du };
            let mut m = vec![(u, v)];
            m.extend((0..12).map(|k| (inward, vm * k as f64 / 12.0)));
            m
        } else {
            let mut m = Vec::with_capacity(9);
            for a in [-du, 0.0, du] {
                for b in [-dv, 0.0, dv] {
                    m.push(((u + a).clamp(0.0, um), v + b));
                }
            }
            m
        }
    };
    let (first, second) = (moves(q[0], q[1]), moves(q[2], q[3]));
    let (mut higher, mut lower) = (false, false);
    for &(u1, v1) in &first {
        for &(u2, v2) in &second {
            let e = grasping_energy(s, [u1, v1, u2, v2]);
            if e > e0 + tol {
                higher = true;
            } else if e < e0 - tol {
                lower = true;
            }
        }
    }
    match (higher, lower) {
        (false, _) => Extremum::Max,
        (true, false) => Extremum::Min,
        (true, true) => Extremum::Saddle,
    }
}

fn at_pole(u: f64, um: f64) -> bool {
    u <= POLE * um || u >= (1.0 - POLE) * um
}

fn canonical(s: &SphericalProduct, mut q: [f64; 4]) -> [f64; 4] {
    let (um, vm) = (s.u_max(), s.v_max());
    for k in [1, 3] {
        if q[k] >= vm * (1.0 - POLE) {
            q[k] = 0.0;
        }
    }
    for k in [0, 2] {
        if q[k] <= POLE * um {
            q[k] = 0.0;
            q[k + 1] = 0.0;
        } else if q[k] >= (1.0 - POLE) * um {
            q[k] = um;
            q[k + 1] = 0.0;
        }
    }
    let order = if (q[0] - q[2]).abs() <= POLE * um {
        q[1] > q[3]
    } else {
        q[0] > q[2]
    };
    if order {
        q = [q[2], q[3], q[0], q[1]];
    }
    q
}

/// Whether q is an antipodal pair (7.14)–(7.16): the chord is normal to both tangent
/// planes and the outward normals are opposite.
pub fn is_antipodal(s: &SphericalProduct, q: [f64; 4]) -> bool {
    let a = s.point(q[0], q[1]);
    let b = s.point(q[2], q[3]);
    let d = b.position - a.position;
    if d.norm() < GEOMETRIC_ZERO * s.size() {
        return false;
    }
    let d = d / d.norm();
    d.dot(&a.normal).abs() >= 1.0 - ANTIPODAL && a.normal.dot(&b.normal) <= -1.0 + ANTIPODAL
}

/// Antipodal grasps of a spherical-product surface (Prop. 7.8): local maxima and
/// non-trivial minima of E_3 found by multi-start local search (gradient ascent and
/// descent) in every subset D*_21 … D*_26 (a finger held at a pole for D*_22 …
/// D*_25, both for D*_26), kept when they are antipodal (7.14)–(7.16), in the FC
/// region G* for `options.mu`, and a maximum or minimum by sampling E_3 around them;
/// listed once each (u_1 ≤ u_2), by decreasing E_3. Saddles of E_3 are dropped, as in
/// the thesis' Table 7.2 (TRUST escapes them), unless `options.saddles` asks for
/// them; then a damped Newton search for ∇E_3 = 0 from the same starts adds the
/// critical points of every kind.
///
/// A surface whose size is outside [1/[`SIZE_RANGE`], [`SIZE_RANGE`]] is searched
/// scaled by a power of two to about unit size (exact in floating point) and the
/// grasps scaled back, so the answer does not depend on the units.
pub fn antipodal_grasps(s: &SphericalProduct, options: AntipodalOptions) -> Vec<AntipodalGrasp> {
    let size = s.size();
    if !(1.0 / SIZE_RANGE..=SIZE_RANGE).contains(&size) && size > 0.0 {
        let k = 2f64.powi(size.log2().round() as i32);
        if let Ok(unit) = s.scaled(1.0 / k) {
            let mut grasps = search(&unit, options);
            for g in &mut grasps {
                g.p1 = g.p1.map(|x| x * k);
                g.p2 = g.p2.map(|x| x * k);
                g.energy *= k * k;
            }
            return grasps;
        }
    }
    search(s, options)
}

/// [`antipodal_grasps`] on the surface as given.
fn search(s: &SphericalProduct, options: AntipodalOptions) -> Vec<AntipodalGrasp> {
    let (um, vm) = (s.u_max(), s.v_max());
    let us: Vec<f64> = (1..=options.starts_u)
        .map(|i| um * i as f64 / (options.starts_u + 1) as f64)
        .collect();
    let vs: Vec<f64> = (0..options.starts_v)
        .map(|i| vm * (i as f64 + 0.25) / options.starts_v as f64)
        .collect();
    let finger: Vec<(f64, f64)> = us
        .iter()
        .flat_map(|&u| vs.iter().map(move |&v| (u, v)))
        .collect();
    let mut found: Vec<AntipodalGrasp> = Vec::new();
    let mut consider = |q: [f64; 4]| {
        let q = canonical(s, q);
        if !is_antipodal(s, q) {
            return;
        }
        let extremum = classify(s, q);
        if extremum == Extremum::Saddle && !options.saddles {
            return;
        }
        let fc = two_finger_fc(s, q, options.mu);
        if !fc.force_closure() {
            return;
        }
        let (a, b) = (s.point(q[0], q[1]).position, s.point(q[2], q[3]).position);
        let scale = a.norm().max(b.norm()).max(1.0);
        let near =
            |x: [f64; 3], y: Vector3<f64>| (Vector3::from(x) - y).norm() < SAME_GRASP * scale;
        let same = |g: &AntipodalGrasp| {
            (near(g.p1, a) && near(g.p2, b)) || (near(g.p1, b) && near(g.p2, a))
        };
        if found.iter().any(same) {
            return;
        }
        found.push(AntipodalGrasp {
            q,
            subset: Subset::of(q, um),
            p1: [a.x, a.y, a.z],
            p2: [b.x, b.y, b.z],
            energy: grasping_energy(s, q),
            extremum,
            global_max: false,
            squeezing: fc.squeezing,
        });
    };
    for sign in [1.0, -1.0] {
        // D*_21: both fingers free.
        for (i, &(u1, v1)) in finger.iter().enumerate() {
            for &(u2, v2) in &finger[i + 1..] {
                let q = local_search(
                    s,
                    [u1, v1, u2, v2],
                    Free([true; 4]),
                    sign,
                    options.max_iterations,
                );
                consider(q);
            }
        }
        // D*_22 … D*_25: one finger at a pole, the other free.
        for pole in [0.0, um] {
            for &(u, v) in &finger {
                let q = local_search(
                    s,
                    [pole, 0.0, u, v],
                    Free([false, false, true, true]),
                    sign,
                    options.max_iterations,
                );
                consider(q);
            }
        }
    }
    if options.saddles {
        // Critical points of every kind: Newton on ∇E_3 = 0 from the same starts.
        let size2 = s.size().powi(2);
        let newton_iterations = options.max_iterations.min(NEWTON_ITERATIONS);
        for (i, &(u1, v1)) in finger.iter().enumerate() {
            for &(u2, v2) in &finger[i + 1..] {
                let start = [u1, v1, u2, v2];
                if let Some(q) =
                    newton_critical(s, start, Free([true; 4]), size2, newton_iterations)
                {
                    consider(q);
                }
            }
        }
        for pole in [0.0, um] {
            for &(u, v) in &finger {
                let free = Free([false, false, true, true]);
                if let Some(q) =
                    newton_critical(s, [pole, 0.0, u, v], free, size2, newton_iterations)
                {
                    consider(q);
                }
            }
        }
    }
    // D*_26: north and south pole (the pairs N–N and S–S coincide).
    consider([0.0, 0.0, um, 0.0]);
    found.sort_by(|a, b| b.energy.total_cmp(&a.energy));
    // The largest E_3 (mirror-image grasps share it).
    let top = found
        .iter()
        .filter(|g| g.extremum == Extremum::Max)
        .map(|g| g.energy)
        .fold(f64::NEG_INFINITY, f64::max);
    for g in &mut found {
        g.global_max = g.extremum == Extremum::Max && g.energy >= top * (1.0 - 1e-9);
    }
    found
}
