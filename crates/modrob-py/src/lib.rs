//! `modrob` for Python: thin PyO3 wrappers over the modrob crates.
//!
//! The crate owns no algorithm: every function and method calls one function of
//! `modrob-aim`, `modrob-kinematics`, `modrob-task` or `modrob-grasp`, converts its
//! arguments and results (numpy arrays for poses, Jacobians and postures), and raises
//! the crate's error as a subclass of `modrob.ModrobError` with the message the CLI
//! prints. Long calls release the GIL. Built as the extension module `modrob` by
//! maturin (`pyproject.toml`); `cargo build` builds it as an ordinary library, without
//! linking to Python's C API, so the workspace's tests and lints run as usual.

pub mod catalog;
pub mod convert;
pub mod enumerate;
pub mod errors;

use pyo3::prelude::*;

/// The Python module `modrob`.
#[pymodule(name = "modrob")]
fn modrob_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_class::<catalog::Catalog>()?;
    m.add_function(wrap_pyfunction!(enumerate::count, m)?)?;
    m.add_function(wrap_pyfunction!(enumerate::counts, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
