//! Numerical inverse kinematics (thesis 5.3): Newton–Raphson iteration (5.55)–(5.59)
//! with the singularity-robust inverse (5.60), after Khosla, Neuman and Prinz.
//!
//! Targets are the origin of an end link (the thesis' case: `J^e`, 3 × n, (5.71)) or
//! its full pose (`J^E`, 6 × n, (5.69), orientation error as a rotation vector in the
//! base frame). Each iteration solves `dq = Jᵀ (J Jᵀ + λI)⁻¹ dx`.
//!
//! **Erratum (5.60).** The thesis prints `J* = Jᵀ (JᵀJ + λI)⁻¹`; for a non-square
//! `J` (m × n, m ≠ n: the 3 × n end-link Jacobian of a redundant arm) the factors
//! do not fit (`Jᵀ` is n × m, `(JᵀJ + λI)⁻¹` n × n). The singularity-robust inverse of
//! Nakamura and Hanafusa that (5.60) means is `J* = Jᵀ (J Jᵀ + λI)⁻¹ = (JᵀJ + λI)⁻¹ Jᵀ`
//! (the two are equal for every shape); it is solved with whichever of `J Jᵀ`
//! (m × m) and `JᵀJ` (n × n) is smaller.
//!
//! λ follows the distance from singularity: `λ = μ λ_max (1 − w/w₀)²` when the
//! manipulability `w = sqrt(det(J_W J_Wᵀ))` (for `n ≥ m`; `sqrt(det(J_WᵀJ_W))`
//! otherwise: the product of the singular values of the weighted Jacobian
//! `J_W = W J`, see below, read off the `L D Lᵀ` factor) is below
//! `w₀`, else 0; `μ` starts at 1 and is divided by 10 after every step that helps
//! (so that a singular solution is still reached quadratically), reset after one
//! that does not. A Levenberg–Marquardt safeguard keeps the iteration robust far from
//! the target: a damping term, relative to the scale of `J_W J_Wᵀ`, is added to λ and
//! follows the gain ratio of each step (actual over predicted decrease of the
//! squared residual, Nielsen's rule): a step that does not lower the residual below
//! the largest of the last few accepted ones (a non-monotone test, which lets the
//! iteration cross the curved valleys of the residual) is refused and the damping
//! raised, a good step lowers it (at most ×3 per step, so
//! that the last iterations are nearly undamped Newton steps with quadratic
//! convergence); refusals reuse `J`, so each iteration costs one forward kinematics.
//! For a full-pose target the orientation rows are weighted against the position
//! rows (rad against length units, [`tolerance::IK_ORIENTATION_WEIGHT`]) in the step
//! and in that test; the stopping test (5.3) is on the unweighted residual. A start
//! is given up for the next one when its linear model predicts almost no decrease
//! (a local minimum of the residual). Starts: the given posture, then seeded
//! random postures uniform in the joint ranges (ChaCha8, reproducible; TRAC-IK's
//! restarts). Rotation angles of the answer are wrapped into (−π, π]. The answer
//! reports convergence and the best residual found; it never panics.
//!
//! **On the orientation error.** The Newton model uses the angular rows `ω` of `J^E`
//! for the change of the rotation-vector error `φ = log(R_d R_kᵀ)`, whose exact
//! derivative is `−J_r(φ)⁻¹ ω` (the right Jacobian of SO(3)). The undamped step is
//! the same either way: `J_r(φ)⁻¹ J_ω dq = φ` iff `J_ω dq = J_r(φ) φ = φ`, since
//! `J_r(φ)` fixes `φ`, so both linear models have the same solutions (and the same
//! minimum-norm one); the correction is not applied.
//!
//! Robots with several end links (a multifinger hand, 5.3) are solved with
//! [`solve_ik_many`] by the same scheme (one `newton` over a `Linearisation`):
//! the targets' errors and Jacobians stacked, block-diagonal when the fingers share
//! no joint, formed and factored (`L Lᵀ`) block by block by faer instead of in the
//! fixed 6 × 6 arrays of one end link.

use crate::error::KinematicsError;
use crate::jacobian::end_link_column;
use crate::ldl::{add_outer, Ldl6};
use crate::model::{end_link_kinematics_unchecked, forward_kinematics, Data, Model};
use crate::sample;
use crate::se3::{rotation_log, Pose};
use crate::tolerance;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt;
use faer::linalg::matmul::matmul;
use faer::{Accum, Conj, Mat, MatMut, MatRef, Par};
use nalgebra::{Vector3, Vector6};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// What the end link should reach.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IkTarget {
    /// The origin of the end link's frame, in the base frame (the thesis' case, 5.3).
    Position(Vector3<f64>),
    /// The whole pose of the end link's frame in the base frame.
    Pose(Pose),
}

impl IkTarget {
    fn rows(&self) -> usize {
        match self {
            IkTarget::Position(_) => 3,
            IkTarget::Pose(_) => 6,
        }
    }

    pub(crate) fn check(&self) -> Result<(), KinematicsError> {
        let values: Vec<f64> = match self {
            IkTarget::Position(p) => p.iter().copied().collect(),
            IkTarget::Pose(g) => g
                .translation
                .vector
                .iter()
                .chain(g.rotation.matrix().iter())
                .copied()
                .collect(),
        };
        match values.iter().position(|x| !x.is_finite()) {
            Some(i) => Err(KinematicsError::NotFinite {
                what: "target coordinate",
                index: i + 1,
                value: values[i],
            }),
            None => Ok(()),
        }
    }

    /// The error `x_d − x_k` (5.58) of pose `g`: position difference, then (for a
    /// pose) the rotation vector of `R_d R_kᵀ`.
    fn error(&self, g: &Pose) -> Vector6<f64> {
        match self {
            IkTarget::Position(p) => {
                let e = p - g.translation.vector;
                Vector6::new(e.x, e.y, e.z, 0.0, 0.0, 0.0)
            }
            IkTarget::Pose(t) => {
                let e = t.translation.vector - g.translation.vector;
                let w = rotation_log(&(t.rotation * g.rotation.inverse()));
                Vector6::new(e.x, e.y, e.z, w.x, w.y, w.z)
            }
        }
    }
}

/// A forward model the NIK (5.3) iterates on: an AIM's [`Model`] (thesis 5.1) or an
/// assembly of real modules ([`crate::assembly::AssemblyModel`]). Its forward
/// kinematics fills a [`Data`]: the pose of every frame (a link of an AIM, a node of an
/// assembly) and, per joint variable, its twist in the base (world) frame (5.25), from
/// which the end-link Jacobian (5.69) of any frame is read. One Newton scheme serves
/// both.
pub trait IkModel {
    /// The number of joint variables.
    fn dof(&self) -> usize;
    /// The number of frames [`IkModel::forward_into`] places (`Data::poses`).
    fn frame_count(&self) -> usize;
    /// The joint variables that move frame `frame`, increasing.
    fn support(&self, frame: usize) -> &[usize];
    /// Forward kinematics at `q` into `data`'s poses and twists; false when `q` is
    /// not `dof` finite values.
    fn forward_into(&self, data: &mut Data, q: &[f64]) -> bool;
    /// The box the random starts are drawn from, per variable.
    fn start_ranges(&self) -> Vec<(f64, f64)>;
    /// Moves `q` into the joints' position limits (the nearest point of the box);
    /// whether any value moved. A model without limits leaves `q` alone.
    fn project(&self, _q: &mut [f64]) -> bool {
        false
    }
    /// Wraps the values of rotations into (−π, π] where that keeps them within
    /// their limits.
    fn wrap(&self, q: &mut [f64]);
}

impl IkModel for Model {
    fn dof(&self) -> usize {
        Model::dof(self)
    }
    fn frame_count(&self) -> usize {
        self.link_count()
    }
    fn support(&self, frame: usize) -> &[usize] {
        Model::support(self, frame)
    }
    fn forward_into(&self, data: &mut Data, q: &[f64]) -> bool {
        forward_kinematics(self, data, q).is_ok()
    }
    fn start_ranges(&self) -> Vec<(f64, f64)> {
        self.variable_ranges()
    }
    fn project(&self, q: &mut [f64]) -> bool {
        self.has_limits() && crate::model::clamp_into(q, self.position_limits().iter().copied())
    }
    fn wrap(&self, q: &mut [f64]) {
        wrap_rotations(self, q);
    }
}

/// Iteration cap, tolerance, restarts and damping of the NIK scheme (5.3); defaults
/// from [`crate::tolerance`].
#[derive(Clone, Debug, PartialEq)]
pub struct IkOptions {
    /// Iterations per start (5.58)–(5.59).
    pub max_iterations: usize,
    /// Converged when the residual norm `|x_d − x_k|` is below this.
    pub tolerance: f64,
    /// Random restarts after the first start.
    pub restarts: usize,
    /// Seed of the restarts' random postures.
    pub seed: u64,
    /// λ at a singularity (5.60).
    pub lambda_max: f64,
    /// Manipulability below which damping is used (5.60).
    pub manipulability_threshold: f64,
    /// Longest joint step of one iteration.
    pub max_step: f64,
    /// Give a start up when its residual has not halved over this many iterations
    /// (a local minimum or a crawl; the next seeded restart is cheaper). 0: never.
    pub stall_window: usize,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            max_iterations: tolerance::IK_MAX_ITERATIONS,
            tolerance: tolerance::IK_TOLERANCE,
            restarts: tolerance::IK_RESTARTS,
            seed: 0,
            lambda_max: tolerance::IK_LAMBDA_MAX,
            manipulability_threshold: tolerance::IK_MANIPULABILITY_THRESHOLD,
            max_step: tolerance::IK_MAX_STEP,
            stall_window: tolerance::IK_STALL_WINDOW,
        }
    }
}

/// The NIK's starting postures (5.3): the given one (or the zero posture), then
/// seeded random postures drawn uniformly from [`IkModel::start_ranges`]
/// ([`Model::variable_ranges`] for an AIM), each
/// coordinate in turn from one ChaCha8 stream seeded with `seed`. [`solve_ik`] and
/// [`solve_ik_many`] run through these; a caller that solves from each start on its
/// own (`restarts: 0` with the start as `initial`) sees the same postures.
///
/// The sampling ranges and the generator are made at the first random start, so a
/// single start costs nothing.
#[derive(Clone, Debug)]
pub struct Starts<'m, 'q, M: IkModel + ?Sized = Model> {
    model: &'m M,
    seed: u64,
    first: Option<Option<&'q [f64]>>,
    random: Option<(Vec<(f64, f64)>, ChaCha8Rng)>,
}

impl<'m, 'q, M: IkModel + ?Sized> Starts<'m, 'q, M> {
    /// The starts of `model`: `first` (the zero posture when `None`), then random
    /// postures from the stream seeded with `seed`.
    pub fn new(model: &'m M, first: Option<&'q [f64]>, seed: u64) -> Self {
        Starts {
            model,
            seed,
            first: Some(first),
            random: None,
        }
    }

    /// Writes the next start into `q` (of length `model.dof()`).
    pub fn next_into(&mut self, q: &mut [f64]) {
        match self.first.take() {
            Some(Some(f)) => q.copy_from_slice(f),
            Some(None) => q.fill(0.0),
            None => {
                let (ranges, rng) = self.random.get_or_insert_with(|| {
                    (
                        self.model.start_ranges(),
                        ChaCha8Rng::seed_from_u64(self.seed),
                    )
                });
                for (c, &(lo, hi)) in ranges.iter().enumerate() {
                    q[c] = sample::closed(rng, lo, hi);
                }
            }
        }
    }
}

impl<M: IkModel + ?Sized> Iterator for Starts<'_, '_, M> {
    type Item = Vec<f64>;
    fn next(&mut self) -> Option<Vec<f64>> {
        let mut q = vec![0.0; self.model.dof()];
        self.next_into(&mut q);
        Some(q)
    }
}

/// The answer of the NIK: the best joint values found, whether they meet the
/// tolerance, the residual `|x_d − x_k|` there, and the work done.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct IkSolution {
    /// Joint values, AIM column order.
    pub angles: Vec<f64>,
    /// Whether `residual < tolerance`.
    pub converged: bool,
    /// Residual norm at `angles`.
    pub residual: f64,
    /// Newton–Raphson iterations over all starts.
    pub iterations: usize,
    /// Starts used (1 = the initial posture sufficed).
    pub starts: usize,
}

/// The normal matrix of one Jacobian for (5.60) and what is read off it once per
/// Jacobian: `A = J_W J_Wᵀ` (`k = m` rows of the weighted Jacobian `J_W = W J`) when
/// the support has at least `m` joints, else `A = J_Wᵀ J_W` (`k = n`); its lower
/// triangle (`a[i][j]`, `j ≤ i < k`), its mean diagonal, the manipulability
/// `w = sqrt(det A)` (the product of the `k` singular values of `J_W`,
/// `det A = Π D_jj` from its `L D Lᵀ` factor) and that factor (unusable at a
/// singularity, where the factorisation fails).
struct Normal {
    a: [[f64; 6]; 6],
    k: usize,
    scale: f64,
    w: f64,
    plain: Ldl6,
    /// Whether `plain` holds the factor of `A` (false at a singularity).
    plain_ok: bool,
}

impl Normal {
    /// No matrix yet.
    const EMPTY: Normal = Normal {
        a: [[0.0; 6]; 6],
        k: 0,
        scale: 1.0,
        w: 0.0,
        plain: Ldl6::EMPTY,
        plain_ok: false,
    };

    /// Writes the end-link Jacobian `J^E` (5.69) of `end` into the support columns of
    /// `data.jacobian` (from the twists of the last forward kinematics; the other
    /// columns are left as they are) and forms the normal matrix of `W J^E`.
    fn refresh(
        &mut self,
        data: &mut Data,
        end: usize,
        sup: &[usize],
        m: usize,
        weights: &Vector6<f64>,
    ) {
        let p = data.poses[end].translation.vector;
        let a = &mut self.a;
        *a = [[0.0; 6]; 6];
        let k = if sup.len() >= m {
            for &c in sup {
                let cw = end_link_column(data, c, &p).component_mul(weights);
                if m == 3 {
                    add_outer::<3>(a, &cw);
                } else {
                    add_outer::<6>(a, &cw);
                }
            }
            m
        } else {
            let n = sup.len();
            let mut cols = [Vector6::<f64>::zeros(); 6];
            for (x, &c) in sup.iter().enumerate() {
                cols[x] = end_link_column(data, c, &p).component_mul(weights);
            }
            for x in 0..n {
                for y in 0..=x {
                    a[x][y] = cols[x].dot(&cols[y]);
                }
            }
            n
        };
        self.k = k;
        self.scale = ((0..k).map(|i| a[i][i]).sum::<f64>() / k.max(1) as f64).max(1e-12);
        self.plain_ok = self.plain.factor(a, k, 0.0);
        self.w = if self.plain_ok {
            self.plain.sqrt_det()
        } else {
            0.0
        };
    }
}

/// A normal matrix `A` of (5.60) that solves `(A + λI) y = b`: [`Normal`] for one
/// end link, [`StackedNormal`] for several.
trait NormalMatrix {
    /// The vectors it solves for.
    type Vector;
    /// The manipulability `w = sqrt(det A)` (0 at a singularity).
    fn manipulability(&self) -> f64;
    /// `y` with `A y = b` from the factor of `A` read for the manipulability; false
    /// when there is none (a singularity) or `y` is not finite.
    fn solve_plain(&mut self, b: &Self::Vector, y: &mut Self::Vector) -> bool;
    /// `y` with `(A + λI) y = b`; false when the factorisation fails or `y` is not
    /// finite.
    fn solve_damped(&mut self, lambda: f64, b: &Self::Vector, y: &mut Self::Vector) -> bool;
}

impl NormalMatrix for Normal {
    type Vector = Vector6<f64>;
    fn manipulability(&self) -> f64 {
        self.w
    }
    fn solve_plain(&mut self, b: &Vector6<f64>, y: &mut Vector6<f64>) -> bool {
        if !self.plain_ok {
            return false;
        }
        *y = self.plain.solve(b);
        y.iter().all(|x| x.is_finite())
    }
    fn solve_damped(&mut self, lambda: f64, b: &Vector6<f64>, y: &mut Vector6<f64>) -> bool {
        let mut damped = Ldl6::EMPTY;
        if !damped.factor(&self.a, self.k, lambda) {
            return false;
        }
        *y = damped.solve(b);
        y.iter().all(|x| x.is_finite())
    }
}

/// Eq. (5.60) with λ from the manipulability: solves `(A + λI) y = b` for the
/// normal matrix `A` (`J_W J_Wᵀ` or `J_WᵀJ_W`, see [`Normal`]) into `y`, with
/// `λ = μ λ_max (1 − w/w₀)²` below the threshold `w₀` (else 0), plus the
/// Levenberg–Marquardt damping `extra`. The undamped case reuses the factor of `A`
/// the manipulability was read from; a failed factorisation raises λ ×10 (at most
/// four times). False when every try failed.
fn damped_solve<N: NormalMatrix>(
    normal: &mut N,
    b: &N::Vector,
    y: &mut N::Vector,
    (mu, extra): (f64, f64),
    options: &IkOptions,
) -> bool {
    let w0 = options.manipulability_threshold;
    let w = normal.manipulability();
    let mut lambda = extra
        + if w < w0 {
            options.lambda_max * (1.0 - w / w0).powi(2) * mu
        } else {
            0.0
        };
    if lambda == 0.0 {
        if normal.solve_plain(b, y) {
            return true;
        }
        lambda = options.lambda_max;
    }
    for _ in 0..4 {
        if normal.solve_damped(lambda, b, y) {
            return true;
        }
        lambda *= 10.0;
    }
    false
}

/// What the Newton scheme of [`newton`] iterates on: the error of one end link's
/// target ([`OneEnd`]) or the stacked errors of several ([`Stacked`]), their
/// weighted Jacobian and its normal matrix. One scheme, two sizes of linear algebra.
trait Linearisation<M: IkModel + ?Sized> {
    /// The error (5.58) at `data.q` (at `data.q_trial` when `trial`) after the
    /// forward kinematics there: `(|e|, |W e|²)`, the weighted error kept as the
    /// current one (or as the trial's); `None` when the joint values are not finite.
    fn evaluate(&mut self, model: &M, data: &mut Data, trial: bool) -> Option<(f64, f64)>;
    /// Makes the trial's weighted error the current one (its step was taken).
    fn accept_trial(&mut self);
    /// The weighted Jacobian and its normal matrix at the current iterate, from the
    /// forward kinematics in `data`; `first` on a new start.
    fn linearise(&mut self, data: &mut Data, first: bool);
    /// The mean diagonal of the normal matrix (the scale of the damping).
    fn scale(&self) -> f64;
    /// The step (5.60) for the current weighted error into `data.step` (zero
    /// outside the support); its squared norm, `None` when (5.60) cannot be solved.
    fn step(&mut self, data: &mut Data, damping: (f64, f64), options: &IkOptions) -> Option<f64>;
    /// `F − |W e − W J (s·dq)|²` for the step in `data.step` scaled by `s`: the
    /// decrease of `F = |W e|²` the linear model predicts.
    fn predicted(&mut self, data: &Data, s: f64, f: f64) -> f64;
    /// Holds the variables marked in `held` (joints at a position limit that the
    /// step pushes out of it): their Jacobian columns are zeroed until the next
    /// [`Linearisation::linearise`], so that the next [`Linearisation::step`] moves
    /// the other joints only. False when this linearisation cannot hold joints.
    fn hold(&mut self, _data: &mut Data, _held: &[bool]) -> bool {
        false
    }
}

/// The NIK of one end link: its target, the rows' weights, the support and the
/// normal matrix of [`Normal`].
struct OneEnd<'a> {
    end: usize,
    target: &'a IkTarget,
    sup: &'a [usize],
    /// While `holding`: the support's variables not held at a limit
    /// ([`Linearisation::hold`]); the whole support is used again after the next
    /// [`Linearisation::linearise`]. Allocated at the first hold only.
    active: Vec<usize>,
    holding: bool,
    m: usize,
    weights: Vector6<f64>,
    normal: Normal,
    ew: Vector6<f64>,
    ew_trial: Vector6<f64>,
}

impl<'a> OneEnd<'a> {
    fn new(model: &'a Model, end: usize, target: &'a IkTarget) -> Self {
        // W: the rows of the target (the orientation rows of a position target are
        // not part of its Jacobian, (5.71)).
        let wr = match target {
            IkTarget::Position(_) => 0.0,
            IkTarget::Pose(_) => tolerance::IK_ORIENTATION_WEIGHT,
        };
        OneEnd {
            end,
            target,
            sup: model.support(end),
            active: Vec::new(),
            holding: false,
            m: target.rows(),
            weights: Vector6::new(1.0, 1.0, 1.0, wr, wr, wr),
            normal: Normal::EMPTY,
            ew: Vector6::zeros(),
            ew_trial: Vector6::zeros(),
        }
    }
}

impl Linearisation<Model> for OneEnd<'_> {
    fn evaluate(&mut self, model: &Model, data: &mut Data, trial: bool) -> Option<(f64, f64)> {
        let e = error_at(model, data, trial, self.end, self.target)?;
        let r = e.norm();
        let ew = e.component_mul(&self.weights);
        let f = ew.norm_squared();
        if trial {
            self.ew_trial = ew;
        } else {
            self.ew = ew;
        }
        Some((r, f))
    }

    fn accept_trial(&mut self) {
        self.ew = self.ew_trial;
    }

    fn linearise(&mut self, data: &mut Data, first: bool) {
        if first {
            data.jacobian.fill(0.0);
        }
        self.holding = false;
        self.normal
            .refresh(data, self.end, self.sup, self.m, &self.weights);
    }

    fn hold(&mut self, data: &mut Data, held: &[bool]) -> bool {
        if !self.holding {
            self.active.clear();
            self.active.extend_from_slice(self.sup);
            self.holding = true;
        }
        self.active.retain(|&c| !held[c]);
        for (c, _) in held.iter().enumerate().filter(|(_, &h)| h) {
            data.jacobian.column_mut(c).fill(0.0);
        }
        self.normal
            .refresh(data, self.end, &self.active, self.m, &self.weights);
        true
    }

    fn scale(&self) -> f64 {
        self.normal.scale
    }

    fn step(&mut self, data: &mut Data, damping: (f64, f64), options: &IkOptions) -> Option<f64> {
        let cols: &[usize] = if self.holding { &self.active } else { self.sup };
        let mut norm2 = 0.0;
        data.step.fill(0.0);
        let j = &data.jacobian;
        if self.normal.k == self.m {
            // (5.60) with the m × m matrix: dq = J_Wᵀ (J_W J_Wᵀ + λI)⁻¹ W e.
            let mut y = Vector6::zeros();
            if !damped_solve(&mut self.normal, &self.ew, &mut y, damping, options) {
                return None;
            }
            // Rows m.. of y are 0 (zero error rows of a position target).
            let wy = y.component_mul(&self.weights);
            for &c in cols {
                let s = j.fixed_view::<6, 1>(0, c).dot(&wy);
                data.step[c] = s;
                norm2 += s * s;
            }
        } else {
            // Fewer joints than task rows: the same operator in joint space,
            // dq = (J_WᵀJ_W + λI)⁻¹ J_Wᵀ W e, with the n × n matrix (n < m ≤ 6).
            let mut g = Vector6::zeros();
            let wew = self.ew.component_mul(&self.weights);
            for (x, &c) in cols.iter().enumerate() {
                g[x] = j.fixed_view::<6, 1>(0, c).dot(&wew);
            }
            let mut dq = Vector6::zeros();
            if !damped_solve(&mut self.normal, &g, &mut dq, damping, options) {
                return None;
            }
            for (x, &c) in cols.iter().enumerate() {
                data.step[c] = dq[x];
                norm2 += dq[x] * dq[x];
            }
        }
        Some(norm2)
    }

    fn predicted(&mut self, data: &Data, s: f64, f: f64) -> f64 {
        let cols: &[usize] = if self.holding { &self.active } else { self.sup };
        let j = &data.jacobian;
        let mut jdq = Vector6::zeros();
        for &c in cols {
            jdq += j.fixed_view::<6, 1>(0, c) * (s * data.step[c]);
        }
        // Rows the target does not have are 0 in both (their weights are 0).
        let rest = self.ew - jdq.component_mul(&self.weights);
        f - rest.norm_squared()
    }
}

/// One diagonal block of the stacked system: the targets that share joints (a
/// finger, a leg), rows `r0..r0 + r` and columns `c0..c0 + u` of `J_W` after the
/// targets and columns are ordered by block. Its normal matrix is `J_b J_bᵀ`
/// (`k = r`) when `u ≥ r`, else `J_bᵀ J_b` (`k = u`), as [`Normal`] chooses for one.
struct Block {
    r0: usize,
    r: usize,
    c0: usize,
    u: usize,
    k: usize,
    /// Its normal matrix `A_b`.
    a: Mat<f64>,
    /// The Cholesky factor of `A_b` (for the undamped solve and the manipulability).
    plain: Mat<f64>,
    /// The Cholesky factor of `A_b + λI`.
    damped: Mat<f64>,
}

/// The normal matrix of the stacked weighted Jacobian `J_W` of several end links,
/// block diagonal over the [`Block`]s (one block when every target shares a joint
/// with another), each block formed and factored (`L Lᵀ`) by faer in buffers made
/// once: `det A = Π det A_b`, so the manipulability is the product of the blocks'.
/// Vectors hold the blocks' `k` entries one block after another.
struct StackedNormal {
    blocks: Vec<Block>,
    scale: f64,
    w: f64,
    plain_ok: bool,
    /// faer's scratch for the factorisation.
    stack: MemBuffer,
}

impl StackedNormal {
    /// Factors `A_b + σI` of every block into `plain` (σ = 0) or `damped`; false when
    /// one is not positive definite or not finite.
    fn factor(&mut self, sigma: f64, damped: bool) -> bool {
        let stack = MemStack::new(&mut self.stack);
        for b in &mut self.blocks {
            let f = if damped { &mut b.damped } else { &mut b.plain };
            f.copy_from(&b.a);
            for i in 0..b.k {
                f[(i, i)] += sigma;
            }
            let ok = llt::factor::cholesky_in_place(
                f.as_mut(),
                Default::default(),
                Par::Seq,
                stack,
                Default::default(),
            )
            .is_ok();
            if !ok || !(0..b.k).all(|i| f[(i, i)].is_finite()) {
                return false;
            }
        }
        true
    }

    /// `y = (A + σI)⁻¹ b` block by block from the factors in `plain` or `damped`.
    fn solve(&mut self, damped: bool, b: &[f64], y: &mut [f64]) -> bool {
        let stack = MemStack::new(&mut self.stack);
        let mut o = 0;
        for blk in &self.blocks {
            let f = if damped { &blk.damped } else { &blk.plain };
            let seg = &mut y[o..o + blk.k];
            seg.copy_from_slice(&b[o..o + blk.k]);
            llt::solve::solve_in_place_with_conj(
                f.as_ref(),
                Conj::No,
                MatMut::from_column_major_slice_mut(seg, blk.k, 1),
                Par::Seq,
                stack,
            );
            o += blk.k;
        }
        y[..o].iter().all(|x| x.is_finite())
    }
}

impl NormalMatrix for StackedNormal {
    type Vector = Vec<f64>;
    fn manipulability(&self) -> f64 {
        self.w
    }
    fn solve_plain(&mut self, b: &Vec<f64>, y: &mut Vec<f64>) -> bool {
        self.plain_ok && self.solve(false, b, y)
    }
    fn solve_damped(&mut self, lambda: f64, b: &Vec<f64>, y: &mut Vec<f64>) -> bool {
        self.factor(lambda, true) && self.solve(true, b, y)
    }
}

/// The NIK of several end links at once (a multifinger hand, 5.3): the targets'
/// errors stacked, their Jacobians stacked (the rows of a finger are zero in the
/// columns of joints it does not depend on: block diagonal when the fingers share
/// no joint, as the thesis forms the hand Jacobian, and solved block by block). Every
/// buffer is allocated once, in [`Stacked::new`].
struct Stacked<'a> {
    /// The targets in block order, with their rows' first index.
    targets: Vec<(usize, &'a IkTarget, usize)>,
    /// Per block, the indices of its targets in the caller's order.
    block_targets: Vec<Vec<usize>>,
    /// All rows.
    rows: usize,
    /// The joints any target depends on, in block order (the Jacobian's columns).
    cols: Vec<usize>,
    /// Per target (in `targets`' order), its support as positions in `cols`.
    local: Vec<Vec<usize>>,
    /// Row weights `W` (orientation rows of pose targets weighted as in [`OneEnd`]).
    weights: Vec<f64>,
    ew: Vec<f64>,
    ew_trial: Vec<f64>,
    /// `J_W`, `rows × cols.len()`.
    jw: Mat<f64>,
    normal: StackedNormal,
    /// Scratch: right-hand side and solution of (5.60) (the blocks' `k` entries),
    /// the step on `cols`, the model's `J_W dq`.
    b: Vec<f64>,
    y: Vec<f64>,
    dq: Vec<f64>,
    jdq: Vec<f64>,
}

impl<'a> Stacked<'a> {
    /// The system of `targets`, each target's rows weighted by its entry of
    /// `task_weights` (all 1 when `None`).
    fn new<M: IkModel + ?Sized>(
        model: &M,
        targets: &'a [(usize, IkTarget)],
        task_weights: Option<&[f64]>,
    ) -> Self {
        // Blocks: targets joined when their supports share a joint (union–find).
        let n = targets.len();
        let mut root: Vec<usize> = (0..n).collect();
        fn find(root: &mut [usize], mut i: usize) -> usize {
            while root[i] != i {
                root[i] = root[root[i]];
                i = root[i];
            }
            i
        }
        let mut owner: std::collections::HashMap<usize, usize> = Default::default();
        for (t, (end, _)) in targets.iter().enumerate() {
            for &c in model.support(*end) {
                if let Some(&o) = owner.get(&c) {
                    let (a, b) = (find(&mut root, o), find(&mut root, t));
                    root[a.max(b)] = a.min(b);
                } else {
                    owner.insert(c, t);
                }
            }
        }
        let group: Vec<usize> = (0..n).map(|t| find(&mut root, t)).collect();
        let mut firsts: Vec<usize> = group.clone();
        firsts.sort_unstable();
        firsts.dedup();
        // Targets, rows and columns in block order (blocks by their first target).
        let mut ordered = Vec::with_capacity(n);
        let mut weights = Vec::new();
        let mut cols: Vec<usize> = Vec::new();
        let mut blocks = Vec::new();
        let mut block_targets = Vec::new();
        let mut rows = 0;
        for &g in &firsts {
            let (r0, c0) = (rows, cols.len());
            let mut mine: Vec<usize> = Vec::new();
            block_targets.push((0..n).filter(|&t| group[t] == g).collect());
            for (t, (end, target)) in targets.iter().enumerate() {
                if group[t] != g {
                    continue;
                }
                ordered.push((*end, target, rows));
                rows += target.rows();
                let wr = match target {
                    IkTarget::Position(_) => 0.0,
                    IkTarget::Pose(_) => tolerance::IK_ORIENTATION_WEIGHT,
                };
                let wt = task_weights.map_or(1.0, |w| w[t]);
                weights.extend(
                    [1.0, 1.0, 1.0, wr, wr, wr][..target.rows()]
                        .iter()
                        .map(|x| x * wt),
                );
                mine.extend(model.support(*end));
            }
            mine.sort_unstable();
            mine.dedup();
            cols.extend(&mine);
            let (r, u) = (rows - r0, cols.len() - c0);
            let k = r.min(u);
            blocks.push(Block {
                r0,
                r,
                c0,
                u,
                k,
                a: Mat::zeros(k, k),
                plain: Mat::zeros(k, k),
                damped: Mat::zeros(k, k),
            });
        }
        let local = ordered
            .iter()
            .map(|(end, _, _)| {
                model
                    .support(*end)
                    .iter()
                    .map(|c| cols.iter().position(|x| x == c).unwrap_or(0))
                    .collect()
            })
            .collect();
        let kmax = blocks.iter().map(|b| b.k).max().unwrap_or(0);
        let ktotal = blocks.iter().map(|b| b.k).sum();
        let scratch =
            llt::factor::cholesky_in_place_scratch::<f64>(kmax, Par::Seq, Default::default())
                .or(llt::solve::solve_in_place_scratch::<f64>(kmax, 1, Par::Seq));
        let u = cols.len();
        Stacked {
            targets: ordered,
            block_targets,
            rows,
            local,
            weights,
            ew: vec![0.0; rows],
            ew_trial: vec![0.0; rows],
            jw: Mat::zeros(rows, u),
            normal: StackedNormal {
                blocks,
                scale: 1.0,
                w: 0.0,
                plain_ok: false,
                stack: MemBuffer::new(scratch),
            },
            b: vec![0.0; ktotal],
            y: vec![0.0; ktotal],
            dq: vec![0.0; u],
            jdq: vec![0.0; rows],
            cols,
        }
    }

    /// The normal matrix of (5.60) of every block, its factor and the
    /// manipulability, from `J_W`.
    fn form_normal(&mut self) {
        let n = &mut self.normal;
        let (mut diag, mut k_all) = (0.0, 0);
        for b in &mut n.blocks {
            let jb = self.jw.as_ref().submatrix(b.r0, b.c0, b.r, b.u);
            if b.k == b.r {
                matmul(
                    b.a.as_mut(),
                    Accum::Replace,
                    jb,
                    jb.transpose(),
                    1.0,
                    Par::Seq,
                );
            } else {
                matmul(
                    b.a.as_mut(),
                    Accum::Replace,
                    jb.transpose(),
                    jb,
                    1.0,
                    Par::Seq,
                );
            }
            diag += (0..b.k).map(|i| b.a[(i, i)]).sum::<f64>();
            k_all += b.k;
        }
        n.scale = (diag / k_all.max(1) as f64).max(1e-12);
        n.plain_ok = n.factor(0.0, false);
        // sqrt(det A) = Π_b Π_i L_b,ii
        n.w = if n.plain_ok {
            n.blocks
                .iter()
                .map(|b| (0..b.k).map(|i| b.plain[(i, i)]).product::<f64>())
                .product()
        } else {
            0.0
        };
    }
}

impl<M: IkModel + ?Sized> Linearisation<M> for Stacked<'_> {
    fn evaluate(&mut self, model: &M, data: &mut Data, trial: bool) -> Option<(f64, f64)> {
        let q = if trial {
            std::mem::take(&mut data.q_trial)
        } else {
            std::mem::take(&mut data.q)
        };
        let ok = model.forward_into(data, &q);
        if trial {
            data.q_trial = q;
        } else {
            data.q = q;
        }
        if !ok {
            return None;
        }
        let ew = if trial {
            &mut self.ew_trial
        } else {
            &mut self.ew
        };
        let (mut r2, mut f) = (0.0, 0.0);
        for &(end, t, off) in &self.targets {
            let e = t.error(&data.poses[end]);
            for i in 0..t.rows() {
                r2 += e[i] * e[i];
                ew[off + i] = e[i] * self.weights[off + i];
                f += ew[off + i] * ew[off + i];
            }
        }
        Some((r2.sqrt(), f))
    }

    fn accept_trial(&mut self) {
        std::mem::swap(&mut self.ew, &mut self.ew_trial);
    }

    fn linearise(&mut self, data: &mut Data, _first: bool) {
        self.jw.fill(0.0);
        for (&(end, t, off), local) in self.targets.iter().zip(&self.local) {
            let p = data.poses[end].translation.vector;
            for (x, c) in data_support(&self.cols, local) {
                let col = end_link_column(data, c, &p);
                for i in 0..t.rows() {
                    self.jw[(off + i, x)] = col[i] * self.weights[off + i];
                }
            }
        }
        self.form_normal();
    }

    fn hold(&mut self, _data: &mut Data, held: &[bool]) -> bool {
        for (x, &c) in self.cols.iter().enumerate() {
            if held[c] {
                self.jw.col_mut(x).fill(0.0);
            }
        }
        self.form_normal();
        true
    }

    fn scale(&self) -> f64 {
        self.normal.scale
    }

    fn step(&mut self, data: &mut Data, damping: (f64, f64), options: &IkOptions) -> Option<f64> {
        // Right-hand sides per block: W e (k = r: dq = J_bᵀ (J_b J_bᵀ + λI)⁻¹ W e) or
        // J_bᵀ W e (k = u: dq = (J_bᵀ J_b + λI)⁻¹ J_bᵀ W e).
        let mut o = 0;
        for blk in &self.normal.blocks {
            let seg = &mut self.b[o..o + blk.k];
            if blk.k == blk.r {
                seg.copy_from_slice(&self.ew[blk.r0..blk.r0 + blk.r]);
            } else {
                let jb = self.jw.as_ref().submatrix(blk.r0, blk.c0, blk.r, blk.u);
                let e = MatRef::from_column_major_slice(&self.ew[blk.r0..blk.r0 + blk.r], blk.r, 1);
                matmul(
                    MatMut::from_column_major_slice_mut(seg, blk.k, 1),
                    Accum::Replace,
                    jb.transpose(),
                    e,
                    1.0,
                    Par::Seq,
                );
            }
            o += blk.k;
        }
        if !damped_solve(&mut self.normal, &self.b, &mut self.y, damping, options) {
            return None;
        }
        let mut o = 0;
        for blk in &self.normal.blocks {
            let dq = &mut self.dq[blk.c0..blk.c0 + blk.u];
            if blk.k == blk.r {
                let jb = self.jw.as_ref().submatrix(blk.r0, blk.c0, blk.r, blk.u);
                let y = MatRef::from_column_major_slice(&self.y[o..o + blk.k], blk.k, 1);
                matmul(
                    MatMut::from_column_major_slice_mut(dq, blk.u, 1),
                    Accum::Replace,
                    jb.transpose(),
                    y,
                    1.0,
                    Par::Seq,
                );
            } else {
                dq.copy_from_slice(&self.y[o..o + blk.k]);
            }
            o += blk.k;
        }
        data.step.fill(0.0);
        let mut norm2 = 0.0;
        for (&c, &s) in self.cols.iter().zip(&self.dq) {
            data.step[c] = s;
            norm2 += s * s;
        }
        Some(norm2)
    }

    fn predicted(&mut self, data: &Data, s: f64, f: f64) -> f64 {
        for (x, &c) in self.cols.iter().enumerate() {
            self.dq[x] = s * data.step[c];
        }
        let u = self.cols.len();
        matmul(
            MatMut::from_column_major_slice_mut(&mut self.jdq, self.rows, 1),
            Accum::Replace,
            self.jw.as_ref(),
            MatRef::from_column_major_slice(&self.dq, u, 1),
            1.0,
            Par::Seq,
        );
        f - self
            .ew
            .iter()
            .zip(&self.jdq)
            .map(|(e, j)| (e - j) * (e - j))
            .sum::<f64>()
    }
}

/// The (position in `cols`, joint) pairs of one target's support.
fn data_support<'s>(
    cols: &'s [usize],
    local: &'s [usize],
) -> impl Iterator<Item = (usize, usize)> + 's {
    local.iter().map(move |&x| (x, cols[x]))
}

/// The error `x_d − x_k` (5.58) of `target` for `end` at `data.q` (or at
/// `data.q_trial`), after the forward kinematics of `end` there
/// ([`crate::end_link_kinematics`]: its pose and the twists of its path); `None` when the
/// joint values are not finite.
fn error_at(
    model: &Model,
    data: &mut Data,
    q_from_trial: bool,
    end: usize,
    target: &IkTarget,
) -> Option<Vector6<f64>> {
    let q = if q_from_trial {
        std::mem::take(&mut data.q_trial)
    } else {
        std::mem::take(&mut data.q)
    };
    let e = match model.check_variables(&q) {
        Ok(()) => {
            end_link_kinematics_unchecked(model, data, &q, end);
            Some(target.error(&data.poses[end]))
        }
        Err(_) => None,
    };
    if q_from_trial {
        data.q_trial = q;
    } else {
        data.q = q;
    }
    e
}

/// Newton–Raphson from `data.q` (5.58), (5.59) with the singularity-robust inverse
/// (5.60) and a Levenberg–Marquardt safeguard, on one end link's target or on the
/// stacked targets of several ([`Linearisation`]); leaves the last accepted iterate
/// in `data.q` (and the kinematics there in `data`) and returns (its residual,
/// iterations).
///
/// The step is (5.60) on the weighted system `W J dq = W (x_d − x_k)`, `W` weighting
/// the orientation rows of a full-pose target by
/// [`tolerance::IK_ORIENTATION_WEIGHT`] (radians against lengths; a position target
/// has no orientation rows); the residual the caller tests against the tolerance
/// stays the unweighted `|x_d − x_k|`.
///
/// Each iteration costs one forward kinematics. A trial step whose weighted
/// residual `F = |W(x_d − x_k)|²` is below the largest `F` of the last
/// [`tolerance::IK_NONMONOTONE_MEMORY`] accepted iterates (the non-monotone test of
/// Grippo, Lampariello and Lucidi; the current iterate among them), or that meets the
/// tolerance, is taken; one that is not is refused and solved again, with more
/// damping, from the same `J` and error (which forward kinematics at the trial does
/// not touch). The Levenberg–Marquardt damping added to (5.60)'s λ starts at
/// [`tolerance::IK_DAMPING_START`] times the mean diagonal of the normal matrix and
/// follows Nielsen's rule on the gain ratio `ρ` = actual / predicted decrease of `F`
/// (predicted by the linear model `|W(x_d − x_k) − W J dq|²`): after a taken step it
/// is multiplied by `max(1/`[`tolerance::IK_DAMPING_DECREASE`]`, 1 − (2ρ − 1)³)`
/// (`ρ` taken as 0 for a step that went uphill),
/// after a refused one by `ν` (starting at [`tolerance::IK_DAMPING_INCREASE`],
/// doubled per consecutive refusal). The start is given up when the damping exceeds
/// `10⁶` times the scale of the normal matrix, when the predicted decrease falls
/// below [`tolerance::IK_MIN_PREDICTED_DECREASE`] times `F` (a local minimum of the
/// residual or a singular valley the linear model sees no way out of), or when the
/// residual has not halved over `options.stall_window` iterations.
fn newton<M: IkModel + ?Sized, S: Linearisation<M>>(
    model: &M,
    data: &mut Data,
    sys: &mut S,
    options: &IkOptions,
) -> (f64, usize) {
    let Some((mut r, mut f)) = sys.evaluate(model, data, false) else {
        return (f64::INFINITY, 0);
    };
    sys.linearise(data, true);
    let mut it = 0;
    // Levenberg–Marquardt damping added to (5.60)'s λ (absolute) and its growth
    // factor after a refusal.
    let mut extra = tolerance::IK_DAMPING_START * sys.scale();
    let mut nu = tolerance::IK_DAMPING_INCREASE;
    // Scale of (5.60)'s λ: lowered ×10 after every step that helps, so that damping
    // near a singular or rank-deficient solution does not slow the final
    // convergence; restored to 1 after one that does not.
    let mut mu: f64 = 1.0;
    let mut r_mark = r;
    // F of the last accepted iterates (the current one included), for the
    // non-monotone acceptance test.
    let mut recent = [f; tolerance::IK_NONMONOTONE_MEMORY];
    let mut slot = 0;
    // Whether the forward kinematics in `data` is that of `data.q`.
    let mut consistent = true;
    // The joints held at their limits in this step (made at the first projection).
    let mut held: Option<Vec<bool>> = None;
    while it < options.max_iterations && r >= options.tolerance {
        if options.stall_window > 0 && it > 0 && it % options.stall_window == 0 {
            if r > 0.5 * r_mark {
                break;
            }
            r_mark = r;
        }
        it += 1;
        let damping = (
            mu,
            if extra < 1e-12 * sys.scale() {
                0.0
            } else {
                extra
            },
        );
        let Some(norm2) = sys.step(data, damping, options) else {
            break;
        };
        let norm = norm2.sqrt();
        let scale = if norm > options.max_step {
            options.max_step / norm
        } else {
            1.0
        };
        for c in 0..data.q.len() {
            data.q_trial[c] = data.q[c] + scale * data.step[c];
        }
        // Joint limits, by an active set: the joints that the projection of the trial
        // into the limits stops are held (their columns zeroed until the next
        // linearisation) and the step is solved again for the others, then projected;
        // the step taken, and the decrease the linear model predicts, are the
        // projected one's.
        let scale = if model.project(&mut data.q_trial) {
            let n = data.q.len();
            let held = held.get_or_insert_with(|| vec![false; n]);
            for (c, h) in held.iter_mut().enumerate() {
                *h = data.q_trial[c] != data.q[c] + scale * data.step[c];
            }
            if sys.hold(data, held) {
                let Some(norm2) = sys.step(data, damping, options) else {
                    break;
                };
                let norm = norm2.sqrt();
                let s = if norm > options.max_step {
                    options.max_step / norm
                } else {
                    1.0
                };
                for c in 0..n {
                    data.q_trial[c] = data.q[c] + s * data.step[c];
                }
                model.project(&mut data.q_trial);
            }
            for c in 0..n {
                data.step[c] = data.q_trial[c] - data.q[c];
            }
            1.0
        } else {
            scale
        };
        let predicted = sys.predicted(data, scale, f);
        if predicted.is_nan() || predicted <= tolerance::IK_MIN_PREDICTED_DECREASE * f {
            break;
        }
        let Some((rt, ft)) = sys.evaluate(model, data, true) else {
            consistent = false;
            break;
        };
        let reference = recent.iter().fold(f, |a, &b| a.max(b));
        if ft < reference || rt < options.tolerance {
            std::mem::swap(&mut data.q, &mut data.q_trial);
            let rho = ((f - ft) / predicted).max(0.0);
            sys.accept_trial();
            (r, f) = (rt, ft);
            slot = (slot + 1) % recent.len();
            recent[slot] = f;
            sys.linearise(data, false);
            consistent = true;
            extra *= (1.0 - (2.0 * rho - 1.0).powi(3)).max(1.0 / tolerance::IK_DAMPING_DECREASE);
            nu = tolerance::IK_DAMPING_INCREASE;
            mu = (mu * 0.1).max(1e-8);
        } else {
            consistent = false;
            extra = (extra * nu).max(tolerance::IK_DAMPING_START * sys.scale());
            nu *= 2.0;
            mu = 1.0;
            if extra > 1e6 * sys.scale() {
                break;
            }
        }
    }
    if !consistent {
        // Leave data consistent with data.q.
        r = sys
            .evaluate(model, data, false)
            .map_or(f64::INFINITY, |(r, _)| r);
    }
    (r, it)
}

/// Wraps the values of revolute degrees of freedom (R, R_l, the rotation of C) into
/// (−π, π]; helical values are left alone (their translation depends on the turn).
fn wrap_rotations(model: &Model, q: &mut [f64]) {
    let limits = model.position_limits();
    for d in model.dyads() {
        for (k, mo) in d.motions.iter().enumerate() {
            if matches!(mo, crate::ports::Motion::Revolute) {
                let v = d.first_variable + k;
                crate::model::wrap_within(&mut q[v], limits[v].0, limits[v].1);
            }
        }
    }
}

/// The NIK of 5.3 for one end link: joint values that put link `end` (0-based) at
/// `target`, starting from `initial` (zeros when `None`), then from
/// `options.restarts` seeded random postures until one converges.
///
/// Errors only on bad input (an unknown link, the base, a wrong-length or non-finite
/// initial posture, a non-finite target); an unreachable target or a singular
/// posture gives `converged: false` with the best residual found. The iteration
/// works in `data`'s buffers (evaluating the end link's path only); on return `data`
/// holds the forward kinematics of the whole tree at the answer. Only the answer's
/// angle vector and (at the first restart) the sampling ranges of the restarts are
/// allocated, once per call. Each
/// start is Newton–Raphson (5.58), (5.59) with the singularity-robust inverse (5.60)
/// and a Levenberg–Marquardt safeguard (see the module documentation).
///
/// ```
/// use modrob_aim::{Aim, Catalog};
/// use modrob_kinematics::{forward_kinematics, solve_ik, Data, IkOptions, IkTarget, Model};
/// let aim = Aim::parse("1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0").unwrap();
/// let model = Model::new(&aim, &Catalog::thesis(), 0).unwrap();
/// let mut data = Data::new(&model);
/// forward_kinematics(&model, &mut data, &[0.3, -0.5, 0.8]).unwrap();
/// let goal = data.origin(3).unwrap();
/// let s = solve_ik(&model, &mut data, 3, &IkTarget::Position(goal), None, &IkOptions::default()).unwrap();
/// assert!(s.converged && s.residual < 1e-6);
/// ```
pub fn solve_ik(
    model: &Model,
    data: &mut Data,
    end: usize,
    target: &IkTarget,
    initial: Option<&[f64]>,
    options: &IkOptions,
) -> Result<IkSolution, KinematicsError> {
    let s = solve_one(model, data, end, target, initial, options.restarts, options)?;
    // The iteration evaluated the end link only; leave the whole tree's forward
    // kinematics at the answer in `data`.
    let _ = forward_kinematics(model, data, &s.angles);
    Ok(s)
}

/// One start of the NIK, for callers that solve from each start on their own (the
/// ACEF's workspace check steps through [`Starts`]): [`solve_ik`] from `start` with
/// no restart (`options.restarts` is not read), the same answer bit for bit, but
/// without its last forward kinematics of the whole tree at the answer — `data` is
/// left with the end link's path at the last iterate, which a caller that evaluates
/// the answer itself (a Jacobian, a TEC) does not need.
pub fn solve_ik_from(
    model: &Model,
    data: &mut Data,
    end: usize,
    target: &IkTarget,
    start: &[f64],
    options: &IkOptions,
) -> Result<IkSolution, KinematicsError> {
    solve_one(model, data, end, target, Some(start), 0, options)
}

/// [`solve_ik`] with `restarts` restarts and without its last forward kinematics.
fn solve_one(
    model: &Model,
    data: &mut Data,
    end: usize,
    target: &IkTarget,
    initial: Option<&[f64]>,
    restarts: usize,
    options: &IkOptions,
) -> Result<IkSolution, KinematicsError> {
    check_target(model, end, target)?;
    if let Some(q0) = initial {
        model.check_variables(q0)?;
    }
    data.fit(model);
    let mut sys = OneEnd::new(model, end, target);
    Ok(solve(model, data, &mut sys, initial, restarts, options))
}

/// An end link that is a link of `model` and not its base, and a finite target.
fn check_target(model: &Model, end: usize, target: &IkTarget) -> Result<(), KinematicsError> {
    model.check_link(end)?;
    if end == model.base() {
        return Err(KinematicsError::BaseLink { link: end + 1 });
    }
    target.check()
}

/// The starts of 5.3 in turn ([`Starts`]: `initial`, then `restarts` seeded random
/// postures), each iterated by [`newton`] on `sys`, until one meets the tolerance;
/// the best answer, its rotations wrapped.
fn solve<M: IkModel + ?Sized, S: Linearisation<M>>(
    model: &M,
    data: &mut Data,
    sys: &mut S,
    initial: Option<&[f64]>,
    restarts: usize,
    options: &IkOptions,
) -> IkSolution {
    let mut from = Starts::new(model, initial, options.seed);
    let mut best = f64::INFINITY;
    let mut iterations = 0;
    let mut starts = 0;
    for _ in 0..=restarts {
        from.next_into(&mut data.q);
        model.project(&mut data.q);
        starts += 1;
        let (r, it) = newton(model, data, sys, options);
        iterations += it;
        if r < best {
            best = r;
            data.q_best.copy_from_slice(&data.q);
        }
        if best < options.tolerance {
            break;
        }
    }
    let mut angles = data.q_best.clone();
    model.wrap(&mut angles);
    IkSolution {
        converged: best < options.tolerance,
        residual: best,
        angles,
        iterations,
        starts,
    }
}

/// The NIK of a robot with several end links at once (a multifinger hand, a legged
/// robot; 5.3): the same scheme as [`solve_ik`] — Newton–Raphson with the
/// singularity-robust inverse (5.60), the Levenberg–Marquardt safeguard and the
/// same starts — on the targets' errors stacked and their Jacobians stacked (block
/// diagonal when the fingers share no joint, as the thesis forms the hand
/// Jacobian); λ from the manipulability of the stacked weighted Jacobian, the
/// residual `|x_d − x_k|` over all targets. With one target it takes the same
/// steps as [`solve_ik`] (to rounding: the stacked system is solved in general
/// buffers, not the fixed 6 × 6 ones). Every buffer is allocated once per call;
/// on return `data` holds the forward kinematics of the whole tree at the answer.
/// Errors on an unknown or base end link, a non-finite target or initial posture,
/// or no target.
pub fn solve_ik_many(
    model: &Model,
    data: &mut Data,
    targets: &[(usize, IkTarget)],
    initial: Option<&[f64]>,
    options: &IkOptions,
) -> Result<IkSolution, KinematicsError> {
    checked_stacked(model, data, targets, None, initial, options)
}

/// [`solve_stacked`] after the checks of [`solve_ik_many`] (targets, initial posture).
fn checked_stacked(
    model: &Model,
    data: &mut Data,
    targets: &[(usize, IkTarget)],
    weights: Option<&[f64]>,
    initial: Option<&[f64]>,
    options: &IkOptions,
) -> Result<IkSolution, KinematicsError> {
    if targets.is_empty() {
        return Err(KinematicsError::NoTargets);
    }
    for (end, t) in targets {
        check_target(model, *end, t)?;
    }
    if let Some(q0) = initial {
        model.check_variables(q0)?;
    }
    Ok(solve_stacked(
        model, data, targets, weights, initial, options,
    ))
}

/// [`solve_ik_many`] with a weight per target (#22 item 3: weights between tasks):
/// target `t`'s rows of the stacked error and Jacobian are scaled by `weights[t]`, so
/// that where the targets cannot all be met (they conflict, or one is out of reach)
/// the answer is the damped Newton scheme's least-squares compromise
/// `min Σ_t w_t² |e_t|²` (a target of weight 10 counts 100 times one of weight 1;
/// reachable together, the targets are met whatever their weights). The residual
/// reported and tested against the tolerance stays the unweighted `|x_d − x_k|`
/// over all targets. Errors as [`solve_ik_many`], and when the weights are not one
/// finite positive number per target.
pub fn solve_ik_weighted(
    model: &Model,
    data: &mut Data,
    targets: &[(usize, IkTarget)],
    weights: &[f64],
    initial: Option<&[f64]>,
    options: &IkOptions,
) -> Result<IkSolution, KinematicsError> {
    if weights.len() != targets.len() {
        return Err(KinematicsError::Weights {
            problem: format!(
                "{} weights given for {} targets",
                weights.len(),
                targets.len()
            ),
        });
    }
    if let Some((t, w)) = weights
        .iter()
        .enumerate()
        .find(|(_, w)| !(w.is_finite() && **w > 0.0))
    {
        return Err(KinematicsError::Weights {
            problem: format!(
                "the weight of target {} is {w}: weights are finite and positive",
                t + 1
            ),
        });
    }
    checked_stacked(model, data, targets, Some(weights), initial, options)
}

/// The stacked NIK of [`solve_ik_many`] on any [`IkModel`] (target weights as
/// [`solve_ik_weighted`], all 1 when `None`), its targets and initial posture
/// checked by the caller; on return `data` holds the forward kinematics at the
/// answer.
pub(crate) fn solve_stacked<M: IkModel + ?Sized>(
    model: &M,
    data: &mut Data,
    targets: &[(usize, IkTarget)],
    weights: Option<&[f64]>,
    initial: Option<&[f64]>,
    options: &IkOptions,
) -> IkSolution {
    data.fit(model);
    let mut sys = Stacked::new(model, targets, weights);
    let mut s = solve(model, data, &mut sys, initial, options.restarts, options);
    if !s.converged && sys.block_targets.len() > 1 {
        // The blocks share no joint, so each can be solved on its own: a start that
        // meets five legs' targets but not the sixth's should not be thrown away, nor
        // the five redrawn at the next restart. Each block gets its own starts from
        // the answer so far; its variables are taken from its own best answer.
        let mut q = s.angles.clone();
        for group in &sys.block_targets {
            let sub: Vec<(usize, IkTarget)> = group.iter().map(|&t| targets[t]).collect();
            let w: Option<Vec<f64>> = weights.map(|w| group.iter().map(|&t| w[t]).collect());
            let mut part = Stacked::new(model, &sub, w.as_deref());
            let p = solve(model, data, &mut part, Some(&q), options.restarts, options);
            s.iterations += p.iterations;
            s.starts += p.starts;
            for &c in &part.cols {
                q[c] = p.angles[c];
            }
        }
        // The residual of every target at the combined answer.
        data.q.copy_from_slice(&q);
        let r = sys
            .evaluate(model, data, false)
            .map_or(f64::INFINITY, |(r, _)| r);
        if r < s.residual {
            s.residual = r;
            s.converged = r < options.tolerance;
            s.angles = q;
        }
    }
    model.forward_into(data, &s.angles);
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use modrob_aim::{Aim, Catalog};

    /// One start without the last forward kinematics is `solve_ik` with no restart,
    /// bit for bit, whether the start converges or not.
    #[test]
    fn one_start_is_solve_ik_without_restarts() {
        let aim = Aim::parse("1 0 0 0 FB\n1 10 0 0 L\n0 1 8 0 L\n0 0 1 10 L\n0 0 0 9 L\nR R R R 0")
            .unwrap();
        let model = Model::new(&aim, &Catalog::thesis(), 0).unwrap();
        let mut data = Data::new(&model);
        let options = IkOptions {
            restarts: 0,
            max_iterations: 30,
            ..IkOptions::default()
        };
        for (target, start) in [
            (Vector3::new(3.0, 0.5, 1.5), [0.1, -0.2, 0.3, 0.4]),
            (Vector3::new(2.0, 2.0, 1.5), [1.0, 2.0, -1.0, 0.5]),
            (Vector3::new(90.0, 0.0, 0.0), [0.0; 4]),
        ] {
            let t = IkTarget::Position(target);
            let a = solve_ik(&model, &mut data, 4, &t, Some(&start), &options).unwrap();
            let b = solve_ik_from(&model, &mut data, 4, &t, &start, &options).unwrap();
            assert_eq!(a, b);
        }
    }

    /// The stacked system of the hexapod's six feet falls into six blocks of 3 rows
    /// and 3 joints (the legs share no joint); a snake's three targets into one.
    /// Block by block, the factor solves `(A + λI) y = b` and gives `sqrt(det A)` as
    /// nalgebra's Cholesky factor of the whole (block-diagonal) normal matrix does.
    #[test]
    fn blocks_of_the_stacked_system() {
        let c = Catalog::thesis();
        let hexapod = Model::new(&modrob_aim::shapes::legged(6, 3).unwrap(), &c, 0).unwrap();
        let snake = Model::new(&modrob_aim::shapes::snake(12).unwrap(), &c, 0).unwrap();
        for (model, ends, blocks) in [
            (&hexapod, hexapod.end_links(), 6),
            (&snake, vec![4, 8, 12], 1),
        ] {
            let mut data = Data::new(model);
            let q: Vec<f64> = (0..model.dof()).map(|i| 0.1 * i as f64 - 0.4).collect();
            forward_kinematics(model, &mut data, &q).unwrap();
            let targets: Vec<(usize, IkTarget)> = ends
                .iter()
                .map(|&e| (e, IkTarget::Position(Vector3::new(0.5, 0.2, 0.1))))
                .collect();
            let mut sys = Stacked::new(model, &targets, None);
            assert_eq!(sys.normal.blocks.len(), blocks);
            Linearisation::<Model>::linearise(&mut sys, &mut data, true);
            // the whole normal matrix, from the stacked J_W in nalgebra
            let (rows, u) = (sys.rows, sys.cols.len());
            let jw = nalgebra::DMatrix::from_fn(rows, u, |i, j| sys.jw[(i, j)]);
            let whole = if u >= rows {
                &jw * jw.transpose()
            } else {
                jw.transpose() * &jw
            };
            let k = whole.nrows();
            let b: Vec<f64> = (0..k).map(|i| (i as f64 * 0.7).sin()).collect();
            let mut y = vec![0.0; k];
            assert!(sys.normal.solve_damped(0.3, &b, &mut y));
            let shifted = &whole + nalgebra::DMatrix::identity(k, k) * 0.3;
            let y0 = shifted
                .cholesky()
                .unwrap()
                .solve(&nalgebra::DVector::from_column_slice(&b));
            for i in 0..k {
                assert!((y[i] - y0[i]).abs() < 1e-9 * (1.0 + y0[i].abs()), "{i}");
            }
            let det = whole.determinant().max(0.0).sqrt();
            let w = sys.normal.manipulability();
            assert!((w - det).abs() < 1e-9 * (1.0 + det), "{w} vs {det}");
        }
    }
}
