//! The cell: table, task grid, and the support station with its pin and fixed gripper.

use super::obstacles::{self, BoxObstacle};
use super::{read_toml, Checker, ConfigError, GripperModel, RobotModel};
use crate::math::{pose_xyz_yaw, Pose};
use crate::shapes::Obb;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// The table: its top at z = 0, a rectangle in world x and y.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Table {
    /// World x range of the table top, m.
    pub x: [f64; 2],
    /// World y range of the table top, m.
    pub y: [f64; 2],
}

/// The task grid of the paper: `nx` by `ny` squares of `square` metres from a corner.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TaskGrid {
    /// World (x, y) of the grid's lower corner, m.
    pub origin: [f64; 2],
    /// Squares along x.
    pub nx: u32,
    /// Squares along y.
    pub ny: u32,
    /// Side of a square, m.
    pub square: f64,
}

impl TaskGrid {
    /// The task position of square (i, j): its centre.
    pub fn position(&self, i: u32, j: u32) -> [f64; 2] {
        [
            self.origin[0] + (i as f64 + 0.5) * self.square,
            self.origin[1] + (j as f64 + 0.5) * self.square,
        ]
    }
}

/// A vertical pin standing on the table at the station.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Pin {
    /// Radius, m.
    pub radius: f64,
    /// Height above the table, m.
    pub height: f64,
    /// Friction coefficient between part and pin.
    pub friction: f64,
}

/// The gripper fixed in the cell, on a column mount standing on the table.
///
/// Its TCP is `tcp_height` above the station position; `yaw` turns it about world z and `tilt`
/// then turns it about its own closing axis (the TCP's y), so the closing axis stays horizontal:
/// tilt 0 is jaws up (approach axis world +z), tilt π/2 jaws sideways (approach axis horizontal,
/// along the station's x turned by `yaw`; the gripper's body lies on the other side of the TCP).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FixedGripper {
    /// Height of its TCP above the table, m.
    pub tcp_height: f64,
    /// Rotation of its closing axis about world z, rad (0: closing along world y).
    pub yaw: f64,
    /// Rotation about its own closing axis, rad, in [0, π/2] (0: jaws up, the default; π/2: jaws
    /// sideways).
    #[serde(default)]
    pub tilt: f64,
    /// Side of the square column between the table and the gripper's flange, m.
    pub mount_side: f64,
}

/// The support station: one spot shared by the three support types (the plane regrasp spot, the
/// pin and the fixed gripper stand there), so that they are compared fairly.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Station {
    /// World (x, y) of the station, m.
    pub position: [f64; 2],
    /// Friction coefficient between part and table.
    pub table_friction: f64,
    /// The pin.
    pub pin: Pin,
    /// The fixed gripper.
    pub fixed_gripper: FixedGripper,
}

impl Station {
    /// The pose of the station frame: at the station position on the table, axes as the world's.
    pub fn world_t_station(&self) -> Pose {
        pose_xyz_yaw(self.position[0], self.position[1], 0.0, 0.0)
    }

    /// The pose of the fixed gripper's TCP in the station frame: `Rz(yaw) * Ry(tilt)` about the
    /// TCP, `tcp_height` above the table (see [`FixedGripper`]). Every use of the fixed gripper's
    /// pose goes through this function.
    pub fn station_t_fixed_tcp(&self) -> Pose {
        let f = &self.fixed_gripper;
        let tilt =
            nalgebra::UnitQuaternion::from_axis_angle(&crate::math::Vector3::y_axis(), f.tilt);
        let mut pose = pose_xyz_yaw(0.0, 0.0, f.tcp_height, f.yaw);
        pose.rotation *= tilt;
        pose
    }

    /// The pose of the fixed gripper's TCP in the world.
    pub fn world_t_fixed_tcp(&self) -> Pose {
        self.world_t_station() * self.station_t_fixed_tcp()
    }

    /// The fixed gripper's mount in the station frame, for a gripper whose flange is `tcp_offset`
    /// behind its TCP: a vertical square column of side `mount_side` (turned with the gripper's
    /// yaw) standing on the table directly behind the flange. Its footprint's centre lies
    /// `mount_side / 2 * sin(tilt)` behind the flange's centre, horizontally away from the jaws,
    /// and its top at the flange centre's height plus `mount_side / 2 * sin(tilt)`. Jaws up
    /// (tilt 0) it is the column from the table to the flange, centred under it; jaws sideways
    /// (tilt π/2) the flange is bolted to the column's side face, which is the flange plane, and
    /// the column rises `mount_side / 2` above the flange's centre.
    pub fn mount_box(&self, tcp_offset: f64) -> Obb {
        let f = &self.fixed_gripper;
        let (s, c) = f.tilt.sin_cos();
        let half = f.mount_side / 2.0;
        // In the gripper's yaw frame: the flange centre at (-o sin t, 0, h - o cos t).
        let back = -(tcp_offset + half) * s;
        let top = f.tcp_height - tcp_offset * c + half * s;
        let (sy, cy) = f.yaw.sin_cos();
        Obb {
            pose: pose_xyz_yaw(back * cy, back * sy, top / 2.0, f.yaw),
            half: crate::math::Vector3::new(half, half, top / 2.0),
        }
    }
}

/// The whole cell description, with the robot and gripper files it names.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    /// The file it was read from.
    pub path: PathBuf,
    /// The robot file it names, resolved.
    pub robot_path: PathBuf,
    /// The gripper file it names, resolved.
    pub gripper_path: PathBuf,
    /// The robot.
    pub robot: RobotModel,
    /// The gripper on the robot, also used as the fixed support gripper.
    pub gripper: GripperModel,
    /// The table.
    pub table: Table,
    /// The task grid.
    pub grid: TaskGrid,
    /// The support station.
    pub station: Station,
    /// The static obstacles (`[[cell.obstacles]]`, none by default): in every collision check
    /// that sees the table and the station's fixtures.
    pub obstacles: Vec<BoxObstacle>,
    /// Clearance along the approach axis for the approach pose, m.
    pub approach_distance: f64,
    /// Height of the lift pose above the grasp pose, m.
    pub lift_height: f64,
}

impl Cell {
    /// The three description files (cell, robot, gripper), for recording what an artifact was
    /// made with.
    pub fn source_files(&self) -> [&Path; 3] {
        [&self.path, &self.robot_path, &self.gripper_path]
    }

    /// The SHA-256 digests of the description files as they are now on disk: each file's, and
    /// the cell digest over the three (cell, robot, gripper, concatenated in that order) followed
    /// by [`Cell::canonical`], the values in memory. The stages record them in their artifacts and
    /// the graph in the database's `meta`; every later reader compares them with its own cell and
    /// refuses a mismatch. The values are in the cell digest so that a cell changed in memory
    /// after reading (an ablation moving the fixed gripper, adding an obstacle) is another cell.
    pub fn digests(&self) -> Result<CellDigests, ConfigError> {
        use sha2::{Digest, Sha256};
        let hex = |d: &[u8]| d.iter().map(|b| format!("{b:02x}")).collect::<String>();
        let mut all = Sha256::new();
        let mut each = Vec::new();
        for f in self.source_files() {
            let bytes = std::fs::read(f).map_err(|source| ConfigError::Io {
                path: f.to_path_buf(),
                source,
            })?;
            all.update(&bytes);
            each.push(hex(&Sha256::digest(&bytes)));
        }
        all.update(self.canonical().as_bytes());
        Ok(CellDigests {
            cell: hex(&all.finalize()),
            robot: each.remove(1),
            gripper: each.remove(1),
        })
    }

    /// Every value of the cell in memory (not the paths) as one deterministic text: the `Debug`
    /// form of the robot, the gripper, the table, the grid, the station, the obstacles and the
    /// two motion distances (`Debug` prints each f64 as the shortest text that reads back to the
    /// same bits).
    pub fn canonical(&self) -> String {
        format!(
            "robot {:?}\ngripper {:?}\ntable {:?}\ngrid {:?}\nstation {:?}\nobstacles {:?}\napproach_distance {:?}\nlift_height {:?}\n",
            self.robot, self.gripper, self.table, self.grid, self.station, self.obstacles, self.approach_distance, self.lift_height
        )
    }
}

/// The SHA-256 (hex) of a cell's description files (see [`Cell::digests`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CellDigests {
    /// Over the cell, robot and gripper files together: what the station stages depend on.
    pub cell: String,
    /// The robot file.
    pub robot: String,
    /// The gripper file: what the grasps depend on.
    pub gripper: String,
}

impl CellDigests {
    /// The provenance parameter names under which artifacts record them.
    pub const CELL_KEY: &'static str = "cell_sha256";
    /// See [`CellDigests::CELL_KEY`].
    pub const GRIPPER_KEY: &'static str = "gripper_sha256";
    /// See [`CellDigests::CELL_KEY`].
    pub const ROBOT_KEY: &'static str = "robot_sha256";
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CellFile {
    cell: CellSection,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CellSection {
    robot: PathBuf,
    gripper: PathBuf,
    approach_distance: f64,
    lift_height: f64,
    table: Table,
    grid: TaskGrid,
    station: Station,
    #[serde(default)]
    obstacles: Vec<BoxObstacle>,
}

/// The values of a cell that are checked without the robot and the gripper.
struct Values<'a> {
    table: &'a Table,
    grid: &'a TaskGrid,
    station: &'a Station,
    obstacles: &'a [BoxObstacle],
    approach_distance: f64,
    lift_height: f64,
}

/// Each value's range, and the station and grid on the table and apart.
fn check_values(path: &Path, v: &Values<'_>) -> Result<(), ConfigError> {
    let mut k = Checker::new(path);
    k.range("cell.approach_distance", v.approach_distance, 0.0, 0.5);
    k.range("cell.lift_height", v.lift_height, 0.0, 0.5);
    for (name, r) in [("cell.table.x", v.table.x), ("cell.table.y", v.table.y)] {
        k.require(
            r[0].is_finite() && r[1].is_finite() && r[0] < r[1],
            name,
            format!("{r:?}"),
            "must be an increasing finite range",
        );
    }
    k.require(
        v.grid.nx > 0 && v.grid.nx <= 1000,
        "cell.grid.nx",
        v.grid.nx,
        "must be in 1..=1000",
    );
    k.require(
        v.grid.ny > 0 && v.grid.ny <= 1000,
        "cell.grid.ny",
        v.grid.ny,
        "must be in 1..=1000",
    );
    k.range("cell.grid.square", v.grid.square, 0.001, 1.0);
    k.range("cell.grid.origin[0]", v.grid.origin[0], -10.0, 10.0);
    k.range("cell.grid.origin[1]", v.grid.origin[1], -10.0, 10.0);
    k.range(
        "cell.station.position[0]",
        v.station.position[0],
        -10.0,
        10.0,
    );
    k.range(
        "cell.station.position[1]",
        v.station.position[1],
        -10.0,
        10.0,
    );
    k.range(
        "cell.station.table_friction",
        v.station.table_friction,
        0.0,
        2.0,
    );
    k.range("cell.station.pin.radius", v.station.pin.radius, 0.001, 0.1);
    k.range("cell.station.pin.height", v.station.pin.height, 0.005, 1.0);
    k.range(
        "cell.station.pin.friction",
        v.station.pin.friction,
        0.0,
        2.0,
    );
    k.range(
        "cell.station.fixed_gripper.tcp_height",
        v.station.fixed_gripper.tcp_height,
        0.05,
        2.0,
    );
    k.range(
        "cell.station.fixed_gripper.yaw",
        v.station.fixed_gripper.yaw,
        -7.0,
        7.0,
    );
    k.range(
        "cell.station.fixed_gripper.tilt",
        v.station.fixed_gripper.tilt,
        0.0,
        std::f64::consts::FRAC_PI_2,
    );
    k.range(
        "cell.station.fixed_gripper.mount_side",
        v.station.fixed_gripper.mount_side,
        0.005,
        1.0,
    );
    obstacles::check_values(&mut k, v.obstacles);
    let g = &v.grid;
    let (gx0, gx1) = (g.origin[0], g.origin[0] + g.nx as f64 * g.square);
    let (gy0, gy1) = (g.origin[1], g.origin[1] + g.ny as f64 * g.square);
    let [sx, sy] = v.station.position;
    k.require(
        !(sx > gx0 && sx < gx1 && sy > gy0 && sy < gy1),
        "cell.station.position",
        format!("{:?}", v.station.position),
        "must lie outside the task grid",
    );
    let t = &v.table;
    k.require(
        sx >= t.x[0] && sx <= t.x[1] && sy >= t.y[0] && sy <= t.y[1],
        "cell.station.position",
        format!("{:?}", v.station.position),
        &format!("must stand on the table (x in {:?}, y in {:?})", t.x, t.y),
    );
    k.require(
        gx0 < t.x[1] && gx1 > t.x[0] && gy0 < t.y[1] && gy1 > t.y[0],
        "cell.grid",
        format!("x {gx0}..{gx1}, y {gy0}..{gy1}"),
        &format!(
            "lies entirely off the table (x in {:?}, y in {:?})",
            t.x, t.y
        ),
    );
    k.finish()
}

impl Cell {
    /// Reads and validates a cell file and the robot and gripper files it names (paths relative to
    /// the cell file's folder).
    pub fn from_file(path: &Path) -> Result<Cell, ConfigError> {
        let file: CellFile = read_toml(path)?;
        let c = file.cell;
        check_values(
            path,
            &Values {
                table: &c.table,
                grid: &c.grid,
                station: &c.station,
                obstacles: &c.obstacles,
                approach_distance: c.approach_distance,
                lift_height: c.lift_height,
            },
        )?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let robot_path = dir.join(&c.robot);
        let gripper_path = dir.join(&c.gripper);
        // A file the cell names that cannot be read is the cell's field's fault: name both.
        fn named(cell: &Path, field: &str, file: &Path, e: ConfigError) -> ConfigError {
            match e {
                ConfigError::Io { source, .. } => ConfigError::OutOfRange {
                    path: cell.to_path_buf(),
                    field: field.to_string(),
                    value: file.display().to_string(),
                    reason: format!("cannot read that file: {source}"),
                },
                other => other,
            }
        }
        let robot = RobotModel::from_file(&robot_path)
            .map_err(|e| named(path, "cell.robot", &robot_path, e))?;
        let gripper = GripperModel::from_file(&gripper_path)
            .map_err(|e| named(path, "cell.gripper", &gripper_path, e))?;
        let cell = Cell {
            path: path.to_path_buf(),
            robot_path,
            gripper_path,
            robot,
            gripper,
            table: c.table,
            grid: c.grid,
            station: c.station,
            obstacles: c.obstacles,
            approach_distance: c.approach_distance,
            lift_height: c.lift_height,
        };
        cell.check_placed(path)?;
        Ok(cell)
    }

    /// Checks the cell as it is in memory with every check of [`Cell::from_file`] (each value's
    /// range; the station, the grid, the fixed gripper and the obstacles in their places; the
    /// reach), naming the cell's file in the error: for a cell whose values were changed after
    /// reading (an ablation tilting the fixed gripper, moving it or adding an obstacle).
    pub fn validate(&self) -> Result<(), ConfigError> {
        check_values(
            &self.path,
            &Values {
                table: &self.table,
                grid: &self.grid,
                station: &self.station,
                obstacles: &self.obstacles,
                approach_distance: self.approach_distance,
                lift_height: self.lift_height,
            },
        )?;
        self.check_placed(&self.path)
    }

    /// The checks that need the robot and the gripper: the fixed gripper above the table, the
    /// obstacles in their places, the reach.
    fn check_placed(&self, path: &Path) -> Result<(), ConfigError> {
        let mut k = Checker::new(path);
        let f = &self.station.fixed_gripper;
        let flange_z = f.tcp_height - self.gripper.tcp_offset * f.tilt.cos();
        k.require(
            flange_z > 0.0,
            "cell.station.fixed_gripper.tcp_height",
            f.tcp_height,
            &format!(
                "must exceed the gripper's tcp_offset x cos(tilt) = {} m (its flange, and the mount under it, must stand above the table)",
                self.gripper.tcp_offset * f.tilt.cos()
            ),
        );
        let lowest = {
            let tcp = self.station.world_t_fixed_tcp();
            self.gripper
                .boxes(self.gripper.stroke_max)
                .iter()
                .map(|b| b.transformed(&tcp).min_z())
                .fold(f64::INFINITY, f64::min)
        };
        k.require(
            flange_z <= 0.0 || lowest > 0.0,
            "cell.station.fixed_gripper.tcp_height",
            f.tcp_height,
            &format!(
                "puts the fixed gripper (tilt {} rad) {:.4} m into the table: raise it",
                f.tilt, -lowest
            ),
        );
        k.finish()?;
        obstacles::check_place(self, path)?;
        // A cell where the arm reaches no task square or no station pose gives every stage
        // nothing to do and every plan "graph disconnected": refuse it here, naming the value.
        if let Ok(r) = self.reachability() {
            let mut k = Checker::new(path);
            k.require(
                r.station_reached > 0,
                "cell.station.position",
                format!("{:?}", self.station.position),
                &format!(
                    "is beyond the arm's reach: no IK solution for a top-down grasp at any of the {} station poses \
                     (plane, pin and fixed-gripper heights x {} yaws; {:.2} m from the base axis)",
                    r.station_total,
                    REACH_YAWS,
                    self.station.position[0].hypot(self.station.position[1])
                ),
            );
            k.require(
                r.grid_reached > 0,
                "cell.grid",
                format!("origin {:?}, {} x {} squares of {} m", self.grid.origin, self.grid.nx, self.grid.ny, self.grid.square),
                &format!(
                    "no square is reachable: no IK solution for a top-down grasp {REACH_HEIGHT} m above any square's \
                     centre on the table, at any of {REACH_YAWS} yaws"
                ),
            );
            k.finish()?;
        }
        Ok(())
    }

    /// How much of the task grid and the station the arm can reach: a grid square counts when a
    /// top-down TCP pose (approach axis pointing down) [`REACH_HEIGHT`] above its centre has an
    /// IK solution within the joint limits at one of [`REACH_YAWS`] yaws, and its centre is on the
    /// table; the station poses are top-down TCP poses at each of those yaws at three heights
    /// (a plane placement, the pin's top and the fixed gripper's TCP, each plus
    /// [`REACH_HEIGHT`]). Kinematics only: collisions are the reach stage's business.
    pub fn reachability(&self) -> Result<Reachability, crate::kinematics::KinematicsError> {
        use crate::math::Vector3;
        let arm = crate::kinematics::Arm::from_model(&self.robot)?;
        let tcp_t_flange = self.gripper.flange_t_tcp().inverse();
        let down =
            nalgebra::UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
        let reaches = |x: f64, y: f64, z: f64| {
            (0..REACH_YAWS).any(|i| {
                let yaw = i as f64 * std::f64::consts::TAU / REACH_YAWS as f64;
                let mut world_t_tcp = pose_xyz_yaw(x, y, z, yaw);
                world_t_tcp.rotation *= down;
                !arm.ik(&(world_t_tcp * tcp_t_flange)).is_empty()
            })
        };
        let on_table = |x: f64, y: f64| {
            x >= self.table.x[0]
                && x <= self.table.x[1]
                && y >= self.table.y[0]
                && y <= self.table.y[1]
        };
        let mut grid_reached = 0;
        for i in 0..self.grid.nx {
            for j in 0..self.grid.ny {
                let [x, y] = self.grid.position(i, j);
                if on_table(x, y) && reaches(x, y, REACH_HEIGHT) {
                    grid_reached += 1;
                }
            }
        }
        let [sx, sy] = self.station.position;
        let heights = [
            0.0,
            self.station.pin.height,
            self.station.fixed_gripper.tcp_height,
        ];
        let mut station_reached = 0;
        for h in heights {
            for i in 0..REACH_YAWS {
                let yaw = i as f64 * std::f64::consts::TAU / REACH_YAWS as f64;
                let mut world_t_tcp = pose_xyz_yaw(sx, sy, h + REACH_HEIGHT, yaw);
                world_t_tcp.rotation *= down;
                if !arm.ik(&(world_t_tcp * tcp_t_flange)).is_empty() {
                    station_reached += 1;
                }
            }
        }
        Ok(Reachability {
            grid_reached,
            grid_total: (self.grid.nx * self.grid.ny) as usize,
            station_reached,
            station_total: heights.len() * REACH_YAWS,
        })
    }
}

/// Height of the TCP above the surface in the reachability check, m (a small part's grasp).
pub const REACH_HEIGHT: f64 = 0.02;
/// Yaw samples of the reachability check (the TCP turned about world z).
pub const REACH_YAWS: usize = 8;

/// What [`Cell::reachability`] found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Reachability {
    /// Grid squares the arm reaches.
    pub grid_reached: usize,
    /// Grid squares.
    pub grid_total: usize,
    /// Station poses the arm reaches.
    pub station_reached: usize,
    /// Station poses checked.
    pub station_total: usize,
}

impl std::fmt::Display for Reachability {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let pct = |a: usize, b: usize| {
            if b == 0 {
                0.0
            } else {
                100.0 * a as f64 / b as f64
            }
        };
        write!(
            f,
            "the arm reaches {} of {} grid squares ({:.1} %) and {} of {} station poses ({:.1} %) top-down (IK only)",
            self.grid_reached,
            self.grid_total,
            pct(self.grid_reached, self.grid_total),
            self.station_reached,
            self.station_total,
            pct(self.station_reached, self.station_total)
        )
    }
}
