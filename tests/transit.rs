//! Executable plans: every transit and every straight tool move (approach and lift lines) of
//! seeded random plans, on a database the real stages built, re-checked by dense sampling with this file's own geometry (points on the link capsules, grids
//! on the gripper's boxes, the carried part's mesh vertices; point-in-shape tests against the
//! table, the station's fixtures and the cell's obstacles), at a finer step than the planner's;
//! the timing against the axis limits; and a post across the straight joint path, which the
//! planned transit goes around.

use regrasp_pipeline::assets::Manifest;
use regrasp_pipeline::mesh::load_mesh;
use regrasp_query::cell::Cell;
use regrasp_query::ids::GraspSet;
use regrasp_query::kinematics::{closest_to, Arm};
use regrasp_query::math::{pose_of_rows, Point3, Pose, Vector3};
use regrasp_query::motion::{TransitKind, TransitPlanner, TransitRequest};
use regrasp_query::pick::Scene;
use regrasp_query::plan::{Plan, Transit};
use regrasp_query::planner::tasks::random_tasks;
use regrasp_query::planner::{PlanRequest, Planner};
use regrasp_query::shapes::Obb;
use regrasp_query::support::SupportSet;

/// Penetration below this counts as touching, not colliding, m (the part leans on the pin, and
/// slides up along it on the lift's exit line).
const TOUCH: f64 = 5e-4;
/// The dense step: no joint moves more than this between two re-checked configurations, rad
/// (2 mm at a metre from the axis; the planner's bound is 5 mm for the farthest point).
const STEP: f64 = 0.002;

/// A solid the sampled points must stay out of.
enum Solid {
    /// `z < 0`.
    Table,
    /// A box (world frame).
    Box(String, Obb),
    /// A vertical cylinder: centre (x, y), radius, height.
    Cylinder([f64; 2], f64, f64),
}

impl Solid {
    fn contains(&self, p: &Point3) -> bool {
        match self {
            Solid::Table => p.z < -TOUCH,
            Solid::Box(_, b) => {
                let l = b.pose.inverse() * p;
                (0..3).all(|i| l[i].abs() < b.half[i] - TOUCH)
            }
            Solid::Cylinder([x, y], r, h) => {
                (p.x - x).hypot(p.y - y) < r - TOUCH && p.z < h - TOUCH && p.z > TOUCH
            }
        }
    }

    fn name(&self) -> String {
        match self {
            Solid::Table => "table".into(),
            Solid::Box(n, _) => n.clone(),
            Solid::Cylinder(..) => "pin".into(),
        }
    }
}

/// Points on a capsule's surface: 9 rings of 12 around the extended segment, and both poles.
fn capsule_points(a: Point3, b: Point3, r: f64, extend: f64, out: &mut Vec<Point3>) {
    let d = b - a;
    let len = d.norm();
    let axis = if len > 0.0 { d / len } else { Vector3::z() };
    let (a, b) = (a - axis * extend, b + axis * extend);
    let u = axis.cross(&Vector3::x());
    let u = if u.norm() < 1e-6 {
        axis.cross(&Vector3::y())
    } else {
        u
    }
    .normalize();
    let v = axis.cross(&u);
    for i in 0..9 {
        let c = a + (b - a) * (i as f64 / 8.0);
        for k in 0..12 {
            let t = k as f64 * std::f64::consts::TAU / 12.0;
            out.push(c + (u * t.cos() + v * t.sin()) * r);
        }
    }
    out.push(a - axis * r);
    out.push(b + axis * r);
}

/// A 4 x 4 x 4 grid over a box (corners included), in the world.
fn box_points(b: &Obb, frame: &Pose, out: &mut Vec<Point3>) {
    for i in 0..4 {
        for j in 0..4 {
            for k in 0..4 {
                let f = |n: usize, h: f64| (n as f64 / 3.0 * 2.0 - 1.0) * h;
                let local = Point3::new(f(i, b.half.x), f(j, b.half.y), f(k, b.half.z));
                out.push(frame * (b.pose * local));
            }
        }
    }
}

/// A stretch of a transit's path: its waypoints, its segments' kinds, and its scene.
type Part<'p> = (&'p [[f64; 6]], &'p [bool], Vec<Solid>);

struct Recheck<'a> {
    cell: &'a Cell,
    arm: Arm,
    mesh: Vec<Point3>,
}

impl Recheck<'_> {
    /// The solids of a transit's scene, from what the plan says stood at the station (`standing`,
    /// or every fixture of the set when empty).
    fn solids(&self, set: SupportSet, t: &Transit, standing: &[String]) -> Vec<Solid> {
        let mut s = vec![Solid::Table];
        for o in &self.cell.obstacles {
            s.push(Solid::Box(o.name.clone(), o.obb()));
        }
        let st = &self.cell.station;
        let stands = |name: &str| {
            if standing.is_empty() {
                set.name().split('+').any(|n| n == name)
            } else {
                standing.iter().any(|n| n == name)
            }
        };
        if stands("pin") {
            s.push(Solid::Cylinder(st.position, st.pin.radius, st.pin.height));
        }
        if stands("gripper") {
            let w = t
                .fixed_jaw_width
                .expect("a standing fixed gripper has a width");
            let g = &self.cell.gripper;
            let tcp = st.world_t_fixed_tcp();
            for (i, b) in g.boxes(w).iter().enumerate() {
                s.push(Solid::Box(format!("fixed box {i}"), b.transformed(&tcp)));
            }
            let mount = st
                .mount_box(g.tcp_offset)
                .transformed(&st.world_t_station());
            s.push(Solid::Box("mount".into(), mount));
        }
        s
    }

    /// The first sampled point of the robot (and the carried part) inside a solid at `q`.
    fn hit(
        &self,
        q: &[f64; 6],
        widths: &[f64; 2],
        held: Option<&Pose>,
        solids: &[Solid],
    ) -> Option<String> {
        let c = self.arm.chain_points(q);
        let named = |n: &str| match n {
            "base" => c.base,
            "shoulder_base" => c.shoulder_base,
            "shoulder" => c.shoulder,
            "elbow" => c.elbow,
            "wrist" => c.wrist,
            "flange" => c.flange,
            other => panic!("unknown chain point {other}"),
        };
        let base = ["base", "shoulder_base"];
        let mut pts: Vec<(String, Point3)> = Vec::new();
        for l in &self.cell.robot.links {
            let on_base = base.contains(&l.from.as_str()) && base.contains(&l.to.as_str());
            if on_base {
                continue; // stands on the table by construction
            }
            let mut v = Vec::new();
            capsule_points(named(&l.from), named(&l.to), l.radius, l.extend, &mut v);
            pts.extend(v.into_iter().map(|p| (l.name.clone(), p)));
        }
        let tcp = self.arm.fk(q) * self.cell.gripper.flange_t_tcp();
        for w in widths {
            let mut v = Vec::new();
            for b in self.cell.gripper.boxes(*w) {
                box_points(&b, &tcp, &mut v);
            }
            pts.extend(v.into_iter().map(|p| ("gripper".to_string(), p)));
        }
        if let Some(tcp_t_object) = held {
            let w = tcp * tcp_t_object;
            pts.extend(self.mesh.iter().map(|p| ("part".to_string(), w * p)));
        }
        for (body, p) in &pts {
            if let Some(s) = solids.iter().find(|s| s.contains(p)) {
                return Some(format!(
                    "{body} in {} at {:?}",
                    s.name(),
                    p.coords.as_slice()
                ));
            }
        }
        None
    }

    /// Re-checks a path of joint waypoints at the dense step, each segment a straight joint line
    /// or, where `linear` says so, a straight TCP line (sampled every millimetre by IK on the
    /// segment's branch, nearest the previous sample); the number of configurations.
    fn path(
        &self,
        w: &[[f64; 6]],
        linear: &[bool],
        widths: &[f64; 2],
        held: Option<&Pose>,
        solids: &[Solid],
    ) -> Result<usize, String> {
        let mut n_checked = 0;
        let flange_t_tcp = self.cell.gripper.flange_t_tcp();
        for (k, pair) in w.windows(2).enumerate() {
            let (a, b) = (pair[0], pair[1]);
            let configs: Vec<[f64; 6]> = if linear.get(k).copied().unwrap_or(false) {
                let (ta, tb) = (
                    self.arm.fk(&a) * flange_t_tcp,
                    self.arm.fk(&b) * flange_t_tcp,
                );
                let d = (tb.translation.vector - ta.translation.vector).norm();
                let n = ((d / 0.001).ceil() as usize).max(1);
                let branch = self.arm.branch_of(&a);
                let mut prev = a;
                let mut out = vec![a];
                for j in 1..=n {
                    let t = ta.lerp_slerp(&tb, j as f64 / n as f64);
                    let sols = self.arm.ik(&(t * flange_t_tcp.inverse()));
                    let q = closest_to(sols.in_branch(branch), &prev)
                        .ok_or_else(|| format!("segment {k}: the TCP line leaves the reach"))?
                        .joints;
                    out.push(q);
                    prev = q;
                }
                let last = out.last().unwrap();
                if (0..6).any(|i| (last[i] - b[i]).abs() > 1e-6) {
                    return Err(format!(
                        "segment {k}: the TCP line does not end at its waypoint"
                    ));
                }
                out
            } else {
                let most = (0..6).map(|i| (b[i] - a[i]).abs()).fold(0.0, f64::max);
                let n = ((most / STEP).ceil() as usize).max(1);
                (0..=n)
                    .map(|j| {
                        let s = j as f64 / n as f64;
                        std::array::from_fn(|i| a[i] + (b[i] - a[i]) * s)
                    })
                    .collect()
            };
            for q in configs {
                if let Some(h) = self.hit(&q, widths, held, solids) {
                    return Err(format!("segment {k}: {h}"));
                }
                n_checked += 1;
            }
        }
        Ok(n_checked)
    }

    /// Every transit of a found plan: joined to the steps, in limits, free at the dense step.
    fn plan(&self, set: SupportSet, plan: &Plan) -> Result<usize, String> {
        let steps = &plan.steps;
        if plan.transits.len() != steps.len() + 1 {
            return Err(format!(
                "{} transits for {} steps",
                plan.transits.len(),
                steps.len()
            ));
        }
        let home = self.cell.robot.home;
        let mut checked = 0;
        for (i, t) in plan.transits.iter().enumerate() {
            let prev = i.checked_sub(1).map(|j| &steps[j]);
            let next = steps.get(i);
            let carrying = prev.is_some_and(|p| p.action == regrasp_query::plan::Action::Pick);
            if t.carrying != carrying {
                return Err(format!(
                    "transit {i}: carrying {} expected {carrying}",
                    t.carrying
                ));
            }
            let from = match prev {
                None => home,
                Some(p) if carrying => p.lift_joints,
                Some(p) => p.approach_joints,
            };
            let to = match next {
                None => home,
                Some(n) if carrying => n.lift_joints,
                Some(n) => n.approach_joints,
            };
            let w = &t.waypoints;
            if w.first() != Some(&from) || w.last() != Some(&to) {
                return Err(format!("transit {i} does not join its steps"));
            }
            let limits = &self.cell.robot.limits;
            if let Some(q) = w.iter().find(|q| !limits.contains(q)) {
                return Err(format!("transit {i}: {q:?} outside the joint limits"));
            }
            let held = prev
                .filter(|_| carrying)
                .map(|p| pose_of_rows(&p.tcp_pose).inverse() * pose_of_rows(&p.object_pose));
            // Between station steps on different supports, each exit line stands with its own
            // end's fixture and the middle with none; otherwise one scene throughout.
            if t.linear.len() + 1 != w.len() {
                return Err(format!(
                    "transit {i}: {} segment kinds for {} waypoints",
                    t.linear.len(),
                    w.len()
                ));
            }
            let l = &t.linear;
            let parts: Vec<Part> = if t.station.len() == 2 {
                let (a, b) = (t.exits[0], w.len() - 1 - t.exits[1]);
                vec![
                    (&w[..=a], &l[..a], self.solids(set, t, &t.station[..1])),
                    (
                        &w[a..=b],
                        &l[a..b],
                        self.solids(set, t, &["plane".to_string()]),
                    ),
                    (&w[b..], &l[b..], self.solids(set, t, &t.station[1..])),
                ]
            } else {
                vec![(&w[..], &l[..], self.solids(set, t, &t.station))]
            };
            for (path, linear, solids) in parts {
                checked += self
                    .path(path, linear, &t.widths, held.as_ref(), &solids)
                    .map_err(|e| format!("transit {i} ({:?}): {e}", t.kind))?;
            }
        }
        // Each step's straight tool moves, in the scene of its pick check: the station's support
        // (the fixed gripper at the width the neighbouring transit records), or at a task pose
        // every fixture of the set.
        for (i, s) in steps.iter().enumerate() {
            let pick = s.action == regrasp_query::plan::Action::Pick;
            let t = &plan.transits[if pick { i } else { i + 1 }];
            let standing: Vec<String> = match s.support.as_str() {
                "start" | "goal" => Vec::new(),
                x => vec![x.to_string()],
            };
            let solids = self.solids(set, t, &standing);
            let open = self.cell.gripper.open_width(s.jaw_width);
            let line = [s.joints, s.approach_joints];
            checked += self
                .path(&line, &[true], &[open, open], None, &solids)
                .map_err(|e| format!("step {i} approach line: {e}"))?;
            let held = pose_of_rows(&s.tcp_pose).inverse() * pose_of_rows(&s.object_pose);
            let line = [s.joints, s.lift_joints];
            checked += self
                .path(&line, &[true], &[s.jaw_width; 2], Some(&held), &solids)
                .map_err(|e| format!("step {i} lift line: {e}"))?;
        }
        Ok(checked)
    }
}

/// The timing keeps every joint within its speed and acceleration: each move between two
/// trajectory points takes at least the rest-to-rest minimum `max(d / v, 2 sqrt(d / a))`.
fn timing_respects_limits(plan: &Plan, speed: &[f64; 6], accel: &[f64; 6]) -> Result<(), String> {
    let tr = &plan.trajectory;
    for (k, w) in tr.windows(2).enumerate() {
        let dt = w[1].t - w[0].t;
        for i in 0..6 {
            let d = (w[1].joints[i] - w[0].joints[i]).abs();
            let least = (d / speed[i]).max(2.0 * (d / accel[i]).sqrt());
            if dt + 1e-9 < least {
                return Err(format!(
                    "point {k}: joint {} moves {d} rad in {dt} s",
                    i + 1
                ));
            }
        }
    }
    let total = plan.execution_time_s.ok_or("no execution time")?;
    if (tr.last().map_or(0.0, |p| p.t) - total).abs() > 1e-9 {
        return Err("execution time is not the trajectory's end".into());
    }
    let by_step: f64 = plan.steps.iter().map(|s| s.duration_s.unwrap_or(0.0)).sum();
    if by_step > total + 1e-9 || by_step < total * 0.5 {
        return Err(format!("step durations {by_step} against total {total}"));
    }
    Ok(())
}

#[test]
fn every_transit_of_seeded_plans_is_free_at_a_finer_step_and_timed_within_the_limits() {
    let ws = regrasp::workspace();
    regrasp::build_chain(ws.path(), "el");
    let cell_path = ws.path().join("assets/cells/default.toml");
    let cell = Cell::from_file(&cell_path).unwrap();
    let manifest = Manifest::from_file(&ws.path().join("assets/objects.toml")).unwrap();
    let entry = manifest.get("el").expect("el is in the manifest");
    let mesh = load_mesh(&entry.mesh_path, entry.unit)
        .expect("the mesh loads")
        .mesh
        .vertices;
    let re = Recheck {
        cell: &cell,
        arm: Arm::from_model(&cell.robot).unwrap(),
        mesh,
    };
    let settings = regrasp_query::export::MotionSettings::for_cell(&cell).unwrap();
    let speed = settings.axis_speed.map(|v| v * settings.speed_fraction);
    let mut p = Planner::open(&ws.path().join("data/regrasp.sqlite"), &cell_path).unwrap();
    let (mut plans, mut configs, mut planned) = (0, 0, 0);
    for set in SupportSet::PAPER {
        let object = p
            .db()
            .graph("el", set, GraspSet::Clustered(24))
            .unwrap()
            .object
            .clone();
        for t in random_tasks(&cell.grid, &object, 12, 11) {
            let r = PlanRequest {
                object: "el".into(),
                supports: set,
                k: 24,
                start: t.start,
                goal: t.goal,
            };
            let plan = p.plan(&r).unwrap();
            if !plan.found {
                continue;
            }
            configs += re
                .plan(set, &plan)
                .unwrap_or_else(|e| panic!("{} {r:?}: {e}", set.name()));
            timing_respects_limits(&plan, &speed, &settings.axis_accel)
                .unwrap_or_else(|e| panic!("{} {r:?}: {e}", set.name()));
            plans += 1;
            planned += plan
                .transits
                .iter()
                .filter(|t| t.kind != TransitKind::Straight)
                .count();
        }
    }
    eprintln!("transit: {plans} plans, {configs} configurations re-checked, {planned} transits not straight");
    assert!(plans >= 20, "only {plans} plans found");
}

#[test]
fn a_post_across_the_straight_joint_path_is_gone_round() {
    // A post in the cell file, where the straight joint path from home to home turned by 2.4 rad
    // about J1 sweeps the gripper (beside the task grid, away from the station).
    let ws = regrasp::workspace();
    let cell_path = ws.path().join("assets/cells/default.toml");
    let base = Cell::from_file(&cell_path).unwrap();
    let arm = Arm::from_model(&base.robot).unwrap();
    let home = base.robot.home;
    let mut far = home;
    far[0] += 2.4;
    let mut mid = home;
    mid[0] += 1.2;
    let tcp = arm.fk(&mid) * base.gripper.flange_t_tcp();
    let c = tcp.translation.vector;
    let text = std::fs::read_to_string(&cell_path).unwrap();
    let post = format!(
        "{text}\n[[cell.obstacles]]\nname = \"post\"\ncentre = [{}, {}, {}]\nhalf_extents = [0.03, 0.03, {}]\nyaw = 0.0\n",
        c.x,
        c.y,
        (c.z + 0.05) / 2.0,
        (c.z + 0.05) / 2.0
    );
    std::fs::write(&cell_path, post).unwrap();
    let cell = Cell::from_file(&cell_path).unwrap();
    let scene = Scene::of_cell(&cell).unwrap();
    let planner = TransitPlanner::new(&cell).unwrap();
    let w = cell.gripper.stroke_max;
    let req = TransitRequest::free(home, far, &scene, w);
    let path = planner.plan(&req).expect("a way round the post");
    assert_ne!(path.kind, TransitKind::Straight);
    let re = Recheck {
        cell: &cell,
        arm,
        mesh: Vec::new(),
    };
    let solids = {
        let mut s = vec![Solid::Table];
        for o in &cell.obstacles {
            s.push(Solid::Box(o.name.clone(), o.obb()));
        }
        s
    };
    // The straight line does hit the post (by this file's sampling), the planned path does not.
    let straight = re.path(&[home, far], &[false], &[w, w], None, &solids);
    assert!(straight.unwrap_err().contains("post"));
    re.path(&path.waypoints, &path.linear, &[w, w], None, &solids)
        .unwrap_or_else(|e| panic!("{:?} path hits: {e}", path.kind));
    // Seeded: the same request gives the same path.
    assert_eq!(planner.plan(&req).unwrap(), path);
}
