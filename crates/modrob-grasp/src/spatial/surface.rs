//! Spherical-product surfaces (thesis 7.3.2.1): s(u, v) = f(u) ⊗ g(v) =
//! [f_1(u) g_1(v), f_1(u) g_2(v), f_2(u)] (7.25) of a profile curve f (7.26) and a
//! section curve g (7.27), either superquadric (trigonometric) curves after Barr, or
//! an open and a closed uniform cubic B-spline (the thesis' extension), subject to
//! the smoothness conditions –(R-3), with outward normals (7.28) that stay
//! well defined at the poles.

use super::contact::Contact;
use super::error::SpatialError;
use super::tolerance::{GEOMETRIC_ZERO, SURFACE_REGULARITY, SURFACE_SLOPE};
use nalgebra::{Matrix3, Vector2, Vector3};
use serde::{Deserialize, Serialize};

/// A planar parametric curve with its derivative.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Curve {
    /// Barr's superquadric curve [a_1 C(θ)^ε, a_2 S(θ)^ε] with signed powers, where
    /// for a profile C = sin u, S = cos u on u ∈ [0, π] (pole to pole) and for a
    /// section C = cos v, S = sin v on v ∈ [0, 2π]. Only ε = 1 is regular
    /// everywhere in this parameterisation; other exponents are rejected.
    Superquadric {
        /// Semi-axes [a_1, a_2].
        axes: [f64; 2],
        /// Exponent ε > 0.
        epsilon: f64,
    },
    /// A uniform cubic B-spline: open (profile, m segments on [0, m], m + 3 control
    /// points) or closed (section, n segments on [0, n], n control points).
    Bspline {
        /// Control points.
        control: Vec<[f64; 2]>,
    },
}

/// Which role a curve plays, deciding its domain and closure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Role {
    Profile,
    Section,
}

fn spow(x: f64, e: f64) -> f64 {
    x.signum() * x.abs().powf(e)
}

fn dspow(x: f64, dx: f64, e: f64) -> f64 {
    if e == 1.0 {
        dx
    } else {
        e * x.abs().powf(e - 1.0) * dx
    }
}

/// Uniform cubic B-spline basis and its derivative at local parameter t ∈ [0, 1].
fn basis(t: f64) -> ([f64; 4], [f64; 4]) {
    let (t2, t3) = (t * t, t * t * t);
    let b = [
        (1.0 - t).powi(3) / 6.0,
        (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
        (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
        t3 / 6.0,
    ];
    let d = [
        -(1.0 - t).powi(2) / 2.0,
        (9.0 * t2 - 12.0 * t) / 6.0,
        (-9.0 * t2 + 6.0 * t + 3.0) / 6.0,
        t2 / 2.0,
    ];
    (b, d)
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

    /// Point and derivative at parameter `x` (clamped to the profile domain, wrapped
    /// for sections).
    fn eval(&self, role: Role, x: f64) -> (Vector2<f64>, Vector2<f64>) {
        match self {
            Curve::Superquadric { axes, epsilon } => {
                let (c, s, dc, ds) = match role {
                    Role::Profile => (x.sin(), x.cos(), x.cos(), -x.sin()),
                    Role::Section => (x.cos(), x.sin(), -x.sin(), x.cos()),
                };
                (
                    Vector2::new(axes[0] * spow(c, *epsilon), axes[1] * spow(s, *epsilon)),
                    Vector2::new(
                        axes[0] * dspow(c, dc, *epsilon),
                        axes[1] * dspow(s, ds, *epsilon),
                    ),
                )
            }
            Curve::Bspline { control } => {
                let n = control.len();
                let (segment, t) = match role {
                    Role::Profile => {
                        let m = n - 3;
                        let x = x.clamp(0.0, m as f64);
                        let i = (x.floor() as usize).min(m - 1);
                        (i, x - i as f64)
                    }
                    Role::Section => {
                        let x = x.rem_euclid(n as f64);
                        let i = (x.floor() as usize).min(n - 1);
                        (i, x - i as f64)
                    }
                };
                let (b, d) = basis(t);
                let mut p = Vector2::zeros();
                let mut dp = Vector2::zeros();
                for k in 0..4 {
                    let c = control[(segment + k) % n];
                    let c = Vector2::new(c[0], c[1]);
                    p += c * b[k];
                    dp += c * d[k];
                }
                (p, dp)
            }
        }
    }

    fn check_shape(&self, role: Role) -> Result<(), String> {
        match self {
            Curve::Superquadric { axes, epsilon } => {
                if !(axes.iter().all(|a| a.is_finite() && *a > 0.0)) {
                    return Err(format!("superquadric axes {axes:?} must be positive"));
                }
                if !(epsilon.is_finite() && *epsilon > 0.0) {
                    return Err(format!("superquadric epsilon = {epsilon} must be positive"));
                }
            }
            Curve::Bspline { control } => {
                let need = match role {
                    Role::Profile => 4,
                    Role::Section => 3,
                };
                if control.len() < need {
                    return Err(format!(
                        "a {} B-spline needs at least {need} control points, got {}",
                        if role == Role::Profile {
                            "profile (open)"
                        } else {
                            "section (closed)"
                        },
                        control.len()
                    ));
                }
                if control.iter().flatten().any(|x| !x.is_finite()) {
                    return Err("B-spline control points must be finite".into());
                }
            }
        }
        Ok(())
    }
}

/// Samples per unit of parameter used to check –(R-3).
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

/// A spherical-product surface (7.25) with checked –(R-3).
#[derive(Debug, Clone, PartialEq)]
pub struct SphericalProduct {
    profile: Curve,
    section: Curve,
    /// ±1: the sign that makes (7.28) point outward.
    sign: f64,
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
    /// Builds the surface and checks regular curves, (R-2) the profile meets
    /// the axis f_1 = 0 only at its ends, with zero slope there, and
    /// g_1 g_2' − g_1' g_2 ≠ 0, by dense sampling.
    pub fn new(profile: Curve, section: Curve) -> Result<Self, SpatialError> {
        let mut s = Self {
            profile,
            section,
            sign: 1.0,
        };
        s.check().map_err(SpatialError::Surface)?;
        s.sign = s.orientation();
        Ok(s)
    }

    /// Parses the JSON form ([`SurfaceInput`]) and checks it.
    pub fn from_json(text: &str) -> Result<Self, SpatialError> {
        let s: SurfaceInput =
            serde_json::from_str(text).map_err(|e| SpatialError::Parse(e.to_string()))?;
        Self::new(s.profile, s.section)
    }

    /// The JSON form.
    pub fn to_input(&self) -> SurfaceInput {
        SurfaceInput {
            profile: self.profile.clone(),
            section: self.section.clone(),
        }
    }

    /// The profile domain [0, u_max] (u_max = m for a B-spline of m segments, π for a superquadric).
    pub fn u_max(&self) -> f64 {
        self.profile.domain(Role::Profile)
    }

    /// The section period v_max (n for a closed B-spline of n segments, 2π for a superquadric).
    pub fn v_max(&self) -> f64 {
        self.section.domain(Role::Section)
    }

    fn check(&self) -> Result<(), String> {
        self.profile
            .check_shape(Role::Profile)
            .map_err(|e| format!("profile: {e}"))?;
        self.section
            .check_shape(Role::Section)
            .map_err(|e| format!("section: {e}"))?;
        let (um, vm) = (self.u_max(), self.v_max());
        let nu = (CHECK_SAMPLES as f64 * um.max(1.0)) as usize;
        let nv = (CHECK_SAMPLES as f64 * vm.max(1.0)) as usize;
        let scale_f = (0..=nu)
            .map(|i| {
                self.profile
                    .eval(Role::Profile, um * i as f64 / nu as f64)
                    .0
                    .amax()
            })
            .fold(0.0, f64::max);
        let scale_g = (0..=nv)
            .map(|i| {
                self.section
                    .eval(Role::Section, vm * i as f64 / nv as f64)
                    .0
                    .amax()
            })
            .fold(0.0, f64::max);
        if !(scale_f > 0.0 && scale_g > 0.0) {
            return Err("the curves are degenerate (a single point)".into());
        }
        // for f and.
        let mut sign = 0.0;
        for i in 0..=nu {
            let u = um * i as f64 / nu as f64;
            let (p, d) = self.profile.eval(Role::Profile, u);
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
        // for g and.
        let mut wsign = 0.0;
        for i in 0..nv {
            let v = vm * i as f64 / nv as f64;
            let (p, d) = self.section.eval(Role::Section, v);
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
        let (f, df) = self.profile.eval(Role::Profile, u);
        let (g, dg) = self.section.eval(Role::Section, v);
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
            let x = self.profile.eval(Role::Profile, u).0.x.abs();
            if x > best {
                best = x;
                best_u = u;
            }
        }
        let (f, df) = self.profile.eval(Role::Profile, best_u);
        let (g, dg) = self.section.eval(Role::Section, 0.0);
        // Horizontal part of the reduced normal dotted with the horizontal position:
        // (−f_2' g_2', f_2' g_1') · f_1 (g_1, g_2) = −f_1 f_2' (g_1 g_2' − g_1' g_2),
        // non-zero at the widest point (f_1' = 0 there, so f_2' ≠ 0 by ).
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
