//! A dense revised simplex specialised to the ray-shooting LP (2).
//!
//! LP (2) has six free variables x and N inequalities (w_j − P)ᵀx ≤ 1. Its dual has
//! six equality rows and N non-negative columns,
//!
//! ```text
//! minimise 1ᵀλ  subject to  Σ_j λ_j a_j = t,  λ ≥ 0,      a_j = w_j − P,
//! ```
//!
//! and the simplex multipliers of an optimal dual basis are an optimal x of (2)
//! (its E of eq. (3)); both optima equal z_max(t). The basis is a fixed-size 6 × 6
//! matrix, so one iteration costs one pricing pass (N six-term dot products), a
//! 6 × 6 matrix-vector product and a rank-one update of the basis inverse, and the
//! solver allocates nothing. Phase 1 starts from six artificial columns ±e_k;
//! pricing is Dantzig's rule, switching to Bland's rule after a run of degenerate
//! pivots so that it cannot cycle. Pricing is partial: blocks of
//! [`PRICING_BLOCK`] columns in rotation, the best of the first block with an
//! improving column entering, so an iteration rarely reads all N columns. The basis inverse is refactorised from scratch
//! periodically and before the optimum is accepted.

use super::tolerance;
use nalgebra::{Matrix6, Vector6};

/// How the dense simplex ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DenseOutcome {
    /// An optimal basis was found.
    Optimal {
        /// z_max(t) = tᵀE.
        z: f64,
        /// The optimal solution E of LP (2) (the dual's simplex multipliers).
        x: Vector6<f64>,
        /// Indices of the six columns a_j of the optimal dual basis.
        basis: [usize; 6],
        /// Simplex pivots (both phases).
        iterations: usize,
    },
    /// The dual is infeasible: t is not in the cone of the a_j, so LP (2) is unbounded.
    Unbounded {
        /// Simplex pivots done before phase 1 ended.
        iterations: usize,
    },
    /// The columns a_j do not span ℝ⁶ (numerically): no non-singular basis exists.
    RankDeficient,
    /// The iteration limit was hit or the pivots lost accuracy.
    Failed,
}

const REFACTOR_EVERY: usize = 32;
/// Columns priced per partial-pricing block.
pub const PRICING_BLOCK: usize = 48;
const DEGENERATE_RUN_FOR_BLAND: usize = 30;

struct State<'a> {
    cols: &'a [Vector6<f64>],
    /// Where the next partial-pricing scan starts.
    cursor: usize,
    sign: [f64; 6],
    basis: [usize; 6],
    binv: Matrix6<f64>,
    xb: Vector6<f64>,
    t: Vector6<f64>,
}

impl State<'_> {
    fn column(&self, j: usize) -> Vector6<f64> {
        let n = self.cols.len();
        if j < n {
            self.cols[j]
        } else {
            let mut e = Vector6::zeros();
            e[j - n] = self.sign[j - n];
            e
        }
    }

    fn is_artificial(&self, j: usize) -> bool {
        j >= self.cols.len()
    }

    /// Product-form update: column `q` (with d = B⁻¹ a_q) replaces basis row `r`.
    fn pivot(&mut self, r: usize, q: usize, d: &Vector6<f64>) {
        let inv_p = 1.0 / d[r];
        let row_r = self.binv.row(r) * inv_p;
        let xr = self.xb[r] * inv_p;
        for i in 0..6 {
            if i == r {
                continue;
            }
            let di = d[i];
            if di != 0.0 {
                let mut row = self.binv.row_mut(i);
                row -= row_r * di;
                self.xb[i] -= xr * di;
            }
        }
        self.binv.set_row(r, &row_r);
        self.xb[r] = xr;
        self.basis[r] = q;
    }

    /// Recomputes B⁻¹ and x_B from the basis columns; `false` if B is singular or
    /// too badly conditioned.
    fn refactor(&mut self) -> bool {
        let b = Matrix6::from_fn(|i, k| self.column(self.basis[k])[i]);
        match b.try_inverse() {
            Some(inv) => {
                let cond = one_norm(&b) * one_norm(&inv);
                if !cond.is_finite() || cond > tolerance::SIMPLEX_CONDITION {
                    return false;
                }
                self.binv = inv;
                self.xb = self.binv * self.t;
                true
            }
            None => false,
        }
    }

    /// Chooses the entering real column, or `None` at optimality. Phase 1 prices
    /// cost 0 for real columns; phase 2 cost 1.
    fn price(&mut self, y: &Vector6<f64>, phase_two: bool, bland: bool) -> Option<usize> {
        let c = if phase_two { 1.0 } else { 0.0 };
        let n = self.cols.len();
        if bland {
            // Bland's rule: the lowest-index improving column.
            return (0..n).find(|&j| {
                c - y.dot(&self.cols[j]) < -tolerance::SIMPLEX_OPTIMALITY
                    && !self.basis.contains(&j)
            });
        }
        // Partial pricing: scan blocks of columns from where the last scan stopped and
        // take the best improving column of the first block that has one. Only a full
        // pass without a candidate declares optimality.
        let block = PRICING_BLOCK.min(n).max(1);
        let mut scanned = 0;
        while scanned < n {
            let start = self.cursor;
            let len = block.min(n - scanned);
            let mut best = -tolerance::SIMPLEX_OPTIMALITY;
            let mut entering = None;
            for step in 0..len {
                let mut j = start + step;
                if j >= n {
                    j -= n;
                }
                let r = c - y.dot(&self.cols[j]);
                if r < best && !self.basis.contains(&j) {
                    best = r;
                    entering = Some(j);
                }
            }
            scanned += len;
            self.cursor = (start + len) % n;
            if entering.is_some() {
                return entering;
            }
        }
        None
    }

    /// Ratio test: the leaving basis row for direction d, or `None` if unbounded.
    fn ratio(&self, d: &Vector6<f64>, bland: bool) -> Option<usize> {
        let mut leave: Option<usize> = None;
        let mut best_theta = f64::INFINITY;
        for i in 0..6 {
            if d[i] > tolerance::SIMPLEX_PIVOT {
                let theta = self.xb[i].max(0.0) / d[i];
                let better = match leave {
                    None => true,
                    Some(l) => {
                        if theta < best_theta - tolerance::SIMPLEX_DEGENERATE_STEP {
                            true
                        } else if theta <= best_theta + tolerance::SIMPLEX_DEGENERATE_STEP {
                            // Tie: prefer an artificial leaving, then (Dantzig) the
                            // larger pivot or (Bland) the smaller column index.
                            let ai = self.is_artificial(self.basis[i]);
                            let al = self.is_artificial(self.basis[l]);
                            if ai != al {
                                ai
                            } else if bland {
                                self.basis[i] < self.basis[l]
                            } else {
                                d[i] > d[l]
                            }
                        } else {
                            false
                        }
                    }
                };
                if better {
                    leave = Some(i);
                    best_theta = theta;
                }
            }
        }
        leave
    }
}

fn one_norm(m: &Matrix6<f64>) -> f64 {
    m.column_iter()
        .map(|c| c.iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// Solves LP (2), maximise tᵀx subject to a_jᵀx ≤ 1 for every column a_j, through
/// its dual by the dense two-phase simplex described in the module docs.
///
/// No allocation: the working set is a 6 × 6 basis inverse and three 6-vectors.
pub fn solve_ray_lp(cols: &[Vector6<f64>], t: &Vector6<f64>) -> DenseOutcome {
    let n = cols.len();
    let mut sign = [1.0; 6];
    for k in 0..6 {
        if t[k] < 0.0 {
            sign[k] = -1.0;
        }
    }
    let mut st = State {
        cols,
        cursor: 0,
        sign,
        basis: [n, n + 1, n + 2, n + 3, n + 4, n + 5],
        binv: Matrix6::from_diagonal(&Vector6::from_column_slice(&sign)),
        xb: t.abs(),
        t: *t,
    };
    let scale = cols
        .iter()
        .map(|a| a.amax())
        .fold(t.amax(), f64::max)
        .max(f64::MIN_POSITIVE);
    let feasibility = tolerance::SIMPLEX_FEASIBILITY * t.amax().max(1.0) / scale.min(1.0);
    let max_iterations = 10_000 + 20 * n;
    let mut iterations = 0;
    let mut degenerate_run = 0;
    let mut since_refactor = 0;

    // Phase 1: minimise the sum of the artificials.
    loop {
        if iterations > max_iterations {
            return DenseOutcome::Failed;
        }
        let mut cb = Vector6::zeros();
        for k in 0..6 {
            if st.is_artificial(st.basis[k]) {
                cb[k] = 1.0;
            }
        }
        if cb.iter().all(|&c| c == 0.0) {
            break;
        }
        let y = st.binv.tr_mul(&cb);
        let bland = degenerate_run > DEGENERATE_RUN_FOR_BLAND;
        let Some(q) = st.price(&y, false, bland) else {
            break;
        };
        let d = st.binv * st.column(q);
        let Some(r) = st.ratio(&d, bland) else {
            return DenseOutcome::Failed;
        };
        let theta = st.xb[r].max(0.0) / d[r];
        degenerate_run = if theta <= tolerance::SIMPLEX_DEGENERATE_STEP {
            degenerate_run + 1
        } else {
            0
        };
        st.pivot(r, q, &d);
        iterations += 1;
        since_refactor += 1;
        if since_refactor >= REFACTOR_EVERY {
            since_refactor = 0;
            if !st.refactor() {
                return DenseOutcome::RankDeficient;
            }
        }
    }
    let residual: f64 = (0..6)
        .filter(|&k| st.is_artificial(st.basis[k]))
        .map(|k| st.xb[k].max(0.0))
        .sum();
    if residual > feasibility {
        return DenseOutcome::Unbounded { iterations };
    }
    // Drive the remaining (zero-level) artificials out of the basis.
    for r in 0..6 {
        if !st.is_artificial(st.basis[r]) {
            continue;
        }
        let row = st.binv.row(r).transpose();
        let mut best = (tolerance::SIMPLEX_PIVOT, None);
        for (j, a) in cols.iter().enumerate() {
            let v = row.dot(a).abs();
            if v > best.0 && !st.basis.contains(&j) {
                best = (v, Some(j));
            }
        }
        let Some(q) = best.1 else {
            return DenseOutcome::RankDeficient;
        };
        let d = st.binv * st.column(q);
        st.pivot(r, q, &d);
        iterations += 1;
    }
    if !st.refactor() {
        return DenseOutcome::RankDeficient;
    }

    // Phase 2: minimise 1ᵀλ.
    let ones = Vector6::repeat(1.0);
    let mut degenerate_run = 0;
    let mut since_refactor = 0;
    let mut checks = 0;
    loop {
        if iterations > max_iterations {
            return DenseOutcome::Failed;
        }
        let y = st.binv.tr_mul(&ones);
        let bland = degenerate_run > DEGENERATE_RUN_FOR_BLAND;
        let Some(q) = st.price(&y, true, bland) else {
            // Candidate optimum: refactorise B⁻¹ from the basis columns (the reduced
            // costs just priced differ from the refreshed ones by rounding only) and
            // accept if the refreshed x_B is feasible; otherwise keep pivoting.
            if since_refactor != 0 {
                since_refactor = 0;
                if !st.refactor() {
                    return DenseOutcome::RankDeficient;
                }
            }
            if st.xb.min() < -feasibility {
                checks += 1;
                if checks > 3 {
                    return DenseOutcome::Failed;
                }
                continue;
            }
            let y = st.binv.tr_mul(&ones);
            return DenseOutcome::Optimal {
                z: y.dot(t),
                x: y,
                basis: st.basis,
                iterations,
            };
        };
        let d = st.binv * st.column(q);
        let Some(r) = st.ratio(&d, bland) else {
            // The dual objective is bounded below by 0, so this is numerical trouble.
            return DenseOutcome::Failed;
        };
        let theta = st.xb[r].max(0.0) / d[r];
        degenerate_run = if theta <= tolerance::SIMPLEX_DEGENERATE_STEP {
            degenerate_run + 1
        } else {
            0
        };
        st.pivot(r, q, &d);
        iterations += 1;
        since_refactor += 1;
        if since_refactor >= REFACTOR_EVERY {
            since_refactor = 0;
            if !st.refactor() {
                return DenseOutcome::RankDeficient;
            }
        }
    }
}
