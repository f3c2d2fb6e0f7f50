//! The SQLite schema of `regrasp.sqlite`: written by the pipeline's graph stage, read by the
//! planner. It is a public interface (users query it with SQL), so it is defined once, here.
//!
//! Conventions: ids are per object and dense from 0; `k = 0` means "before clustering" (every
//! grasp); a support mask has bit 0 for the plane, bit 1 for the pin and bit 2 for the gripper.

/// The schema version stored in `meta`; the reader refuses any other.
pub const SCHEMA_VERSION: u32 = 1;

/// The tables, indexes and views, in creation order.
pub const DDL: &str = r#"
CREATE TABLE meta (
  key   TEXT PRIMARY KEY,
  value TEXT NOT NULL
);
-- One row per object: its mesh hash and the part's box (object frame) used for arm collisions.
CREATE TABLE objects (
  object_id   INTEGER PRIMARY KEY,
  name        TEXT NOT NULL UNIQUE,
  mesh_sha256 TEXT NOT NULL,
  grasp_count INTEGER NOT NULL,
  volume      REAL NOT NULL,
  com_x REAL NOT NULL, com_y REAL NOT NULL, com_z REAL NOT NULL,
  box_min_x REAL NOT NULL, box_min_y REAL NOT NULL, box_min_z REAL NOT NULL,
  box_max_x REAL NOT NULL, box_max_y REAL NOT NULL, box_max_z REAL NOT NULL
);
CREATE TABLE grasps (
  object_id INTEGER NOT NULL REFERENCES objects(object_id),
  grasp_id  INTEGER NOT NULL,
  px REAL NOT NULL, py REAL NOT NULL, pz REAL NOT NULL,
  qw REAL NOT NULL, qx REAL NOT NULL, qy REAL NOT NULL, qz REAL NOT NULL,
  jaw_width REAL NOT NULL,
  quality   REAL NOT NULL,
  family    TEXT NOT NULL,
  PRIMARY KEY (object_id, grasp_id)
) WITHOUT ROWID;
-- The k values in the database; 0 is "before clustering".
CREATE TABLE ks (k INTEGER PRIMARY KEY);
CREATE TABLE cluster_members (
  object_id INTEGER NOT NULL,
  k         INTEGER NOT NULL,
  grasp_id  INTEGER NOT NULL,
  cluster   INTEGER NOT NULL,
  representative INTEGER NOT NULL,
  PRIMARY KEY (object_id, k, grasp_id)
) WITHOUT ROWID;
CREATE TABLE placements (
  object_id    INTEGER NOT NULL,
  placement_id INTEGER NOT NULL,
  support      TEXT NOT NULL,
  fixed_grasp_id INTEGER,
  px REAL NOT NULL, py REAL NOT NULL, pz REAL NOT NULL,
  qw REAL NOT NULL, qx REAL NOT NULL, qy REAL NOT NULL, qz REAL NOT NULL,
  stability REAL NOT NULL,
  PRIMARY KEY (object_id, placement_id)
) WITHOUT ROWID;
-- Robot grasps whose gripper hits neither the table nor the support at the placement.
CREATE TABLE placement_grasps (
  object_id    INTEGER NOT NULL,
  placement_id INTEGER NOT NULL,
  grasp_id     INTEGER NOT NULL,
  PRIMARY KEY (object_id, placement_id, grasp_id)
) WITHOUT ROWID;
CREATE TABLE support_sets (
  name TEXT PRIMARY KEY,
  mask INTEGER NOT NULL UNIQUE
);
-- Nodes of the upper layer: a placement at the station with one sampled rotation about the
-- station's vertical axis (world_T_object = world_T_station * Rz(yaw) * station_T_object).
CREATE TABLE nodes (
  object_id    INTEGER NOT NULL,
  node_id      INTEGER NOT NULL,
  placement_id INTEGER NOT NULL,
  sample       INTEGER NOT NULL,
  yaw          REAL NOT NULL,
  support      TEXT NOT NULL,
  mask         INTEGER NOT NULL,
  PRIMARY KEY (object_id, node_id)
) WITHOUT ROWID;
-- Which nodes belong to the graph of each k (gripper nodes only when their fixed grasp is a
-- representative for k; every node for k = 0).
CREATE TABLE graph_nodes (
  object_id INTEGER NOT NULL,
  k         INTEGER NOT NULL,
  node_id   INTEGER NOT NULL,
  mask      INTEGER NOT NULL,
  PRIMARY KEY (object_id, k, node_id)
) WITHOUT ROWID;
-- Feasible robot grasps at station nodes: approach, grasp and lift on one IK branch, no collision.
CREATE TABLE reach (
  object_id INTEGER NOT NULL,
  node_id   INTEGER NOT NULL,
  grasp_id  INTEGER NOT NULL,
  branch    INTEGER NOT NULL,
  approach_q1 REAL NOT NULL, approach_q2 REAL NOT NULL, approach_q3 REAL NOT NULL,
  approach_q4 REAL NOT NULL, approach_q5 REAL NOT NULL, approach_q6 REAL NOT NULL,
  grasp_q1 REAL NOT NULL, grasp_q2 REAL NOT NULL, grasp_q3 REAL NOT NULL,
  grasp_q4 REAL NOT NULL, grasp_q5 REAL NOT NULL, grasp_q6 REAL NOT NULL,
  lift_q1 REAL NOT NULL, lift_q2 REAL NOT NULL, lift_q3 REAL NOT NULL,
  lift_q4 REAL NOT NULL, lift_q5 REAL NOT NULL, lift_q6 REAL NOT NULL,
  PRIMARY KEY (object_id, node_id, grasp_id)
) WITHOUT ROWID;
-- Infeasible (node, grasp) pairs, counted by reason (the rows themselves stay in reach.parquet).
CREATE TABLE reach_failures (
  object_id INTEGER NOT NULL,
  node_id   INTEGER NOT NULL,
  reason    TEXT NOT NULL,
  count     INTEGER NOT NULL,
  PRIMARY KEY (object_id, node_id, reason)
) WITHOUT ROWID;
-- Edges of the upper layer for each k: two nodes sharing at least one grasp of the k set that is
-- feasible at both; node_a < node_b; mask is the union of the two nodes' support bits.
CREATE TABLE edges (
  object_id   INTEGER NOT NULL,
  k           INTEGER NOT NULL,
  node_a      INTEGER NOT NULL,
  node_b      INTEGER NOT NULL,
  grasp_count INTEGER NOT NULL,
  mask        INTEGER NOT NULL,
  PRIMARY KEY (object_id, k, node_a, node_b)
) WITHOUT ROWID;

CREATE INDEX reach_by_grasp ON reach (object_id, grasp_id);
CREATE INDEX placements_by_support ON placements (object_id, support);

-- The grasps of each k: every grasp for k = 0, the representatives otherwise.
CREATE VIEW k_grasps AS
  SELECT g.object_id, 0 AS k, g.grasp_id FROM grasps g
  UNION ALL
  SELECT object_id, k, grasp_id FROM cluster_members WHERE representative = 1;

-- The grasps an edge carries (feasible at both ends, in the k set).
CREATE VIEW edge_grasps AS
  SELECT e.object_id, e.k, e.node_a, e.node_b, ra.grasp_id
  FROM edges e
  JOIN reach ra ON ra.object_id = e.object_id AND ra.node_id = e.node_a
  JOIN reach rb ON rb.object_id = e.object_id AND rb.node_id = e.node_b AND rb.grasp_id = ra.grasp_id
  JOIN k_grasps kg ON kg.object_id = e.object_id AND kg.k = e.k AND kg.grasp_id = ra.grasp_id;

-- Graph complexity per object, support set and k: the paper's Table II is one query on it.
CREATE VIEW graph_complexity AS
  SELECT o.name AS object, s.name AS support_set, kk.k AS k,
    (SELECT COUNT(*) FROM graph_nodes n
       WHERE n.object_id = o.object_id AND n.k = kk.k AND (n.mask & s.mask) = n.mask) AS nodes,
    (SELECT COUNT(*) FROM edges e
       WHERE e.object_id = o.object_id AND e.k = kk.k AND (e.mask & s.mask) = e.mask) AS edges
  FROM objects o CROSS JOIN support_sets s CROSS JOIN ks kk;

-- Placements per object and support.
CREATE VIEW placement_counts AS
  SELECT o.name AS object, p.support, COUNT(*) AS placements
  FROM placements p JOIN objects o USING (object_id)
  GROUP BY o.name, p.support;

-- Usable and feasible grasps per station node.
CREATE VIEW node_grasps AS
  SELECT o.name AS object, n.node_id, n.support, n.placement_id, n.sample,
    (SELECT COUNT(*) FROM placement_grasps pg
       WHERE pg.object_id = n.object_id AND pg.placement_id = n.placement_id) AS usable,
    (SELECT COUNT(*) FROM reach r WHERE r.object_id = n.object_id AND r.node_id = n.node_id) AS feasible
  FROM nodes n JOIN objects o USING (object_id);
"#;
