//! The C ABI: open a planner, plan tasks (JSON out), free strings, close. Declared in
//! `query/include/regrasp.h`.
//!
//! Rules: every function checks its pointers for NULL, never unwinds across the boundary (a
//! panic becomes an error), and returns errors as JSON `{"error": "..."}` (or, for
//! `regrasp_open`, through its `error` out-parameter). Every string the library returns is
//! freed with `regrasp_string_free`. A planner is not thread-safe: use one per thread (it may
//! move between threads).

use crate::planner::{PlanRequest, Planner, QueryError, TablePose};
use crate::store::schema::SCHEMA_VERSION;
use crate::support::SupportSet;
use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

/// An open planner (opaque to C).
pub struct RegraspPlanner {
    planner: Planner,
}

// A planner may be handed from one thread to another (not shared between them).
const _: fn() = || {
    fn send<T: Send>() {}
    send::<RegraspPlanner>();
};

/// A newly allocated C string (JSON text has no interior NUL; one would be replaced).
fn c_string(s: String) -> *mut c_char {
    CString::new(s.replace('\0', " ")).map_or(std::ptr::null_mut(), CString::into_raw)
}

fn error_json(message: &str) -> String {
    serde_json::json!({ "error": message }).to_string()
}

fn panic_message(p: Box<dyn std::any::Any + Send>) -> String {
    let what = p.downcast_ref::<&str>().map(|s| s.to_string()).or_else(|| p.downcast_ref::<String>().cloned());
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
    CStr::from_ptr(p).to_str().map_err(|_| format!("{name} is not UTF-8"))
}

/// Opens the database at `db_path` and the cell description at `cell_path`. Returns NULL on
/// failure and, when `error` is not NULL, stores there a message to free with
/// `regrasp_string_free` (on success `*error` is set to NULL).
///
/// # Safety
/// The paths are NULL or NUL-terminated strings; `error` is NULL or points to writable storage.
#[no_mangle]
pub unsafe extern "C" fn regrasp_open(db_path: *const c_char, cell_path: *const c_char, error: *mut *mut c_char) -> *mut RegraspPlanner {
    let result = catch_unwind(AssertUnwindSafe(|| -> Result<Box<RegraspPlanner>, String> {
        let db = arg(db_path, "db_path")?;
        let cell = arg(cell_path, "cell_path")?;
        let planner = Planner::open(Path::new(db), Path::new(cell)).map_err(|e| e.to_string())?;
        Ok(Box::new(RegraspPlanner { planner }))
    }))
    .unwrap_or_else(|p| Err(panic_message(p)));
    match result {
        Ok(p) => {
            if !error.is_null() {
                *error = std::ptr::null_mut();
            }
            Box::into_raw(p)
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
/// `planner` is NULL or from `regrasp_open`; the strings are NULL or NUL-terminated; `start`
/// and `goal` are NULL or point to four doubles.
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
        let p = planner.as_mut().ok_or("planner is NULL")?;
        let object = arg(object, "object")?;
        let sup = arg(supports, "supports")?;
        let supports = SupportSet::from_name(sup).ok_or_else(|| QueryError::BadSupports(sup.to_string()).to_string())?;
        let pose = |ptr: *const f64, name: &str| -> Result<TablePose, String> {
            if ptr.is_null() {
                return Err(format!("{name} is NULL"));
            }
            let a: [f64; 4] = std::ptr::read_unaligned(ptr as *const [f64; 4]);
            TablePose::from_array(a).map_err(|e| format!("{name}: {e}"))
        };
        let request = PlanRequest { object: object.to_string(), supports, k, start: pose(start, "start")?, goal: pose(goal, "goal")? };
        p.planner.plan(&request).map(|plan| plan.to_json()).map_err(|e| e.to_string())
    }))
    .unwrap_or_else(|p| Err(panic_message(p)));
    c_string(result.unwrap_or_else(|e| error_json(&e)))
}

/// Frees a string returned by this library (NULL is ignored).
///
/// # Safety
/// `s` is NULL or a string from this library not freed before.
#[no_mangle]
pub unsafe extern "C" fn regrasp_string_free(s: *mut c_char) {
    if !s.is_null() {
        drop(CString::from_raw(s));
    }
}

/// Closes a planner (NULL is ignored).
///
/// # Safety
/// `planner` is NULL or from `regrasp_open` and not closed before.
#[no_mangle]
pub unsafe extern "C" fn regrasp_close(planner: *mut RegraspPlanner) {
    if !planner.is_null() {
        let _ = catch_unwind(AssertUnwindSafe(|| drop(Box::from_raw(planner))));
    }
}

/// The database schema version this library reads.
#[no_mangle]
pub extern "C" fn regrasp_schema_version() -> u32 {
    SCHEMA_VERSION
}
