//! The SQLite schema of `regrasp.sqlite`: written by the pipeline's graph stage, read by the
//! planner. It is a public interface (users query it with SQL), so it is defined once, here.
//!
//! Conventions: ids are per object and dense from 0; `k = 0` means "before clustering" (every
//! grasp); a support mask has bit 0 for the plane, bit 1 for the pin and bit 2 for the gripper.

/// The schema version stored in `meta`; the reader refuses any other.
pub const SCHEMA_VERSION: u32 = 3;

/// The tables, indexes and views, in creation order (a writer may fill the tables between
/// `TABLES` and `INDEXES`, which is faster than maintaining the indexes row by row).
pub const DDL: &str = concat!(tables!(), indexes!());

/// The indexes of the query's access paths.
pub const INDEXES: &str = indexes!();

/// The tables and views.
pub const TABLES: &str = tables!();

macro_rules! indexes {
    () => {
        "
CREATE INDEX placements_by_support ON placements (object_id, support);
"
    };
}
use indexes;

macro_rules! tables {
    () => {
        r#"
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
-- Robot grasps whose gripper hits neither the table nor the support at a plane placement (the
-- start and goal candidates of a task). For the station's pin and gripper placements the usable
-- pairs are in placement_grasps.parquet and the feasible ones in reach.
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
  -- Robot grasps usable at the placement (reach checked each of them here), and feasible.
  usable       INTEGER NOT NULL,
  feasible     INTEGER NOT NULL,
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
-- Feasible robot grasps at station nodes (approach, grasp and lift on one IK branch, no
-- collision), 64 nodes a row: node ids first_node .. first_node + node_count - 1. grasp_bits is a
-- raw DEFLATE stream of node_count bitsets of ceil(grasp_count / 8) bytes (bit g % 8, least
-- significant first, of byte g / 8 set when grasp g is feasible at the node); branches is a raw
-- DEFLATE stream of one byte per set bit, in node then grasp order: the IK branch index
-- (regrasp_query::store::lower). SQL cannot inflate them: `query sql` expands them into a
-- temporary table `reach (object_id, node_id, grasp_id, branch)` with the views `edges` and
-- `edge_grasps` over it. The joint values are not stored: the planner recomputes them on this
-- branch for the steps of a plan (the pick check is a pure function of the node and the grasp).
CREATE TABLE reach_chunks (
  object_id  INTEGER NOT NULL,
  first_node INTEGER NOT NULL,
  node_count INTEGER NOT NULL,
  feasible   INTEGER NOT NULL,
  grasp_bits BLOB NOT NULL,
  branches   BLOB NOT NULL,
  PRIMARY KEY (object_id, first_node)
) WITHOUT ROWID;
-- Infeasible (node, grasp) pairs, counted by reason (the rows themselves stay in reach.parquet).
CREATE TABLE reach_failures (
  object_id INTEGER NOT NULL,
  node_id   INTEGER NOT NULL,
  reason    TEXT NOT NULL,
  count     INTEGER NOT NULL,
  PRIMARY KEY (object_id, node_id, reason)
) WITHOUT ROWID;
-- Nodes and edges of every object's graph for every support set and k (k = 0 included),
-- counted when the database was built.
CREATE TABLE graph_counts (
  object_id   INTEGER NOT NULL,
  support_set TEXT NOT NULL,
  k           INTEGER NOT NULL,
  nodes       INTEGER NOT NULL,
  edges       INTEGER NOT NULL,
  PRIMARY KEY (object_id, support_set, k)
) WITHOUT ROWID;


-- The grasps of each k: every grasp for k = 0, the representatives otherwise.
CREATE VIEW k_grasps AS
  SELECT g.object_id, 0 AS k, g.grasp_id FROM grasps g
  UNION ALL
  SELECT object_id, k, grasp_id FROM cluster_members WHERE representative = 1;

-- Graph complexity per object, support set and k: the paper's Table II is one query on it.
CREATE VIEW graph_complexity AS
  SELECT o.name AS object, c.support_set, c.k, c.nodes, c.edges
  FROM graph_counts c JOIN objects o USING (object_id);

-- Placements per object and support.
CREATE VIEW placement_counts AS
  SELECT o.name AS object, p.support, COUNT(*) AS placements
  FROM placements p JOIN objects o USING (object_id)
  GROUP BY o.name, p.support;

-- Usable and feasible grasps per station node.
CREATE VIEW node_grasps AS
  SELECT o.name AS object, n.node_id, n.support, n.placement_id, n.sample, n.usable, n.feasible
  FROM nodes n JOIN objects o USING (object_id);
"#
    };
}
use tables;

/// The pair-level views of the lower layer, created in the `temp` schema by
/// [`crate::store::sql::expand_reach`] over its temporary `reach` table (a database file holds the
/// pairs packed in `reach_chunks`, which SQL cannot read).
pub const PAIR_VIEWS: &str = r#"
-- Edges of the upper layer: two nodes of the graph of k sharing at least one grasp of the k set
-- feasible at both (node_a < node_b; mask is the union of the two nodes' support bits). A view,
-- not a table: an object has hundreds of thousands of edges per k (millions for k = 0), all
-- implied by reach; graph_counts holds their numbers. Filter by object_id and k.
CREATE TEMP VIEW edges AS
  SELECT a.object_id, kg.k, a.node_id AS node_a, b.node_id AS node_b, COUNT(*) AS grasp_count,
         (na.mask | nb.mask) AS mask
  FROM k_grasps kg
  JOIN reach a ON a.object_id = kg.object_id AND a.grasp_id = kg.grasp_id
  JOIN reach b ON b.object_id = kg.object_id AND b.grasp_id = kg.grasp_id AND b.node_id > a.node_id
  JOIN graph_nodes na ON na.object_id = a.object_id AND na.k = kg.k AND na.node_id = a.node_id
  JOIN graph_nodes nb ON nb.object_id = b.object_id AND nb.k = kg.k AND nb.node_id = b.node_id
  GROUP BY a.object_id, kg.k, a.node_id, b.node_id;

-- The grasps an edge carries (feasible at both ends, in the k set).
CREATE TEMP VIEW edge_grasps AS
  SELECT a.object_id, kg.k, a.node_id AS node_a, b.node_id AS node_b, kg.grasp_id
  FROM k_grasps kg
  JOIN reach a ON a.object_id = kg.object_id AND a.grasp_id = kg.grasp_id
  JOIN reach b ON b.object_id = kg.object_id AND b.grasp_id = kg.grasp_id AND b.node_id > a.node_id
  JOIN graph_nodes na ON na.object_id = a.object_id AND na.k = kg.k AND na.node_id = a.node_id
  JOIN graph_nodes nb ON nb.object_id = b.object_id AND nb.k = kg.k AND nb.node_id = b.node_id;

"#;
