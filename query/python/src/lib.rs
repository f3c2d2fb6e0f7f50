//! `import regrasp`: the planner for Python (PyO3).
//!
//! ```python
//! import regrasp
//! planner = regrasp.Planner("data/regrasp.sqlite", "assets/cells/default.toml")
//! plan = planner.plan("el", "plane+gripper", 24, start=(2, 0.5, 0.0, 0.0), goal=(3, 0.5, 0.0, 1.57))
//! for step in plan.steps:
//!     print(step.action, step.support, step.joints)
//! ```
//!
//! Behaviour: a `Planner` wraps `regrasp_query::planner::Planner` behind a mutex; every planning
//! call releases the GIL while it plans, so Python threads sharing one planner run their queries
//! one after the other without blocking the interpreter, and threads with a planner each run in
//! parallel. Bad input and unreadable files raise `regrasp.RegraspError` carrying the Rust message;
//! a task without a plan is a `Plan` with `found` False and a `reason`. Poses are numpy arrays
//! (4x4, row-major `world_T_...`), joints numpy arrays of six angles (rad).

use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use regrasp_query::export;
use regrasp_query::ids::{GraspSet, PlacementId};
use regrasp_query::plan;
use regrasp_query::planner::tasks::random_tasks;
use regrasp_query::planner::{PlanRequest, QueryError, TablePose};
use regrasp_query::support::SupportSet;
use regrasp_query::task::Task;
use std::path::PathBuf;
use std::sync::{Mutex, MutexGuard};

create_exception!(
    regrasp,
    RegraspError,
    PyException,
    "Bad input, an unreadable or mismatched database or cell: the planner's error message."
);

fn error(e: impl std::fmt::Display) -> PyErr {
    RegraspError::new_err(e.to_string())
}

fn supports(text: &str) -> PyResult<SupportSet> {
    SupportSet::from_name(text).ok_or_else(|| error(QueryError::BadSupports(text.to_string())))
}

fn table_pose(p: (u32, f64, f64, f64)) -> TablePose {
    TablePose {
        placement: PlacementId(p.0),
        x: p.1,
        y: p.2,
        yaw: p.3,
    }
}

fn matrix<'py>(py: Python<'py>, rows: &[[f64; 4]; 4]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    PyArray1::from_vec(py, flat).reshape([4, 4])
}

/// A placement as `Planner.placements` returns it: (id, support, station_T_object).
type PyPlacement<'py> = (u32, String, Bound<'py, PyArray2<f64>>);

/// The planner over a regrasp database for one cell.
#[pyclass(frozen, module = "regrasp")]
struct Planner {
    inner: Mutex<regrasp_query::planner::Planner>,
}

impl Planner {
    /// The planner, also after a panic in another thread poisoned the lock (its caches are only
    /// appended to).
    fn lock(&self) -> MutexGuard<'_, regrasp_query::planner::Planner> {
        self.inner.lock().unwrap_or_else(|p| p.into_inner())
    }
}

#[pymethods]
impl Planner {
    /// Opens the database (read-only) and the cell description; the database must have been built
    /// for this cell.
    #[new]
    fn new(py: Python<'_>, db: PathBuf, cell: PathBuf) -> PyResult<Self> {
        let inner = py
            .detach(|| regrasp_query::planner::Planner::open(&db, &cell))
            .map_err(error)?;
        Ok(Planner {
            inner: Mutex::new(inner),
        })
    }

    /// Plans one task between two table poses `(placement, x, y, yaw)` (m, rad) with the support
    /// set `supports` ("plane", "plane+pin", "plane+gripper", ...) and the grasp set of `k` (0:
    /// every grasp).
    #[pyo3(signature = (object, supports, k, start, goal))]
    fn plan(
        &self,
        py: Python<'_>,
        object: String,
        supports: &str,
        k: u32,
        start: (u32, f64, f64, f64),
        goal: (u32, f64, f64, f64),
    ) -> PyResult<Plan> {
        let req = PlanRequest {
            object,
            supports: self::supports(supports)?,
            k,
            start: table_pose(start),
            goal: table_pose(goal),
        };
        let plan = py.detach(|| self.lock().plan(&req)).map_err(error)?;
        Ok(Plan(plan))
    }

    /// Plans a task in the task format (a dict, or its JSON text): `object`, `supports`, `k`,
    /// `start` and `goal` as `{"placement", "x", "y", "yaw"}` or `{"pose": 4x4}` (a list or numpy
    /// array), the goal also a list of those or `{"placement", "x", "y", "yaw_range", "yaw_step"}`;
    /// optional `tolerance` `{"angle", "height"}`. A measured start is snapped to its resting
    /// pose; a goal pose that is not one is a free goal. `plan.start` and `plan.goal` say how they
    /// were understood.
    fn plan_task(&self, py: Python<'_>, task: &Bound<'_, PyAny>) -> PyResult<Plan> {
        let text: String = match task.extract::<String>() {
            Ok(s) => s,
            Err(_) => {
                let kwargs = PyDict::new(py);
                kwargs.set_item("default", wrap_pyfunction!(to_list, py)?)?;
                py.import("json")?
                    .call_method("dumps", (task,), Some(&kwargs))?
                    .extract()?
            }
        };
        let task = Task::from_json(&text).map_err(error)?;
        let plan = py.detach(|| self.lock().plan_task(&task)).map_err(error)?;
        Ok(Plan(plan))
    }

    /// Plans `n` seeded random tasks of the paper's kind (start and goal at one grid square, random
    /// plane placements and yaws). Returns `(start, goal, plan)` triples, the poses as
    /// `(placement, x, y, yaw)`.
    #[pyo3(signature = (object, supports, k, n, seed = 1))]
    #[allow(clippy::type_complexity)]
    fn random(
        &self,
        py: Python<'_>,
        object: String,
        supports: &str,
        k: u32,
        n: usize,
        seed: u64,
    ) -> PyResult<Vec<((u32, f64, f64, f64), (u32, f64, f64, f64), Plan)>> {
        let set = self::supports(supports)?;
        py.detach(|| {
            let mut p = self.lock();
            let loaded = p.db().graph(&object, set, GraspSet::from_k(k))?;
            let tasks = random_tasks(&p.cell().grid, &loaded.object, n, seed);
            let tuple = |t: &TablePose| (t.placement.0, t.x, t.y, t.yaw);
            tasks
                .iter()
                .map(|t| {
                    let req = PlanRequest {
                        object: object.clone(),
                        supports: set,
                        k,
                        start: t.start,
                        goal: t.goal,
                    };
                    Ok((tuple(&t.start), tuple(&t.goal), Plan(p.plan(&req)?)))
                })
                .collect::<Result<Vec<_>, QueryError>>()
        })
        .map_err(error)
    }

    /// A found plan for the controller, as text: `format` "csv" or "json" (the timed joint
    /// trajectory: time, six joints, gripper width, action) or "rapid" (an ABB RAPID module named
    /// `name`, default from the object). The moves between stations are joint-space lines that
    /// are not collision-checked.
    #[pyo3(signature = (plan, format, name = None))]
    fn export(&self, plan: &Plan, format: &str, name: Option<String>) -> PyResult<String> {
        let format = export::Format::from_name(format).map_err(error)?;
        export::export_text(&plan.0, self.lock().cell(), format, name.as_deref()).map_err(error)
    }

    /// The objects in the database.
    fn objects(&self) -> Vec<String> {
        self.lock()
            .db()
            .object_names()
            .iter()
            .map(|s| s.to_string())
            .collect()
    }

    /// An object's placements as `(id, support, station_T_object)`: the support "plane", "pin" or
    /// "gripper", the pose a 4x4 array (for a plane placement, the resting pose at the origin with
    /// yaw 0: a table pose (x, y, yaw) puts the part at Trans(x, y, 0) Rz(yaw) station_T_object).
    fn placements<'py>(&self, py: Python<'py>, object: &str) -> PyResult<Vec<PyPlacement<'py>>> {
        let data = self.lock().db().object(object).map_err(error)?;
        data.placements
            .iter()
            .enumerate()
            .map(|(i, p)| {
                Ok((
                    i as u32,
                    p.support.name().to_string(),
                    matrix(py, &plan::Step::rows(&p.station_t_object))?,
                ))
            })
            .collect()
    }
}

/// `json.dumps`'s fallback for numpy arrays and scalars: their `tolist()`.
#[pyfunction]
fn to_list<'py>(o: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    o.call_method0("tolist")
}

/// A plan: the steps of a regrasp sequence, or why there is none.
#[pyclass(frozen, module = "regrasp")]
struct Plan(plan::Plan);

#[pymethods]
impl Plan {
    /// Whether a plan was found.
    #[getter]
    fn found(&self) -> bool {
        self.0.found
    }
    /// Why there is no plan (None when found).
    #[getter]
    fn reason(&self) -> Option<String> {
        self.0.reason.clone()
    }
    /// The reason as a code, e.g. "start_unreachable" (None when found).
    #[getter]
    fn reason_code(&self) -> Option<String> {
        self.0
            .reason_code
            .and_then(|c| serde_json::to_value(c).ok())
            .and_then(|v| v.as_str().map(str::to_string))
    }
    /// Intermediate placements used (0: one pick and place); None when not found.
    #[getter]
    fn regrasps(&self) -> Option<u32> {
        self.0.regrasps
    }
    /// IK branch changes between consecutive configurations.
    #[getter]
    fn branch_changes(&self) -> Option<u32> {
        self.0.branch_changes
    }
    /// Joint travel, rad.
    #[getter]
    fn joint_travel(&self) -> Option<f64> {
        self.0.joint_travel
    }
    /// The object.
    #[getter]
    fn object(&self) -> String {
        self.0.object.clone()
    }
    /// The support set, e.g. "plane+gripper".
    #[getter]
    fn supports(&self) -> String {
        self.0.supports.clone()
    }
    /// k (0: every grasp).
    #[getter]
    fn k(&self) -> u32 {
        self.0.k
    }
    /// The steps: pick, place, pick, place, ...
    #[getter]
    fn steps(&self) -> Vec<Step> {
        self.0.steps.iter().cloned().map(Step).collect()
    }
    /// Timing figures (µs) and counts of the lazy work, as a dict.
    #[getter]
    fn timing<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        loads(py, &serde_json::to_string(&self.0.timing).map_err(error)?)
    }
    /// The time to run the plan from home back to home, s (None when not found).
    #[getter]
    fn execution_time_s(&self) -> Option<f64> {
        self.0.execution_time_s
    }
    /// The timed trajectory as arrays: `(t, joints, gripper_width, segment)`, with `t` (n,) s,
    /// `joints` (n, 6) rad, `gripper_width` (n,) m and `segment` a list of n names (empty arrays
    /// when not found).
    #[getter]
    #[allow(clippy::type_complexity)]
    fn trajectory<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray1<f64>>,
        Vec<String>,
    )> {
        let tr = &self.0.trajectory;
        let t: Vec<f64> = tr.iter().map(|p| p.t).collect();
        let joints: Vec<f64> = tr.iter().flat_map(|p| p.joints).collect();
        let width: Vec<f64> = tr.iter().map(|p| p.gripper_width).collect();
        let names = tr.iter().map(|p| p.segment.clone()).collect();
        Ok((
            PyArray1::from_vec(py, t),
            PyArray1::from_vec(py, joints).reshape([tr.len(), 6])?,
            PyArray1::from_vec(py, width),
            names,
        ))
    }
    /// The collision-checked transits (a list of dicts: `to_step`, `kind`, `carrying`,
    /// `waypoints`, `linear`, ...), one before each step and the return home.
    #[getter]
    fn transits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        loads(py, &serde_json::to_string(&self.0.transits).map_err(error)?)
    }
    /// How the task's start was understood (a dict; None for `Planner.plan`).
    #[getter]
    fn start<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.0
            .start_end
            .as_ref()
            .map(|e| loads(py, &serde_json::to_string(e).map_err(error)?))
            .transpose()
    }
    /// Which goal the plan reaches (a dict with `index`; None when not found or for `Planner.plan`).
    #[getter]
    fn goal<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.0
            .goal_choice
            .as_ref()
            .map(|g| loads(py, &serde_json::to_string(g).map_err(error)?))
            .transpose()
    }
    /// The plan as JSON text (the CLI's and the C ABI's form).
    fn to_json(&self) -> String {
        self.0.to_json()
    }
    /// The plan as a dict (its JSON form, parsed).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        loads(py, &self.0.to_json())
    }
    fn __repr__(&self) -> String {
        match self.0.regrasps {
            Some(r) if self.0.found => format!(
                "<Plan {} {} k={}: {} regrasps, {} steps>",
                self.0.object,
                self.0.supports,
                self.0.k,
                r,
                self.0.steps.len()
            ),
            _ => format!(
                "<Plan {} {} k={}: not found: {}>",
                self.0.object,
                self.0.supports,
                self.0.k,
                self.0.reason.as_deref().unwrap_or("")
            ),
        }
    }
}

fn loads<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}

/// One pick or place of a plan.
#[pyclass(frozen, module = "regrasp")]
struct Step(plan::Step);

#[pymethods]
impl Step {
    /// "pick" or "place".
    #[getter]
    fn action(&self) -> &'static str {
        match self.0.action {
            plan::Action::Pick => "pick",
            plan::Action::Place => "place",
        }
    }
    /// "start", "goal", or the station support: "plane", "pin", "gripper".
    #[getter]
    fn support(&self) -> String {
        self.0.support.clone()
    }
    /// The placement (None at a free goal pose).
    #[getter]
    fn placement(&self) -> Option<u32> {
        self.0.placement
    }
    /// The station node, for a step at the station.
    #[getter]
    fn node(&self) -> Option<u32> {
        self.0.node.map(|n| n.0)
    }
    /// The robot grasp.
    #[getter]
    fn grasp(&self) -> u32 {
        self.0.grasp
    }
    /// The part in the world (world_T_object), 4x4.
    #[getter]
    fn object_pose<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        matrix(py, &self.0.object_pose)
    }
    /// The TCP in the world at the grasp pose (world_T_tcp), 4x4.
    #[getter]
    fn tcp_pose<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        matrix(py, &self.0.tcp_pose)
    }
    /// Jaw width at the grasp, m.
    #[getter]
    fn jaw_width(&self) -> f64 {
        self.0.jaw_width
    }
    /// Joints at the grasp pose, rad.
    #[getter]
    fn joints<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.0.joints)
    }
    /// Joints at the approach pose (gripper open), rad.
    #[getter]
    fn approach_joints<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.0.approach_joints)
    }
    /// Joints at the lift pose, rad.
    #[getter]
    fn lift_joints<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.0.lift_joints)
    }
    /// The IK branch of the three configurations.
    #[getter]
    fn branch(&self) -> u8 {
        self.0.branch
    }
    fn __repr__(&self) -> String {
        format!(
            "<Step {} at {} placement {:?} grasp {}>",
            self.action(),
            self.0.support,
            self.0.placement,
            self.0.grasp
        )
    }
}

/// The module `regrasp`.
#[pymodule]
fn regrasp(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Planner>()?;
    m.add_class::<Plan>()?;
    m.add_class::<Step>()?;
    m.add("RegraspError", m.py().get_type::<RegraspError>())?;
    m.add(
        "SCHEMA_VERSION",
        regrasp_query::store::schema::SCHEMA_VERSION,
    )?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
