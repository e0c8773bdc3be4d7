//! Grasp planning (thesis Ch. 7; Zheng & Qian 2005): the 3-D frictional
//! force-closure test by ray shooting, the planar n-finger test with FCGRASPID and
//! the two-finger test.

use crate::convert::json_to_py;
use crate::errors;
use modrob_grasp::planar::{fc_grasp_id, two_finger_grasp, Object};
use modrob_grasp::spatial::{
    grasp_from_json, Contact, ContactModel, ForceClosureTest, Grasp, WrenchScaling,
};
use numpy::{AllowTypeChange, PyArrayLike2};
use pyo3::prelude::*;

/// `"unit"`, `"raw"` or `None`.
fn scaling(w: Option<&str>) -> PyResult<Option<WrenchScaling>> {
    w.map(|w| w.parse::<WrenchScaling>().map_err(errors::grasp))
        .transpose()
}

/// The report of a 3-D test as a dict, as `modrob grasp fc3d --json` prints it.
fn report<'py>(
    py: Python<'py>,
    grasp: &Grasp,
    exact: bool,
    w: Option<WrenchScaling>,
) -> PyResult<Bound<'py, PyAny>> {
    let r = py
        .detach(|| ForceClosureTest::new().decide(grasp, exact, w))
        .map_err(errors::grasp)?;
    let v = serde_json::to_value(&r).map_err(errors::grasp)?;
    json_to_py(py, &v)
}

/// Rows of a `(k, 3)` array.
fn rows3(
    a: &PyArrayLike2<'_, f64, AllowTypeChange>,
    what: &str,
) -> PyResult<Vec<nalgebra::Vector3<f64>>> {
    let a = a.as_array();
    if a.ncols() != 3 {
        return Err(errors::grasp(format!(
            "{what}: a (k, 3) array, {} columns given",
            a.ncols()
        )));
    }
    Ok(a.outer_iter()
        .map(|r| nalgebra::Vector3::new(r[0], r[1], r[2]))
        .collect())
}

/// The 3-D frictional force-closure test (Zheng & Qian 2005, Thm. 2: ray shooting
/// from the centroid of the primitive wrenches, `z_max(−P) < 1`): contacts at the
/// rows of `contacts` `(k, 3)` with inward unit normals `normals` `(k, 3)`, friction
/// coefficient `mu`, `sides`-sided friction pyramids (eq. 7); `gamma` a soft
/// finger's torsional friction (thesis 7.2.3); `exact` the true Coulomb cones;
/// `wrenches` `"unit"` (the paper's convention, default) or `"raw"`. Returns the
/// report `modrob grasp fc3d --json` prints: `force_closure`, `z_max`, `reason`,
/// `centroid`, Liu's steps and how the grasp was normalised.
#[pyfunction]
#[pyo3(signature = (contacts, normals, mu, *, sides=4, gamma=None, exact=false, wrenches=None))]
#[allow(clippy::too_many_arguments)]
pub fn force_closure_3d<'py>(
    py: Python<'py>,
    contacts: PyArrayLike2<'py, f64, AllowTypeChange>,
    normals: PyArrayLike2<'py, f64, AllowTypeChange>,
    mu: f64,
    sides: usize,
    gamma: Option<f64>,
    exact: bool,
    wrenches: Option<&str>,
) -> PyResult<Bound<'py, PyAny>> {
    let p = rows3(&contacts, "contacts")?;
    let n = rows3(&normals, "normals")?;
    if p.len() != n.len() {
        return Err(errors::grasp(format!(
            "{} contacts but {} normals",
            p.len(),
            n.len()
        )));
    }
    let mut cs = Vec::with_capacity(p.len());
    for (i, (p, n)) in p.into_iter().zip(n).enumerate() {
        let len = n.norm();
        if !(len.is_finite()
            && (len - 1.0).abs() <= modrob_grasp::spatial::tolerance::FRAME_ORTHONORMALITY)
        {
            return Err(errors::grasp(format!(
                "normal {}: not a unit vector (length {len})",
                i + 1
            )));
        }
        cs.push(Contact::from_normal(p, n));
    }
    let model = match gamma {
        None => ContactModel::PointWithFriction,
        Some(gamma) => ContactModel::SoftFinger { gamma },
    };
    let grasp = Grasp::new(mu, sides, model, cs).map_err(errors::grasp)?;
    report(py, &grasp, exact, scaling(wrenches)?)
}

/// The 3-D test of a grasp file (JSON: mu, sides, contacts with position and frame;
/// or a grasp of Zheng & Qian's snuff bottle), as `modrob grasp fc3d --input FILE`.
#[pyfunction]
#[pyo3(signature = (path, *, exact=false, wrenches=None))]
pub fn force_closure_3d_file<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
    exact: bool,
    wrenches: Option<&str>,
) -> PyResult<Bound<'py, PyAny>> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(&path)
        .map_err(|e| errors::grasp(format!("cannot read {name}: {e}")))?;
    let (grasp, _) = grasp_from_json(&text).map_err(|e| errors::grasp(format!("{name}: {e}")))?;
    report(py, &grasp, exact, scaling(wrenches)?)
}

/// The planar n-finger test (ForceClosure, 7.29–7.31) with FCGRASPID (7.4.3.2), as
/// `modrob grasp planar --json`: `object` is `disk:R`, `ellipse:A,B` or
/// `bspline:FILE.toml`; `contacts` the contact parameters u₁, u₂, …; returns
/// `{"force_closure", "fc_sets"}` with the fingers of every FC contact set, 1-based.
#[pyfunction]
pub fn force_closure_planar<'py>(
    py: Python<'py>,
    object: &str,
    contacts: Vec<f64>,
    mu: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let object = Object::parse(object).map_err(errors::grasp)?;
    let sets = py
        .detach(|| fc_grasp_id(&object, &contacts, mu))
        .map_err(errors::grasp)?;
    let sets: Vec<Vec<usize>> = sets
        .into_iter()
        .map(|s| s.into_iter().map(|i| i + 1).collect())
        .collect();
    json_to_py(
        py,
        &serde_json::json!({"force_closure": !sets.is_empty(), "fc_sets": sets}),
    )
}

/// The two-finger test (Def. 7.3, 7.6–7.9) at contact parameters `u1`, `u2`:
/// `"squeezing"`, `"expanding"` or `"not_force_closure"`.
#[pyfunction]
pub fn two_finger(object: &str, u1: f64, u2: f64, mu: f64) -> PyResult<String> {
    let object = Object::parse(object).map_err(errors::grasp)?;
    let g = two_finger_grasp(&object, u1, u2, mu).map_err(errors::grasp)?;
    let v = serde_json::to_value(g).map_err(errors::grasp)?;
    Ok(v.as_str().unwrap_or_default().to_string())
}
