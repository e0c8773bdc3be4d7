//! The JSON form of a spatial grasp (the `modrob grasp fc3d --input` file and the
//! fixtures under `fixtures/grasps/`).
//!
//! ```json
//! {"mu": 0.3, "sides": 100,
//!  "contacts": [{"position": [2, 0, 0],
//!                "frame": [[-1, 0, 0], [0, 0, 1], [0, 1, 0]]}]}
//! ```
//!
//! `frame` is R_i of eq. (8) written row by row, exactly as the paper prints it, so
//! its first *column* is the inward normal. Optional fields: `gamma` (soft-finger
//! torsional friction, thesis 7.2.3), `source` (free text) and `printed` (the values
//! a paper prints for this grasp, used by `cargo xtask thesis`).

use super::contact::{Contact, ContactModel, Grasp};
use super::error::SpatialError;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// One contact as written in the JSON file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactInput {
    /// r_i: three numbers.
    pub position: Vec<f64>,
    /// R_i row by row: three rows of three numbers.
    pub frame: Vec<Vec<f64>>,
}

/// What a paper prints for a grasp (kept beside the input for comparison only).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Printed {
    /// The printed z_max(−P).
    pub z_max: f64,
    /// The printed centroid P (Example 1 prints only five components, erratum 11).
    pub centroid: Vec<f64>,
    /// The printed verdict.
    pub force_closure: bool,
}

/// A whole grasp as written in the JSON file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GraspInput {
    /// Friction coefficient μ.
    pub mu: f64,
    /// Sides m of each friction pyramid, eq. (7).
    pub sides: usize,
    /// Soft-finger torsional friction γ; absent means point contacts with friction.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gamma: Option<f64>,
    /// The contacts.
    pub contacts: Vec<ContactInput>,
    /// Where the grasp comes from (free text).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// Values printed by the source, for comparison.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub printed: Option<Printed>,
}

impl GraspInput {
    /// Parses the JSON text (malformed JSON and unknown fields are errors). When the
    /// text is JSON but one of the contacts is malformed (a missing or unknown
    /// field, a string for a number, …), the error names that contact, 1-based.
    pub fn from_json(text: &str) -> Result<Self, SpatialError> {
        serde_json::from_str(text).map_err(|e| {
            let value: Option<serde_json::Value> = serde_json::from_str(text).ok();
            let contacts = value
                .as_ref()
                .and_then(|v| v.get("contacts"))
                .and_then(|c| c.as_array());
            for (i, c) in contacts.into_iter().flatten().enumerate() {
                if let Err(ce) = ContactInput::deserialize(c) {
                    return SpatialError::Parse(format!("contact {}: {ce}", i + 1));
                }
            }
            SpatialError::Parse(e.to_string())
        })
    }

    /// Checks shapes and values and builds the [`Grasp`].
    pub fn to_grasp(&self) -> Result<Grasp, SpatialError> {
        let mut contacts = Vec::with_capacity(self.contacts.len());
        for (i, c) in self.contacts.iter().enumerate() {
            let number = i + 1;
            if c.position.len() != 3 {
                return Err(SpatialError::Shape {
                    contact: number,
                    field: "position",
                    expected: "3 numbers",
                });
            }
            if c.frame.len() != 3 || c.frame.iter().any(|row| row.len() != 3) {
                return Err(SpatialError::Shape {
                    contact: number,
                    field: "frame",
                    expected: "3 rows of 3 numbers (R_i row by row)",
                });
            }
            let position = Vector3::new(c.position[0], c.position[1], c.position[2]);
            let frame = Matrix3::from_fn(|r, k| c.frame[r][k]);
            contacts.push(Contact { position, frame });
        }
        let model = match self.gamma {
            None => ContactModel::PointWithFriction,
            Some(gamma) => ContactModel::SoftFinger { gamma },
        };
        Grasp::new(self.mu, self.sides, model, contacts)
    }

    /// The JSON form of a grasp (frames row by row).
    pub fn from_grasp(grasp: &Grasp) -> Self {
        let contacts = grasp
            .contacts()
            .iter()
            .map(|c| ContactInput {
                position: c.position.iter().copied().collect(),
                frame: (0..3)
                    .map(|r| (0..3).map(|k| c.frame[(r, k)]).collect())
                    .collect(),
            })
            .collect();
        let gamma = match grasp.model() {
            ContactModel::PointWithFriction => None,
            ContactModel::SoftFinger { gamma } => Some(gamma),
        };
        Self {
            mu: grasp.mu(),
            sides: grasp.sides(),
            gamma,
            contacts,
            source: None,
            printed: None,
        }
    }
}

/// Reads a grasp in either JSON form `modrob grasp fc3d` accepts: contacts by
/// position and frame ([`GraspInput`]), or contacts on Zheng & Qian's snuff bottle
/// by surface parameters ([`super::BottleGraspInput`], recognised by its `bottle`
/// field; frames rebuilt from (α_i, β_i)). Returns the grasp and what the source
/// printed, if it says.
pub fn grasp_from_json(text: &str) -> Result<(Grasp, Option<Printed>), SpatialError> {
    let is_bottle = serde_json::from_str::<serde_json::Value>(text)
        .ok()
        .is_some_and(|v| v.get("bottle").is_some());
    if is_bottle {
        let input = super::BottleGraspInput::from_json(text)?;
        Ok((input.to_grasp()?, input.printed))
    } else {
        let input = GraspInput::from_json(text)?;
        Ok((input.to_grasp()?, input.printed))
    }
}
