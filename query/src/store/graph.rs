//! The in-memory form of one object's data and of its regrasp graph for one support set and k,
//! as the planner reads them.

use crate::ids::{GraspId, GraspSet, NodeId, PlacementId};
use crate::kinematics::Branch;
use crate::math::{Pose, Vector3};
use crate::shapes::Obb;
use crate::support::{Support, SupportSet};

/// A robot grasp of the object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GraspData {
    /// The TCP in the object frame.
    pub object_t_tcp: Pose,
    /// Jaw width at the grasp (pad to pad), m.
    pub jaw_width: f64,
}

/// A stable placement of the object on a support.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlacementData {
    /// The support.
    pub support: Support,
    /// The object in the station frame (origin on the table at the station, axes as the
    /// world's; the pin's foot is its origin, the fixed gripper stands on its z axis). Plane and
    /// pin placements may turn freely about its z axis (their yaw here is canonical).
    pub station_t_object: Pose,
    /// For a gripper placement, the grasp of the fixed gripper holding the part.
    pub fixed_grasp: Option<GraspId>,
}

/// What the database holds for one object, independent of support set and k.
#[derive(Clone, Debug)]
pub struct ObjectData {
    /// `objects.object_id`.
    pub id: u32,
    /// The object's name.
    pub name: String,
    /// The part's bounding box in the object frame, used for the held part's collisions, m.
    pub part_box: Obb,
    /// Grasps, indexed by `GraspId`.
    pub grasps: Vec<GraspData>,
    /// Placements, indexed by `PlacementId`.
    pub placements: Vec<PlacementData>,
    /// For each placement, its usable grasps (gripper clear of table and support), ascending;
    /// filled for plane placements only (the others are only used through `reach`).
    pub usable: Vec<Vec<GraspId>>,
    /// The k values with a graph, ascending (0 first).
    pub ks: Vec<u32>,
}

impl ObjectData {
    /// The part box from the object-frame corners stored in `objects`.
    pub(crate) fn part_box_of(min: [f64; 3], max: [f64; 3]) -> Obb {
        Obb::from_min_max(Vector3::from(min), Vector3::from(max))
    }
}

/// Joint values at the three poses of one pick or place, on one IK branch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    /// The IK branch used at all three poses.
    pub branch: Branch,
    /// At the approach pose (TCP retreated along its approach axis, gripper open), rad.
    pub approach: [f64; 6],
    /// At the grasp pose, rad.
    pub grasp: [f64; 6],
    /// At the lift pose (raised in world z), rad.
    pub lift: [f64; 6],
}

/// A feasible robot grasp at a station node (a `reach` row).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StationOption {
    /// The robot grasp.
    pub grasp: GraspId,
    /// The IK branch the reach stage found (the joints are recomputed online for a plan's steps).
    pub branch: Branch,
}

/// A node of the upper layer: a placement at the station with one sampled rotation.
#[derive(Clone, Debug, PartialEq)]
pub struct StationNode {
    /// `nodes.node_id`.
    pub id: NodeId,
    /// The placement.
    pub placement: PlacementId,
    /// Its support.
    pub support: Support,
    /// The rotation about the station's vertical axis, rad.
    pub yaw: f64,
    /// `Rz(yaw) * station_T_object` of the placement: the object in the station frame at this
    /// node (world_T_object is the cell's world_T_station times this).
    pub station_t_object: Pose,
    /// The feasible grasps of the k set, ascending by grasp id.
    pub options: Vec<StationOption>,
}

/// The regrasp graph of one object for one support set and k, as its two layers: station
/// nodes, and inside each the grasps feasible there. Two nodes are joined (the `edges` table)
/// exactly when they share a grasp, so the planner walks the graph through `nodes_of_grasp`
/// and never holds the edge list (millions of rows for k = 0).
#[derive(Clone, Debug)]
pub struct Graph {
    /// The support set.
    pub supports: SupportSet,
    /// The grasp set.
    pub grasps: GraspSet,
    /// Whether each grasp id is in the k set.
    pub in_k: Vec<bool>,
    /// Station nodes whose support is in the set and that belong to the graph of k.
    pub nodes: Vec<StationNode>,
    /// Per grasp id: the nodes where it is feasible, ascending, each with the IK branch of the
    /// grasp there (the option's branch, kept here so that walking a grasp's nodes reads one
    /// contiguous list: at k = 0 a search walks millions of these).
    pub nodes_of_grasp: Vec<Vec<(u32, Branch)>>,
    /// `nodes_of_grasp` as bit sets, word-major: bit i of `node_bits[w * grasp_count + g]` says
    /// whether grasp g is feasible at node 64 w + i, so that the nodes of a set of grasps are
    /// found 64 at a time (a word of every grasp is one contiguous run).
    pub node_bits: Vec<u64>,
    /// Per placement id: its usable grasps in the k set (plane placements only), ascending.
    pub candidates: Vec<Vec<GraspId>>,
}

impl Graph {
    /// The graph of these nodes, with the per-grasp indexes (`nodes_of_grasp`, `node_bits`)
    /// derived from their options; `in_k` has one entry per grasp id of the object.
    ///
    /// Performance: O(reach entries + nodes x grasps / 64).
    pub fn new(
        supports: SupportSet,
        grasps: GraspSet,
        in_k: Vec<bool>,
        nodes: Vec<StationNode>,
        candidates: Vec<Vec<GraspId>>,
    ) -> Graph {
        let grasp_count = in_k.len();
        let mut nodes_of_grasp: Vec<Vec<(u32, Branch)>> = vec![Vec::new(); grasp_count];
        let mut node_bits = vec![0u64; nodes.len().div_ceil(64) * grasp_count];
        for (n, node) in nodes.iter().enumerate() {
            for o in &node.options {
                let g = o.grasp.0 as usize;
                nodes_of_grasp[g].push((n as u32, o.branch));
                node_bits[n / 64 * grasp_count + g] |= 1 << (n % 64);
            }
        }
        Graph {
            supports,
            grasps,
            in_k,
            nodes,
            nodes_of_grasp,
            node_bits,
            candidates,
        }
    }

    /// The 64-node word `w` of every grasp's node set, by grasp id (see `node_bits`).
    pub fn node_word(&self, w: usize) -> &[u64] {
        let g = self.nodes_of_grasp.len();
        &self.node_bits[w * g..(w + 1) * g]
    }

    /// The neighbours of a node (local indices, ascending): the nodes sharing a grasp with it.
    ///
    /// Performance: O(sum over its grasps of their node counts); for inspection and tests.
    pub fn neighbours(&self, node: u32) -> Vec<u32> {
        let mut out: Vec<u32> = self.nodes[node as usize]
            .options
            .iter()
            .flat_map(|o| {
                self.nodes_of_grasp[o.grasp.0 as usize]
                    .iter()
                    .map(|&(v, _)| v)
            })
            .filter(|&v| v != node)
            .collect();
        out.sort_unstable();
        out.dedup();
        out
    }
}
