//! Unit tests of the export on a hand-made plan in the reference cell.

use super::*;

fn cell() -> Cell {
    Cell::from_file(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/cells/default.toml"),
    )
    .unwrap()
}

/// A pick at one spot and a place at another, from forward kinematics of hand-picked joints.
fn plan(cell: &Cell) -> Plan {
    let arm = Arm::from_model(&cell.robot).unwrap();
    let tcp = |q: &[f64; 6]| crate::math::pose_to_rows(&(arm.fk(q) * cell.gripper.flange_t_tcp()));
    let step = |action, q: [f64; 6]| {
        let approach = [q[0], q[1] - 0.1, q[2], q[3], q[4] + 0.1, q[5]];
        let lift = [q[0], q[1] - 0.15, q[2] + 0.05, q[3], q[4] + 0.1, q[5]];
        Step {
            action,
            support: "start".into(),
            placement: Some(1),
            node: None,
            grasp: 3,
            object_pose: tcp(&q),
            tcp_pose: tcp(&q),
            jaw_width: 0.03,
            joints: q,
            approach_joints: approach,
            lift_joints: lift,
            branch: 0,
            duration_s: None,
        }
    };
    Plan {
        found: true,
        object: "bar".into(),
        supports: "plane".into(),
        k: 0,
        regrasps: Some(0),
        branch_changes: Some(0),
        joint_travel: Some(1.0),
        ..Plan::found_for_test(vec![
            step(Action::Pick, [0.2, 0.5, 0.1, 0.3, 0.9, -0.4]),
            step(Action::Place, [-0.6, 0.4, 0.2, -0.2, 1.0, 2.0]),
        ])
    }
}

#[test]
fn the_trajectory_follows_the_documented_segments_and_timing() {
    let cell = cell();
    let p = plan(&cell);
    let s = MotionSettings::defaults(cell.gripper.base_z);
    let t = trajectory_with(&p, &cell, s.clone()).unwrap();
    let names: Vec<&str> = t.waypoints.iter().map(|w| w.segment.name()).collect();
    assert_eq!(
        names,
        [
            "home", "open", "transit", "approach", "close", "lift", "transit", "lower", "open",
            "retreat", "transit"
        ]
    );
    assert_eq!(t.waypoints[0].time, 0.0);
    // The first transit: home to the pick's approach joints, the slowest joint at a quarter of
    // its speed, rounded up to a millisecond.
    let (a, b) = (&t.waypoints[1], &t.waypoints[2]);
    let expected = millis(s.joint_move_s(&a.joints, &b.joints)) as f64 / 1000.0;
    assert!(
        (b.time - a.time - expected).abs() < 1e-9,
        "{} {} {expected}",
        a.time,
        b.time
    );
    // Gripper segments take the fixed time; the gripper opens at home to the first pick's
    // pre-grasp width (so no second opening at its approach); the close narrows to the jaw width.
    assert!((t.waypoints[1].time - s.gripper_s).abs() < 1e-9);
    assert!((t.waypoints[1].gripper_width - cell.gripper.open_width(0.03)).abs() < 1e-15);
    assert_eq!(t.waypoints[4].gripper_width, 0.03);
    assert!((t.waypoints[3].gripper_width - cell.gripper.open_width(0.03)).abs() < 1e-15);
    assert!(t.waypoints.windows(2).all(|w| w[1].time > w[0].time));
    assert_eq!(t.waypoints[3].joints, p.steps[0].joints);
    assert_eq!(t.waypoints[7].joints, p.steps[1].joints);
    assert!(
        !t.transits_checked,
        "a plan without transits gets the warning"
    );
}

#[test]
fn bad_plans_are_refused_naming_the_step_and_value() {
    let cell = cell();
    let mut p = plan(&cell);
    p.steps[1].lift_joints[4] = 2.5;
    let e = trajectory(&p, &cell).unwrap_err().to_string();
    assert!(e.starts_with("step 2 (place at start): lift joint 5 = 143.2394 deg is outside the robot's limits [-115.0000, 115.0000]"), "{e}");
    let mut p = plan(&cell);
    p.steps[0].joints[0] += 0.01;
    let e = trajectory(&p, &cell).unwrap_err();
    assert!(
        matches!(e, ExportError::CellMismatch { step: 1, .. }),
        "{e}"
    );
    let mut p = plan(&cell);
    p.steps.pop();
    assert!(matches!(
        trajectory(&p, &cell).unwrap_err(),
        ExportError::BadSequence { step: 2, .. }
    ));
    let mut p = plan(&cell);
    p.steps[1].jaw_width = 0.2;
    assert!(trajectory(&p, &cell)
        .unwrap_err()
        .to_string()
        .contains("jaw width 0.2 m is outside the gripper's stroke"));
    let p = Plan {
        found: false,
        reason: Some("graph disconnected".into()),
        steps: vec![],
        ..plan(&cell)
    };
    assert_eq!(
        trajectory(&p, &cell).unwrap_err().to_string(),
        "the plan was not found (graph disconnected): there is nothing to export"
    );
}

#[test]
fn names_are_rapid_identifiers() {
    for ok in ["Regrasp", "r", "plan_el_2", &"a".repeat(32)] {
        rapid::check_name(ok).unwrap();
    }
    for (bad, why) in [
        ("", "empty"),
        (&"a".repeat(33) as &str, "at most 32"),
        ("3t", "start with a letter"),
        ("my-plan", "'-'"),
        ("../x", "start with a letter"),
        ("module", "reserved"),
        ("MAIN", "`main`"),
        ("tregrasp", "`tRegrasp`"),
        ("j001_home", "target name"),
    ] {
        let e = rapid::check_name(bad).unwrap_err().to_string();
        assert!(e.contains(why), "{bad}: {e}");
    }
}

#[test]
fn quadrants_follow_abb_numbering() {
    use rapid::quadrant;
    let d = f64::to_radians;
    assert_eq!(
        [
            quadrant(d(0.0)),
            quadrant(d(89.9)),
            quadrant(d(90.0)),
            quadrant(d(-0.1)),
            quadrant(d(-90.1)),
            quadrant(d(400.0))
        ],
        [0, 0, 1, -1, -2, 4]
    );
}

#[test]
fn motion_files_override_defaults_and_bad_values_are_named() {
    let dir = std::env::temp_dir().join(format!("regrasp-export-unit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut c = cell();
    c.robot_path = dir.join("arm.toml");
    c.gripper_path = dir.join("hand.toml");
    assert_eq!(
        MotionSettings::for_cell(&c).unwrap(),
        MotionSettings::defaults(c.gripper.base_z)
    );
    std::fs::write(
        dir.join("arm.motion.toml"),
        "[motion]\nspeed_fraction = 0.5\n",
    )
    .unwrap();
    std::fs::write(dir.join("hand.motion.toml"), "[motion]\nmass = 1.2\n").unwrap();
    let s = MotionSettings::for_cell(&c).unwrap();
    assert_eq!(
        (
            s.speed_fraction,
            s.gripper_mass,
            s.linear_speed,
            s.sources.len()
        ),
        (0.5, 1.2, DEFAULT_LINEAR, 2)
    );
    std::fs::write(
        dir.join("arm.motion.toml"),
        "[motion]\nspeed_fraction = 1.5\n",
    )
    .unwrap();
    let e = MotionSettings::for_cell(&c).unwrap_err().to_string();
    assert!(
        e.contains("arm.motion.toml: field `motion.speed_fraction` = 1.5: must be within (0, 1]"),
        "{e}"
    );
    std::fs::write(
        dir.join("arm.motion.toml"),
        "[motion]\naxis_accel_deg_s2 = [800, 800, 0, 1, 1, 1]\n",
    )
    .unwrap();
    let e = MotionSettings::for_cell(&c).unwrap_err().to_string();
    assert!(
        e.contains("field `motion.axis_accel_deg_s2[2]` = 0: must be within (0, 100000]"),
        "{e}"
    );
    std::fs::write(dir.join("arm.motion.toml"), "[motion]\nspeed = 1\n").unwrap();
    assert!(MotionSettings::for_cell(&c)
        .unwrap_err()
        .to_string()
        .contains("unknown field `speed`"));
    std::fs::remove_dir_all(&dir).unwrap();
}

const DEFAULT_LINEAR: f64 = settings::DEFAULT_LINEAR_SPEED;

/// The committed motion files state the defaults (so a reader of the files sees the figures used).
#[test]
fn the_committed_motion_files_give_the_defaults() {
    let c = cell();
    let mut s = MotionSettings::for_cell(&c).unwrap();
    assert_eq!(s.sources.len(), 2, "{:?}", s.sources);
    s.sources.clear();
    let d = MotionSettings::defaults(c.gripper.base_z);
    for i in 0..6 {
        assert!((s.axis_speed[i] - d.axis_speed[i]).abs() < 1e-12);
        assert!((s.axis_accel[i] - d.axis_accel[i]).abs() < 1e-12);
    }
    (s.axis_speed, s.axis_accel) = (d.axis_speed, d.axis_accel);
    assert_eq!(s, d);
}
