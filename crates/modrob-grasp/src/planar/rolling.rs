//! Rolling manipulation (thesis 7.4.5.1): the planar contact equations
//! (7.52)–(7.53) integrated for a commanded object motion, with the fingers'
//! inverse kinematics giving the joint trajectories, stopped before force
//! closure, reachability, the fingertip surface or non-interference is lost.
//!
//! # Conventions
//!
//! The object curve `p(u)` runs counter-clockwise (object on its left) with the
//! outward normal `n⁺`, curvature `k_o > 0` where convex and `M_o = ‖p′(u)‖`. The
//! fingertip of finger i is a circle of radius r in its frame F_i, named by the
//! angle `φ_f` ([`crate::planar::hand`]; `u_fi = φ_f`, `k_fi = 1/r`, `M_fi = r`).
//! The object frame O turns by ψ about its origin and moves with it; fingertip i's
//! frame has the world angle `α_i`. With `θ̇_i = α̇_i − ψ̇` (the rate of F_i
//! relative to O, so that (7.52)–(7.53) hold with the printed signs for these
//! parametrisations) and `v_ti` the sliding velocity (fingertip minus object along
//! the object's tangent), the contact moves by
//!
//! ```text
//! u̇_oi = (k_o + k_fi)⁻¹ M_o⁻¹  ( θ̇_i + k_fi v_ti)     (7.52)
//! u̇_fi = (k_o + k_fi)⁻¹ M_fi⁻¹ (−θ̇_i + k_o  v_ti)     (7.53)
//! ```
//!
//! (derived in the module tests from the contact's geometry). Without sliding
//! (`v_t = 0`) the arc lengths travelled on object and fingertip are equal and
//! opposite: `M_o du_o + M_f du_f = 0`.
//!
//! By default the fingertips do not spin (`α̇ = 0`): then `θ̇ = −ψ̇` and the
//! contact parameter obeys `dτ(u_o)/dψ = −1` for the *rolling coordinate*
//! `τ(u) = ∫ M_o (k_o + k_f) du` ([`RollingChart`]) — a closed form of the
//! integral that the planner ([`crate::planar::gaits`]) uses and the integrator
//! is tested against.

use super::curve::{check_friction, PlanarCurve};
use super::hand::{wrap_pi, Hand, Outline, Violation};
use super::modes::fc_grasp_id;
use super::{tolerance, PlanarError};
use nalgebra::{Rotation2, Vector2};
use serde::Serialize;

/// Eqs. (7.52)–(7.53): the rates `(u̇_o, u̇_f)` of the contact parameters on the
/// object and on the finger, from the curvatures `k_o`, `k_f` and tangent
/// magnitudes `M_o`, `M_f` at the contact, the relative angular velocity `θ̇`
/// and the sliding velocity `v_t` (see the module docs for the signs).
pub fn contact_rates(
    k_o: f64,
    m_o: f64,
    k_f: f64,
    m_f: f64,
    theta_dot: f64,
    v_t: f64,
) -> (f64, f64) {
    let k = k_o + k_f;
    (
        (theta_dot + k_f * v_t) / (k * m_o),
        (-theta_dot + k_o * v_t) / (k * m_f),
    )
}

/// Five-point Gauss–Legendre nodes and weights on [−1, 1].
const GL5: [(f64, f64); 5] = [
    (0.0, 0.568_888_888_888_888_9),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_08),
    (0.906_179_845_938_664, 0.236_926_885_056_189_08),
];

fn gauss(a: f64, b: f64, f: impl Fn(f64) -> f64) -> f64 {
    let (m, h) = ((a + b) / 2.0, (b - a) / 2.0);
    GL5.iter().map(|&(x, w)| w * f(m + h * x)).sum::<f64>() * h
}

/// The rolling coordinate of a closed counter-clockwise curve against a circular
/// fingertip of radius r: `τ(u) = ∫₀ᵘ M_o(u)(k_o(u) + 1/r) du = γ(u) − γ(0) + s(u)/r`
/// (γ the tangent's angle, s the arc length), and its inverse.
///
/// A fingertip that rolls without sliding or spinning while the object turns by
/// Δψ moves its contact from `u` to `τ⁻¹(τ(u) − Δψ)` (integrate (7.52) with
/// `θ̇ = −ψ̇`). τ increases by the period `T = 2π + L/r` (L the perimeter) once
/// round the curve.
#[derive(Debug, Clone)]
pub struct RollingChart<'c, C: PlanarCurve + ?Sized> {
    curve: &'c C,
    r: f64,
    lo: f64,
    h: f64,
    /// τ and s at the nodes `lo + k h`, k = 0..=K.
    tau: Vec<f64>,
    arc: Vec<f64>,
}

impl<'c, C: PlanarCurve + ?Sized> RollingChart<'c, C> {
    /// The chart of `curve` for fingertips of radius `tip_radius`. The curve must
    /// be closed and counter-clockwise, and the fingertip must be able to roll
    /// everywhere on it: `k_o + 1/r > 0` (no concavity sharper than the fingertip).
    pub fn new(curve: &'c C, tip_radius: f64) -> Result<Self, PlanarError> {
        let bad = |reason: String| PlanarError::InvalidOption {
            what: "rolling",
            reason,
        };
        if !(tip_radius.is_finite() && tip_radius > 0.0) {
            return Err(bad(format!(
                "fingertip radius {tip_radius} must be positive"
            )));
        }
        if !curve.is_closed() || curve.orientation() < 0.0 {
            return Err(bad(
                "the object must be a closed counter-clockwise curve".into()
            ));
        }
        let (lo, hi) = curve.domain();
        let n = tolerance::ROLLING_CHART_NODES;
        let h = (hi - lo) / n as f64;
        let kf = 1.0 / tip_radius;
        let (mut tau, mut arc) = (vec![0.0; n + 1], vec![0.0; n + 1]);
        for k in 0..n {
            let (a, b) = (lo + k as f64 * h, lo + (k + 1) as f64 * h);
            let kk = curve.curvature(a);
            if kk.is_nan() || kk + kf <= 0.0 {
                return Err(bad(format!(
                    "a fingertip of radius {tip_radius} cannot roll over u = {a:.4}: the object's curvature there is {kk:.4} < −1/r"
                )));
            }
            arc[k + 1] = arc[k] + gauss(a, b, |u| curve.derivative(u).norm());
            tau[k + 1] = tau[k] + gauss(a, b, |u| g(curve, kf, u));
        }
        Ok(RollingChart {
            curve,
            r: tip_radius,
            lo,
            h,
            tau,
            arc,
        })
    }

    /// The period T of τ (one turn round the curve).
    pub fn period(&self) -> f64 {
        self.tau[self.tau.len() - 1]
    }

    /// The perimeter L.
    pub fn perimeter(&self) -> f64 {
        self.arc[self.arc.len() - 1]
    }

    /// The fingertip radius r.
    pub fn tip_radius(&self) -> f64 {
        self.r
    }

    fn locate(&self, u: f64) -> (usize, f64, f64) {
        let u = self.curve.wrap(u);
        let n = self.tau.len() - 1;
        let k = (((u - self.lo) / self.h).floor() as usize).min(n - 1);
        (k, self.lo + k as f64 * self.h, u)
    }

    /// τ(u) in `[0, T)`, u wrapped into the domain.
    pub fn tau(&self, u: f64) -> f64 {
        let (k, a, u) = self.locate(u);
        let kf = 1.0 / self.r;
        self.tau[k] + gauss(a, u, |x| g(self.curve, kf, x))
    }

    /// The arc length `s(u) = ∫ M_o du` from the start of the domain, u wrapped.
    pub fn arc_length(&self, u: f64) -> f64 {
        let (k, a, u) = self.locate(u);
        self.arc[k] + gauss(a, u, |x| self.curve.derivative(x).norm())
    }

    /// τ⁻¹: the parameter u in the domain with `τ(u) = t (mod T)`, by bisection of
    /// the node table and Newton steps on the quadrature.
    pub fn u_at(&self, t: f64) -> f64 {
        let t = t.rem_euclid(self.period());
        let k = match self
            .tau
            .binary_search_by(|x| x.partial_cmp(&t).unwrap_or(std::cmp::Ordering::Less))
        {
            Ok(k) => return self.lo + k as f64 * self.h,
            Err(k) => k.saturating_sub(1).min(self.tau.len() - 2),
        };
        let (a, b) = (
            self.lo + k as f64 * self.h,
            self.lo + (k + 1) as f64 * self.h,
        );
        let (ta, tb) = (self.tau[k], self.tau[k + 1]);
        let mut u = a + (t - ta) / (tb - ta) * self.h;
        let kf = 1.0 / self.r;
        for _ in 0..8 {
            let f = ta + gauss(a, u, |x| g(self.curve, kf, x)) - t;
            let step = f / g(self.curve, kf, u);
            u = (u - step).clamp(a, b);
            if step.abs() <= tolerance::ROLLING_NEWTON * self.h {
                break;
            }
        }
        self.curve.wrap(u)
    }
}

/// `M_o (k_o + k_f)`, the integrand of τ.
fn g<C: PlanarCurve + ?Sized>(curve: &C, kf: f64, u: f64) -> f64 {
    let m = curve.derivative(u).norm();
    m * (curve.curvature(u) + kf)
}

/// The commanded object motion: a constant twist of the object frame in the world.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ObjectMotion {
    /// The object's angular velocity ψ̇ (radians per unit time).
    pub omega: f64,
    /// The velocity of the object frame's origin.
    pub velocity: [f64; 2],
    /// The fingertips' angular velocity as a multiple of ψ̇ (`α̇_i = spin·ψ̇`; 0:
    /// the fingertips do not spin, the default).
    pub spin: f64,
    /// One finger that slides (7.4.5.4): `(finger, v_t)`, 0-based, with the
    /// sliding velocity `v_t` of (7.52)–(7.53). The others roll; the phase then
    /// needs the other fingers to form a force-closure grasp by themselves (an
    /// FC-2 region for three fingers), the sliding finger's friction being a
    /// disturbance they balance.
    pub sliding: Option<(usize, f64)>,
}

impl ObjectMotion {
    /// A rotation about the object frame's origin at unit rate, the fingertips not
    /// spinning: the default of `modrob grasp manipulate`.
    pub fn rotation() -> Self {
        ObjectMotion {
            omega: 1.0,
            velocity: [0.0, 0.0],
            spin: 0.0,
            sliding: None,
        }
    }
}

/// One instant of a manipulation: the object's pose and every finger's contact
/// and posture.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HandState {
    /// The object's angle ψ (radians).
    pub psi: f64,
    /// The object frame's origin in the world.
    pub centre: [f64; 2],
    /// The contacts `u_oi` on the object curve (object frame parameters).
    pub contacts: Vec<f64>,
    /// The contacts `φ_fi = u_fi` on the fingertips.
    pub tip_contacts: Vec<f64>,
    /// The fingertip frames' world angles `α_i`.
    pub tip_angles: Vec<f64>,
    /// The joint angles `[q1, q2, q3]` of every finger (radians, continuous along
    /// a rolling phase).
    pub joints: Vec<[f64; 3]>,
    /// FCGRASPID (7.4.3.2) of the grasp: the FC-contact sets, 0-based fingers.
    pub fc_sets: Vec<Vec<usize>>,
}

/// How a rolling phase ended.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum RollEnd {
    /// The commanded motion was completed.
    Completed,
    /// The next step would violate a constraint (for the 0-based finger, where one
    /// finger is to blame).
    Stopped {
        /// What would be lost.
        violation: Violation,
        /// The finger concerned, if one.
        finger: Option<usize>,
    },
}

/// The result of [`Manipulation::roll`]: every state is valid.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RollOutcome {
    /// The states at the start and after each accepted step.
    pub states: Vec<HandState>,
    /// Why the phase ended.
    pub end: RollEnd,
}

/// A hand manipulating one object with friction μ: the context of rolling and of
/// the gait planner.
#[derive(Debug, Clone)]
pub struct Manipulation<'a, C: PlanarCurve + ?Sized> {
    /// The object.
    pub curve: &'a C,
    /// The friction coefficient μ.
    pub mu: f64,
    /// The hand.
    pub hand: &'a Hand,
    outline: Outline,
}

impl<'a, C: PlanarCurve + ?Sized> Manipulation<'a, C> {
    /// The context; checks μ and the hand.
    pub fn new(curve: &'a C, mu: f64, hand: &'a Hand) -> Result<Self, PlanarError> {
        let mu = check_friction(mu)?;
        hand.check()?;
        if !curve.is_closed() {
            return Err(PlanarError::InvalidOption {
                what: "manipulation",
                reason: "the object must be a closed curve".into(),
            });
        }
        Ok(Manipulation {
            curve,
            mu,
            hand,
            outline: Outline::new(curve),
        })
    }

    /// The world position of fingertip centre i for contact `u` at object pose
    /// `(psi, centre)`: `c + R(ψ)(p(u) + r n⁺(u))`.
    pub fn tip_centre(&self, psi: f64, centre: Vector2<f64>, u: f64) -> Vector2<f64> {
        let r = self.hand.tip_radius;
        Rotation2::new(psi) * (self.curve.point(u) + self.curve.outward_normal(u) * r) + centre
    }

    /// The fingertip contact `φ_f` of a fingertip at world angle `alpha` touching
    /// the object at `u` (pose angle `psi`): the angle of `−R(ψ)n⁺(u)` from α.
    pub fn tip_contact(&self, psi: f64, u: f64, alpha: f64) -> f64 {
        let n = Rotation2::new(psi) * self.curve.outward_normal(u);
        wrap_pi((-n.y).atan2(-n.x) - alpha)
    }

    /// The state of the hand with contacts `u` on the object at pose
    /// `(psi, centre)`, fingertip contacts `tip` and fingertip angles `alpha`, all
    /// checked: the joint angles by IK (unwrapped next to `prev`, if given), and
    /// FCGRASPID. Err names the first violation and the finger concerned.
    pub fn state(
        &self,
        psi: f64,
        centre: Vector2<f64>,
        u: &[f64],
        tip: &[f64],
        alpha: &[f64],
        prev: Option<&[[f64; 3]]>,
    ) -> Result<HandState, (Violation, Option<usize>)> {
        let n = self.hand.len();
        assert!(u.len() == n && tip.len() == n && alpha.len() == n);
        let u: Vec<f64> = u.iter().map(|&x| self.curve.wrap(x)).collect();
        let u = &u[..];
        let poly = self.outline.placed(psi, centre);
        let mut joints = Vec::with_capacity(n);
        for i in 0..n {
            if tip[i].abs() > self.hand.tip_arc {
                return Err((Violation::TipSurface, Some(i)));
            }
            let c = self.tip_centre(psi, centre, u[i]);
            let mut q = self
                .hand
                .ik(i, c, alpha[i])
                .ok_or((Violation::Unreachable, Some(i)))?;
            if let Some(p) = prev {
                for k in 0..3 {
                    q[k] = p[i][k] + wrap_pi(q[k] - p[i][k]);
                }
            }
            if !self.hand.finger_object_ok(i, &q, &poly) {
                return Err((Violation::FingerObject, Some(i)));
            }
            joints.push(q);
        }
        for i in 0..n {
            for j in i + 1..n {
                if !self.hand.fingers_apart(i, &joints[i], j, &joints[j]) {
                    return Err((Violation::FingerFinger, Some(j)));
                }
            }
        }
        let fc_sets = match fc_grasp_id(self.curve, u, self.mu) {
            Ok(s) => s,
            Err(PlanarError::CoincidentContacts { .. }) => {
                return Err((Violation::CoincidentContacts, None))
            }
            Err(_) => return Err((Violation::OffTheCurve, None)),
        };
        if fc_sets.is_empty() {
            return Err((Violation::ForceClosureLost, None));
        }
        Ok(HandState {
            psi,
            centre: [centre.x, centre.y],
            contacts: u.iter().map(|&x| self.curve.wrap(x)).collect(),
            tip_contacts: tip.to_vec(),
            tip_angles: alpha.to_vec(),
            joints,
            fc_sets,
        })
    }

    /// The state of a fresh grasp: contacts `u` at pose angle `psi` (object frame's
    /// origin at the world origin), fingertip angles `alpha`, the fingertip contacts
    /// from the geometry.
    pub fn grasp(
        &self,
        psi: f64,
        u: &[f64],
        alpha: &[f64],
    ) -> Result<HandState, (Violation, Option<usize>)> {
        let tip: Vec<f64> = u
            .iter()
            .zip(alpha)
            .map(|(&u, &a)| self.tip_contact(psi, u, a))
            .collect();
        self.state(psi, Vector2::zeros(), u, &tip, alpha, None)
    }

    /// The rates `(u̇_o, u̇_f, α̇)` of one finger sliding at `v_t`, (7.52)–(7.53).
    fn rates(&self, motion: &ObjectMotion, u: f64, v_t: f64) -> (f64, f64, f64) {
        let r = self.hand.tip_radius;
        let alpha_dot = motion.spin * motion.omega;
        let theta_dot = alpha_dot - motion.omega;
        let m_o = self.curve.derivative(u).norm();
        let (uo, uf) = contact_rates(self.curve.curvature(u), m_o, 1.0 / r, r, theta_dot, v_t);
        (uo, uf, alpha_dot)
    }

    /// Rolls the hand from `start` under `motion` for `duration`, in `steps` equal
    /// fourth-order Runge–Kutta steps of (7.52)–(7.53) (without sliding unless
    /// `motion.sliding` names a finger); every step is checked by
    /// [`state`](Self::state) and the phase stops *before* the first step that
    /// would lose force closure (of the fingers that do not slide, when one
    /// does), reachability, the fingertip surface or non-interference.
    pub fn roll(
        &self,
        start: &HandState,
        motion: &ObjectMotion,
        duration: f64,
        steps: usize,
    ) -> RollOutcome {
        let n = self.hand.len();
        let dt = duration / steps.max(1) as f64;
        let mut states = vec![start.clone()];
        let mut y: Vec<[f64; 3]> = (0..n)
            .map(|i| {
                [
                    start.contacts[i],
                    start.tip_contacts[i],
                    start.tip_angles[i],
                ]
            })
            .collect();
        let c0 = Vector2::new(start.centre[0], start.centre[1]);
        let v = Vector2::new(motion.velocity[0], motion.velocity[1]);
        for s in 1..=steps.max(1) {
            for (i, yi) in y.iter_mut().enumerate() {
                let v_t = match motion.sliding {
                    Some((f, v)) if f == i => v,
                    _ => 0.0,
                };
                let f = |u: f64| {
                    let (a, b, c) = self.rates(motion, u, v_t);
                    [a, b, c]
                };
                let k1 = f(yi[0]);
                let k2 = f(yi[0] + dt / 2.0 * k1[0]);
                let k3 = f(yi[0] + dt / 2.0 * k2[0]);
                let k4 = f(yi[0] + dt * k3[0]);
                for d in 0..3 {
                    yi[d] += dt / 6.0 * (k1[d] + 2.0 * k2[d] + 2.0 * k3[d] + k4[d]);
                }
            }
            let t = s as f64 * dt;
            let psi = start.psi + motion.omega * t;
            let u: Vec<f64> = y.iter().map(|x| x[0]).collect();
            let tip: Vec<f64> = y.iter().map(|x| x[1]).collect();
            let alpha: Vec<f64> = y.iter().map(|x| x[2]).collect();
            let prev = &states[states.len() - 1].joints;
            match self.state(psi, c0 + v * t, &u, &tip, &alpha, Some(prev)) {
                Ok(st) => {
                    if let Some((f, _)) = motion.sliding {
                        if !st.fc_sets.iter().any(|s| !s.contains(&f)) {
                            return RollOutcome {
                                states,
                                end: RollEnd::Stopped {
                                    violation: Violation::ForceClosureLost,
                                    finger: Some(f),
                                },
                            };
                        }
                    }
                    states.push(st)
                }
                Err((violation, finger)) => {
                    return RollOutcome {
                        states,
                        end: RollEnd::Stopped { violation, finger },
                    }
                }
            }
        }
        RollOutcome {
            states,
            end: RollEnd::Completed,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planar::{Disk, Ellipse};
    use std::f64::consts::TAU;

    const HAND: &str = include_str!("../../../../fixtures/hands/fig7-14-three-fingers.toml");

    #[test]
    fn the_contact_equations_follow_from_the_geometry() {
        // Slip velocity of fingertip against object, from the contact geometry:
        // v = (ψ̇ − α̇) r + M_o (1 + r k_o) u̇_o (derived in the module docs); (7.52)
        // with v_t must reproduce it, and (7.53) the motion of the contact on the tip.
        let e = Ellipse::new(4.0, 2.5).unwrap();
        let r = 0.7;
        for (u, psi_dot, alpha_dot, v_t) in [
            (0.3, 1.0, 0.0, 0.0),
            (2.0, -0.4, 0.7, 0.2),
            (4.5, 0.3, -1.1, -0.5),
        ] {
            let (k, m) = (e.curvature(u), e.derivative(u).norm());
            let theta = alpha_dot - psi_dot;
            let (uo, uf) = contact_rates(k, m, 1.0 / r, r, theta, v_t);
            let slip = (psi_dot - alpha_dot) * r + m * (1.0 + r * k) * uo;
            assert!((slip - v_t).abs() < 1e-12, "{slip} vs {v_t}");
            // φ_f = ψ + γ(u) + π − α, γ' = k M.
            let phi_dot = psi_dot + k * m * uo - alpha_dot;
            assert!((phi_dot - uf).abs() < 1e-12);
        }
    }

    #[test]
    fn chart_period_is_two_pi_plus_perimeter_over_r() {
        let d = Disk::new(2.0).unwrap();
        let c = RollingChart::new(&d, 0.5).unwrap();
        assert!((c.period() - (TAU + TAU * 2.0 / 0.5)).abs() < 1e-10);
        let e = Ellipse::new(4.0, 2.5).unwrap();
        let c = RollingChart::new(&e, 0.7).unwrap();
        for k in 0..50 {
            let u = 0.125 * k as f64 + 0.01;
            assert!((c.u_at(c.tau(u)) - e.wrap(u)).abs() < 1e-12, "u = {u}");
        }
        // Ramanujan's perimeter of the 4 × 2.5 ellipse.
        let h = ((4.0f64 - 2.5) / 6.5).powi(2);
        let ramanujan =
            std::f64::consts::PI * 6.5 * (1.0 + 3.0 * h / (10.0 + (4.0 - 3.0 * h).sqrt()));
        assert!((c.perimeter() - ramanujan).abs() < 1e-6);
    }

    fn start<'a>(m: &Manipulation<'a, Ellipse>) -> HandState {
        // A grasp of the fixture hand that rolls through 0.8 rad: finger 1 and 3
        // an FC-2 contact, every fingertip touching at φ_f = −60°.
        let u = [4.87, 2.758, 1.334];
        let alpha: Vec<f64> = u
            .iter()
            .map(|&u| {
                let n = m.curve.outward_normal(u);
                (-n.y).atan2(-n.x) + 60f64.to_radians()
            })
            .collect();
        m.grasp(0.0, &u, &alpha).unwrap()
    }

    #[test]
    fn rolling_has_no_slip_and_keeps_force_closure() {
        let e = Ellipse::new(4.0, 2.5).unwrap();
        let hand = Hand::from_toml(HAND).unwrap();
        let m = Manipulation::new(&e, 0.3, &hand).unwrap();
        let s0 = start(&m);
        let chart = RollingChart::new(&e, hand.tip_radius).unwrap();
        let out = m.roll(&s0, &ObjectMotion::rotation(), 0.6, 120);
        assert!(out.states.len() > 10, "{:?}", out.end);
        for st in &out.states {
            assert!(!st.fc_sets.is_empty());
            for i in 0..3 {
                // Arc lengths on object and fingertip equal (and opposite).
                let mut ds = chart.arc_length(st.contacts[i]) - chart.arc_length(s0.contacts[i]);
                let per = chart.perimeter();
                ds -= per * (ds / per).round();
                let df = hand.tip_radius * (st.tip_contacts[i] - s0.tip_contacts[i]);
                assert!((ds + df).abs() < 1e-9, "finger {i}: {ds} vs {df}");
                // The fingertip point φ_f is the object's contact point.
                let geo = m.tip_contact(st.psi, st.contacts[i], st.tip_angles[i]);
                assert!(wrap_pi(geo - st.tip_contacts[i]).abs() < 1e-9);
                // The closed form of the no-spin roll.
                let u = chart.u_at(chart.tau(s0.contacts[i]) - (st.psi - s0.psi));
                assert!(wrap_pi(u - st.contacts[i]).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn a_sliding_finger_slips_by_its_sliding_velocity() {
        // 7.4.5.4: finger 2 slides at v_t = 0.3 while 1 and 3 (an FC-2 contact) roll;
        // (7.52)–(7.53) give M_o u̇_o + M_f u̇_f = v_t, so the slip is v_t·t.
        let e = Ellipse::new(4.0, 2.5).unwrap();
        let hand = Hand::from_toml(HAND).unwrap();
        let m = Manipulation::new(&e, 0.3, &hand).unwrap();
        let chart = RollingChart::new(&e, hand.tip_radius).unwrap();
        let s0 = start(&m);
        assert!(s0.fc_sets.contains(&vec![0, 2]));
        let motion = ObjectMotion {
            sliding: Some((1, 0.3)),
            ..ObjectMotion::rotation()
        };
        let out = m.roll(&s0, &motion, 0.3, 60);
        assert!(out.states.len() > 10, "{:?}", out.end);
        for st in &out.states {
            let t = st.psi - s0.psi;
            for i in 0..3 {
                let mut ds = chart.arc_length(st.contacts[i]) - chart.arc_length(s0.contacts[i]);
                ds -= chart.perimeter() * (ds / chart.perimeter()).round();
                let slip = ds + hand.tip_radius * (st.tip_contacts[i] - s0.tip_contacts[i]);
                let expect = if i == 1 { 0.3 * t } else { 0.0 };
                assert!(
                    (slip - expect).abs() < 1e-9,
                    "finger {i}: {slip} vs {expect}"
                );
            }
            // The non-sliding fingers hold the object by themselves.
            assert!(st.fc_sets.iter().any(|s| !s.contains(&1)));
        }
    }

    #[test]
    fn the_integrator_converges_at_fourth_order() {
        let e = Ellipse::new(4.0, 2.5).unwrap();
        let hand = Hand::from_toml(HAND).unwrap();
        let m = Manipulation::new(&e, 0.3, &hand).unwrap();
        let chart = RollingChart::new(&e, hand.tip_radius).unwrap();
        let s0 = start(&m);
        let err = |steps: usize| {
            let out = m.roll(&s0, &ObjectMotion::rotation(), 0.4, steps);
            let last = out.states.last().unwrap();
            assert_eq!(out.end, RollEnd::Completed);
            (0..3)
                .map(|i| {
                    let exact = chart.u_at(chart.tau(s0.contacts[i]) - 0.4);
                    wrap_pi(last.contacts[i] - exact).abs()
                })
                .fold(0.0, f64::max)
        };
        let (e1, e2, e3) = (err(2), err(4), err(8));
        assert!(e1 > 4.0 * e2 && e2 > 4.0 * e3, "{e1} {e2} {e3}");
        assert!(e3 < 1e-6);
    }
}
