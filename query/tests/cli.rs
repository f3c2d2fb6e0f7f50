//! The `query` binary on the fixture, in a temporary folder.

mod support;

use regrasp_query::check::{CheckTask, Goal, PlanChecker};
use regrasp_query::ids::PlacementId;
use regrasp_query::planner::TablePose;
use regrasp_query::support::SupportSet;
use std::process::Command;
use support::cli::{plan_args, query};
use support::fixture;

/// The CLI's plan of the bar from placement 2 at (0.5, 0.1, 0) to placement 4 there, with the
/// fixed gripper, in its JSON form, passes the independent checker.
fn checked(db: &std::path::Path, plan: &serde_json::Value) {
    let at = |p: u32| TablePose {
        placement: PlacementId(p),
        x: 0.5,
        y: 0.1,
        yaw: 0.0,
    };
    let task = CheckTask {
        object: "bar".into(),
        supports: SupportSet::from_name("plane+gripper").unwrap(),
        k: 0,
        start: at(2),
        goal: Goal::Table(at(4)),
    };
    PlanChecker::open(db, &fixture::cell())
        .unwrap()
        .check_json(&task, plan)
        .unwrap();
}

#[test]
fn plan_prints_a_checked_plan_no_plan_exits_3_usage_2_errors_1() {
    let (_dir, f) = fixture::current();
    let db = f.path.to_str().unwrap();
    let cell = fixture::cell_path();
    let cell = cell.to_str().unwrap();
    let base = plan_args(db, cell);
    let (code, out, err) = query(
        &[
            &base[..],
            &["--start", "2,0.5,0.1,0", "--goal", "4,0.5,0.1,0"],
        ]
        .concat(),
    );
    assert_eq!(code, 0, "{err}");
    let plan: serde_json::Value = serde_json::from_str(&out).unwrap();
    checked(&f.path, &plan);
    // Not found: exit 3 (distinct from a usage error), still a JSON plan with its reason.
    let (code, out, _) = query(
        &[
            &base[..],
            &["--start", "0,1.15,0.9,0", "--goal", "0,0.5,0,-1.0"],
        ]
        .concat(),
    );
    assert_eq!(code, 3);
    assert!(
        out.contains("\"reason_code\":\"start_unreachable\""),
        "{out}"
    );
    // Bad input: exit 1, a message naming the problem.
    let (code, out, err) = query(
        &[
            &base[..],
            &["--start", "6,0.5,0.1,0", "--goal", "4,0.5,0.1,0"],
        ]
        .concat(),
    );
    assert_eq!((code, out.as_str()), (1, ""));
    assert!(
        err.contains("start placement 6 of `bar` is a gripper placement"),
        "{err}"
    );
    // Usage errors: exit 2 (bad task pose or support set text, unknown option).
    let (code, _, err) =
        query(&[&base[..], &["--start", "2,0.5", "--goal", "4,0.5,0.1,0"]].concat());
    assert_eq!(code, 2);
    assert!(err.contains("bad task pose `2,0.5`"), "{err}");
    let mut bad_supports = base.to_vec();
    bad_supports[8] = "plane,table";
    let (code, _, err) = query(
        &[
            &bad_supports[..],
            &["--start", "2,0.5,0.1,0", "--goal", "4,0.5,0.1,0"],
        ]
        .concat(),
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("plane,table"), "{err}");
    let (code, _, _) = query(
        &[
            &base[..],
            &[
                "--start",
                "2,0.5,0.1,0",
                "--goal",
                "4,0.5,0.1,0",
                "--frobnicate",
            ],
        ]
        .concat(),
    );
    assert_eq!(code, 2);
    let (code, _, err) = query(&[
        "plan",
        "--db",
        "/nonexistent.sqlite",
        "--cell",
        cell,
        "--object",
        "bar",
        "--start",
        "0,0.5,0,0",
        "--goal",
        "0,0.5,0,0",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("/nonexistent.sqlite"), "{err}");
}

#[test]
fn inspect_lists_placements_and_degrees() {
    let (_dir, f) = fixture::current();
    let (code, out, err) = query(&[
        "inspect",
        "--db",
        f.path.to_str().unwrap(),
        "--object",
        "bar",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("16 grasps, 7 placements, k in [0, 3, 6]"),
        "{out}"
    );
    assert!(
        out.lines()
            .any(|l| l.trim_start().starts_with("plane") && l.contains("6 placements [0-5]")),
        "{out}"
    );
    assert!(
        out.lines()
            .any(|l| l.trim_start().starts_with("gripper") && l.contains("1 placements [6]")),
        "{out}"
    );
    // plane+gripper at k = 0: 24 plane nodes and the gripper node.
    assert!(
        out.lines()
            .any(|l| l.split_whitespace().take(3).collect::<Vec<_>>()
                == ["plane+gripper", "0", "25"]),
        "{out}"
    );
}

#[test]
fn random_is_seeded_and_summarises() {
    let (_dir, f) = fixture::current();
    let cell = fixture::cell_path();
    let args = [
        "random",
        "--db",
        f.path.to_str().unwrap(),
        "--cell",
        cell.to_str().unwrap(),
        "--object",
        "bar",
        "--supports",
        "plane,gripper",
        "--k",
        "6",
        "--n",
        "60",
        "--seed",
        "3",
    ];
    let run = || {
        let (code, out, err) = query(&args);
        assert_eq!(code, 0, "{err}");
        let mut v: serde_json::Value = serde_json::from_str(&out).unwrap();
        for key in ["latency_us", "load_us", "transit_us"] {
            v.as_object_mut().unwrap().remove(key);
        }
        v
    };
    let a = run();
    assert_eq!(a, run(), "same seed, same tasks and outcomes");
    assert_eq!(a["tasks"], 60);
    let found = a["found"].as_u64().unwrap();
    let hist: u64 = a["regrasps"]
        .as_object()
        .unwrap()
        .values()
        .map(|v| v.as_u64().unwrap())
        .sum();
    let failed: u64 = a["failures"]
        .as_object()
        .unwrap()
        .values()
        .map(|v| v.as_u64().unwrap())
        .sum();
    assert_eq!((hist, hist + failed), (found, 60));
    assert!(found > 0);
}

/// Runs `query` with its stdout a pipe whose reader is closed at once: every write fails with EPIPE.
fn query_closed_stdout(args: &[&str]) -> (i32, String) {
    use std::io::Read;
    let mut child = Command::new(env!("CARGO_BIN_EXE_query"))
        .args(args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    (child.wait().unwrap().code().unwrap_or(-1), err)
}

#[test]
fn a_closed_stdout_ends_quietly_with_the_normal_code() {
    let (_dir, f) = fixture::current();
    let db = f.path.to_str().unwrap();
    let cell = fixture::cell_path();
    let cell = cell.to_str().unwrap();
    let (code, err) = query_closed_stdout(&["inspect", "--db", db, "--object", "bar"]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("panicked") && err.is_empty(), "{err}");
    let base = plan_args(db, cell);
    let (code, err) = query_closed_stdout(
        &[
            &base[..],
            &[
                "--start",
                "2,0.5,0.1,0",
                "--goal",
                "4,0.5,0.1,0",
                "--pretty",
            ],
        ]
        .concat(),
    );
    assert_eq!(code, 0, "{err}");
    assert!(err.is_empty(), "{err}");
    let (code, err) = query_closed_stdout(
        &[
            &base[..],
            &["--start", "0,1.15,0.9,0", "--goal", "0,0.5,0,-1.0"],
        ]
        .concat(),
    );
    assert_eq!(code, 3, "{err}");
    assert!(err.is_empty(), "{err}");
}

#[test]
fn a_directory_as_db_is_named_as_one() {
    let dir = tempfile::tempdir().unwrap();
    let (code, _, err) = query(&[
        "inspect",
        "--db",
        dir.path().to_str().unwrap(),
        "--object",
        "bar",
    ]);
    assert_eq!(code, 1);
    assert!(
        err.contains(dir.path().to_str().unwrap()) && err.contains("is a directory"),
        "{err}"
    );
    assert!(!err.contains("no such file"), "{err}");
}

#[test]
fn plan_reads_a_task_file_or_stdin_and_names_the_bad_field() {
    let (dir, f) = fixture::current();
    let db = f.path.to_str().unwrap();
    let cell = fixture::cell_path();
    let cell = cell.to_str().unwrap();
    let task = r#"{"object": "bar", "supports": "plane+gripper", "k": 0,
        "start": {"placement": 2, "x": 0.5, "y": 0.1, "yaw": 0},
        "goal": {"placement": 4, "x": 0.5, "yaw_range": [0, 0], "y": 0.1}}"#;
    let file = dir.path().join("task.json");
    std::fs::write(&file, task).unwrap();
    let (code, out, err) = query(&task_args(db, cell, file.to_str().unwrap()));
    assert_eq!(code, 0, "{err}");
    let plan: serde_json::Value = serde_json::from_str(&out).unwrap();
    checked(&f.path, &plan);
    assert_eq!(
        (
            plan["goal"]["index"].as_u64(),
            plan["goal"]["candidates"].as_u64()
        ),
        (Some(0), Some(1)),
        "{plan}"
    );
    // The same task on standard input plans the same steps.
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_query"))
        .args(task_args(db, cell, "-"))
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::io::Write::write_all(child.stdin.as_mut().unwrap(), task.as_bytes()).unwrap();
    let piped: serde_json::Value =
        serde_json::from_slice(&child.wait_with_output().unwrap().stdout).unwrap();
    assert_eq!(piped["steps"], plan["steps"]);
    // A bad field: a usage error naming the file and the field.
    std::fs::write(&file, task.replace("\"k\": 0", "\"k\": -3")).unwrap();
    let (code, _, err) = query(&task_args(db, cell, file.to_str().unwrap()));
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("task.json: k: expected an integer >= 0, got -3"),
        "{err}"
    );
    // A task file and task flags together: a usage error.
    let (code, _, _) = query(&[
        "plan",
        "--db",
        db,
        "--task",
        file.to_str().unwrap(),
        "--object",
        "bar",
    ]);
    assert_eq!(code, 2);
    // A missing file: an error naming it.
    let (code, _, err) = query(&task_args(db, cell, "/nonexistent/task.json"));
    assert_eq!(code, 1);
    assert!(
        err.contains("/nonexistent/task.json: cannot read the task"),
        "{err}"
    );
}

/// `query plan` of a task file (`-`: standard input) on the database for the cell.
fn task_args<'a>(db: &'a str, cell: &'a str, task: &'a str) -> [&'a str; 7] {
    ["plan", "--db", db, "--cell", cell, "--task", task]
}
