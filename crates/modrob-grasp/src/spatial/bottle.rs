//! The snuff bottle of Zheng & Qian's Example 2, and contacts built on it from their
//! surface parameters (α_i, β_i).
//!
//! The body is x = a cos β, y = b_1 cos α sin β, z = b_2 sin α with
//! α_0 − 4π/5 ≤ α ≤ α_0, α_0 = arccos(a/b_1), 0 ≤ β ≤ 2π. The paper's frames R_i are
//! [n, t_β × n, t_β] with n = (s_α × s_β)/‖s_α × s_β‖ the inward normal and
//! t_β = s_β/‖s_β‖; rebuilding them from (α, β) instead of the four-decimal printed
//! matrices is what reproduces the printed 8.0629 (erratum 14).

use super::contact::{Contact, ContactModel, Grasp};
use super::error::SpatialError;
use super::input::Printed;
use super::tolerance;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// The snuff bottle's semi-axes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SnuffBottle {
    /// a (x semi-axis).
    pub a: f64,
    /// b_1 (y semi-axis).
    pub b1: f64,
    /// b_2 (z semi-axis).
    pub b2: f64,
}

impl SnuffBottle {
    /// The paper's bottle: a = 7.5, b_1 = 30, b_2 = 35.
    pub const PAPER: SnuffBottle = SnuffBottle {
        a: 7.5,
        b1: 30.0,
        b2: 35.0,
    };

    /// The surface point s(α, β).
    pub fn point(&self, alpha: f64, beta: f64) -> Vector3<f64> {
        Vector3::new(
            self.a * beta.cos(),
            self.b1 * alpha.cos() * beta.sin(),
            self.b2 * alpha.sin(),
        )
    }

    /// The partial derivatives (s_α, s_β).
    pub fn partials(&self, alpha: f64, beta: f64) -> (Vector3<f64>, Vector3<f64>) {
        let s_alpha = Vector3::new(
            0.0,
            -self.b1 * alpha.sin() * beta.sin(),
            self.b2 * alpha.cos(),
        );
        let s_beta = Vector3::new(
            -self.a * beta.sin(),
            self.b1 * alpha.cos() * beta.cos(),
            0.0,
        );
        (s_alpha, s_beta)
    }

    /// The contact at (α, β) with the paper's frame convention (module docs).
    pub fn contact(&self, alpha: f64, beta: f64) -> Result<Contact, SpatialError> {
        let (sa, sb) = self.partials(alpha, beta);
        let cross = sa.cross(&sb);
        let (cn, bn) = (cross.norm(), sb.norm());
        if !(cn > tolerance::GEOMETRIC_ZERO && bn > tolerance::GEOMETRIC_ZERO) {
            return Err(SpatialError::Surface(format!(
                "snuff bottle is singular at alpha = {alpha}, beta = {beta}"
            )));
        }
        let n = cross / cn;
        let tb = sb / bn;
        let frame = Matrix3::from_columns(&[n, tb.cross(&n), tb]);
        Ok(Contact {
            position: self.point(alpha, beta),
            frame,
        })
    }
}

/// One contact on the bottle, by its surface parameters in units of π.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BottleContact {
    /// α / π.
    pub alpha_over_pi: f64,
    /// β / π.
    pub beta_over_pi: f64,
}

/// A grasp of the snuff bottle given by surface parameters (a fixture form).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BottleGraspInput {
    /// Where the grasp comes from.
    #[serde(default)]
    pub source: Option<String>,
    /// Friction coefficient μ.
    pub mu: f64,
    /// Pyramid sides m.
    pub sides: usize,
    /// The bottle.
    pub bottle: SnuffBottle,
    /// The contacts by (α/π, β/π).
    pub contacts: Vec<BottleContact>,
    /// What the paper prints.
    #[serde(default)]
    pub printed: Option<Printed>,
}

impl BottleGraspInput {
    /// Parses the JSON text.
    pub fn from_json(text: &str) -> Result<Self, SpatialError> {
        serde_json::from_str(text).map_err(|e| SpatialError::Parse(e.to_string()))
    }

    /// Builds the grasp with frames rebuilt from (α_i, β_i). Refuses semi-axes that
    /// are not positive and finite and contacts at a singular point of the
    /// parameterisation, naming them.
    pub fn to_grasp(&self) -> Result<Grasp, SpatialError> {
        let b = &self.bottle;
        for (name, v) in [("a", b.a), ("b1", b.b1), ("b2", b.b2)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(SpatialError::Surface(format!(
                    "snuff bottle semi-axis {name} = {v} must be positive and finite"
                )));
            }
        }
        let pi = std::f64::consts::PI;
        let contacts = self
            .contacts
            .iter()
            .enumerate()
            .map(|(i, c)| {
                self.bottle
                    .contact(c.alpha_over_pi * pi, c.beta_over_pi * pi)
                    .map_err(|e| SpatialError::Parse(format!("contact {}: {e}", i + 1)))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Grasp::new(
            self.mu,
            self.sides,
            ContactModel::PointWithFriction,
            contacts,
        )
    }
}
