//! Loading one object's data and one graph from the database, with cached prepared statements
//! and primary-key lookups only.

use super::graph::{Graph, GraspData, ObjectData, PlacementData, StationNode};
use super::StoreError;
use crate::ids::{GraspId, GraspSet, NodeId, PlacementId};
use crate::math::{pose_from_parts, pose_xyz_yaw, Pose};
use crate::support::{Support, SupportSet};
use rusqlite::{params, Connection, Row};
use std::path::Path;

/// Context for errors: the file, and a helper to wrap SQLite errors.
pub(super) struct Ctx<'a> {
    pub path: &'a Path,
    pub conn: &'a Connection,
}

impl Ctx<'_> {
    pub fn sql(&self, source: rusqlite::Error) -> StoreError {
        StoreError::Sql {
            path: self.path.to_path_buf(),
            source,
        }
    }
    pub fn corrupt(&self, what: String) -> StoreError {
        StoreError::Corrupt {
            path: self.path.to_path_buf(),
            what,
        }
    }
}

fn pose_at(row: &Row, first: usize) -> rusqlite::Result<Option<Pose>> {
    let f = |i: usize| row.get::<_, f64>(first + i);
    Ok(pose_from_parts(
        [f(0)?, f(1)?, f(2)?],
        [f(3)?, f(4)?, f(5)?, f(6)?],
    ))
}

/// Loads an object's grasps, placements, usable plane grasps and k values.
pub(super) fn load_object(c: &Ctx, id: u32, name: &str) -> Result<ObjectData, StoreError> {
    let part_box = load_part_box(c, id)?;
    let grasps = load_grasps(c, id, name)?;
    let placements = load_placements(c, id, name, grasps.len())?;
    let usable = load_usable(c, id, name, &placements, grasps.len())?;
    let ks = load_ks(c, id)?;
    Ok(ObjectData {
        id,
        name: name.to_string(),
        part_box,
        grasps,
        placements,
        usable,
        ks,
    })
}

/// The part's collision box, from the object's bounding box.
fn load_part_box(c: &Ctx, id: u32) -> Result<crate::shapes::Obb, StoreError> {
    let sql = |e| c.sql(e);
    let mut st = c
        .conn
        .prepare_cached(
            "SELECT box_min_x, box_min_y, box_min_z, box_max_x, box_max_y, box_max_z \
             FROM objects WHERE object_id = ?1",
        )
        .map_err(sql)?;
    let (lo, hi) = st
        .query_row([id], |r| {
            Ok((
                [r.get(0)?, r.get(1)?, r.get(2)?],
                [r.get(3)?, r.get(4)?, r.get(5)?],
            ))
        })
        .map_err(sql)?;
    Ok(ObjectData::part_box_of(lo, hi))
}

/// The object's grasps by id (ids checked dense from 0).
fn load_grasps(c: &Ctx, id: u32, name: &str) -> Result<Vec<GraspData>, StoreError> {
    let sql = |e| c.sql(e);
    let mut grasps = Vec::new();
    let mut st = c
        .conn
        .prepare_cached(
            "SELECT grasp_id, px, py, pz, qw, qx, qy, qz, jaw_width FROM grasps \
             WHERE object_id = ?1 ORDER BY grasp_id",
        )
        .map_err(sql)?;
    let mut rows = st.query([id]).map_err(sql)?;
    while let Some(r) = rows.next().map_err(sql)? {
        let gid: i64 = r.get(0).map_err(sql)?;
        let pose = pose_at(r, 1).map_err(sql)?;
        let jaw_width: f64 = r.get(8).map_err(sql)?;
        match pose {
            Some(object_t_tcp) if gid == grasps.len() as i64 && jaw_width.is_finite() => grasps
                .push(GraspData {
                    object_t_tcp,
                    jaw_width,
                }),
            _ => {
                return Err(c.corrupt(format!(
                    "grasps: object {name} grasp {gid}: bad pose, width or id"
                )))
            }
        }
    }
    Ok(grasps)
}

/// The object's placements by id (ids checked dense, fixed grasps below `grasp_count`).
fn load_placements(
    c: &Ctx,
    id: u32,
    name: &str,
    grasp_count: usize,
) -> Result<Vec<PlacementData>, StoreError> {
    let sql = |e| c.sql(e);
    let mut placements = Vec::new();
    let mut st = c
        .conn
        .prepare_cached(
            "SELECT placement_id, support, fixed_grasp_id, px, py, pz, qw, qx, qy, qz FROM placements \
             WHERE object_id = ?1 ORDER BY placement_id",
        )
        .map_err(sql)?;
    let mut rows = st.query([id]).map_err(sql)?;
    while let Some(r) = rows.next().map_err(sql)? {
        let pid: i64 = r.get(0).map_err(sql)?;
        let support: String = r.get(1).map_err(sql)?;
        let fixed: Option<i64> = r.get(2).map_err(sql)?;
        let pose = pose_at(r, 3).map_err(sql)?;
        let bad =
            |what: &str| c.corrupt(format!("placements: object {name} placement {pid}: {what}"));
        if pid != placements.len() as i64 {
            return Err(bad("ids are not dense from 0"));
        }
        let support = Support::from_name(&support)
            .ok_or_else(|| bad(&format!("unknown support `{support}`")))?;
        let station_t_object = pose.ok_or_else(|| bad("bad pose"))?;
        let fixed_grasp = match fixed {
            Some(g) if g >= 0 && (g as usize) < grasp_count => Some(GraspId(g as u32)),
            Some(g) if g >= 0 => return Err(bad(&format!("fixed grasp {g} out of range"))),
            _ => None,
        };
        placements.push(PlacementData {
            support,
            station_t_object,
            fixed_grasp,
        });
    }
    Ok(placements)
}

/// The usable grasps of each plane placement (empty for the other supports).
fn load_usable(
    c: &Ctx,
    id: u32,
    name: &str,
    placements: &[PlacementData],
    grasp_count: usize,
) -> Result<Vec<Vec<GraspId>>, StoreError> {
    let sql = |e| c.sql(e);
    // Per plane placement, a primary-key range (a join over placements scans every row).
    let mut usable = vec![Vec::new(); placements.len()];
    let mut st = c
        .conn
        .prepare_cached("SELECT grasp_id FROM placement_grasps WHERE object_id = ?1 AND placement_id = ?2 ORDER BY grasp_id")
        .map_err(sql)?;
    for (p, pl) in placements.iter().enumerate() {
        if pl.support != Support::Plane {
            continue;
        }
        let mut rows = st.query(params![id, p as i64]).map_err(sql)?;
        while let Some(r) = rows.next().map_err(sql)? {
            let g: i64 = r.get(0).map_err(sql)?;
            if g < 0 || g as usize >= grasp_count {
                return Err(c.corrupt(format!(
                    "placement_grasps: object {name} placement {p}: grasp {g} out of range"
                )));
            }
            usable[p].push(GraspId(g as u32));
        }
    }
    Ok(usable)
}

/// The k values the object was clustered for, after 0 (every grasp).
fn load_ks(c: &Ctx, id: u32) -> Result<Vec<u32>, StoreError> {
    let sql = |e| c.sql(e);
    let mut ks = vec![0u32];
    let mut st = c
        .conn
        .prepare_cached("SELECT DISTINCT k FROM cluster_members WHERE object_id = ?1 ORDER BY k")
        .map_err(sql)?;
    let mut rows = st.query([id]).map_err(sql)?;
    while let Some(r) = rows.next().map_err(sql)? {
        let k: i64 = r.get(0).map_err(sql)?;
        if k > 0 {
            ks.push(k as u32);
        }
    }
    Ok(ks)
}

/// The grasp ids of the k set, as a membership vector.
fn k_set(c: &Ctx, object: &ObjectData, grasps: GraspSet) -> Result<Vec<bool>, StoreError> {
    let n = object.grasps.len();
    let k = match grasps {
        GraspSet::All => return Ok(vec![true; n]),
        GraspSet::Clustered(k) => k,
    };
    let mut in_k = vec![false; n];
    let mut st = c
        .conn
        .prepare_cached(
            "SELECT grasp_id FROM cluster_members WHERE object_id = ?1 AND k = ?2 AND representative = 1",
        )
        .map_err(|e| c.sql(e))?;
    let mut rows = st.query(params![object.id, k]).map_err(|e| c.sql(e))?;
    while let Some(r) = rows.next().map_err(|e| c.sql(e))? {
        let g: i64 = r.get(0).map_err(|e| c.sql(e))?;
        match in_k.get_mut(g as usize) {
            Some(slot) if g >= 0 => *slot = true,
            _ => {
                return Err(c.corrupt(format!(
                    "cluster_members: object {} k {k}: grasp {g} out of range",
                    object.name
                )))
            }
        }
    }
    Ok(in_k)
}

/// Loads the graph of `object` for a support set and k (k must be one of `object.ks`).
pub(super) fn load_graph(
    c: &Ctx,
    object: &ObjectData,
    supports: SupportSet,
    grasps: GraspSet,
) -> Result<Graph, StoreError> {
    let sql = |e| c.sql(e);
    let mask = supports.bits();
    let k = grasps.k();
    let in_k = k_set(c, object, grasps)?;

    // Nodes of the graph of k whose support is in the set; `local` maps node ids to indices.
    let mut nodes: Vec<StationNode> = Vec::new();
    let mut local: Vec<u32> = Vec::new();
    let mut st = c
        .conn
        .prepare_cached(
            "SELECT n.node_id, n.placement_id, n.yaw FROM graph_nodes g \
             JOIN nodes n ON n.object_id = g.object_id AND n.node_id = g.node_id \
             WHERE g.object_id = ?1 AND g.k = ?2 AND (g.mask & ?3) = g.mask ORDER BY n.node_id",
        )
        .map_err(sql)?;
    let mut rows = st.query(params![object.id, k, mask]).map_err(sql)?;
    while let Some(r) = rows.next().map_err(sql)? {
        let (id, pid, yaw): (i64, i64, f64) = (
            r.get(0).map_err(sql)?,
            r.get(1).map_err(sql)?,
            r.get(2).map_err(sql)?,
        );
        let p = object
            .placements
            .get(pid as usize)
            .filter(|_| pid >= 0 && id >= 0 && yaw.is_finite())
            .ok_or_else(|| {
                c.corrupt(format!(
                    "nodes: object {} node {id}: placement {pid} or yaw {yaw} invalid",
                    object.name
                ))
            })?;
        let idx = id as usize;
        if local.len() <= idx {
            local.resize(idx + 1, u32::MAX);
        }
        local[idx] = nodes.len() as u32;
        nodes.push(StationNode {
            id: NodeId(id as u32),
            placement: PlacementId(pid as u32),
            support: p.support,
            yaw,
            station_t_object: pose_xyz_yaw(0.0, 0.0, 0.0, yaw) * p.station_t_object,
            options: Vec::new(),
        });
    }
    super::reach::load_options(c, object, &in_k, &local, &mut nodes)?;

    let candidates = object
        .usable
        .iter()
        .map(|u| u.iter().copied().filter(|g| in_k[g.0 as usize]).collect())
        .collect();
    Ok(Graph::new(supports, grasps, in_k, nodes, candidates))
}
