//! Module catalogs (thesis 2.3, 3.2): the thesis' prisms and cubes, TOML catalogs
//! and CoBRA/Timor module databases.

use pyo3::prelude::*;
use std::sync::Arc;

/// A module catalog: link types (ports, symmetry) and joint types (thesis 2.3).
#[pyclass(module = "modrob", frozen)]
pub struct Catalog {
    pub(crate) inner: Arc<modrob_aim::Catalog>,
}

impl Catalog {
    /// The catalog given, or the thesis' (the CLI's default when `--catalog` is omitted).
    pub(crate) fn shared(c: Option<PyRef<'_, Catalog>>) -> Arc<modrob_aim::Catalog> {
        match c {
            Some(c) => c.inner.clone(),
            None => Arc::new(modrob_aim::Catalog::thesis()),
        }
    }
}

#[pymethods]
impl Catalog {
    /// The thesis' modules (Ch. 2.3): the prism link L, the cube C, the fixed base FB,
    /// joints R, P, H, C and the limited revolute Rl.
    #[staticmethod]
    fn thesis() -> Self {
        Catalog {
            inner: Arc::new(modrob_aim::Catalog::thesis()),
        }
    }
}
