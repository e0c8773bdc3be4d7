//! Spherical-product surfaces (thesis 7.3.2.1): s(u, v) = f(u) ⊗ g(v) =
//! [f_1(u) g_1(v), f_1(u) g_2(v), f_2(u)] (7.25) of a profile curve f (7.26) and a
//! section curve g (7.27), either superquadric (trigonometric) curves after Barr, or
//! an open and a closed uniform cubic B-spline (the thesis' extension), subject to
//! the smoothness conditions (R-1)–(R-3), with outward normals (7.28) that stay
//! well defined at the poles.

use super::contact::Contact;
use super::error::SpatialError;
use super::tolerance::{GEOMETRIC_ZERO, SURFACE_REGULARITY, SURFACE_SLOPE};
use crate::bspline::UniformCubic;
use nalgebra::{Matrix3, Vector2, Vector3};
use serde::{Deserialize, Serialize};

/// A planar curve of a spherical product (7.26), (7.27), as written in the JSON form.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Curve {
    /// Barr's superquadric curve, the superellipse
    /// |x/a_1|^{2/ε} + |y/a_2|^{2/ε} = 1 of the signed-power curve
    /// [a_1 C(η)^ε, a_2 S(η)^ε].
    ///
    /// Barr's angle η is not a regular parameter when ε ≠ 1: d/dη cos^ε η vanishes
    /// (ε > 1) or blows up (ε < 1) where cos η = 0, so (R-1) fails on the axes. The
    /// curve itself is C¹ for every 0 < ε < 2, so it is reparameterised by the polar
    /// angle θ of the point (X, Y) = (x/a_1, y/a_2) on the unit superellipse
    /// |X|^p + |Y|^p = 1, p = 2/ε:
    ///
    /// ```text
    /// (X, Y) = ρ(θ) (cos θ, sin θ),   ρ(θ) = (|cos θ|^p + |sin θ|^p)^(−1/p),
    /// ρ′(θ) = −ρ² [ (ρ|cos θ|)^(p−1) (−sgn(cos θ) sin θ) + (ρ|sin θ|)^(p−1) sgn(sin θ) cos θ ],
    /// ```
    ///
    /// which is regular (‖(X′, Y′)‖² = ρ′² + ρ² > 0) and makes (R-3) hold with
    /// g_1 g_2′ − g_1′ g_2 = a_1 a_2 ρ² > 0. For ε = 1 (ρ ≡ 1) it is Barr's ellipse
    /// (a_1 cos θ, a_2 sin θ) itself. A profile runs pole to pole, θ = π/2 − u for
    /// u ∈ [0, π] (f(0) = (0, a_2), f(π) = (0, −a_2), with zero end slopes (R-2)); a
    /// section is closed, θ = v ∈ [0, 2π). For ε ≥ 2 the curve has corners on the
    /// axes (the diamond at ε = 2), no regular parameterisation exists, and (R-1)
    /// rejects it.
    Superquadric {
        /// Semi-axes [a_1, a_2] (exactly two numbers).
        #[serde(deserialize_with = "deserialize_axes")]
        axes: [f64; 2],
        /// Exponent ε, 0 < ε < 2 (ε < 1 boxes, ε = 1 ellipses, 1 < ε < 2 pinched).
        epsilon: f64,
    },
    /// A uniform cubic B-spline ([`crate::bspline::UniformCubic`]): open (profile, m
    /// segments on [0, m], m + 3 control points) or closed (section, n segments on
    /// [0, n], n ≥ 3 control points).
    Bspline {
        /// Control points `[x, y]` (exactly two numbers each).
        #[serde(deserialize_with = "crate::bspline::deserialize_points")]
        control: Vec<[f64; 2]>,
    },
}

/// Serde helper: superquadric semi-axes `[a_1, a_2]`, refusing any other count with
/// the numbers named.
fn deserialize_axes<'de, D>(deserializer: D) -> Result<[f64; 2], D::Error>
where
    D: serde::Deserializer<'de>,
{
    use serde::de::Error;
    let v: Vec<f64> = Deserialize::deserialize(deserializer)?;
    match v.as_slice() {
        [a, b] => Ok([*a, *b]),
        _ => Err(D::Error::custom(format!(
            "superquadric axes {v:?}: {} numbers, expected 2 ([a1, a2])",
            v.len()
        ))),
    }
}

/// The largest coordinate magnitude of a curve (superquadric semi-axis or B-spline
/// control coordinate) and of the surface (its [`SphericalProduct::size`])
/// accepted, and the inverse of the smallest: the grasping energy ½‖s_1 − s_2‖²
/// must be representable (it overflows from ~1e154).
pub const SIZE_LIMIT: f64 = 1e150;

/// The largest ratio of a superquadric's two semi-axes accepted: beyond it the
/// derivative along the thin axis falls below the (R-1) regularity tolerance
/// ([`SURFACE_REGULARITY`] relative to the curve's size), and a regular curve
/// would be reported as singular.
pub const MAX_ASPECT_RATIO: f64 = 1e6;

impl Curve {
    /// The same curve scaled by `k` about the origin.
    fn scaled(&self, k: f64) -> Curve {
        match self {
            Curve::Superquadric { axes, epsilon } => Curve::Superquadric {
                axes: [axes[0] * k, axes[1] * k],
                epsilon: *epsilon,
            },
            Curve::Bspline { control } => Curve::Bspline {
                control: control.iter().map(|p| [p[0] * k, p[1] * k]).collect(),
            },
        }
    }
}

/// Which role a curve plays, deciding its domain and closure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Role {
    Profile,
    Section,
}

/// A checked curve, ready to evaluate.
#[derive(Debug, Clone, PartialEq)]
enum Evaluator {
    /// The polar-angle superellipse of [`Curve::Superquadric`]; `p = 2/ε`.
    Superquadric { axes: [f64; 2], p: f64 },
    /// The shared uniform cubic B-spline evaluator.
    Bspline(UniformCubic),
}

/// The point (X, Y) of the unit superellipse |X|^p + |Y|^p = 1 at polar angle θ,
/// given as (cos θ, sin θ), and its θ-derivative (see [`Curve::Superquadric`]).
fn unit_superellipse(c: f64, s: f64, p: f64) -> (Vector2<f64>, Vector2<f64>) {
    let (rho, drho) = if p == 2.0 {
        (1.0, 0.0)
    } else {
        let (a, b) = (c.abs(), s.abs());
        let (big, small) = (a.max(b), a.min(b));
        // ρ = 1 / (big · (1 + (small/big)^p)^(1/p)), free of overflow for large p.
        let rho = 1.0 / (big * (1.0 + (small / big).powf(p)).powf(1.0 / p));
        let (ra, rb) = ((rho * a).min(1.0), (rho * b).min(1.0));
        let da = if c < 0.0 { s } else { -s };
        let db = if s < 0.0 { -c } else { c };
        (
            rho,
            -rho * rho * (ra.powf(p - 1.0) * da + rb.powf(p - 1.0) * db),
        )
    };
    (
        Vector2::new(rho * c, rho * s),
        Vector2::new(drho * c - rho * s, drho * s + rho * c),
    )
}

impl Curve {
    fn domain(&self, role: Role) -> f64 {
        match (self, role) {
            (Curve::Superquadric { .. }, Role::Profile) => std::f64::consts::PI,
            (Curve::Superquadric { .. }, Role::Section) => std::f64::consts::TAU,
            (Curve::Bspline { control }, Role::Profile) => control.len() as f64 - 3.0,
            (Curve::Bspline { control }, Role::Section) => control.len() as f64,
        }
    }

    /// Checks the numbers and builds the evaluator.
    fn evaluator(&self, role: Role) -> Result<Evaluator, String> {
        match self {
            Curve::Superquadric { axes, epsilon } => {
                if !(axes.iter().all(|a| a.is_finite() && *a > 0.0)) {
                    return Err(format!("superquadric axes {axes:?} must be positive"));
                }
                for (i, a) in axes.iter().enumerate() {
                    if !(1.0 / SIZE_LIMIT..=SIZE_LIMIT).contains(a) {
                        return Err(format!(
                            "superquadric axes[{i}] = {a:e} is outside [{:e}, {SIZE_LIMIT:e}] \
                             (the grasping energy would overflow or underflow); give the \
                             surface in other units",
                            1.0 / SIZE_LIMIT
                        ));
                    }
                }
                let ratio = axes[0].max(axes[1]) / axes[0].min(axes[1]);
                if ratio > MAX_ASPECT_RATIO {
                    return Err(format!(
                        "superquadric axes {axes:?}: the aspect ratio {ratio:e} exceeds \
                         {MAX_ASPECT_RATIO:e}, too thin for the regularity checks (R-1)"
                    ));
                }
                if !(epsilon.is_finite() && *epsilon > 0.0) {
                    return Err(format!("superquadric epsilon = {epsilon} must be positive"));
                }
                if *epsilon >= 2.0 {
                    return Err(format!(
                        "(R-1): a superquadric curve with epsilon = {epsilon} >= 2 has corners \
                         on its axes (|x|^(2/e) + |y|^(2/e) = 1 is not C1 there), so it has no \
                         regular parameterisation; use 0 < epsilon < 2"
                    ));
                }
                Ok(Evaluator::Superquadric {
                    axes: *axes,
                    p: 2.0 / epsilon,
                })
            }
            Curve::Bspline { control } => {
                let closed = role == Role::Section;
                let big = control
                    .iter()
                    .flat_map(|p| p.iter())
                    .fold(0.0f64, |m, x| m.max(x.abs()));
                if !control.is_empty()
                    && big.is_finite()
                    && !(1.0 / SIZE_LIMIT..=SIZE_LIMIT).contains(&big)
                {
                    let (i, p) = control
                        .iter()
                        .enumerate()
                        .find(|(_, p)| p[0].abs() == big || p[1].abs() == big)
                        .unwrap_or((0, &control[0]));
                    return Err(format!(
                        "B-spline control point {} = {p:?}: the largest coordinate {big:e} \
                         is outside [{:e}, {SIZE_LIMIT:e}] (the grasping energy would \
                         overflow or underflow); give the surface in other units",
                        i + 1,
                        1.0 / SIZE_LIMIT
                    ));
                }
                UniformCubic::new(control, closed)
                    .map(Evaluator::Bspline)
                    .map_err(|e| {
                        format!(
                            "{} B-spline: {e}",
                            if closed {
                                "section (closed)"
                            } else {
                                "profile (open)"
                            }
                        )
                    })
            }
        }
    }
}

impl Evaluator {
    /// The largest coordinate magnitude at the `n + 1` parameters `max · i / n`: the
    /// length scale of the regularity checks.
    fn scale(&self, role: Role, max: f64, n: usize) -> f64 {
        (0..=n)
            .map(|i| self.eval(role, max * i as f64 / n as f64).0.amax())
            .fold(0.0, f64::max)
    }

    /// Point and derivative at parameter `x` (clamped to the profile domain, wrapped
    /// for sections).
    fn eval(&self, role: Role, x: f64) -> (Vector2<f64>, Vector2<f64>) {
        match self {
            Evaluator::Superquadric { axes, p } => {
                let (point, d) = match role {
                    Role::Profile => {
                        // θ = π/2 − u: (cos θ, sin θ) = (sin u, cos u), dθ/du = −1. The
                        // poles are exact, so the end slopes (R-2) are exactly zero.
                        let (c, s) = if x <= 0.0 {
                            (0.0, 1.0)
                        } else if x >= std::f64::consts::PI {
                            (0.0, -1.0)
                        } else {
                            x.sin_cos()
                        };
                        let (q, dq) = unit_superellipse(c, s, *p);
                        (q, -dq)
                    }
                    Role::Section => {
                        let (s, c) = x.sin_cos();
                        unit_superellipse(c, s, *p)
                    }
                };
                (
                    Vector2::new(axes[0] * point.x, axes[1] * point.y),
                    Vector2::new(axes[0] * d.x, axes[1] * d.y),
                )
            }
            Evaluator::Bspline(spline) => spline.point_and_derivative(x),
        }
    }
}

/// Samples per unit of parameter used to check (R-1)–(R-3).
const CHECK_SAMPLES: usize = 400;

/// The JSON form of a spherical-product surface: `{"profile": {...}, "section": {...}}`,
/// each curve `{"kind": "bspline", "control": [[x, y], ...]}` or
/// `{"kind": "superquadric", "axes": [a1, a2], "epsilon": e}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceInput {
    /// The profile f(u), from the north pole f(0) to the south pole f(u_max).
    pub profile: Curve,
    /// The closed section g(v).
    pub section: Curve,
}

/// A spherical-product surface (7.25) with checked (R-1)–(R-3).
#[derive(Debug, Clone, PartialEq)]
pub struct SphericalProduct {
    profile: Curve,
    section: Curve,
    /// The evaluator of `profile`.
    f: Evaluator,
    /// The evaluator of `section`.
    g: Evaluator,
    /// ±1: the sign that makes (7.28) point outward.
    sign: f64,
    /// The largest ‖s(u, v)‖ on a sampling grid: the object's size.
    size: f64,
}

/// A point of a surface with its frame data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfacePoint {
    /// s(u, v).
    pub position: Vector3<f64>,
    /// s_u.
    pub su: Vector3<f64>,
    /// s_v.
    pub sv: Vector3<f64>,
    /// The unit outward normal n⁺(u, v) of (7.28), also at the poles.
    pub normal: Vector3<f64>,
}

impl SphericalProduct {
    /// Builds the surface and checks (R-1) regular curves, (R-2) the profile meets
    /// the axis f_1 = 0 only at its ends, with zero slope there, and (R-3)
    /// g_1 g_2' − g_1' g_2 ≠ 0, by dense sampling.
    pub fn new(profile: Curve, section: Curve) -> Result<Self, SpatialError> {
        let f = profile
            .evaluator(Role::Profile)
            .map_err(|e| SpatialError::Surface(format!("profile: {e}")))?;
        let g = section
            .evaluator(Role::Section)
            .map_err(|e| SpatialError::Surface(format!("section: {e}")))?;
        let mut s = Self {
            profile,
            section,
            f,
            g,
            sign: 1.0,
            size: 1.0,
        };
        s.check().map_err(SpatialError::Surface)?;
        s.sign = s.orientation();
        let (um, vm) = (s.u_max(), s.v_max());
        s.size = (0..=32)
            .flat_map(|i| (0..32).map(move |j| (um * i as f64 / 32.0, vm * j as f64 / 32.0)))
            .map(|(u, v)| s.point(u, v).position.norm())
            .fold(0.0, f64::max);
        if !(1.0 / SIZE_LIMIT..=SIZE_LIMIT).contains(&s.size) {
            return Err(SpatialError::Surface(format!(
                "the surface's size (largest |s(u, v)|) is {:e}, outside [{:e}, {SIZE_LIMIT:e}]: \
                 the grasping energy would overflow or underflow; give it in other units",
                s.size,
                1.0 / SIZE_LIMIT
            )));
        }
        Ok(s)
    }

    /// Parses the JSON form ([`SurfaceInput`]) and checks it.
    pub fn from_json(text: &str) -> Result<Self, SpatialError> {
        let s: SurfaceInput = serde_json::from_str(text).map_err(|e| {
            // Name the curve of a malformed point list: serde's message cannot.
            let value: Option<serde_json::Value> = serde_json::from_str(text).ok();
            for role in ["profile", "section"] {
                let curve = value.as_ref().and_then(|v| v.get(role));
                if let Some(c) = curve {
                    if let Err(ce) = Curve::deserialize(c) {
                        return SpatialError::Surface(format!("{role}: {ce}"));
                    }
                }
            }
            SpatialError::Surface(e.to_string())
        })?;
        Self::new(s.profile, s.section)
    }

    /// The JSON form.
    pub fn to_input(&self) -> SurfaceInput {
        SurfaceInput {
            profile: self.profile.clone(),
            section: self.section.clone(),
        }
    }

    /// The same surface scaled by `k` about the origin (checked again): the
    /// profile scaled by `k`, since s = [f_1 g_1, f_1 g_2, f_2] is linear in f.
    pub fn scaled(&self, k: f64) -> Result<Self, SpatialError> {
        Self::new(self.profile.scaled(k), self.section.clone())
    }

    /// The profile domain [0, u_max] (u_max = m for a B-spline of m segments, π for a superquadric).
    pub fn u_max(&self) -> f64 {
        self.profile.domain(Role::Profile)
    }

    /// The object's size: the largest distance of a surface point from the origin
    /// (sampled), the length scale of the antipodal-grasp tolerances.
    pub fn size(&self) -> f64 {
        self.size
    }

    /// The section period v_max (n for a closed B-spline of n segments, 2π for a superquadric).
    pub fn v_max(&self) -> f64 {
        self.section.domain(Role::Section)
    }

    fn check(&self) -> Result<(), String> {
        let (um, vm) = (self.u_max(), self.v_max());
        let nu = (CHECK_SAMPLES as f64 * um.max(1.0)) as usize;
        let nv = (CHECK_SAMPLES as f64 * vm.max(1.0)) as usize;
        let scale_f = self.f.scale(Role::Profile, um, nu);
        let scale_g = self.g.scale(Role::Section, vm, nv);
        if !(scale_f > 0.0 && scale_g > 0.0) {
            return Err("the curves are degenerate (a single point)".into());
        }
        // (R-1) for f and (R-2).
        let mut sign = 0.0;
        for i in 0..=nu {
            let u = um * i as f64 / nu as f64;
            let (p, d) = self.f.eval(Role::Profile, u);
            if !(d.iter().all(|x| x.is_finite()) && d.norm() > SURFACE_REGULARITY * scale_f) {
                return Err(format!("(R-1): the profile f is not regular at u = {u:.4}"));
            }
            let end = i == 0 || i == nu;
            if end {
                if p.x.abs() > SURFACE_REGULARITY * scale_f {
                    return Err(format!(
                        "(R-2): f({u:.4}) = ({:.4}, {:.4}) is not on the axis f_1 = 0",
                        p.x, p.y
                    ));
                }
                if d.y.abs() > SURFACE_SLOPE * d.norm() {
                    return Err(format!(
                        "(R-2): the tangent f'({u:.4}) does not have zero slope"
                    ));
                }
            } else if p.x.abs() <= SURFACE_REGULARITY * scale_f
                || (sign != 0.0 && p.x.signum() != sign)
            {
                return Err(format!(
                    "(R-2): the profile meets the axis f_1 = 0 at u = {u:.4}"
                ));
            } else {
                sign = p.x.signum();
            }
        }
        // (R-1) for g and (R-3).
        let mut wsign = 0.0;
        for i in 0..nv {
            let v = vm * i as f64 / nv as f64;
            let (p, d) = self.g.eval(Role::Section, v);
            if !(d.iter().all(|x| x.is_finite()) && d.norm() > SURFACE_REGULARITY * scale_g) {
                return Err(format!("(R-1): the section g is not regular at v = {v:.4}"));
            }
            let w = p.x * d.y - d.x * p.y;
            if w.abs() <= SURFACE_REGULARITY * scale_g * scale_g
                || (wsign != 0.0 && w.signum() != wsign)
            {
                return Err(format!("(R-3): g and g' are parallel at v = {v:.4}"));
            }
            wsign = w.signum();
        }
        Ok(())
    }

    /// s(u, v), s_u, s_v and the outward normal (7.28).
    ///
    /// s_u × s_v = f_1 · [−f_2' g_2', f_2' g_1', f_1' (g_1 g_2' − g_1' g_2)]; the
    /// bracket is used without the factor f_1, which vanishes at the poles, so the
    /// normal there is the limit ±[0, 0, 1] (the thesis' n⁺ at p_n and p_s). The sign
    /// is fixed once so that the normal points away from the z-axis at the widest
    /// point of the profile.
    pub fn point(&self, u: f64, v: f64) -> SurfacePoint {
        let (f, df) = self.f.eval(Role::Profile, u);
        let (g, dg) = self.g.eval(Role::Section, v);
        let position = Vector3::new(f.x * g.x, f.x * g.y, f.y);
        let su = Vector3::new(df.x * g.x, df.x * g.y, df.y);
        let sv = Vector3::new(f.x * dg.x, f.x * dg.y, 0.0);
        let reduced = |df: Vector2<f64>, g: Vector2<f64>, dg: Vector2<f64>| {
            Vector3::new(-df.y * dg.y, df.y * dg.x, df.x * (g.x * dg.y - dg.x * g.y))
        };
        let n = reduced(df, g, dg) * self.sign;
        SurfacePoint {
            position,
            su,
            sv,
            normal: n / n.norm(),
        }
    }

    fn orientation(&self) -> f64 {
        let um = self.u_max();
        let (mut best_u, mut best) = (um / 2.0, 0.0);
        for i in 1..64 {
            let u = um * i as f64 / 64.0;
            let x = self.f.eval(Role::Profile, u).0.x.abs();
            if x > best {
                best = x;
                best_u = u;
            }
        }
        let (f, df) = self.f.eval(Role::Profile, best_u);
        let (g, dg) = self.g.eval(Role::Section, 0.0);
        // Horizontal part of the reduced normal dotted with the horizontal position:
        // (−f_2' g_2', f_2' g_1') · f_1 (g_1, g_2) = −f_1 f_2' (g_1 g_2' − g_1' g_2),
        // non-zero at the widest point (f_1' = 0 there, so f_2' ≠ 0 by (R-1)).
        let along = -f.x * df.y * (g.x * dg.y - dg.x * g.y);
        if along < 0.0 {
            -1.0
        } else {
            1.0
        }
    }

    /// The contact at (u, v) for the ray-shooting test: first frame column the inward
    /// normal −n⁺, the others an orthonormal tangent basis (s_v direction when defined).
    pub fn contact(&self, u: f64, v: f64) -> Contact {
        let p = self.point(u, v);
        let n = -p.normal;
        let seed = if p.sv.norm() > GEOMETRIC_ZERO {
            p.sv
        } else if p.su.norm() > GEOMETRIC_ZERO {
            p.su
        } else {
            Vector3::x()
        };
        let mut t2 = seed - n * n.dot(&seed);
        if t2.norm() < GEOMETRIC_ZERO {
            t2 = Vector3::y() - n * n.y;
        }
        let t2 = t2.normalize();
        let t1 = t2.cross(&n);
        Contact {
            position: p.position,
            frame: Matrix3::from_columns(&[n, t1, t2]),
        }
    }
}
