//! The cell: table, task grid, and the support station with its pin and fixed gripper.

use super::{read_toml, Checker, ConfigError, GripperModel, RobotModel};
use crate::math::{pose_xyz_yaw, Pose};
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

/// The gripper fixed in the cell, pointing up, on a box mount standing on the table.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FixedGripper {
    /// Height of its TCP above the table, m.
    pub tcp_height: f64,
    /// Rotation of its closing axis about world z, rad (0: closing along world y).
    pub yaw: f64,
    /// Side of the square mount between the table and the gripper's flange, m.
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

    /// The pose of the fixed gripper's TCP in the world: approach axis (z) pointing up.
    pub fn world_t_fixed_tcp(&self) -> Pose {
        let f = &self.fixed_gripper;
        pose_xyz_yaw(self.position[0], self.position[1], f.tcp_height, f.yaw)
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
}

impl Cell {
    /// Reads and validates a cell file and the robot and gripper files it names (paths relative to
    /// the cell file's folder).
    pub fn from_file(path: &Path) -> Result<Cell, ConfigError> {
        let file: CellFile = read_toml(path)?;
        let c = file.cell;
        let mut k = Checker::new(path);
        k.range("cell.approach_distance", c.approach_distance, 0.0, 0.5);
        k.range("cell.lift_height", c.lift_height, 0.0, 0.5);
        for (name, r) in [("cell.table.x", c.table.x), ("cell.table.y", c.table.y)] {
            k.require(
                r[0].is_finite() && r[1].is_finite() && r[0] < r[1],
                name,
                format!("{r:?}"),
                "must be an increasing finite range",
            );
        }
        k.require(c.grid.nx > 0 && c.grid.nx <= 1000, "cell.grid.nx", c.grid.nx, "must be in 1..=1000");
        k.require(c.grid.ny > 0 && c.grid.ny <= 1000, "cell.grid.ny", c.grid.ny, "must be in 1..=1000");
        k.range("cell.grid.square", c.grid.square, 0.001, 1.0);
        k.range("cell.grid.origin[0]", c.grid.origin[0], -10.0, 10.0);
        k.range("cell.grid.origin[1]", c.grid.origin[1], -10.0, 10.0);
        k.range("cell.station.position[0]", c.station.position[0], -10.0, 10.0);
        k.range("cell.station.position[1]", c.station.position[1], -10.0, 10.0);
        k.range("cell.station.table_friction", c.station.table_friction, 0.0, 2.0);
        k.range("cell.station.pin.radius", c.station.pin.radius, 0.001, 0.1);
        k.range("cell.station.pin.height", c.station.pin.height, 0.005, 1.0);
        k.range("cell.station.pin.friction", c.station.pin.friction, 0.0, 2.0);
        k.range("cell.station.fixed_gripper.tcp_height", c.station.fixed_gripper.tcp_height, 0.05, 2.0);
        k.range("cell.station.fixed_gripper.yaw", c.station.fixed_gripper.yaw, -7.0, 7.0);
        k.range("cell.station.fixed_gripper.mount_side", c.station.fixed_gripper.mount_side, 0.005, 1.0);
        let g = &c.grid;
        let (gx0, gx1) = (g.origin[0], g.origin[0] + g.nx as f64 * g.square);
        let (gy0, gy1) = (g.origin[1], g.origin[1] + g.ny as f64 * g.square);
        let [sx, sy] = c.station.position;
        k.require(
            !(sx > gx0 && sx < gx1 && sy > gy0 && sy < gy1),
            "cell.station.position",
            format!("{:?}", c.station.position),
            "must lie outside the task grid",
        );
        k.finish()?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let robot_path = dir.join(&c.robot);
        let gripper_path = dir.join(&c.gripper);
        let robot = RobotModel::from_file(&robot_path)?;
        let gripper = GripperModel::from_file(&gripper_path)?;
        let mut k = Checker::new(path);
        let mount_top = c.station.fixed_gripper.tcp_height - gripper.tcp_offset;
        k.require(
            mount_top > 0.0,
            "cell.station.fixed_gripper.tcp_height",
            c.station.fixed_gripper.tcp_height,
            "must exceed the gripper's tcp_offset (its mount must stand on the table)",
        );
        k.finish()?;
        Ok(Cell {
            path: path.to_path_buf(),
            robot_path,
            gripper_path,
            robot,
            gripper,
            table: c.table,
            grid: c.grid,
            station: c.station,
            approach_distance: c.approach_distance,
            lift_height: c.lift_height,
        })
    }
}
