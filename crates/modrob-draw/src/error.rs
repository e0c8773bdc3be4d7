//! Errors of modrob-draw: values that say what was wrong and where.

use modrob_aim::{AimError, CatalogError};
use modrob_kinematics::KinematicsError;

/// Why a drawing or a gallery cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DrawError {
    /// The robot cannot be built or posed (an AIM that does not validate, the wrong
    /// number of joint values, …).
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// The AIM is not valid.
    #[error("the AIM is not valid for this catalog: {0}")]
    Aim(#[from] AimError),
    /// A module name the catalog lacks.
    #[error(transparent)]
    Catalog(#[from] CatalogError),
    /// A picture size that cannot be rasterised.
    #[error("a picture of {width} × {height} pixels cannot be drawn; give sizes from 1 to 16384")]
    Size {
        /// Width asked for.
        width: u32,
        /// Height asked for.
        height: u32,
    },
    /// A picture file whose name says no format modrob writes.
    #[error("{path}: give a picture file name ending in .svg or .png")]
    Format {
        /// The path.
        path: String,
    },
    /// The grasp data of a picture cannot be computed.
    #[error(transparent)]
    Grasp(#[from] modrob_grasp::planar::PlanarError),
    /// A rule of a gallery card cannot be checked.
    #[error(transparent)]
    Task(#[from] modrob_task::TaskError),
    /// A mesh file that cannot be read (missing, truncated, not STL).
    #[error("{path}: {problem}")]
    Mesh {
        /// The file, as resolved against its module database (and, where drawn,
        /// the module and body that use it).
        path: String,
        /// What is wrong.
        problem: String,
    },
    /// An assembly that cannot be drawn (the wrong number of joint values, …).
    #[error("{0}")]
    Assembly(String),

    /// The PNG encoder failed.
    #[error("cannot encode the PNG: {0}")]
    Encode(String),
    /// A file or directory that cannot be written.
    #[error("cannot write {path}: {message}")]
    Io {
        /// The path.
        path: String,
        /// The operating system's reason.
        message: String,
    },
    /// A gallery of more configurations than the limit.
    #[error("{count} configurations are more than the gallery's limit of {limit}; {hint}")]
    TooMany {
        /// Configurations asked for.
        count: String,
        /// The limit.
        limit: usize,
        /// What to do about it (a filter to add, a limit to raise).
        hint: String,
    },
}

impl DrawError {
    /// An I/O error on `path`.
    pub fn io(path: &std::path::Path, e: &std::io::Error) -> Self {
        DrawError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        }
    }
}

impl From<modrob_kinematics::mesh::MeshError> for DrawError {
    fn from(e: modrob_kinematics::mesh::MeshError) -> Self {
        DrawError::Mesh {
            path: e.path,
            problem: e.problem,
        }
    }
}
