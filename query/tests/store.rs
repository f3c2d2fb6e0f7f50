//! The graph database reader on the fixture: schema checks, typed errors, and graphs that
//! match a brute-force reading of the tables.

mod support;

use regrasp_query::ids::{GraspId, GraspSet};
use regrasp_query::store::{GraphDb, StoreError};
use regrasp_query::support::{Support, SupportSet};
use rusqlite::Connection;
use support::fixture;

#[test]
fn another_schema_version_is_refused_naming_file_and_versions() {
    let (_dir, f) = fixture::temp(999);
    let e = GraphDb::open(&f.path).err().expect("refused");
    assert!(matches!(e, StoreError::SchemaVersion { .. }), "{e}");
    let msg = e.to_string();
    assert!(
        msg.contains(&f.path.display().to_string())
            && msg.contains("999")
            && msg.contains(&format!(
                "version {}",
                regrasp_query::store::schema::SCHEMA_VERSION
            )),
        "{msg}"
    );
}

#[test]
fn missing_and_foreign_files_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("none.sqlite");
    assert!(matches!(
        GraphDb::open(&missing),
        Err(StoreError::Open { .. })
    ));
    let other = dir.path().join("other.sqlite");
    Connection::open(&other)
        .unwrap()
        .execute_batch("CREATE TABLE t (x INTEGER);")
        .unwrap();
    let e = GraphDb::open(&other).err().unwrap();
    assert!(matches!(e, StoreError::NotRegraspDb { .. }), "{e}");
}

#[test]
fn unknown_object_and_k_are_typed_errors() {
    let (_dir, f) = fixture::current();
    let mut db = GraphDb::open(&f.path).unwrap();
    assert_eq!(db.object_names(), vec!["bar"]);
    let e = db
        .graph("nut", SupportSet::PAPER[0], GraspSet::All)
        .unwrap_err();
    assert!(
        matches!(&e, StoreError::UnknownObject { name, known } if name == "nut" && known == "bar"),
        "{e}"
    );
    let e = db
        .graph("bar", SupportSet::PAPER[0], GraspSet::Clustered(5))
        .unwrap_err();
    assert!(
        matches!(&e, StoreError::UnknownK { k: 5, available, .. } if available == "0, 3, 6"),
        "{e}"
    );
}

#[test]
fn graphs_match_a_brute_force_reading_of_the_tables() {
    let (_dir, f) = fixture::current();
    let mut db = GraphDb::open(&f.path).unwrap();
    let sql = Connection::open(&f.path).unwrap();
    regrasp_query::store::sql::expand_reach(&sql, &f.path, &[]).unwrap();
    for set in SupportSet::PAPER {
        for k in [0u32, 3, 6] {
            let loaded = db.graph("bar", set, GraspSet::from_k(k)).unwrap();
            assert!(!loaded.cached);
            let g = &loaded.graph;
            let in_k: Vec<u32> = if k == 0 {
                (0..16).collect()
            } else {
                let mut st = sql.prepare("SELECT grasp_id FROM cluster_members WHERE k = ?1 AND representative = 1 ORDER BY grasp_id").unwrap();
                st.query_map([k], |r| r.get(0))
                    .unwrap()
                    .map(Result::unwrap)
                    .collect()
            };
            // Nodes: every node of the support set, gripper nodes only when their fixed grasp is in k.
            let want_nodes: Vec<u32> = (0..f.nodes as u32)
                .filter(|&n| {
                    let support: String = sql
                        .query_row("SELECT support FROM nodes WHERE node_id = ?1", [n], |r| {
                            r.get(0)
                        })
                        .unwrap();
                    let s = Support::from_name(&support).unwrap();
                    set.contains(s) && (s != Support::Gripper || in_k.contains(&f.fixed_grasp))
                })
                .collect();
            assert_eq!(
                g.nodes.iter().map(|n| n.id.0).collect::<Vec<_>>(),
                want_nodes,
                "{} k {k}",
                set.name()
            );
            let feasible = |n: u32| -> Vec<u32> {
                let mut st = sql
                    .prepare("SELECT grasp_id FROM reach WHERE node_id = ?1 ORDER BY grasp_id")
                    .unwrap();
                st.query_map([n], |r| r.get(0))
                    .unwrap()
                    .map(Result::unwrap)
                    .filter(|g| in_k.contains(g))
                    .collect()
            };
            for node in &g.nodes {
                assert_eq!(
                    node.options.iter().map(|o| o.grasp.0).collect::<Vec<_>>(),
                    feasible(node.id.0)
                );
            }
            // Neighbours: the nodes sharing a feasible grasp of k, which is what the pipeline's
            // edges table stores (edges whose two supports are in the set).
            let mask = i64::from(set.bits());
            let mut st = sql
                .prepare("SELECT node_a, node_b FROM edges WHERE k = ?1 AND (mask & ?2) = mask")
                .unwrap();
            let stored: std::collections::BTreeSet<(u32, u32)> = st
                .query_map(rusqlite::params![k, mask], |r| Ok((r.get(0)?, r.get(1)?)))
                .unwrap()
                .map(Result::unwrap)
                .collect();
            let mut walked = std::collections::BTreeSet::new();
            for (i, a) in g.nodes.iter().enumerate() {
                let fa = feasible(a.id.0);
                for v in g.neighbours(i as u32) {
                    let b = &g.nodes[v as usize];
                    assert!(
                        feasible(b.id.0).iter().any(|x| fa.contains(x)),
                        "{}-{} share no grasp",
                        a.id,
                        b.id
                    );
                    walked.insert((a.id.0.min(b.id.0), a.id.0.max(b.id.0)));
                }
            }
            assert_eq!(walked, stored, "{} k {k}", set.name());
            // Candidates of plane placements: usable grasps in the k set.
            for p in 0..6u32 {
                let mut st = sql.prepare("SELECT grasp_id FROM placement_grasps WHERE placement_id = ?1 ORDER BY grasp_id").unwrap();
                let want: Vec<GraspId> = st
                    .query_map([p], |r| r.get(0))
                    .unwrap()
                    .map(Result::unwrap)
                    .filter(|g| in_k.contains(g))
                    .map(GraspId)
                    .collect();
                assert_eq!(g.candidates[p as usize], want);
            }
            assert!(
                db.graph("bar", set, GraspSet::from_k(k)).unwrap().cached,
                "second load comes from the cache"
            );
        }
    }
    assert!(
        f.reach_rows > 20,
        "the fixture has a graph worth searching: {} reach rows",
        f.reach_rows
    );
}
