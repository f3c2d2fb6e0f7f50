//! Brute force over the fixture's tables: the fewest regrasps of a task, with the pick check
//! as the oracle at the task poses and `reach` at the station, and none of the planner's
//! search code.

#![allow(dead_code)]

use super::fixture;
use regrasp_query::planner::{
    CellPickCheck, PickCheck, PickQuery, PickScene, PlanRequest, TablePose,
};
use regrasp_query::support::Support;

/// Brute force over the tables: the fewest regrasps, with the pick check as the oracle at the
/// task poses and `reach` at the station (no search code of the planner).
pub fn fewest_regrasps(db: &std::path::Path, r: &PlanRequest) -> Option<u32> {
    let cell = fixture::cell();
    let check = CellPickCheck::new(&cell).unwrap();
    let sql = rusqlite::Connection::open(db).unwrap();
    regrasp_query::store::sql::expand_reach(&sql, db, &[]).unwrap();
    let ids = |q: &str, a: i64| -> Vec<u32> {
        let mut st = sql.prepare(q).unwrap();
        st.query_map([a], |row| row.get(0))
            .unwrap()
            .map(Result::unwrap)
            .collect()
    };
    let in_k: Vec<u32> = if r.k == 0 {
        (0..16).collect()
    } else {
        ids(
            "SELECT grasp_id FROM cluster_members WHERE representative = 1 AND k = ?1",
            r.k as i64,
        )
    };
    let grasps = fixture::grasps();
    let feasible_at = |p: &TablePose| -> Vec<u32> {
        let station_t_object = fixture::plane_placements()[p.placement.0 as usize];
        let world = p.world_t_object(&station_t_object);
        ids(
            "SELECT grasp_id FROM placement_grasps WHERE placement_id = ?1",
            p.placement.0 as i64,
        )
        .into_iter()
        .filter(|g| in_k.contains(g))
        .filter(|&g| {
            let (gp, w) = grasps[g as usize];
            let q = PickQuery {
                world_t_object: &world,
                grasp: regrasp_query::ids::GraspId(g),
                object_t_tcp: &gp,
                jaw_width: w,
                part_box: &fixture::part_box(),
                scene: PickScene::Task(r.supports),
            };
            check.check(&q).is_ok()
        })
        .collect()
    };
    let (s, g) = (feasible_at(&r.start), feasible_at(&r.goal));
    if s.iter().any(|x| g.contains(x)) {
        return Some(0);
    }
    let nodes: Vec<Vec<u32>> = (0..25)
        .map(|n| {
            let support: String = sql
                .query_row("SELECT support FROM nodes WHERE node_id = ?1", [n], |row| {
                    row.get(0)
                })
                .unwrap();
            let s = Support::from_name(&support).unwrap();
            let in_graph = r.supports.contains(s) && (s != Support::Gripper || in_k.contains(&13));
            let f = ids("SELECT grasp_id FROM reach WHERE node_id = ?1", n);
            if in_graph {
                f.into_iter().filter(|x| in_k.contains(x)).collect()
            } else {
                Vec::new()
            }
        })
        .collect();
    let share = |a: &[u32], b: &[u32]| a.iter().any(|x| b.contains(x));
    let mut dist: Vec<Option<u32>> = nodes.iter().map(|f| share(f, &s).then_some(1)).collect();
    for level in 1..25 {
        if (0..25).any(|n| dist[n] == Some(level) && share(&nodes[n], &g)) {
            return Some(level);
        }
        for a in 0..25 {
            if dist[a] == Some(level) {
                for b in 0..25 {
                    if dist[b].is_none() && share(&nodes[a], &nodes[b]) {
                        dist[b] = Some(level + 1);
                    }
                }
            }
        }
    }
    None
}
