//! The C ABI: a C program compiled with `cc` against `include/regrasp.h` and the cdylib plans a
//! task on the fixture and exercises the error paths; the header declares every exported symbol.

mod support;

use regrasp_query::check::{CheckTask, Goal, PlanChecker};
use regrasp_query::ids::PlacementId;
use regrasp_query::math::{pose_to_rows, Pose, Vector3};
use regrasp_query::planner::TablePose;
use regrasp_query::support::SupportSet;
use std::path::{Path, PathBuf};
use std::process::Command;
use support::fixture;

fn manifest() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The folder holding the cdylib built with this test (`target/release/deps`), or its parent.
fn cdylib_dir() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let deps = exe.parent().unwrap().to_path_buf();
    let name = if cfg!(target_os = "macos") {
        "libregrasp_query.dylib"
    } else {
        "libregrasp_query.so"
    };
    [deps.clone(), deps.parent().unwrap().to_path_buf()]
        .into_iter()
        .find(|d| d.join(name).is_file())
        .unwrap_or_else(|| panic!("{name} not found beside {}", deps.display()))
}

#[test]
fn a_c_program_plans_through_the_abi() {
    let (dir, f) = fixture::current();
    let lib = cdylib_dir();
    let exe = dir.path().join("plan");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let out = Command::new(&cc)
        .arg(manifest().join("tests/c/plan.c"))
        .arg("-I")
        .arg(manifest().join("include"))
        .arg("-L")
        .arg(&lib)
        .arg(format!("-Wl,-rpath,{}", lib.display()))
        .arg("-lregrasp_query")
        .arg("-Wall")
        .arg("-Werror")
        .arg("-o")
        .arg(&exe)
        .output()
        .expect("cc runs");
    assert!(
        out.status.success(),
        "cc failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    // A measured start (the bar on its -x face, 1 degree and 1 mm off) and a free goal: the bar
    // upright 0.25 m above the table.
    let placements = fixture::plane_placements();
    let start_pose = Pose::rotation(Vector3::x() * 1f64.to_radians())
        * Pose::translation(0.001, 0.0, 0.0)
        * TablePose {
            placement: PlacementId(2),
            x: 0.5,
            y: 0.1,
            yaw: 0.0,
        }
        .world_t_object(&placements[2]);
    let free = Pose::translation(0.45, -0.3, 0.25) * placements[0];
    let task_json = serde_json::json!({
        "object": "bar", "supports": "plane+gripper", "k": 0,
        "start": {"pose": pose_to_rows(&start_pose)},
        "goal": [{"placement": 0, "x": 1.15, "y": 0.9, "yaw": 0.0}, {"pose": pose_to_rows(&free)}],
    })
    .to_string();
    let out_dir = dir.path().join("exports");
    std::fs::create_dir_all(&out_dir).unwrap();
    // cargo puts target/release on LD_LIBRARY_PATH, ahead of the rpath, and `cargo test` does not
    // refresh the copy there: point the loader at the library built with this test.
    let run = Command::new(&exe)
        .env("LD_LIBRARY_PATH", &lib)
        .arg(&f.path)
        .arg(fixture::cell_path())
        .arg(&task_json)
        .arg(&out_dir)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "plan failed: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    let stdout = String::from_utf8(run.stdout).unwrap();
    let line = |label: &str| -> String {
        stdout
            .lines()
            .find_map(|l| l.strip_prefix(&format!("{label} ")))
            .unwrap_or_else(|| panic!("no {label} line in\n{stdout}"))
            .to_string()
    };
    let json = |label: &str| -> serde_json::Value { serde_json::from_str(&line(label)).unwrap() };

    let plan = json("plan");
    assert_eq!(plan["found"], true, "{plan}");
    assert_eq!(plan["regrasps"], 1);
    let checker = PlanChecker::open(&f.path, &fixture::cell()).unwrap();
    let at = |p: u32, x: f64, y: f64, yaw: f64| TablePose {
        placement: PlacementId(p),
        x,
        y,
        yaw,
    };
    let bar = |start: TablePose, goal: Goal| CheckTask {
        object: "bar".into(),
        supports: SupportSet::from_name("plane+gripper").unwrap(),
        k: 0,
        start,
        goal,
    };
    checker
        .check_json(
            &bar(at(2, 0.5, 0.1, 0.0), Goal::Table(at(4, 0.5, 0.1, 0.0))),
            &plan,
        )
        .unwrap();

    // regrasp_export gives exactly the library's export of the plan, in each format.
    assert_eq!(line("exported"), "3");
    let cell = fixture::cell();
    let parsed = regrasp_query::export::plan_from_json(&line("plan")).unwrap();
    let t = regrasp_query::export::trajectory(&parsed, &cell).unwrap();
    let read = |f: &str| std::fs::read_to_string(out_dir.join(f)).unwrap();
    assert_eq!(read("c.csv"), t.to_csv());
    assert_eq!(read("c.json"), t.to_json());
    assert_eq!(
        read("c.mod"),
        regrasp_query::export::rapid(&parsed, &cell, "CPlan").unwrap()
    );
    assert!(
        read("c.mod").starts_with("MODULE CPlan\n")
            && read("c.csv").lines().count() == t.waypoints.len() + 5
    );
    for (label, message) in [
        ("export_bad_format", "unknown format `pdf`"),
        ("export_bad_name", "name `9lives`: must start with a letter"),
        ("export_null_plan", "plan_json is NULL"),
        ("export_not_a_plan", "plan JSON: missing field"),
        ("export_not_found", "the plan was not found"),
        ("export_after_close", "not an open planner"),
    ] {
        let e = json(label)["error"]
            .as_str()
            .unwrap_or_else(|| panic!("{label}: {stdout}"))
            .to_string();
        assert!(e.contains(message), "{label}: {e}");
    }

    let task = json("task");
    assert_eq!(task["found"], true, "{task}");
    assert_eq!(
        (
            task["start"]["placement"].as_u64(),
            task["goal"]["index"].as_u64(),
            task["goal"]["placement"].is_null()
        ),
        (Some(2), Some(1), true),
        "{task}"
    );
    let [x, y, yaw] = [0, 1, 2].map(|i| task["start"]["table_pose"][i].as_f64().unwrap());
    checker
        .check_json(&bar(at(2, x, y, yaw), Goal::Free(free)), &task)
        .unwrap();
    assert!(json("bad_task")["error"]
        .as_str()
        .unwrap()
        .contains("task: missing `goal`"));
    assert_eq!(json("null_task")["error"], "task_json is NULL");
    assert!(json("task_after_close")["error"]
        .as_str()
        .unwrap()
        .contains("not an open planner"));
    assert!(json("bad_object")["error"]
        .as_str()
        .unwrap()
        .contains("unknown object `nut`"));
    assert!(json("bad_pose")["error"]
        .as_str()
        .unwrap()
        .contains("start x = NaN is not finite"));
    assert_eq!(json("null_planner")["error"], "planner is NULL");
    assert_eq!(json("null_pose")["error"], "start is NULL");
    // Validated handles: use after close, a made-up handle and the old handle after a reopen are
    // errors; double close and double free did not abort the program (it went on printing).
    for label in ["after_close", "bogus_handle", "old_handle_after_reopen"] {
        let e = json(label)["error"]
            .as_str()
            .unwrap_or_else(|| panic!("{label}: {stdout}"))
            .to_string();
        assert!(e.contains("not an open planner"), "{label}: {e}");
    }
    assert!(stdout.contains("double_close survived"), "{stdout}");
    assert_eq!(json("reopened")["found"], true);
    let open = line("open_error");
    assert!(
        open.starts_with("null ")
            && open.contains("/nonexistent/regrasp.sqlite")
            && open.contains("cannot open"),
        "{open}"
    );
    assert_eq!(
        line("schema"),
        regrasp_query::store::schema::SCHEMA_VERSION.to_string()
    );
}

/// Every `#[no_mangle]` function of `src/ffi` is declared in the header.
#[test]
fn the_header_declares_every_exported_function() {
    let header = std::fs::read_to_string(manifest().join("include/regrasp.h")).unwrap();
    let mut names = Vec::new();
    for entry in std::fs::read_dir(manifest().join("src/ffi")).unwrap() {
        let text = std::fs::read_to_string(entry.unwrap().path()).unwrap();
        let mut exported = false;
        for l in text.lines().map(str::trim) {
            if l.starts_with("#[no_mangle]") || l.starts_with("#[unsafe(no_mangle)]") {
                exported = true;
            } else if exported && l.contains("extern \"C\" fn ") {
                let name = l
                    .split("fn ")
                    .nth(1)
                    .unwrap()
                    .split('(')
                    .next()
                    .unwrap()
                    .trim()
                    .to_string();
                names.push(name);
                exported = false;
            }
        }
    }
    assert!(names.len() >= 5, "{names:?}");
    for n in &names {
        assert!(
            header.contains(&format!("{n}(")),
            "{n} is exported but not declared in include/regrasp.h"
        );
    }
    assert!(Path::new(&manifest().join("tests/c/plan.c")).is_file());
}
