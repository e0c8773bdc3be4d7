//! Conversions between the crates' values and Python's: exact integers, numpy
//! arrays of poses, Jacobians and postures.

use num_bigint::BigUint;
use pyo3::prelude::*;
use pyo3::types::PyInt;

/// An exact count as a Python `int` (of any size: Pólya counts outgrow 64 bits).
pub fn big_int<'py>(py: Python<'py>, x: &BigUint) -> PyResult<Bound<'py, PyAny>> {
    match u64::try_from(x) {
        Ok(v) => Ok(v.into_pyobject(py)?.into_any()),
        Err(_) => py.get_type::<PyInt>().call1((x.to_string(),)),
    }
}
