//! Linearised friction cones and primitive contact wrenches, eqs. (7) and (8).

use super::contact::{ContactModel, Grasp};
use nalgebra::{Vector3, Vector6};
use serde::{Deserialize, Serialize};

/// Whether primitive wrenches are used as eq. (8) gives them or scaled to unit length.
///
/// The paper's printed P and z_max come out only with unit wrenches (erratum 13);
/// the scaling changes the index z_max, never the verdict. Every output says which.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WrenchScaling {
    /// w_ij / ‖w_ij‖ (the paper's implicit convention, erratum 13).
    Unit,
    /// w_ij = [s_ij; r_i × s_ij] as in eq. (8).
    Raw,
}

impl WrenchScaling {
    /// `"unit"` or `"raw"`.
    pub fn as_str(self) -> &'static str {
        match self {
            WrenchScaling::Unit => "unit",
            WrenchScaling::Raw => "raw",
        }
    }
}

impl std::str::FromStr for WrenchScaling {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "unit" => Ok(WrenchScaling::Unit),
            "raw" => Ok(WrenchScaling::Raw),
            other => Err(format!("wrenches must be `unit` or `raw`, not `{other}`")),
        }
    }
}

impl std::fmt::Display for WrenchScaling {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Eq. (7): the edge vector d_j = [1, μ cos(2jπ/m), μ sin(2jπ/m)]ᵀ of the m-sided
/// pyramid inscribed in the friction cone, j = 1, …, m, in contact coordinates.
pub fn edge_vector(mu: f64, j: usize, m: usize) -> Vector3<f64> {
    let angle = 2.0 * std::f64::consts::PI * j as f64 / m as f64;
    Vector3::new(1.0, mu * angle.cos(), mu * angle.sin())
}

/// Eq. (8): the primitive wrenches w_ij = [s_ij; r_i × s_ij] with s_ij = R_i d_j,
/// written into `out` (cleared first), contact by contact, j = 1, …, m.
///
/// For soft fingers (thesis 7.2.3) every edge yields two wrenches,
/// [s_ij; r_i × s_ij ± γ n_i], the extreme points of the cross-section
/// {‖f_t‖ ≤ μ, |τ| ≤ γ} of the soft-finger cone at f_n = 1. With
/// [`WrenchScaling::Unit`] each wrench is divided by its length.
pub fn primitive_wrenches(grasp: &Grasp, scaling: WrenchScaling, out: &mut Vec<Vector6<f64>>) {
    let mut table = Vec::new();
    edge_table(grasp.sides(), &mut table);
    primitive_wrenches_with_table(grasp, scaling, &table, out);
}

/// The unit circle points (cos(2jπ/m), sin(2jπ/m)), j = 1, …, m, of eq. (7), written
/// into `out` (cleared first). Workspaces keep this table between calls.
pub fn edge_table(m: usize, out: &mut Vec<(f64, f64)>) {
    out.clear();
    out.extend((1..=m).map(|j| {
        let angle = 2.0 * std::f64::consts::PI * j as f64 / m as f64;
        (angle.cos(), angle.sin())
    }));
}

/// [`primitive_wrenches`] with a precomputed [`edge_table`] of `grasp.sides()` entries.
pub(crate) fn primitive_wrenches_with_table(
    grasp: &Grasp,
    scaling: WrenchScaling,
    table: &[(f64, f64)],
    out: &mut Vec<Vector6<f64>>,
) {
    out.clear();
    let mu = grasp.mu();
    let per_edge = match grasp.model() {
        ContactModel::PointWithFriction => 1,
        ContactModel::SoftFinger { .. } => 2,
    };
    out.reserve(grasp.contacts().len() * table.len() * per_edge);
    for c in grasp.contacts() {
        let n = c.normal();
        // s_ij = R_i d_j = n + μ (cos θ_j t_1 + sin θ_j t_2); its moment is linear too.
        let t1: Vector3<f64> = c.frame.column(1) * mu;
        let t2: Vector3<f64> = c.frame.column(2) * mu;
        let (mn, m1, m2) = (
            c.position.cross(&n),
            c.position.cross(&t1),
            c.position.cross(&t2),
        );
        for &(cos, sin) in table {
            let s = n + t1 * cos + t2 * sin;
            let moment = mn + m1 * cos + m2 * sin;
            match grasp.model() {
                ContactModel::PointWithFriction => push(out, s, moment, scaling),
                ContactModel::SoftFinger { gamma } => {
                    push(out, s, moment + n * gamma, scaling);
                    push(out, s, moment - n * gamma, scaling);
                }
            }
        }
    }
}

fn push(
    out: &mut Vec<Vector6<f64>>,
    force: Vector3<f64>,
    moment: Vector3<f64>,
    scaling: WrenchScaling,
) {
    let w = Vector6::new(force.x, force.y, force.z, moment.x, moment.y, moment.z);
    out.push(match scaling {
        WrenchScaling::Raw => w,
        // ‖w‖ ≥ ‖s‖ ≥ 1 because d_j has first component 1 and R_i is a rotation.
        WrenchScaling::Unit => w * (1.0 / w.norm()),
    });
}

/// The centroid P = (1/N) Σ w_ij, the interior point of H(W) used by the ray.
pub fn centroid(wrenches: &[Vector6<f64>]) -> Vector6<f64> {
    let mut sum = Vector6::zeros();
    for w in wrenches {
        sum += w;
    }
    if wrenches.is_empty() {
        sum
    } else {
        sum / wrenches.len() as f64
    }
}

/// The raw centroid of a grasp in closed form: for every m ≥ 3 the edge vectors of
/// eq. (7) average to [1, 0, 0]ᵀ, so P = (1/n) Σ_i [n_i; r_i × n_i] (the ± moments of
/// soft fingers cancel too). It is also the centroid of the exact cones' unit
/// normal-force sections, which makes pyramid and exact z_max comparable.
pub fn raw_centroid(grasp: &Grasp) -> Vector6<f64> {
    let mut sum = Vector6::zeros();
    for c in grasp.contacts() {
        let n = c.normal();
        let m = c.position.cross(&n);
        sum += Vector6::new(n.x, n.y, n.z, m.x, m.y, m.z);
    }
    sum / grasp.contacts().len() as f64
}
