//! Task specifications (thesis 6.2): working points, task evaluation criteria
//! (TECs, 6.2.2) and the total performance μ (6.1).

use crate::error::TaskError;
use crate::tolerance;
use modrob_kinematics::{IkTarget, Pose};
use nalgebra::{DMatrix, Rotation3, Translation3, Vector3};

/// One working point `w_p` of a task (6.2.1): a position of the end link's origin
/// in the base frame, or a full pose `(x, y, z, θ, φ, ψ)` with Z-Y-Z Euler angles
/// (`R = Rz(θ)·Ry(φ)·Rz(ψ)`, radians).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TaskPoint {
    /// `(x, y, z)`: where the end link's origin must pass.
    Position(Vector3<f64>),
    /// `(x, y, z, θ, φ, ψ)`: the end link's whole pose.
    Pose([f64; 6]),
}

impl TaskPoint {
    /// A point from 3 coordinates (a position) or 6 (a pose); `index` (0-based) names
    /// it in errors.
    pub fn from_coordinates(index: usize, c: &[f64]) -> Result<Self, TaskError> {
        if let Some(k) = c.iter().position(|x| !x.is_finite()) {
            return Err(TaskError::NotFinite {
                point: index + 1,
                coordinate: k + 1,
                value: c[k],
            });
        }
        match c.len() {
            3 => Ok(TaskPoint::Position(Vector3::new(c[0], c[1], c[2]))),
            6 => Ok(TaskPoint::Pose([c[0], c[1], c[2], c[3], c[4], c[5]])),
            n => Err(TaskError::PointArity {
                point: index + 1,
                found: n,
            }),
        }
    }

    /// The point's coordinates as written: `(x, y, z)` or `(x, y, z, θ, φ, ψ)`.
    pub fn coordinates(&self) -> Vec<f64> {
        match *self {
            TaskPoint::Position(p) => vec![p.x, p.y, p.z],
            TaskPoint::Pose(v) => v.to_vec(),
        }
    }

    /// The NIK target of this point (5.3), in the frame the point is given in.
    pub fn ik_target(&self) -> IkTarget {
        match *self {
            TaskPoint::Position(p) => IkTarget::Position(p),
            TaskPoint::Pose([x, y, z, theta, phi, psi]) => {
                let r = Rotation3::from_axis_angle(&Vector3::z_axis(), theta)
                    * Rotation3::from_axis_angle(&Vector3::y_axis(), phi)
                    * Rotation3::from_axis_angle(&Vector3::z_axis(), psi);
                IkTarget::Pose(Pose::from_parts(Translation3::new(x, y, z), r))
            }
        }
    }

    /// The end link's origin this point asks for (the position part of a pose).
    pub fn position(&self) -> Vector3<f64> {
        match *self {
            TaskPoint::Position(p) => p,
            TaskPoint::Pose([x, y, z, ..]) => Vector3::new(x, y, z),
        }
    }

    /// Rows of the Jacobian the TEC is taken of: 3 for a position (`J^e`, 5.71), 6
    /// for a pose (`J^E`, 5.69).
    pub fn rows(&self) -> usize {
        match self {
            TaskPoint::Position(_) => 3,
            TaskPoint::Pose(_) => 6,
        }
    }
}

/// A robot task (6.2.1): a collection of working points.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskSpec {
    points: Vec<TaskPoint>,
}

impl TaskSpec {
    /// A task of `points`; refuses an empty set (6.2.1).
    pub fn new(points: Vec<TaskPoint>) -> Result<Self, TaskError> {
        if points.is_empty() {
            return Err(TaskError::NoPoints);
        }
        for (i, p) in points.iter().enumerate() {
            let c: Vec<f64> = match p {
                TaskPoint::Position(v) => v.iter().copied().collect(),
                TaskPoint::Pose(a) => a.to_vec(),
            };
            TaskPoint::from_coordinates(i, &c)?;
        }
        Ok(TaskSpec { points })
    }

    /// A task of positions given as `[x, y, z]`.
    pub fn positions(points: &[[f64; 3]]) -> Result<Self, TaskError> {
        let pts = points
            .iter()
            .enumerate()
            .map(|(i, p)| TaskPoint::from_coordinates(i, p))
            .collect::<Result<Vec<_>, _>>()?;
        TaskSpec::new(pts)
    }

    /// The working points.
    pub fn points(&self) -> &[TaskPoint] {
        &self.points
    }

    /// Table 6.2: the six task points of Example 6.6.
    pub fn table_6_2() -> Self {
        TaskSpec::positions(&TABLE_6_2).unwrap_or_else(|_| unreachable!("Table 6.2 is finite"))
    }

    /// Table 6.3: the six task points of Examples 6.7 and 6.8, on a 135° arc of
    /// `r = 5.656` at height 4.
    pub fn table_6_3() -> Self {
        TaskSpec::positions(&TABLE_6_3).unwrap_or_else(|_| unreachable!("Table 6.3 is finite"))
    }
}

/// Table 6.2 (Example 6.6), as printed.
pub const TABLE_6_2: [[f64; 3]; 6] = [
    [3.0, 0.5, 0.5],
    [3.0, 0.5, 1.5],
    [2.0, 2.0, 1.5],
    [2.0, 2.0, 0.5],
    [0.5, 3.0, 0.5],
    [0.5, 3.0, 1.5],
];

/// Table 6.3 (Examples 6.7, 6.8), as printed.
pub const TABLE_6_3: [[f64; 3]; 6] = [
    [-5.657, 0.0, 4.0],
    [-4.899, 2.828, 4.0],
    [-2.828, 4.899, 4.0],
    [0.0, 5.657, 4.0],
    [2.828, 4.899, 4.0],
    [4.0, 4.0, 4.0],
];

/// Table 6.1 (Example 6.1): the three task points of the robot of Example 5.10.
pub const TABLE_6_1: [[f64; 3]; 3] = [[-3.5, 3.5, 3.0], [-3.5, 4.0, 3.5], [-2.5, 5.0, 4.0]];

/// A task evaluation criterion (6.2.2): a local measure of a Jacobian that grows as
/// the posture gets better (requirement 2 of 6.2.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Criterion {
    /// Yoshikawa's manipulability `√det(J Jᵀ)`, the product of the singular values.
    Manipulability,
    /// Klein and Blaho's minimum singular value `min σ(J)`.
    MinSingularValue,
    /// Angeles' conditioning index `σ_min / σ_max ∈ [0, 1]`, the reciprocal of the
    /// condition number.
    ConditioningIndex,
}

impl Criterion {
    /// `manipulability`, `min-singular-value` or `conditioning-index`. The condition
    /// number itself is refused with a pointer to its reciprocal: it decreases as
    /// the posture improves, against requirement 2 of 6.2.2.
    pub fn parse(name: &str) -> Result<Self, TaskError> {
        match name {
            "manipulability" => Ok(Criterion::Manipulability),
            "min-singular-value" => Ok(Criterion::MinSingularValue),
            "conditioning-index" => Ok(Criterion::ConditioningIndex),
            "condition-number" => Err(TaskError::Criterion(
                "condition-number grows as a posture gets worse (6.2.2, requirement 2); use conditioning-index, its reciprocal".into(),
            )),
            other => Err(TaskError::Criterion(format!(
                "`{other}` is unknown; expected manipulability, min-singular-value or conditioning-index"
            ))),
        }
    }

    /// The name [`Criterion::parse`] reads.
    pub fn name(self) -> &'static str {
        match self {
            Criterion::Manipulability => "manipulability",
            Criterion::MinSingularValue => "min-singular-value",
            Criterion::ConditioningIndex => "conditioning-index",
        }
    }

    /// This criterion's value in `m`.
    pub fn of(self, m: &JacobianMeasures) -> f64 {
        match self {
            Criterion::Manipulability => m.manipulability,
            Criterion::MinSingularValue => m.min_singular_value,
            Criterion::ConditioningIndex => m.conditioning_index,
        }
    }
}

/// The local measures of 6.2.2 of one Jacobian `J` (m × n).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct JacobianMeasures {
    /// `√det(J Jᵀ)` (Yoshikawa); 0 when `n < m`.
    pub manipulability: f64,
    /// `Cond(J) = σ_max / σ_min` (Klein and Blaho); infinite when singular.
    pub condition_number: f64,
    /// `min σ(J)` over the `m` singular values of `J Jᵀ`'s square roots; 0 when `n < m`.
    pub min_singular_value: f64,
    /// `CI = 1 / Cond(J)` (Angeles), in `[0, 1]`.
    pub conditioning_index: f64,
}

/// The measures of 6.2.2 of `j` (m × n): from its singular values; when `n < m`
/// the missing singular values are 0 (`J Jᵀ` is singular).
///
/// ```
/// use modrob_task::task::measures;
/// let j = nalgebra::DMatrix::from_row_slice(2, 2, &[2.0, 0.0, 0.0, 0.5]);
/// let m = measures(&j);
/// assert!((m.manipulability - 1.0).abs() < 1e-12);
/// assert!((m.condition_number - 4.0).abs() < 1e-12);
/// assert!((m.conditioning_index - 0.25).abs() < 1e-12);
/// assert!((m.min_singular_value - 0.5).abs() < 1e-12);
/// ```
pub fn measures(j: &DMatrix<f64>) -> JacobianMeasures {
    let (m, n) = j.shape();
    let mut s: Vec<f64> = if m == 0 || n == 0 {
        Vec::new()
    } else {
        j.clone()
            .svd(false, false)
            .singular_values
            .iter()
            .copied()
            .collect()
    };
    s.resize(m, 0.0);
    s.sort_by(|a, b| b.total_cmp(a));
    let max = s.first().copied().unwrap_or(0.0);
    let min = s.last().copied().unwrap_or(0.0);
    let singular = max <= 0.0 || min <= tolerance::SINGULAR * max;
    JacobianMeasures {
        manipulability: s.iter().product::<f64>().max(0.0),
        condition_number: if singular { f64::INFINITY } else { max / min },
        min_singular_value: min.max(0.0),
        conditioning_index: if singular { 0.0 } else { min / max },
    }
}

/// Eq. (6.1): the total performance `μ = min_i μ_i`; 0 for an empty list.
pub fn total_performance(values: &[f64]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    values.iter().copied().fold(f64::INFINITY, f64::min)
}
