//! The self-motion refinement of a redundant robot's IK branch (`Branch::Best` /
//! `Branch::Worst` of [`crate::acef`]): a safeguarded Newton method for a local
//! extremum of the TEC on the self-motion manifold `M = {q : x(q) = x_d}` of a task
//! point (6.2.2: μ_i is the TEC "of the solution of the inverse kinematics"; for a
//! redundant robot the solutions form `M`, of dimension `k = n − m` for `n` joint
//! variables and `m` task coordinates).
//!
//! At a posture `q` on `M` with task Jacobian `J` (m × n, the end-link Jacobian
//! (5.71) on the task's rows) and `V` an orthonormal basis of its null space (the
//! eigenvectors of `JᵀJ` of the `k` least eigenvalues; `k ∈ {1, 2}` for the 4- and
//! 5-DOF position tasks of Chapter 6), the local model of `f = ±TEC` on `M` in the
//! tangent coordinates `t` (`q + Vt`, pulled back onto `M` by the NIK) is
//! `f + gᵀt + ½ tᵀHt`:
//!
//! - `g_a = ∂f/∂v_a`, by central differences along the tangent `v_a` (a curve on
//!   `M` and the tangent line agree to first order);
//! - `H = Vᵀ∇²f V − Σ_r λ_r Vᵀ∇²x_r V`, the Hessian of `f` on `M` (the Lagrangian's
//!   Hessian on the tangent space): `Vᵀ∇²f V` by second differences of `f` along the
//!   `v_a` and `v_a + v_b`; the constraint's curvature `½(∂_a J v_b + ∂_b J v_a)` from
//!   the differences of the Jacobians at the same probes (for the orientation rows
//!   too: the angular velocity vanishes along `M`, so its derivative does); the
//!   multipliers `λ = J⁺ᵀ∇f` (the normal part of `f`'s gradient) from forward
//!   differences of `f` along the row space of `J`.
//!
//! A step is Newton's `t = −H⁻¹g` when `H` is negative definite (a maximum of the
//! model) and no longer than the trust radius, else the steepest ascent along `g`
//! to the model's maximum along it or the radius. The step is pulled back onto `M`
//! by the NIK to [`tolerance::REFINE_PULL_TOLERANCE`] (so that TECs compare far
//! below the changes a step makes) and taken when `f` improves; the radius doubles
//! after a step taken and halves after one refused. The refinement ends when the
//! tangent gradient is below [`tolerance::REFINE_GRADIENT`] relative to the TEC (a
//! critical point: Newton's convergence there is quadratic, so the TEC is then
//! settled to the last digits), when no step of [`tolerance::REFINE_MIN_STEP`]
//! improves it, or after [`tolerance::REFINE_ITERATIONS`] steps.

use crate::tolerance;
use nalgebra::{DMatrix, DVector};

/// How a refinement ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Ending {
    /// The tangent gradient is below [`tolerance::REFINE_GRADIENT`] (relative to
    /// the TEC): a critical point of the TEC on the manifold.
    Critical,
    /// No step as long as [`tolerance::REFINE_MIN_STEP`] improves the TEC (a kink of
    /// a criterion read from singular values, a singular posture, a pull that fails).
    Stalled,
    /// [`tolerance::REFINE_ITERATIONS`] steps taken.
    Capped,
    /// `sign × TEC` reached the caller's `stop`.
    Stopped,
    /// The robot is not redundant at the point (no tangent directions), or the TEC
    /// or its differences are not finite.
    Degenerate,
}

/// The end of a refinement: the posture, `sign × TEC` there and how it ended.
#[derive(Clone, Debug)]
pub(crate) struct Refined {
    /// The joint values.
    pub(crate) q: Vec<f64>,
    /// How the refinement ended.
    pub(crate) ending: Ending,
    /// Newton or gradient steps taken (read by the tests: the rate of convergence).
    #[allow(dead_code)]
    pub(crate) steps: usize,
}

/// Moves `q` (a posture on the self-motion manifold of a task point constraining
/// `rows` task coordinates) to a local maximum of `sign × TEC` on the manifold
/// (`sign` = 1: the TEC's maximum for `Branch::Best`; −1: its minimum for
/// `Branch::Worst`) by the safeguarded Newton method of the module documentation,
/// or until `sign × TEC ≥ stop` (then [`Ending::Stopped`]).
///
/// `tec(q)` is the TEC at `q` and the task Jacobian it was read from (rows × n);
/// `pull(q)` is the NIK from `q` onto the manifold (to
/// [`tolerance::REFINE_PULL_TOLERANCE`]), `None` when it does not converge or the
/// posture is not admissible.
pub(crate) fn refine<E>(
    mut q: Vec<f64>,
    rows: usize,
    sign: f64,
    stop: f64,
    mut tec: impl FnMut(&[f64]) -> Result<(f64, DMatrix<f64>), E>,
    mut pull: impl FnMut(&[f64]) -> Result<Option<Vec<f64>>, E>,
) -> Result<Refined, E> {
    let n = q.len();
    let k = n.saturating_sub(rows);
    let done = |q: Vec<f64>, ending, steps| Ok(Refined { q, ending, steps });
    if k == 0 {
        return done(q, Ending::Degenerate, 0);
    }
    let mut signed = |q: &[f64]| -> Result<(f64, DMatrix<f64>), E> {
        let (v, j) = tec(q)?;
        Ok((sign * v, j))
    };
    let (mut f, mut j) = signed(&q)?;
    let mut radius = tolerance::REFINE_FIRST_STEP;
    let mut probe = vec![0.0; n];
    for steps in 0..tolerance::REFINE_ITERATIONS {
        let Some(model) = local_model(&q, f, &j, k, &mut probe, &mut signed)? else {
            return done(q, Ending::Degenerate, steps);
        };
        let gnorm = model.g.norm();
        if gnorm <= tolerance::REFINE_GRADIENT * f.abs().max(1.0) {
            return done(q, Ending::Critical, steps);
        }
        let newton = model.newton();
        // Steepest ascent's length: the model's maximum along g, or the radius.
        let curvature = model.g.dot(&(&model.h * &model.g)) / (gnorm * gnorm);
        let ascent = if curvature < 0.0 {
            gnorm / -curvature
        } else {
            f64::INFINITY
        };
        loop {
            let t = match &newton {
                Some(t) if t.norm() <= radius => t.clone(),
                Some(t) => t * (radius / t.norm()),
                None => &model.g * (ascent.min(radius) / gnorm),
            };
            let length = t.norm();
            if length < tolerance::REFINE_MIN_STEP {
                return done(q, Ending::Stalled, steps);
            }
            for (c, p) in probe.iter_mut().enumerate() {
                *p = q[c] + (0..k).map(|a| t[a] * model.v[(c, a)]).sum::<f64>();
            }
            let taken = match pull(&probe)? {
                Some(q2) => {
                    let (f2, j2) = signed(&q2)?;
                    (f2 > f).then_some((q2, f2, j2))
                }
                None => None,
            };
            if let Some((q2, f2, j2)) = taken {
                (q, f, j) = (q2, f2, j2);
                if f >= stop {
                    return done(q, Ending::Stopped, steps + 1);
                }
                radius = (2.0 * radius.max(length)).min(tolerance::REFINE_MAX_STEP);
                break;
            }
            radius = 0.5 * length;
        }
    }
    done(q, Ending::Capped, tolerance::REFINE_ITERATIONS)
}

/// The quadratic model of `f` on the manifold at a posture, in the coordinates of
/// an orthonormal basis `v` (n × k) of the Jacobian's null space.
struct LocalModel {
    v: DMatrix<f64>,
    g: DVector<f64>,
    h: DMatrix<f64>,
}

impl LocalModel {
    /// Newton's step `−H⁻¹g` when `H` is negative definite (the model has a
    /// maximum), else `None`.
    fn newton(&self) -> Option<DVector<f64>> {
        let chol = (-&self.h).cholesky()?;
        let t = chol.solve(&self.g);
        t.iter().all(|x| x.is_finite()).then_some(t)
    }
}

/// The local model at `q` (with `f` and the Jacobian `j` there), or `None` when a
/// value is not finite. `probe` is scratch of length n.
fn local_model<E>(
    q: &[f64],
    f: f64,
    j: &DMatrix<f64>,
    k: usize,
    probe: &mut [f64],
    signed: &mut impl FnMut(&[f64]) -> Result<(f64, DMatrix<f64>), E>,
) -> Result<Option<LocalModel>, E> {
    let n = q.len();
    let eig = (j.transpose() * j).symmetric_eigen();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let v = DMatrix::from_fn(n, k, |r, a| eig.eigenvectors[(r, order[a])]);
    let h = tolerance::REFINE_DIFFERENCE;
    let mut at = |probe: &mut [f64], dir: &dyn Fn(usize) -> f64, s: f64| {
        for (c, p) in probe.iter_mut().enumerate() {
            *p = q[c] + s * dir(c);
        }
        signed(probe)
    };
    // Along each tangent: the gradient, the second difference, the Jacobian's
    // derivative.
    let mut g = DVector::zeros(k);
    let mut hess = DMatrix::zeros(k, k);
    let mut dj = Vec::with_capacity(k);
    for a in 0..k {
        let dir = |c: usize| v[(c, a)];
        let (up, j_up) = at(probe, &dir, h)?;
        let (down, j_down) = at(probe, &dir, -h)?;
        g[a] = (up - down) / (2.0 * h);
        hess[(a, a)] = (up - 2.0 * f + down) / (h * h);
        dj.push((j_up - j_down) / (2.0 * h));
    }
    for a in 0..k {
        for b in a + 1..k {
            let dir = |c: usize| v[(c, a)] + v[(c, b)];
            let up = at(probe, &dir, h)?.0;
            let down = at(probe, &dir, -h)?.0;
            let mixed = (up + down - 2.0 * f) / (h * h) - hess[(a, a)] - hess[(b, b)];
            hess[(a, b)] = 0.5 * mixed;
            hess[(b, a)] = 0.5 * mixed;
        }
    }
    // The multipliers λ = J⁺ᵀ∇f = Σ_i (∇f·u_i) J u_i / σ_i² over the row space's
    // eigenvectors u_i (eigenvalues σ_i²).
    let rows = j.nrows();
    let mut lambda = DVector::zeros(rows);
    for &i in &order[k..] {
        let s2 = eig.eigenvalues[i];
        if s2 <= 0.0 {
            continue;
        }
        let u = eig.eigenvectors.column(i);
        let dir = |c: usize| u[c];
        let df = (at(probe, &dir, h)?.0 - f) / h;
        lambda += (j * u) * (df / s2);
    }
    for a in 0..k {
        for b in a..k {
            let va = v.column(a);
            let vb = v.column(b);
            let curvature = 0.5 * (&dj[a] * vb + &dj[b] * va);
            hess[(a, b)] -= lambda.dot(&curvature);
            if b != a {
                hess[(b, a)] = hess[(a, b)];
            }
        }
    }
    let finite = g.iter().chain(hess.iter()).all(|x| x.is_finite());
    Ok(finite.then_some(LocalModel { v, g, h: hess }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DVector;

    /// The unit sphere `|q|² = 1` in R^n (one constraint, so k = n − 1), its exact
    /// pull (radial projection) and `f` on it with its Jacobian `2qᵀ`.
    fn on_sphere(q: Vec<f64>, sign: f64, stop: f64, f: impl Fn(&DVector<f64>) -> f64) -> Refined {
        let tec = |q: &[f64]| -> Result<(f64, DMatrix<f64>), ()> {
            let v = DVector::from_column_slice(q);
            Ok((f(&v), DMatrix::from_fn(1, q.len(), |_, c| 2.0 * q[c])))
        };
        let pull = |q: &[f64]| -> Result<Option<Vec<f64>>, ()> {
            let v = DVector::from_column_slice(q);
            Ok(Some((&v / v.norm()).iter().copied().collect()))
        };
        let start = DVector::from_vec(q.clone()).normalize();
        refine(start.iter().copied().collect(), 1, sign, stop, tec, pull).unwrap()
    }

    /// A linear function on the sphere has its maximum at `a/|a|`; its Hessian on the
    /// sphere is all curvature (`−λ·∇²c`, the ambient Hessian is 0), so Newton's
    /// quadratic convergence in a few steps shows the constraint's curvature and
    /// the multipliers are in the model.
    #[test]
    fn newton_finds_a_linear_function_s_maximum_on_the_sphere_in_few_steps() {
        let a = DVector::from_vec(vec![1.0, -2.0, 0.5]);
        let r = on_sphere(vec![0.3, 0.9, 0.2], 1.0, f64::INFINITY, |q| a.dot(q));
        let want = a.normalize();
        let got = DVector::from_vec(r.q.clone());
        assert_eq!(r.ending, Ending::Critical, "{r:?}");
        assert!((got - &want).norm() < 1e-6, "{r:?} against {want:?}");
        assert!(r.steps <= 8, "{} steps", r.steps);
        // k = 1: the circle.
        let b = DVector::from_vec(vec![3.0, 4.0]);
        let r = on_sphere(vec![-1.0, 0.1], 1.0, f64::INFINITY, |q| b.dot(q));
        assert_eq!(r.ending, Ending::Critical, "{r:?}");
        assert!(
            (r.q[0] - 0.6).abs() < 1e-6 && (r.q[1] - 0.8).abs() < 1e-6,
            "{r:?}"
        );
        assert!(r.steps <= 8, "{} steps", r.steps);
    }

    /// `sign` = −1 finds the minimum; a quadratic form's extrema on the sphere are
    /// its eigenvectors (the least and the largest eigenvalue); `stop` ends the
    /// refinement as soon as it is passed.
    #[test]
    fn minimum_maximum_and_stop() {
        let m = DMatrix::from_row_slice(3, 3, &[3.0, 1.0, 0.0, 1.0, 2.0, 0.0, 0.0, 0.0, 1.0]);
        let eig = m.clone().symmetric_eigen();
        let form = |q: &DVector<f64>| q.dot(&(&m * q));
        let start = vec![0.5, 0.5, 0.7];
        let max = on_sphere(start.clone(), 1.0, f64::INFINITY, form);
        let min = on_sphere(start.clone(), -1.0, f64::INFINITY, form);
        let top = eig.eigenvalues.max();
        let least = eig.eigenvalues.min();
        let value = |r: &Refined| form(&DVector::from_vec(r.q.clone()));
        assert_eq!(max.ending, Ending::Critical);
        assert_eq!(min.ending, Ending::Critical);
        assert!((value(&max) - top).abs() < 1e-10, "{max:?}");
        assert!((value(&min) - least).abs() < 1e-10, "{min:?}");
        let stopped = on_sphere(start, 1.0, 2.0, form);
        assert_eq!(stopped.ending, Ending::Stopped);
        assert!(value(&stopped) >= 2.0 && value(&stopped) < top);
    }

    /// No tangent directions (as many constraints as variables): nothing moves.
    #[test]
    fn a_robot_that_is_not_redundant_is_left_alone() {
        let tec =
            |_: &[f64]| -> Result<(f64, DMatrix<f64>), ()> { Ok((1.0, DMatrix::identity(2, 2))) };
        let pull = |q: &[f64]| -> Result<Option<Vec<f64>>, ()> { Ok(Some(q.to_vec())) };
        let r = refine(vec![0.1, 0.2], 2, 1.0, f64::INFINITY, tec, pull).unwrap();
        assert_eq!(
            (r.q, r.ending, r.steps),
            (vec![0.1, 0.2], Ending::Degenerate, 0)
        );
    }
}
