//! A task's ends made into search ends: table poses checked, measured poses snapped, free goal
//! poses checked for the part's clearance, each with the record of how it was understood.

use super::ends::End;
use super::request::{check_pose, QueryError, TablePose};
use crate::cell::Cell;
use crate::ids::GraspId;
use crate::math::Pose;
use crate::plan::{ResolvedEnd, Step};
use crate::store::{Graph, ObjectData, StoreError};
use crate::support::{Support, SupportSet};
use crate::task::{snap, GoalPose, Snapped, StartPose, Tolerance};

/// How far the part's box may reach below the table top at a free goal, m: a box resting on
/// the table touches it to rounding, and a part set down on a fixture standing on the table may
/// have its box graze the top.
pub const FREE_GOAL_TABLE_SLACK: f64 = 0.001;

/// The start of a task as a search end.
pub(super) fn start(
    cell: &Cell,
    object: &ObjectData,
    graph: &Graph,
    s: &StartPose,
    tol: &Tolerance,
) -> Result<(End, ResolvedEnd), QueryError> {
    match s {
        StartPose::Table(p) => table_end(cell, object, graph, "start", p, None),
        StartPose::Measured(m) => {
            finite("start", m)?;
            let snapped = snap(object, m, tol).map_err(|nearest| QueryError::NotResting {
                end: "start",
                object: object.name.clone(),
                nearest,
                tolerance: *tol,
            })?;
            table_end(cell, object, graph, "start", &snapped.pose, Some(&snapped))
        }
    }
}

/// One goal pose (a yaw range already expanded) as a search end. A free goal's candidates are
/// every grasp of the k set.
pub(super) fn goal(
    cell: &Cell,
    object: &ObjectData,
    graph: &Graph,
    supports: SupportSet,
    g: &GoalPose,
    tol: &Tolerance,
) -> Result<(End, ResolvedEnd), QueryError> {
    match g {
        GoalPose::Table(p) => table_end(cell, object, graph, "goal", p, None),
        GoalPose::Pose(m) => {
            finite("goal", m)?;
            match snap(object, m, tol) {
                Ok(snapped) => {
                    table_end(cell, object, graph, "goal", &snapped.pose, Some(&snapped))
                }
                Err(nearest) => {
                    clearance(cell, supports, object, m).map_err(|why| {
                        QueryError::GoalNotClear {
                            object: object.name.clone(),
                            nearest,
                            tolerance: *tol,
                            why,
                        }
                    })?;
                    let resolved = ResolvedEnd {
                        placement: None,
                        table_pose: None,
                        object_pose: Step::rows(m),
                        snap_angle: None,
                        snap_height: None,
                    };
                    let k_grasps = (0..graph.in_k.len() as u32)
                        .filter(|&g| graph.in_k[g as usize])
                        .map(GraspId)
                        .collect();
                    Ok((End::new(None, *m, k_grasps), resolved))
                }
            }
        }
        GoalPose::YawRange { .. } => {
            unreachable!("yaw ranges are expanded before they become ends")
        }
    }
}

fn finite(end: &'static str, m: &Pose) -> Result<(), QueryError> {
    let ok = m
        .translation
        .vector
        .iter()
        .chain(m.rotation.coords.iter())
        .all(|v| v.is_finite());
    if ok {
        Ok(())
    } else {
        Err(QueryError::NonFinitePose { end })
    }
}

/// A table pose checked (numbers, on the table, a plane placement), with its candidates.
fn table_end(
    cell: &Cell,
    object: &ObjectData,
    graph: &Graph,
    end: &'static str,
    p: &TablePose,
    snapped: Option<&Snapped>,
) -> Result<(End, ResolvedEnd), QueryError> {
    check_pose(end, p, &cell.table)?;
    let Some(pl) = object.placements.get(p.placement.0 as usize) else {
        return Err(StoreError::BadPlacement {
            object: object.name.clone(),
            placement: p.placement.0,
            count: object.placements.len(),
        }
        .into());
    };
    if pl.support != Support::Plane {
        return Err(QueryError::NotPlanePlacement {
            end,
            object: object.name.clone(),
            placement: p.placement.0,
            support: pl.support,
        });
    }
    let world = p.world_t_object(&pl.station_t_object);
    let resolved = ResolvedEnd {
        placement: Some(p.placement.0),
        table_pose: Some([p.x, p.y, p.yaw]),
        object_pose: Step::rows(&world),
        snap_angle: snapped.map(|s| s.angle),
        snap_height: snapped.map(|s| s.height),
    };
    Ok((
        End::new(
            Some(p.placement),
            world,
            graph.candidates[p.placement.0 as usize].clone(),
        ),
        resolved,
    ))
}

/// Whether the part's box at a free goal clears the table, the station fixtures of the support
/// set and the cell's obstacles; else what it meets.
fn clearance(
    cell: &Cell,
    supports: SupportSet,
    object: &ObjectData,
    world_t_object: &Pose,
) -> Result<(), String> {
    let part = object.part_box.transformed(world_t_object);
    let below = -part.min_z();
    if below > FREE_GOAL_TABLE_SLACK {
        return Err(format!("reaches {:.1} mm below the table top", below * 1e3));
    }
    let scene = super::checker::task_scene(cell, supports).map_err(|e| e.to_string())?;
    match scene
        .obstacles()
        .iter()
        .find(|o| o.shape.hits_obb(&part, 0.0))
    {
        Some(o) => Err(format!("meets the {}", o.name)),
        None => Ok(()),
    }
}
