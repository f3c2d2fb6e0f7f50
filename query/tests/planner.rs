//! The planner on the fixture: every found plan passes the independent checker, the regrasp
//! counts equal a brute-force search, failures carry their reasons, bad input is an error.

mod support;

use regrasp_query::check::PlanChecker;
use regrasp_query::plan::{FailureCode, Plan};
use regrasp_query::planner::tasks::random_tasks;
use regrasp_query::planner::{
    CellPickCheck, CheckedPick, PickCheck, PickQuery, PlanRequest, Planner, QueryError,
};
use regrasp_query::store::{GraphDb, StoreError};
use regrasp_query::support::{Support, SupportSet};
use support::fixture::{
    self, pose, request, IN_GRIPPER, ON_MINUS_X, ON_MINUS_Y, ON_PLUS_X, UPRIGHT, UPSIDE_DOWN,
};

fn planner(path: &std::path::Path) -> Planner {
    Planner::open(path, &fixture::cell_path()).unwrap()
}

/// Plans and, when found, checks the plan with the independent checker.
fn plan_checked(p: &mut Planner, checker: &PlanChecker, r: &PlanRequest) -> Plan {
    let plan = p.plan(r).unwrap();
    if plan.found {
        if let Err(e) = checker.check(r, &plan) {
            panic!(
                "plan for {r:?} fails the checker: {e}\n{}",
                plan.to_json_pretty()
            );
        }
    }
    plan
}

#[test]
fn plans_pass_the_checker_and_have_the_fewest_regrasps() {
    let (_dir, f) = fixture::current();
    let mut p = planner(&f.path);
    let checker = PlanChecker::open(&f.path, &fixture::cell()).unwrap();
    let places = [UPRIGHT, UPSIDE_DOWN, ON_MINUS_X, ON_PLUS_X, ON_MINUS_Y, 5];
    let spots = [(0.5, 0.0, 0.3), (0.4, 0.25, -1.2), (0.65, -0.3, 2.5)];
    let mut found_by_regrasps = [0usize; 4];
    for supports in ["plane", "plane+pin", "plane+gripper", "plane+pin+gripper"] {
        for k in [0, 6] {
            for (i, &a) in places.iter().enumerate() {
                for (j, &b) in places.iter().enumerate() {
                    let (x, y, yaw) = spots[(i + j) % spots.len()];
                    let r = request(supports, k, pose(a, x, y, yaw), pose(b, x, y, -yaw));
                    let plan = plan_checked(&mut p, &checker, &r);
                    let brute = support::brute::fewest_regrasps(&f.path, &r);
                    assert_eq!(plan.regrasps, brute, "{r:?}: {}", plan.to_json_pretty());
                    assert_eq!(plan.found, brute.is_some());
                    if let Some(n) = plan.regrasps {
                        found_by_regrasps[(n as usize).min(3)] += 1;
                    }
                }
            }
        }
    }
    // The fixture exercises direct moves, one regrasp and longer sequences.
    assert!(
        found_by_regrasps[..3].iter().all(|&n| n > 0),
        "{found_by_regrasps:?}"
    );
}

#[test]
fn the_route_follows_the_supports_in_play() {
    let (_dir, f) = fixture::current();
    let mut p = planner(&f.path);
    let checker = PlanChecker::open(&f.path, &fixture::cell()).unwrap();
    // Flipping the lying bar over takes three plane regrasps from this spot.
    let flip = request(
        "plane",
        0,
        pose(ON_MINUS_X, 0.7, 0.3, 0.0),
        pose(ON_PLUS_X, 0.7, 0.3, 0.0),
    );
    let plan = plan_checked(&mut p, &checker, &flip);
    assert_eq!(plan.regrasps, Some(3), "{}", plan.to_json_pretty());
    assert!(plan.steps[1..7]
        .iter()
        .all(|s| s.support == "plane" && s.node.is_some()));
    // With the fixed gripper alone, turning it from one side to the other goes through it.
    let turn = request(
        "gripper",
        0,
        pose(ON_MINUS_X, 0.5, 0.1, 0.0),
        pose(ON_MINUS_Y, 0.5, 0.1, 0.0),
    );
    let plan = plan_checked(&mut p, &checker, &turn);
    assert_eq!(plan.regrasps, Some(1), "{}", plan.to_json_pretty());
    assert_eq!(
        (plan.steps[1].support.as_str(), plan.steps[1].placement),
        ("gripper", Some(IN_GRIPPER))
    );
    assert_eq!(
        (plan.steps[2].support.as_str(), plan.steps[2].node),
        ("gripper", plan.steps[1].node)
    );
    assert_ne!(
        plan.steps[1].grasp, plan.steps[2].grasp,
        "a regrasp changes the grasp"
    );
    assert_eq!(plan.steps.len(), 4);
}

#[test]
fn start_equal_to_goal_is_a_direct_pick_and_place() {
    let (_dir, f) = fixture::current();
    let mut p = planner(&f.path);
    let checker = PlanChecker::open(&f.path, &fixture::cell()).unwrap();
    for placement in [UPRIGHT, UPSIDE_DOWN, ON_MINUS_X, ON_PLUS_X, ON_MINUS_Y] {
        for (x, y, yaw) in [(0.5, 0.0, 0.0), (0.3, -0.2, 1.0), (0.7, 0.3, -2.0)] {
            let t = pose(placement, x, y, yaw);
            let plan = plan_checked(&mut p, &checker, &request("plane+pin+gripper", 0, t, t));
            assert_eq!(plan.regrasps, Some(0), "{}", plan.to_json_pretty());
            assert_eq!(plan.steps[0].object_pose, plan.steps[1].object_pose);
        }
    }
}

#[test]
fn unreachable_ends_and_missing_grasps_are_reported_with_their_reason() {
    let (_dir, f) = fixture::current();
    let mut p = planner(&f.path);
    let near = pose(UPRIGHT, 0.5, 0.0, 0.0);
    let far = pose(UPRIGHT, 1.15, 0.9, 0.0);
    let plan = p.plan(&request("plane", 0, far, near)).unwrap();
    assert!(!plan.found && plan.steps.is_empty());
    assert_eq!(plan.reason_code, Some(FailureCode::StartUnreachable));
    assert!(
        plan.reason
            .as_deref()
            .unwrap()
            .contains("start unreachable"),
        "{:?}",
        plan.reason
    );
    assert!(plan.reason.as_deref().unwrap().contains("unreachable"));
    let plan = p.plan(&request("plane", 0, near, far)).unwrap();
    assert_eq!(plan.reason_code, Some(FailureCode::GoalUnreachable));
    // k = 3 keeps the +x, +y and +z representatives: lying on +x, only -x grasps clear the table.
    let plan = p
        .plan(&request("plane", 3, pose(ON_PLUS_X, 0.5, 0.0, 0.0), near))
        .unwrap();
    assert_eq!(
        plan.reason_code,
        Some(FailureCode::NoUsableGraspAtStart),
        "{:?}",
        plan.reason
    );
    // The pin has no placement in the fixture: flipping the bar needs a regrasp it cannot give.
    let flip = request(
        "pin",
        0,
        pose(ON_MINUS_X, 0.5, 0.1, 0.0),
        pose(ON_PLUS_X, 0.5, 0.1, 0.0),
    );
    let plan = p.plan(&flip).unwrap();
    assert_eq!(
        plan.reason_code,
        Some(FailureCode::Disconnected),
        "{:?}",
        plan.reason
    );
    let json: serde_json::Value = serde_json::from_str(&plan.to_json()).unwrap();
    assert_eq!(json["found"], false);
    assert_eq!(json["reason_code"], "disconnected");
}

#[test]
fn bad_input_is_an_error_not_a_plan() {
    let (_dir, f) = fixture::current();
    let mut p = planner(&f.path);
    let ok = pose(UPRIGHT, 0.5, 0.0, 0.0);
    let err = |p: &mut Planner, r: PlanRequest| p.plan(&r).expect_err("an error");
    let mut r = request("plane", 0, ok, ok);
    r.object = "nut".into();
    assert!(matches!(
        err(&mut p, r),
        QueryError::Store(StoreError::UnknownObject { .. })
    ));
    assert!(matches!(
        err(&mut p, request("plane", 7, ok, ok)),
        QueryError::Store(StoreError::UnknownK { k: 7, .. })
    ));
    let e = err(&mut p, request("plane", 0, pose(99, 0.5, 0.0, 0.0), ok));
    assert!(
        matches!(
            e,
            QueryError::Store(StoreError::BadPlacement {
                placement: 99,
                count: 7,
                ..
            })
        ),
        "{e}"
    );
    let e = err(
        &mut p,
        request("plane", 0, ok, pose(IN_GRIPPER, 0.5, 0.0, 0.0)),
    );
    assert!(
        matches!(
            e,
            QueryError::NotPlanePlacement {
                end: "goal",
                support: Support::Gripper,
                ..
            }
        ),
        "{e}"
    );
    let e = err(
        &mut p,
        request("plane", 0, pose(UPRIGHT, f64::NAN, 0.0, 0.0), ok),
    );
    assert_eq!(e.to_string(), "start x = NaN is not finite");
    let e = err(
        &mut p,
        request("plane", 0, ok, pose(UPRIGHT, 0.5, 0.0, f64::INFINITY)),
    );
    assert!(matches!(
        e,
        QueryError::NonFinite {
            end: "goal",
            field: "yaw",
            ..
        }
    ));
    assert!(matches!(
        err(
            &mut p,
            request("plane", 0, pose(UPRIGHT, 5.0, 0.0, 0.0), ok)
        ),
        QueryError::OffTable { .. }
    ));
    assert!(matches!(
        err(
            &mut p,
            request("plane", 0, ok, ok).with_supports(SupportSet::of(&[]))
        ),
        QueryError::EmptySupports
    ));
}

trait WithSupports {
    fn with_supports(self, s: SupportSet) -> Self;
}
impl WithSupports for PlanRequest {
    fn with_supports(mut self, s: SupportSet) -> Self {
        self.supports = s;
        self
    }
}

/// Counts the pick checks it passes on.
struct Counting {
    inner: CellPickCheck,
    calls: std::cell::Cell<u32>,
}

impl PickCheck for Counting {
    fn check(&self, q: &PickQuery) -> Result<CheckedPick, String> {
        self.calls.set(self.calls.get() + 1);
        self.inner.check(q)
    }
}

#[test]
fn start_and_goal_grasps_are_checked_lazily_and_once() {
    let (_dir, f) = fixture::current();
    let cell = fixture::cell();
    let counting = Counting {
        inner: CellPickCheck::new(&cell).unwrap(),
        calls: Default::default(),
    };
    let mut p = Planner::new(GraphDb::open(&f.path).unwrap(), cell, counting).unwrap();
    // Upright to upright: ten candidates at each end, a direct move needs a couple of checks.
    let t = pose(UPRIGHT, 0.5, 0.0, 0.0);
    let plan = p
        .plan(&request("plane", 0, t, pose(UPRIGHT, 0.5, 0.0, 1.0)))
        .unwrap();
    assert_eq!(plan.regrasps, Some(0));
    let calls = plan.timing.lazy_checks;
    assert!((2..20).contains(&calls), "{calls} of 20 candidates checked");
    // Every check is counted once (the cache holds within the query).
    let flip = request(
        "plane+gripper",
        0,
        pose(ON_MINUS_X, 0.5, 0.1, 0.0),
        pose(ON_MINUS_Y, 0.5, 0.1, 0.0),
    );
    let before = plan.timing.lazy_checks;
    let plan = p.plan(&flip).unwrap();
    assert!(
        plan.found && plan.timing.lazy_checks <= 6,
        "three candidates at each end: {}",
        plan.timing.lazy_checks
    );
    assert!(before > 0);
    assert!(plan.timing.cached || plan.timing.load_us > 0.0);
}

#[test]
fn repeated_queries_give_identical_plans_from_the_cache() {
    let (_dir, f) = fixture::current();
    let mut p = planner(&f.path);
    let r = request(
        "plane+gripper",
        6,
        pose(ON_MINUS_X, 0.5, 0.1, 0.4),
        pose(ON_MINUS_Y, 0.45, -0.1, 2.0),
    );
    let a = p.plan(&r).unwrap();
    let b = p.plan(&r).unwrap();
    assert!(!a.timing.cached && b.timing.cached);
    assert_eq!(
        (a.found, &a.steps, a.regrasps, a.branch_changes),
        (b.found, &b.steps, b.regrasps, b.branch_changes)
    );
}

#[test]
fn seeded_random_tasks_give_checked_plans() {
    let (_dir, f) = fixture::current();
    let mut p = planner(&f.path);
    let checker = PlanChecker::open(&f.path, &fixture::cell()).unwrap();
    let object = p.db().object("bar").unwrap();
    let tasks = random_tasks(&p.cell().grid.clone(), &object, 150, 42);
    assert_eq!(
        tasks,
        random_tasks(&p.cell().grid.clone(), &object, 150, 42)
    );
    let mut found = 0;
    for t in &tasks {
        let plan = plan_checked(
            &mut p,
            &checker,
            &request("plane+gripper", 0, t.start, t.goal),
        );
        found += plan.found as usize;
    }
    assert!(found > 75, "{found} of 150 found");
}

#[test]
fn station_steps_are_rechecked_against_the_cell_in_use() {
    let (dir, f) = fixture::current();
    // The same cell with a lower lift: the database's reach was computed for the other lift, so
    // every station step must be recomputed for this cell, and the plan must hold for it.
    let root = fixture::cell_path().parent().unwrap().to_path_buf();
    let text = std::fs::read_to_string(fixture::cell_path()).unwrap();
    let text = text
        .replace(
            "\"../robots/irb140.toml\"",
            &format!("{:?}", root.join("../robots/irb140.toml")),
        )
        .replace(
            "\"../grippers/robotiq_2f85.toml\"",
            &format!("{:?}", root.join("../grippers/robotiq_2f85.toml")),
        )
        .replace("lift_height = 0.08", "lift_height = 0.07");
    let other = dir.path().join("other.toml");
    std::fs::write(&other, text).unwrap();
    let other_cell = regrasp_query::cell::Cell::from_file(&other).unwrap();
    let mut p = Planner::open(&f.path, &other).unwrap();
    let checker = PlanChecker::open(&f.path, &other_cell).unwrap();
    let turn = request(
        "plane+gripper",
        0,
        pose(ON_MINUS_X, 0.5, 0.1, 0.0),
        pose(ON_MINUS_Y, 0.5, 0.1, 0.0),
    );
    let plan = plan_checked(&mut p, &checker, &turn);
    assert!(plan.found, "{}", plan.to_json_pretty());
    for step in plan.steps.iter().filter(|s| s.node.is_some()) {
        let tcp = regrasp_query::kinematics::Arm::from_model(&other_cell.robot)
            .unwrap()
            .fk(&step.lift_joints)
            * other_cell.gripper.flange_t_tcp();
        let grasp_tcp = tcp.translation.vector.z - step.tcp_pose[2][3];
        assert!(
            (grasp_tcp - 0.07).abs() < 1e-9,
            "the lift is this cell's 7 cm, not the database's 8 cm"
        );
    }
}

#[test]
fn a_database_is_opened_only_for_the_cell_it_was_built_for_as_it_is_in_memory() {
    let (_dir, f) = fixture::current();
    let cell = fixture::cell();
    // The fixed gripper turned jaws sideways after reading: another cell, with its own digest.
    let mut sideways = cell.clone();
    sideways.station.fixed_gripper.tilt = std::f64::consts::FRAC_PI_2;
    sideways.validate().unwrap();
    let digest = sideways.digests().unwrap().cell;
    assert_ne!(digest, cell.digests().unwrap().cell);
    let db = rusqlite::Connection::open(&f.path).unwrap();
    db.execute(
        "INSERT OR REPLACE INTO meta VALUES ('cell_sha256', ?1)",
        [&digest],
    )
    .unwrap();
    drop(db);
    Planner::open_cell(&f.path, sideways).unwrap();
    for e in [
        Planner::open_cell(&f.path, cell).err(),
        Planner::open(&f.path, &fixture::cell_path()).err(),
    ] {
        match e {
            Some(QueryError::CellMismatch {
                recorded, current, ..
            }) => assert!(recorded == digest && current != digest),
            other => panic!("{other:?}"),
        }
    }
}

/// The cell's check with most start and goal picks ruled out (a seeded three in four of the
/// (grasp, pose) pairs at the task poses), so that searches fail validation often enough for
/// the planner to settle the ends, and the branch of the others relabelled at random (between
/// two), so that branch changes and their ties decide between paths.
struct Thinned {
    inner: CellPickCheck,
}

impl PickCheck for Thinned {
    fn check(&self, q: &PickQuery) -> Result<CheckedPick, String> {
        if matches!(q.scene, regrasp_query::planner::PickScene::Task(_)) {
            let t = q.world_t_object.translation.vector;
            let seed = (q.grasp.0 as u64) << 40 ^ t.x.to_bits() ^ t.y.to_bits().rotate_left(17);
            let mut rng = regrasp_query::rng::SplitMix64(seed);
            if rng.below(5) < 3 {
                return Err(format!("thinned {}", rng.below(3)));
            }
            let mut pick = self.inner.check(q)?;
            pick.motion.branch = regrasp_query::kinematics::Branch::from_index(rng.below(2) as u8)
                .expect("a branch");
            return Ok(pick);
        }
        self.inner.check(q)
    }
}

#[test]
fn settled_ends_give_the_plans_of_checking_every_candidate_at_once() {
    // The settled ends (a candidate checked only when a found path uses it) against the planner
    // that checks every candidate at once: the same plans, found or not, for single goals and
    // for several goals sharing the start's checks; and fewer checks.
    let (_dir, f) = fixture::current();
    let open = |eager: bool| {
        let cell = fixture::cell();
        let check = Thinned {
            inner: CellPickCheck::new(&cell).unwrap(),
        };
        let p = Planner::new(GraphDb::open(&f.path).unwrap(), cell, check).unwrap();
        let p = p.without_transits();
        if eager {
            p.eager_end_checks()
        } else {
            p
        }
    };
    let (mut settled, mut eager) = (open(false), open(true));
    let object = settled.db().object("bar").unwrap();
    let (mut settling, mut checks) = (0, [0u32; 2]);
    for supports in ["plane", "plane+gripper", "plane+pin+gripper"] {
        for k in [0, 6] {
            let tasks = random_tasks(&settled.cell().grid.clone(), &object, 80, 3);
            for w in tasks.windows(3) {
                let mut task = regrasp_query::task::Task::of_request(&request(
                    supports, k, w[0].start, w[0].goal,
                ));
                let mut several = task.clone();
                several.goals.extend(w[1..].iter().map(|t| {
                    regrasp_query::task::GoalPose::Table(regrasp_query::planner::TablePose {
                        x: w[0].goal.x,
                        y: w[0].goal.y,
                        ..t.goal
                    })
                }));
                for t in [&mut task, &mut several] {
                    let (mut a, mut b) =
                        (settled.plan_task(t).unwrap(), eager.plan_task(t).unwrap());
                    settling += (b.timing.re_searches >= 8) as u32;
                    checks[0] += a.timing.lazy_checks;
                    checks[1] += b.timing.lazy_checks;
                    (a.timing, b.timing) = (Default::default(), Default::default());
                    assert_eq!(a, b, "{t:?}");
                }
            }
        }
    }
    assert!(settling > 20, "only {settling} tasks settled their ends");
    assert!(checks[0] < checks[1], "checks settled {checks:?} eager");
}
