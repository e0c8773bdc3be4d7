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
    let sol = &solver.solution;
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
pub fn solve_exact_cone_clarabel(
    grasp: &Grasp,
    p: &Vector6<f64>,
    t: &Vector6<f64>,
) -> Result<ConicOutcome, SpatialError> {
    let mu = grasp.mu();
    let torsions: &[f64] = match grasp.model() {
        ContactModel::PointWithFriction => &[0.0],
        ContactModel::SoftFinger { .. } => &[1.0, -1.0],
    };
    let gamma = match grasp.model() {
        ContactModel::PointWithFriction => 0.0,
        ContactModel::SoftFinger { gamma } => gamma,
    };
    let mut rows = Vec::new();
    let mut b = Vec::new();
    let mut cones = Vec::new();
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
            let head = g1 - p + torsion * (sign * gamma);
            rows.push(arr(&head));
            rows.push(arr(&(-mu * g2)));
            rows.push(arr(&(-mu * g3)));
            b.extend_from_slice(&[1.0, 0.0, 0.0]);
            cones.push(SecondOrderConeT(3));
        }
    }
    solve(&rows, &b, &cones, t)
}

fn arr(v: &Vector6<f64>) -> [f64; 6] {
    [v[0], v[1], v[2], v[3], v[4], v[5]]
}
