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
use super::wrench::Columns;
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
        /// Columns with a_jᵀx = 1 (within [`tolerance::FACET`]): the vertices of
        /// Liu's facet F.
        on_facet: usize,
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
    /// The points w_j, coordinate by coordinate; the LP's columns are a_j = w_j − shift.
    cols: &'a Columns,
    shift: Vector6<f64>,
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
            self.cols.get(j) - self.shift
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
        let cols: [Vector6<f64>; 6] = std::array::from_fn(|k| self.column(self.basis[k]));
        let b = Matrix6::from_columns(&cols);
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
        // Reduced cost of a_j = w_j − shift: c − yᵀa_j = (c + yᵀshift) − yᵀw_j.
        let c = if phase_two { 1.0 } else { 0.0 } + y.dot(&self.shift);
        let n = self.cols.len();
        if bland {
            // Bland's rule: the lowest-index improving column.
            return (0..n).find(|&j| {
                c - y.dot(&self.cols.get(j)) < -tolerance::SIMPLEX_OPTIMALITY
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
            let end = start + len;
            let mut best = -tolerance::SIMPLEX_OPTIMALITY;
            let mut entering = None;
            // The block as at most two contiguous runs (it may wrap past column n − 1).
            self.scan(c, y, start..end.min(n), &mut best, &mut entering);
            if end > n {
                self.scan(c, y, 0..end - n, &mut best, &mut entering);
            }
            scanned += len;
            self.cursor = end % n;
            if entering.is_some() {
                return entering;
            }
        }
        None
    }

    /// Prices the contiguous run `range` (at most [`PRICING_BLOCK`] long) of real
    /// columns: the reduced cost c − yᵀw_j of each, keeping the most negative one below
    /// `best` that is not basic. The reduced costs of the run (at most
    /// `PRICING_BLOCK` columns) go into a stack buffer, with a running minimum in two
    /// lanes (straight-line arithmetic over the six coordinate arrays, which
    /// vectorises); a second look at the buffer only finds the minimum's position.
    #[inline(always)]
    fn scan(
        &self,
        c: f64,
        y: &Vector6<f64>,
        range: std::ops::Range<usize>,
        best: &mut f64,
        entering: &mut Option<usize>,
    ) {
        let (y0, y1, y2, y3, y4, y5) = (y[0], y[1], y[2], y[3], y[4], y[5]);
        let first = range.start;
        let len = range.len().min(PRICING_BLOCK);
        let range = first..first + len;
        let [w0, w1, w2, w3, w4, w5] = self.cols.coords();
        let (Some(w0), Some(w1), Some(w2)) = (
            w0.get(range.clone()),
            w1.get(range.clone()),
            w2.get(range.clone()),
        ) else {
            return;
        };
        let (Some(w3), Some(w4), Some(w5)) =
            (w3.get(range.clone()), w4.get(range.clone()), w5.get(range))
        else {
            return;
        };
        let mut reduced = [0.0f64; PRICING_BLOCK];
        let reduced = &mut reduced[..len];
        let cost = |j: usize| {
            c - ((y0 * w0[j] + y1 * w1[j]) + (y2 * w2[j] + y3 * w3[j]) + (y4 * w4[j] + y5 * w5[j]))
        };
        // Two columns per step with a running minimum in each lane (`r < m ? r : m`
        // is one `minpd`), so the block's minimum comes with no second pass.
        let mut m = [f64::INFINITY; 2];
        for q in 0..len / 2 {
            let j = 2 * q;
            let (r0, r1) = (cost(j), cost(j + 1));
            reduced[j] = r0;
            reduced[j + 1] = r1;
            m[0] = if r0 < m[0] { r0 } else { m[0] };
            m[1] = if r1 < m[1] { r1 } else { m[1] };
        }
        if len % 2 == 1 {
            let r = cost(len - 1);
            reduced[len - 1] = r;
            m[0] = if r < m[0] { r } else { m[0] };
        }
        let min = if m[1] < m[0] { m[1] } else { m[0] };
        // (A NaN reduced cost never enters.)
        if min.is_nan() || min >= *best {
            return;
        }
        // The first column attaining the minimum; if it is basic (a basic column's
        // reduced cost is zero up to rounding), the full scan that skips basic columns.
        if let Some(k) = reduced.iter().position(|&r| r == min) {
            if !self.basis.contains(&(first + k)) {
                *best = min;
                *entering = Some(first + k);
                return;
            }
        }
        for (k, &r) in reduced.iter().enumerate() {
            if r < *best {
                let j = first + k;
                if !self.basis.contains(&j) {
                    *best = r;
                    *entering = Some(j);
                }
            }
        }
    }

    /// The real columns with |1 − yᵀa_j| < [`tolerance::FACET`]: the wrenches on
    /// Liu's facet hyperplane at the optimum.
    fn count_on_facet(&self, y: &Vector6<f64>) -> usize {
        let c = 1.0 + y.dot(&self.shift);
        let (y0, y1, y2, y3, y4, y5) = (y[0], y[1], y[2], y[3], y[4], y[5]);
        let [w0, w1, w2, w3, w4, w5] = self.cols.coords();
        let n = self.cols.len();
        let (w0, w1, w2, w3, w4, w5) = (&w0[..n], &w1[..n], &w2[..n], &w3[..n], &w4[..n], &w5[..n]);
        let mut count = 0usize;
        for j in 0..n {
            let r = c
                - ((y0 * w0[j] + y1 * w1[j])
                    + (y2 * w2[j] + y3 * w3[j])
                    + (y4 * w4[j] + y5 * w5[j]));
            count += usize::from(r.abs() < tolerance::FACET);
        }
        count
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

/// The two phases of the simplex: phase 1 minimises the sum of the artificial
/// variables (cost 0 on real columns), phase 2 minimises 1ᵀλ (cost 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    One,
    Two,
}

/// Iteration bookkeeping shared by both phases.
struct Counters {
    iterations: usize,
    max_iterations: usize,
    feasibility: f64,
}

impl State<'_> {
    /// The simplex multipliers y = B⁻ᵀ c_B of the phase's cost, or `None` in phase 1
    /// when no artificial is basic any more (the phase is over).
    fn multipliers(&self, phase: Phase) -> Option<Vector6<f64>> {
        match phase {
            Phase::One => {
                let mut cb = Vector6::zeros();
                for k in 0..6 {
                    if self.is_artificial(self.basis[k]) {
                        cb[k] = 1.0;
                    }
                }
                (cb != Vector6::zeros()).then(|| self.binv.tr_mul(&cb))
            }
            Phase::Two => Some(self.binv.tr_mul(&Vector6::repeat(1.0))),
        }
    }

    /// Pivots until the phase's pricing finds no improving column. Phase 2 accepts
    /// an optimum only after refactorising B⁻¹ from the basis columns and finding the
    /// refreshed x_B feasible (the reduced costs just priced differ from the
    /// refreshed ones by rounding only); otherwise it keeps pivoting, a few times.
    fn run_phase(&mut self, phase: Phase, count: &mut Counters) -> Result<(), DenseOutcome> {
        let mut degenerate_run = 0;
        let mut since_refactor = 0;
        let mut checks = 0;
        loop {
            if count.iterations > count.max_iterations {
                return Err(DenseOutcome::Failed);
            }
            let Some(y) = self.multipliers(phase) else {
                return Ok(());
            };
            let bland = degenerate_run > DEGENERATE_RUN_FOR_BLAND;
            let Some(q) = self.price(&y, phase == Phase::Two, bland) else {
                if phase == Phase::One {
                    return Ok(());
                }
                if since_refactor != 0 {
                    since_refactor = 0;
                    if !self.refactor() {
                        return Err(DenseOutcome::RankDeficient);
                    }
                }
                if self.xb.min() < -count.feasibility {
                    checks += 1;
                    if checks > 3 {
                        return Err(DenseOutcome::Failed);
                    }
                    continue;
                }
                return Ok(());
            };
            let d = self.binv * self.column(q);
            // Phase 2's objective is bounded below by 0, and phase 1's by 0 too: an
            // unbounded ratio test is numerical trouble in either.
            let Some(r) = self.ratio(&d, bland) else {
                return Err(DenseOutcome::Failed);
            };
            let theta = self.xb[r].max(0.0) / d[r];
            degenerate_run = if theta <= tolerance::SIMPLEX_DEGENERATE_STEP {
                degenerate_run + 1
            } else {
                0
            };
            self.pivot(r, q, &d);
            count.iterations += 1;
            since_refactor += 1;
            if since_refactor >= REFACTOR_EVERY {
                since_refactor = 0;
                if !self.refactor() {
                    return Err(DenseOutcome::RankDeficient);
                }
            }
        }
    }

    /// After phase 1: pivots the remaining (zero-level) artificials out of the
    /// basis, each against the real column with the largest |row_r(B⁻¹) a_j|.
    fn drive_out_artificials(&mut self, count: &mut Counters) -> Result<(), DenseOutcome> {
        for r in 0..6 {
            if !self.is_artificial(self.basis[r]) {
                continue;
            }
            let row = self.binv.row(r).transpose();
            let offset = row.dot(&self.shift);
            let mut best = (tolerance::SIMPLEX_PIVOT, None);
            for (j, w) in self.cols.iter().enumerate() {
                let v = (row.dot(&w) - offset).abs();
                if v > best.0 && !self.basis.contains(&j) {
                    best = (v, Some(j));
                }
            }
            let Some(q) = best.1 else {
                return Err(DenseOutcome::RankDeficient);
            };
            let d = self.binv * self.column(q);
            self.pivot(r, q, &d);
            count.iterations += 1;
        }
        if self.refactor() {
            Ok(())
        } else {
            Err(DenseOutcome::RankDeficient)
        }
    }
}

/// Solves LP (2), maximise tᵀx subject to a_jᵀx ≤ 1 for every column a_j, through
/// its dual by the dense two-phase simplex described in the module docs.
///
/// One-shot: copies the columns into a [`Columns`] first (the only allocation; the
/// solver itself works on a 6 × 6 basis inverse and three 6-vectors).
pub fn solve_ray_lp(cols: &[Vector6<f64>], t: &Vector6<f64>) -> DenseOutcome {
    let scale = cols.iter().map(|a| a.amax()).fold(0.0, f64::max);
    solve_ray_lp_shifted(&Columns::from_vectors(cols), &Vector6::zeros(), t, scale)
}

/// [`solve_ray_lp`] for the columns a_j = w_j − shift, without forming them (the
/// ray-shooting test passes the wrenches and P). `scale` bounds max_j ‖a_j‖_∞ from
/// above (it sets the feasibility tolerance); the outcome's `on_facet` counts the
/// a_j with a_jᵀx = 1 (within [`tolerance::FACET`]), the vertices of Liu's facet.
pub fn solve_ray_lp_shifted(
    points: &Columns,
    shift: &Vector6<f64>,
    t: &Vector6<f64>,
    scale: f64,
) -> DenseOutcome {
    let n = points.len();
    let mut sign = [1.0; 6];
    for k in 0..6 {
        if t[k] < 0.0 {
            sign[k] = -1.0;
        }
    }
    let mut st = State {
        cols: points,
        shift: *shift,
        cursor: 0,
        sign,
        basis: [n, n + 1, n + 2, n + 3, n + 4, n + 5],
        binv: Matrix6::from_diagonal(&Vector6::from_column_slice(&sign)),
        xb: t.abs(),
        t: *t,
    };
    let scale = scale.max(t.amax()).max(f64::MIN_POSITIVE);
    let mut count = Counters {
        iterations: 0,
        max_iterations: 10_000 + 20 * n,
        feasibility: tolerance::SIMPLEX_FEASIBILITY * t.amax().max(1.0) / scale.min(1.0),
    };
    if let Err(outcome) = st.run_phase(Phase::One, &mut count) {
        return outcome;
    }
    let residual: f64 = (0..6)
        .filter(|&k| st.is_artificial(st.basis[k]))
        .map(|k| st.xb[k].max(0.0))
        .sum();
    if residual > count.feasibility {
        return DenseOutcome::Unbounded {
            iterations: count.iterations,
        };
    }
    if let Err(outcome) = st
        .drive_out_artificials(&mut count)
        .and_then(|()| st.run_phase(Phase::Two, &mut count))
    {
        return outcome;
    }
    let y = st.binv.tr_mul(&Vector6::repeat(1.0));
    DenseOutcome::Optimal {
        z: y.dot(t),
        x: y,
        basis: st.basis,
        iterations: count.iterations,
        on_facet: st.count_on_facet(&y),
    }
}
