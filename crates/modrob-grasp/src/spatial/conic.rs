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

use super::contact::{ContactModel, Grasp};
use super::error::SpatialError;
use super::tolerance;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus,
    SupportedConeT::{NonnegativeConeT, SecondOrderConeT},
};
use nalgebra::{Vector3, Vector6};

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
/// of [`tolerance::CLARABEL_EXACT_EPS`] and without equilibration (the rows are
/// already of unit scale: unit normals and tangents, moments of the object's size),
/// which also keeps `update_A` exact across grasps.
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

impl ExactConeSolver {
    /// See [`solve_exact_cone_clarabel`].
    pub fn solve(
        &mut self,
        grasp: &Grasp,
        p: &Vector6<f64>,
        t: &Vector6<f64>,
    ) -> Result<ConicOutcome, SpatialError> {
        exact_cone_rows(grasp, p, &mut self.cone_rows);
        self.rows.clear();
        for rows in &self.cone_rows {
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
