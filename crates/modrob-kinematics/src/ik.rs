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
//! manipulability `w = sqrt(det(J Jᵀ))` (for `n ≥ m`; `sqrt(det(JᵀJ))` otherwise:
//! the product of the singular values of `J`, read off the Cholesky factor) is below
//! `w₀`, else 0; `μ` starts at 1 and is divided by 10 after every step that helps
//! (so that a singular solution is still reached quadratically), reset after one
//! that does not. A Levenberg–Marquardt safeguard keeps the iteration robust far from
//! the target: a step that does not lower the residual is refused and a damping
//! term, relative to the scale of `J Jᵀ`, is added to λ (raised ×8 per refusal,
//! lowered ×4 per accepted step, so that it fades and the last iterations are
//! undamped Newton steps with quadratic convergence); refusals reuse `J`, so each
//! iteration costs one forward kinematics. Starts: the given posture, then seeded
//! random postures (ChaCha8, reproducible). Rotation angles of the answer are
//! wrapped into (−π, π]. The answer reports convergence and the best residual
//! found; it never panics.
//!
//! Robots with several end links (a multifinger hand, 5.3) are solved with
//! [`solve_ik_many`]: the targets' Jacobians stacked, block-diagonal when the fingers
//! share no joint.

use crate::error::KinematicsError;
use crate::jacobian::fill_end_link_jacobian;
use crate::model::{forward_kinematics, Data, Model};
use crate::se3::{rotation_log, Pose};
use crate::tolerance;
use nalgebra::{DMatrix, DVector, Matrix6, Vector3, Vector6};
use rand::{Rng, SeedableRng};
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

    fn check(&self) -> Result<(), KinematicsError> {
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

/// Eq. (5.60) with λ from the manipulability: solves `(A + λI) y = e` for the
/// `m × m` block `A = J Jᵀ` (or `JᵀJ`; upper-left `m × m` of a 6 × 6 buffer, `J` of
/// full rank `m` away from singularities) and returns `y`. The manipulability
/// `w = sqrt(det A)` (the product of the `m` singular values of `J`) comes from the
/// Cholesky factor of `A` itself, `det A = Π L_ii²`, so the undamped case costs one
/// factorisation.
fn damped_solve(
    a: &Matrix6<f64>,
    e: &Vector6<f64>,
    m: usize,
    (scale, extra): (f64, f64),
    options: &IkOptions,
) -> Option<Vector6<f64>> {
    let mut a = *a;
    for i in m..6 {
        for j in 0..6 {
            a[(i, j)] = 0.0;
            a[(j, i)] = 0.0;
        }
        a[(i, i)] = 1.0;
    }
    let plain = a.cholesky();
    let w = plain
        .as_ref()
        .map_or(0.0, |ch| ch.l_dirty().diagonal().iter().product::<f64>());
    let w0 = options.manipulability_threshold;
    let mut lambda = extra
        + if w < w0 {
            options.lambda_max * (1.0 - w / w0).powi(2) * scale
        } else {
            0.0
        };
    if lambda == 0.0 {
        if let Some(ch) = plain {
            let y = ch.solve(e);
            if y.iter().all(|x| x.is_finite()) {
                return Some(y);
            }
        }
        lambda = options.lambda_max;
    }
    for _ in 0..4 {
        let mut b = a;
        for i in 0..m {
            b[(i, i)] += lambda;
        }
        if let Some(ch) = b.cholesky() {
            let y = ch.solve(e);
            if y.iter().all(|x| x.is_finite()) {
                return Some(y);
            }
        }
        lambda *= 10.0;
    }
    None
}

/// The residual norm of `target` for `end` at `q` (runs forward kinematics).
fn residual_at(
    model: &Model,
    data: &mut Data,
    q_from_trial: bool,
    end: usize,
    target: &IkTarget,
) -> f64 {
    let q = if q_from_trial {
        std::mem::take(&mut data.q_trial)
    } else {
        std::mem::take(&mut data.q)
    };
    let r = match forward_kinematics(model, data, &q) {
        Ok(()) => target.error(&data.poses[end]).norm(),
        Err(_) => f64::INFINITY,
    };
    if q_from_trial {
        data.q_trial = q;
    } else {
        data.q = q;
    }
    r
}

/// Newton–Raphson from `data.q` (5.58), (5.59) with the singularity-robust inverse
/// (5.60) and a Levenberg–Marquardt safeguard; leaves the best iterate in `data.q`
/// (and forward kinematics there in `data`) and returns (residual, iterations).
///
/// Each iteration costs one forward kinematics: a trial step that lowers the
/// residual is taken and the damping added to (5.60)'s λ is divided by
/// [`tolerance::IK_DAMPING_DECREASE`]; one that does not is refused, the damping
/// multiplied by [`tolerance::IK_DAMPING_INCREASE`] and the step solved again from
/// the same `J` and error (which forward kinematics at the trial does not touch).
/// The start is given up when the damping exceeds `10⁶` times the scale of `J Jᵀ`
/// (a local minimum of the residual) or when the residual has not halved over
/// `options.stall_window` iterations.
fn newton(
    model: &Model,
    data: &mut Data,
    end: usize,
    target: &IkTarget,
    options: &IkOptions,
) -> (f64, usize) {
    let m = target.rows();
    let mut r = residual_at(model, data, false, end, target);
    if !r.is_finite() {
        return (r, 0);
    }
    let mut e = target.error(&data.poses[end]);
    fill_end_link_jacobian(model, data, end);
    let mut it = 0;
    // Levenberg–Marquardt damping added to (5.60)'s λ, relative to the scale of
    // the normal matrix; 0 until a step fails.
    let mut extra: f64 = 0.0;
    // Scale of (5.60)'s λ: lowered ×10 after every step that helps, so that damping
    // near a singular or rank-deficient solution does not slow the final
    // convergence; restored to 1 after one that does not.
    let mut mu: f64 = 1.0;
    let mut r_mark = r;
    while it < options.max_iterations && r >= options.tolerance {
        if options.stall_window > 0 && it > 0 && it % options.stall_window == 0 {
            if r > 0.5 * r_mark {
                break;
            }
            r_mark = r;
        }
        it += 1;
        let j = &data.jacobian;
        let sup = model.support(end);
        let mut norm2 = 0.0;
        let diag_scale: f64;
        data.step.fill(0.0);
        if sup.len() >= m {
            // (5.60) with the m × m matrix: dq = Jᵀ (J Jᵀ + λI)⁻¹ e.
            let mut a = Matrix6::<f64>::zeros();
            for &c in sup {
                let col = j.fixed_view::<6, 1>(0, c);
                a += col * col.transpose();
            }
            diag_scale = (a.trace() / m as f64).max(1e-12);
            let Some(y) = damped_solve(&a, &e, m, (mu, extra * diag_scale), options) else {
                break;
            };
            for &c in sup {
                let col = j.fixed_view::<6, 1>(0, c);
                let s: f64 = (0..m).map(|i| col[i] * y[i]).sum();
                data.step[c] = s;
                norm2 += s * s;
            }
        } else {
            // Fewer joints than task rows: the same operator in joint space,
            // dq = (JᵀJ + λI)⁻¹ Jᵀ e, with the n × n matrix (n < m ≤ 6).
            let n = sup.len();
            let mut b = Matrix6::<f64>::zeros();
            let mut g = Vector6::zeros();
            for (x, &cx) in sup.iter().enumerate() {
                let colx = j.fixed_view::<6, 1>(0, cx);
                g[x] = (0..m).map(|i| colx[i] * e[i]).sum();
                for (y, &cy) in sup.iter().enumerate() {
                    let coly = j.fixed_view::<6, 1>(0, cy);
                    b[(x, y)] = (0..m).map(|i| colx[i] * coly[i]).sum();
                }
            }
            diag_scale = (b.trace() / n.max(1) as f64).max(1e-12);
            let Some(dq) = damped_solve(&b, &g, n, (mu, extra * diag_scale), options) else {
                break;
            };
            for (x, &c) in sup.iter().enumerate() {
                data.step[c] = dq[x];
                norm2 += dq[x] * dq[x];
            }
        }
        let norm = norm2.sqrt();
        let scale = if norm > options.max_step {
            options.max_step / norm
        } else {
            1.0
        };
        for c in 0..data.q.len() {
            data.q_trial[c] = data.q[c] + scale * data.step[c];
        }
        let rt = residual_at(model, data, true, end, target);
        if rt < r {
            std::mem::swap(&mut data.q, &mut data.q_trial);
            r = rt;
            e = target.error(&data.poses[end]);
            fill_end_link_jacobian(model, data, end);
            extra /= tolerance::IK_DAMPING_DECREASE;
            mu = (mu * 0.1).max(1e-8);
            if extra < 1e-9 {
                extra = 0.0;
            }
        } else {
            extra = (extra * tolerance::IK_DAMPING_INCREASE).max(tolerance::IK_DAMPING_START);
            mu = 1.0;
            if extra > 1e6 {
                break;
            }
        }
    }
    // Leave data consistent with data.q.
    let r = residual_at(model, data, false, end, target);
    (r, it)
}

/// Wraps the values of revolute degrees of freedom (R, R_l, the rotation of C) into
/// (−π, π]; helical values are left alone (their translation depends on the turn).
fn wrap_rotations(model: &Model, q: &mut [f64]) {
    use std::f64::consts::PI;
    for d in model.dyads() {
        for (k, mo) in d.motions.iter().enumerate() {
            if matches!(mo, crate::ports::Motion::Revolute) {
                let x = &mut q[d.first_variable + k];
                let y = (*x + PI).rem_euclid(2.0 * PI) - PI;
                *x = if y <= -PI { y + 2.0 * PI } else { y };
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
/// works in `data`'s buffers; only the answer's angle vector and the sampling ranges
/// of the restarts are allocated, once per call.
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
    model.check_link(end)?;
    if end == model.base() {
        return Err(KinematicsError::BaseLink { link: end + 1 });
    }
    target.check()?;
    if let Some(q0) = initial {
        model.check_variables(q0)?;
    }
    if data.q.len() != model.dof() || data.poses.len() != model.link_count() {
        *data = Data::new(model);
    }
    match initial {
        Some(q0) => data.q.copy_from_slice(q0),
        None => data.q.fill(0.0),
    }
    let ranges = model.variable_ranges();
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    let mut best = f64::INFINITY;
    let mut iterations = 0;
    let mut starts = 0;
    for start in 0..=options.restarts {
        if start > 0 {
            for (c, &(lo, hi)) in ranges.iter().enumerate() {
                data.q[c] = rng.gen_range(lo..=hi);
            }
        }
        starts += 1;
        let (r, it) = newton(model, data, end, target, options);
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
    wrap_rotations(model, &mut angles);
    let _ = forward_kinematics(model, data, &angles);
    Ok(IkSolution {
        converged: best < options.tolerance,
        residual: best,
        angles,
        iterations,
        starts,
    })
}

/// The NIK of a robot with several end links at once (a multifinger hand, 5.3):
/// the error vectors of all targets stacked, and their Jacobians stacked — block
/// diagonal when the fingers share no joint, as the thesis forms the hand Jacobian.
/// Newton–Raphson with the singularity-robust inverse as [`solve_ik`], from
/// `initial` and seeded restarts. Allocates its stacked matrices once per call.
pub fn solve_ik_many(
    model: &Model,
    data: &mut Data,
    targets: &[(usize, IkTarget)],
    initial: Option<&[f64]>,
    options: &IkOptions,
) -> Result<IkSolution, KinematicsError> {
    for (end, t) in targets {
        model.check_link(*end)?;
        if *end == model.base() {
            return Err(KinematicsError::BaseLink { link: end + 1 });
        }
        t.check()?;
    }
    if let Some(q0) = initial {
        model.check_variables(q0)?;
    }
    let n = model.dof();
    let rows: usize = targets.iter().map(|(_, t)| t.rows()).sum();
    let mut jac = DMatrix::<f64>::zeros(rows, n);
    let mut err = DVector::<f64>::zeros(rows);
    let eval = |data: &mut Data,
                q: &[f64],
                jac: Option<&mut DMatrix<f64>>,
                err: &mut DVector<f64>|
     -> f64 {
        if forward_kinematics(model, data, q).is_err() {
            return f64::INFINITY;
        }
        let mut row = 0;
        let mut jac = jac;
        for (end, t) in targets {
            let e = t.error(&data.poses[*end]);
            let m = t.rows();
            for i in 0..m {
                err[row + i] = e[i];
            }
            if let Some(j) = jac.as_deref_mut() {
                fill_end_link_jacobian(model, data, *end);
                for i in 0..m {
                    for c in 0..n {
                        j[(row + i, c)] = data.jacobian[(i, c)];
                    }
                }
            }
            row += m;
        }
        err.norm()
    };
    let ranges = model.variable_ranges();
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    let mut q = initial.map_or_else(|| vec![0.0; n], <[f64]>::to_vec);
    let mut best = (f64::INFINITY, q.clone());
    let (mut iterations, mut starts) = (0, 0);
    for start in 0..=options.restarts {
        if start > 0 {
            for (c, &(lo, hi)) in ranges.iter().enumerate() {
                q[c] = rng.gen_range(lo..=hi);
            }
        }
        starts += 1;
        let mut r = eval(data, &q, Some(&mut jac), &mut err);
        for _ in 0..options.max_iterations {
            if r < options.tolerance || !r.is_finite() {
                break;
            }
            iterations += 1;
            let a = &jac * jac.transpose();
            let w = a.determinant().max(0.0).sqrt();
            let w0 = options.manipulability_threshold;
            let mut lambda = if w < w0 {
                options.lambda_max * (1.0 - w / w0).powi(2)
            } else {
                0.0
            };
            let mut y = None;
            for _ in 0..4 {
                let b = &a + DMatrix::identity(rows, rows) * lambda;
                if let Some(ch) = b.cholesky() {
                    y = Some(ch.solve(&err));
                    break;
                }
                lambda = if lambda == 0.0 {
                    options.lambda_max
                } else {
                    lambda * 10.0
                };
            }
            let Some(y) = y else { break };
            let mut dq = jac.transpose() * y;
            let norm = dq.norm();
            if norm > options.max_step {
                dq *= options.max_step / norm;
            }
            let mut accepted = false;
            for _ in 0..8 {
                let trial: Vec<f64> = q.iter().zip(dq.iter()).map(|(a, b)| a + b).collect();
                let rt = eval(data, &trial, None, &mut err);
                if rt < r {
                    q = trial;
                    r = eval(data, &q, Some(&mut jac), &mut err);
                    accepted = true;
                    break;
                }
                dq *= 0.5;
            }
            if !accepted {
                break;
            }
        }
        if r < best.0 {
            best = (r, q.clone());
        }
        if best.0 < options.tolerance {
            break;
        }
    }
    let _ = forward_kinematics(model, data, &best.1);
    Ok(IkSolution {
        converged: best.0 < options.tolerance,
        residual: best.0,
        angles: best.1,
        iterations,
        starts,
    })
}
