//! Force-closure regions of C_2 on a grid and the FC-curves that bound them
//! (7.3.1.1, Example 7.11, Figs. 7.6 and 7.10).

use super::curve::{check_friction, PlanarCurve};
use super::grasp_map::edge_wrenches;
use super::modes::{check_grid, checked_grid, MAX_GRID_2};
use super::two_finger::{classify, fc_functions, friction_cosine, TwoFingerGrasp};
use super::PlanarError;
use rayon::prelude::*;
use serde::Serialize;

/// The two-finger verdict (7.6)–(7.9) at the centres of an n × n grid of C_2.
#[derive(Debug, Clone)]
pub struct RegionGrid2 {
    params: Vec<f64>,
    cells: Vec<TwoFingerGrasp>,
}

impl RegionGrid2 {
    /// Classifies the `n²` grasps `(u_i, u_j)`; the diagonal (outside C_2) counts as
    /// not force closure.
    pub fn compute<C: PlanarCurve + ?Sized>(
        curve: &C,
        mu: f64,
        n: usize,
    ) -> Result<Self, PlanarError> {
        let (mu, params) = checked_grid(curve, mu, n, MAX_GRID_2)?;
        let pn: Vec<_> = params
            .iter()
            .map(|&u| (curve.point(u), curve.outward_normal(u)))
            .collect();
        let cf = friction_cosine(mu);
        let cells = (0..n * n)
            .into_par_iter()
            .map(|ij| {
                let (i, j) = (ij / n, ij % n);
                if i == j {
                    TwoFingerGrasp::NotForceClosure
                } else {
                    classify(fc_functions(pn[i].0, pn[i].1, pn[j].0, pn[j].1, cf))
                }
            })
            .collect();
        Ok(RegionGrid2 { params, cells })
    }
    /// Cells per axis.
    pub fn size(&self) -> usize {
        self.params.len()
    }
    /// The grid parameters (cell centres).
    pub fn params(&self) -> &[f64] {
        &self.params
    }
    /// The verdict of cell `(i, j)`, i.e. of the grasp `(u_i, u_j)`.
    pub fn cell(&self, i: usize, j: usize) -> TwoFingerGrasp {
        self.cells[i * self.params.len() + j]
    }
    /// Shares of squeezing and expanding grasps among the off-diagonal cells.
    pub fn shares(&self) -> (f64, f64) {
        let n = self.params.len();
        let total = (n * n - n) as f64;
        let s = self
            .cells
            .iter()
            .filter(|c| **c == TwoFingerGrasp::Squeezing)
            .count() as f64;
        let e = self
            .cells
            .iter()
            .filter(|c| **c == TwoFingerGrasp::Expanding)
            .count() as f64;
        (s / total, e / total)
    }
}

/// Which functions' zero sets to trace.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum FcCurveFamily {
    /// The equalities of (7.6)–(7.9) (7.3.1.1).
    Inequalities,
    /// The four triple products of Example 7.11 (the FC-curves (7.35)–(7.38) of C_2).
    TripleProducts,
    /// The boundary of the FC region F itself: the zero set of
    /// `max(min(g₆, g₇), min(g₈, g₉))`, which is positive exactly in F (function 0).
    RegionBoundary,
}

/// One straight piece of an FC-curve in the `(u_1, u_2)` plane.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FcCurveSegment {
    /// Which function (0-based, in the order (7.6)–(7.9) or (7.35)–(7.38)) vanishes here.
    pub function: usize,
    /// One end `(u_1, u_2)`.
    pub a: [f64; 2],
    /// The other end.
    pub b: [f64; 2],
}

/// The FC-curves of C_2 traced by marching squares on an n × n grid (cells that
/// straddle the diagonal, where the functions are undefined, are left out).
pub fn fc_curves<C: PlanarCurve + ?Sized>(
    curve: &C,
    mu: f64,
    n: usize,
    family: FcCurveFamily,
) -> Result<Vec<FcCurveSegment>, PlanarError> {
    let mu = check_friction(mu)?;
    check_grid(n)?;
    let (lo, hi) = curve.domain();
    let h = (hi - lo) / n as f64;
    let nodes: Vec<f64> = (0..=n).map(|i| lo + i as f64 * h).collect();
    let cf = friction_cosine(mu);
    let data: Vec<_> = nodes
        .iter()
        .map(|&u| {
            (
                curve.point(u),
                curve.outward_normal(u),
                edge_wrenches(curve, u, mu),
            )
        })
        .collect();
    let m = n + 1;
    let values: Vec<[f64; 4]> = (0..m * m)
        .into_par_iter()
        .map(|ij| {
            let (a, b) = (&data[ij / m], &data[ij % m]);
            match family {
                FcCurveFamily::Inequalities => fc_functions(a.0, a.1, b.0, b.1, cf),
                FcCurveFamily::RegionBoundary => {
                    let g = fc_functions(a.0, a.1, b.0, b.1, cf);
                    // Only function 0 is traced; the others never change sign.
                    [g[0].min(g[1]).max(g[2].min(g[3])), -1.0, -1.0, -1.0]
                }
                FcCurveFamily::TripleProducts => {
                    let [w1, w2] = a.2;
                    let [w3, w4] = b.2;
                    [
                        w1.cross(&w2).dot(&w3),
                        w1.cross(&w2).dot(&w4),
                        w1.cross(&w3).dot(&w4),
                        w2.cross(&w3).dot(&w4),
                    ]
                }
            }
        })
        .collect();
    let mut out = Vec::new();
    for i in 0..n {
        for j in 0..n {
            if i == j || i + 1 == j || j + 1 == i {
                continue;
            }
            let corner_values = [
                values[i * m + j],
                values[(i + 1) * m + j],
                values[(i + 1) * m + j + 1],
                values[i * m + j + 1],
            ];
            for f in 0..4 {
                let v = corner_values.map(|c| c[f]);
                let corners = [
                    [nodes[i], nodes[j]],
                    [nodes[i + 1], nodes[j]],
                    [nodes[i + 1], nodes[j + 1]],
                    [nodes[i], nodes[j + 1]],
                ];
                let mut pts = Vec::with_capacity(4);
                for e in 0..4 {
                    let (a, b) = (v[e], v[(e + 1) % 4]);
                    if (a > 0.0) != (b > 0.0) {
                        let t = a / (a - b);
                        let (p, q) = (corners[e], corners[(e + 1) % 4]);
                        pts.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
                    }
                }
                if pts.len() == 2 {
                    out.push(FcCurveSegment {
                        function: f,
                        a: pts[0],
                        b: pts[1],
                    });
                } else if pts.len() == 4 {
                    out.push(FcCurveSegment {
                        function: f,
                        a: pts[0],
                        b: pts[1],
                    });
                    out.push(FcCurveSegment {
                        function: f,
                        a: pts[2],
                        b: pts[3],
                    });
                }
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planar::{two_finger_grasp, Ellipse};

    #[test]
    fn grid_matches_pointwise_test_and_is_symmetric() {
        let e = Ellipse::new(4.0, 2.5).unwrap();
        let g = RegionGrid2::compute(&e, 0.3, 40).unwrap();
        let p = g.params();
        for i in 0..40 {
            for j in 0..40 {
                assert_eq!(g.cell(i, j), g.cell(j, i));
                if i != j {
                    assert_eq!(g.cell(i, j), two_finger_grasp(&e, p[i], p[j], 0.3).unwrap());
                }
            }
        }
        let (s, x) = g.shares();
        assert!(s > 0.02 && x == 0.0, "{s} {x}");
    }

    #[test]
    fn region_boundary_separates_fc_from_non_fc() {
        let e = Ellipse::new(4.0, 2.5).unwrap();
        let segs = fc_curves(&e, 0.3, 150, FcCurveFamily::RegionBoundary).unwrap();
        assert!(segs.len() > 40);
        let tau = std::f64::consts::TAU;
        let (mut checked, mut separated) = (0, 0);
        for s in &segs {
            let m = [(s.a[0] + s.b[0]) / 2.0, (s.a[1] + s.b[1]) / 2.0];
            let d = [s.b[1] - s.a[1], s.a[0] - s.b[0]];
            let l = (d[0] * d[0] + d[1] * d[1]).sqrt();
            if l < 1e-9 {
                continue;
            }
            let v = |k: f64| {
                let (u1, u2) = (
                    (m[0] + k * 0.02 * d[0] / l).rem_euclid(tau),
                    (m[1] + k * 0.02 * d[1] / l).rem_euclid(tau),
                );
                two_finger_grasp(&e, u1, u2, 0.3)
                    .unwrap()
                    .is_force_closure()
            };
            separated += (v(1.0) != v(-1.0)) as usize;
            checked += 1;
        }
        // Half a cell off each side: only segments at the sharp tips of thin
        // regions may see FC on both sides.
        assert!(
            checked > 40 && separated as f64 >= 0.95 * checked as f64,
            "{separated} of {checked}"
        );
    }

    #[test]
    fn curves_separate_fc_from_non_fc() {
        let e = Ellipse::new(4.0, 2.5).unwrap();
        for fam in [FcCurveFamily::Inequalities, FcCurveFamily::TripleProducts] {
            let segs = fc_curves(&e, 0.3, 60, fam).unwrap();
            assert!(segs.len() > 50, "{fam:?}");
        }
        // Every segment of (7.6)'s zero set has FC on one side only near some point:
        // check that the verdict changes across the middle of a few segments.
        let segs = fc_curves(&e, 0.3, 120, FcCurveFamily::Inequalities).unwrap();
        let mut changes = 0;
        for s in segs.iter().step_by(17) {
            let m = [(s.a[0] + s.b[0]) / 2.0, (s.a[1] + s.b[1]) / 2.0];
            let d = [s.b[1] - s.a[1], s.a[0] - s.b[0]];
            let l = (d[0] * d[0] + d[1] * d[1]).sqrt();
            let off = 1e-3 / l;
            let v = |k: f64| {
                two_finger_grasp(
                    &e,
                    (m[0] + k * d[0] * off).rem_euclid(std::f64::consts::TAU),
                    (m[1] + k * d[1] * off).rem_euclid(std::f64::consts::TAU),
                    0.3,
                )
                .map(|v| v.is_force_closure())
                .unwrap_or(false)
            };
            changes += (v(1.0) != v(-1.0)) as usize;
        }
        assert!(changes > 0);
    }
}
