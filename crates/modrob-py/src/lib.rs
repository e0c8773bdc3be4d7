//! `modrob` for Python: thin PyO3 wrappers over the modrob crates.
//!
//! The crate owns no algorithm: every function and method calls one function of
//! `modrob-aim`, `modrob-kinematics`, `modrob-task` or `modrob-grasp`, converts its
//! arguments and results (numpy arrays for poses, Jacobians and postures), and raises
//! the crate's error as a subclass of `modrob.ModrobError` with the message the CLI
//! prints. Long calls release the GIL. Built as the extension module `modrob` by
//! maturin (`pyproject.toml`); `cargo build` builds it as an ordinary library, without
//! linking to Python's C API, so the workspace's tests and lints run as usual.
//!
//! - `catalog.rs`: `Catalog` (thesis, TOML, CoBRA/Timor JSON), `Link`,
//!   `RotationGroup`, `patterns`.
//! - `aim.rs`: `Aim`, the lazy `enumerate`.
//! - `enumerate.rs`: `count`, `counts`.
//! - `kinematics.rs`: `Model` (fk, fk_many, jacobian, ik, URDF), `IkResult`,
//!   `Assembly`, `AssemblyModel`.
//! - `task.rs`: `optimize`, `OptimizeResult`.
//! - `grasp.rs`: `force_closure_3d`, `force_closure_3d_file`,
//!   `force_closure_planar`, `two_finger`.
//! - `errors.rs`, `convert.rs`, `tolerance.rs`.

pub mod aim;
pub mod catalog;
pub mod convert;
pub mod enumerate;
pub mod errors;
pub mod grasp;
pub mod kinematics;
pub mod task;
pub mod tolerance;

use pyo3::prelude::*;

/// modrob: modular reconfigurable robots (Chen 1994) and grasp planning (Zheng & Qian
/// 2005) from Python — RobotEnumerate, kinematics with numpy, task optimisation and
/// force closure over the modrob crates. See docs/python.md.
#[pymodule(name = "modrob")]
fn modrob_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_class::<catalog::Catalog>()?;
    m.add_class::<catalog::Link>()?;
    m.add_class::<catalog::RotationGroup>()?;
    m.add_class::<aim::Aim>()?;
    m.add_class::<aim::AimIterator>()?;
    m.add_class::<kinematics::Model>()?;
    m.add_class::<kinematics::IkResult>()?;
    m.add_class::<kinematics::Assembly>()?;
    m.add_class::<kinematics::AssemblyModel>()?;
    m.add_class::<task::OptimizeResult>()?;
    m.add_function(wrap_pyfunction!(catalog::patterns, m)?)?;
    m.add_function(wrap_pyfunction!(enumerate::count, m)?)?;
    m.add_function(wrap_pyfunction!(enumerate::counts, m)?)?;
    m.add_function(wrap_pyfunction!(aim::enumerate, m)?)?;
    m.add_function(wrap_pyfunction!(task::optimize, m)?)?;
    m.add_function(wrap_pyfunction!(grasp::force_closure_3d, m)?)?;
    m.add_function(wrap_pyfunction!(grasp::force_closure_3d_file, m)?)?;
    m.add_function(wrap_pyfunction!(grasp::force_closure_planar, m)?)?;
    m.add_function(wrap_pyfunction!(grasp::two_finger, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
