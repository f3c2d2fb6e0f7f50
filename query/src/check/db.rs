//! What the plan checker reads from `regrasp.sqlite`, with its own SQL (not through the
//! planner's store), once per object and k.

use crate::ids::GraspSet;
use crate::math::{pose_from_parts, Pose, Vector3};
use crate::shapes::Obb;
use crate::support::Support;
use rusqlite::Connection;
use std::collections::{BTreeSet, HashMap};

/// A placement as the checker sees it.
#[derive(Clone, Copy, Debug)]
pub struct CheckPlacement {
    /// Its support.
    pub support: Support,
    /// `support_T_object` (plane: the table frame at the task position; station: the station
    /// frame).
    pub support_t_object: Pose,
    /// The fixed gripper's jaw width for a gripper placement, m.
    pub fixed_jaw: Option<f64>,
}

/// A station node: its placement and yaw.
#[derive(Clone, Copy, Debug)]
pub struct CheckNode {
    /// The placement.
    pub placement: u32,
    /// Rotation about the station's vertical axis, rad.
    pub yaw: f64,
    /// Its support, as stored with the node.
    pub support: Support,
}

/// One object's rows.
#[derive(Debug)]
pub struct CheckObject {
    /// Grasps by id: `object_T_tcp` and jaw width.
    pub grasps: Vec<(Pose, f64)>,
    /// Placements by id.
    pub placements: Vec<CheckPlacement>,
    /// Station nodes by id.
    pub nodes: HashMap<u32, CheckNode>,
    /// The part's box in the object frame (the `objects` row's), for free goals.
    pub part_box: Obb,
    /// Per k: the grasp ids of the k set and the nodes of its graph.
    pub ks: HashMap<u32, (BTreeSet<u32>, BTreeSet<u32>)>,
    id: i64,
}

fn support(name: &str) -> rusqlite::Result<Support> {
    Support::from_name(name)
        .ok_or_else(|| rusqlite::Error::InvalidColumnName(format!("support `{name}`")))
}

fn pose(r: &rusqlite::Row, at: usize) -> rusqlite::Result<Pose> {
    let f = |i: usize| r.get::<_, f64>(at + i);
    let (p, q) = ([f(0)?, f(1)?, f(2)?], [f(3)?, f(4)?, f(5)?, f(6)?]);
    pose_from_parts(p, q)
        .ok_or_else(|| rusqlite::Error::InvalidColumnName(format!("pose {p:?} {q:?} is not rigid")))
}

impl CheckObject {
    /// Reads an object's grasps, placements and nodes.
    pub fn load(db: &Connection, name: &str) -> rusqlite::Result<CheckObject> {
        let (id, part_box): (i64, Obb) = db.query_row(
            "SELECT object_id, box_min_x, box_min_y, box_min_z, box_max_x, box_max_y, box_max_z \
             FROM objects WHERE name = ?1",
            [name],
            |r| {
                let f = |i: usize| r.get::<_, f64>(i);
                Ok((
                    r.get(0)?,
                    Obb::from_min_max(
                        Vector3::new(f(1)?, f(2)?, f(3)?),
                        Vector3::new(f(4)?, f(5)?, f(6)?),
                    ),
                ))
            },
        )?;
        let mut st = db.prepare("SELECT grasp_id, px, py, pz, qw, qx, qy, qz, jaw_width FROM grasps WHERE object_id = ?1 ORDER BY grasp_id")?;
        let mut grasps = Vec::new();
        for (i, row) in st
            .query_map([id], |r| {
                Ok((r.get::<_, i64>(0)?, pose(r, 1)?, r.get::<_, f64>(8)?))
            })?
            .enumerate()
        {
            let (g, p, w) = row?;
            if g != i as i64 {
                return Err(rusqlite::Error::InvalidColumnName(format!(
                    "grasp ids not dense at {g}"
                )));
            }
            grasps.push((p, w));
        }
        let mut st = db.prepare(
            "SELECT p.placement_id, p.support, p.px, p.py, p.pz, p.qw, p.qx, p.qy, p.qz, g.jaw_width \
             FROM placements p LEFT JOIN grasps g ON g.object_id = p.object_id AND g.grasp_id = p.fixed_grasp_id \
             WHERE p.object_id = ?1 ORDER BY p.placement_id",
        )?;
        let mut placements = Vec::new();
        for row in st.query_map([id], |r| {
            Ok(CheckPlacement {
                support: support(&r.get::<_, String>(1)?)?,
                support_t_object: pose(r, 2)?,
                fixed_jaw: r.get(9)?,
            })
        })? {
            placements.push(row?);
        }
        let mut st = db.prepare(
            "SELECT node_id, placement_id, yaw, support FROM nodes WHERE object_id = ?1",
        )?;
        let mut nodes = HashMap::new();
        for row in st.query_map([id], |r| {
            Ok((
                r.get::<_, u32>(0)?,
                CheckNode {
                    placement: r.get(1)?,
                    yaw: r.get(2)?,
                    support: support(&r.get::<_, String>(3)?)?,
                },
            ))
        })? {
            let (n, node) = row?;
            nodes.insert(n, node);
        }
        Ok(CheckObject {
            grasps,
            placements,
            nodes,
            part_box,
            ks: HashMap::new(),
            id,
        })
    }

    /// The k set's grasps and graph nodes (read once per k).
    pub fn k_sets(
        &mut self,
        db: &Connection,
        k: u32,
    ) -> rusqlite::Result<&(BTreeSet<u32>, BTreeSet<u32>)> {
        if !self.ks.contains_key(&k) {
            let ids = |sql: &str| -> rusqlite::Result<BTreeSet<u32>> {
                let mut st = db.prepare(sql)?;
                let rows = st.query_map(rusqlite::params![self.id, k], |r| r.get::<_, u32>(0))?;
                rows.collect()
            };
            let grasps = match GraspSet::from_k(k) {
                GraspSet::All => (0..self.grasps.len() as u32).collect(),
                GraspSet::Clustered(_) => ids("SELECT grasp_id FROM cluster_members WHERE object_id = ?1 AND k = ?2 AND representative = 1")?,
            };
            let nodes = ids("SELECT node_id FROM graph_nodes WHERE object_id = ?1 AND k = ?2")?;
            self.ks.insert(k, (grasps, nodes));
        }
        Ok(&self.ks[&k])
    }
}
