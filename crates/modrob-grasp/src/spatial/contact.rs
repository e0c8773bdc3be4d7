//! 3-D contacts and grasps: positions r_i, contact frames R_i, friction μ, and the
//! contact model (point contact with friction, or soft finger, thesis 7.2.3).

use super::error::SpatialError;
use super::tolerance;
use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use serde::{Deserialize, Serialize};

/// The largest number of pyramid sides accepted (a guard against absurd inputs).
pub const MAX_SIDES: usize = 100_000;

/// One contact: where it is and how its local frame sits in the object frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Position r_i of the contact in the object frame.
    pub position: Vector3<f64>,
    /// Contact frame R_i of eq. (8): its first column is the contact normal pointing
    /// into the object, the other two span the tangent plane.
    pub frame: Matrix3<f64>,
}

impl Contact {
    /// The contact at `position` with the inward unit normal `normal`; its tangents
    /// are `normal × x` (or `normal × y` when the normal is near x) and the normal
    /// crossed with that.
    pub fn from_normal(position: Vector3<f64>, normal: Vector3<f64>) -> Contact {
        let helper = if normal.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let t1 = normal.cross(&helper).normalize();
        let t2 = normal.cross(&t1);
        Contact {
            position,
            frame: Matrix3::from_columns(&[normal, t1, t2]),
        }
    }

    /// The contact with its tangents turned by `angle` radians about its normal.
    pub fn spun(&self, angle: f64) -> Contact {
        let n = self.normal();
        let t1 = self.frame.column(1).into_owned();
        let t2 = self.frame.column(2).into_owned();
        let spin = Rotation3::from_axis_angle(&Unit::new_normalize(n), angle);
        Contact {
            position: self.position,
            frame: Matrix3::from_columns(&[n, spin * t1, spin * t2]),
        }
    }

    /// The inward contact normal (first column of R_i).
    pub fn normal(&self) -> Vector3<f64> {
        self.frame.column(0).into_owned()
    }
}

/// How a contact transmits wrenches.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactModel {
    /// Point contact with Coulomb friction: forces in the friction cone, no moment.
    PointWithFriction,
    /// Soft finger (thesis 7.2.3): in addition a moment τ about the normal with
    /// |τ| ≤ γ f_n (constant torsional friction coefficient γ).
    SoftFinger {
        /// Torsional friction coefficient γ (a length: moment per unit normal force).
        gamma: f64,
    },
}

/// A validated spatial grasp: contacts, friction and linearisation.
#[derive(Debug, Clone, PartialEq)]
pub struct Grasp {
    mu: f64,
    sides: usize,
    model: ContactModel,
    contacts: Vec<Contact>,
}

impl Grasp {
    /// Builds a grasp after checking every input: μ ≥ 0 and finite, 3 ≤ sides ≤
    /// [`MAX_SIDES`], at least one contact, finite positions and frames, every frame a
    /// rotation within [`tolerance::FRAME_ORTHONORMALITY`], γ ≥ 0 for soft fingers.
    pub fn new(
        mu: f64,
        sides: usize,
        model: ContactModel,
        contacts: Vec<Contact>,
    ) -> Result<Self, SpatialError> {
        if !(mu.is_finite() && mu >= 0.0) {
            return Err(SpatialError::Friction(mu));
        }
        if !(3..=MAX_SIDES).contains(&sides) {
            return Err(SpatialError::Sides(sides));
        }
        if let ContactModel::SoftFinger { gamma } = model {
            if !(gamma.is_finite() && gamma >= 0.0) {
                return Err(SpatialError::Torsion(gamma));
            }
        }
        if contacts.is_empty() {
            return Err(SpatialError::NoContacts);
        }
        for (i, c) in contacts.iter().enumerate() {
            check_contact(i + 1, c)?;
        }
        Ok(Self {
            mu,
            sides,
            model,
            contacts,
        })
    }

    /// Friction coefficient μ.
    pub fn mu(&self) -> f64 {
        self.mu
    }
    /// Number m of side facets of each linearised friction cone, eq. (7).
    pub fn sides(&self) -> usize {
        self.sides
    }
    /// The contact model shared by all contacts.
    pub fn model(&self) -> ContactModel {
        self.model
    }
    /// The contacts, in input order.
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }
    /// The same grasp with another friction coefficient (re-validated).
    pub fn with_mu(&self, mu: f64) -> Result<Self, SpatialError> {
        Self::new(mu, self.sides, self.model, self.contacts.clone())
    }
    /// The same grasp with another number of pyramid sides (re-validated).
    pub fn with_sides(&self, sides: usize) -> Result<Self, SpatialError> {
        Self::new(self.mu, sides, self.model, self.contacts.clone())
    }
    /// The same grasp moved rigidly: r ↦ R r + p, R_i ↦ R R_i.
    pub fn transformed(&self, rotation: &Matrix3<f64>, translation: &Vector3<f64>) -> Self {
        let contacts = self
            .contacts
            .iter()
            .map(|c| Contact {
                position: rotation * c.position + translation,
                frame: rotation * c.frame,
            })
            .collect();
        Self {
            contacts,
            ..self.clone()
        }
    }
}

fn check_contact(number: usize, c: &Contact) -> Result<(), SpatialError> {
    if c.position.iter().any(|x| !x.is_finite()) {
        return Err(SpatialError::NotFinite {
            contact: number,
            field: "position",
        });
    }
    if c.frame.iter().any(|x| !x.is_finite()) {
        return Err(SpatialError::NotFinite {
            contact: number,
            field: "frame",
        });
    }
    let gram = c.frame.transpose() * c.frame - Matrix3::identity();
    let deviation = gram.amax();
    let det = c.frame.determinant();
    if deviation > tolerance::FRAME_ORTHONORMALITY || det <= 0.0 {
        return Err(SpatialError::NotRotation {
            contact: number,
            deviation,
            det,
            tolerance: tolerance::FRAME_ORTHONORMALITY,
        });
    }
    Ok(())
}
