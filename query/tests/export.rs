//! Exporting plans for the controller, on the fixture: the trajectory's properties, the CSV and
//! JSON read back, and the RAPID module read back by an independent reader
//! (`export_support/rapid_reader.rs`): every jointtarget equals the plan's joints in degrees to
//! the printed precision, every robtarget the forward kinematics of the trajectory's joints with
//! its configuration data derived from the arm's geometry, the moves and gripper calls in the
//! trajectory's order, and the structure the controller needs. Then the `query export` binary
//! end to end in a temporary folder.

#[path = "export_support/rapid_reader.rs"]
mod rapid_reader;
mod support;

use rapid_reader::{Instr, Module};
use regrasp_query::cell::Cell;
use regrasp_query::export::{self, ArmPose, Motion, Segment, Trajectory};
use regrasp_query::ids::{GraspSet, PlacementId};
use regrasp_query::kinematics::{Arm, ChainPoint};
use regrasp_query::plan::{Action, Plan};
use regrasp_query::planner::{PlanRequest, Planner, TablePose};
use regrasp_query::support::SupportSet;
use support::cli::{export_args, plan_args, query_stdin};
use support::fixture;

fn pose(p: u32, x: f64, y: f64, yaw: f64) -> TablePose {
    TablePose {
        placement: PlacementId(p),
        x,
        y,
        yaw,
    }
}

/// Found plans with at least one regrasp on the fixture, over several tasks and support sets.
fn multi_step_plans(db: &std::path::Path) -> Vec<Plan> {
    let mut p = Planner::open(db, &fixture::cell_path()).unwrap();
    let places = [0, 1, 2, 3, 4, 5];
    let spots = [(0.5, 0.1, 0.0), (0.4, 0.25, -1.2), (0.65, -0.3, 2.5)];
    let mut out = Vec::new();
    for supports in ["plane+gripper", "plane+pin+gripper"] {
        for (i, &a) in places.iter().enumerate() {
            for (j, &b) in places.iter().enumerate() {
                let (x, y, yaw) = spots[(i + j) % spots.len()];
                let r = PlanRequest {
                    object: "bar".into(),
                    supports: SupportSet::from_name(supports).unwrap(),
                    k: 0,
                    start: pose(a, x, y, yaw),
                    goal: pose(b, x, y, -yaw),
                };
                let plan = p.plan(&r).unwrap();
                if plan.found && plan.regrasps.unwrap() >= 1 {
                    out.push(plan);
                }
            }
        }
    }
    out
}

/// The configuration data of joints from the arm's geometry (not `Branch`): quadrants of axes
/// 1, 4, 6; cfx = 4 (wrist centre behind axis 1) + 2 (behind the lower arm) + 1 (axis 5 < 0).
fn confdata_from_geometry(arm: &Arm, q: &[f64; 6]) -> [i32; 4] {
    let quadrant = |deg: f64| (deg / 90.0).floor() as i32;
    let d = q.map(f64::to_degrees);
    let c = arm.chain_points(q);
    let (s1, c1) = q[0].sin_cos();
    // The arm plane: r along J1's facing direction, z up.
    let plane = |p: regrasp_query::math::Point3| (p.x * c1 + p.y * s1, p.z);
    let (w, sh, el) = (
        plane(c.get(ChainPoint::Wrist)),
        plane(c.get(ChainPoint::Shoulder)),
        plane(c.get(ChainPoint::Elbow)),
    );
    let behind_axis1 = w.0 < 0.0;
    // In front of the lower arm (shoulder -> elbow) is the side the forward reach of the zero
    // configuration is on: there the lower arm points up and the wrist centre lies at +r.
    let cross = (el.0 - sh.0) * (w.1 - sh.1) - (el.1 - sh.1) * (w.0 - sh.0);
    let behind_lower_arm = cross > 0.0;
    let cfx = 4 * behind_axis1 as i32 + 2 * behind_lower_arm as i32 + (q[4] < 0.0) as i32;
    [quadrant(d[0]), quadrant(d[3]), quadrant(d[5]), cfx]
}

/// Checks the module against the trajectory and the plan; returns the number of moves.
fn check_round_trip(m: &Module, t: &Trajectory, plan: &Plan, cell: &Cell) -> usize {
    let arm = Arm::from_model(&cell.robot).unwrap();
    let body: Vec<&Instr> = m
        .main
        .iter()
        .filter(|i| !matches!(i, Instr::Conf { .. }))
        .collect();
    assert_eq!(
        body.len(),
        t.waypoints.len(),
        "one instruction per waypoint"
    );
    let moves = body
        .iter()
        .filter(|i| matches!(i, Instr::MoveAbsJ { .. } | Instr::MoveL { .. }))
        .count();
    assert_eq!(
        moves,
        t.waypoints
            .iter()
            .filter(|w| w.segment.motion() != Motion::Gripper)
            .count()
    );
    let tool = &m.data["tRegrasp"];
    assert_eq!(
        (tool.storage.as_str(), tool.ty.as_str()),
        ("PERS", "tooldata")
    );
    let tv = tool.value.list();
    assert_eq!(
        tv[0],
        rapid_reader::Value::Bool(true),
        "the robot holds the tool"
    );
    assert!((tv[1].list()[0].nums()[2] - cell.gripper.tcp_offset * 1000.0).abs() < 5e-4);
    assert!(tv[2].list()[0].num() > 0.0, "a tool load needs a mass");
    let flange_t_tcp = cell.gripper.flange_t_tcp();
    for (i, (ins, w)) in body.iter().zip(&t.waypoints).enumerate() {
        let dt = if i == 0 {
            None
        } else {
            Some(w.time - t.waypoints[i - 1].time)
        };
        match (ins, w.segment) {
            (
                Instr::MoveAbsJ {
                    target, time, zone, ..
                },
                Segment::Home | Segment::Transit,
            ) => {
                let d = &m.data[target];
                assert_eq!(d.ty, "jointtarget", "{target}");
                let joints = d.value.list()[0].nums();
                assert_eq!(d.value.list()[1].nums(), vec![9e9; 6]);
                // Joint j of the module and of the plan, and its number in the message; indexing
                // (unlike a zip) also fails on a module with fewer than six joints.
                #[allow(clippy::needless_range_loop)]
                for j in 0..6 {
                    assert!(
                        (joints[j] - w.joints[j].to_degrees()).abs() <= 0.5e-4 + 1e-9,
                        "{target} joint {}: {} vs {}",
                        j + 1,
                        joints[j],
                        w.joints[j].to_degrees()
                    );
                }
                assert_eq!(
                    m.data[zone].value.list()[0],
                    rapid_reader::Value::Bool(true),
                    "a stop point"
                );
                match (time, dt) {
                    (Some(tt), Some(dt)) => assert!((tt - dt).abs() < 5e-4 + 1e-9),
                    (None, _) => assert_eq!(w.segment, Segment::Home),
                    (Some(_), None) => panic!("the first move has a time"),
                }
            }
            (
                Instr::MoveL {
                    target, time, wobj, ..
                },
                s,
            ) if s.motion() == Motion::Linear => {
                let d = &m.data[target];
                assert_eq!((d.ty.as_str(), wobj.as_str()), ("robtarget", "wobj0"));
                let v = d.value.list();
                let tcp = arm.fk(&w.joints) * flange_t_tcp;
                let p = v[0].nums();
                // Coordinate k of the module's position and of the TCP's; indexing (unlike a zip)
                // also fails on a position with fewer than three.
                #[allow(clippy::needless_range_loop)]
                for k in 0..3 {
                    assert!(
                        (p[k] - tcp.translation.vector[k] * 1000.0).abs() <= 0.5e-3 + 1e-9,
                        "{target} position"
                    );
                }
                let q = v[1].nums();
                let norm = q.iter().map(|x| x * x).sum::<f64>().sqrt();
                assert!(
                    (norm - 1.0).abs() < 1e-7,
                    "{target} quaternion not normalised: {norm}"
                );
                // The printed quaternion, normalised, within 3e-6 rad of the TCP's orientation.
                let mine = tcp.rotation.quaternion();
                let dot =
                    (q[0] * mine.w + q[1] * mine.i + q[2] * mine.j + q[3] * mine.k).abs() / norm;
                assert!(
                    dot > 1.0 - 1e-12,
                    "{target} orientation: {q:?} (w, x, y, z) vs {mine:?} (x, y, z, w)"
                );
                let cf: Vec<i32> = v[2].nums().iter().map(|x| *x as i32).collect();
                assert_eq!(
                    cf,
                    confdata_from_geometry(&arm, &w.joints),
                    "{target} confdata"
                );
                assert_eq!(v[3].nums(), vec![9e9; 6]);
                assert!((time.unwrap() - dt.unwrap()).abs() < 5e-4 + 1e-9);
            }
            (Instr::Call { name, arg }, Segment::Open | Segment::Close) => {
                assert_eq!(
                    name,
                    if w.segment == Segment::Open {
                        "GripperOpen"
                    } else {
                        "GripperClose"
                    }
                );
                assert!(
                    (arg - w.gripper_width * 1000.0).abs() <= 0.005 + 1e-9,
                    "{name} {arg}"
                );
            }
            (ins, s) => panic!("instruction {i}: {ins:?} for a {} waypoint", s.name()),
        }
        // Grasp configurations are the plan's.
        if let (Some(k), ArmPose::Grasp) = (w.step, w.pose) {
            assert_eq!(w.joints, plan.steps[k].joints);
        }
    }
    moves
}

fn check_trajectory(t: &Trajectory, plan: &Plan, cell: &Cell) {
    assert!(
        t.waypoints.windows(2).all(|w| w[1].time > w[0].time),
        "times strictly increase"
    );
    assert_eq!(t.waypoints[0].time, 0.0);
    for w in &t.waypoints {
        assert!(cell.robot.limits.contains(&w.joints), "{w:?}");
        assert!(
            w.gripper_width >= cell.gripper.stroke_min
                && w.gripper_width <= cell.gripper.stroke_max
        );
    }
    for (k, s) in plan.steps.iter().enumerate() {
        let at = |pose: ArmPose| {
            t.waypoints
                .iter()
                .filter(|w| w.step == Some(k) && w.pose == pose)
                .map(|w| w.joints)
                .collect::<Vec<_>>()
        };
        assert!(
            !at(ArmPose::Grasp).is_empty() && at(ArmPose::Grasp).iter().all(|q| *q == s.joints),
            "step {k}"
        );
        assert!(at(ArmPose::Approach)
            .iter()
            .all(|q| *q == s.approach_joints));
        assert!(at(ArmPose::Lift).iter().all(|q| *q == s.lift_joints));
        // The part is held from each pick's close to the next place's open.
        let close = t
            .waypoints
            .iter()
            .position(|w| w.step == Some(k) && w.segment == Segment::Close);
        assert_eq!(close.is_some(), s.action == Action::Pick);
        if let Some(c) = close {
            assert_eq!(t.waypoints[c].gripper_width, s.jaw_width);
            let open = t.waypoints[c..]
                .iter()
                .position(|w| w.segment == Segment::Open)
                .unwrap()
                + c;
            assert_eq!(t.waypoints[open].step, Some(k + 1));
            assert!(t.waypoints[c..open]
                .iter()
                .all(|w| w.gripper_width == s.jaw_width));
        }
    }
}

/// Reads the CSV back: comment lines, the header, one row a waypoint with the same numbers.
fn check_csv(text: &str, t: &Trajectory) {
    let mut lines = text.lines().skip_while(|l| l.starts_with('#'));
    assert!(text
        .lines()
        .take_while(|l| l.starts_with('#'))
        .any(|l| l.contains(t.transit_sentence())));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        header,
        [
            "time_s",
            "j1_rad",
            "j2_rad",
            "j3_rad",
            "j4_rad",
            "j5_rad",
            "j6_rad",
            "gripper_width_m",
            "action",
            "motion",
            "pose",
            "step"
        ]
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), t.waypoints.len());
    for (r, w) in rows.iter().zip(&t.waypoints) {
        assert_eq!(r.len(), header.len());
        let n = |i: usize| r[i].parse::<f64>().unwrap();
        assert_eq!(n(0), w.time);
        for j in 0..6 {
            assert_eq!(n(1 + j), w.joints[j]);
        }
        assert_eq!(n(7), w.gripper_width);
        assert_eq!(Segment::from_name(r[8]), Some(w.segment));
        assert_eq!(r[9], w.segment.motion().name());
        assert_eq!(r[10], w.pose.name());
        assert_eq!(
            r[11],
            w.step.map(|s| (s + 1).to_string()).unwrap_or_default()
        );
    }
}

fn check_json(text: &str, t: &Trajectory) {
    let v: serde_json::Value = serde_json::from_str(text).unwrap();
    assert_eq!(
        (v["format"].as_str(), v["version"].as_u64()),
        (Some("regrasp-trajectory"), Some(1))
    );
    assert_eq!(v["warning"].as_str(), Some(t.transit_sentence()));
    let ws = v["waypoints"].as_array().unwrap();
    assert_eq!(ws.len(), t.waypoints.len());
    for (j, w) in ws.iter().zip(&t.waypoints) {
        // serde_json's reader (without its float_roundtrip feature) may round the last bit.
        let close = |a: f64, b: f64| (a - b).abs() <= 4.0 * f64::EPSILON * b.abs().max(1.0);
        assert!(close(j["time"].as_f64().unwrap(), w.time));
        let q: Vec<f64> = j["joints"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert!(
            (0..6).all(|i| close(q[i], w.joints[i])),
            "{q:?} {:?}",
            w.joints
        );
        assert_eq!(j["action"].as_str(), Some(w.segment.name()));
    }
}

#[test]
fn multi_step_plans_export_to_trajectories_and_rapid_that_read_back() {
    let (_dir, f) = fixture::current();
    let cell = fixture::cell();
    let plans = multi_step_plans(&f.path);
    assert!(plans.len() >= 10, "only {} multi-step plans", plans.len());
    assert!(
        plans.iter().any(|p| p.steps.len() >= 6),
        "no plan with two regrasps"
    );
    let mut moves = 0;
    let mut linear_targets = 0;
    for plan in &plans {
        let t = export::trajectory(plan, &cell).unwrap();
        check_trajectory(&t, plan, &cell);
        check_csv(&t.to_csv(), &t);
        check_json(&t.to_json(), &t);
        let text = export::rapid(plan, &cell, "RegraspTest").unwrap();
        let m = rapid_reader::read(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(m.name, "RegraspTest");
        moves += check_round_trip(&m, &t, plan, &cell);
        linear_targets += m.data.values().filter(|d| d.ty == "robtarget").count();
        // A pick is transit, approach, close, lift; a place transit, lower, retreat; the start
        // home and the return home; plus every opening (at the start, each place, and each pick
        // whose pre-grasp width the gripper is not at already) and the checked transits'
        // interior waypoints.
        assert!(t.transits_checked);
        let opens = t
            .waypoints
            .iter()
            .filter(|w| w.segment == Segment::Open)
            .count();
        assert!(opens > plan.steps.len() / 2);
        let vias: usize = plan.transits.iter().map(|t| t.waypoints.len() - 2).sum();
        assert_eq!(
            t.waypoints
                .iter()
                .filter(|w| w.pose == ArmPose::Via)
                .count(),
            vias
        );
        assert_eq!(
            t.waypoints.len(),
            3 * plan.steps.len() + plan.steps.len() / 2 + 2 + opens + vias
        );
    }
    assert!(
        moves > 100 && linear_targets > 50,
        "{moves} {linear_targets}"
    );
}

#[test]
fn the_structure_check_catches_what_the_controller_refuses() {
    let (_dir, f) = fixture::current();
    let cell = fixture::cell();
    let plan = multi_step_plans(&f.path).remove(0);
    let text = export::rapid(&plan, &cell, "Good").unwrap();
    rapid_reader::read(&text).unwrap();
    // The reader is not vacuous: each defect the controller refuses is found.
    let first_move = text
        .lines()
        .find(|l| l.trim_start().starts_with("MoveL"))
        .unwrap();
    for (broken, why) in [
        (text.replacen("ENDPROC", "", 1), "PROC main is not closed"),
        (
            text.replacen("    ENDPROC\n", "    ENDPROC\n    PROC other()\n", 1),
            "PROC other is not closed",
        ),
        (text.replace("ENDMODULE", ""), "no ENDMODULE"),
        (
            text.replacen(first_move, &first_move.replace(';', ""), 1),
            "not terminated",
        ),
        (
            text.replacen("MODULE Good", "MODULE Good\nMODULE Other", 1),
            "a second MODULE",
        ),
        (
            text.replacen("tRegrasp :=", "tRegrasp_with_a_name_longer_than_32 :=", 1),
            "is not a RAPID identifier",
        ),
        (
            text.replacen("tRegrasp :=", "tOther :=", 1),
            "`tRegrasp` is used in main but not declared",
        ),
        (
            text.replacen(
                "zRegraspStop :=",
                "zregraspstop := [TRUE,0,0,0,0,0,0];\n    LOCAL CONST zonedata ZREGRASPSTOP :=",
                1,
            ),
            "declared twice",
        ),
        (
            text.replacen("MODULE Good", "MODULE 9Good", 1),
            "not a RAPID identifier",
        ),
    ] {
        let e = rapid_reader::read(&broken).unwrap_err();
        assert!(e.contains(why), "{why}: {e}");
    }
}

#[test]
fn refused_exports_name_the_step_and_value() {
    let (_dir, f) = fixture::current();
    let cell = fixture::cell();
    let mut plan = multi_step_plans(&f.path).remove(0);
    let e = export::rapid(&plan, &cell, "3t").unwrap_err().to_string();
    assert!(e.contains("name `3t`: must start with a letter"), "{e}");
    plan.steps[1].approach_joints[2] = -4.5;
    let e = export::trajectory(&plan, &cell).unwrap_err().to_string();
    assert!(e.starts_with("step 2 (place at "), "{e}");
    assert!(e.contains("approach joint 3 = -257.8310 deg is outside the robot's limits [-230.0000, 50.0000] deg"), "{e}");
    let not_found = Plan {
        found: false,
        reason: Some("start unreachable".into()),
        steps: vec![],
        ..plan
    };
    assert!(matches!(
        export::trajectory(&not_found, &cell),
        Err(export::ExportError::NotFound { .. })
    ));
}

#[test]
fn query_export_writes_the_three_files_atomically() {
    let (dir, f) = fixture::current();
    let db = f.path.to_str().unwrap();
    let cell_path = fixture::cell_path();
    let cell = cell_path.to_str().unwrap();
    let (code, plan_json, err) = query_stdin(
        &[
            &plan_args(db, cell)[..],
            &["--start", "2,0.5,0.1,0", "--goal", "4,0.5,0.1,0"],
        ]
        .concat(),
        None,
    );
    assert_eq!(code, 0, "{err}");
    let plan_file = dir.path().join("plan.json");
    std::fs::write(&plan_file, &plan_json).unwrap();
    let out = dir.path().join("robot/programs");
    let (code, stdout, err) = query_stdin(
        &[
            &export_args(plan_file.to_str().unwrap(), cell, out.to_str().unwrap())[..],
            &["--name", "BarDemo"],
        ]
        .concat(),
        None,
    );
    assert_eq!(code, 0, "{err}");
    // The plan came from the current planner: its transits were checked, and the export says so.
    assert!(
        err.contains("transit moves were collision-checked"),
        "{err}"
    );
    let files: Vec<&str> = stdout.lines().collect();
    assert_eq!(files.len(), 3, "{stdout}");
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(
        names,
        ["BarDemo.csv", "BarDemo.json", "BarDemo.mod"],
        "no temporary file is left"
    );
    let plan = export::plan_from_json(&plan_json).unwrap();
    let c = fixture::cell();
    let t = export::trajectory(&plan, &c).unwrap();
    check_csv(
        &std::fs::read_to_string(out.join("BarDemo.csv")).unwrap(),
        &t,
    );
    check_json(
        &std::fs::read_to_string(out.join("BarDemo.json")).unwrap(),
        &t,
    );
    let modtext = std::fs::read_to_string(out.join("BarDemo.mod")).unwrap();
    let m = rapid_reader::read(&modtext).unwrap();
    assert_eq!(m.name, "BarDemo");
    check_round_trip(&m, &t, &plan, &c);

    // From standard input with the default name; the same bytes as from the file.
    let out2 = dir.path().join("again");
    let (code, _, err) = query_stdin(
        &export_args("-", cell, out2.to_str().unwrap()),
        Some(&plan_json),
    );
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        std::fs::read_to_string(out2.join("Regrasp_bar.csv")).unwrap(),
        std::fs::read_to_string(out.join("BarDemo.csv")).unwrap()
    );

    // A bad name: exit 2, nothing written. A plan not found: exit 3. A step out of limits:
    // exit 1 naming it. A plan that is no plan: exit 1 naming the file.
    let out3 = dir.path().join("refused");
    let (code, _, err) = query_stdin(
        &[
            &export_args(plan_file.to_str().unwrap(), cell, out3.to_str().unwrap())[..],
            &["--name", "bad name"],
        ]
        .concat(),
        None,
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("name `bad name`"), "{err}");
    assert!(!out3.exists());
    let (_, not_found, _) = query_stdin(
        &[
            &plan_args(db, cell)[..],
            &["--start", "0,1.15,0.9,0", "--goal", "0,0.5,0,-1.0"],
        ]
        .concat(),
        None,
    );
    let (code, _, err) = query_stdin(
        &export_args("-", cell, out3.to_str().unwrap()),
        Some(&not_found),
    );
    assert_eq!(code, 3, "{err}");
    assert!(err.contains("the plan was not found"), "{err}");
    let mut v: serde_json::Value = serde_json::from_str(&plan_json).unwrap();
    v["steps"][2]["lift_joints"][0] = serde_json::json!(3.5);
    let (code, _, err) = query_stdin(
        &export_args("-", cell, out3.to_str().unwrap()),
        Some(&v.to_string()),
    );
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("step 3 (pick at ") && err.contains("lift joint 1 = 200.5352 deg"),
        "{err}"
    );
    let (code, _, err) = query_stdin(
        &export_args("-", cell, out3.to_str().unwrap()),
        Some("{\"found\": true}"),
    );
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("-: plan JSON: missing field"), "{err}");
    assert!(!out3.exists());
}

/// The writer's configuration data (from the IK branch) equals the one derived from the arm's
/// geometry on 20,000 seeded configurations within the limits, and the anchors of ABB's table.
#[test]
fn confdata_matches_the_arm_geometry() {
    let cell = fixture::cell();
    let arm = Arm::from_model(&cell.robot).unwrap();
    let d = f64::to_radians;
    assert_eq!(
        confdata_from_geometry(&arm, &[0.0, 0.0, 0.0, 0.0, d(30.0), 0.0]),
        [0, 0, 0, 0]
    );
    assert_eq!(
        confdata_from_geometry(&arm, &[0.0, 0.0, 0.0, 0.0, d(-30.0), 0.0]),
        [0, 0, 0, 1]
    );
    // The forearm bent back past the straight arm (q3 below -90 deg): wrist behind the lower arm.
    assert_eq!(
        confdata_from_geometry(&arm, &[0.0, d(60.0), d(-120.0), 0.0, d(30.0), 0.0]),
        [0, 0, 0, 2]
    );
    // The same bend upright: the wrist centre also behind axis 1.
    assert_eq!(
        confdata_from_geometry(&arm, &[0.0, 0.0, d(-120.0), 0.0, d(30.0), 0.0])[3],
        6
    );
    // Leaning far back with the forearm up: the wrist centre behind axis 1.
    assert_eq!(
        confdata_from_geometry(
            &arm,
            &[d(100.0), d(-80.0), d(-60.0), d(-100.0), d(30.0), d(200.0)]
        ),
        [1, -2, 2, 4]
    );
    let mut rng = regrasp_query::rng::SplitMix64::new(18);
    let (lo, hi) = (cell.robot.limits.min, cell.robot.limits.max);
    let mut seen = [0usize; 8];
    for _ in 0..20_000 {
        let q: [f64; 6] = std::array::from_fn(|i| lo[i] + (hi[i] - lo[i]) * rng.next_f64());
        let mine = export::rapid::confdata(&arm, &q);
        assert_eq!(mine, confdata_from_geometry(&arm, &q), "{q:?}");
        seen[mine[3] as usize] += 1;
    }
    assert!(seen.iter().all(|&n| n > 100), "{seen:?}");
}

/// On the pipeline's database (`data/regrasp.sqlite`, or `REGRASP_CHECK_DB`):
/// the demo plan (`make demo`) and the found plans of 40 seeded random tasks per object
/// (plane+gripper, k = 24) export and read back. Says so and checks nothing without a database.
#[test]
fn the_demo_plan_and_random_plans_on_the_pipeline_database_read_back() {
    let db: std::path::PathBuf = std::env::var("REGRASP_CHECK_DB")
        .map(Into::into)
        .unwrap_or_else(|_| {
            std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../data/regrasp.sqlite")
        });
    if !db.is_file() {
        eprintln!("export: {} is absent, nothing to check", db.display());
        return;
    }
    let cell = fixture::cell();
    let mut p = Planner::open(&db, &fixture::cell_path()).unwrap();
    let set = SupportSet::from_name("plane+gripper").unwrap();
    let demo = PlanRequest {
        object: "el".into(),
        supports: set,
        k: 24,
        start: pose(2, 0.5, 0.0, 0.0),
        goal: pose(3, 0.5, 0.0, 1.57),
    };
    let mut plans = vec![p.plan(&demo).unwrap()];
    assert!(plans[0].found, "the demo plan is found");
    for name in p
        .db()
        .object_names()
        .iter()
        .map(|s| s.to_string())
        .collect::<Vec<_>>()
    {
        let Ok(loaded) = p.db().graph(&name, set, GraspSet::Clustered(24)) else {
            continue;
        };
        for t in regrasp_query::planner::tasks::random_tasks(&cell.grid, &loaded.object, 40, 18) {
            let plan = p
                .plan(&PlanRequest {
                    object: name.clone(),
                    supports: set,
                    k: 24,
                    start: t.start,
                    goal: t.goal,
                })
                .unwrap();
            if plan.found {
                plans.push(plan);
            }
        }
    }
    let (mut moves, mut longest) = (0, 0.0f64);
    for plan in &plans {
        let t = export::trajectory(plan, &cell).unwrap();
        check_trajectory(&t, plan, &cell);
        check_csv(&t.to_csv(), &t);
        let text = export::rapid(plan, &cell, "RealData").unwrap();
        let m = rapid_reader::read(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
        moves += check_round_trip(&m, &t, plan, &cell);
        longest = longest.max(t.duration());
    }
    eprintln!(
        "export: {} plans from {}, {moves} moves read back, longest {longest:.1} s",
        plans.len(),
        db.display()
    );
}
