//! Task-optimal configurations (thesis Ch. 6): `optimize` over a task file or a
//! dict of the same structure, through `modrob_task::spec::TaskFile`.

use crate::aim::Aim;
use crate::catalog::Catalog;
use crate::convert::{big_int, json_to_py};
use crate::errors;
use modrob_task::escalate::Tally;
use modrob_task::search::Quiet;
use modrob_task::space::Problem;
use modrob_task::spec::TaskFile;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use serde_json::json;

/// The answer of `optimize`: the best configuration found and the search's record,
/// with the fields `modrob optimize --json` prints (`to_dict()`).
#[pyclass(module = "modrob", frozen)]
pub struct OptimizeResult {
    json: serde_json::Value,
    best: Option<(modrob_aim::Aim, f64)>,
    space: num_bigint::BigUint,
}

#[pymethods]
impl OptimizeResult {
    /// The best configuration's AIM (the largest Ψ found; after DOF escalation, the
    /// last round's), or `None` when nothing was evaluated.
    #[getter]
    fn best(&self) -> Option<Aim> {
        self.best.as_ref().map(|(a, _)| Aim { inner: a.clone() })
    }

    /// Its ACEF Ψ = Φ·μ (Def. 6.5, eq. 6.5); 0 when no configuration reaches every
    /// task point.
    #[getter]
    fn fitness(&self) -> f64 {
        self.best.as_ref().map_or(0.0, |(_, f)| *f)
    }

    /// Distinct ACEF evaluations, escalation rounds included.
    #[getter]
    fn evaluations(&self) -> u64 {
        self.json["evaluations"].as_u64().unwrap_or(0)
    }

    /// The search's name (`exhaustive`, `ga`, `sa`, `nsga2`).
    #[getter]
    fn search(&self) -> String {
        self.json["search"].as_str().unwrap_or_default().to_string()
    }

    /// The number of distinct configurations of the structure (RobotEnumerate).
    #[getter]
    fn space<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        big_int(py, &self.space)
    }

    /// Evaluations that left a task point undecided (scored 0).
    #[getter]
    fn undecided_evaluations(&self) -> u64 {
        self.json["undecided_evaluations"].as_u64().unwrap_or(0)
    }

    /// Every field of `modrob optimize --json` (best, evaluations, search, task,
    /// criterion, space, seconds, final_best, history, front, escalation,
    /// workspace_check, base_port, undecided_evaluations) as a dict.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.json)
    }

    fn __repr__(&self) -> String {
        format!(
            "OptimizeResult(search={:?}, fitness={:.4}, evaluations={})",
            self.search(),
            self.fitness(),
            self.evaluations()
        )
    }
}

/// The task file of `task`: `None` (Example 6.6), a path, or a dict with the task
/// file's sections (`structure`, `task`, `workspace_check`, `search`).
fn task_file(py: Python<'_>, task: Option<&Bound<'_, PyAny>>) -> PyResult<(TaskFile, String)> {
    let Some(task) = task else {
        return Ok((TaskFile::example_6_6(), "Example 6.6 (Table 6.2)".into()));
    };
    if task.is_instance_of::<PyDict>() {
        let text: String = py
            .import("json")?
            .call_method1("dumps", (task,))?
            .extract()?;
        let value: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| errors::task(format!("task dict: {e}")))?;
        let toml = toml::to_string(&value)
            .map_err(|e| errors::task(format!("task dict: not a task file's structure: {e}")))?;
        let file = TaskFile::parse(&toml, "<task dict>").map_err(errors::task)?;
        return Ok((file, "<task dict>".into()));
    }
    let path: std::path::PathBuf = if task.is_instance_of::<PyString>() {
        task.extract::<String>()?.into()
    } else {
        task.extract().map_err(|_| {
            pyo3::exceptions::PyTypeError::new_err("task: a path, a dict or None (Example 6.6)")
        })?
    };
    let name = path.display().to_string();
    let file = TaskFile::from_file(&path).map_err(errors::task)?;
    Ok((file, name))
}

/// A task-optimal assembly configuration (thesis Ch. 6), as `modrob optimize`: the
/// task file's structure enumerated by RobotEnumerate, each configuration scored by
/// the ACEF Ψ = Φ·μ (Def. 6.5) with the NIK workspace check, searched by
/// `search` (`exhaustive`, `ga` — the thesis' GA of 6.5 —, `sa` or `nsga2`; the
/// file's when omitted) with `seed`, and DOF escalation (6.3.1) when the file's
/// `max_dof` allows. `task` is a task file's path, a dict of its sections, or
/// `None` for Example 6.6. Runs with the GIL released.
#[pyfunction]
#[pyo3(signature = (task=None, *, search=None, seed=None, catalog=None))]
pub fn optimize(
    py: Python<'_>,
    task: Option<&Bound<'_, PyAny>>,
    search: Option<String>,
    seed: Option<u64>,
    catalog: Option<&Bound<'_, Catalog>>,
) -> PyResult<OptimizeResult> {
    let catalog = Catalog::types(catalog)?;
    let (mut file, name) = task_file(py, task)?;
    file.with_search(search.as_deref(), seed)
        .map_err(errors::task)?;
    py.detach(|| {
        let start = std::time::Instant::now();
        let problem = Problem::new(file.acef(&catalog)?, &file.structure)?;
        let space = problem.size();
        let (outcome, escalation) =
            file.search_and_escalate(&catalog, &problem, &Quiet, |_| {})?;
        let undecided = problem.acef().undecided_evaluations();
        let seconds = start.elapsed().as_secs_f64();
        let Tally { best, evaluations } = Tally::of(&outcome, escalation.as_ref());
        let base_port = file
            .structure
            .inventory
            .mounting_port(&catalog)?
            .map_or(1, |p| p + 1);
        let check = &file.check;
        let json = json!({
            "best": best.as_ref().map(|b| json!({"aim": b.aim, "fitness": b.fitness})),
            "evaluations": evaluations,
            "search": outcome.search,
            "task": name,
            "criterion": file.criterion.name(),
            "space": u64::try_from(&space).map_or_else(|_| json!(space.to_string()), |v| json!(v)),
            "seconds": seconds,
            "final_best": outcome.final_best.as_ref().map(|b| json!({"aim": b.aim, "fitness": b.fitness})),
            "history": outcome.history,
            "front": outcome.front.iter().map(|(c, v)| json!({"configuration": c, "objectives": v})).collect::<Vec<_>>(),
            "escalation": escalation,
            "workspace_check": {"mode": check.mode.name(), "branch": check.branch.name()},
            "base_port": base_port,
            "undecided_evaluations": undecided,
        });
        let best = match best {
            Some(b) => Some((
                modrob_aim::Aim::parse(&b.aim)
                    .map_err(|e| modrob_task::error::TaskError::Structure(e.to_string()))?,
                b.fitness,
            )),
            None => None,
        };
        Ok::<_, modrob_task::error::TaskError>(OptimizeResult { json, best, space })
    })
    .map_err(errors::task)
}
