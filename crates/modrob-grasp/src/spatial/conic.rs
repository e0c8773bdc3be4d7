//! LP (2) and its exact-cone counterpart solved by clarabel, the crate's general
//! (interior-point) solver.
//!
//! - [`solve_ray_lp_clarabel`]: LP (2) with one non-negative slack per primitive
//!   wrench, the cross-check of the dense simplex.
//! - [`solve_exact_cone_clarabel`]: the same ray-shooting problem with the true
//!   Coulomb cones instead of pyramids. The finite set W is replaced by the sections
//!   D_i = {G_i f : f = [1, a, b], a² + b² ≤ μ²} of the cones at unit normal force
//!   (and |τ| ≤ γ for soft fingers), so (w − P)ᵀx ≤ 1 for all w ∈ D_i reads
//!   (g_i1 − P)ᵀx + μ‖(g_i2ᵀx, g_i3ᵀx)‖ ± γ n_iᵀx_m ≤ 1: one (two for soft fingers)
//!   second-order cone of dimension 3 per contact.
//! - [`ConeWhitening`]: the linear change of wrench coordinates in which
//!   [`super::ForceClosureTest::test_exact`] solves that problem, so that the rows
//!   of a large μ (tangent rows μ times the normal rows) do not ruin the conditioning
//!   of either interior-point method.

use super::contact::{ContactModel, Grasp};
use super::error::SpatialError;
use super::tolerance;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus,
    SupportedConeT::{NonnegativeConeT, SecondOrderConeT},
};
use nalgebra::{Matrix6, Vector3, Vector6};

/// How a clarabel solve of a ray-shooting problem ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ConicOutcome {
    /// Solved: z_max(t) and an optimal x (E of eq. (3)).
    Optimal {
        /// z_max(t).
        z: f64,
        /// Optimal x.
        x: Vector6<f64>,
    },
    /// Clarabel certified dual infeasibility: the problem is unbounded.
    Unbounded,
}

fn settings() -> Result<DefaultSettings<f64>, SpatialError> {
    DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(tolerance::CLARABEL_EPS)
        .tol_gap_rel(tolerance::CLARABEL_EPS)
        .tol_feas(tolerance::CLARABEL_EPS)
        .max_iter(200)
        .presolve_enable(false)
        .build()
        .map_err(|e| SpatialError::Solver(format!("clarabel settings: {e}")))
}

/// Builds a CSC matrix from dense rows of six entries (zero entries dropped).
fn csc_from_rows(rows: &[[f64; 6]]) -> CscMatrix<f64> {
    let (mut ri, mut ci, mut v) = (Vec::new(), Vec::new(), Vec::new());
    for (r, row) in rows.iter().enumerate() {
        for (c, &x) in row.iter().enumerate() {
            if x != 0.0 {
                ri.push(r);
                ci.push(c);
                v.push(x);
            }
        }
    }
    CscMatrix::new_from_triplets(rows.len(), 6, ri, ci, v)
}

fn solve(
    rows: &[[f64; 6]],
    b: &[f64],
    cones: &[clarabel::solver::SupportedConeT<f64>],
    t: &Vector6<f64>,
) -> Result<ConicOutcome, SpatialError> {
    let p = CscMatrix::<f64>::zeros((6, 6));
    let q: Vec<f64> = t.iter().map(|x| -x).collect();
    let a = csc_from_rows(rows);
    let mut solver = DefaultSolver::new(&p, &q, &a, b, cones, settings()?)
        .map_err(|e| SpatialError::Solver(format!("clarabel setup: {e:?}")))?;
    solver.solve();
    outcome(&solver.solution, t)
}

/// LP (2), maximise tᵀx subject to a_jᵀx ≤ 1, solved by clarabel.
pub fn solve_ray_lp_clarabel(
    cols: &[Vector6<f64>],
    t: &Vector6<f64>,
) -> Result<ConicOutcome, SpatialError> {
    let rows: Vec<[f64; 6]> = cols
        .iter()
        .map(|a| [a[0], a[1], a[2], a[3], a[4], a[5]])
        .collect();
    let b = vec![1.0; rows.len()];
    solve(&rows, &b, &[NonnegativeConeT(rows.len())], t)
}

/// The exact-cone ray-shooting problem (see the module docs) for raw wrenches with
/// interior point `p`: maximise tᵀx subject to, for every contact i and sign ±,
/// μ‖(g_i2ᵀx, g_i3ᵀx)‖ ≤ 1 − (g_i1 − p)ᵀx ∓ γ n_iᵀx_m, where g_ik = [R_i e_k;
/// r_i × R_i e_k] are the columns of the contact's wrench basis.
///
/// One-shot: builds a fresh [`ExactConeSolver`]; a workspace that tests many grasps
/// keeps one instead.
pub fn solve_exact_cone_clarabel(
    grasp: &Grasp,
    p: &Vector6<f64>,
    t: &Vector6<f64>,
) -> Result<ConicOutcome, SpatialError> {
    ExactConeSolver::default().solve(grasp, p, t)
}

/// A reusable clarabel solver for the exact-cone problem of
/// [`solve_exact_cone_clarabel`]. The constraint matrix has one row per cone
/// coordinate (3 per contact, twice that for soft fingers) and six dense columns, so
/// its sparsity pattern depends only on the number of cones: the solver (KKT
/// structure, symbolic factorisation, buffers) is built once per pattern and later
/// grasps only overwrite A and q (clarabel's `update_A`, `update_q`). Every solve
/// starts clarabel from its default initial point, as a fresh solver would; nothing
/// is carried over between grasps but memory. Clarabel runs with
/// [`exact_cone_settings`].
#[derive(Default)]
pub struct ExactConeSolver {
    /// The solver and the number of second-order cones it was built for.
    cached: Option<(usize, DefaultSolver<f64>)>,
    /// A in clarabel's column-major (CSC) value order, all 6 × rows entries.
    values: Vec<f64>,
    /// Constraint rows, three per cone: [head; μ g_2; μ g_3] as in the module docs.
    rows: Vec<[f64; 6]>,
    /// The same rows grouped by cone ([`exact_cone_rows`]).
    cone_rows: Vec<[Vector6<f64>; 3]>,
}

impl std::fmt::Debug for ExactConeSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ExactConeSolver")
            .field("cones", &self.cached.as_ref().map(|c| c.0))
            .finish_non_exhaustive()
    }
}

impl Clone for ExactConeSolver {
    /// A clone starts empty: the solver is rebuilt on its first use.
    fn clone(&self) -> Self {
        Self::default()
    }
}

/// Clarabel settings of the exact-cone SOCP: the general settings with the tolerances
/// of [`tolerance::CLARABEL_EXACT_EPS`] and without equilibration, which keeps
/// `update_A` exact across grasps. [`super::ForceClosureTest::test_exact`] hands
/// clarabel rows brought to unit scale by [`ConeWhitening`]; the raw rows of
/// [`solve_exact_cone_clarabel`] are of unit scale only for μ and γ of order one
/// (the tangent rows are μ times longer than the normal rows).
pub fn exact_cone_settings() -> Result<DefaultSettings<f64>, SpatialError> {
    let eps = tolerance::CLARABEL_EXACT_EPS;
    DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(eps)
        .tol_gap_rel(eps)
        .tol_feas(eps)
        .max_iter(200)
        .presolve_enable(false)
        .equilibrate_enable(false)
        .input_sparse_dropzeros(false)
        .build()
        .map_err(|e| SpatialError::Solver(format!("clarabel settings: {e}")))
}

/// The rows of G_i of the exact-cone problem, three per second-order cone, written
/// into `out` (cleared first): for every contact i (and sign ± of the torsion for soft
/// fingers), s_i = e − G_i x ∈ SOC(3) with G_i = [g_i1 − p ± γ [0; n_i]; −μ g_i2;
/// −μ g_i3] and g_ik = [R_i e_k; r_i × R_i e_k] (eq. (8) with the cone's generators),
/// i.e. μ‖(g_i2ᵀx, g_i3ᵀx)‖ ≤ 1 − (g_i1 − p ± γ [0; n_i])ᵀx.
pub fn exact_cone_rows(grasp: &Grasp, p: &Vector6<f64>, out: &mut Vec<[Vector6<f64>; 3]>) {
    let mu = grasp.mu();
    let (torsions, gamma): (&[f64], f64) = match grasp.model() {
        ContactModel::PointWithFriction => (&[0.0], 0.0),
        ContactModel::SoftFinger { gamma } => (&[1.0, -1.0], gamma),
    };
    out.clear();
    for c in grasp.contacts() {
        let g = |k: usize| -> Vector6<f64> {
            let s: Vector3<f64> = c.frame.column(k).into_owned();
            let m = c.position.cross(&s);
            Vector6::new(s.x, s.y, s.z, m.x, m.y, m.z)
        };
        let n = c.normal();
        let torsion = Vector6::new(0.0, 0.0, 0.0, n.x, n.y, n.z);
        let (g1, g2, g3) = (g(0), g(1), g(2));
        for &sign in torsions {
            // s = b − A x ∈ SOC(3): s_0 = 1 − (g1 − p + sign γ τ)ᵀx, s_1 = μ g2ᵀx, s_2 = μ g3ᵀx.
            out.push([g1 - p + torsion * (sign * gamma), -mu * g2, -mu * g3]);
        }
    }
}

/// A linear change of wrench coordinates w ↦ L⁻¹w that makes the exact-cone problem
/// isotropic: L is the Cholesky factor of Σ_i G_iᵀG_i = L Lᵀ, the sum over every row
/// of [`exact_cone_rows`] (the normal matrix of both interior-point methods at their
/// starting point), so that the rows L⁻¹ r of the new coordinates have Σ r rᵀ = I.
///
/// Ray shooting commutes with invertible linear maps of wrench space: with rows
/// L⁻¹ r (the cone sections and P mapped by L⁻¹, the origin fixed), objective
/// t′ = −P′/‖P′‖ for P′ = L⁻¹P and optimum x′, the original problem has the optimum
/// x = L⁻ᵀx′ (the same hyperplanes, (w − P)ᵀx = (L⁻¹(w − P))ᵀx′) and the same
/// z_max(−P) = ‖P′‖ t′ᵀx′. Nothing changes but the conditioning. Without it the
/// rows of a contact are [g₁ − P ± γτ; μg₂; μg₃], μ times longer along the tangents
/// than along the normal, so the normal matrix is up to about μ² times worse
/// conditioned from the first iteration on; when the optimal hyperplane also contains
/// a whole section (seen with two soft fingers: s_i → 0 at the apex of both cones of
/// a contact while z_i stays interior, so W_i⁻² grows without bound), both the
/// dedicated method and clarabel stalled short of their tolerances at the saturated
/// μ = [`tolerance::FRICTION_SATURATION`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConeWhitening {
    /// L⁻¹.
    l_inv: Matrix6<f64>,
}

impl ConeWhitening {
    /// The whitening of the rows `rows` ([`exact_cone_rows`]); `None` if Σ r rᵀ is
    /// not numerically positive definite (the rows do not span ℝ⁶) or not finite.
    pub fn new(rows: &[[Vector6<f64>; 3]]) -> Option<Self> {
        let mut scatter = Matrix6::zeros();
        for cone in rows {
            for r in cone {
                scatter += r * r.transpose();
            }
        }
        let l = scatter.cholesky()?.l();
        let l_inv = l.solve_lower_triangular(&Matrix6::identity())?;
        l_inv
            .iter()
            .all(|v| v.is_finite())
            .then_some(Self { l_inv })
    }

    /// Maps the rows to the new coordinates, r ↦ L⁻¹r.
    pub fn apply(&self, rows: &mut [[Vector6<f64>; 3]]) {
        for cone in rows {
            for r in cone.iter_mut() {
                *r = self.l_inv * *r;
            }
        }
    }

    /// A wrench (P) in the new coordinates, L⁻¹w.
    pub fn wrench(&self, w: &Vector6<f64>) -> Vector6<f64> {
        self.l_inv * w
    }

    /// An optimum x′ of the new coordinates as the optimum of the original problem,
    /// L⁻ᵀx′ (hyperplane normals transform contragrediently).
    pub fn facet(&self, x: &Vector6<f64>) -> Vector6<f64> {
        self.l_inv.tr_mul(x)
    }
}

impl ExactConeSolver {
    /// See [`solve_exact_cone_clarabel`].
    pub fn solve(
        &mut self,
        grasp: &Grasp,
        p: &Vector6<f64>,
        t: &Vector6<f64>,
    ) -> Result<ConicOutcome, SpatialError> {
        let mut cone_rows = std::mem::take(&mut self.cone_rows);
        exact_cone_rows(grasp, p, &mut cone_rows);
        let out = self.solve_rows(&cone_rows, t);
        self.cone_rows = cone_rows;
        out
    }

    /// Maximises tᵀx subject to e − G_i x ∈ SOC(3) for the rows G_i in `cone_rows`
    /// (three per cone, as [`exact_cone_rows`] writes them, possibly mapped by
    /// [`ConeWhitening::apply`]).
    pub fn solve_rows(
        &mut self,
        cone_rows: &[[Vector6<f64>; 3]],
        t: &Vector6<f64>,
    ) -> Result<ConicOutcome, SpatialError> {
        self.rows.clear();
        for rows in cone_rows {
            self.rows.extend(rows.iter().map(arr));
        }
        let m = self.rows.len();
        let cones = m / 3;
        self.values.clear();
        for c in 0..6 {
            self.values.extend(self.rows.iter().map(|row| row[c]));
        }
        let q: Vec<f64> = t.iter().map(|x| -x).collect();
        let reuse = matches!(&self.cached, Some((k, _)) if *k == cones);
        if reuse {
            if let Some((_, solver)) = self.cached.as_mut() {
                solver
                    .update_A(&self.values)
                    .and_then(|()| solver.update_q(&q))
                    .map_err(|e| SpatialError::Solver(format!("clarabel update: {e}")))?;
            }
        } else {
            let colptr: Vec<usize> = (0..=6).map(|c| c * m).collect();
            let rowval: Vec<usize> = (0..6).flat_map(|_| 0..m).collect();
            let a = CscMatrix::new(m, 6, colptr, rowval, self.values.clone());
            let b: Vec<f64> = (0..m).map(|r| if r % 3 == 0 { 1.0 } else { 0.0 }).collect();
            let cone_list = vec![SecondOrderConeT(3); cones];
            let zero = CscMatrix::<f64>::zeros((6, 6));
            let solver = DefaultSolver::new(&zero, &q, &a, &b, &cone_list, exact_cone_settings()?)
                .map_err(|e| SpatialError::Solver(format!("clarabel setup: {e:?}")))?;
            self.cached = Some((cones, solver));
        }
        let Some((_, solver)) = self.cached.as_mut() else {
            return Err(SpatialError::Solver("clarabel solver missing".into()));
        };
        solver.solve();
        outcome(&solver.solution, t)
    }
}

fn outcome(
    sol: &clarabel::solver::DefaultSolution<f64>,
    t: &Vector6<f64>,
) -> Result<ConicOutcome, SpatialError> {
    match sol.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            let x = Vector6::from_column_slice(&sol.x);
            Ok(ConicOutcome::Optimal { z: t.dot(&x), x })
        }
        SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
            Ok(ConicOutcome::Unbounded)
        }
        other => Err(SpatialError::Solver(format!(
            "clarabel ended with {other:?}"
        ))),
    }
}

fn arr(v: &Vector6<f64>) -> [f64; 6] {
    [v[0], v[1], v[2], v[3], v[4], v[5]]
}
