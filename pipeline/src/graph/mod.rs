//! Stage 6, graph: loads every object's artifacts into `regrasp.sqlite`, with the regrasp graph
//! (station nodes and edges per k) and SQL views of its complexity.
//!
//! Graph model (two layers, after Wan and Harada): upper-layer nodes are placements at the
//! station, one per sampled rotation about its vertical axis; the lower layer, inside a node, is
//! the set of grasps feasible there (reach). Two nodes are joined when a grasp of the k set is
//! feasible at both. The task's own start and goal nodes are added online by the planner.

pub mod build;
mod lower;
mod sqlite;

pub use build::{build_graphs, plane_usable_pairs, station_nodes, Edge, KGraph, Node};
pub use lower::LowerLayer;
pub use sqlite::{write_database, DatabaseWriter, GraphDbError};

use crate::artifacts::reach::ReachColumns;
use crate::clusters::StoredClustering;
use crate::grasps::Grasp;
use crate::placements::PlacementRow;
use regrasp_query::ids::{GraspId, PlacementId};
use regrasp_query::math::{Point3, Real};

/// Everything the database holds for one object.
#[derive(Clone, Debug)]
pub struct ObjectGraph {
    /// The object's name.
    pub name: String,
    /// Its mesh hash.
    pub mesh_sha256: String,
    /// The mesh's bounding box in the object frame (the part's collision box for the arm).
    pub aabb: (Point3, Point3),
    /// Volume, m³.
    pub volume: Real,
    /// Centre of mass, object frame.
    pub com: Point3,
    /// Grasps by id.
    pub grasps: Vec<Grasp>,
    /// Clusterings by k.
    pub clusterings: Vec<StoredClustering>,
    /// Placements by id.
    pub placements: Vec<PlacementRow>,
    /// Usable (placement, grasp) pairs.
    pub placement_grasps: Vec<(PlacementId, GraspId)>,
    /// Station nodes.
    pub nodes: Vec<Node>,
    /// The reach rows, as columns.
    pub reach: ReachColumns,
    /// The node of each reach row.
    pub reach_nodes: Vec<u32>,
    /// The graph per k (k = 0 first).
    pub graphs: Vec<KGraph>,
    /// The lower layer as the database stores it.
    pub lower: LowerLayer,
}

impl ObjectGraph {
    /// Assembles an object's graph from its artifacts.
    #[allow(clippy::too_many_arguments)]
    pub fn assemble(
        name: String,
        mesh_sha256: String,
        aabb: (Point3, Point3),
        volume: Real,
        com: Point3,
        grasps: Vec<Grasp>,
        clusterings: Vec<StoredClustering>,
        placements: Vec<PlacementRow>,
        placement_grasps: Vec<(PlacementId, GraspId)>,
        reach: ReachColumns,
    ) -> ObjectGraph {
        let (nodes, reach_nodes) = station_nodes(&placements, &reach);
        let feasible: Vec<(u32, GraspId)> = (0..reach.len())
            .filter(|&r| reach.feasible(r))
            .map(|r| (reach_nodes[r], GraspId(reach.grasp[r])))
            .collect();
        let graphs = build_graphs(&placements, grasps.len(), &clusterings, &nodes, &feasible);
        let lower = LowerLayer::of(&reach, &reach_nodes, nodes.len(), grasps.len());
        ObjectGraph {
            name,
            mesh_sha256,
            aabb,
            volume,
            com,
            grasps,
            clusterings,
            placements,
            placement_grasps,
            nodes,
            reach,
            reach_nodes,
            graphs,
            lower,
        }
    }
}
