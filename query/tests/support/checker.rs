//! An independent plan checker: it reads the database with its own SQL, rebuilds every pose
//! from the tables and the cell, and re-checks kinematics and collisions with FK and the collide
//! primitives directly. It shares nothing with the planner beyond FK and the cell model.

#![allow(dead_code)]

use regrasp_query::cell::{Cell, LinkCapsule};
use regrasp_query::collide::{capsule_capsule, capsule_obb, halfspace::HalfSpace, obb_obb};
use regrasp_query::kinematics::Arm;
use regrasp_query::math::{pose_from_parts, pose_xyz_yaw, Point3, Pose, Vector3};
use regrasp_query::shapes::{Capsule, Obb};
use rusqlite::{Connection, OpenFlags};
use serde_json::Value;
use std::path::Path;

/// A task as the checker sees it: (placement, x, y, yaw) at each end.
#[derive(Clone, Copy, Debug)]
pub struct Task {
    pub start: (u32, f64, f64, f64),
    pub goal: (u32, f64, f64, f64),
}

/// Where a checked plan must end.
#[derive(Clone, Copy, Debug)]
pub enum Goal {
    /// At a table pose (placement, x, y, yaw).
    Table((u32, f64, f64, f64)),
    /// At a free pose off the table, which the part's box must keep clear of the table and the
    /// station fixtures.
    Free(Pose),
}

/// Station obstacles in play at one step.
enum Fixture {
    Pin,
    FixedGripper { jaw_width: f64 },
}

fn rows(v: &Value) -> Pose {
    let m = nalgebra::Matrix4::from_fn(|r, c| v[r][c].as_f64().unwrap());
    let rot = nalgebra::Rotation3::from_matrix_unchecked(m.fixed_view::<3, 3>(0, 0).into_owned());
    Pose::from_parts(
        Vector3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]).into(),
        rot.into(),
    )
}

fn joints(v: &Value) -> [f64; 6] {
    std::array::from_fn(|i| v[i].as_f64().unwrap())
}

fn close(a: &Pose, b: &Pose, what: &str) -> Result<(), String> {
    let dp = (a.translation.vector - b.translation.vector).norm();
    let dr = a.rotation.angle_to(&b.rotation);
    if dp > 1e-6 || dr > 1e-6 {
        return Err(format!("{what}: poses differ by {dp} m, {dr} rad"));
    }
    Ok(())
}

fn pose_row(db: &Connection, sql: &str, id: i64) -> Pose {
    db.query_row(sql, [id], |r| {
        let f = |i| r.get::<_, f64>(i);
        Ok(pose_from_parts([f(0)?, f(1)?, f(2)?], [f(3)?, f(4)?, f(5)?, f(6)?]).unwrap())
    })
    .unwrap()
}

/// The checker of one database and cell.
pub struct Checker {
    db: Connection,
    cell: Cell,
    arm: Arm,
    object: i64,
}

impl Checker {
    /// The checker of the fixture's only object.
    pub fn new(db_path: &Path, cell: &Cell) -> Checker {
        Checker::for_object(db_path, cell, "bar")
    }

    /// The checker of plans for one object of a database.
    pub fn for_object(db_path: &Path, cell: &Cell, name: &str) -> Checker {
        let db = Connection::open_with_flags(db_path, OpenFlags::SQLITE_OPEN_READ_ONLY).unwrap();
        let object = db
            .query_row(
                "SELECT object_id FROM objects WHERE name = ?1",
                [name],
                |r| r.get(0),
            )
            .unwrap();
        Checker {
            db,
            arm: Arm::from_model(&cell.robot).unwrap(),
            cell: cell.clone(),
            object,
        }
    }

    /// SQL with the object's id in place of `OBJECT`.
    fn q(&self, sql: &str) -> String {
        sql.replace("OBJECT", &self.object.to_string())
    }

    fn station_t_object(&self, placement: u32) -> Pose {
        pose_row(&self.db, &self.q("SELECT px, py, pz, qw, qx, qy, qz FROM placements WHERE object_id = OBJECT AND placement_id = ?1"), placement as i64)
    }

    fn task_pose(&self, (p, x, y, yaw): (u32, f64, f64, f64)) -> Pose {
        pose_xyz_yaw(x, y, 0.0, yaw) * self.station_t_object(p)
    }

    /// Checks a plan (as JSON) for a task with support set names `supports` (e.g. "plane+gripper").
    pub fn check(&self, task: &Task, supports: &str, plan: &Value) -> Result<(), String> {
        self.check_to(task.start, Goal::Table(task.goal), supports, plan)
    }

    /// Checks a plan from a table pose to a goal of either kind.
    pub fn check_to(
        &self,
        start: (u32, f64, f64, f64),
        goal: Goal,
        supports: &str,
        plan: &Value,
    ) -> Result<(), String> {
        if plan["found"] != true {
            return Err("plan not found".into());
        }
        let steps = plan["steps"].as_array().ok_or("no steps")?;
        if steps.is_empty() || steps.len() % 2 != 0 {
            return Err(format!("{} steps", steps.len()));
        }
        let regrasps = plan["regrasps"].as_u64().ok_or("no regrasps")?;
        if regrasps as usize != steps.len() / 2 - 1 {
            return Err(format!("regrasps {regrasps} with {} steps", steps.len()));
        }
        for (i, s) in steps.iter().enumerate() {
            let want = if i % 2 == 0 { "pick" } else { "place" };
            if s["action"] != want {
                return Err(format!(
                    "step {i}: action {} instead of {want}",
                    s["action"]
                ));
            }
            if i % 2 == 1 && s["grasp"] != steps[i - 1]["grasp"] {
                return Err(format!(
                    "step {i}: placed with grasp {} but picked with {}",
                    s["grasp"],
                    steps[i - 1]["grasp"]
                ));
            }
            if i % 2 == 0 && i > 0 {
                // The part stays where it was placed until this pick.
                close(
                    &rows(&s["object_pose"]),
                    &rows(&steps[i - 1]["object_pose"]),
                    &format!("step {i}: part moved between place and pick"),
                )?;
                if s["node"] != steps[i - 1]["node"] || s["node"].is_null() {
                    return Err(format!(
                        "step {i}: picked at node {} after placing at {}",
                        s["node"],
                        steps[i - 1]["node"]
                    ));
                }
            }
            let last = i + 1 == steps.len();
            let fixture = match (i, last, goal) {
                (0, _, _) => self.end_step(s, "start", start)?,
                (_, true, Goal::Table(g)) => self.end_step(s, "goal", g)?,
                (_, true, Goal::Free(g)) => self.free_goal_step(s, &g, supports)?,
                _ => self.station_step(s, supports)?,
            };
            let fixtures: Vec<Fixture> = match fixture {
                Some(f) => vec![f],
                None if i == 0 || last => {
                    let mut v = Vec::new();
                    if supports.contains("pin") {
                        v.push(Fixture::Pin);
                    }
                    if supports.contains("gripper") {
                        v.push(Fixture::FixedGripper {
                            jaw_width: self.cell.gripper.stroke_max,
                        });
                    }
                    v
                }
                None => Vec::new(),
            };
            self.kinematics(s).map_err(|e| format!("step {i}: {e}"))?;
            self.collisions(s, &fixtures)
                .map_err(|e| format!("step {i}: {e}"))?;
        }
        Ok(())
    }

    /// A step at the start or the goal: its support name, placement and object pose.
    fn end_step(
        &self,
        s: &Value,
        name: &str,
        pose: (u32, f64, f64, f64),
    ) -> Result<Option<Fixture>, String> {
        if s["support"] != name || s["placement"] != pose.0 {
            return Err(format!(
                "{name} step at {} placement {}",
                s["support"], s["placement"]
            ));
        }
        close(
            &rows(&s["object_pose"]),
            &self.task_pose(pose),
            &format!("{name} object pose"),
        )?;
        Ok(None)
    }

    /// The place step at a free goal: no placement, no node, the part at the goal pose with its box
    /// (its eight corners) above the table and outside the station fixtures in play.
    fn free_goal_step(
        &self,
        s: &Value,
        goal: &Pose,
        supports: &str,
    ) -> Result<Option<Fixture>, String> {
        if s["support"] != "goal" || !s["placement"].is_null() || !s["node"].is_null() {
            return Err(format!(
                "free goal step at {} placement {} node {}",
                s["support"], s["placement"], s["node"]
            ));
        }
        close(&rows(&s["object_pose"]), goal, "free goal object pose")?;
        let (lo, hi): (Vec<f64>, Vec<f64>) = self
            .db
            .query_row(&self.q("SELECT box_min_x, box_min_y, box_min_z, box_max_x, box_max_y, box_max_z FROM objects WHERE object_id = OBJECT"), [], |r| {
                Ok(((0..3).map(|i| r.get(i)).collect::<Result<_, _>>()?, (3..6).map(|i| r.get(i)).collect::<Result<_, _>>()?))
            })
            .map_err(|e| format!("part box: {e}"))?;
        let part = Obb::from_min_max(
            Vector3::new(lo[0], lo[1], lo[2]),
            Vector3::new(hi[0], hi[1], hi[2]),
        )
        .transformed(goal);
        if let Some(c) = part
            .corners()
            .iter()
            .find(|c| c.z < -regrasp_query::planner::FREE_GOAL_TABLE_SLACK)
        {
            return Err(format!(
                "free goal: the part's box corner {c:?} is below the table"
            ));
        }
        let st = &self.cell.station;
        if supports.contains("pin") {
            let pin = Capsule {
                a: Point3::new(st.position[0], st.position[1], 0.0),
                b: Point3::new(st.position[0], st.position[1], st.pin.height),
                radius: st.pin.radius,
            };
            if capsule_obb::intersects(&pin, &part, 0.0) {
                return Err("free goal: the part's box meets the pin".into());
            }
        }
        Ok(None)
    }

    /// A step at a station node: the node's support, placement and pose from the tables.
    fn station_step(&self, s: &Value, supports: &str) -> Result<Option<Fixture>, String> {
        let node = s["node"].as_i64().ok_or("station step without a node")?;
        let (placement, yaw, support): (i64, f64, String) = self
            .db
            .query_row(&self.q("SELECT placement_id, yaw, support FROM nodes WHERE object_id = OBJECT AND node_id = ?1"), [node], |r| {
                Ok((r.get(0)?, r.get(1)?, r.get(2)?))
            })
            .map_err(|e| format!("node {node}: {e}"))?;
        if s["support"] != support.as_str()
            || s["placement"] != placement
            || !supports.split('+').any(|x| x == support)
        {
            return Err(format!("node {node}: step says {} placement {}, the node is {support} placement {placement}", s["support"], s["placement"]));
        }
        let world = self.cell.station.world_t_station()
            * pose_xyz_yaw(0.0, 0.0, 0.0, yaw)
            * self.station_t_object(placement as u32);
        close(
            &rows(&s["object_pose"]),
            &world,
            &format!("node {node} object pose"),
        )?;
        Ok(match support.as_str() {
            "pin" => Some(Fixture::Pin),
            "gripper" => {
                let w: f64 = self
                    .db
                    .query_row(
                        &self.q(
                            "SELECT g.jaw_width FROM placements p JOIN grasps g ON g.object_id = p.object_id AND g.grasp_id = p.fixed_grasp_id \
                             WHERE p.object_id = OBJECT AND p.placement_id = ?1",
                        ),
                        [placement],
                        |r| r.get(0),
                    )
                    .unwrap();
                Some(Fixture::FixedGripper { jaw_width: w })
            }
            _ => None,
        })
    }

    /// TCP pose, jaw width, FK at the three configurations, limits and one branch.
    fn kinematics(&self, s: &Value) -> Result<(), String> {
        let g = s["grasp"].as_i64().ok_or("no grasp")?;
        let object_t_tcp = pose_row(&self.db, &self.q("SELECT px, py, pz, qw, qx, qy, qz FROM grasps WHERE object_id = OBJECT AND grasp_id = ?1"), g);
        let w: f64 = self
            .db
            .query_row(
                &self.q("SELECT jaw_width FROM grasps WHERE object_id = OBJECT AND grasp_id = ?1"),
                [g],
                |r| r.get(0),
            )
            .unwrap();
        if (s["jaw_width"].as_f64().unwrap() - w).abs() > 1e-12 {
            return Err(format!("jaw width {} instead of {w}", s["jaw_width"]));
        }
        let tcp = rows(&s["tcp_pose"]);
        let object = rows(&s["object_pose"]);
        let half_turn = Pose::rotation(Vector3::z() * std::f64::consts::PI);
        let direct = object * object_t_tcp;
        if close(&tcp, &direct, "").is_err() {
            close(
                &tcp,
                &(direct * half_turn),
                "tcp_pose vs object_pose * grasp",
            )?;
        }
        let flange_t_tcp = self.cell.gripper.flange_t_tcp();
        let approach = tcp * Pose::translation(0.0, 0.0, -self.cell.approach_distance);
        let lift = Pose::translation(0.0, 0.0, self.cell.lift_height) * tcp;
        let branch = s["branch"].as_u64().ok_or("no branch")?;
        for (key, want) in [
            ("approach_joints", approach),
            ("joints", tcp),
            ("lift_joints", lift),
        ] {
            let q = joints(&s[key]);
            close(
                &(self.arm.fk(&q) * flange_t_tcp),
                &want,
                &format!("FK({key})"),
            )?;
            if !self.cell.robot.limits.contains(&q) {
                return Err(format!("{key} {q:?} outside the joint limits"));
            }
            let b = self.arm.branch_of(&q).index() as u64;
            if b != branch {
                return Err(format!("{key} on branch {b}, the step says {branch}"));
            }
        }
        Ok(())
    }

    /// Arm capsules and gripper boxes against the table and the station fixtures.
    fn collisions(&self, s: &Value, fixtures: &[Fixture]) -> Result<(), String> {
        let g = &self.cell.gripper;
        let st = &self.cell.station;
        let mut boxes: Vec<(&str, Obb)> = Vec::new();
        let mut pins: Vec<Capsule> = Vec::new();
        for f in fixtures {
            match f {
                Fixture::Pin => {
                    // The capsule inscribed in the pin: it never reports a contact the pin has not.
                    let r = st.pin.radius;
                    let (x, y) = (st.position[0], st.position[1]);
                    pins.push(Capsule {
                        a: Point3::new(x, y, r),
                        b: Point3::new(x, y, st.pin.height - r),
                        radius: r,
                    });
                }
                Fixture::FixedGripper { jaw_width } => {
                    let tcp = st.world_t_fixed_tcp();
                    for b in g.boxes(*jaw_width) {
                        boxes.push(("fixed gripper", b.transformed(&tcp)));
                    }
                    let top = st.fixed_gripper.tcp_height - g.tcp_offset;
                    let mount = Obb {
                        pose: pose_xyz_yaw(
                            st.position[0],
                            st.position[1],
                            top / 2.0,
                            st.fixed_gripper.yaw,
                        ),
                        half: Vector3::new(
                            st.fixed_gripper.mount_side / 2.0,
                            st.fixed_gripper.mount_side / 2.0,
                            top / 2.0,
                        ),
                    };
                    boxes.push(("mount", mount));
                }
            }
        }
        let table = HalfSpace::table(0.0);
        let tcp = rows(&s["tcp_pose"]);
        let w = s["jaw_width"].as_f64().unwrap();
        let approach_tcp = tcp * Pose::translation(0.0, 0.0, -self.cell.approach_distance);
        let lift_tcp = Pose::translation(0.0, 0.0, self.cell.lift_height) * tcp;
        let on_base = |l: &LinkCapsule| {
            [&l.from, &l.to]
                .iter()
                .all(|p| *p == "base" || *p == "shoulder_base")
        };
        for (key, at, width) in [
            ("approach_joints", approach_tcp, g.open_width(w)),
            ("joints", tcp, w),
            ("lift_joints", lift_tcp, w),
        ] {
            let chain = self.arm.chain_points(&joints(&s[key]));
            for link in &self.cell.robot.links {
                let cap = chain.capsule(link).unwrap();
                if !on_base(link) && table.intersects_capsule(&cap, 0.0) {
                    return Err(format!("{key}: link {} hits the table", link.name));
                }
                for (name, b) in &boxes {
                    if capsule_obb::intersects(&cap, b, 0.0) {
                        return Err(format!("{key}: link {} hits the {name}", link.name));
                    }
                }
                if pins
                    .iter()
                    .any(|p| capsule_capsule::intersects(&cap, p, 0.0))
                {
                    return Err(format!("{key}: link {} hits the pin", link.name));
                }
            }
            for b in g.boxes(width) {
                let wb = b.transformed(&at);
                if table.intersects_obb(&wb, 0.0) {
                    return Err(format!("{key}: gripper hits the table"));
                }
                for (name, o) in &boxes {
                    if obb_obb::intersects(&wb, o, 0.0) {
                        return Err(format!("{key}: gripper hits the {name}"));
                    }
                }
                if pins.iter().any(|p| capsule_obb::intersects(p, &wb, 0.0)) {
                    return Err(format!("{key}: gripper hits the pin"));
                }
            }
        }
        Ok(())
    }
}
