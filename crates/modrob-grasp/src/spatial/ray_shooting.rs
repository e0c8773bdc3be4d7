//! The ray-shooting force-closure test (Liu 1999) with Zheng & Qian's shortcut:
//! the grasp is force closure iff z_max(−P) < 1 (Thm. 2).

use super::conic::{
    exact_cone_rows, solve_ray_lp_clarabel, ConeWhitening, ConicOutcome, ExactConeSolver,
};
use super::contact::{ContactModel, Grasp, Normalised};
use super::error::SpatialError;
use super::simplex::{solve_ray_lp_shifted, DenseOutcome};
use super::socp::{ExactConeIpm, SocpOutcome};
use super::tolerance;
use super::wrench::{edge_table, primitive_wrench_columns, raw_centroid, Columns, WrenchScaling};
use nalgebra::{Matrix6, SymmetricEigen, Vector6};
use serde::Serialize;

/// Which solver answers LP (2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum LpSolver {
    /// The specialised dense simplex ([`super::simplex`]); falls back to clarabel if
    /// it loses accuracy (the report then names clarabel).
    Dense,
    /// Clarabel's interior-point method ([`super::conic`]).
    Clarabel,
    /// The dedicated interior-point method of the exact-cone test ([`super::socp`]),
    /// which falls back to clarabel if it fails (the report then names clarabel).
    /// Only [`ForceClosureTest::test_exact`] reports it; as the [`Options`] choice
    /// for LP (2) it means [`LpSolver::Clarabel`].
    ConeIpm,
}

/// Options of [`ForceClosureTest::test`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Raw or unit-length primitive wrenches (the paper's numbers are unit, erratum 13).
    pub scaling: WrenchScaling,
    /// The LP solver.
    pub solver: LpSolver,
}

impl Default for Options {
    /// Unit wrenches (the paper's convention) and the dense simplex.
    fn default() -> Self {
        Self {
            scaling: WrenchScaling::Unit,
            solver: LpSolver::Dense,
        }
    }
}

/// Why the verdict is what it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Reason {
    /// Thm. 2: the LP (2) with t = −P was solved and z_max compared with 1.
    RayShooting,
    /// P is the origin (within [`tolerance::CENTROID_AT_ORIGIN`]) and the wrench set
    /// has rank 6, so the origin is the centroid of a full-dimensional set, hence
    /// interior: force closure with z_max = 0.
    CentroidAtOrigin,
    /// Fewer than seven primitive wrenches cannot have a 6-D convex hull: not force closure.
    TooFewWrenches {
        /// N = n·m (2n·m for soft fingers).
        count: usize,
    },
    /// The wrench cone spans a linear subspace of dimension < 6: H(W) has no
    /// interior, the origin is not interior, not force closure.
    RankDeficient {
        /// The numerical dimension of the span of the wrench cone (computed on unit
        /// generators with μ and γ set to 1 where positive, which span the same
        /// space, so that a large μ does not fake a deficiency).
        rank: usize,
    },
    /// LP (2) is unbounded (its dual is infeasible): z_max = +∞, not force closure.
    /// (LP (2) itself is never infeasible: x = 0 satisfies every constraint. With P
    /// the centroid of a rank-6 set, CT(W) is compact and this only arises from
    /// numerical trouble; it is reported rather than hidden.)
    Unbounded,
}

/// Liu's original steps 4–5, kept as a cross-check of the shortcut: the facet
/// hyperplane Eᵀx = 1 of eq. (3), the point Q where the ray P→O leaves H(W), and
/// Thm. 1's distances d_1 = |PQ|, d_2 = |PO|.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LiuSteps {
    /// E, the optimal solution of (2) for t = −P (in P-translated coordinates).
    pub facet: [f64; 6],
    /// Q = P + t / (Eᵀt), in wrench coordinates (not translated).
    pub q: [f64; 6],
    /// d_1 = ‖Q − P‖.
    pub d1: f64,
    /// d_2 = ‖P‖.
    pub d2: f64,
    /// Thm. 1: force closure iff d_1 > d_2.
    pub force_closure: bool,
    /// Primitive wrenches on the facet hyperplane (within 1e-7): the vertices of F.
    pub facet_wrenches: usize,
}

/// The outcome of one force-closure test.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// z_max(−P) = d_2 / d_1 (eq. (6)); `None` when undefined (rank deficient,
    /// too few wrenches, unbounded LP: conceptually +∞).
    pub z_max: Option<f64>,
    /// The verdict.
    pub force_closure: bool,
    /// Why.
    pub reason: Reason,
    /// The interior point P (centroid of the primitive wrenches).
    pub centroid: [f64; 6],
    /// Unit or raw primitive wrenches (erratum 13): the index depends on it.
    pub wrenches: WrenchScaling,
    /// Whether the true Coulomb cones were used instead of m-sided pyramids.
    pub exact: bool,
    /// Number N of primitive wrenches (0 for exact cones).
    pub primitive_wrenches: usize,
    /// The solver that produced z_max (`None` when no LP was solved).
    pub solver: Option<LpSolver>,
    /// Liu's steps (Q, d_1, d_2, Thm. 1) when an LP was solved.
    pub liu: Option<LiuSteps>,
    /// When the grasp was decided in other coordinates or with μ capped
    /// ([`Grasp::for_decision`]): how. P, z_max and Liu's steps are then those of
    /// the normalised grasp. Absent when the grasp was decided as given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub normalised: Option<Normalised>,
}

/// A reusable workspace for the force-closure test: after the first call on grasps of
/// a given size it does not allocate (Pinocchio's model/data separation).
#[derive(Debug, Clone, Default)]
pub struct ForceClosureTest {
    /// The primitive wrenches, coordinate by coordinate (what the dense simplex prices).
    wrenches: Columns,
    /// The same wrenches as 6-vectors, filled only when the rank is needed.
    points: Vec<Vector6<f64>>,
    /// The columns w_j − P for clarabel.
    cols: Vec<Vector6<f64>>,
    /// The edge table of eq. (7), and its cosines and sines as separate arrays.
    table: Vec<(f64, f64)>,
    cos: Vec<f64>,
    sin: Vec<f64>,
    /// The clarabel SOCP of [`Self::test_exact`] (the fallback of `ipm`), built once
    /// per number of cones.
    exact: ExactConeSolver,
    /// The dedicated interior-point method of [`Self::test_exact`].
    ipm: ExactConeIpm,
    /// Rows of the exact-cone problem, three per cone.
    cone_rows: Vec<[Vector6<f64>; 3]>,
}

/// Affine rank of a point set about `p`: eigenvalues of Σ (w − p)(w − p)ᵀ above
/// [`tolerance::RANK_RELATIVE`] times the largest.
pub fn affine_rank(points: &[Vector6<f64>], p: &Vector6<f64>) -> usize {
    let mut scatter = Matrix6::zeros();
    for w in points {
        let a = w - p;
        scatter += a * a.transpose();
    }
    let eig = SymmetricEigen::new(scatter);
    let top = eig.eigenvalues.amax();
    if top <= 0.0 {
        return 0;
    }
    eig.eigenvalues
        .iter()
        .filter(|&&l| l > tolerance::RANK_RELATIVE * top)
        .count()
}

impl ForceClosureTest {
    /// An empty workspace.
    pub fn new() -> Self {
        Self::default()
    }

    /// Eq. (8) through the cached edge table of eq. (7).
    fn build_wrenches(&mut self, grasp: &Grasp, scaling: WrenchScaling, sides: usize) {
        if self.cos.len() != sides {
            edge_table(sides, &mut self.table);
            self.cos.clear();
            self.sin.clear();
            self.cos.extend(self.table.iter().map(|e| e.0));
            self.sin.extend(self.table.iter().map(|e| e.1));
        }
        primitive_wrench_columns(grasp, scaling, &self.cos, &self.sin, &mut self.wrenches);
    }

    /// The primitive wrenches of the last test (eq. (8), scaled as asked; after
    /// [`Self::test_exact`], those of 3-sided pyramids, used for the rank).
    pub fn wrenches(&self) -> &Columns {
        &self.wrenches
    }

    /// The dimension of the linear span of the grasp's wrench cone, the
    /// [`affine_rank`] about the origin of unit-length generators of it: the
    /// wrenches of 3-sided pyramids (and ±torsion of soft fingers) with μ and γ
    /// replaced by 1 where they are positive. The span does not depend on the sizes
    /// of μ > 0 and γ > 0, but the raw wrenches of a large μ are about μ times
    /// longer along the tangent planes than along the normals (and a soft finger's
    /// torsion γ/μ times shorter), so their scatter matrix would look rank deficient
    /// to [`tolerance::RANK_RELATIVE`] long before the mathematics changes.
    ///
    /// A span below 6 means the cone is flat: not force closure. A full span with a
    /// flat hull of the primitive wrenches (an affine hyperplane that misses the
    /// origin) leaves the decision to LP (2), which is then unbounded.
    fn rank(&mut self, grasp: &Grasp) -> usize {
        let mu = if grasp.mu() > 0.0 { 1.0 } else { 0.0 };
        let torsion = match grasp.model() {
            ContactModel::SoftFinger { gamma } if gamma > 0.0 => Some(1.0),
            ContactModel::SoftFinger { .. } => Some(0.0),
            ContactModel::PointWithFriction => None,
        };
        self.points.clear();
        for c in grasp.contacts() {
            let n = c.normal();
            let (t1, t2) = (c.frame.column(1) * mu, c.frame.column(2) * mu);
            for j in 1..=3 {
                let angle = 2.0 * std::f64::consts::PI * j as f64 / 3.0;
                let s: nalgebra::Vector3<f64> = n + t1 * angle.cos() + t2 * angle.sin();
                let m = c.position.cross(&s);
                let mut push = |m: nalgebra::Vector3<f64>| {
                    let w = Vector6::new(s.x, s.y, s.z, m.x, m.y, m.z);
                    self.points.push(w / w.norm());
                };
                match torsion {
                    None => push(m),
                    Some(g) => {
                        push(m + n * g);
                        push(m - n * g);
                    }
                }
            }
        }
        affine_rank(&self.points, &Vector6::zeros())
    }
    /// Thm. 2 with m-sided friction pyramids: builds W (eqs. (7), (8)), P = centroid,
    /// solves LP (2) for t = −P and reports z_max(−P) and the verdict z_max < 1,
    /// handling the degenerate cases explicitly (see [`Reason`]).
    ///
    /// The grasp is first brought into the coordinates it is decided in
    /// ([`Grasp::for_decision`]: huge, tiny or far-away grasps are normalised, huge
    /// μ is capped), so the verdict does not depend on the grasp's scale or position.
    pub fn test(&mut self, grasp: &Grasp, options: Options) -> Result<Report, SpatialError> {
        let (grasp, normalised) = grasp.for_decision()?;
        let grasp = grasp.as_ref();
        self.build_wrenches(grasp, options.scaling, grasp.sides());
        // P and max_j ‖w_j‖_∞, coordinate by coordinate.
        let (sum, big) = sum_and_amax(&self.wrenches);
        let n = self.wrenches.len();
        let p = if n == 0 { sum } else { sum / n as f64 };
        let mut report = Report {
            z_max: None,
            force_closure: false,
            reason: Reason::TooFewWrenches { count: n },
            centroid: arr(&p),
            wrenches: options.scaling,
            exact: false,
            primitive_wrenches: n,
            solver: None,
            liu: None,
            normalised,
        };
        if n < 7 {
            return Ok(report);
        }
        let pn = p.norm();
        if pn <= tolerance::CENTROID_AT_ORIGIN {
            return Ok(self.at_origin(report, grasp));
        }
        // Lemma 2: the ray does not depend on |t|; solve with a unit t and rescale.
        let t = -p / pn;
        let mut on_facet = None;
        let (solved, solver) = match options.solver {
            LpSolver::Dense => match solve_ray_lp_shifted(&self.wrenches, &p, &t, big + p.amax()) {
                DenseOutcome::Optimal {
                    z, x, on_facet: f, ..
                } => {
                    on_facet = Some(f);
                    (ConicOutcome::Optimal { z, x }, LpSolver::Dense)
                }
                DenseOutcome::Unbounded { .. } => {
                    // Usually the wrenches miss the origin; a flat wrench set is the
                    // other cause, and its verdict should say so.
                    let rank = self.rank(grasp);
                    if rank < 6 {
                        report.reason = Reason::RankDeficient { rank };
                        return Ok(report);
                    }
                    (ConicOutcome::Unbounded, LpSolver::Dense)
                }
                DenseOutcome::RankDeficient | DenseOutcome::Failed => {
                    // Clarabel does not see the rank of the columns (a flat set gives
                    // a bounded LP (2) and a meaningless z_max), so check it first,
                    // also when the simplex merely failed: two point contacts at
                    // μ = 30 (rank 5) made it fail rather than report the deficiency.
                    let rank = self.rank(grasp);
                    if rank < 6 {
                        report.reason = Reason::RankDeficient { rank };
                        return Ok(report);
                    }
                    // The cone spans ℝ⁶ but the simplex lost accuracy on the raw
                    // wrenches: let clarabel decide.
                    (self.clarabel_lp(&p, &t)?, LpSolver::Clarabel)
                }
            },
            LpSolver::Clarabel | LpSolver::ConeIpm => {
                // Clarabel does not see the rank of the columns: a rank-deficient set
                // can give a bounded LP (2) and a meaningless z_max, so check first.
                let rank = self.rank(grasp);
                if rank < 6 {
                    report.reason = Reason::RankDeficient { rank };
                    return Ok(report);
                }
                (self.clarabel_lp(&p, &t)?, LpSolver::Clarabel)
            }
        };
        report.solver = Some(solver);
        self.finish(report, solved, &p, on_facet)
    }

    /// LP (2) for the columns w_j − P by clarabel.
    fn clarabel_lp(
        &mut self,
        p: &Vector6<f64>,
        t: &Vector6<f64>,
    ) -> Result<ConicOutcome, SpatialError> {
        self.cols.clear();
        self.cols.extend(self.wrenches.iter().map(|w| w - p));
        solve_ray_lp_clarabel(&self.cols, t)
    }

    /// The test `modrob grasp fc3d` and the Python `force_closure_3d` run: with
    /// `exact` the true Coulomb cones ([`ForceClosureTest::test_exact`], raw wrenches
    /// unless `scaling` says otherwise), else the m-sided pyramids by ray shooting
    /// ([`ForceClosureTest::test`], unit wrenches — the paper's convention — unless
    /// `scaling` says otherwise).
    pub fn decide(
        &mut self,
        grasp: &Grasp,
        exact: bool,
        scaling: Option<WrenchScaling>,
    ) -> Result<Report, SpatialError> {
        if exact {
            self.test_exact(grasp, scaling.unwrap_or(WrenchScaling::Raw))
        } else {
            self.test(
                grasp,
                Options {
                    scaling: scaling.unwrap_or(WrenchScaling::Unit),
                    ..Options::default()
                },
            )
        }
    }

    /// The same test with exact Coulomb cones (no linearisation): one second-order
    /// cone per contact (two per soft finger), solved by the dedicated interior-point
    /// method [`super::socp`], with clarabel ([`super::conic`]) as the fallback if it
    /// fails (the report names the solver), both in the whitened wrench coordinates
    /// of [`ConeWhitening`] (same z_max, unit-scale rows for every μ and γ). Only raw
    /// wrenches are defined; P is the raw centroid
    /// [`raw_centroid`], identical to the pyramid's, so z_max(exact) ≤ z_max(pyramid)
    /// (the pyramid is inscribed) and the pyramid verdict "force closure" implies the
    /// exact one. The degenerate cases are decided on the pyramid wrenches, whose
    /// affine hull equals that of the cone sections for m ≥ 3. The grasp is
    /// normalised first, as in [`Self::test`].
    pub fn test_exact(
        &mut self,
        grasp: &Grasp,
        scaling: WrenchScaling,
    ) -> Result<Report, SpatialError> {
        if scaling != WrenchScaling::Raw {
            return Err(SpatialError::ExactNeedsRaw);
        }
        let (grasp, normalised) = grasp.for_decision()?;
        let grasp = grasp.as_ref();
        let p = raw_centroid(grasp);
        let mut report = Report {
            z_max: None,
            force_closure: false,
            reason: Reason::RayShooting,
            centroid: arr(&p),
            wrenches: WrenchScaling::Raw,
            exact: true,
            primitive_wrenches: 0,
            solver: Some(LpSolver::ConeIpm),
            liu: None,
            normalised,
        };
        // Three points of each circle have the circle's affine hull, so the rank of
        // the cone sections is that of the 3-sided pyramids' wrenches.
        self.build_wrenches(grasp, WrenchScaling::Raw, 3);
        let rank = self.rank(grasp);
        if rank < 6 {
            report.reason = Reason::RankDeficient { rank };
            report.solver = None;
            return Ok(report);
        }
        let pn = p.norm();
        if pn <= tolerance::CENTROID_AT_ORIGIN {
            report.solver = None;
            return Ok(self.at_origin(report, grasp));
        }
        exact_cone_rows(grasp, &p, &mut self.cone_rows);
        // Both solvers work in whitened wrench coordinates (see ConeWhitening): the
        // same z_max(−P), rows of unit scale whatever μ and γ. P′ = L⁻¹P ≠ 0.
        let whitening = ConeWhitening::new(&self.cone_rows);
        let pw = match &whitening {
            Some(w) => {
                w.apply(&mut self.cone_rows);
                w.wrench(&p)
            }
            None => p,
        };
        let pwn = pw.norm();
        let t = -pw / pwn;
        self.ipm.clear();
        for rows in &self.cone_rows {
            self.ipm.push_cone(*rows);
        }
        let out = self.ipm.solve(&t);
        let solved = match out {
            SocpOutcome::Optimal { z, x, .. } => ConicOutcome::Optimal { z, x },
            SocpOutcome::Unbounded { .. } => ConicOutcome::Unbounded,
            SocpOutcome::Failed => {
                report.solver = Some(LpSolver::Clarabel);
                self.exact.solve_rows(&self.cone_rows, &t)?
            }
        };
        // Back to the original coordinates: x = L⁻ᵀx′, and z for t = −P/‖P‖ is
        // z_max(−P)/‖P‖ = z′‖P′‖/‖P‖.
        let solved = match (solved, &whitening) {
            (ConicOutcome::Optimal { z, x }, Some(w)) => ConicOutcome::Optimal {
                z: z * (pwn / pn),
                x: w.facet(&x),
            },
            (other, _) => other,
        };
        self.finish(report, solved, &p, None)
    }

    fn at_origin(&mut self, mut report: Report, grasp: &Grasp) -> Report {
        let rank = self.rank(grasp);
        if rank < 6 {
            report.reason = Reason::RankDeficient { rank };
        } else {
            report.reason = Reason::CentroidAtOrigin;
            report.z_max = Some(0.0);
            report.force_closure = true;
        }
        report
    }

    fn finish(
        &self,
        mut report: Report,
        solved: ConicOutcome,
        p: &Vector6<f64>,
        on_facet: Option<usize>,
    ) -> Result<Report, SpatialError> {
        let pn = p.norm();
        match solved {
            ConicOutcome::Unbounded => {
                report.reason = Reason::Unbounded;
                Ok(report)
            }
            ConicOutcome::Optimal { z, x } => {
                // Eq. (6) with t = −P: z_max(−P) = ‖P‖ · z_max(−P/‖P‖).
                let z_max = z * pn;
                if !z_max.is_finite() {
                    return Err(SpatialError::Solver(format!("non-finite z_max = {z_max}")));
                }
                report.reason = Reason::RayShooting;
                report.z_max = Some(z_max);
                report.force_closure = z_max < 1.0 - tolerance::VERDICT_MARGIN;
                report.liu = Some(self.liu_steps(&x, p, report.exact, on_facet));
                Ok(report)
            }
        }
    }

    /// Liu's steps from the optimal E: eq. (3) meets the ray P + s(−P) at s = 1/(Eᵀ(−P)).
    /// `on_facet` is the facet's vertex count when the solver already counted it.
    fn liu_steps(
        &self,
        e: &Vector6<f64>,
        p: &Vector6<f64>,
        exact: bool,
        on_facet: Option<usize>,
    ) -> LiuSteps {
        let t = -p;
        let et = e.dot(&t);
        let q = p + t / et;
        let d1 = (q - p).norm();
        let d2 = p.norm();
        // For pyramids E is the E of eq. (3) with respect to t = −P/‖P‖; the facet
        // hyperplane does not depend on |t| (Lemma 2).
        let facet_wrenches = if exact {
            0
        } else if let Some(count) = on_facet {
            count
        } else {
            self.wrenches
                .iter()
                .filter(|w| ((w - p).dot(e) - 1.0).abs() < tolerance::FACET)
                .count()
        };
        LiuSteps {
            facet: arr(e),
            q: arr(&q),
            d1,
            d2,
            force_closure: d1 > d2 * (1.0 + tolerance::VERDICT_MARGIN),
            facet_wrenches,
        }
    }
}

/// One-shot convenience: [`ForceClosureTest::test`] with a fresh workspace.
pub fn force_closure(grasp: &Grasp, options: Options) -> Result<Report, SpatialError> {
    ForceClosureTest::new().test(grasp, options)
}

/// One-shot convenience: [`ForceClosureTest::test_exact`] with a fresh workspace.
pub fn force_closure_exact(grasp: &Grasp) -> Result<Report, SpatialError> {
    ForceClosureTest::new().test_exact(grasp, WrenchScaling::Raw)
}

/// Σ_j w_j and max_j ‖w_j‖_∞ over the columns, each coordinate in two interleaved
/// partial sums and maxima (even and odd j) so that the loops vectorise.
fn sum_and_amax(w: &Columns) -> (Vector6<f64>, f64) {
    #[inline(always)]
    fn max(a: f64, b: f64) -> f64 {
        // The wrenches are finite: no NaN handling needed (one `maxpd`).
        if a > b {
            a
        } else {
            b
        }
    }
    let mut sum = Vector6::zeros();
    let mut big = [0.0f64; 2];
    for (k, c) in w.coords().iter().enumerate() {
        let mut acc = [0.0f64; 2];
        let pairs = c.chunks_exact(2);
        let rest = pairs.remainder();
        for pair in pairs {
            acc[0] += pair[0];
            acc[1] += pair[1];
            big[0] = max(big[0], pair[0].abs());
            big[1] = max(big[1], pair[1].abs());
        }
        for &x in rest {
            acc[0] += x;
            big[0] = max(big[0], x.abs());
        }
        sum[k] = acc[0] + acc[1];
    }
    (sum, max(big[0], big[1]))
}

fn arr(v: &Vector6<f64>) -> [f64; 6] {
    [v[0], v[1], v[2], v[3], v[4], v[5]]
}
