//! A planning request and the errors of bad input.

use crate::cell::{ConfigError, Table};
use crate::ids::PlacementId;
use crate::kinematics::KinematicsError;
use crate::math::{pose_xyz_yaw, Pose};
use crate::store::StoreError;
use crate::support::{Support, SupportSet};
use crate::task::{Nearest, Tolerance};

/// A pose of the part resting on the table: a plane placement (its `station_T_object`) carried to
/// (x, y) and turned by yaw about world z: `world_T_object = Trans(x, y, 0) * Rz(yaw) * station_T_object`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TablePose {
    /// A plane placement of the object.
    pub placement: PlacementId,
    /// World x, m.
    pub x: f64,
    /// World y, m.
    pub y: f64,
    /// Rotation about world z, rad.
    pub yaw: f64,
}

impl TablePose {
    /// Parses "PLACEMENT,X,Y,YAW" (metres, radians), e.g. "3,0.5,0.1,1.57".
    pub fn parse(text: &str) -> Result<TablePose, QueryError> {
        let bad = |reason: &str| QueryError::BadTablePose {
            text: text.to_string(),
            reason: reason.to_string(),
        };
        let parts: Vec<&str> = text.split(',').map(str::trim).collect();
        if parts.len() != 4 {
            return Err(bad("expected PLACEMENT,X,Y,YAW"));
        }
        let placement = parts[0]
            .parse::<u32>()
            .map_err(|_| bad("the placement must be a non-negative integer"))?;
        let mut v = [0.0; 3];
        for (slot, p) in v.iter_mut().zip(&parts[1..]) {
            *slot = p
                .parse::<f64>()
                .map_err(|_| bad(&format!("`{p}` is not a number")))?;
        }
        Ok(TablePose {
            placement: PlacementId(placement),
            x: v[0],
            y: v[1],
            yaw: v[2],
        })
    }

    /// From `[placement, x, y, yaw]` (the C ABI's form): the placement must be a whole number
    /// in range.
    pub fn from_array(a: [f64; 4]) -> Result<TablePose, QueryError> {
        let p = a[0];
        if !(p.is_finite() && p >= 0.0 && p.fract() == 0.0 && p <= u32::MAX as f64) {
            return Err(QueryError::BadTablePose {
                text: format!("{a:?}"),
                reason: format!("placement {p} is not a non-negative whole number"),
            });
        }
        Ok(TablePose {
            placement: PlacementId(p as u32),
            x: a[1],
            y: a[2],
            yaw: a[3],
        })
    }

    /// The part in the world, given the placement's `station_T_object`.
    pub fn world_t_object(&self, station_t_object: &Pose) -> Pose {
        pose_xyz_yaw(self.x, self.y, 0.0, self.yaw) * station_t_object
    }
}

/// What to plan: move `object` from `start` to `goal` on the table, regrasping on the station's
/// supports of `supports`, with the grasp set of `k` (0: every grasp).
#[derive(Clone, Debug, PartialEq)]
pub struct PlanRequest {
    /// The object's name.
    pub object: String,
    /// The supports the station offers.
    pub supports: SupportSet,
    /// The grasp set: 0 for every grasp, else the k cluster representatives.
    pub k: u32,
    /// Where the part rests now.
    pub start: TablePose,
    /// Where it must rest in the end.
    pub goal: TablePose,
}

/// Bad input (or an unreadable database or cell): an error, not a plan.
#[derive(Debug, thiserror::Error)]
pub enum QueryError {
    /// The database could not be read, or names no such object, k or placement.
    #[error(transparent)]
    Store(#[from] StoreError),
    /// The cell description is invalid.
    #[error(transparent)]
    Cell(#[from] ConfigError),
    /// The robot's kinematic description is invalid.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// The placement of a task pose is not a plane placement.
    #[error("{end} placement {placement} of `{object}` is a {support} placement; a task pose needs a plane placement")]
    NotPlanePlacement {
        /// "start" or "goal".
        end: &'static str,
        /// The object.
        object: String,
        /// The placement.
        placement: u32,
        /// Its support.
        support: Support,
    },
    /// The pick checker cannot model the cell.
    #[error("cell: {0}")]
    Pick(#[from] crate::pick::PickError),
    /// The station fixtures cannot be modelled.
    #[error("cell station: {0}")]
    Scene(#[from] crate::pick::SceneError),
    /// A task pose value is NaN or infinite.
    #[error("{end} {field} = {value} is not finite")]
    NonFinite {
        /// "start" or "goal".
        end: &'static str,
        /// "x", "y" or "yaw".
        field: &'static str,
        /// The value.
        value: f64,
    },
    /// A task position is off the table.
    #[error("{end} position ({x}, {y}) is off the table (x in {table_x:?}, y in {table_y:?})")]
    OffTable {
        /// "start" or "goal".
        end: &'static str,
        /// World x, m.
        x: f64,
        /// World y, m.
        y: f64,
        /// The table's x range.
        table_x: [f64; 2],
        /// The table's y range.
        table_y: [f64; 2],
    },
    /// The support set is empty.
    #[error("the support set is empty")]
    EmptySupports,
    /// A task pose could not be parsed.
    #[error("bad task pose `{text}`: {reason}")]
    BadTablePose {
        /// The input.
        text: String,
        /// What is wrong.
        reason: String,
    },
    /// The database was built with another cell (or robot or gripper file) than the one given.
    #[error(
        "{db}: the database was built with cell digest {recorded} ({recorded_file}), but {cell} (with its robot and \
         gripper files) has digest {current}; rebuild the database with this cell (make graph, after the stages \
         the cell changed: grasps if the gripper did, else placements and reach), or pass the cell it was built with"
    )]
    CellMismatch {
        /// The database.
        db: std::path::PathBuf,
        /// The cell file given.
        cell: std::path::PathBuf,
        /// The digest in the database's `meta.cell_sha256`.
        recorded: String,
        /// `meta.cell_file`, the cell file it was built with.
        recorded_file: String,
        /// The digest of the given cell's files now.
        current: String,
    },
    /// A support set could not be parsed.
    #[error(
        "bad support set `{0}`: expected names among plane, pin, gripper joined by ',' or '+'"
    )]
    BadSupports(String),
    /// A task could not be read (`crate::task`).
    #[error(transparent)]
    BadTask(#[from] crate::task::TaskError),
    /// A motion file beside the robot or gripper file is bad (the transits' timing).
    #[error(transparent)]
    Motion(#[from] crate::export::ExportError),
    /// A snapping tolerance is not a finite non-negative number.
    #[error("{0}")]
    BadTolerance(String),
    /// A pose given as a matrix holds a NaN or an infinite value.
    #[error("{end} pose is not finite")]
    NonFinitePose {
        /// "start" or "goal".
        end: &'static str,
    },
    /// A measured start pose is not a resting pose of the part within the tolerance.
    #[error(
        "{end} pose of `{object}` is not a resting pose within {:.1} deg and {:.1} mm: the nearest is {}",
        .tolerance.angle.to_degrees(), .tolerance.height * 1e3, nearest_text(.nearest)
    )]
    NotResting {
        /// "start" (or "goal").
        end: &'static str,
        /// The object.
        object: String,
        /// The nearest plane placement and how far it is (`None`: the object has none).
        nearest: Option<Nearest>,
        /// The tolerance used.
        tolerance: Tolerance,
    },
    /// A goal pose is neither a resting pose nor a free pose whose part clears the cell.
    #[error(
        "goal pose of `{object}` is neither a resting pose within {:.1} deg and {:.1} mm (the nearest is {}) nor a free \
         pose clear of the cell: the part's box {why}",
        .tolerance.angle.to_degrees(), .tolerance.height * 1e3, nearest_text(.nearest)
    )]
    GoalNotClear {
        /// The object.
        object: String,
        /// The nearest plane placement and how far it is.
        nearest: Option<Nearest>,
        /// The tolerance used.
        tolerance: Tolerance,
        /// What the part's box meets.
        why: String,
    },
}

fn nearest_text(n: &Option<Nearest>) -> String {
    n.map_or_else(
        || "none: the object has no plane placement".to_string(),
        |n| n.to_string(),
    )
}

/// Checks a task pose's numbers and that it lies on the table.
pub(super) fn check_pose(
    end: &'static str,
    p: &TablePose,
    table: &Table,
) -> Result<(), QueryError> {
    for (field, value) in [("x", p.x), ("y", p.y), ("yaw", p.yaw)] {
        if !value.is_finite() {
            return Err(QueryError::NonFinite { end, field, value });
        }
    }
    let on = p.x >= table.x[0] && p.x <= table.x[1] && p.y >= table.y[0] && p.y <= table.y[1];
    if !on {
        return Err(QueryError::OffTable {
            end,
            x: p.x,
            y: p.y,
            table_x: table.x,
            table_y: table.y,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_poses_parse_and_reject_bad_text() {
        let p = TablePose::parse("3, 0.5,-0.1,1.57").unwrap();
        assert_eq!(
            p,
            TablePose {
                placement: PlacementId(3),
                x: 0.5,
                y: -0.1,
                yaw: 1.57
            }
        );
        for bad in ["3,0.5,0.1", "-1,0,0,0", "a,0,0,0", "1,0,x,0", "1,0,0,0,0"] {
            assert!(
                matches!(TablePose::parse(bad), Err(QueryError::BadTablePose { .. })),
                "{bad}"
            );
        }
        assert!(TablePose::from_array([1.5, 0.0, 0.0, 0.0]).is_err());
        assert!(TablePose::from_array([f64::NAN, 0.0, 0.0, 0.0]).is_err());
        assert_eq!(
            TablePose::from_array([2.0, 0.1, 0.2, 0.3])
                .unwrap()
                .placement,
            PlacementId(2)
        );
        let table = Table {
            x: [-0.5, 1.2],
            y: [-1.0, 1.0],
        };
        assert!(check_pose("start", &p, &table).is_ok());
        let nan = TablePose { yaw: f64::NAN, ..p };
        let e = check_pose("goal", &nan, &table).unwrap_err().to_string();
        assert!(e.contains("goal yaw = NaN"), "{e}");
        let off = TablePose { x: 2.0, ..p };
        assert!(matches!(
            check_pose("start", &off, &table),
            Err(QueryError::OffTable { .. })
        ));
    }
}
