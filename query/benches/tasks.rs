//! Pose-given tasks against id-given ones: the same seeded random tasks planned once from their
//! table poses (`Planner::plan`) and once as a cell states them (`Planner::plan_task`: the start
//! a measured pose, 1 mm and 1 degree off, snapped; the goal a 4x4 pose), interleaved, on
//! `data/regrasp.sqlite`; and a set of eight goal yaws per task. Prints median, p99 and max per
//! object and pooled, and the ratio pose/id.
//!
//! Run: `cargo bench -p regrasp-query --bench tasks`. Skips with a message when the database is
//! absent (`make graph` writes it). Environment: `REGRASP_BENCH_DB`, `REGRASP_BENCH_TASKS`
//! (default 2000 per object), `REGRASP_BENCH_K` (default 24), `REGRASP_BENCH_SUPPORTS` (default
//! plane+gripper). Target: pose-given median and p99 within 2x of id-given.

mod common;

use common::{env_or, quantile};
use regrasp_query::ids::GraspSet;
use regrasp_query::math::{Pose, Vector3};
use regrasp_query::planner::tasks::random_tasks;
use regrasp_query::planner::PlanRequest;
use regrasp_query::rng::SplitMix64;
use regrasp_query::support::SupportSet;
use regrasp_query::task::{GoalPose, StartPose, Task, Tolerance};
use std::time::Instant;

fn stats(v: &mut [f64]) -> [f64; 3] {
    v.sort_by(f64::total_cmp);
    [quantile(v, 0.5), quantile(v, 0.99), quantile(v, 1.0)]
}

fn timed<T>(f: impl FnOnce() -> T) -> (T, f64) {
    let t = Instant::now();
    let out = f();
    (out, t.elapsed().as_secs_f64() * 1e6)
}

fn main() {
    let Some((mut planner, db)) = common::open_planner("tasks") else {
        return;
    };
    let n: usize = env_or("REGRASP_BENCH_TASKS", 2000);
    let k: u32 = env_or("REGRASP_BENCH_K", 24);
    let supports = SupportSet::from_name(&env_or(
        "REGRASP_BENCH_SUPPORTS",
        "plane+gripper".to_string(),
    ))
    .expect("a support set");
    println!(
        "tasks bench: {n} seeded random tasks per object, {} at k = {k}, {}",
        supports.name(),
        db.display()
    );
    println!(
        "{:<10} {:>27} {:>27} {:>27} {:>7}",
        "object",
        "id-given med/p99/max us",
        "pose-given med/p99/max us",
        "8 goal yaws med/p99/max us",
        "agree"
    );
    let (mut all_id, mut all_pose, mut all_set) = (Vec::new(), Vec::new(), Vec::new());
    let names: Vec<String> = planner
        .db()
        .object_names()
        .iter()
        .map(|s| s.to_string())
        .collect();
    for name in &names {
        let loaded = planner
            .db()
            .graph(name, supports, GraspSet::from_k(k))
            .expect("the graph loads");
        let tasks = random_tasks(&planner.cell().grid, &loaded.object, n, 1);
        let mut rng = SplitMix64(7);
        let (mut id, mut pose, mut set, mut agree) = (Vec::new(), Vec::new(), Vec::new(), 0usize);
        for t in &tasks {
            let req = PlanRequest {
                object: name.clone(),
                supports,
                k,
                start: t.start,
                goal: t.goal,
            };
            let world = |p: &regrasp_query::planner::TablePose| {
                p.world_t_object(&loaded.object.placements[p.placement.0 as usize].station_t_object)
            };
            let a = rng.next_f64() * std::f64::consts::TAU;
            // Tilted 1 degree about a horizontal axis through the part's box centre, shifted 1 mm.
            let start = world(&t.start);
            let c = start * nalgebra::Point3::from(loaded.object.part_box.pose.translation.vector);
            let tilt = Pose::translation(c.x, c.y, c.z)
                * Pose::rotation(Vector3::new(a.cos(), a.sin(), 0.0) * 1f64.to_radians())
                * Pose::translation(-c.x, -c.y, -c.z);
            let measured = Pose::translation(0.001, 0.0, 0.0) * tilt * start;
            let task = Task {
                object: name.clone(),
                supports,
                k,
                start: StartPose::Measured(measured),
                goals: vec![GoalPose::Pose(world(&t.goal))],
                tolerance: Tolerance::default(),
            };
            let yaws = GoalPose::YawRange {
                placement: t.goal.placement,
                x: t.goal.x,
                y: t.goal.y,
                from: t.goal.yaw,
                to: t.goal.yaw + 7.0 * std::f64::consts::PI / 4.0,
                step: std::f64::consts::PI / 4.0,
            };
            let yaw_task = Task {
                goals: vec![yaws],
                start: StartPose::Table(t.start),
                ..task.clone()
            };
            let (by_id, us) = timed(|| planner.plan(&req).expect("a valid task"));
            id.push(us);
            let (by_pose, us) = timed(|| planner.plan_task(&task).expect("a valid task"));
            pose.push(us);
            agree += (by_id.regrasps == by_pose.regrasps) as usize;
            let (_, us) = timed(|| planner.plan_task(&yaw_task).expect("a valid task"));
            set.push(us);
        }
        all_id.extend(&id);
        all_pose.extend(&pose);
        all_set.extend(&set);
        let f = |s: [f64; 3]| format!("{:>8.1} {:>8.1} {:>9.1}", s[0], s[1], s[2]);
        println!(
            "{name:<10} {:>27} {:>27} {:>27} {:>6.1}%",
            f(stats(&mut id)),
            f(stats(&mut pose)),
            f(stats(&mut set)),
            100.0 * agree as f64 / tasks.len().max(1) as f64
        );
    }
    let (i, p, s) = (
        stats(&mut all_id),
        stats(&mut all_pose),
        stats(&mut all_set),
    );
    println!("pooled: id-given median {:.1} us p99 {:.1} us; pose-given median {:.1} us p99 {:.1} us (x{:.2}, x{:.2}); 8 goal yaws median {:.1} us p99 {:.1} us", i[0], i[1], p[0], p[1], p[0] / i[0], p[1] / i[1], s[0], s[1]);
}
