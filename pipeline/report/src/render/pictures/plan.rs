//! A plan's key frames (the paper's Fig. 1): for each step, the arm (one capsule per link at the
//! step's joints), the gripper at the flange, the part, the table and the station's support.

use super::placements::{add_support, StationView};
use super::{render_framed, PART_COLOUR, TABLE_COLOUR};
use crate::mesh::Mesh;
use crate::render::meshes::{add_capsule, add_gripper, add_obb, add_obb_wireframe, gripper_boxes};
use crate::render::{compose_grid, Image, RenderError, Rgb, Scene, View};
use regrasp_query::cell::{Cell, GripperModel, LinkCapsule};
use regrasp_query::kinematics::Arm;
use regrasp_query::math::{Point3, Pose, Quat, Vector3};
use regrasp_query::plan::{Action, Plan};
use regrasp_query::shapes::Obb;
use regrasp_query::support::Support;

mod json;
pub use json::{frames_from_plan, frames_from_plan_json, pose_from_rows};

/// The arm's colour.
pub const ARM_COLOUR: Rgb = Rgb::hex(0xe8a33c);

/// The cell obstacles' colour.
pub const OBSTACLE_COLOUR: Rgb = Rgb::hex(0x6b4f3a);

/// One key frame of a plan.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanFrame {
    /// What happens ("pick plane", "place gripper"...), shown on the panel.
    pub label: String,
    /// The robot's joint values, rad.
    pub joints: [f64; 6],
    /// `world_T_object` of the part.
    pub world_t_object: Pose,
    /// The robot gripper's jaw width, m.
    pub jaw_width: f64,
    /// The support the step happens at, when it is one of the station's (or the plane).
    pub support: Option<Support>,
}

/// The cell as the key frames draw it.
#[derive(Clone, Debug)]
pub struct PlanCell {
    /// The arm's kinematics (robot base at the world origin).
    pub arm: Arm,
    /// The link capsules.
    pub links: Vec<LinkCapsule>,
    /// The robot's gripper.
    pub gripper: GripperModel,
    /// The table top (world x and y ranges).
    pub table: Obb,
    /// The cell's obstacles (name, world box).
    pub obstacles: Vec<(String, Obb)>,
    /// The station frame in the world.
    pub world_t_station: Pose,
    /// The station's hardware.
    pub station: StationView,
    /// The supports to draw at the station (the plan's support set less the plane).
    pub supports: Vec<Support>,
    /// The jaw width of the fixed gripper when drawn, m.
    pub fixed_jaw: f64,
}

impl PlanCell {
    /// The cell of a description, drawing the given supports at the station.
    pub fn from_cell(cell: &Cell, supports: &[Support]) -> Result<PlanCell, RenderError> {
        let arm = Arm::from_model(&cell.robot).map_err(|e| RenderError::BadInput(e.to_string()))?;
        let t = &cell.table;
        Ok(PlanCell {
            arm,
            links: cell.robot.links.clone(),
            gripper: cell.gripper.clone(),
            table: Obb::from_min_max(
                Vector3::new(t.x[0], t.y[0], -0.03),
                Vector3::new(t.x[1], t.y[1], 0.0),
            ),
            obstacles: cell
                .obstacles
                .iter()
                .map(|o| (o.name.clone(), o.obb()))
                .collect(),
            world_t_station: cell.station.world_t_station(),
            station: StationView::from_cell(cell),
            supports: supports
                .iter()
                .copied()
                .filter(|s| *s != Support::Plane)
                .collect(),
            fixed_jaw: cell.gripper.stroke_max,
        })
    }

    /// The robot's TCP in the world at joints `q`.
    pub fn world_t_tcp(&self, q: &[f64; 6]) -> Pose {
        self.arm.fk(q) * self.gripper.flange_t_tcp()
    }
}

/// What does not move: the table, the cell's obstacles (solid boxes `obstacle/<name>`) and the
/// station's supports. The glTF file has it as is; the key frames draw the obstacles as edges
/// instead ([`keyframes_sheet`]).
pub fn static_scene(cell: &PlanCell) -> Scene {
    static_scene_with(cell, true)
}

/// [`static_scene`], the obstacles solid or as their edges (hidden edges faint), so that a wall
/// between the camera and the station does not hide the arm.
fn static_scene_with(cell: &PlanCell, solid_obstacles: bool) -> Scene {
    let mut s = Scene::new();
    add_obb(&mut s, "table", &cell.table, TABLE_COLOUR);
    for (name, b) in &cell.obstacles {
        if solid_obstacles {
            add_obb(&mut s, &format!("obstacle/{name}"), b, OBSTACLE_COLOUR);
        } else {
            add_obb_wireframe(&mut s, b, OBSTACLE_COLOUR, 1.5, 0.35);
        }
    }
    for sup in &cell.supports {
        add_support(
            &mut s,
            *sup,
            &cell.station,
            cell.fixed_jaw,
            &cell.world_t_station,
        );
    }
    s
}

/// What moves in a frame: the arm's links (named as in the robot file), the gripper and the part.
pub fn moving_scene(cell: &PlanCell, mesh: &Mesh, frame: &PlanFrame) -> Scene {
    let mut s = Scene::new();
    let points = cell.arm.chain_points(&frame.joints);
    for link in &cell.links {
        if let Some(c) = points.capsule(link) {
            add_capsule(&mut s, &link.name, &c, ARM_COLOUR);
        }
    }
    add_gripper(
        &mut s,
        "gripper",
        &cell.gripper,
        &cell.world_t_tcp(&frame.joints),
        frame.jaw_width,
    );
    s.add_mesh("part", mesh.clone(), frame.world_t_object, PART_COLOUR);
    s
}

/// The points every key frame is framed on: the moving parts of all frames, the station and the
/// robot's base.
fn frames_points(cell: &PlanCell, mesh: &Mesh, frames: &[PlanFrame]) -> Vec<Point3> {
    let mut pts: Vec<Point3> = Vec::new();
    for f in frames {
        pts.extend(moving_scene(cell, mesh, f).points());
    }
    let st = Point3::from(cell.world_t_station.translation.vector);
    pts.extend([
        st,
        st + Vector3::new(0.0, 0.0, cell.station.fixed_t_tcp.translation.z),
    ]);
    for (_, b) in &cell.obstacles {
        pts.extend(b.corners());
    }
    pts.push(Point3::origin());
    pts
}

/// A sheet of key frames, one panel per frame labelled `<n> <label>`, all seen by the same camera.
pub fn keyframes_sheet(
    cell: &PlanCell,
    mesh: &Mesh,
    frames: &[PlanFrame],
    panel: (u32, u32),
    columns: u32,
) -> Result<Image, RenderError> {
    if frames.is_empty() {
        return Err(RenderError::BadInput("a plan with no steps".into()));
    }
    let points = frames_points(cell, mesh, frames);
    let fixed = static_scene_with(cell, false);
    let view = View {
        margin: 0.02,
        ..View::three_quarter()
    };
    let panels = frames
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let mut s = fixed.clone();
            s.extend(moving_scene(cell, mesh, f));
            render_framed(
                &s,
                &points,
                &view,
                panel.0,
                panel.1,
                Some(&format!("{} {}", i + 1, f.label)),
            )
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(compose_grid(&panels, columns, 4, Rgb::hex(0xe8e8e8)))
}

/// The plan as binary glTF: the static cell and one node group per step (arm links, gripper,
/// part), named `step <n>: <label>`.
pub fn plan_glb(
    cell: &PlanCell,
    mesh: &Mesh,
    frames: &[PlanFrame],
) -> Result<Vec<u8>, RenderError> {
    let steps: Vec<(String, Scene)> = frames
        .iter()
        .enumerate()
        .map(|(i, f)| {
            (
                format!("step {}: {}", i + 1, f.label),
                moving_scene(cell, mesh, f),
            )
        })
        .collect();
    crate::render::glb::scenes_glb(&static_scene(cell), &steps)
}

/// The rigid pose of each mesh of [`moving_scene`] at `frame`, in the scene's order: a link's
/// frame from its capsule's axis (origin at its first end, z along it: the capsule is round about
/// its axis, so its roll does not show), each gripper box's pose, and the part's.
pub fn moving_poses(cell: &PlanCell, frame: &PlanFrame) -> Vec<Pose> {
    let points = cell.arm.chain_points(&frame.joints);
    let mut out: Vec<Pose> = cell
        .links
        .iter()
        .filter_map(|link| points.capsule(link))
        .map(|c| axis_frame(&c.a, &c.b))
        .collect();
    let tcp = cell.world_t_tcp(&frame.joints);
    out.extend(
        gripper_boxes(&cell.gripper, &tcp, frame.jaw_width)
            .iter()
            .map(|b| b.pose),
    );
    out.push(frame.world_t_object);
    out
}

/// A frame at `a` whose z axis points to `b` (any roll; the identity rotation when `a` = `b`).
fn axis_frame(a: &Point3, b: &Point3) -> Pose {
    let rotation = (b - a)
        .try_normalize(1e-12)
        .and_then(|z| Quat::rotation_between(&Vector3::z(), &z))
        .unwrap_or_else(|| {
            if (b - a).z < 0.0 {
                Quat::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
            } else {
                Quat::identity()
            }
        });
    Pose::from_parts(nalgebra::Translation3::from(a.coords), rotation)
}

/// The plan's motion sampled every `dt` seconds and at every trajectory point: the joints and the
/// gripper width interpolated linearly in time between the trajectory's points, the part resting
/// where it was last placed, or carried from each pick's close to the next place's open. Fails
/// when the plan has no trajectory (not found, or made without transits).
pub fn motion_frames(
    cell: &PlanCell,
    plan: &Plan,
    dt: f64,
) -> Result<Vec<(f64, PlanFrame)>, RenderError> {
    let tr = &plan.trajectory;
    if !plan.found || tr.len() < 2 || plan.steps.is_empty() {
        return Err(RenderError::BadInput(
            "plan: no trajectory to animate (a found plan of a planner with transits has one)"
                .into(),
        ));
    }
    let pose = |rows: &[[f64; 4]; 4], i: usize, what: &str| {
        pose_from_rows(rows).ok_or_else(|| {
            RenderError::BadInput(format!("plan: step {i}: `{what}` is not a rigid transform"))
        })
    };
    // The part after each trajectory point: resting at a world pose, or held (tcp_T_object).
    let mut held: Option<Pose> = None;
    let mut resting = pose(&plan.steps[0].object_pose, 0, "object_pose")?;
    let mut states = Vec::with_capacity(tr.len());
    for p in tr {
        if let Some(i) = p.step.map(|i| i as usize) {
            let s = plan.steps.get(i).ok_or_else(|| {
                RenderError::BadInput(format!("plan: the trajectory names step {i}"))
            })?;
            match (p.segment.as_str(), s.action) {
                ("close", Action::Pick) => {
                    let tcp = pose(&s.tcp_pose, i, "tcp_pose")?;
                    held = Some(tcp.inverse() * pose(&s.object_pose, i, "object_pose")?);
                }
                ("open", Action::Place) => {
                    held = None;
                    resting = pose(&s.object_pose, i, "object_pose")?;
                }
                _ => {}
            }
        }
        states.push((held, resting, p.step));
    }
    let end = tr[tr.len() - 1].t;
    let mut times: Vec<f64> = (0..)
        .map(|k| k as f64 * dt)
        .take_while(|t| *t < end)
        .chain(tr.iter().map(|p| p.t))
        .collect();
    times.sort_by(f64::total_cmp);
    times.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let mut k = 0;
    let mut out = Vec::with_capacity(times.len());
    for t in times {
        while k + 2 < tr.len() && tr[k + 1].t <= t {
            k += 1;
        }
        let (a, b) = (&tr[k], &tr[k + 1]);
        let s = if b.t > a.t {
            ((t - a.t) / (b.t - a.t)).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let joints: [f64; 6] =
            std::array::from_fn(|i| a.joints[i] + (b.joints[i] - a.joints[i]) * s);
        // The part's state: that after point k until point k + 1 is reached.
        let (held, resting, step) = states[if s >= 1.0 { k + 1 } else { k }];
        let world_t_object = match held {
            Some(tcp_t_object) => cell.world_t_tcp(&joints) * tcp_t_object,
            None => resting,
        };
        let label = step.map_or("home".to_string(), |i| format!("step {}", i + 1));
        out.push((
            t,
            PlanFrame {
                label,
                joints,
                world_t_object,
                jaw_width: a.gripper_width + (b.gripper_width - a.gripper_width) * s,
                support: None,
            },
        ));
    }
    Ok(out)
}

/// The plan's motion as binary glTF: the static cell and one animated group (arm links, gripper,
/// part) whose nodes follow [`motion_frames`] at `dt` (animation `motion`, in seconds of the
/// plan's execution).
pub fn motion_glb(
    cell: &PlanCell,
    mesh: &Mesh,
    plan: &Plan,
    dt: f64,
) -> Result<Vec<u8>, RenderError> {
    let frames = motion_frames(cell, plan, dt)?;
    let first = moving_scene(cell, mesh, &frames[0].1);
    let times: Vec<f64> = frames.iter().map(|f| f.0).collect();
    let poses: Vec<Vec<Pose>> = frames.iter().map(|f| moving_poses(cell, &f.1)).collect();
    crate::render::glb::motion_glb(&static_scene(cell), &first, &times, &poses)
}
