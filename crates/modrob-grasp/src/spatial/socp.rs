//! A small primal–dual interior-point method for the exact-cone ray-shooting SOCP.
//!
//! The exact-cone counterpart of LP (2) (see [`super::conic`]) has six free variables
//! x and one 3-D second-order cone per contact (two per soft finger):
//!
//! ```text
//! minimise cᵀx  subject to  s_i = h_i − G_i x ∈ SOC(3),   c = −t,  h_i = e = (1, 0, 0),
//! ```
//!
//! where the rows of G_i are [g_i1 − P (± γ τ_i); −μ g_i2; −μ g_i3], i.e. s_i ∈ SOC(3)
//! says μ‖(g_i2ᵀx, g_i3ᵀx)‖ ≤ 1 − (g_i1 − P)ᵀx: the whole section D_i of cone i lies
//! on the near side of the hyperplane (w − P)ᵀx = 1 of eq. (3). Its dual is
//!
//! ```text
//! maximise −Σ_i z_i0  subject to  Σ_i G_iᵀ z_i = t,  z_i ∈ SOC(3),
//! ```
//!
//! t written as a conic combination of the cone sections; both optima equal z_max(t).
//!
//! The method (as in CVXOPT's `conelp` and ECOS) works on the homogeneous self-dual
//! embedding
//!
//! ```text
//! Gᵀz + cτ = 0,   s + Gx − hτ = 0,   κ + cᵀx + hᵀz = 0,   s, z ∈ K,  τ, κ ≥ 0,
//! ```
//!
//! whose solutions with τ > 0 are optimal pairs (x/τ, z/τ) and with κ > 0 and
//! cᵀx < 0 certify that the primal is unbounded (t outside the cone of the sections,
//! z_max = +∞). It starts at the centre of the cones (x = 0, s = z = e, τ = κ = 1;
//! the primal residual is zero there), takes Mehrotra predictor–corrector steps with
//! Nesterov–Todd scaling W_i per cone (W_i z_i = W_i⁻¹ s_i = λ_i), and solves each
//! Newton system through the 6 × 6 normal matrix H = Σ_i G_iᵀ W_i⁻² G_i, one
//! Cholesky factorisation per iteration for three right-hand sides, each refined once
//! against the unreduced residuals; Δs is taken from the linearised primal row, so the
//! primal residual stays exact however large W becomes near the optimum. The primal
//! itself is never infeasible (x = 0 is strictly feasible: s = h lies inside every
//! cone), so no primal-infeasibility certificate is needed.
//!
//! Every failure (a singular H, a step that stalls, the iteration limit) is reported
//! as [`SocpOutcome::Failed`], never a panic; the force-closure test then falls back
//! to clarabel. Tolerances: [`tolerance::SOCP_FEASIBILITY`], [`tolerance::SOCP_GAP`],
//! [`tolerance::SOCP_INFEASIBILITY`].

use super::tolerance;
use nalgebra::{Matrix3, Matrix3x6, Matrix6, Vector3, Vector6};

/// How the interior-point method ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SocpOutcome {
    /// Converged: z_max(t) = tᵀx and the optimal x (E of eq. (3)).
    Optimal {
        /// z_max(t).
        z: f64,
        /// The optimal x.
        x: Vector6<f64>,
        /// Interior-point iterations.
        iterations: usize,
    },
    /// A certificate of unboundedness was found: a direction x with tᵀx > 0 and
    /// −G_i x ∈ SOC(3) for every cone, so z_max(t) = +∞.
    Unbounded {
        /// Interior-point iterations.
        iterations: usize,
    },
    /// No answer within [`tolerance::SOCP_MAX_ITERATIONS`] iterations, a singular
    /// normal matrix (the cone rows do not span ℝ⁶), or a non-finite iterate.
    Failed,
}

/// Per-cone state: the constraint rows and the iterate of one SOC(3).
#[derive(Debug, Clone, Copy)]
struct Cone {
    /// The three rows of G_i.
    g: Matrix3x6<f64>,
    s: Vector3<f64>,
    z: Vector3<f64>,
    /// Nesterov–Todd scaling W_i and its inverse (both symmetric).
    w: Matrix3<f64>,
    winv: Matrix3<f64>,
    /// λ_i = W_i z_i = W_i⁻¹ s_i.
    lambda: Vector3<f64>,
    /// W_i⁻¹ G_i: H = Σ_i (W_i⁻¹ G_i)ᵀ (W_i⁻¹ G_i).
    wg: Matrix3x6<f64>,
    /// Δz₁ of the τ column (G Δx₁ − W²Δz₁ = h, GᵀΔz₁ = −c).
    z1: Vector3<f64>,
    /// The current direction's Δz and Δs.
    dz: Vector3<f64>,
    ds: Vector3<f64>,
    /// The predictor's W⁻¹Δs and WΔz (Mehrotra's second-order term).
    us_aff: Vector3<f64>,
    vz_aff: Vector3<f64>,
    /// Residual s + G x − hτ.
    rz: Vector3<f64>,
    /// Right-hand side d_s of the complementarity rows λ ∘ (WΔz + W⁻¹Δs) = d_s,
    /// and λ \ d_s.
    rs: Vector3<f64>,
    rs_l: Vector3<f64>,
    /// Right-hand side and solution (Δz) of the second block row of the reduced
    /// system, and scratch of its refinement.
    r2: Vector3<f64>,
    sol: Vector3<f64>,
    tmp: Vector3<f64>,
}

impl Cone {
    fn new(g: Matrix3x6<f64>) -> Self {
        let e = Vector3::new(1.0, 0.0, 0.0);
        let zero = Vector3::zeros();
        Self {
            g,
            s: e,
            z: e,
            w: Matrix3::identity(),
            winv: Matrix3::identity(),
            lambda: e,
            wg: g,
            z1: zero,
            dz: zero,
            ds: zero,
            us_aff: zero,
            vz_aff: zero,
            rz: zero,
            rs: zero,
            rs_l: zero,
            r2: zero,
            sol: zero,
            tmp: zero,
        }
    }
}

/// u₀² − ‖ū‖² computed as (u₀ − ‖ū‖)(u₀ + ‖ū‖), the Lorentz "determinant".
fn soc_det(u: &Vector3<f64>) -> f64 {
    // The entries are of the order of the problem's unit scale: no overflow to guard.
    let r = (u[1] * u[1] + u[2] * u[2]).sqrt();
    (u[0] - r) * (u[0] + r)
}

/// The Jordan product u ∘ v = (uᵀv, u₀ v̄ + v₀ ū) of SOC(3).
fn jordan(u: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(
        u.dot(v),
        u[0] * v[1] + v[0] * u[1],
        u[0] * v[2] + v[0] * u[2],
    )
}

/// The solution v of λ ∘ v = d (λ in the interior of the cone).
fn jordan_solve(lambda: &Vector3<f64>, d: &Vector3<f64>) -> Vector3<f64> {
    let l0 = lambda[0];
    let v0 = (l0 * d[0] - lambda[1] * d[1] - lambda[2] * d[2]) / soc_det(lambda);
    Vector3::new(
        v0,
        (d[1] - v0 * lambda[1]) / l0,
        (d[2] - v0 * lambda[2]) / l0,
    )
}

/// The largest α ≥ 0 with u + α d in SOC(3) (∞ if every α is), for u in its interior.
fn max_step(u: &Vector3<f64>, d: &Vector3<f64>) -> f64 {
    // q(α) = (u₀ + αd₀)² − ‖ū + αd̄‖² = aα² + 2bα + c with c > 0: the line leaves the
    // cone at the first positive root of q, or where u₀ + αd₀ turns negative.
    let a = d[0] * d[0] - d[1] * d[1] - d[2] * d[2];
    let b = u[0] * d[0] - u[1] * d[1] - u[2] * d[2];
    let c = soc_det(u).max(0.0);
    let mut alpha = f64::INFINITY;
    let disc = b * b - a * c;
    if (a < 0.0 || b < 0.0) && disc >= 0.0 {
        let denom = -b + disc.sqrt();
        alpha = if denom > 0.0 { c / denom } else { 0.0 };
    }
    if d[0] < 0.0 {
        alpha = alpha.min(-u[0] / d[0]);
    }
    alpha
}

/// The Nesterov–Todd scaling of a pair s, z in the interior of SOC(3). With s̄, z̄
/// normalised to unit Lorentz length (ūᵀJū = 1, J = diag(1, −1, −1)), the scaling
/// point w̄ = (s̄ + J z̄)/√(2(1 + s̄ᵀz̄)) and β = (sᵀJs / zᵀJz)^{1/4},
///
/// ```text
/// W = β [w̄₀  w̄₁ᵀ; w̄₁  I + w̄₁w̄₁ᵀ/(1 + w̄₀)],   W⁻¹ = β⁻¹ [w̄₀  −w̄₁ᵀ; −w̄₁  I + w̄₁w̄₁ᵀ/(1 + w̄₀)],
/// ```
///
/// a symmetric automorphism of the cone with W² z = s, so W z = W⁻¹ s = λ. `None`
/// if s or z left the interior.
fn nt_scaling(s: &Vector3<f64>, z: &Vector3<f64>) -> Option<(Matrix3<f64>, Matrix3<f64>)> {
    let (ds, dz) = (soc_det(s), soc_det(z));
    if !(ds > 0.0 && dz > 0.0 && s[0] > 0.0 && z[0] > 0.0) {
        return None;
    }
    let (a, b) = (ds.sqrt(), dz.sqrt());
    let beta = (a / b).sqrt();
    let sb = s / a;
    let zb = z / b;
    let inv = 1.0 / (2.0 * (1.0 + sb.dot(&zb))).sqrt();
    let (w0, w1, w2) = (
        (sb[0] + zb[0]) * inv,
        (sb[1] - zb[1]) * inv,
        (sb[2] - zb[2]) * inv,
    );
    let f = 1.0 / (1.0 + w0);
    let (b11, b12, b22) = (1.0 + w1 * w1 * f, w1 * w2 * f, 1.0 + w2 * w2 * f);
    let w = Matrix3::new(w0, w1, w2, w1, b11, b12, w2, b12, b22) * beta;
    let winv = Matrix3::new(w0, -w1, -w2, -w1, b11, b12, -w2, b12, b22) * (1.0 / beta);
    Some((w, winv))
}

/// The interior-point method's workspace: one per-cone state (rows, iterate, scaling) per second-order cone,
/// reused between problems (no allocation once it has held as many cones).
#[derive(Debug, Clone, Default)]
pub struct ExactConeIpm {
    cones: Vec<Cone>,
}

/// A search direction of the embedding (Δz, Δs are kept in the cones).
struct Step {
    dx: Vector6<f64>,
    dtau: f64,
    dkappa: f64,
}

/// Iterative-refinement passes of every reduced solve (the normal matrix loses
/// accuracy as the iterates approach the boundary of the cones).
const REFINEMENT_STEPS: usize = 1;

impl ExactConeIpm {
    /// An empty workspace.
    pub fn new() -> Self {
        Self::default()
    }

    /// Removes every cone.
    pub fn clear(&mut self) {
        self.cones.clear();
    }

    /// Adds the cone s = e − G_i x ∈ SOC(3) with the rows `rows` of G_i.
    pub fn push_cone(&mut self, rows: [Vector6<f64>; 3]) {
        let g = Matrix3x6::from_rows(&[
            rows[0].transpose(),
            rows[1].transpose(),
            rows[2].transpose(),
        ]);
        self.cones.push(Cone::new(g));
    }

    /// Number of cones.
    pub fn len(&self) -> usize {
        self.cones.len()
    }

    /// Whether there is no cone.
    pub fn is_empty(&self) -> bool {
        self.cones.is_empty()
    }

    /// Maximises tᵀx subject to e − G_i x ∈ SOC(3) for the cones pushed so far (see the
    /// module docs). Starts from the centre of the cones every time.
    pub fn solve(&mut self, t: &Vector6<f64>) -> SocpOutcome {
        let cones = &mut self.cones;
        if cones.is_empty() {
            // No constraint: bounded (z = 0) only for t = 0.
            return if t.iter().all(|&v| v == 0.0) {
                SocpOutcome::Optimal {
                    z: 0.0,
                    x: Vector6::zeros(),
                    iterations: 0,
                }
            } else {
                SocpOutcome::Unbounded { iterations: 0 }
            };
        }
        let e = Vector3::new(1.0, 0.0, 0.0);
        for k in cones.iter_mut() {
            k.s = e;
            k.z = e;
        }
        let c = -t;
        let c_norm = c.norm().max(1.0);
        let h_norm = (cones.len() as f64).sqrt();
        let degree = (cones.len() + 1) as f64;
        let mut x = Vector6::<f64>::zeros();
        let (mut tau, mut kappa) = (1.0f64, 1.0f64);

        for iteration in 0..tolerance::SOCP_MAX_ITERATIONS {
            // Residuals of the embedding.
            let mut rx = c * tau;
            let (mut hz, mut sz, mut rz_sq, mut gxs_sq) = (0.0, 0.0, 0.0, 0.0);
            for k in cones.iter_mut() {
                rx += k.g.tr_mul(&k.z);
                hz += k.z[0];
                sz += k.s.dot(&k.z);
                let gxs = k.g * x + k.s;
                gxs_sq += gxs.norm_squared();
                k.rz = gxs - e * tau;
                rz_sq += k.rz.norm_squared();
            }
            let cx = c.dot(&x);
            let rtau = kappa + cx + hz;
            let mu = (sz + tau * kappa) / degree;
            if !(mu.is_finite() && rtau.is_finite() && x.iter().all(|v| v.is_finite())) {
                return SocpOutcome::Failed;
            }

            // Termination: optimality of (x, z)/τ, or a certificate of unboundedness.
            let pres = rz_sq.sqrt() / (tau * h_norm);
            let dres = rx.norm() / (tau * c_norm);
            let (pcost, dcost) = (cx / tau, -hz / tau);
            let gap = sz / (tau * tau);
            let rel_gap = gap / pcost.abs().min(dcost.abs()).max(f64::MIN_POSITIVE);
            if pres < tolerance::SOCP_FEASIBILITY
                && dres < tolerance::SOCP_FEASIBILITY
                && (gap < tolerance::SOCP_GAP || rel_gap < tolerance::SOCP_GAP)
            {
                let x = x / tau;
                return SocpOutcome::Optimal {
                    z: t.dot(&x),
                    x,
                    iterations: iteration,
                };
            }
            if cx < 0.0 && gxs_sq.sqrt() / (h_norm * -cx) < tolerance::SOCP_INFEASIBILITY {
                return SocpOutcome::Unbounded {
                    iterations: iteration,
                };
            }

            // Nesterov–Todd scaling and the normal matrix H = Σ GᵀW⁻²G.
            let mut hmat = Matrix6::<f64>::zeros();
            for k in cones.iter_mut() {
                let Some((w, winv)) = nt_scaling(&k.s, &k.z) else {
                    return SocpOutcome::Failed;
                };
                k.w = w;
                k.winv = winv;
                k.lambda = w * k.z;
                k.wg = winv * k.g;
                hmat += k.wg.tr_mul(&k.wg);
            }
            let Some(chol) = hmat.cholesky() else {
                return SocpOutcome::Failed;
            };

            // The τ column: G Δx₁ − W²Δz₁ = h, GᵀΔz₁ = −c.
            for k in cones.iter_mut() {
                k.r2 = e;
            }
            let x1 = Self::reduced_solve(cones, &chol, &-c);
            let mut hz1 = 0.0;
            for k in cones.iter_mut() {
                k.z1 = k.sol;
                hz1 += k.z1[0];
            }
            // κ − τ(cᵀΔx₁ + hᵀΔz₁) = κ + τ‖WΔz₁‖² > 0.
            let denom_tau = kappa - tau * (c.dot(&x1) + hz1);

            // Predictor (affine scaling, σ = 0).
            for k in cones.iter_mut() {
                k.rs = -jordan(&k.lambda, &k.lambda);
            }
            let aff = Self::direction(
                cones,
                &chol,
                (&x1, denom_tau, &c),
                (-rx, 1.0, -rtau, -tau * kappa),
                (tau, kappa),
            );
            for k in cones.iter_mut() {
                k.vz_aff = k.w * k.dz;
                k.us_aff = k.rs_l - k.vz_aff;
            }
            let alpha_aff = Self::step_length(cones, &aff, tau, kappa).min(1.0);
            let sigma = (1.0 - alpha_aff).powi(3).clamp(0.0, 1.0);

            // Corrector: centring σμ and Mehrotra's second-order term.
            for k in cones.iter_mut() {
                k.rs =
                    e * (sigma * mu) - jordan(&k.lambda, &k.lambda) - jordan(&k.us_aff, &k.vz_aff);
            }
            let eta = 1.0 - sigma;
            let dkappa = sigma * mu - tau * kappa - aff.dtau * aff.dkappa;
            let step = Self::direction(
                cones,
                &chol,
                (&x1, denom_tau, &c),
                (-rx * eta, eta, -rtau * eta, dkappa),
                (tau, kappa),
            );
            let alpha_max = Self::step_length(cones, &step, tau, kappa);
            let alpha = (tolerance::SOCP_STEP_FRACTION * alpha_max).min(1.0);
            if alpha.is_nan() || alpha <= tolerance::SOCP_MIN_STEP {
                return SocpOutcome::Failed;
            }
            x += step.dx * alpha;
            tau += step.dtau * alpha;
            kappa += step.dkappa * alpha;
            for k in cones.iter_mut() {
                k.s += k.ds * alpha;
                k.z += k.dz * alpha;
            }
        }
        SocpOutcome::Failed
    }

    /// Solves the reduced system GᵀΔz = r₁, GΔx − W²Δz = r₂ (r₂ in `Cone::r2`,
    /// Δz into `Cone::sol`) through the normal equations H Δx = r₁ + Σ GᵀW⁻² r₂,
    /// Δz = W⁻²(GΔx − r₂), with [`REFINEMENT_STEPS`] passes of iterative
    /// refinement on the unreduced residuals. Returns Δx.
    fn reduced_solve(
        cones: &mut [Cone],
        chol: &nalgebra::Cholesky<f64, nalgebra::U6>,
        r1: &Vector6<f64>,
    ) -> Vector6<f64> {
        // First pass: the right-hand sides are (r₁, r₂); `tmp` holds the current r₂.
        for k in cones.iter_mut() {
            k.tmp = k.r2;
            k.sol = Vector3::zeros();
        }
        let mut dx = Vector6::zeros();
        let mut e1 = *r1;
        for pass in 0..=REFINEMENT_STEPS {
            if pass > 0 {
                // Residuals of the current solution: e₁ = r₁ − GᵀΔz, e₂ = r₂ − (GΔx − W²Δz).
                e1 = *r1;
                for k in cones.iter_mut() {
                    e1 -= k.g.tr_mul(&k.sol);
                    k.tmp = k.r2 - (k.g * dx - k.w * (k.w * k.sol));
                }
            }
            let mut rhs = e1;
            for k in cones.iter_mut() {
                // W⁻¹ e₂, kept in tmp until the correction of Δx is known.
                k.tmp = k.winv * k.tmp;
                rhs += k.wg.tr_mul(&k.tmp);
            }
            let ddx = chol.solve(&rhs);
            dx += ddx;
            for k in cones.iter_mut() {
                k.sol += k.winv * (k.wg * ddx - k.tmp);
            }
        }
        dx
    }

    /// One Newton direction of the embedding for the complementarity right-hand
    /// sides d_s already in `Cone::rs` and `rhs` = (d_x, η, d_τ, d_κ): GᵀΔz + cΔτ =
    /// d_x, Δs + GΔx − hΔτ = −η r_z, Δκ + cᵀΔx + hᵀΔz = d_τ, κΔτ + τΔκ = d_κ.
    /// `tau_column` is (Δx₁, κ + τ‖WΔz₁‖², c), `point` is (τ, κ). Leaves Δz, Δs in
    /// the cones.
    fn direction(
        cones: &mut [Cone],
        chol: &nalgebra::Cholesky<f64, nalgebra::U6>,
        tau_column: (&Vector6<f64>, f64, &Vector6<f64>),
        rhs: (Vector6<f64>, f64, f64, f64),
        point: (f64, f64),
    ) -> Step {
        let (x1, denom_tau, c) = tau_column;
        let (dx_rhs, eta, dtau_rhs, dkappa_rhs) = rhs;
        let (tau, kappa) = point;
        // r₂ = d_z − W(λ \ d_s): the complementarity rows eliminated through
        // Δs = W(λ \ d_s) − W²Δz.
        for k in cones.iter_mut() {
            k.rs_l = jordan_solve(&k.lambda, &k.rs);
            k.r2 = -k.rz * eta - k.w * k.rs_l;
        }
        let x2 = Self::reduced_solve(cones, chol, &dx_rhs);
        let hz2: f64 = cones.iter().map(|k| k.sol[0]).sum();
        let dtau = (dkappa_rhs - tau * dtau_rhs + tau * (c.dot(&x2) + hz2)) / denom_tau;
        let dx = x2 + x1 * dtau;
        let e = Vector3::new(1.0, 0.0, 0.0);
        for k in cones.iter_mut() {
            k.dz = k.sol + k.z1 * dtau;
            // Δs from the primal row, Δs = −η r_z − GΔx + hΔτ, rather than from the
            // complementarity rows (W(λ \ d_s − WΔz) cancels badly when W is large),
            // so that the primal residual stays exact.
            k.ds = -k.rz * eta - k.g * dx + e * dtau;
        }
        let dkappa = (dkappa_rhs - kappa * dtau) / tau;
        Step { dx, dtau, dkappa }
    }

    /// The largest step keeping s, z in the cones and τ, κ non-negative.
    fn step_length(cones: &[Cone], step: &Step, tau: f64, kappa: f64) -> f64 {
        let mut alpha = f64::INFINITY;
        if step.dtau < 0.0 {
            alpha = alpha.min(-tau / step.dtau);
        }
        if step.dkappa < 0.0 {
            alpha = alpha.min(-kappa / step.dkappa);
        }
        for k in cones {
            alpha = alpha.min(max_step(&k.s, &k.ds)).min(max_step(&k.z, &k.dz));
        }
        alpha
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nt_scaling_maps_z_and_s_to_the_same_lambda() {
        let pairs = [
            ([2.0, 0.3, -1.1], [1.5, -0.7, 0.4]),
            ([1.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
            ([1.0, 0.99, 0.0], [3.0, -0.2, 2.9]),
            ([1e-3, 0.0, 5e-4], [40.0, 30.0, -1.0]),
        ];
        for (s, z) in pairs {
            let (s, z) = (Vector3::from(s), Vector3::from(z));
            let (w, winv) = nt_scaling(&s, &z).unwrap();
            assert!((w * winv - Matrix3::identity()).amax() < 1e-9);
            let lambda = w * z;
            assert!((lambda - winv * s).amax() < 1e-9 * lambda.amax(), "{s} {z}");
            // W is an automorphism of the cone: λ lies inside it.
            assert!(soc_det(&lambda) > 0.0 && lambda[0] > 0.0);
        }
        assert!(nt_scaling(&Vector3::new(1.0, 1.0, 0.0), &Vector3::x()).is_none());
    }

    #[test]
    fn jordan_solve_inverts_the_product() {
        let l = Vector3::new(2.0, 0.3, -1.1);
        let v = Vector3::new(-0.5, 1.7, 0.2);
        let d = jordan(&l, &v);
        assert!((jordan_solve(&l, &d) - v).amax() < 1e-12);
    }

    #[test]
    fn max_step_finds_the_boundary() {
        let u = Vector3::new(1.0, 0.0, 0.0);
        let d = Vector3::new(0.0, 1.0, 0.0);
        assert!((max_step(&u, &d) - 1.0).abs() < 1e-12);
        let d = Vector3::new(-1.0, 0.0, 0.0);
        assert!((max_step(&u, &d) - 1.0).abs() < 1e-12);
        let d = Vector3::new(1.0, 0.5, 0.0);
        assert_eq!(max_step(&u, &d), f64::INFINITY);
    }
}

#[cfg(test)]
mod problem_tests {
    use super::*;
    use crate::spatial::conic::{exact_cone_rows, solve_exact_cone_clarabel, ConicOutcome};
    use crate::spatial::*;

    fn grasp(name: &str) -> Grasp {
        let text = std::fs::read_to_string(format!(
            "{}/../../fixtures/grasps/{name}",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap();
        GraspInput::from_json(&text).unwrap().to_grasp().unwrap()
    }

    fn ipm_for(g: &Grasp, p: &Vector6<f64>) -> ExactConeIpm {
        let mut rows = Vec::new();
        exact_cone_rows(g, p, &mut rows);
        let mut ipm = ExactConeIpm::new();
        for r in &rows {
            ipm.push_cone(*r);
        }
        ipm
    }

    #[test]
    fn agrees_with_clarabel_on_the_examples() {
        for name in [
            "zq-example1-mu03.json",
            "zq-example1-mu05.json",
            "zq-example2-three-fingers.json",
            "zq-example2-four-fingers.json",
        ] {
            let g = grasp(name);
            let p = raw_centroid(&g);
            let t = -p / p.norm();
            let SocpOutcome::Optimal { z, x, iterations } = ipm_for(&g, &p).solve(&t) else {
                panic!("{name}: not solved");
            };
            assert!(iterations < 30, "{name}: {iterations} iterations");
            let Ok(ConicOutcome::Optimal { z: zc, .. }) = solve_exact_cone_clarabel(&g, &p, &t)
            else {
                panic!("{name}: clarabel did not solve it");
            };
            assert!(
                (z - zc).abs() <= tolerance::SOCP_CLARABEL_AGREEMENT * zc.abs().max(1.0),
                "{name}: ipm {z} clarabel {zc}"
            );
            assert!((t.dot(&x) - z).abs() < 1e-12);
        }
    }

    #[test]
    fn whitening_keeps_z_max_and_makes_the_rows_isotropic() {
        use crate::spatial::conic::ConeWhitening;
        for name in ["zq-example1-mu05.json", "zq-example2-four-fingers.json"] {
            let g = grasp(name);
            let p = raw_centroid(&g);
            let mut rows = Vec::new();
            exact_cone_rows(&g, &p, &mut rows);
            let whitening = ConeWhitening::new(&rows).unwrap();
            let mut white = rows.clone();
            whitening.apply(&mut white);
            let mut scatter = Matrix6::zeros();
            for r in white.iter().flatten() {
                scatter += r * r.transpose();
            }
            assert!((scatter - Matrix6::identity()).amax() < 1e-12, "{name}");
            let solve = |rows: &[[Vector6<f64>; 3]], p: &Vector6<f64>| {
                let mut ipm = ExactConeIpm::new();
                for r in rows {
                    ipm.push_cone(*r);
                }
                match ipm.solve(&(-p / p.norm())) {
                    SocpOutcome::Optimal { z, x, .. } => (z * p.norm(), x),
                    other => panic!("{name}: {other:?}"),
                }
            };
            let (z, _) = solve(&rows, &p);
            let pw = whitening.wrench(&p);
            let (zw, xw) = solve(&white, &pw);
            assert!((z - zw).abs() < 1e-9 * z.max(1.0), "{name}: {z} vs {zw}");
            // L⁻ᵀx′ is feasible and optimal for the original rows.
            let back = whitening.facet(&xw);
            assert!((-p.dot(&back) - z).abs() < 1e-9 * z.max(1.0), "{name}");
            for r in &rows {
                let rim = r[1].dot(&back).hypot(r[2].dot(&back));
                assert!(rim <= 1.0 - r[0].dot(&back) + 1e-7 * back.norm().max(1.0));
            }
        }
    }

    #[test]
    fn a_point_outside_the_sections_is_unbounded() {
        // P far outside conv(D) (force component 10 against |f| ≤ √(1 + μ²)): the ray
        // x = s e₁ stays feasible for every s, so z_max(e₁) = +∞.
        let g = grasp("zq-example1-mu05.json");
        let mut p = raw_centroid(&g);
        p[0] += 10.0;
        let t = Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        assert!(matches!(
            ipm_for(&g, &p).solve(&t),
            SocpOutcome::Unbounded { .. }
        ));
        assert_eq!(
            solve_exact_cone_clarabel(&g, &p, &t).unwrap(),
            ConicOutcome::Unbounded
        );
    }

    #[test]
    fn degenerate_problems_end_without_panic() {
        let mut ipm = ExactConeIpm::new();
        // No cone at all.
        assert!(matches!(
            ipm.solve(&Vector6::x()),
            SocpOutcome::Unbounded { .. }
        ));
        assert!(matches!(
            ipm.solve(&Vector6::zeros()),
            SocpOutcome::Optimal { z, .. } if z == 0.0
        ));
        // One cone: the rows span only ℝ³, the normal matrix is singular.
        ipm.push_cone([Vector6::x(), Vector6::y(), Vector6::z()]);
        assert!(!ipm.is_empty() && ipm.len() == 1);
        let out = ipm.solve(&Vector6::new(0.0, 0.0, 0.0, 1.0, 0.0, 0.0));
        assert!(!matches!(out, SocpOutcome::Optimal { .. }), "{out:?}");
        // Zero rows (frictionless contacts give zero tangent rows) and a NaN direction.
        ipm.clear();
        ipm.push_cone([Vector6::zeros(); 3]);
        assert_eq!(ipm.solve(&Vector6::x()), SocpOutcome::Failed);
        assert_eq!(ipm.solve(&Vector6::repeat(f64::NAN)), SocpOutcome::Failed);
    }
}
