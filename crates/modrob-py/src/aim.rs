//! Assembly incidence matrices (thesis 4.2): the AIM/eAIM (Defs. 4.4, 4.5), its text
//! form, the hashed AIM (Def. 4.15), canonical forms and equivalence (Defs. 4.10,
//! 4.12); and RobotEnumerate's configurations as a lazy iterator (4.3).

use crate::catalog::Catalog;
use crate::errors;
use modrob_aim::enumerate::{Enumeration, Topology};
use modrob_aim::hashed::{HashedAim, TypeNumbering};
use modrob_aim::rules::builtin_rules;
use pyo3::exceptions::PyStopIteration;
use pyo3::prelude::*;
use pyo3::types::PyType;
use std::sync::mpsc::{sync_channel, Receiver};
use std::sync::{Arc, Mutex};

/// An assembly incidence matrix (Defs. 4.4, 4.5): links (rows) × joints (columns),
/// entry = the 1-based port of the link a joint is attached to (0: not attached),
/// a last row of joint types and a last column of link types, as the thesis prints
/// it. Immutable and hashable; `==` compares the matrices as written (for
/// equivalence up to relabelling and link symmetry use `equivalent`).
#[pyclass(module = "modrob", frozen, eq, hash)]
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct Aim {
    pub(crate) inner: modrob_aim::Aim,
}

#[pymethods]
impl Aim {
    /// Reads an AIM in the thesis' text form (rows of ports and a link type, a last
    /// row of joint types; `p/s` for port `p` in keyed orientation `s`). Errors name
    /// the row and column.
    #[staticmethod]
    fn parse(text: &str) -> PyResult<Self> {
        let inner = modrob_aim::Aim::parse(text).map_err(errors::aim)?;
        Ok(Aim { inner })
    }

    /// Reads an AIM file in the text form; errors name the file, row and column.
    #[classmethod]
    fn from_file(_cls: &Bound<'_, PyType>, path: std::path::PathBuf) -> PyResult<Self> {
        let name = path.display().to_string();
        let text = modrob_aim::catalog::read_capped(&path)
            .map_err(|e| errors::aim(format!("{name}: {e}")))?;
        let inner =
            modrob_aim::Aim::parse(&text).map_err(|e| errors::aim(format!("{name}: {e}")))?;
        Ok(Aim { inner })
    }

    /// The link types, row by row (the base first for a fixed-base robot).
    #[getter]
    fn links(&self) -> Vec<String> {
        self.inner
            .link_types()
            .iter()
            .map(|t| t.to_string())
            .collect()
    }

    /// The joint types, column by column.
    #[getter]
    fn joints(&self) -> Vec<String> {
        self.inner
            .joint_types()
            .iter()
            .map(|t| t.to_string())
            .collect()
    }

    /// The port matrix: `matrix[i][j]` the 1-based port of link `i + 1` joint `j + 1`
    /// is attached to, 0 where it is not (as `modrob aim show --json` prints it).
    #[getter]
    fn matrix(&self) -> Vec<Vec<usize>> {
        self.inner.matrix()
    }

    /// The EV-list (Def. 5.7): per link, the 1-based `(link, joint)` positions of its
    /// non-zero entries.
    #[getter]
    fn ev_list(&self) -> Vec<Vec<(usize, usize)>> {
        self.inner
            .ev_list()
            .lists
            .iter()
            .map(|l| l.iter().map(|(i, j)| (i + 1, j + 1)).collect())
            .collect()
    }

    /// Checks the AIM against a catalog (types known, ports in range, a tree, one
    /// joint at a port); raises `AimError` naming the row and column.
    #[pyo3(signature = (catalog=None))]
    fn validate(&self, catalog: Option<&Bound<'_, Catalog>>) -> PyResult<()> {
        let catalog = Catalog::types(catalog)?;
        self.inner.validate(&catalog).map_err(errors::aim)
    }

    /// The hashed AIM (Def. 4.15, eq. 4.9): `h = (p·N_e + j)·N_v + l` per entry, with
    /// link and joint types numbered in the order given (Type-0 first, eq. 4.13),
    /// the catalog's order by default.
    #[pyo3(signature = (link_types=None, joint_types=None, catalog=None))]
    fn hashed(
        &self,
        link_types: Option<Vec<String>>,
        joint_types: Option<Vec<String>>,
        catalog: Option<&Bound<'_, Catalog>>,
    ) -> PyResult<Vec<Vec<u64>>> {
        let catalog = Catalog::types(catalog)?;
        let default = TypeNumbering::from_catalog(&catalog);
        let names = |given: Option<Vec<String>>, d: &[modrob_aim::TypeName]| {
            given.unwrap_or_else(|| d.iter().map(|t| t.to_string()).collect())
        };
        let numbering = TypeNumbering::new(
            &names(link_types, default.link_types()),
            &names(joint_types, default.joint_types()),
        )
        .map_err(errors::aim)?;
        let h = HashedAim::from_aim(&self.inner, &numbering).map_err(errors::aim)?;
        Ok(h.matrix().to_vec())
    }

    /// The canonical form (Defs. 4.10, 4.12): equal for two AIMs iff they describe
    /// the same robot up to relabelling of links and joints and link symmetries.
    #[pyo3(signature = (catalog=None))]
    fn canonical(&self, py: Python<'_>, catalog: Option<&Bound<'_, Catalog>>) -> PyResult<Aim> {
        let catalog = Catalog::types(catalog)?;
        self.inner.validate(&catalog).map_err(errors::aim)?;
        let inner = py
            .detach(|| self.inner.canonical_form(&catalog))
            .map_err(errors::aim)?;
        Ok(Aim { inner })
    }

    /// Whether two AIMs are equivalent (Defs. 4.10, 4.12): the same assembly up to
    /// relabelling and link symmetry.
    #[pyo3(signature = (other, catalog=None))]
    fn equivalent(
        &self,
        py: Python<'_>,
        other: &Aim,
        catalog: Option<&Bound<'_, Catalog>>,
    ) -> PyResult<bool> {
        let catalog = Catalog::types(catalog)?;
        self.inner.validate(&catalog).map_err(errors::aim)?;
        other.inner.validate(&catalog).map_err(errors::aim)?;
        py.detach(|| self.inner.is_equivalent(&other.inner, &catalog))
            .map_err(errors::aim)
    }

    /// The thesis' text form (what `Aim.parse` reads back).
    fn __str__(&self) -> String {
        self.inner.to_text().trim_end().to_string()
    }

    fn __repr__(&self) -> String {
        format!("Aim.parse({:?})", self.inner.to_text().trim_end())
    }
}

/// How many AIMs the enumeration's thread may prepare ahead of the Python loop.
const AHEAD: usize = 256;

/// RobotEnumerate's configurations (4.3) as a lazy iterator of `Aim`: a thread
/// walks the enumeration and hands AIMs over as the loop asks for them (a bounded
/// queue of a few hundred); dropping the iterator stops the thread.
#[pyclass(module = "modrob")]
pub struct AimIterator {
    receiver: Mutex<Receiver<modrob_aim::Aim>>,
}

#[pymethods]
impl AimIterator {
    fn __iter__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    fn __next__(&self, py: Python<'_>) -> PyResult<Aim> {
        let receiver = &self.receiver;
        let next = py.detach(|| receiver.lock().map(|r| r.recv().ok()).map_err(|_| ()));
        match next.map_err(|_| errors::aim("the enumeration's iterator was poisoned"))? {
            Some(inner) => Ok(Aim { inner }),
            None => Err(PyStopIteration::new_err(())),
        }
    }
}

/// Every distinct tree-structured configuration of an inventory (RobotEnumerate,
/// thesis 4.3) as a lazy iterator of `Aim`, in the order `modrob enumerate --list`
/// prints them. The arguments are those of `count`; the enumeration is prepared
/// (Steps 1–5a, with the GIL released) before the first AIM is asked for, so bad
/// arguments raise here.
#[pyfunction]
#[pyo3(signature = (*, links, joints, base=None, base_port=None, topology="all", rules=Vec::new(), keyed_p=false, catalog=None))]
#[allow(clippy::too_many_arguments)]
pub fn enumerate(
    py: Python<'_>,
    links: Vec<String>,
    joints: Vec<String>,
    base: Option<String>,
    base_port: Option<usize>,
    topology: &str,
    rules: Vec<String>,
    keyed_p: bool,
    catalog: Option<&Bound<'_, Catalog>>,
) -> PyResult<AimIterator> {
    let inventory = crate::enumerate::inventory(links, joints, base, base_port)?;
    let topology = Topology::parse(topology).map_err(errors::aim)?;
    let rules = builtin_rules(&rules).map_err(errors::aim)?;
    let catalog: Arc<modrob_aim::Catalog> = Catalog::types(catalog)?;
    let (ready_tx, ready_rx) = sync_channel::<Result<(), String>>(1);
    let (tx, rx) = sync_channel(AHEAD);
    std::thread::Builder::new()
        .name("modrob-enumerate".into())
        .spawn(move || {
            let e = match Enumeration::new(&catalog, &inventory, &topology, &rules, keyed_p) {
                Ok(e) => e,
                Err(err) => {
                    let _ = ready_tx.send(Err(err.to_string()));
                    return;
                }
            };
            if ready_tx.send(Ok(())).is_err() {
                return;
            }
            for aim in e.aims() {
                if tx.send(aim).is_err() {
                    return; // the iterator was dropped
                }
            }
        })
        .map_err(|e| errors::aim(format!("cannot start the enumeration's thread: {e}")))?;
    py.detach(move || ready_rx.recv())
        .map_err(|_| errors::aim("the enumeration's thread ended before it was prepared"))?
        .map_err(errors::aim)?;
    Ok(AimIterator {
        receiver: Mutex::new(rx),
    })
}
