//! 3-D contacts and grasps: positions r_i, contact frames R_i, friction μ, and the
//! contact model (point contact with friction, or soft finger, thesis 7.2.3).

use super::error::SpatialError;
use super::tolerance;
use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;

/// The largest number of pyramid sides accepted (a guard against absurd inputs).
pub const MAX_SIDES: usize = 100_000;

/// The largest number of contacts accepted (the resolution check compares every
/// pair).
pub const MAX_CONTACTS: usize = 10_000;

/// The largest number of primitive wrenches (contacts × sides, twice that for soft
/// fingers) accepted: the test keeps a few copies of six coordinates each (about
/// 50 MB per copy at this cap).
pub const MAX_WRENCHES: usize = 1_000_000;

/// How a grasp was brought into the coordinates its force closure is decided in
/// ([`Grasp::for_decision`]); none of it changes the verdict of exact arithmetic.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Normalised {
    /// The origin of the decision coordinates in object coordinates: the centroid
    /// of the contact positions, or `[0, 0, 0]` when positions are used as given.
    pub origin: [f64; 3],
    /// Their unit of length: the grasp's size (the largest distance of a contact
    /// from the centroid), or 1 when positions are used as given.
    pub length: f64,
    /// The friction coefficient decided with: μ, capped at
    /// [`tolerance::FRICTION_SATURATION`].
    pub mu: f64,
    /// The soft fingers' torsional friction decided with, in units of `length`:
    /// γ/length, capped at [`tolerance::FRICTION_SATURATION`] times the grasp's
    /// size; absent for point contacts.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gamma: Option<f64>,
}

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
        if contacts.len() > MAX_CONTACTS {
            return Err(SpatialError::TooLarge {
                what: "contacts",
                got: contacts.len(),
                max: MAX_CONTACTS,
            });
        }
        let per_edge = match model {
            ContactModel::PointWithFriction => 1,
            ContactModel::SoftFinger { .. } => 2,
        };
        let wrenches = contacts.len() * sides * per_edge;
        if wrenches > MAX_WRENCHES {
            return Err(SpatialError::TooLarge {
                what: "primitive wrenches (contacts × sides, × 2 for soft fingers)",
                got: wrenches,
                max: MAX_WRENCHES,
            });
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
    /// The grasp in the coordinates its force closure is decided in, and how it was
    /// brought there (`None`: as given).
    ///
    /// Positions are used as given when the grasp is of moderate size and not far
    /// from the origin ([`tolerance::SIZE_RANGE`], [`tolerance::CENTROID_OFFSET`]); otherwise they become
    /// `(r − c)/L` about the centroid `c` of the positions in units of the grasp's
    /// size `L` (γ becomes γ/L) — an invertible linear change of wrench
    /// coordinates, so force closure is unchanged, but forces and moments keep
    /// comparable sizes at every scale. μ above [`tolerance::FRICTION_SATURATION`]
    /// is decided as that value. Refuses grasps whose positions span more than
    /// `f64` holds, or with two distinct contacts closer than
    /// [`tolerance::POSITION_RESOLUTION`]` · L` (their moments cannot be told apart).
    pub fn for_decision(&self) -> Result<(Cow<'_, Grasp>, Option<Normalised>), SpatialError> {
        let n = self.contacts.len() as f64;
        // Sums of r/n and differences of halves: finite for every finite input.
        let c: Vector3<f64> = self.contacts.iter().map(|k| k.position / n).sum();
        let half = |v: Vector3<f64>| v / 2.0;
        let mut size = 0.0f64;
        for k in &self.contacts {
            size = size.max(stable_norm(half(k.position) - half(c)));
        }
        let size = size * 2.0;
        if !size.is_finite() {
            return Err(SpatialError::Span { max: f64::MAX });
        }
        let length = if size > 0.0 { size } else { 1.0 };
        let r = tolerance::SIZE_RANGE;
        let as_given = (1.0 / r..=r).contains(&length)
            && stable_norm(c) <= tolerance::CENTROID_OFFSET * length;
        let scaled = |p: Vector3<f64>| half(p) / (length / 2.0) - half(c) / (length / 2.0);
        // Two distinct contacts must stay distinct at the grasp's resolution.
        for (i, a) in self.contacts.iter().enumerate() {
            let pa = scaled(a.position);
            for (j, b) in self.contacts.iter().enumerate().skip(i + 1) {
                if a.position != b.position
                    && stable_norm(pa - scaled(b.position)) < tolerance::POSITION_RESOLUTION
                {
                    return Err(SpatialError::Resolution {
                        i: i + 1,
                        j: j + 1,
                        distance: stable_norm(half(a.position) - half(b.position)) * 2.0,
                        size: length,
                        resolution: tolerance::POSITION_RESOLUTION,
                    });
                }
            }
        }
        let mu = self.mu.min(tolerance::FRICTION_SATURATION);
        // γ is a length: in the decision coordinates, at most the saturation times
        // the grasp's size (the torsion per unit normal force then dwarfs every
        // moment the contacts can make, as a saturated μ dwarfs the normal force).
        let (origin, unit) = if as_given {
            (Vector3::zeros(), 1.0)
        } else {
            (c, length)
        };
        let model = match self.model {
            ContactModel::SoftFinger { gamma } => ContactModel::SoftFinger {
                gamma: (gamma / unit).min(tolerance::FRICTION_SATURATION * length / unit),
            },
            m => m,
        };
        if as_given && mu == self.mu && model == self.model {
            return Ok((Cow::Borrowed(self), None));
        }
        let length = unit;
        let contacts = self
            .contacts
            .iter()
            .map(|k| Contact {
                position: if as_given {
                    k.position
                } else {
                    scaled(k.position)
                },
                frame: k.frame,
            })
            .collect();
        Ok((
            Cow::Owned(Grasp {
                mu,
                sides: self.sides,
                model,
                contacts,
            }),
            Some(Normalised {
                origin: [origin.x, origin.y, origin.z],
                length,
                mu,
                gamma: match model {
                    ContactModel::SoftFinger { gamma } => Some(gamma),
                    ContactModel::PointWithFriction => None,
                },
            }),
        ))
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

/// `‖v‖` without overflow or underflow (`v` finite).
fn stable_norm(v: Vector3<f64>) -> f64 {
    let m = v.amax();
    if m == 0.0 {
        0.0
    } else {
        (v / m).norm() * m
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
