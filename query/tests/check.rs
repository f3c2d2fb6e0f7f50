//! The independent plan checker (`regrasp_query::check`) can fail: on the fixture it passes the
//! planner's plans, and each way of tampering with one (a joint moved, a grasp swapped, a step
//! dropped, a pose shifted, the part into the table or a fixture at a free goal, a node or grasp
//! outside the graph of k, another request) is reported with its own message, naming the step.

mod support;

use regrasp_query::check::{CheckTask, Goal, PlanChecker};
use regrasp_query::ids::NodeId;
use regrasp_query::math::{pose_xyz_yaw, Pose};
use regrasp_query::plan::{Action, Plan};
use regrasp_query::planner::Planner;
use regrasp_query::support::SupportSet;
use regrasp_query::task::{GoalPose, StartPose, Task};
use support::fixture::{self, pose, request, ON_MINUS_X, ON_MINUS_Y, UPRIGHT};

/// The checker's message for `plan` changed by `edit`, which must be an error.
fn tampered(
    checker: &PlanChecker,
    task: &CheckTask,
    plan: &Plan,
    edit: &dyn Fn(&mut Plan),
) -> String {
    let mut p = plan.clone();
    edit(&mut p);
    checker
        .check_task(task, &p)
        .expect_err("tampering goes unnoticed")
}

/// Asserts that `message` contains every one of `parts`.
fn says(message: &str, parts: &[&str]) {
    for part in parts {
        assert!(message.contains(part), "`{part}` not in: {message}");
    }
}

#[test]
fn a_regrasp_through_the_fixed_gripper_tampered_in_every_way_is_refused_with_the_defect() {
    let (_dir, f) = fixture::current();
    let mut planner = Planner::open(&f.path, &fixture::cell_path()).unwrap();
    let checker = PlanChecker::open(&f.path, &fixture::cell()).unwrap();
    let r = request(
        "gripper",
        0,
        pose(ON_MINUS_X, 0.5, 0.1, 0.0),
        pose(ON_MINUS_Y, 0.5, 0.1, 0.0),
    );
    let plan = planner.plan(&r).unwrap();
    assert_eq!(
        (plan.found, plan.steps.len(), plan.steps[1].support.as_str()),
        (true, 4, "gripper"),
        "{}",
        plan.to_json_pretty()
    );
    checker.check(&r, &plan).unwrap();
    // The JSON form (as the CLI and the C ABI print it) passes too, and what is not a plan fails.
    let json: serde_json::Value = serde_json::from_str(&plan.to_json()).unwrap();
    let task = CheckTask::from(&r);
    checker.check_json(&task, &json).unwrap();
    says(
        &checker
            .check_json(&task, &serde_json::json!({"found": true}))
            .unwrap_err(),
        &["plan JSON"],
    );
    let t = |edit: &dyn Fn(&mut Plan)| tampered(&checker, &task, &plan, edit);

    // A joint moved: FK no longer gives the pose, at the grasp and at the lift.
    says(
        &t(&|p| p.steps[0].joints[1] += 0.01),
        &["step 0", "FK of the grasp joints"],
    );
    says(
        &t(&|p| p.steps[1].lift_joints = p.steps[1].joints),
        &["step 1", "FK of the lift joints"],
    );
    says(
        &t(&|p| p.steps[2].approach_joints[5] -= 0.02),
        &["step 2", "FK of the approach joints"],
    );
    // Another IK branch than the joints', and joints beyond the limits.
    says(
        &t(&|p| p.steps[0].branch ^= 1),
        &["step 0", "IK branch", "the step says"],
    );
    // Axis 4 turned a whole turn: the same pose by FK, but beyond its +-200 deg.
    let limit = fixture::cell().robot.limits;
    let q4 = plan.steps[3].joints[3];
    let turned = if q4 + std::f64::consts::TAU > limit.max[3] {
        q4 + std::f64::consts::TAU
    } else {
        q4 - std::f64::consts::TAU
    };
    assert!(turned > limit.max[3] || turned < limit.min[3]);
    says(
        &t(&|p| p.steps[3].joints[3] = turned),
        &["step 3", "grasp joints", "outside the joint limits"],
    );
    // A grasp swapped: the place's grasp is not the pick's; a whole transfer with another grasp
    // no longer holds the part where the TCP is (or is not a grasp at all).
    let g = plan.steps[1].grasp;
    says(
        &t(&|p| p.steps[1].grasp = (g + 1) % 16),
        &["step 1", "placed with grasp", "picked with grasp"],
    );
    let other = (plan.steps[0].grasp + 3) % 16;
    let e = t(&|p| {
        p.steps[0].grasp = other;
        p.steps[1].grasp = other;
    });
    assert!(
        e.starts_with("step 0") && (e.contains("tcp_pose") || e.contains("jaw width")),
        "{e}"
    );
    says(
        &t(&|p| {
            p.steps[0].grasp = 99;
            p.steps[1].grasp = 99;
        }),
        &["step 0", "grasp 99 does not exist"],
    );
    says(
        &t(&|p| p.steps[0].jaw_width = 0.05),
        &["step 0", "jaw width"],
    );
    // A step dropped; a pair dropped (the regrasp left out, the count fixed up); the count wrong.
    says(
        &t(&|p| {
            p.steps.pop();
        }),
        &["3 steps"],
    );
    says(
        &t(&|p| {
            p.steps.drain(1..3);
            p.regrasps = Some(0);
        }),
        &["step 1", "placed with grasp", "picked with grasp"],
    );
    says(
        &t(&|p| p.regrasps = Some(0)),
        &["regrasps Some(0) with 4 steps"],
    );
    says(
        &t(&|p| p.steps[1].action = Action::Pick),
        &["step 1", "Pick where a Place belongs"],
    );
    // A pose shifted: the part between its place and its pick, the goal, the TCP.
    says(
        &t(&|p| p.steps[2].object_pose[0][3] += 0.01),
        &["step 2", "the part moved between the place and this pick"],
    );
    says(
        &t(&|p| p.steps[3].object_pose[1][3] += 0.02),
        &["step 3", "object_pose vs the pose rebuilt"],
    );
    says(
        &t(&|p| p.steps[0].tcp_pose[2][3] -= 0.005),
        &["step 0", "tcp_pose vs object_pose * grasp"],
    );
    says(
        &t(&|p| p.steps[0].object_pose[0][0] = 2.0),
        &["step 0", "is not rigid"],
    );
    // The station node: its support, an unknown node, a node the plan did not place at.
    says(
        &t(&|p| p.steps[1].support = "plane".into()),
        &["step 1", "is gripper placement", "the step says plane"],
    );
    says(
        &t(&|p| {
            p.steps[1].node = Some(NodeId(999));
            p.steps[2].node = Some(NodeId(999));
        }),
        &["step 1", "node 999 does not exist"],
    );
    says(
        &t(&|p| p.steps[2].node = p.steps[2].node.map(|n| NodeId(n.0 + 1))),
        &["step 2", "picked at node"],
    );
    // The ends: the start step moved to a station node; not found; another request.
    says(
        &t(&|p| p.steps[0].support = "gripper".into()),
        &["step 0", "expected at the start placement"],
    );
    says(
        &t(&|p| p.found = false),
        &["the plan says it was not found"],
    );
    let e = checker
        .check(&request("plane+pin", 0, r.start, r.goal), &plan)
        .unwrap_err();
    says(
        &e,
        &["plan for bar / gripper / k = 0, request for bar / plane+pin"],
    );
    // Through the fixed gripper where the set does not offer it, even when the plan says so.
    let pin = request("plane+pin", 0, r.start, r.goal);
    let e = tampered(&checker, &CheckTask::from(&pin), &plan, &|p| {
        p.supports = "plane+pin".into()
    });
    says(&e, &["step 1", "(set plane+pin)"]);
    // A table goal where the plan ends at a free goal, and the reverse.
    let free = CheckTask {
        goal: Goal::Free(pose_from(&plan.steps[3].object_pose)),
        ..task.clone()
    };
    says(
        &checker.check_task(&free, &plan).unwrap_err(),
        &["step 3", "expected at the free goal"],
    );
}

fn pose_from(rows: &[[f64; 4]; 4]) -> Pose {
    regrasp_query::task::pose_from_rows(rows).unwrap()
}

#[test]
fn grasps_and_nodes_outside_the_graph_of_k_are_refused() {
    let (_dir, f) = fixture::current();
    let mut planner = Planner::open(&f.path, &fixture::cell_path()).unwrap();
    let checker = PlanChecker::open(&f.path, &fixture::cell()).unwrap();
    let db = rusqlite::Connection::open(&f.path).unwrap();
    let ids = |sql: &str| -> Vec<u32> {
        let mut st = db.prepare(sql).unwrap();
        st.query_map([], |r| r.get(0))
            .unwrap()
            .collect::<Result<_, _>>()
            .unwrap()
    };
    let outside = ids(
        "SELECT grasp_id FROM grasps WHERE object_id = 0 AND grasp_id NOT IN \
         (SELECT grasp_id FROM cluster_members WHERE object_id = 0 AND k = 3 AND representative = 1)",
    );
    assert!(!outside.is_empty());
    // A direct move at k = 3 with a grasp outside the set of k = 3 instead of its own.
    let r = request(
        "plane",
        3,
        pose(UPRIGHT, 0.5, 0.0, 0.0),
        pose(UPRIGHT, 0.5, 0.0, 1.0),
    );
    let plan = planner.plan(&r).unwrap();
    assert!(plan.found, "{}", plan.to_json_pretty());
    checker.check(&r, &plan).unwrap();
    let task = CheckTask::from(&r);
    let e = tampered(&checker, &task, &plan, &|p| {
        p.steps[0].grasp = outside[0];
        p.steps[1].grasp = outside[0];
    });
    says(
        &e,
        &[
            "step 0",
            &format!("grasp {} is not in the grasp set of k = 3", outside[0]),
        ],
    );
    // A node of the plan taken out of the graph of k in a copy of the database: the checker
    // reads the copy's graph.
    let r0 = request(
        "gripper",
        0,
        pose(ON_MINUS_X, 0.5, 0.1, 0.0),
        pose(ON_MINUS_Y, 0.5, 0.1, 0.0),
    );
    let plan0 = planner.plan(&r0).unwrap();
    let n = plan0.steps[1].node.expect("a station node");
    let copy = _dir.path().join("copy.sqlite");
    std::fs::copy(&f.path, &copy).unwrap();
    let c = rusqlite::Connection::open(&copy).unwrap();
    let deleted = c
        .execute(
            "DELETE FROM graph_nodes WHERE object_id = 0 AND k = 0 AND node_id = ?1",
            [n.0],
        )
        .unwrap();
    assert!(deleted > 0);
    drop(c);
    let on_copy = PlanChecker::open(&copy, &fixture::cell()).unwrap();
    says(
        &on_copy.check(&r0, &plan0).unwrap_err(),
        &["step 1", &format!("node {n} is not in the graph of k = 0")],
    );
    checker.check(&r0, &plan0).unwrap();
}

#[test]
fn a_free_goal_shifted_into_the_table_or_a_fixture_is_refused() {
    let (_dir, f) = fixture::current();
    let mut planner = Planner::open(&f.path, &fixture::cell_path()).unwrap();
    let checker = PlanChecker::open(&f.path, &fixture::cell()).unwrap();
    let station = fixture::cell().station.position;
    // The bar upright, its foot 0.2 m above the table, beside the station (tests/tasks.rs).
    let upright = fixture::plane_placements()[UPRIGHT as usize];
    let free = Pose::translation(0.0, 0.0, 0.2)
        * pose_xyz_yaw(station[0] + 0.25, station[1] + 0.1, 0.0, 0.5)
        * upright;
    let start = pose(UPRIGHT, 0.5, 0.0, 0.0);
    let mut plan_to = |supports: &str| {
        let plan = planner
            .plan_task(&Task {
                object: "bar".into(),
                supports: SupportSet::from_name(supports).unwrap(),
                k: 0,
                start: StartPose::Table(start),
                goals: vec![GoalPose::Pose(free)],
                tolerance: Default::default(),
            })
            .unwrap();
        assert!(plan.found, "{supports}: {}", plan.to_json_pretty());
        plan
    };
    for supports in ["plane", "plane+pin", "plane+gripper", "plane+pin+gripper"] {
        let plan = plan_to(supports);
        let task = CheckTask {
            object: "bar".into(),
            supports: SupportSet::from_name(supports).unwrap(),
            k: 0,
            start,
            goal: Goal::Free(free),
        };
        checker.check_task(&task, &plan).unwrap();
        let last = plan.steps.len() - 1;
        // The part's place at the goal shifted by `by`, checked against that goal.
        let shifted = |by: Pose| {
            let goal = by * free;
            let mut p = plan.clone();
            let s = &mut p.steps[last];
            s.object_pose = regrasp_query::math::pose_to_rows(&goal);
            s.tcp_pose = regrasp_query::math::pose_to_rows(&(by * pose_from(&s.tcp_pose)));
            checker.check_task(
                &CheckTask {
                    goal: Goal::Free(goal),
                    ..task.clone()
                },
                &p,
            )
        };
        // 5 mm into the table, whatever the set.
        let e = shifted(Pose::translation(0.0, 0.0, -0.205)).unwrap_err();
        says(
            &e,
            &[
                &format!("step {last}"),
                "free goal",
                "5.0 mm below the table top",
            ],
        );
        // Down the station's axis, the foot 5 cm up: in the pin (8 cm) and in the fixed
        // gripper's open jaws, when they stand; else the arm's joints no longer reach it.
        let here = free.translation.vector;
        let e = shifted(Pose::translation(
            station[0] - here.x,
            station[1] - here.y,
            -0.15,
        ))
        .unwrap_err();
        let expect = match supports {
            "plane" => "FK of the",
            "plane+pin" => "the part's box meets the pin",
            _ => "the part's box meets the fixed gripper",
        };
        says(&e, &[&format!("step {last}"), expect]);
    }
}
