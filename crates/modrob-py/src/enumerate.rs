//! RobotEnumerate (thesis 4.3) from Python: `count`, `counts` and the lazy
//! `enumerate`.

use crate::catalog::Catalog;
use crate::convert::big_int;
use crate::errors;
use modrob_aim::enumerate::{count_configurations, Inventory, Topology};
use modrob_aim::rules::builtin_rules;
use modrob_aim::trees::Tree;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The inventory, topology and rules of the keyword arguments, checked as the CLI's
/// flags are.
pub(crate) fn inventory(
    links: Vec<String>,
    joints: Vec<String>,
    base: Option<String>,
    base_port: Option<usize>,
) -> PyResult<Inventory> {
    Ok(Inventory {
        links: links.iter().map(|s| s.trim().to_string()).collect(),
        joints: joints.iter().map(|s| s.trim().to_string()).collect(),
        base_port: match (base_port, &base) {
            (Some(0), _) => return Err(errors::aim("base_port counts ports from 1")),
            (Some(_), None) => return Err(errors::aim("base_port needs a base")),
            (p, _) => p.map(|p| p - 1),
        },
        base,
    })
}

/// The number of distinct tree-structured configurations of an inventory
/// (RobotEnumerate, thesis 4.3), as `modrob enumerate --count` prints it: serial
/// chains by the transfer matrix, stars by Pólya on the centre, other topologies by
/// Burnside over each specialised tree's automorphism group.
///
/// `links` excludes the base; `joints` has one fewer entry than the links with the
/// base; `base` names a fixed link type (trees rooted at it), `base_port` its port
/// (1-based) the first joint is mounted on; `topology` is `all`, `serial` or `star`;
/// `rules` are `different-ends` and `no-collinear` (Remark 2); `keyed_p` attaches P
/// joints in keyed orientations (Remark of 4.2).
#[pyfunction]
#[pyo3(signature = (*, links, joints, base=None, base_port=None, topology="all", rules=Vec::new(), keyed_p=false, catalog=None))]
#[allow(clippy::too_many_arguments)]
pub fn count<'py>(
    py: Python<'py>,
    links: Vec<String>,
    joints: Vec<String>,
    base: Option<String>,
    base_port: Option<usize>,
    topology: &str,
    rules: Vec<String>,
    keyed_p: bool,
    catalog: Option<&Bound<'_, Catalog>>,
) -> PyResult<Bound<'py, PyAny>> {
    let c = counted(
        py, links, joints, base, base_port, topology, rules, keyed_p, catalog,
    )?;
    big_int(py, &c.distinct)
}

/// As [`count`], with the detail `modrob enumerate --count --json` prints:
/// `{"distinct", "brute_force" (symmetry ignored, Remark 3), "by_topology": [{"topology",
/// "levels", "distinct"}]}`.
#[pyfunction]
#[pyo3(signature = (*, links, joints, base=None, base_port=None, topology="all", rules=Vec::new(), keyed_p=false, catalog=None))]
#[allow(clippy::too_many_arguments)]
pub fn counts<'py>(
    py: Python<'py>,
    links: Vec<String>,
    joints: Vec<String>,
    base: Option<String>,
    base_port: Option<usize>,
    topology: &str,
    rules: Vec<String>,
    keyed_p: bool,
    catalog: Option<&Bound<'_, Catalog>>,
) -> PyResult<Bound<'py, PyDict>> {
    let fixed = base.is_some();
    let c = counted(
        py, links, joints, base, base_port, topology, rules, keyed_p, catalog,
    )?;
    let out = PyDict::new(py);
    out.set_item("distinct", big_int(py, &c.distinct)?)?;
    out.set_item("brute_force", big_int(py, &c.brute_force)?)?;
    let by = c
        .by_tree
        .into_iter()
        .map(|(levels, n)| {
            let d = PyDict::new(py);
            d.set_item("topology", Tree::shape_name(&levels, fixed))?;
            d.set_item("levels", levels)?;
            d.set_item("distinct", big_int(py, &n)?)?;
            Ok(d)
        })
        .collect::<PyResult<Vec<_>>>()?;
    out.set_item("by_topology", by)?;
    Ok(out)
}

#[allow(clippy::too_many_arguments)]
fn counted(
    py: Python<'_>,
    links: Vec<String>,
    joints: Vec<String>,
    base: Option<String>,
    base_port: Option<usize>,
    topology: &str,
    rules: Vec<String>,
    keyed_p: bool,
    catalog: Option<&Bound<'_, Catalog>>,
) -> PyResult<modrob_aim::enumerate::ShapeCount> {
    let inventory = inventory(links, joints, base, base_port)?;
    let topology = Topology::parse(topology).map_err(errors::aim)?;
    let rules = builtin_rules(&rules).map_err(errors::aim)?;
    let catalog = Catalog::types(catalog)?;
    py.detach(|| count_configurations(&catalog, &inventory, &topology, &rules, keyed_p, &|_, _| {}))
        .map_err(errors::aim)
}
