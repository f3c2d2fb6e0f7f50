//! Tasks as a cell states them, on the fixture: measured start poses snap to their resting pose
//! (or are refused naming the nearest), free goal poses give plans that the independent checker
//! passes, and a set of goals gives the best of the plans to each.

mod support;

use regrasp_query::check::{CheckTask, Goal, PlanChecker};
use regrasp_query::ids::PlacementId;
use regrasp_query::math::{pose_xyz_yaw, Pose, Vector3};
use regrasp_query::plan::Plan;
use regrasp_query::planner::{PlanRequest, Planner, QueryError, TablePose};
use regrasp_query::rng::SplitMix64;
use regrasp_query::support::SupportSet;
use regrasp_query::task::{GoalPose, StartPose, Task, Tolerance};
use support::fixture::{self, ON_MINUS_X, ON_MINUS_Y, ON_PLUS_X, UPRIGHT, UPSIDE_DOWN};

fn table(p: u32, x: f64, y: f64, yaw: f64) -> TablePose {
    TablePose {
        placement: PlacementId(p),
        x,
        y,
        yaw,
    }
}

fn task(supports: &str, k: u32, start: StartPose, goals: Vec<GoalPose>) -> Task {
    Task {
        object: "bar".into(),
        supports: SupportSet::from_name(supports).unwrap(),
        k,
        start,
        goals,
        tolerance: Tolerance::default(),
    }
}

/// The world pose of a table pose of the fixture's bar.
fn world(p: &TablePose) -> Pose {
    p.world_t_object(&fixture::plane_placements()[p.placement.0 as usize])
}

/// A seeded perturbation: a turn of at most `deg` about a random axis through the part's centre
/// and a shift of at most `mm` in a random direction.
fn perturb(rng: &mut SplitMix64, pose: &Pose, deg: f64, mm: f64) -> Pose {
    let mut unit = || {
        let v = Vector3::new(
            rng.next_f64() * 2.0 - 1.0,
            rng.next_f64() * 2.0 - 1.0,
            rng.next_f64() * 2.0 - 1.0,
        );
        if v.norm() < 1e-3 {
            Vector3::z()
        } else {
            v.normalize()
        }
    };
    let (axis, dir) = (unit(), unit());
    let (angle, shift) = (
        rng.next_f64() * deg.to_radians(),
        rng.next_f64() * mm * 1e-3,
    );
    let centre = pose.translation.vector;
    Pose::translation(centre.x, centre.y, centre.z)
        * Pose::rotation(axis * angle)
        * Pose::translation(-centre.x, -centre.y, -centre.z)
        * Pose::translation(dir.x * shift, dir.y * shift, dir.z * shift)
        * pose
}

/// Checks a task's plan (every task here is at k = 0) with the independent checker, from the
/// start the plan says it understood to `goal`.
fn checked(checker: &PlanChecker, plan: &Plan, goal: Goal, supports: &str) {
    let start = plan
        .start_end
        .as_ref()
        .expect("a task plan says how its start was understood");
    let [x, y, yaw] = start.table_pose.unwrap();
    let task = CheckTask {
        object: "bar".into(),
        supports: SupportSet::from_name(supports).unwrap(),
        k: 0,
        start: table(start.placement.unwrap(), x, y, yaw),
        goal,
    };
    if let Err(e) = checker.check_task(&task, plan) {
        panic!("plan fails the checker: {e}\n{}", plan.to_json_pretty());
    }
}

#[test]
fn measured_start_poses_snap_to_their_resting_pose_and_plan_as_it() {
    let (_dir, f) = fixture::current();
    let mut p = Planner::open(&f.path, &fixture::cell_path()).unwrap();
    let checker = PlanChecker::open(&f.path, &fixture::cell()).unwrap();
    let mut rng = SplitMix64(21);
    let goal = table(UPRIGHT, 0.5, 0.0, 0.0);
    let mut found = 0;
    for placement in [UPRIGHT, UPSIDE_DOWN, ON_MINUS_X, ON_PLUS_X, ON_MINUS_Y, 5] {
        for trial in 0..20 {
            let truth = table(
                placement,
                0.4 + 0.01 * trial as f64,
                -0.1,
                -3.0 + 0.3 * trial as f64,
            );
            let measured = perturb(&mut rng, &world(&truth), 2.0, 2.0);
            let plan = p
                .plan_task(&task(
                    "plane+gripper",
                    0,
                    StartPose::Measured(measured),
                    vec![GoalPose::Table(goal)],
                ))
                .unwrap();
            let s = plan.start_end.as_ref().unwrap();
            assert_eq!(s.placement, Some(placement), "trial {trial}");
            let [x, y, yaw] = s.table_pose.unwrap();
            // 2 mm of shift and 2 deg of turn move the box centre by no more than 2 mm plus the
            // turn's lever arm; the yaw error is at most the turn.
            assert!(
                (x - truth.x).hypot(y - truth.y) < 0.004,
                "{s:?} vs {truth:?}"
            );
            let dyaw = (yaw - truth.yaw + std::f64::consts::PI)
                .rem_euclid(2.0 * std::f64::consts::PI)
                - std::f64::consts::PI;
            assert!(
                dyaw.abs() <= 2.0f64.to_radians() + 1e-9,
                "yaw {yaw} vs {}",
                truth.yaw
            );
            assert!(
                s.snap_angle.unwrap() <= 2.0f64.to_radians() + 1e-9
                    && s.snap_height.unwrap().abs() < 0.005
            );
            // The snapped start plans as the true pose does (the same placement, within 4 mm and 2 deg).
            let truth_plan = p
                .plan(&PlanRequest {
                    object: "bar".into(),
                    supports: SupportSet::from_name("plane+gripper").unwrap(),
                    k: 0,
                    start: truth,
                    goal,
                })
                .unwrap();
            assert_eq!(
                plan.regrasps, truth_plan.regrasps,
                "trial {trial} of placement {placement}"
            );
            if plan.found {
                found += 1;
                checked(&checker, &plan, Goal::Table(goal), "plane+gripper");
            }
        }
    }
    assert_eq!(found, 120, "every start of the fixture reaches the goal");
    // A 10 degree tilt is no resting pose: refused, naming the placement it is nearest.
    let truth = table(ON_MINUS_X, 0.5, 0.0, 0.4);
    let tilted = Pose::rotation(Vector3::y() * 10f64.to_radians()) * world(&truth);
    let e = p
        .plan_task(&task(
            "plane",
            0,
            StartPose::Measured(tilted),
            vec![GoalPose::Table(goal)],
        ))
        .unwrap_err();
    match &e {
        QueryError::NotResting {
            nearest: Some(n), ..
        } => {
            assert_eq!(n.placement, PlacementId(ON_MINUS_X));
            assert!((n.angle.to_degrees() - 10.0).abs() < 1e-6, "{n}");
        }
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("not a resting pose within 5.0 deg and 5.0 mm: the nearest is plane placement 2, 10.0 deg"), "{e}");
}

#[test]
fn a_free_goal_held_upright_above_the_table_is_planned_and_checked() {
    let (_dir, f) = fixture::current();
    let mut p = Planner::open(&f.path, &fixture::cell_path()).unwrap();
    let checker = PlanChecker::open(&f.path, &fixture::cell()).unwrap();
    let station = fixture::cell().station.position;
    // The bar upright, its foot 0.2 m above the table, beside the station (as in a machine's chuck).
    let upright = fixture::plane_placements()[UPRIGHT as usize];
    let free = Pose::translation(0.0, 0.0, 0.2)
        * pose_xyz_yaw(station[0] + 0.25, station[1] + 0.1, 0.0, 0.5)
        * upright;
    let mut found = 0;
    for supports in ["plane", "plane+pin", "plane+gripper", "plane+pin+gripper"] {
        for (placement, x, y, yaw) in [
            (UPRIGHT, 0.5, 0.0, 0.0),
            (ON_MINUS_X, 0.45, 0.2, 1.0),
            (UPSIDE_DOWN, 0.6, -0.2, -2.0),
        ] {
            let plan = p
                .plan_task(&task(
                    supports,
                    0,
                    StartPose::Table(table(placement, x, y, yaw)),
                    vec![GoalPose::Pose(free)],
                ))
                .unwrap();
            if !plan.found {
                continue;
            }
            found += 1;
            let last = plan.steps.last().unwrap();
            assert_eq!(
                (last.support.as_str(), last.placement, last.node),
                ("goal", None, None)
            );
            let g = plan.goal_choice.as_ref().unwrap();
            assert_eq!(
                (g.index, g.candidates, g.end.placement, g.end.table_pose),
                (0, 1, None, None)
            );
            checked(&checker, &plan, Goal::Free(free), supports);
        }
    }
    assert_eq!(
        found, 12,
        "every start of the fixture reaches the free goal"
    );
    // A pose inside the table is neither resting nor free: refused, naming the nearest.
    let sunk = Pose::translation(0.0, 0.0, -0.03) * world(&table(ON_MINUS_X, 0.5, 0.0, 0.0));
    let e = p
        .plan_task(&task(
            "plane",
            0,
            StartPose::Table(table(UPRIGHT, 0.5, 0.0, 0.0)),
            vec![GoalPose::Pose(sunk)],
        ))
        .unwrap_err();
    assert!(
        matches!(&e, QueryError::GoalNotClear { nearest: Some(n), .. } if n.placement == PlacementId(ON_MINUS_X)),
        "{e}"
    );
    assert!(
        e.to_string()
            .contains("reaches 30.0 mm below the table top"),
        "{e}"
    );
    // A goal pose at rest on the table is that table pose.
    let rest = table(ON_PLUS_X, 0.55, 0.05, 0.7);
    let plan = p
        .plan_task(&task(
            "plane+gripper",
            0,
            StartPose::Table(table(UPRIGHT, 0.5, 0.0, 0.0)),
            vec![GoalPose::Pose(world(&rest))],
        ))
        .unwrap();
    let g = &plan.goal_choice.as_ref().expect("found").end;
    assert_eq!(g.placement, Some(ON_PLUS_X));
    let [x, y, yaw] = g.table_pose.unwrap();
    assert!(
        (x - rest.x).abs() < 1e-9 && (y - rest.y).abs() < 1e-9 && (yaw - rest.yaw).abs() < 1e-9,
        "{g:?}"
    );
}

#[test]
fn a_set_of_goals_gives_the_best_of_their_plans() {
    let (_dir, f) = fixture::current();
    let mut p = Planner::open(&f.path, &fixture::cell_path()).unwrap();
    let checker = PlanChecker::open(&f.path, &fixture::cell()).unwrap();
    let start = table(ON_MINUS_X, 0.7, 0.3, 0.0);
    let options = [
        table(ON_PLUS_X, 0.7, 0.3, 0.0),
        table(UPRIGHT, 1.15, 0.9, 0.0),
        table(ON_MINUS_Y, 0.6, 0.2, 1.0),
        table(ON_MINUS_X, 0.5, 0.1, 2.0),
    ];
    for supports in ["plane", "plane+gripper"] {
        let alone: Vec<Plan> = options
            .iter()
            .map(|g| {
                p.plan(&PlanRequest {
                    object: "bar".into(),
                    supports: SupportSet::from_name(supports).unwrap(),
                    k: 0,
                    start,
                    goal: *g,
                })
                .unwrap()
            })
            .collect();
        let key = |pl: &Plan| {
            pl.regrasps
                .map(|r| (r, pl.branch_changes.unwrap(), pl.joint_travel.unwrap()))
        };
        let best = (0..alone.len())
            .filter(|&i| alone[i].found)
            .min_by(|&a, &b| key(&alone[a]).partial_cmp(&key(&alone[b])).unwrap())
            .unwrap();
        let set = p
            .plan_task(&task(
                supports,
                0,
                StartPose::Table(start),
                options.iter().map(|g| GoalPose::Table(*g)).collect(),
            ))
            .unwrap();
        let choice = set.goal_choice.as_ref().unwrap();
        assert_eq!(
            (choice.index, choice.candidates),
            (best as u32, 4),
            "{supports}"
        );
        assert_eq!(key(&set), key(&alone[best]), "{supports}");
        assert_eq!(set.steps, alone[best].steps);
        let g = options[best];
        checked(&checker, &set, Goal::Table(g), supports);
    }
    // No goal reachable: the failure names each goal's reason.
    let far = [
        table(UPRIGHT, 1.15, 0.9, 0.0),
        table(ON_MINUS_X, 1.15, -0.9, 0.0),
    ];
    let none = p
        .plan_task(&task(
            "plane",
            0,
            StartPose::Table(start),
            far.iter().map(|g| GoalPose::Table(*g)).collect(),
        ))
        .unwrap();
    assert!(!none.found && none.goal_choice.is_none());
    let reason = none.reason.unwrap();
    assert!(
        reason.starts_with("no plan to any of the 2 goal poses (goal pose 0: goal unreachable"),
        "{reason}"
    );
}

#[test]
fn a_yaw_range_goal_takes_its_best_sample_and_a_single_goal_plans_as_the_request() {
    let (_dir, f) = fixture::current();
    let mut p = Planner::open(&f.path, &fixture::cell_path()).unwrap();
    let checker = PlanChecker::open(&f.path, &fixture::cell()).unwrap();
    let start = table(ON_MINUS_X, 0.45, 0.2, 0.3);
    let range = GoalPose::YawRange {
        placement: PlacementId(ON_MINUS_Y),
        x: 0.5,
        y: -0.1,
        from: -1.0,
        to: 1.0,
        step: 0.25,
    };
    let samples = range.expand();
    assert_eq!(samples.len(), 9);
    let set = p
        .plan_task(&task(
            "plane+gripper",
            0,
            StartPose::Table(start),
            vec![range],
        ))
        .unwrap();
    let choice = set
        .goal_choice
        .as_ref()
        .unwrap_or_else(|| panic!("{}", set.to_json_pretty()));
    assert_eq!((choice.index, choice.candidates), (0, 9));
    let [x, y, yaw] = choice.end.table_pose.unwrap();
    assert!(
        samples.contains(&GoalPose::Table(table(ON_MINUS_Y, x, y, yaw))),
        "{yaw}"
    );
    for g in &samples {
        let GoalPose::Table(g) = g else {
            unreachable!()
        };
        let alone = p
            .plan(&PlanRequest {
                object: "bar".into(),
                supports: SupportSet::from_name("plane+gripper").unwrap(),
                k: 0,
                start,
                goal: *g,
            })
            .unwrap();
        assert!(
            alone.regrasps.is_none_or(|r| r >= set.regrasps.unwrap()),
            "yaw {}: {:?} < {:?}",
            g.yaw,
            alone.regrasps,
            set.regrasps
        );
    }
    checked(
        &checker,
        &set,
        Goal::Table(table(ON_MINUS_Y, x, y, yaw)),
        "plane+gripper",
    );
    // One table goal: plan_task and plan give the same plan.
    let goal = table(UPRIGHT, 0.55, -0.15, 1.0);
    let req = PlanRequest {
        object: "bar".into(),
        supports: SupportSet::from_name("plane+gripper").unwrap(),
        k: 0,
        start,
        goal,
    };
    let a = p.plan(&req).unwrap();
    let b = p.plan_task(&Task::of_request(&req)).unwrap();
    assert_eq!(
        (a.found, &a.steps, a.regrasps, a.reason_code),
        (b.found, &b.steps, b.regrasps, b.reason_code)
    );
    assert!(a.start_end.is_none() && b.start_end.is_some());
}

#[test]
fn the_example_task_files_read() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/tasks");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "json") {
            let t = Task::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
            assert!(
                !t.goals.is_empty() && t.object == "el",
                "{}",
                path.display()
            );
            n += 1;
        }
    }
    assert!(n >= 2, "{n} example tasks in {}", dir.display());
}
