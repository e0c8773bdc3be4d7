//! Module catalogs (thesis 2.3, 3.2): the thesis' prisms and cubes, TOML catalogs
//! and CoBRA/Timor module databases; rotation groups (3.2) and joint assembly
//! patterns (4.1).

use crate::convert::big_int;
use crate::errors;
use modrob_aim::patterns::{CountMethod, Labelling, PatternRequest, MAX_LISTED_PATTERNS};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::sync::Arc;

/// What a `Catalog` holds: a catalog of link and joint types, or a module database.
#[derive(Clone)]
pub(crate) enum Source {
    /// The thesis' or a TOML catalog.
    Types(Arc<modrob_aim::Catalog>),
    /// A CoBRA/Timor module database.
    Modules(Arc<modrob_aim::ModuleDb>, String),
}

/// A module catalog: link types (ports, symmetry) and joint types (thesis 2.3), or a
/// CoBRA/Timor module database (real modules with bodies, joints and connectors).
#[pyclass(module = "modrob", frozen)]
pub struct Catalog {
    pub(crate) source: Source,
}

impl Catalog {
    /// The link and joint types of the catalog given, or the thesis' (the CLI's
    /// default when `--catalog` is omitted); a module database is refused with the
    /// CLI's message.
    pub(crate) fn types(c: Option<&Bound<'_, Catalog>>) -> PyResult<Arc<modrob_aim::Catalog>> {
        match c.map(|c| &c.get().source) {
            None => Ok(Arc::new(modrob_aim::Catalog::thesis())),
            Some(Source::Types(t)) => Ok(t.clone()),
            Some(Source::Modules(_, file)) => Err(errors::aim(format!(
                "{file}: a module database (JSON); this call takes a catalog of link and joint types (TOML or Catalog.thesis()); module databases are used through Assembly"
            ))),
        }
    }

    /// The module database, or the CLI's message for a TOML catalog.
    pub(crate) fn modules(&self) -> PyResult<(Arc<modrob_aim::ModuleDb>, String)> {
        match &self.source {
            Source::Modules(db, f) => Ok((db.clone(), f.clone())),
            Source::Types(_) => Err(errors::aim(
                "not a module database (give the JSON file of a CoBRA/Timor module set)",
            )),
        }
    }
}

#[pymethods]
impl Catalog {
    /// The thesis' modules (Ch. 2.3): the prism link L, the cube C, the fixed base FB
    /// and the joints R, P, H, C and Rl, built from the thesis' dimensions.
    #[staticmethod]
    fn thesis() -> Self {
        Catalog {
            source: Source::Types(Arc::new(modrob_aim::Catalog::thesis())),
        }
    }

    /// Reads a catalog file: a TOML catalog of link and joint types, or a CoBRA/Timor
    /// module database (JSON, meshes resolved relative to the file) — by its
    /// extension, else by its first character, as `--catalog` is read. Errors name
    /// the file and the line or JSON path; a module database's unknown fields are
    /// kept as `warnings` and issued as Python `UserWarning`s.
    #[staticmethod]
    fn from_file(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let name = path.display().to_string();
        py.detach(|| {
            let src =
                modrob_aim::catalog::read_capped(&path).map_err(|e| format!("{name}: {e}"))?;
            if modrob_aim::cobra::is_module_db(&path, &src) {
                let db =
                    modrob_aim::ModuleDb::from_json_str(&src, &name).map_err(|e| e.to_string())?;
                Ok::<_, String>(Source::Modules(Arc::new(db), name))
            } else {
                let c =
                    modrob_aim::Catalog::from_toml_str(&src, &name).map_err(|e| e.to_string())?;
                Ok(Source::Types(Arc::new(c)))
            }
        })
        .map(|source| Catalog { source })
        .map_err(errors::aim)
        .and_then(|c| {
            // unknown fields of a module database: Python warnings, as the CLI's
            // `warning:` lines
            for w in c.warnings() {
                PyErr::warn(
                    py,
                    &py.get_type::<pyo3::exceptions::PyUserWarning>(),
                    &std::ffi::CString::new(w).unwrap_or_default(),
                    1,
                )?;
            }
            Ok(c)
        })
    }

    /// A TOML catalog from its text; `name` names it in errors.
    #[staticmethod]
    #[pyo3(signature = (text, name="<string>"))]
    fn from_toml(text: &str, name: &str) -> PyResult<Self> {
        let c = modrob_aim::Catalog::from_toml_str(text, name).map_err(errors::aim)?;
        Ok(Catalog {
            source: Source::Types(Arc::new(c)),
        })
    }

    /// Whether this is a CoBRA/Timor module database.
    #[getter]
    fn is_module_db(&self) -> bool {
        matches!(self.source, Source::Modules(..))
    }

    /// The link types' names (a module database: its modules' IDs).
    #[getter]
    fn links(&self) -> Vec<String> {
        match &self.source {
            Source::Types(c) => c.links.iter().map(|l| l.name.to_string()).collect(),
            Source::Modules(db, _) => db.modules.iter().map(|m| m.id().to_string()).collect(),
        }
    }

    /// The joint types' names (empty for a module database, whose joints are inside
    /// its modules).
    #[getter]
    fn joints(&self) -> Vec<String> {
        match &self.source {
            Source::Types(c) => c.joints.iter().map(|j| j.name.to_string()).collect(),
            Source::Modules(..) => Vec::new(),
        }
    }

    /// The module database's warnings (unknown fields); empty for a TOML catalog.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        match &self.source {
            Source::Types(_) => Vec::new(),
            Source::Modules(db, _) => db.warnings.iter().map(|w| w.to_string()).collect(),
        }
    }

    /// The catalog as TOML (a module database: as CoBRA JSON).
    fn to_text(&self) -> String {
        match &self.source {
            Source::Types(c) => c.to_toml(),
            Source::Modules(db, _) => modrob_aim::cobra::to_json_text(&db.to_json()),
        }
    }

    /// The link type `name` (a module database: the module with that ID).
    fn link(&self, name: &str) -> PyResult<Link> {
        match &self.source {
            Source::Types(c) => {
                let l = c.link(name).map_err(errors::aim)?;
                Ok(Link {
                    name: l.name.to_string(),
                    ports: l.port_count(),
                    group: Ok(l.rotation_group().clone()),
                })
            }
            Source::Modules(db, file) => {
                let m = db
                    .module(name)
                    .ok_or_else(|| errors::aim(format!("{file}: no module with ID `{name}`")))?;
                Ok(Link {
                    name: m.id().to_string(),
                    ports: m.ports().len(),
                    group: m.rotation_group(),
                })
            }
        }
    }

    fn __repr__(&self) -> String {
        match &self.source {
            Source::Types(c) => format!(
                "Catalog(links={:?}, joints={:?})",
                self.links(),
                c.joints
                    .iter()
                    .map(|j| j.name.to_string())
                    .collect::<Vec<_>>()
            ),
            Source::Modules(db, file) => {
                format!(
                    "Catalog(module database {file:?}, {} modules)",
                    db.modules.len()
                )
            }
        }
    }
}

/// A link type of a catalog (or a module of a module database), with its rotation
/// group derived from its port geometry (3.2).
#[pyclass(module = "modrob", frozen)]
pub struct Link {
    /// The type's name (a module's ID).
    #[pyo3(get)]
    name: String,
    /// How many ports (connectors) it has.
    #[pyo3(get)]
    ports: usize,
    group: Result<modrob_aim::RotationGroup, String>,
}

#[pymethods]
impl Link {
    /// The rotation group (thesis 3.2): every proper rotation mapping the port set
    /// onto itself, as a permutation group on the ports.
    fn rotation_group(&self) -> PyResult<RotationGroup> {
        let g = self.group.clone().map_err(errors::aim)?;
        Ok(RotationGroup { inner: g })
    }

    fn __repr__(&self) -> String {
        format!("Link({:?}, ports={})", self.name, self.ports)
    }
}

/// A link's rotation group as a permutation group on its ports (3.2), as `modrob
/// group` prints it.
#[pyclass(module = "modrob", frozen)]
pub struct RotationGroup {
    inner: modrob_aim::RotationGroup,
}

#[pymethods]
impl RotationGroup {
    /// The group's order |S|.
    #[getter]
    fn order(&self) -> usize {
        self.inner.port_group().order()
    }

    /// The elements as 1-based port images (element `p` sends port `i` to
    /// `p[i − 1]`), sorted.
    #[getter]
    fn elements(&self) -> Vec<Vec<usize>> {
        let mut e: Vec<Vec<usize>> = self
            .inner
            .port_group()
            .elements()
            .iter()
            .map(|p| p.one_based())
            .collect();
        e.sort();
        e
    }

    /// The cycle index (Def. 3.11, eq. 3.9) as `(count, cycle_type)` terms: `count`
    /// elements with `cycle_type[k − 1]` cycles of length `k`; divide by `order`.
    #[getter]
    fn cycle_index(&self) -> Vec<(usize, Vec<usize>)> {
        self.inner
            .port_group()
            .cycle_index()
            .terms()
            .into_iter()
            .map(|t| (t.count, t.cycle_type))
            .collect()
    }

    /// The cycle index as text, e.g. `(x1^6 + 6 x1^2 x4 + …)/24`.
    fn __str__(&self) -> String {
        self.inner.port_group().cycle_index().to_string()
    }

    fn __len__(&self) -> usize {
        self.order()
    }

    fn __repr__(&self) -> String {
        format!("RotationGroup(order={})", self.order())
    }
}

/// The distinct joint assembly patterns of `joints` on link `link` (thesis 4.1), as
/// `modrob patterns --json` prints them: `{"link", "joints", "labelled", "distinct",
/// "placements", "method"}`, with `representatives` (1-based ports per joint) when
/// `list` — and `orientations` when keyed orientations are in use. Counted by Pólya
/// (Thm. 3.12), or by Burnside over the keyed orientations (4.1.3).
#[pyfunction]
#[pyo3(signature = (link="L", joints=vec!["R".to_string(), "H".to_string()], *, labelled=false, keyed_p=false, list=false, catalog=None))]
pub fn patterns<'py>(
    py: Python<'py>,
    link: &str,
    joints: Vec<String>,
    labelled: bool,
    keyed_p: bool,
    list: bool,
    catalog: Option<&Bound<'py, Catalog>>,
) -> PyResult<Bound<'py, PyDict>> {
    let catalog = Catalog::types(catalog)?;
    let link = catalog.link(link.trim()).map_err(errors::aim)?;
    let joints = joints
        .iter()
        .map(|j| catalog.joint(j.trim()))
        .collect::<Result<Vec<_>, _>>()
        .map_err(errors::aim)?;
    let labelling = if labelled {
        Labelling::Labelled
    } else {
        Labelling::Identical
    };
    let request = PatternRequest::with_keyed_prismatic(link, joints, labelling, keyed_p)
        .map_err(errors::aim)?;
    let (count, reps) = py
        .detach(|| {
            let count = request.count();
            if !list {
                return Ok((count, None));
            }
            if count.distinct > num_bigint::BigUint::from(MAX_LISTED_PATTERNS) {
                return Err(format!(
                    "{} distinct patterns exceed the listing limit of {MAX_LISTED_PATTERNS}; omit list=True for the count",
                    count.distinct
                ));
            }
            let reps = request.representatives().map_err(|e| e.to_string())?;
            Ok((count, Some(reps.collect::<Vec<_>>())))
        })
        .map_err(errors::aim)?;
    let out = PyDict::new(py);
    out.set_item("link", link.name.to_string())?;
    let names: Vec<String> = request
        .joints()
        .iter()
        .map(|j| j.name.to_string())
        .collect();
    out.set_item("joints", names)?;
    out.set_item("labelled", labelled)?;
    out.set_item("distinct", big_int(py, &count.distinct)?)?;
    out.set_item("placements", big_int(py, &count.placements)?)?;
    out.set_item(
        "method",
        match count.method {
            CountMethod::Polya => "polya",
            CountMethod::Burnside => "burnside (keyed orientations, 4.1.3)",
        },
    )?;
    if let Some(reps) = reps {
        let ports: Vec<Vec<usize>> = reps
            .iter()
            .map(|p| p.ports.iter().map(|x| x + 1).collect())
            .collect();
        out.set_item("representatives", ports)?;
        if request.uses_orientations() {
            let o: Vec<Vec<Option<usize>>> = reps
                .iter()
                .map(|p| p.orientations.iter().map(|o| o.map(|s| s + 1)).collect())
                .collect();
            out.set_item("orientations", o)?;
        }
    }
    Ok(out)
}
