//! `trials.parquet` (the experiment stage, in `data/results/`): one row per planning trial of the
//! paper's study, for every object, support set and k that was run.

use super::{
    read_artifact, ArtifactError, Column, ColumnKind::*, ColumnSpec, Provenance, Schema, Table,
};
use std::path::Path;

/// The schema of `trials.parquet`.
pub const TRIALS: Schema = Schema {
    name: "trials",
    version: 2,
    columns: &[
        ColumnSpec { name: "object", kind: Utf8, unit: "", doc: "The object's name." },
        ColumnSpec {
            name: "supports",
            kind: Utf8,
            unit: "",
            doc: "The support set offered at the station, e.g. `plane+gripper` (the plane is always in play).",
        },
        ColumnSpec { name: "k", kind: U32, unit: "", doc: "The grasp set: 0 for every grasp (before clustering), else the k cluster representatives and the coverage representatives of k." },
        ColumnSpec { name: "grid_i", kind: U32, unit: "", doc: "Task grid square index along world x (0 at `cell.grid.origin`)." },
        ColumnSpec { name: "grid_j", kind: U32, unit: "", doc: "Task grid square index along world y." },
        ColumnSpec { name: "x", kind: F64, unit: "m", doc: "World x of the task position: the square's centre (start and goal alike)." },
        ColumnSpec { name: "y", kind: F64, unit: "m", doc: "World y of the task position." },
        ColumnSpec { name: "trial", kind: U32, unit: "", doc: "Trial number within the square, from 0." },
        ColumnSpec { name: "start_placement", kind: U32, unit: "", doc: "The start's plane placement (placement id of the object)." },
        ColumnSpec { name: "start_yaw", kind: F64, unit: "rad", doc: "The start's rotation about world z, in [-pi, pi)." },
        ColumnSpec { name: "goal_placement", kind: U32, unit: "", doc: "The goal's plane placement." },
        ColumnSpec { name: "goal_yaw", kind: F64, unit: "rad", doc: "The goal's rotation about world z, in [-pi, pi)." },
        ColumnSpec { name: "found", kind: Bool, unit: "", doc: "Whether the planner returned a validated plan." },
        ColumnSpec { name: "regrasps", kind: I32, unit: "", doc: "Intermediate placements of the plan (0: one pick and place); -1 when not found." },
        ColumnSpec {
            name: "reason",
            kind: Utf8,
            unit: "",
            doc: "Why no plan was found (the planner's failure code, e.g. `start_unreachable`, or `query_error`); empty when found.",
        },
        ColumnSpec { name: "detail", kind: Utf8, unit: "", doc: "The planner's reason in words, or the query error; empty when found." },
        ColumnSpec {
            name: "latency_us",
            kind: F64,
            unit: "us",
            doc: "Planner wall time of the query without reading the graph from the database (cache warm).",
        },
        ColumnSpec { name: "load_us", kind: F64, unit: "us", doc: "Time spent reading the graph (0 when it came from the planner's cache)." },
        ColumnSpec { name: "search_us", kind: F64, unit: "us", doc: "Graph search time within the query." },
        ColumnSpec { name: "lazy_checks", kind: U32, unit: "", doc: "Pick checks run at the start and goal poses." },
        ColumnSpec { name: "re_searches", kind: U32, unit: "", doc: "Searches run after a found path failed validation." },
        ColumnSpec { name: "steps", kind: U32, unit: "", doc: "Plan steps (picks and places); 0 when not found." },
        ColumnSpec {
            name: "checked_ok",
            kind: Bool,
            unit: "",
            doc: "True when the plan was found and passed the experiment's independent plan checker.",
        },
        ColumnSpec { name: "check_error", kind: Utf8, unit: "", doc: "What the independent checker found wrong with a found plan; empty otherwise." },
        ColumnSpec { name: "transit_us", kind: F64, unit: "us", doc: "Time planning the transits of validated paths within the query (part of `latency_us`)." },
        ColumnSpec { name: "transit_failures", kind: U32, unit: "", doc: "Validated paths rejected because a transit could not be found." },
        ColumnSpec { name: "planned_transits", kind: U32, unit: "", doc: "Transits that needed a via or a sampled path (not the straight joint line), over the query." },
        ColumnSpec { name: "execution_time_s", kind: F64, unit: "s", doc: "Time to run the found plan from home to home (the exported trajectory's timing); -1 when not found." },
    ],
};

/// One trial as stored.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialRow {
    /// The object.
    pub object: String,
    /// The support set's name.
    pub supports: String,
    /// k (0: every grasp).
    pub k: u32,
    /// Grid square (i along x, j along y).
    pub grid: (u32, u32),
    /// The task position (world x, y), m.
    pub position: (f64, f64),
    /// Trial number in the square.
    pub trial: u32,
    /// Start (placement, yaw rad).
    pub start: (u32, f64),
    /// Goal (placement, yaw rad).
    pub goal: (u32, f64),
    /// Whether a plan was found.
    pub found: bool,
    /// Regrasps of the plan, `None` when not found.
    pub regrasps: Option<u32>,
    /// The failure code, empty when found.
    pub reason: String,
    /// The failure in words, empty when found.
    pub detail: String,
    /// Query time with a warm cache, µs.
    pub latency_us: f64,
    /// Graph read time, µs.
    pub load_us: f64,
    /// Search time, µs.
    pub search_us: f64,
    /// Lazy pick checks.
    pub lazy_checks: u32,
    /// Re-searches.
    pub re_searches: u32,
    /// Plan steps.
    pub steps: u32,
    /// Found and passed the independent checker.
    pub checked_ok: bool,
    /// The checker's complaint, empty otherwise.
    pub check_error: String,
    /// Transit planning time, µs.
    pub transit_us: f64,
    /// Paths rejected for a transit.
    pub transit_failures: u32,
    /// Transits that were not the straight line.
    pub planned_transits: u32,
    /// The plan's execution time, s; `None` when not found.
    pub execution_time_s: Option<f64>,
}

/// The trials table, rows in the given order.
pub fn trials_table(rows: &[TrialRow]) -> Table {
    let text =
        |f: fn(&TrialRow) -> &str| Column::Utf8(rows.iter().map(|r| f(r).to_string()).collect());
    let u = |f: fn(&TrialRow) -> u32| Column::U32(rows.iter().map(f).collect());
    let x = |f: fn(&TrialRow) -> f64| Column::F64(rows.iter().map(f).collect());
    let b = |f: fn(&TrialRow) -> bool| Column::Bool(rows.iter().map(f).collect());
    Table::new(
        &TRIALS,
        vec![
            text(|r| &r.object),
            text(|r| &r.supports),
            u(|r| r.k),
            u(|r| r.grid.0),
            u(|r| r.grid.1),
            x(|r| r.position.0),
            x(|r| r.position.1),
            u(|r| r.trial),
            u(|r| r.start.0),
            x(|r| r.start.1),
            u(|r| r.goal.0),
            x(|r| r.goal.1),
            b(|r| r.found),
            Column::I32(
                rows.iter()
                    .map(|r| r.regrasps.map_or(-1, |n| n as i32))
                    .collect(),
            ),
            text(|r| &r.reason),
            text(|r| &r.detail),
            x(|r| r.latency_us),
            x(|r| r.load_us),
            x(|r| r.search_us),
            u(|r| r.lazy_checks),
            u(|r| r.re_searches),
            u(|r| r.steps),
            b(|r| r.checked_ok),
            text(|r| &r.check_error),
            x(|r| r.transit_us),
            u(|r| r.transit_failures),
            u(|r| r.planned_transits),
            x(|r| r.execution_time_s.unwrap_or(-1.0)),
        ],
    )
}

/// Reads `trials.parquet`; a row whose `found` disagrees with its `regrasps` is refused.
pub fn read_trials(path: &Path) -> Result<(Vec<TrialRow>, Provenance), ArtifactError> {
    let (t, prov) = read_artifact(path, &TRIALS)?;
    let (object, supports, reason, detail, check_error) = (
        t.utf8("object")?,
        t.utf8("supports")?,
        t.utf8("reason")?,
        t.utf8("detail")?,
        t.utf8("check_error")?,
    );
    let (k, gi, gj, trial, sp, gp) = (
        t.u32("k")?,
        t.u32("grid_i")?,
        t.u32("grid_j")?,
        t.u32("trial")?,
        t.u32("start_placement")?,
        t.u32("goal_placement")?,
    );
    let (x, y, sy, gy) = (
        t.f64("x")?,
        t.f64("y")?,
        t.f64("start_yaw")?,
        t.f64("goal_yaw")?,
    );
    let (lat, load, search) = (t.f64("latency_us")?, t.f64("load_us")?, t.f64("search_us")?);
    let (lazy, re, steps) = (
        t.u32("lazy_checks")?,
        t.u32("re_searches")?,
        t.u32("steps")?,
    );
    let (found, regrasps, ok) = (t.bool("found")?, t.i32("regrasps")?, t.bool("checked_ok")?);
    let (transit, tfail, planned, exec) = (
        t.f64("transit_us")?,
        t.u32("transit_failures")?,
        t.u32("planned_transits")?,
        t.f64("execution_time_s")?,
    );
    let mut out = Vec::with_capacity(t.rows());
    for r in 0..t.rows() {
        let regrasps = match (found[r], regrasps[r]) {
            (true, n) if n >= 0 => Some(n as u32),
            (false, -1) => None,
            (f, n) => return Err(t.row_error(r, "regrasps", format!("{n} with found = {f}"))),
        };
        let execution_time_s = match (found[r], exec[r]) {
            (true, e) if e >= 0.0 => Some(e),
            (false, -1.0) => None,
            (f, e) => {
                return Err(t.row_error(r, "execution_time_s", format!("{e} with found = {f}")))
            }
        };
        out.push(TrialRow {
            object: object[r].to_string(),
            supports: supports[r].to_string(),
            k: k[r],
            grid: (gi[r], gj[r]),
            position: (x[r], y[r]),
            trial: trial[r],
            start: (sp[r], sy[r]),
            goal: (gp[r], gy[r]),
            found: found[r],
            regrasps,
            reason: reason[r].to_string(),
            detail: detail[r].to_string(),
            latency_us: lat[r],
            load_us: load[r],
            search_us: search[r],
            lazy_checks: lazy[r],
            re_searches: re[r],
            steps: steps[r],
            checked_ok: ok[r],
            check_error: check_error[r].to_string(),
            transit_us: transit[r],
            transit_failures: tfail[r],
            planned_transits: planned[r],
            execution_time_s,
        });
    }
    Ok((out, prov))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    fn row(found: bool) -> TrialRow {
        TrialRow {
            object: "el".into(),
            supports: "plane+gripper".into(),
            k: 24,
            grid: (3, 17),
            position: (0.34, 0.3),
            trial: 9,
            start: (2, -3.1),
            goal: (0, 1.25),
            found,
            regrasps: found.then_some(1),
            reason: if found {
                String::new()
            } else {
                "goal_unreachable".into()
            },
            detail: if found {
                String::new()
            } else {
                "goal unreachable: none of ...".into()
            },
            latency_us: 812.5,
            load_us: 0.0,
            search_us: 33.0,
            lazy_checks: 7,
            re_searches: 1,
            steps: if found { 4 } else { 0 },
            checked_ok: found,
            check_error: String::new(),
            transit_us: 950.0,
            transit_failures: 0,
            planned_transits: 1,
            execution_time_s: found.then_some(17.25),
        }
    }

    #[test]
    fn trials_round_trip_and_inconsistent_rows_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("trials.parquet");
        let prov = Provenance {
            schema: TRIALS.name.into(),
            schema_version: TRIALS.version,
            object: "el".into(),
            mesh_sha256: String::new(),
            params: BTreeMap::from([("trials".to_string(), "10".to_string())]),
            upstream: BTreeMap::new(),
        };
        let rows = vec![row(true), row(false)];
        write_artifact(&path, &rows, &prov);
        let (back, p) = read_trials(&path).unwrap();
        assert_eq!(back, rows);
        assert_eq!(p, prov);
        // found = true with regrasps = -1 is a corrupt row, named by row and column.
        let mut bad = row(true);
        bad.regrasps = None;
        write_artifact(&path, &[row(false), bad], &prov);
        let err = read_trials(&path).unwrap_err().to_string();
        assert!(err.contains("row 1") && err.contains("`regrasps`"), "{err}");
    }

    fn write_artifact(path: &Path, rows: &[TrialRow], prov: &Provenance) {
        super::super::write_artifact(path, &TRIALS, &trials_table(rows), prov).unwrap();
    }
}
