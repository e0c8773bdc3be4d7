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
    out.push(scaled(force, moment, scaling));
}

fn scaled(force: Vector3<f64>, moment: Vector3<f64>, scaling: WrenchScaling) -> Vector6<f64> {
    let w = Vector6::new(force.x, force.y, force.z, moment.x, moment.y, moment.z);
    match scaling {
        WrenchScaling::Raw => w,
        // ‖w‖ ≥ ‖s‖ ≥ 1 because d_j has first component 1 and R_i is a rotation.
        WrenchScaling::Unit => w * (1.0 / w.norm()),
    }
}

/// Points of ℝ⁶ (primitive wrenches, LP columns) stored coordinate by coordinate: six
/// contiguous arrays, one per coordinate (structure of arrays). Loops over many
/// points then read each coordinate with unit stride, which lets the compiler
/// vectorise them (two f64 lanes with baseline SSE2): the pricing pass of the dense
/// simplex, c − yᵀw_j over a block of columns, and the generation of eq. (8).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Columns {
    coords: [Vec<f64>; 6],
}

impl Columns {
    /// No points.
    pub fn new() -> Self {
        Self::default()
    }

    /// The points of `points`, in order.
    pub fn from_vectors(points: &[Vector6<f64>]) -> Self {
        let mut c = Self::new();
        for w in points {
            c.push(w);
        }
        c
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.coords[0].len()
    }

    /// Whether there is no point.
    pub fn is_empty(&self) -> bool {
        self.coords[0].is_empty()
    }

    /// Removes every point (keeps the memory).
    pub fn clear(&mut self) {
        for c in &mut self.coords {
            c.clear();
        }
    }

    /// Appends a point.
    pub fn push(&mut self, w: &Vector6<f64>) {
        for (c, &x) in self.coords.iter_mut().zip(w.iter()) {
            c.push(x);
        }
    }

    /// Point `j` (panics if `j ≥ len`, like slice indexing).
    pub fn get(&self, j: usize) -> Vector6<f64> {
        Vector6::from_fn(|k, _| self.coords[k][j])
    }

    /// The six coordinate arrays, each of length [`Self::len`].
    pub fn coords(&self) -> &[Vec<f64>; 6] {
        &self.coords
    }

    /// The points, in order.
    pub fn iter(&self) -> impl Iterator<Item = Vector6<f64>> + '_ {
        (0..self.len()).map(|j| self.get(j))
    }

    /// Resizes every coordinate array to `n` entries (new entries 0) and returns them
    /// for writing.
    fn resized(&mut self, n: usize) -> &mut [Vec<f64>; 6] {
        for c in &mut self.coords {
            c.resize(n, 0.0);
        }
        &mut self.coords
    }
}

/// [`primitive_wrenches`] written coordinate by coordinate into `out` (cleared
/// first), in the same order and with the same arithmetic (up to the rounding of ‖w‖), from the edge table of
/// eq. (7) split into its cosines and sines (`grasp.sides()` entries each). For point
/// contacts the loop over the edges of a contact is a straight run of independent
/// lane-wise products, sums, square roots and divisions, so it vectorises.
pub fn primitive_wrench_columns(
    grasp: &Grasp,
    scaling: WrenchScaling,
    cos: &[f64],
    sin: &[f64],
    out: &mut Columns,
) {
    let m = cos.len().min(sin.len());
    let (cos, sin) = (&cos[..m], &sin[..m]);
    let per_edge = match grasp.model() {
        ContactModel::PointWithFriction => 1,
        ContactModel::SoftFinger { .. } => 2,
    };
    let n = grasp.contacts().len() * m * per_edge;
    let [o0, o1, o2, o3, o4, o5] = out.resized(n);
    let mu = grasp.mu();
    for (i, c) in grasp.contacts().iter().enumerate() {
        let nrm = c.normal();
        // s_ij = R_i d_j = n + μ (cos θ_j t_1 + sin θ_j t_2); its moment is linear too.
        let t1: Vector3<f64> = c.frame.column(1) * mu;
        let t2: Vector3<f64> = c.frame.column(2) * mu;
        let (mn, m1, m2) = (
            c.position.cross(&nrm),
            c.position.cross(&t1),
            c.position.cross(&t2),
        );
        let range = i * m * per_edge..(i + 1) * m * per_edge;
        let (o0, o1, o2) = (
            &mut o0[range.clone()],
            &mut o1[range.clone()],
            &mut o2[range.clone()],
        );
        let (o3, o4, o5) = (
            &mut o3[range.clone()],
            &mut o4[range.clone()],
            &mut o5[range],
        );
        match grasp.model() {
            ContactModel::PointWithFriction => {
                let edge = |j: usize| {
                    let (cj, sj) = (cos[j], sin[j]);
                    [
                        nrm.x + t1.x * cj + t2.x * sj,
                        nrm.y + t1.y * cj + t2.y * sj,
                        nrm.z + t1.z * cj + t2.z * sj,
                        mn.x + m1.x * cj + m2.x * sj,
                        mn.y + m1.y * cj + m2.y * sj,
                        mn.z + m1.z * cj + m2.z * sj,
                    ]
                };
                // One loop per scaling, so that neither carries a branch.
                match scaling {
                    WrenchScaling::Unit => {
                        for j in 0..m {
                            let w = edge(j);
                            let f = 1.0 / norm6(&w);
                            o0[j] = w[0] * f;
                            o1[j] = w[1] * f;
                            o2[j] = w[2] * f;
                            o3[j] = w[3] * f;
                            o4[j] = w[4] * f;
                            o5[j] = w[5] * f;
                        }
                    }
                    WrenchScaling::Raw => {
                        for j in 0..m {
                            let w = edge(j);
                            o0[j] = w[0];
                            o1[j] = w[1];
                            o2[j] = w[2];
                            o3[j] = w[3];
                            o4[j] = w[4];
                            o5[j] = w[5];
                        }
                    }
                }
            }
            ContactModel::SoftFinger { gamma } => {
                for j in 0..m {
                    let (cj, sj) = (cos[j], sin[j]);
                    let s = nrm + t1 * cj + t2 * sj;
                    let moment = mn + m1 * cj + m2 * sj;
                    for (k, sign) in [(0, 1.0), (1, -1.0)] {
                        let w = scaled(s, moment + nrm * (sign * gamma), scaling);
                        let q = 2 * j + k;
                        o0[q] = w[0];
                        o1[q] = w[1];
                        o2[q] = w[2];
                        o3[q] = w[3];
                        o4[q] = w[4];
                        o5[q] = w[5];
                    }
                }
            }
        }
    }
}

/// ‖w‖, the squares summed in coordinate order.
#[inline(always)]
fn norm6(w: &[f64; 6]) -> f64 {
    (w[0] * w[0] + w[1] * w[1] + w[2] * w[2] + w[3] * w[3] + w[4] * w[4] + w[5] * w[5]).sqrt()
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
