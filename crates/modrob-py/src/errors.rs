//! The exception hierarchy: `modrob.ModrobError` and one subclass per crate, each
//! carrying the message the CLI prints (the error's `Display`, prefixed by the file
//! where a file was read).

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

create_exception!(
    modrob,
    ModrobError,
    PyException,
    "Every error modrob raises: bad input (named by file, line, field and value) or a result that is not one."
);
create_exception!(
    modrob,
    GroupsError,
    ModrobError,
    "An error of modrob-groups: permutation groups, cycle indices, Pólya counts (thesis Ch. 3)."
);
create_exception!(
    modrob,
    AimError,
    ModrobError,
    "An error of modrob-aim: catalogs, module databases, AIMs, patterns and RobotEnumerate (thesis Ch. 2–4)."
);
create_exception!(
    modrob,
    KinematicsError,
    ModrobError,
    "An error of modrob-kinematics: models, forward and inverse kinematics, Jacobians, URDF (thesis Ch. 5)."
);
create_exception!(
    modrob,
    TaskError,
    ModrobError,
    "An error of modrob-task: task files, the ACEF and the searches (thesis Ch. 6)."
);
create_exception!(
    modrob,
    GraspError,
    ModrobError,
    "An error of modrob-grasp: planar and 3-D force closure (thesis Ch. 7; Zheng & Qian 2005)."
);

/// `Result::map_err` into one of the exceptions: `.map_err(aim)?`.
pub fn aim(e: impl std::fmt::Display) -> PyErr {
    AimError::new_err(e.to_string())
}

/// Into [`KinematicsError`].
pub fn kinematics(e: impl std::fmt::Display) -> PyErr {
    KinematicsError::new_err(e.to_string())
}

/// Into [`TaskError`].
pub fn task(e: impl std::fmt::Display) -> PyErr {
    TaskError::new_err(e.to_string())
}

/// Into [`GraspError`].
pub fn grasp(e: impl std::fmt::Display) -> PyErr {
    GraspError::new_err(e.to_string())
}

/// Into [`GroupsError`].
pub fn groups(e: impl std::fmt::Display) -> PyErr {
    GroupsError::new_err(e.to_string())
}

/// Adds the exception classes to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ModrobError", py.get_type::<ModrobError>())?;
    m.add("GroupsError", py.get_type::<GroupsError>())?;
    m.add("AimError", py.get_type::<AimError>())?;
    m.add("KinematicsError", py.get_type::<KinematicsError>())?;
    m.add("TaskError", py.get_type::<TaskError>())?;
    m.add("GraspError", py.get_type::<GraspError>())?;
    Ok(())
}
