//! The robot as a mechanism (thesis Ch. 5): a `Model` of an AIM with forward
//! kinematics (5.1.3), the spatial, body and end-link Jacobians (5.26, 5.62, 5.69–5.71),
//! the NIK (5.3) and the URDF; and the kinematics of CoBRA/Timor assemblies of real
//! modules. Postures, poses and Jacobians are numpy arrays.

use crate::aim::Aim;
use crate::catalog::Catalog;
use crate::convert::{matrix_array, pose_array, pose_from, poses_array};
use crate::errors;
use modrob_kinematics::batch::{forward_kinematics_many, BatchData, Links};
use modrob_kinematics::{
    body_jacobian, end_link_jacobian_6, end_link_kinematics, forward_kinematics, solve_ik,
    spatial_jacobian, Data, IkOptions, IkTarget, KinematicsError,
};
use numpy::{
    AllowTypeChange, PyArray2, PyArray3, PyArray4, PyArrayDescrMethods, PyArrayLike1, PyArrayLike2,
    PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::types::{PyAny, PyTuple};
use std::sync::{Arc, Mutex};

/// The writable view of `fk_many`'s answer.
enum Written<'py> {
    Three(numpy::PyReadwriteArray3<'py, f64>),
    Four(numpy::PyReadwriteArray4<'py, f64>),
}

impl Written<'_> {
    fn slice(&mut self) -> PyResult<&mut [f64]> {
        match self {
            Written::Three(a) => a.as_slice_mut(),
            Written::Four(a) => a.as_slice_mut(),
        }
        .map_err(|e| errors::kinematics(format!("fk_many: {e}")))
    }
}

/// Checks `fk_many`'s `out`: a numpy array of float64, C-contiguous and writeable,
/// of the answer's shape `want`; else a `KinematicsError` naming what was expected
/// and what was found.
fn check_out(py: Python<'_>, out: &Bound<'_, PyAny>, want: &[usize]) -> PyResult<()> {
    let tuple = |dims: &[usize]| {
        let dims: Vec<String> = dims.iter().map(|d| d.to_string()).collect();
        match dims.len() {
            1 => format!("({},)", dims[0]),
            _ => format!("({})", dims.join(", ")),
        }
    };
    let expected = format!(
        "a writeable, C-contiguous float64 array of shape {}",
        tuple(want)
    );
    let array = out.cast::<PyUntypedArray>().map_err(|_| {
        let found = out
            .get_type()
            .name()
            .map_or_else(|_| "?".to_string(), |n| n.to_string());
        errors::kinematics(format!("out: expected {expected}, found a {found}"))
    })?;
    let dtype = array.dtype();
    let problem = if !dtype.is_equiv_to(&numpy::dtype::<f64>(py)) {
        Some(format!("dtype {dtype}"))
    } else if array.shape() != want {
        Some(format!("shape {}", tuple(array.shape())))
    } else if !array.is_c_contiguous() {
        Some("an array that is not C-contiguous".to_string())
    } else {
        None
    };
    match problem {
        Some(found) => Err(errors::kinematics(format!(
            "out: expected {expected}, found {found}"
        ))),
        None => Ok(()),
    }
}

/// The error of `out` that `fk_many` cannot borrow for writing: read-only, or
/// sharing memory with `Q` (borrowed for reading).
fn out_borrow(e: numpy::BorrowError) -> PyErr {
    errors::kinematics(match e {
        numpy::BorrowError::NotWriteable => "out: the array is not writeable".to_string(),
        e => format!("out: shares memory with Q ({e})"),
    })
}

/// A posture: any sequence of numbers (a numpy array of float64 is read in place).
type Posture<'py> = PyArrayLike1<'py, f64, AllowTypeChange>;

/// The result of an inverse kinematics solve (`Model.ik`, `AssemblyModel.ik`), as
/// `modrob ik --json` prints it.
#[pyclass(module = "modrob", frozen, get_all)]
pub struct IkResult {
    /// The joint values found (AIM column order; an assembly's `moduleOrder`).
    pub angles: Py<PyAny>,
    /// Whether the residual fell below the tolerance.
    pub converged: bool,
    /// The residual norm at `angles`.
    pub residual: f64,
    /// Newton–Raphson iterations over all starts.
    pub iterations: usize,
    /// Starts used (1: the first start sufficed).
    pub starts: usize,
}

#[pymethods]
impl IkResult {
    fn __repr__(&self) -> String {
        format!(
            "IkResult(converged={}, residual={:.3e}, iterations={}, starts={})",
            if self.converged { "True" } else { "False" },
            self.residual,
            self.iterations,
            self.starts
        )
    }
}

/// The kinematic model of an AIM (thesis 5.1.3): joint twists and initial dyad
/// transforms precomputed from the catalog's port geometry (Tables 5.1–5.6), the base
/// link's frame the world frame. Links are numbered from 1 as in the thesis.
#[pyclass(module = "modrob", frozen)]
pub struct Model {
    model: Arc<modrob_kinematics::Model>,
    catalog: Arc<modrob_aim::Catalog>,
    data: Mutex<Data>,
}

impl Model {
    /// 0-based link `link` (1-based), default the last end link.
    fn end(&self, link: Option<usize>) -> PyResult<usize> {
        match link {
            Some(0) => Err(errors::kinematics("links are numbered from 1")),
            Some(l) => {
                self.model.check_link(l - 1).map_err(errors::kinematics)?;
                Ok(l - 1)
            }
            None => self
                .model
                .end_links()
                .last()
                .copied()
                .ok_or_else(|| errors::kinematics("the robot has no link besides the base")),
        }
    }

    fn lock(&self) -> PyResult<std::sync::MutexGuard<'_, Data>> {
        self.data
            .lock()
            .map_err(|_| errors::kinematics("the model's workspace was poisoned by a panic"))
    }
}

#[pymethods]
impl Model {
    /// The model of `aim` (an `Aim` or its text form) on `catalog` (the thesis' by
    /// default), rooted at link `base` (1-based).
    #[new]
    #[pyo3(signature = (aim, catalog=None, base=1))]
    fn new(
        aim: &Bound<'_, PyAny>,
        catalog: Option<&Bound<'_, Catalog>>,
        base: usize,
    ) -> PyResult<Self> {
        let aim: modrob_aim::Aim = match aim.cast::<Aim>() {
            Ok(a) => a.get().inner.clone(),
            Err(_) => {
                let text: String = aim.extract().map_err(|_| {
                    pyo3::exceptions::PyTypeError::new_err("aim: an Aim or its text form")
                })?;
                modrob_aim::Aim::parse(&text).map_err(errors::aim)?
            }
        };
        let catalog = Catalog::types(catalog)?;
        let base = base
            .checked_sub(1)
            .ok_or_else(|| errors::kinematics("base counts links from 1"))?;
        let model =
            modrob_kinematics::Model::new(&aim, &catalog, base).map_err(errors::kinematics)?;
        let data = Data::new(&model);
        Ok(Model {
            model: Arc::new(model),
            catalog,
            data: Mutex::new(data),
        })
    }

    /// Joint variables (a C joint has two).
    #[getter]
    fn dof(&self) -> usize {
        self.model.dof()
    }

    /// Links, the base included.
    #[getter]
    fn link_count(&self) -> usize {
        self.model.link_count()
    }

    /// The link types, link by link.
    #[getter]
    fn link_types(&self) -> Vec<String> {
        self.model
            .link_types()
            .iter()
            .map(|t| t.to_string())
            .collect()
    }

    /// The end links (1-based): links with no successor.
    #[getter]
    fn end_links(&self) -> Vec<usize> {
        self.model.end_links().iter().map(|l| l + 1).collect()
    }

    /// Each joint variable's range `(low, high)` (infinite where unlimited).
    #[getter]
    fn variable_ranges(&self) -> Vec<(f64, f64)> {
        self.model.variable_ranges()
    }

    /// Forward kinematics (TreeRobotKinematics, 5.1.3): every link's pose in the base
    /// frame as an `(links, 4, 4)` array (`[i]` is link `i + 1`), or link `link`'s
    /// (1-based) as a `(4, 4)` array, computed along its path alone (one product per
    /// joint, as the IK does; the whole tree's to rounding). `q` in AIM column order.
    #[pyo3(signature = (q, link=None))]
    fn fk<'py>(
        &self,
        py: Python<'py>,
        q: Posture<'py>,
        link: Option<usize>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let q = q
            .as_slice()
            .map_err(|e| errors::kinematics(format!("q: {e}")))?;
        let mut data = self.lock()?;
        match link {
            None => {
                forward_kinematics(&self.model, &mut data, q).map_err(errors::kinematics)?;
                Ok(poses_array(py, &data.poses).into_any())
            }
            Some(_) => {
                let l = self.end(link)?;
                end_link_kinematics(&self.model, &mut data, q, l).map_err(errors::kinematics)?;
                Ok(pose_array(py, &data.poses[l]).into_any())
            }
        }
    }

    /// Forward kinematics of every row of the `(N, dof)` array `Q`, without a Python
    /// loop and with the GIL released, on all cores: `(N, links, 4, 4)`, or with
    /// `link` `(N, 4, 4)`. The same numbers as `fk` row by row, to the bit. With
    /// `out` (numpy's convention), the poses are written into that array, which must
    /// be a writeable, C-contiguous float64 array of the answer's shape, and `out`
    /// is returned: a buffer reused from call to call spares the allocation and
    /// the page faults of a fresh answer.
    #[pyo3(signature = (q, link=None, out=None))]
    fn fk_many<'py>(
        &self,
        py: Python<'py>,
        q: PyArrayLike2<'py, f64, AllowTypeChange>,
        link: Option<usize>,
        out: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let shape = q.shape();
        let (rows, cols) = (shape[0], shape[1]);
        if cols != self.model.dof() {
            return Err(errors::kinematics(format!(
                "Q has {cols} columns, the robot {} joint variables",
                self.model.dof()
            )));
        }
        // A C-contiguous float64 Q is read in place; any other is copied once.
        let copy;
        let flat: &[f64] = match q.as_slice() {
            Ok(s) if q.is_c_contiguous() => s,
            _ => {
                copy = q.as_array().as_standard_layout().into_owned();
                copy.as_slice().expect("standard layout is contiguous")
            }
        };
        let only = match link {
            None => None,
            Some(_) => Some(self.end(link)?),
        };
        let per = only.map_or(self.model.link_count(), |_| 1);
        let model = &*self.model;
        let shape = match only {
            Some(_) => vec![rows, 4, 4],
            None => vec![rows, per, 4, 4],
        };
        let out = match out {
            Some(buffer) => {
                check_out(py, &buffer, &shape)?;
                buffer
            }
            // numpy.empty, not zeros: every entry is written below, and zeros' calloc
            // clears reused heap memory first (a serial pass over the whole answer).
            None => py
                .import(intern!(py, "numpy"))?
                .getattr(intern!(py, "empty"))?
                .call1((PyTuple::new(py, &shape)?,))?,
        };
        // the answer is written straight into the numpy array, with the GIL released
        let mut rw = match only {
            Some(_) => Written::Three(
                out.cast::<PyArray3<f64>>()
                    .expect("3-D")
                    .try_readwrite()
                    .map_err(out_borrow)?,
            ),
            None => Written::Four(
                out.cast::<PyArray4<f64>>()
                    .expect("4-D")
                    .try_readwrite()
                    .map_err(out_borrow)?,
            ),
        };
        let slice = rw.slice()?;
        let links = only.map_or(Links::All, Links::One);
        py.detach(|| {
            use rayon::prelude::*;
            // Rows a task: enough to amortise a task and its workspace, few enough to
            // share out over the cores.
            let chunk = 1024;
            slice
                .par_chunks_mut(chunk * per * 16)
                .enumerate()
                .try_for_each_init(
                    || BatchData::new(model),
                    |data, (k, out)| {
                        let first = k * chunk;
                        let q = &flat[first * cols..(first + out.len() / (per * 16)) * cols];
                        forward_kinematics_many(model, data, q, links, out).map_err(|e| match e {
                            KinematicsError::Row { row, error } => KinematicsError::Row {
                                row: first + row,
                                error,
                            },
                            e => e,
                        })
                    },
                )
        })
        .map_err(errors::kinematics)?;
        drop(rw);
        Ok(out)
    }

    /// The Jacobian of link `link` (1-based; default the last end link) at `q`:
    /// `kind="spatial"` (5.26; 6 × dof, rows `(v, w)` as in 5.7), `"body"` (5.62),
    /// `"end"` (the end-link Jacobian J^e, 5.71; 3 × dof) or `"end6"` (J^E, 5.69).
    #[pyo3(signature = (q, kind="spatial", link=None))]
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        q: Posture<'py>,
        kind: &str,
        link: Option<usize>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = q
            .as_slice()
            .map_err(|e| errors::kinematics(format!("q: {e}")))?;
        let end = self.end(link)?;
        let mut data = self.lock()?;
        let (m, rows) = match kind {
            "spatial" => (spatial_jacobian(&self.model, &mut data, q, end), 6),
            "body" => (body_jacobian(&self.model, &mut data, q, end), 6),
            "end" => (end_link_jacobian_6(&self.model, &mut data, q, end), 3),
            "end6" => (end_link_jacobian_6(&self.model, &mut data, q, end), 6),
            other => {
                return Err(errors::kinematics(format!(
                    "unknown Jacobian kind `{other}`; the kinds are spatial, body, end and end6"
                )))
            }
        };
        let m = m.map_err(errors::kinematics)?;
        Ok(matrix_array(py, rows, self.model.dof(), |i, j| m[(i, j)]))
    }

    /// The NIK of 5.3 (Newton–Raphson with the singularity-robust inverse 5.60 and
    /// seeded restarts) for link `link` (1-based; default the last end link):
    /// `target` a position `(3,)` of the link's origin in the base frame, or a
    /// `(4, 4)` pose of its frame; `q0` the first start (default the zero posture).
    /// Returns an `IkResult`; check `converged`.
    #[pyo3(signature = (target, seed=0, link=None, q0=None))]
    fn ik<'py>(
        &self,
        py: Python<'py>,
        target: &Bound<'py, PyAny>,
        seed: u64,
        link: Option<usize>,
        q0: Option<Posture<'py>>,
    ) -> PyResult<IkResult> {
        let end = self.end(link)?;
        let target = ik_target(target)?;
        let q0 = match &q0 {
            Some(q) => Some(
                q.as_slice()
                    .map_err(|e| errors::kinematics(format!("q0: {e}")))?
                    .to_vec(),
            ),
            None => None,
        };
        let opts = IkOptions {
            seed,
            ..IkOptions::default()
        };
        let model = &*self.model;
        let s = py
            .detach(|| {
                let mut data = Data::new(model);
                solve_ik(model, &mut data, end, &target, q0.as_deref(), &opts)
            })
            .map_err(errors::kinematics)?;
        Ok(IkResult {
            angles: numpy::PyArray1::from_slice(py, &s.angles)
                .into_any()
                .unbind(),
            converged: s.converged,
            residual: s.residual,
            iterations: s.iterations,
            starts: s.starts,
        })
    }

    /// The URDF of the robot (links as boxes, joints with axes and limits), as
    /// `modrob urdf` writes it.
    #[pyo3(signature = (name="robot"))]
    fn to_urdf(&self, name: &str) -> PyResult<String> {
        modrob_kinematics::to_urdf(&self.model, &self.catalog, name).map_err(errors::kinematics)
    }

    /// The MuJoCo MJCF of the robot, as `modrob mjcf` writes it.
    #[pyo3(signature = (name="robot"))]
    fn to_mjcf(&self, name: &str) -> String {
        modrob_kinematics::to_mjcf(&self.model, &self.catalog, name)
    }

    fn __repr__(&self) -> String {
        format!(
            "Model(links={}, dof={})",
            self.model.link_count(),
            self.model.dof()
        )
    }
}

/// A position `(3,)` or a pose `(4, 4)`.
fn ik_target(target: &Bound<'_, PyAny>) -> PyResult<IkTarget> {
    if let Ok(p) = target.extract::<[f64; 3]>() {
        if p.iter().any(|x| !x.is_finite()) {
            return Err(errors::kinematics("target: a non-finite coordinate"));
        }
        return Ok(IkTarget::Position(nalgebra::Vector3::new(p[0], p[1], p[2])));
    }
    let rows: Vec<Vec<f64>> = match target.extract::<Vec<Vec<f64>>>() {
        Ok(r) => r,
        Err(_) => {
            let a: PyArrayLike2<'_, f64, AllowTypeChange> = target.extract().map_err(|_| {
                errors::kinematics("target: a position (3 numbers) or a 4 × 4 pose")
            })?;
            a.as_array().outer_iter().map(|r| r.to_vec()).collect()
        }
    };
    pose_from(&rows, "target")
        .map(IkTarget::Pose)
        .map_err(errors::kinematics)
}

/// A CoBRA/Timor assembly (the JSON Timor writes: `moduleSet`, `moduleOrder`,
/// `moduleConnection`, `baseConnection`, `basePose`) read against a module database.
#[pyclass(module = "modrob", frozen)]
pub struct Assembly {
    db: Arc<modrob_aim::ModuleDb>,
    inner: Arc<modrob_aim::cobra::Assembly>,
    name: String,
}

#[pymethods]
impl Assembly {
    /// Reads an assembly file against `catalog`, a module database
    /// (`Catalog.from_file("modules.json")`); errors name the file and JSON path.
    #[staticmethod]
    fn from_file(py: Python<'_>, path: std::path::PathBuf, catalog: &Catalog) -> PyResult<Self> {
        let (db, _) = catalog.modules()?;
        let name = path.display().to_string();
        let inner = py
            .detach(|| {
                let text =
                    modrob_aim::catalog::read_capped(&path).map_err(|e| format!("{name}: {e}"))?;
                modrob_aim::cobra::Assembly::from_json_str(&text, &name, &db)
                    .map_err(|e| e.to_string())
            })
            .map_err(errors::aim)?;
        let stem = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("robot")
            .to_string();
        Ok(Assembly {
            db,
            inner: Arc::new(inner),
            name: stem,
        })
    }

    /// The module IDs in `moduleOrder`.
    #[getter]
    fn modules(&self) -> Vec<String> {
        self.inner.modules.clone()
    }

    /// The assembly as CoBRA assembly JSON text.
    fn to_json(&self) -> String {
        self.inner.to_json().to_string()
    }

    /// The AIM of the assembly's bodies (issue #20's conversion).
    fn to_aim(&self) -> PyResult<Aim> {
        let inner = self.inner.to_aim(&self.db).map_err(errors::aim)?;
        Ok(Aim { inner })
    }

    /// The kinematic model of the assembly (bodies, joints and connectors from the
    /// base connector; world frame = the one `basePose` is given in).
    fn model(&self) -> PyResult<AssemblyModel> {
        let m = modrob_kinematics::assembly::AssemblyModel::new(&self.db, &self.inner)
            .map_err(errors::kinematics)?;
        Ok(AssemblyModel {
            db: self.db.clone(),
            assembly: self.inner.clone(),
            model: Arc::new(m),
            name: self.name.clone(),
        })
    }

    fn __repr__(&self) -> String {
        format!("Assembly({:?})", self.inner.modules)
    }
}

/// The kinematics of an assembly of real modules: joint values in `moduleOrder`,
/// then each module's joints in file order.
#[pyclass(module = "modrob", frozen)]
pub struct AssemblyModel {
    db: Arc<modrob_aim::ModuleDb>,
    assembly: Arc<modrob_aim::cobra::Assembly>,
    model: Arc<modrob_kinematics::assembly::AssemblyModel>,
    name: String,
}

impl AssemblyModel {
    /// `q`, or zeros when empty (as `modrob fk` without `--angles`).
    fn posture(&self, q: Option<Posture<'_>>) -> PyResult<Vec<f64>> {
        match q {
            None => Ok(vec![0.0; self.model.dof()]),
            Some(q) => Ok(q
                .as_slice()
                .map_err(|e| errors::kinematics(format!("q: {e}")))?
                .to_vec()),
        }
    }

    /// `(node, module instance, body index)` of every body, in the model's order.
    fn bodies(&self) -> Vec<(usize, usize, usize)> {
        use modrob_kinematics::assembly::NodeKind;
        self.model
            .nodes
            .iter()
            .enumerate()
            .filter_map(|(i, n)| match n.kind {
                NodeKind::Body { module, body } => Some((i, module, body)),
                _ => None,
            })
            .collect()
    }
}

#[pymethods]
impl AssemblyModel {
    /// Joint variables.
    #[getter]
    fn dof(&self) -> usize {
        self.model.dof()
    }

    /// Every body as `(module instance, body ID)`, in the order `fk` returns their
    /// poses (as `modrob fk --assembly --json` lists them).
    #[getter]
    fn body_names(&self) -> Vec<(usize, String)> {
        self.bodies()
            .into_iter()
            .map(|(_, m, b)| {
                let module = &self.db.modules[self.model.module_of(m)];
                (m, module.bodies[b].id.clone())
            })
            .collect()
    }

    /// Every body's pose in the world frame, `(bodies, 4, 4)` (see `body_names`).
    #[pyo3(signature = (q=None))]
    fn fk<'py>(&self, py: Python<'py>, q: Option<Posture<'py>>) -> PyResult<Bound<'py, PyAny>> {
        let q = self.posture(q)?;
        let poses = self.model.forward(&q).map_err(errors::kinematics)?;
        let bodies: Vec<_> = self
            .bodies()
            .into_iter()
            .map(|(i, _, _)| poses[i])
            .collect();
        Ok(poses_array(py, &bodies).into_any())
    }

    /// The TCP's pose (the last module's free connector) in the world frame, `(4, 4)`.
    #[pyo3(signature = (q=None))]
    fn tcp<'py>(
        &self,
        py: Python<'py>,
        q: Option<Posture<'py>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.posture(q)?;
        let poses = self.model.forward(&q).map_err(errors::kinematics)?;
        Ok(pose_array(py, &poses[self.model.tcp]))
    }

    /// The spatial Jacobian of the TCP (rows `(v, w)`, 5.7), 6 × dof.
    #[pyo3(signature = (q=None))]
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        q: Option<Posture<'py>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.posture(q)?;
        let j = self
            .model
            .spatial_jacobian(&q)
            .map_err(errors::kinematics)?;
        Ok(matrix_array(py, 6, self.model.dof(), |r, c| j[(r, c)]))
    }

    /// Joint values within the limits that put the TCP's origin at `target` (3,)
    /// (world frame), as `modrob ik --assembly`: the NIK of 5.3 (the Newton scheme of
    /// `Model.ik`) with every trial step projected into the joint limits, from the
    /// zero posture, then seeded random restarts within the limits.
    #[pyo3(signature = (target, seed=0))]
    fn ik(&self, py: Python<'_>, target: [f64; 3], seed: u64) -> PyResult<IkResult> {
        let target = modrob_kinematics::IkTarget::Position(nalgebra::Vector3::new(
            target[0], target[1], target[2],
        ));
        let options = modrob_kinematics::IkOptions {
            seed,
            ..modrob_kinematics::IkOptions::default()
        };
        let model = &*self.model;
        let s = py
            .detach(|| {
                let mut data = modrob_kinematics::Data::new(model);
                model.solve_ik(&mut data, &target, None, &options)
            })
            .map_err(errors::kinematics)?;
        Ok(IkResult {
            angles: numpy::PyArray1::from_slice(py, &s.angles)
                .into_any()
                .unbind(),
            converged: s.converged,
            residual: s.residual,
            iterations: s.iterations,
            starts: s.starts,
        })
    }

    /// The assembly's URDF with masses, inertias, geometry (meshes by relative path)
    /// and joint limits, as `modrob urdf --assembly` writes it.
    #[pyo3(signature = (name=None))]
    fn to_urdf(&self, name: Option<&str>) -> PyResult<String> {
        modrob_kinematics::assembly::to_urdf(
            &self.db,
            &self.assembly,
            &self.model,
            name.unwrap_or(&self.name),
        )
        .map_err(errors::kinematics)
    }
}
