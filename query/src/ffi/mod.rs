//! The C ABI: open a planner, plan tasks (JSON out), export plans for the controller, free
//! strings, close. Declared in
//! `query/include/regrasp.h`.
//!
//! Rules: every function checks its pointers for NULL, never unwinds across the boundary (a
//! panic becomes an error), and returns errors as JSON `{"error": "..."}` (or, for
//! `regrasp_open`, through its `error` out-parameter). Every string the library returns is
//! freed with `regrasp_string_free`.
//!
//! Handles are validated: a `RegraspPlanner *` is an opaque id into a registry of open planners
//! (never reused in a process), not an address, so a closed, doubly closed or made-up handle is
//! refused with an error (`regrasp_plan`) or ignored (`regrasp_close`), never dereferenced. The
//! strings handed out are recorded too: freeing one twice, or a pointer the library did not
//! return, is ignored. (Only a pointer that the allocator has since given to a newer string of
//! this library is indistinguishable from it.) Each planner has its own lock, so calls on one
//! handle from several threads are serialised rather than undefined.

use crate::export;
use crate::planner::{PlanRequest, Planner, QueryError, TablePose};
use crate::store::schema::SCHEMA_VERSION;
use crate::support::SupportSet;
use crate::task::Task;
use std::collections::{BTreeMap, BTreeSet};
use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;
use std::sync::{Arc, Mutex, MutexGuard};

/// An open planner (opaque to C: the pointer value is its id in the registry).
pub struct RegraspPlanner {
    planner: Planner,
}

// A planner may be handed from one thread to another (not shared between them).
const _: fn() = || {
    fn send<T: Send>() {}
    send::<RegraspPlanner>();
};

/// The open planners by id, and the next id (ids start at 1 and are never reused).
struct Registry {
    next: usize,
    planners: BTreeMap<usize, Arc<Mutex<RegraspPlanner>>>,
    /// The addresses of the strings handed out and not yet freed.
    strings: BTreeSet<usize>,
}

static REGISTRY: Mutex<Registry> = Mutex::new(Registry {
    next: 1,
    planners: BTreeMap::new(),
    strings: BTreeSet::new(),
});

/// The registry, also after a panic elsewhere poisoned its lock (its data stays consistent: every
/// change is one insert or remove).
fn registry() -> MutexGuard<'static, Registry> {
    REGISTRY.lock().unwrap_or_else(|p| p.into_inner())
}

/// The planner of a handle, when it is open.
fn lookup(handle: *mut RegraspPlanner) -> Option<Arc<Mutex<RegraspPlanner>>> {
    registry().planners.get(&(handle as usize)).cloned()
}

/// A newly allocated C string (JSON text has no interior NUL; one would be replaced).
fn c_string(s: String) -> *mut c_char {
    let p = CString::new(s.replace('\0', " ")).map_or(std::ptr::null_mut(), CString::into_raw);
    if !p.is_null() {
        registry().strings.insert(p as usize);
    }
    p
}

fn error_json(message: &str) -> String {
    serde_json::json!({ "error": message }).to_string()
}

fn panic_message(p: Box<dyn std::any::Any + Send>) -> String {
    let what = p
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned());
    format!("internal error (panic): {}", what.unwrap_or_default())
}

/// Reads a NUL-terminated UTF-8 argument.
///
/// # Safety
/// `p` is NULL or points to a NUL-terminated string.
unsafe fn arg<'a>(p: *const c_char, name: &str) -> Result<&'a str, String> {
    if p.is_null() {
        return Err(format!("{name} is NULL"));
    }
    CStr::from_ptr(p)
        .to_str()
        .map_err(|_| format!("{name} is not UTF-8"))
}

/// Opens the database at `db_path` and the cell description at `cell_path`. Returns NULL on
/// failure and, when `error` is not NULL, stores there a message to free with
/// `regrasp_string_free` (on success `*error` is set to NULL).
///
/// # Safety
/// The paths are NULL or NUL-terminated strings; `error` is NULL or points to writable storage.
#[no_mangle]
pub unsafe extern "C" fn regrasp_open(
    db_path: *const c_char,
    cell_path: *const c_char,
    error: *mut *mut c_char,
) -> *mut RegraspPlanner {
    let result = catch_unwind(AssertUnwindSafe(|| -> Result<usize, String> {
        let db = arg(db_path, "db_path")?;
        let cell = arg(cell_path, "cell_path")?;
        let planner = Planner::open(Path::new(db), Path::new(cell)).map_err(|e| e.to_string())?;
        let mut r = registry();
        let id = r.next;
        r.next += 1;
        r.planners
            .insert(id, Arc::new(Mutex::new(RegraspPlanner { planner })));
        Ok(id)
    }))
    .unwrap_or_else(|p| Err(panic_message(p)));
    match result {
        Ok(id) => {
            if !error.is_null() {
                *error = std::ptr::null_mut();
            }
            id as *mut RegraspPlanner
        }
        Err(message) => {
            if !error.is_null() {
                *error = c_string(message);
            }
            std::ptr::null_mut()
        }
    }
}

/// Plans one task: `object` by name, `supports` as "plane,gripper" (or "plane+gripper"), `k`
/// (0: every grasp), `start` and `goal` as `{placement, x, y, yaw}` (m, rad). Returns the plan
/// as JSON, or `{"error": "..."}` for bad input; free it with `regrasp_string_free`.
///
/// # Safety
/// The strings are NULL or NUL-terminated; `start` and `goal` are NULL or point to four doubles.
/// `planner` may be anything: NULL, a closed or an unknown handle is an error.
#[no_mangle]
pub unsafe extern "C" fn regrasp_plan(
    planner: *mut RegraspPlanner,
    object: *const c_char,
    supports: *const c_char,
    k: u32,
    start: *const f64,
    goal: *const f64,
) -> *mut c_char {
    let result = catch_unwind(AssertUnwindSafe(|| -> Result<String, String> {
        let handle = open_planner(planner)?;
        // A panic in another call on this planner poisons its lock; its caches are only
        // appended to, so it stays usable.
        let mut p = handle.lock().unwrap_or_else(|e| e.into_inner());
        let object = arg(object, "object")?;
        let sup = arg(supports, "supports")?;
        let supports = SupportSet::from_name(sup)
            .ok_or_else(|| QueryError::BadSupports(sup.to_string()).to_string())?;
        let pose = |ptr: *const f64, name: &str| -> Result<TablePose, String> {
            if ptr.is_null() {
                return Err(format!("{name} is NULL"));
            }
            let a: [f64; 4] = std::ptr::read_unaligned(ptr as *const [f64; 4]);
            TablePose::from_array(a).map_err(|e| format!("{name}: {e}"))
        };
        let request = PlanRequest {
            object: object.to_string(),
            supports,
            k,
            start: pose(start, "start")?,
            goal: pose(goal, "goal")?,
        };
        p.planner
            .plan(&request)
            .map(|plan| plan.to_json())
            .map_err(|e| e.to_string())
    }))
    .unwrap_or_else(|p| Err(panic_message(p)));
    c_string(result.unwrap_or_else(|e| error_json(&e)))
}

/// Plans a task given as JSON text, the task file's form (`crate::task`): `object`, `supports`,
/// `k`, `start` and `goal` as table poses `{placement, x, y, yaw}` or 4x4 poses `{pose}`, the goal
/// also a list or a yaw range; optional `tolerance`. Returns the plan as JSON (with `start` and,
/// when found, `goal`: how they were understood), or `{"error": "..."}` for bad input; free it
/// with `regrasp_string_free`.
///
/// # Safety
/// `task_json` is NULL or NUL-terminated. `planner` may be anything, as for `regrasp_plan`.
#[no_mangle]
pub unsafe extern "C" fn regrasp_plan_task(
    planner: *mut RegraspPlanner,
    task_json: *const c_char,
) -> *mut c_char {
    let result = catch_unwind(AssertUnwindSafe(|| -> Result<String, String> {
        let handle = open_planner(planner)?;
        let mut p = handle.lock().unwrap_or_else(|e| e.into_inner());
        let task = Task::from_json(arg(task_json, "task_json")?).map_err(|e| e.to_string())?;
        p.planner
            .plan_task(&task)
            .map(|plan| plan.to_json())
            .map_err(|e| e.to_string())
    }))
    .unwrap_or_else(|p| Err(panic_message(p)));
    c_string(result.unwrap_or_else(|e| error_json(&e)))
}

/// Exports a plan (the JSON `regrasp_plan` or `regrasp_plan_task` returned) in the planner's
/// cell: `format` "csv" or "json" (the timed joint trajectory) or "rapid" (an ABB RAPID module
/// called `name`; NULL `name` gives `Regrasp_<object>`). Returns the text, or `{"error": "..."}`
/// (a plan that was not found, a step outside the joint limits, a bad name or format); free it
/// with `regrasp_string_free`. Transits are not collision-checked (issue 19).
///
/// # Safety
/// `plan_json` and `format` are NULL or NUL-terminated; `name` is NULL or NUL-terminated.
/// `planner` may be anything, as for `regrasp_plan`.
#[no_mangle]
pub unsafe extern "C" fn regrasp_export(
    planner: *mut RegraspPlanner,
    plan_json: *const c_char,
    format: *const c_char,
    name: *const c_char,
) -> *mut c_char {
    let result = catch_unwind(AssertUnwindSafe(|| -> Result<String, String> {
        let handle = open_planner(planner)?;
        let p = handle.lock().unwrap_or_else(|e| e.into_inner());
        let plan =
            export::plan_from_json(arg(plan_json, "plan_json")?).map_err(|e| e.to_string())?;
        let format =
            export::Format::from_name(arg(format, "format")?).map_err(|e| e.to_string())?;
        let name = if name.is_null() {
            None
        } else {
            Some(arg(name, "name")?)
        };
        export::export_text(&plan, p.planner.cell(), format, name).map_err(|e| e.to_string())
    }))
    .unwrap_or_else(|p| Err(panic_message(p)));
    c_string(result.unwrap_or_else(|e| error_json(&e)))
}

/// The planner of a handle given to a planning call: NULL and a handle that is not open are errors.
fn open_planner(planner: *mut RegraspPlanner) -> Result<Arc<Mutex<RegraspPlanner>>, String> {
    if planner.is_null() {
        return Err("planner is NULL".into());
    }
    lookup(planner)
        .ok_or_else(|| "planner is not an open planner (closed, or not from regrasp_open)".into())
}

/// Frees a string returned by this library. NULL, a string freed before and a pointer the
/// library did not return are ignored.
///
/// # Safety
/// None beyond the ABI: the pointer is looked up, never dereferenced unless this library
/// returned it and it was not freed since.
#[no_mangle]
pub unsafe extern "C" fn regrasp_string_free(s: *mut c_char) {
    if s.is_null() || !registry().strings.remove(&(s as usize)) {
        return;
    }
    drop(CString::from_raw(s));
}

/// Closes a planner. NULL, a planner closed before and a handle not from `regrasp_open` are
/// ignored. A call still planning on it in another thread finishes first.
///
/// # Safety
/// None beyond the ABI: the handle is looked up, never dereferenced.
#[no_mangle]
pub unsafe extern "C" fn regrasp_close(planner: *mut RegraspPlanner) {
    let removed = registry().planners.remove(&(planner as usize));
    let _ = catch_unwind(AssertUnwindSafe(|| drop(removed)));
}

/// The database schema version this library reads.
#[no_mangle]
pub extern "C" fn regrasp_schema_version() -> u32 {
    SCHEMA_VERSION
}
