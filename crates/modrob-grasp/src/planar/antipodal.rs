//! Antipodal grasps (7.3.1): the grasping energy (7.17), its critical points
//! (Prop. 7.6) and their search by multistart constrained optimisation (7.22) with a
//! tunnelling step in the spirit of TRUST.

use super::curve::{check_friction, PlanarCurve};
use super::two_finger::{classify, fc_functions, friction_cosine, TwoFingerGrasp};
use super::{tolerance, PlanarError};
use nalgebra::Vector2;
use serde::Serialize;

/// Eq. (7.17): `E(u₁, u₂) = ½ κ ‖p(u₁) − p(u₂)‖²`, the energy of a spring of
/// stiffness κ between the two contacts.
pub fn grasping_energy<C: PlanarCurve + ?Sized>(curve: &C, u1: f64, u2: f64, kappa: f64) -> f64 {
    0.5 * kappa * (curve.point(u1) - curve.point(u2)).norm_squared()
}

/// Eqs. (7.20)–(7.21): `∇E = κ [ (p₁ − p₂)·p′(u₁), (p₂ − p₁)·p′(u₂) ]`.
pub fn energy_gradient<C: PlanarCurve + ?Sized>(
    curve: &C,
    u1: f64,
    u2: f64,
    kappa: f64,
) -> [f64; 2] {
    let d = curve.point(u1) - curve.point(u2);
    [
        kappa * d.dot(&curve.derivative(u1)),
        -kappa * d.dot(&curve.derivative(u2)),
    ]
}

/// The Hessian of (7.17): `κ [[‖p′₁‖² + d·p″₁, −p′₁·p′₂], [−p′₁·p′₂, ‖p′₂‖² − d·p″₂]]`
/// with `d = p₁ − p₂`; it tells maxima, minima and saddles apart.
pub fn energy_hessian<C: PlanarCurve + ?Sized>(
    curve: &C,
    u1: f64,
    u2: f64,
    kappa: f64,
) -> [[f64; 2]; 2] {
    let d = curve.point(u1) - curve.point(u2);
    let (a, b) = (curve.derivative(u1), curve.derivative(u2));
    let h12 = -kappa * a.dot(&b);
    [
        [
            kappa * (a.norm_squared() + d.dot(&curve.second_derivative(u1))),
            h12,
        ],
        [
            h12,
            kappa * (b.norm_squared() - d.dot(&curve.second_derivative(u2))),
        ],
    ]
}

/// What kind of critical point of E a grasp is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CriticalKind {
    /// A local maximum of E (both Hessian eigenvalues negative).
    Maximum,
    /// A local minimum of E.
    Minimum,
    /// A saddle point.
    Saddle,
    /// A singular Hessian: not isolated (e.g. every antipodal pair of a disk).
    Degenerate,
}

/// How a critical point was first found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FoundBy {
    /// A local search from one of the multistart points.
    Multistart,
    /// A local ascent started where the tunnelling step escaped a local maximum.
    Tunnelling,
}

/// One critical point of the grasping energy on C_2.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CriticalPoint {
    /// The contact configuration `(u₁, u₂)`, written with `u₁ > u₂` as Table 7.1 does.
    pub q: [f64; 2],
    /// The contact points `p(u₁)`, `p(u₂)`.
    pub points: [[f64; 2]; 2],
    /// `E(q)` (7.17).
    pub energy: f64,
    /// Maximum, minimum, saddle or degenerate.
    pub kind: CriticalKind,
    /// The two-finger verdict (7.6)–(7.9) at `q`.
    pub grasp: TwoFingerGrasp,
    /// Prop. 7.6: a critical point in the FC region F is an antipodal pair (Def. 7.5).
    pub antipodal: bool,
    /// `‖n⁺(u₁) + n⁺(u₂)‖`, the residual of (7.16).
    pub normal_residual: f64,
    /// `‖∇E(q)‖` at the reported point.
    pub gradient_norm: f64,
    /// How it was found.
    pub found_by: FoundBy,
}

/// Settings of [`critical_points`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AntipodalOptions {
    /// The spring constant κ of (7.17) (κ = 1 in Fig. 7.7).
    pub kappa: f64,
    /// Multistart points per axis of C_2 (the starts are the grid's cells above the diagonal).
    pub starts_per_axis: usize,
    /// Directions tried by each tunnelling step.
    pub tunnelling_directions: usize,
    /// Iterations allowed to one local search.
    pub max_iterations: usize,
}

impl Default for AntipodalOptions {
    fn default() -> Self {
        AntipodalOptions {
            kappa: 1.0,
            starts_per_axis: 24,
            tunnelling_directions: 24,
            max_iterations: 200,
        }
    }
}

/// The result of [`critical_points`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AntipodalReport {
    /// Every distinct critical point found, maxima first, each group by decreasing energy.
    pub critical_points: Vec<CriticalPoint>,
    /// The index in `critical_points` of the greatest antipodal maximum (the
    /// solution of (7.22)), if any antipodal maximum was found; the first of them
    /// when several tie (a symmetric object).
    pub global_max: Option<usize>,
    /// The local maxima the tunnelling phase went through, in order, as `(u₁, u₂, E)`.
    pub tunnelling_path: Vec<[f64; 3]>,
    /// How many local searches were run.
    pub local_searches: usize,
}

impl AntipodalReport {
    /// The antipodal critical points only (those in F).
    pub fn antipodal(&self) -> impl Iterator<Item = &CriticalPoint> {
        self.critical_points.iter().filter(|c| c.antipodal)
    }
}

/// The search over C_2: geometry of the parameter square or torus.
struct Search<'c, C: PlanarCurve + ?Sized> {
    curve: &'c C,
    kappa: f64,
    cf: f64,
    lo: f64,
    hi: f64,
    closed: bool,
    scale2: f64,
    /// A power of two near `scale2`: the gradient and Hessian are searched in units
    /// of it (an exact scaling), so that their squares neither overflow nor
    /// underflow for any representable object size.
    unit: f64,
    max_iter: usize,
}

impl<C: PlanarCurve + ?Sized> Search<'_, C> {
    fn e(&self, q: [f64; 2]) -> f64 {
        grasping_energy(self.curve, q[0], q[1], self.kappa)
    }
    /// `∇E / unit`.
    fn g(&self, q: [f64; 2]) -> [f64; 2] {
        energy_gradient(self.curve, q[0], q[1], self.kappa).map(|x| x / self.unit)
    }
    /// The Hessian of E over `unit`.
    fn h(&self, q: [f64; 2]) -> [[f64; 2]; 2] {
        energy_hessian(self.curve, q[0], q[1], self.kappa).map(|r| r.map(|x| x / self.unit))
    }
    /// `scale2` in units of `unit` (the scale of `g` and `h`).
    fn rel2(&self) -> f64 {
        self.scale2 / self.unit
    }
    fn verdict(&self, q: [f64; 2]) -> TwoFingerGrasp {
        let c = self.curve;
        classify(fc_functions(
            c.point(q[0]),
            c.outward_normal(q[0]),
            c.point(q[1]),
            c.outward_normal(q[1]),
            self.cf,
        ))
    }
    fn in_f(&self, q: [f64; 2]) -> bool {
        self.verdict(q).is_force_closure()
    }
    /// `q + d`, wrapped on the torus; `None` off the square of an open curve.
    fn shift(&self, q: [f64; 2], d: [f64; 2]) -> Option<[f64; 2]> {
        let mut r = [q[0] + d[0], q[1] + d[1]];
        for x in &mut r {
            if self.closed {
                *x = self.lo + (*x - self.lo).rem_euclid(self.hi - self.lo);
            } else if *x < self.lo || *x > self.hi {
                return None;
            }
        }
        Some(r)
    }
    fn max_step(&self) -> f64 {
        (self.hi - self.lo) / 16.0
    }
    fn off_diagonal(&self, q: [f64; 2]) -> bool {
        super::curve::norm(self.curve.point(q[0]) / 2.0 - self.curve.point(q[1]) / 2.0)
            > tolerance::OFF_DIAGONAL / 2.0 * self.curve.size()
    }
    fn converged(&self, q: [f64; 2]) -> bool {
        let g = self.g(q);
        (g[0] * g[0] + g[1] * g[1]).sqrt() <= tolerance::GRADIENT * self.rel2()
    }

    /// Damped Newton on `∇E = 0` (merit `‖∇E‖²`): finds critical points of every kind.
    fn newton(&self, mut q: [f64; 2]) -> Option<[f64; 2]> {
        for _ in 0..self.max_iter {
            let g = self.g(q);
            let phi = g[0] * g[0] + g[1] * g[1];
            if phi.sqrt() <= tolerance::GRADIENT * self.rel2() {
                return self.off_diagonal(q).then_some(q);
            }
            let h = self.h(q);
            let det = h[0][0] * h[1][1] - h[0][1] * h[1][0];
            if det.abs() < 1e-300 {
                return None;
            }
            let mut d = [
                -(h[1][1] * g[0] - h[0][1] * g[1]) / det,
                -(h[0][0] * g[1] - h[1][0] * g[0]) / det,
            ];
            let len = (d[0] * d[0] + d[1] * d[1]).sqrt();
            if len > self.max_step() {
                d = [d[0] * self.max_step() / len, d[1] * self.max_step() / len];
            }
            let mut alpha = 1.0;
            loop {
                if let Some(r) = self.shift(q, [alpha * d[0], alpha * d[1]]) {
                    let gr = self.g(r);
                    if gr[0] * gr[0] + gr[1] * gr[1] < (1.0 - 1e-4 * alpha) * phi {
                        q = r;
                        break;
                    }
                }
                alpha *= 0.5;
                if alpha < 1e-10 {
                    return None;
                }
            }
        }
        (self.converged(q) && self.off_diagonal(q)).then_some(q)
    }

    /// Eq. (7.22): a feasible ascent of `sign·E` that never leaves F. Returns the
    /// local extremum, or `None` if the ascent ends on the boundary of F (a
    /// constrained optimum, not an antipodal pair) or does not converge.
    fn ascend(&self, mut q: [f64; 2], sign: f64) -> Option<[f64; 2]> {
        if !self.in_f(q) {
            return None;
        }
        for _ in 0..self.max_iter {
            let g = self.g(q);
            let gn = (g[0] * g[0] + g[1] * g[1]).sqrt();
            if gn <= tolerance::GRADIENT * self.rel2() {
                return Some(q);
            }
            let h = self.h(q);
            // sign·H negative definite: take the Newton step; otherwise steepest ascent.
            let (a, b, c) = (sign * h[0][0], sign * h[0][1], sign * h[1][1]);
            let det = a * c - b * b;
            let sg = [sign * g[0], sign * g[1]];
            let mut d = if a < 0.0 && det > 0.0 {
                [
                    -(c * sg[0] - b * sg[1]) / det,
                    -(a * sg[1] - b * sg[0]) / det,
                ]
            } else {
                let s = self.max_step() / gn;
                [sg[0] * s, sg[1] * s]
            };
            let len = (d[0] * d[0] + d[1] * d[1]).sqrt();
            if len > self.max_step() {
                d = [d[0] * self.max_step() / len, d[1] * self.max_step() / len];
            }
            let slope = sg[0] * d[0] + sg[1] * d[1];
            let f0 = sign * self.e(q) / self.unit;
            let mut alpha = 1.0;
            loop {
                if let Some(r) = self.shift(q, [alpha * d[0], alpha * d[1]]) {
                    if self.in_f(r) && sign * self.e(r) / self.unit >= f0 + 1e-4 * alpha * slope {
                        q = r;
                        break;
                    }
                }
                alpha *= 0.5;
                if alpha < 1e-12 {
                    return None;
                }
            }
        }
        self.converged(q).then_some(q)
    }

    fn canonical(&self, mut q: [f64; 2]) -> [f64; 2] {
        if self.closed {
            let period = self.hi - self.lo;
            for x in &mut q {
                *x = self.lo + (*x - self.lo).rem_euclid(period);
                if *x >= self.hi - 1e-12 * period {
                    *x = self.lo;
                }
            }
        }
        if q[0] >= q[1] {
            q
        } else {
            [q[1], q[0]]
        }
    }
    fn same(&self, a: [f64; 2], b: [f64; 2]) -> bool {
        let eps = tolerance::SAME_CRITICAL_POINT * (self.hi - self.lo).max(1.0);
        let d = |x: f64, y: f64| {
            let r = (x - y).abs();
            if self.closed {
                r.min(self.hi - self.lo - r)
            } else {
                r
            }
        };
        d(a[0], b[0]) < eps && d(a[1], b[1]) < eps
    }

    fn describe(&self, q: [f64; 2], found_by: FoundBy) -> CriticalPoint {
        let q = self.canonical(q);
        let c = self.curve;
        let h = self.h(q);
        let (tr, det) = (h[0][0] + h[1][1], h[0][0] * h[1][1] - h[0][1] * h[1][0]);
        let disc = ((tr / 2.0).powi(2) - det).max(0.0).sqrt();
        let (l1, l2) = (tr / 2.0 - disc, tr / 2.0 + disc);
        let t = tolerance::HESSIAN * self.rel2();
        let kind = if l2 < -t {
            CriticalKind::Maximum
        } else if l1 > t {
            CriticalKind::Minimum
        } else if l1 < -t && l2 > t {
            CriticalKind::Saddle
        } else {
            CriticalKind::Degenerate
        };
        let grasp = self.verdict(q);
        let (p1, p2) = (c.point(q[0]), c.point(q[1]));
        let residual = (c.outward_normal(q[0]) + c.outward_normal(q[1])).norm();
        let g = self.g(q);
        CriticalPoint {
            q,
            points: [[p1.x, p1.y], [p2.x, p2.y]],
            energy: self.e(q),
            kind,
            grasp,
            antipodal: grasp.is_force_closure() && residual < tolerance::ANTIPODAL_NORMALS,
            normal_residual: residual,
            gradient_norm: (g[0] * g[0] + g[1] * g[1]).sqrt() * self.unit,
            found_by,
        }
    }
}

/// Antipodal grasps (Def. 7.5) as the critical points of E in the FC region F
/// (Prop. 7.6), by the constrained global optimisation (7.22).
///
/// 1. *Multistart*: from every cell centre above the diagonal of a
///    `starts_per_axis²` grid of C_2, a damped Newton search for `∇E = 0` (any
///    critical point, in F or not) and, from the starts inside F, feasible ascents of
///    `E` and of `−E` that never leave F (7.22).
/// 2. *Tunnelling* (after TRUST): from the best antipodal maximum `q*`, march along
///    `tunnelling_directions` rays across C_2 until a point of F with `E > E(q*)`
///    appears, ascend from there, and repeat from the new maximum until no ray
///    escapes. The maxima passed are `tunnelling_path`.
///
/// Every critical point is reported once with `u₁ > u₂` (E is symmetric), with its
/// kind, FC verdict and whether it is antipodal; critical points outside F are kept
/// and marked `antipodal: false` (the converse of Prop. 7.6 fails for nonconvex
/// objects). Constrained optima on the boundary of F are not critical points and
/// are not reported.
///
/// ```
/// use modrob_grasp::planar::{critical_points, AntipodalOptions, CriticalKind, Ellipse};
/// let e = Ellipse::new(4.0, 2.5).unwrap();
/// let r = critical_points(&e, 0.3, &AntipodalOptions::default()).unwrap();
/// let best = &r.critical_points[r.global_max.unwrap()];
/// // The maximal grasp holds the ellipse across its major axis: E = ½·8².
/// assert!((best.energy - 32.0).abs() < 1e-9 && best.kind == CriticalKind::Maximum);
/// ```
pub fn critical_points<C: PlanarCurve + ?Sized>(
    curve: &C,
    mu: f64,
    opts: &AntipodalOptions,
) -> Result<AntipodalReport, PlanarError> {
    let mu = check_friction(mu)?;
    if !(opts.kappa.is_finite() && opts.kappa > 0.0) {
        return Err(PlanarError::InvalidOption {
            what: "kappa",
            reason: format!(
                "the spring constant must be positive and finite, got {}",
                opts.kappa
            ),
        });
    }
    if !(2..=1000).contains(&opts.starts_per_axis) || opts.max_iterations == 0 {
        return Err(PlanarError::InvalidOption {
            what: "starts_per_axis",
            reason: format!("must be between 2 and 1000, got {}", opts.starts_per_axis),
        });
    }
    let size = curve.size();
    let limit = tolerance::ENERGY_SIZE_LIMIT;
    if !(1.0 / limit..=limit).contains(&size) || !(size * size * opts.kappa).is_normal() {
        return Err(PlanarError::InvalidOption {
            what: "object size",
            reason: format!(
                "the grasping energy of an object of size {size:e} with kappa = {:e} cannot be \
                 represented (sizes must lie in [{:e}, {limit:e}], kappa · size² must be a \
                 normal number); give the object in other units",
                opts.kappa,
                1.0 / limit
            ),
        });
    }
    let (lo, hi) = curve.domain();
    let s = Search {
        curve,
        kappa: opts.kappa,
        cf: friction_cosine(mu),
        lo,
        hi,
        closed: curve.is_closed(),
        scale2: opts.kappa * curve.size().powi(2),
        unit: 2f64.powi((opts.kappa * curve.size().powi(2)).log2().round() as i32),
        max_iter: opts.max_iterations,
    };
    let mut found: Vec<CriticalPoint> = Vec::new();
    let add = |q: [f64; 2], by: FoundBy, found: &mut Vec<CriticalPoint>| {
        let c = s.canonical(q);
        if !found.iter().any(|f| s.same(f.q, c)) {
            found.push(s.describe(c, by));
        }
    };
    let n = opts.starts_per_axis;
    let h = (hi - lo) / n as f64;
    let mut searches = 0;
    for i in 0..n {
        for j in 0..i {
            let q = [lo + (i as f64 + 0.5) * h, lo + (j as f64 + 0.5) * h];
            searches += 1;
            if let Some(r) = s.newton(q) {
                add(r, FoundBy::Multistart, &mut found);
            }
            if s.in_f(q) {
                for sign in [1.0, -1.0] {
                    searches += 1;
                    if let Some(r) = s.ascend(q, sign) {
                        add(r, FoundBy::Multistart, &mut found);
                    }
                }
            }
        }
    }
    // Tunnelling from the best antipodal maximum.
    let mut path = Vec::new();
    let best_max = |found: &[CriticalPoint]| {
        found
            .iter()
            .filter(|c| c.antipodal && c.kind == CriticalKind::Maximum)
            .max_by(|a, b| a.energy.total_cmp(&b.energy))
            .map(|c| c.q)
    };
    if let Some(mut q) = best_max(&found) {
        let mut e_star = s.e(q);
        path.push([q[0], q[1], e_star]);
        let k = opts.tunnelling_directions.max(1);
        let step = h / 2.0;
        let reach = ((hi - lo) * std::f64::consts::SQRT_2 / step).ceil() as usize;
        'rounds: for round in 0..64 {
            for dir in 0..k {
                let th = (dir as f64 + 0.5 * (round % 2) as f64) * std::f64::consts::TAU / k as f64;
                let d = Vector2::new(th.cos(), th.sin()) * step;
                let mut r = q;
                for _ in 0..reach {
                    let Some(next) = s.shift(r, [d.x, d.y]) else {
                        break;
                    };
                    r = next;
                    if s.in_f(r) && s.e(r) > e_star * (1.0 + 1e-9) + 1e-12 * s.scale2 {
                        searches += 1;
                        if let Some(m) = s.ascend(r, 1.0) {
                            let em = s.e(m);
                            if em > e_star * (1.0 + 1e-9) {
                                add(m, FoundBy::Tunnelling, &mut found);
                                q = m;
                                e_star = em;
                                path.push([q[0], q[1], e_star]);
                                continue 'rounds;
                            }
                        }
                        break;
                    }
                }
            }
            break;
        }
    }
    let rank = |k: CriticalKind| match k {
        CriticalKind::Maximum => 0,
        CriticalKind::Minimum => 1,
        CriticalKind::Saddle => 2,
        CriticalKind::Degenerate => 3,
    };
    found.sort_by(|a, b| {
        rank(a.kind)
            .cmp(&rank(b.kind))
            .then(b.energy.total_cmp(&a.energy))
    });
    let global_max = found
        .iter()
        .enumerate()
        .filter(|(_, c)| c.antipodal && c.kind == CriticalKind::Maximum)
        // The first of equal maxima (min_by keeps the first of equal elements).
        .min_by(|a, b| b.1.energy.total_cmp(&a.1.energy))
        .map(|(i, _)| i);
    Ok(AntipodalReport {
        critical_points: found,
        global_max,
        tunnelling_path: path,
        local_searches: searches,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planar::{Disk, Ellipse};
    use std::f64::consts::PI;

    #[test]
    fn energies_that_cannot_be_represented_are_refused() {
        let opts = AntipodalOptions::default();
        for r in [1e-200, 1e200, f64::MAX] {
            let e = critical_points(&Disk::new(r).unwrap(), 0.3, &opts).unwrap_err();
            assert!(e.to_string().contains("object size"), "{e}");
        }
        // The ellipse's two antipodal pairs at any representable scale.
        for k in [1e-100, 1.0, 1e100] {
            let e = Ellipse::new(4.0 * k, 2.5 * k).unwrap();
            let r = critical_points(&e, 0.3, &opts).unwrap();
            assert_eq!(r.antipodal().count(), 2, "k = {k}");
        }
    }

    #[test]
    fn gradient_and_hessian_match_finite_differences() {
        let e = Ellipse::new(4.0, 2.5).unwrap();
        let h = 1e-5;
        for (u1, u2) in [(0.3, 2.0), (4.0, 1.1), (5.5, 0.2)] {
            let g = energy_gradient(&e, u1, u2, 2.0);
            let fd0 = (grasping_energy(&e, u1 + h, u2, 2.0) - grasping_energy(&e, u1 - h, u2, 2.0))
                / (2.0 * h);
            let fd1 = (grasping_energy(&e, u1, u2 + h, 2.0) - grasping_energy(&e, u1, u2 - h, 2.0))
                / (2.0 * h);
            assert!((g[0] - fd0).abs() < 1e-6 && (g[1] - fd1).abs() < 1e-6);
            let hs = energy_hessian(&e, u1, u2, 2.0);
            let gp = energy_gradient(&e, u1 + h, u2, 2.0);
            let gm = energy_gradient(&e, u1 - h, u2, 2.0);
            assert!((hs[0][0] - (gp[0] - gm[0]) / (2.0 * h)).abs() < 1e-5);
            assert!((hs[1][0] - (gp[1] - gm[1]) / (2.0 * h)).abs() < 1e-5);
        }
    }

    #[test]
    fn ellipse_has_the_axes_as_antipodal_pairs() {
        let e = Ellipse::new(4.0, 2.5).unwrap();
        let r = critical_points(&e, 0.3, &AntipodalOptions::default()).unwrap();
        // Major axis (max), minor axis (saddle), each twice on the torus as (π,0)
        // and... the canonical u₁ > u₂ form: (π, 0) and (3π/2, π/2).
        let maxima: Vec<_> = r
            .critical_points
            .iter()
            .filter(|c| c.kind == CriticalKind::Maximum)
            .collect();
        let saddles: Vec<_> = r
            .critical_points
            .iter()
            .filter(|c| c.kind == CriticalKind::Saddle)
            .collect();
        assert_eq!(maxima.len(), 1, "{:#?}", r.critical_points);
        assert_eq!(saddles.len(), 1, "{:#?}", r.critical_points);
        assert!((maxima[0].q[0] - PI).abs() < 1e-6 && maxima[0].q[1].abs() < 1e-6);
        assert!((saddles[0].energy - 0.5 * 25.0).abs() < 1e-9);
        assert!(r.critical_points.iter().all(|c| c.antipodal));
    }

    #[test]
    fn disk_antipodal_pairs_are_degenerate() {
        let d = Disk::new(1.0).unwrap();
        let opts = AntipodalOptions {
            starts_per_axis: 8,
            ..Default::default()
        };
        let r = critical_points(&d, 0.3, &opts).unwrap();
        assert!(!r.critical_points.is_empty());
        for c in &r.critical_points {
            assert_eq!(c.kind, CriticalKind::Degenerate);
            assert!((c.energy - 2.0).abs() < 1e-9 && c.antipodal);
        }
    }

    #[test]
    fn bad_options_are_errors() {
        let d = Disk::new(1.0).unwrap();
        assert!(critical_points(&d, 0.0, &AntipodalOptions::default()).is_err());
        let bad = AntipodalOptions {
            kappa: -1.0,
            ..Default::default()
        };
        assert!(critical_points(&d, 0.3, &bad).is_err());
    }
}
