//! Conversions between the crates' values and Python's: exact integers, JSON-shaped
//! reports as dicts and lists, numpy arrays of poses, Jacobians and postures.

use modrob_kinematics::Pose;
use num_bigint::BigUint;
use numpy::ndarray::{ArrayView2, ArrayView3};
use numpy::{PyArray2, PyArray3};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyInt, PyList};

/// An exact count as a Python `int` (of any size: Pólya counts outgrow 64 bits).
pub fn big_int<'py>(py: Python<'py>, x: &BigUint) -> PyResult<Bound<'py, PyAny>> {
    match u64::try_from(x) {
        Ok(v) => Ok(v.into_pyobject(py)?.into_any()),
        Err(_) => py.get_type::<PyInt>().call1((x.to_string(),)),
    }
}

/// A JSON value (what the CLI prints with `--json`) as Python objects: dicts,
/// lists, ints, floats, strings, `None`.
pub fn json_to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value;
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => match (n.as_u64(), n.as_i64()) {
            (Some(u), _) => u.into_pyobject(py)?.into_any(),
            (None, Some(i)) => i.into_pyobject(py)?.into_any(),
            _ => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(a) => {
            let items = a
                .iter()
                .map(|x| json_to_py(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any()
        }
        Value::Object(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                d.set_item(k, json_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// Writes the homogeneous 4 × 4 matrix of `g` (row-major) into `out[..16]`, as
/// `modrob fk` prints it (negative zeros made positive).
pub fn write_pose(g: &Pose, out: &mut [f64]) {
    let r = g.rotation.matrix();
    let t = &g.translation.vector;
    for i in 0..3 {
        for j in 0..3 {
            out[4 * i + j] = r[(i, j)] + 0.0;
        }
        out[4 * i + 3] = t[i] + 0.0;
    }
    out[12..16].copy_from_slice(&[0.0, 0.0, 0.0, 1.0]);
}

/// Poses as an `(n, 4, 4)` array.
pub fn poses_array<'py>(py: Python<'py>, poses: &[Pose]) -> Bound<'py, PyArray3<f64>> {
    let mut buf = vec![0.0; 16 * poses.len()];
    for (g, out) in poses.iter().zip(buf.chunks_exact_mut(16)) {
        write_pose(g, out);
    }
    from_flat3(py, &buf, poses.len())
}

/// One pose as a `(4, 4)` array.
pub fn pose_array<'py>(py: Python<'py>, g: &Pose) -> Bound<'py, PyArray2<f64>> {
    let mut buf = [0.0; 16];
    write_pose(g, &mut buf);
    let view = ArrayView2::from_shape((4, 4), &buf[..]).expect("16 entries are 4 × 4");
    PyArray2::from_array(py, &view)
}

/// `n` row-major 4 × 4 matrices from `buf` as an `(n, 4, 4)` array.
pub fn from_flat3<'py>(py: Python<'py>, buf: &[f64], n: usize) -> Bound<'py, PyArray3<f64>> {
    let view = ArrayView3::from_shape((n, 4, 4), buf).expect("16 entries a matrix");
    PyArray3::from_array(py, &view)
}

/// A row-major `rows × cols` matrix as a 2-D array.
pub fn matrix_array<'py>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    at: impl Fn(usize, usize) -> f64,
) -> Bound<'py, PyArray2<f64>> {
    let buf: Vec<f64> = (0..rows * cols)
        .map(|k| at(k / cols, k % cols) + 0.0)
        .collect();
    let view = ArrayView2::from_shape((rows, cols), &buf[..]).expect("rows × cols entries");
    PyArray2::from_array(py, &view)
}

/// A 4 × 4 homogeneous matrix (a nested sequence or an array) as a pose: its
/// rotation block must be a rotation and its last row `0 0 0 1`.
pub fn pose_from(m: &[Vec<f64>], what: &str) -> Result<Pose, String> {
    if m.len() != 4 || m.iter().any(|r| r.len() != 4) {
        return Err(format!("{what}: a pose is a 4 × 4 homogeneous matrix"));
    }
    if m.iter().flatten().any(|x| !x.is_finite()) {
        return Err(format!("{what}: the pose has a non-finite entry"));
    }
    if m[3] != [0.0, 0.0, 0.0, 1.0] {
        return Err(format!("{what}: the last row of a pose is 0 0 0 1"));
    }
    let r = nalgebra::Matrix3::from_fn(|i, j| m[i][j]);
    let err = (r.transpose() * r - nalgebra::Matrix3::identity()).norm();
    if err > crate::tolerance::POSE_ROTATION || r.determinant() < 0.0 {
        return Err(format!(
            "{what}: the upper-left 3 × 3 block is not a rotation (|RᵀR − I| = {err:.1e})"
        ));
    }
    Ok(Pose::from_parts(
        nalgebra::Translation3::new(m[0][3], m[1][3], m[2][3]),
        nalgebra::Rotation3::from_matrix_unchecked(r),
    ))
}
