//! The task's JSON form, read field by field so that an error names the field and its value.

use super::{pose_from_rows, GoalPose, StartPose, Task, Tolerance, DEFAULT_K, DEFAULT_YAW_STEP};
use crate::ids::PlacementId;
use crate::planner::TablePose;
use crate::support::SupportSet;
use serde_json::{Map, Value};
use std::path::{Path, PathBuf};

/// A task that cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum TaskError {
    /// The file could not be read.
    #[error("{path}: cannot read the task: {reason}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        reason: String,
    },
    /// The text is not a task.
    #[error("{}{field}: {reason}", .path.as_ref().map(|p| format!("{}: ", p.display())).unwrap_or_default())]
    Bad {
        /// The file, when read from one.
        path: Option<PathBuf>,
        /// The field, e.g. `goal[1].yaw_range` (`task` for the whole text).
        field: String,
        /// What is wrong.
        reason: String,
    },
}

impl TaskError {
    pub(super) fn in_file(self, path: &Path) -> TaskError {
        match self {
            TaskError::Bad { field, reason, .. } => TaskError::Bad {
                path: Some(path.to_path_buf()),
                field,
                reason,
            },
            other => other,
        }
    }
}

fn bad(field: &str, reason: impl Into<String>) -> TaskError {
    TaskError::Bad {
        path: None,
        field: field.to_string(),
        reason: reason.into(),
    }
}

/// The fields of an object, refusing any not in `known`.
fn fields<'a>(
    v: &'a Value,
    field: &str,
    known: &[&str],
) -> Result<&'a Map<String, Value>, TaskError> {
    let m = v
        .as_object()
        .ok_or_else(|| bad(field, format!("expected an object, got {v}")))?;
    if let Some(k) = m.keys().find(|k| !known.contains(&k.as_str())) {
        return Err(bad(
            field,
            format!("unknown field `{k}` (known: {})", known.join(", ")),
        ));
    }
    Ok(m)
}

fn number(m: &Map<String, Value>, field: &str, name: &str) -> Result<Option<f64>, TaskError> {
    match m.get(name) {
        None => Ok(None),
        Some(v) => match v.as_f64() {
            Some(x) if x.is_finite() => Ok(Some(x)),
            _ => Err(bad(
                &format!("{field}.{name}"),
                format!("expected a number, got {v}"),
            )),
        },
    }
}

fn required(m: &Map<String, Value>, field: &str, name: &str) -> Result<f64, TaskError> {
    number(m, field, name)?.ok_or_else(|| bad(field, format!("missing `{name}`")))
}

fn placement(m: &Map<String, Value>, field: &str) -> Result<PlacementId, TaskError> {
    let v = m
        .get("placement")
        .ok_or_else(|| bad(field, "missing `placement`"))?;
    let id = v.as_u64().filter(|&p| p <= u32::MAX as u64);
    id.map(|p| PlacementId(p as u32)).ok_or_else(|| {
        bad(
            &format!("{field}.placement"),
            format!("expected a placement id (an integer >= 0), got {v}"),
        )
    })
}

fn matrix(v: &Value, field: &str) -> Result<crate::math::Pose, TaskError> {
    let rows = v
        .as_array()
        .filter(|r| r.len() == 4)
        .ok_or_else(|| bad(field, format!("expected a 4x4 row-major matrix, got {v}")))?;
    let mut m = [[0.0; 4]; 4];
    for (r, row) in rows.iter().enumerate() {
        let row = row
            .as_array()
            .filter(|c| c.len() == 4)
            .ok_or_else(|| bad(field, format!("row {r} is not 4 numbers: {row}")))?;
        for (c, x) in row.iter().enumerate() {
            m[r][c] = x
                .as_f64()
                .ok_or_else(|| bad(field, format!("element [{r}][{c}] = {x} is not a number")))?;
        }
    }
    pose_from_rows(&m).map_err(|e| bad(field, e))
}

fn table_pose(m: &Map<String, Value>, field: &str) -> Result<TablePose, TaskError> {
    Ok(TablePose {
        placement: placement(m, field)?,
        x: required(m, field, "x")?,
        y: required(m, field, "y")?,
        yaw: required(m, field, "yaw")?,
    })
}

fn start(v: &Value) -> Result<StartPose, TaskError> {
    let m = fields(v, "start", &["placement", "x", "y", "yaw", "pose"])?;
    match m.get("pose") {
        Some(p) if m.len() == 1 => Ok(StartPose::Measured(matrix(p, "start.pose")?)),
        Some(_) => Err(bad(
            "start",
            "give either `pose` or `placement`, `x`, `y`, `yaw`, not both",
        )),
        None => Ok(StartPose::Table(table_pose(m, "start")?)),
    }
}

fn goal(v: &Value, field: &str) -> Result<GoalPose, TaskError> {
    let m = fields(
        v,
        field,
        &[
            "placement",
            "x",
            "y",
            "yaw",
            "yaw_range",
            "yaw_step",
            "pose",
        ],
    )?;
    if let Some(p) = m.get("pose") {
        if m.len() != 1 {
            return Err(bad(
                field,
                "give either `pose` or `placement`, `x`, `y` and `yaw` or `yaw_range`, not both",
            ));
        }
        return Ok(GoalPose::Pose(matrix(p, &format!("{field}.pose"))?));
    }
    let Some(range) = m.get("yaw_range") else {
        if m.contains_key("yaw_step") {
            return Err(bad(field, "`yaw_step` needs a `yaw_range`"));
        }
        return Ok(GoalPose::Table(table_pose(m, field)?));
    };
    if m.contains_key("yaw") {
        return Err(bad(field, "give either `yaw` or `yaw_range`, not both"));
    }
    let f = format!("{field}.yaw_range");
    let pair = range
        .as_array()
        .filter(|a| a.len() == 2)
        .ok_or_else(|| bad(&f, format!("expected [from, to] in rad, got {range}")))?;
    let (from, to) = match (pair[0].as_f64(), pair[1].as_f64()) {
        (Some(a), Some(b)) if a.is_finite() && b.is_finite() && a <= b => (a, b),
        _ => {
            return Err(bad(
                &f,
                format!("expected two finite numbers from <= to (rad), got {range}"),
            ))
        }
    };
    let step = number(m, field, "yaw_step")?.unwrap_or(DEFAULT_YAW_STEP);
    if step <= 0.0 || (to - from) / step > 3600.0 {
        return Err(bad(
            &format!("{field}.yaw_step"),
            format!("{step} must be > 0 and give at most 3,600 samples of the range"),
        ));
    }
    Ok(GoalPose::YawRange {
        placement: placement(m, field)?,
        x: required(m, field, "x")?,
        y: required(m, field, "y")?,
        from,
        to,
        step,
    })
}

fn tolerance(v: Option<&Value>) -> Result<Tolerance, TaskError> {
    let Some(v) = v else {
        return Ok(Tolerance::default());
    };
    let t: Tolerance = serde_json::from_value(v.clone()).map_err(|e| {
        bad(
            "tolerance",
            format!("{e} (expected {{\"angle\": rad, \"height\": m}})"),
        )
    })?;
    if let Some(reason) = t.invalid() {
        return Err(bad("tolerance", reason));
    }
    Ok(t)
}

/// Parses a task's JSON text.
pub(super) fn parse(text: &str) -> Result<Task, TaskError> {
    let v: Value = serde_json::from_str(text).map_err(|e| bad("task", format!("not JSON: {e}")))?;
    let m = fields(
        &v,
        "task",
        &["object", "supports", "k", "start", "goal", "tolerance"],
    )?;
    let object = match m.get("object") {
        Some(Value::String(s)) if !s.is_empty() => s.clone(),
        Some(other) => {
            return Err(bad(
                "object",
                format!("expected the object's name, got {other}"),
            ))
        }
        None => return Err(bad("task", "missing `object`")),
    };
    let supports = match m.get("supports") {
        None => SupportSet::from_name("plane").expect("plane is a support"),
        Some(v) => v.as_str().and_then(SupportSet::from_name).ok_or_else(|| {
            bad(
                "supports",
                format!("expected names among plane, pin, gripper joined by '+' or ',', got {v}"),
            )
        })?,
    };
    let k = match m.get("k") {
        None => DEFAULT_K,
        Some(v) => v
            .as_u64()
            .filter(|&k| k <= u32::MAX as u64)
            .ok_or_else(|| bad("k", format!("expected an integer >= 0, got {v}")))?
            as u32,
    };
    let start = start(
        m.get("start")
            .ok_or_else(|| bad("task", "missing `start`"))?,
    )?;
    let goals = match m.get("goal").ok_or_else(|| bad("task", "missing `goal`"))? {
        Value::Array(list) if list.is_empty() => return Err(bad("goal", "an empty list of goals")),
        Value::Array(list) => list
            .iter()
            .enumerate()
            .map(|(i, g)| goal(g, &format!("goal[{i}]")))
            .collect::<Result<_, _>>()?,
        one => vec![goal(one, "goal")?],
    };
    Ok(Task {
        object,
        supports,
        k,
        start,
        goals,
        tolerance: tolerance(m.get("tolerance"))?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const EXAMPLE: &str = r#"{
        "object": "el", "supports": "plane+gripper", "k": 0,
        "start": {"pose": [[1, 0, 0, 0.45], [0, 1, 0, 0.1], [0, 0, 1, 0.0], [0, 0, 0, 1]]},
        "goal": [
            {"placement": 2, "x": 0.5, "y": -0.1, "yaw_range": [0.0, 1.0], "yaw_step": 0.3},
            {"placement": 1, "x": 0.5, "y": -0.1, "yaw": 0.5},
            {"pose": [[1, 0, 0, 0.55], [0, 0, -1, 0.3], [0, 1, 0, 0.25], [0, 0, 0, 1]]}
        ],
        "tolerance": {"angle": 0.1}
    }"#;

    #[test]
    fn the_documented_example_reads_as_written() {
        let t = Task::from_json(EXAMPLE).unwrap();
        assert_eq!(
            (t.object.as_str(), t.supports.name(), t.k),
            ("el", "plane+gripper".to_string(), 0)
        );
        assert!(
            matches!(t.start, StartPose::Measured(p) if (p.translation.vector.x - 0.45).abs() < 1e-15)
        );
        assert_eq!(t.goals.len(), 3);
        // [0, 1] every 0.3 rad at most: 5 samples, 0.25 apart.
        let yaws: Vec<f64> = t.goals[0]
            .expand()
            .iter()
            .map(|g| match g {
                GoalPose::Table(p) => p.yaw,
                _ => f64::NAN,
            })
            .collect();
        assert_eq!(yaws, [0.0, 0.25, 0.5, 0.75, 1.0]);
        assert_eq!(
            t.goals[1],
            GoalPose::Table(TablePose {
                placement: PlacementId(1),
                x: 0.5,
                y: -0.1,
                yaw: 0.5
            })
        );
        assert!(
            matches!(t.goals[2], GoalPose::Pose(p) if (p.translation.vector.z - 0.25).abs() < 1e-15)
        );
        assert_eq!(
            t.tolerance,
            Tolerance {
                angle: 0.1,
                height: 0.005
            }
        );
        let minimal = Task::from_json(r#"{"object": "el", "start": {"placement": 0, "x": 0.4, "y": 0, "yaw": 0}, "goal": {"placement": 1, "x": 0.4, "y": 0, "yaw": 1}}"#).unwrap();
        assert_eq!(
            (minimal.supports.name(), minimal.k, minimal.tolerance),
            ("plane".to_string(), DEFAULT_K, Tolerance::default())
        );
        // A one-sample range is its one yaw.
        let g = GoalPose::YawRange {
            placement: PlacementId(0),
            x: 0.0,
            y: 0.0,
            from: 0.4,
            to: 0.4,
            step: 0.1,
        };
        assert_eq!(
            g.expand(),
            vec![GoalPose::Table(TablePose {
                placement: PlacementId(0),
                x: 0.0,
                y: 0.0,
                yaw: 0.4
            })]
        );
    }

    #[test]
    fn errors_name_the_field_and_the_value() {
        let base = r#""object": "el", "start": {"placement": 0, "x": 0.4, "y": 0, "yaw": 0}"#;
        let cases = [
            (format!("{{{base}}}"), "task: missing `goal`"),
            (format!("{{{base}, \"goal\": []}}"), "goal: an empty list"),
            (format!("{{{base}, \"goal\": {{\"placement\": -1, \"x\": 0, \"y\": 0, \"yaw\": 0}}}}"), "goal.placement: expected a placement id"),
            (format!("{{{base}, \"goal\": [{{\"placement\": 1, \"x\": 0, \"y\": 0, \"yaw\": 0}}, {{\"placement\": 1, \"x\": 0, \"y\": 0}}]}}"), "goal[1]: missing `yaw`"),
            (format!("{{{base}, \"goal\": {{\"placement\": 1, \"x\": 0, \"y\": 0, \"yaw_range\": [1, 0]}}}}"), "goal.yaw_range: expected two finite numbers from <= to"),
            (format!("{{{base}, \"goal\": {{\"placement\": 1, \"x\": 0, \"y\": 0, \"yaw_range\": [0, 1], \"yaw_step\": 0}}}}"), "goal.yaw_step: 0 must be > 0"),
            (format!("{{{base}, \"goal\": {{\"placement\": 1, \"x\": \"a\", \"y\": 0, \"yaw\": 0}}}}"), "goal.x: expected a number, got \"a\""),
            (format!("{{{base}, \"goal\": {{\"pose\": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]}}}}"), "goal.pose: expected a 4x4"),
            (format!("{{{base}, \"goal\": {{\"pose\": [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}}}}"), "goal.pose: the 3x3 block is not a rotation"),
            (format!("{{{base}, \"goal\": {{\"pose\": [], \"x\": 1}}}}"), "goal: give either `pose`"),
            (format!("{{{base}, \"goal\": {{\"placement\": 1, \"x\": 0, \"y\": 0, \"yaw\": 0, \"z\": 1}}}}"), "goal: unknown field `z`"),
            (format!("{{{base}, \"supports\": \"table\", \"goal\": {{\"placement\": 1, \"x\": 0, \"y\": 0, \"yaw\": 0}}}}"), "supports: expected names"),
            (format!("{{{base}, \"k\": 2.5, \"goal\": {{\"placement\": 1, \"x\": 0, \"y\": 0, \"yaw\": 0}}}}"), "k: expected an integer"),
            (format!("{{{base}, \"tolerance\": {{\"angle\": -1}}, \"goal\": {{\"placement\": 1, \"x\": 0, \"y\": 0, \"yaw\": 0}}}}"), "tolerance: tolerance angle = -1"),
            (format!("{{{base}, \"tolerance\": {{\"degrees\": 1}}, \"goal\": {{\"placement\": 1, \"x\": 0, \"y\": 0, \"yaw\": 0}}}}"), "tolerance: unknown field `degrees`"),
            ("{\"object\": 3}".to_string(), "object: expected the object's name, got 3"),
            ("[1]".to_string(), "task: expected an object"),
            ("{".to_string(), "task: not JSON"),
        ];
        for (text, want) in cases {
            let e = Task::from_json(&text).unwrap_err().to_string();
            assert!(e.contains(want), "{text}\n  gave: {e}\n  want: {want}");
        }
        let e = TaskError::Bad {
            path: None,
            field: "goal".into(),
            reason: "x".into(),
        }
        .in_file(Path::new("t.json"));
        assert_eq!(e.to_string(), "t.json: goal: x");
    }
}
