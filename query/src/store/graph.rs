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
    /// Each node's options as grasp bit sets, one per IK branch present there (see
    /// [`Graph::branch_sets`]), so that the search's programme combines a node's options a word
    /// of 64 grasps at a time.
    branch_sets: BranchSets,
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
        let branch_sets = BranchSets::new(&nodes, grasp_count);
        Graph {
            supports,
            grasps,
            in_k,
            nodes,
            nodes_of_grasp,
            node_bits,
            branch_sets,
            candidates,
        }
    }

    /// The words of a grasp bit set of this graph (one bit per grasp id).
    pub fn grasp_words(&self) -> usize {
        self.branch_sets.words
    }

    /// Node `v`'s options grouped by IK branch, ascending by branch index: for each branch
    /// present, the set of the node's grasps with that branch (`grasp_words` words, bit g of
    /// word g / 64 for grasp g).
    pub fn branch_sets(&self, v: u32) -> impl Iterator<Item = (u8, &[u64])> + '_ {
        let s = &self.branch_sets;
        let range = s.first[v as usize] as usize..s.first[v as usize + 1] as usize;
        range.map(move |i| (s.branch[i], &s.bits[i * s.words..(i + 1) * s.words]))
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

/// Per node, one grasp bit set per IK branch present among its options, stored flat.
///
/// Size: (node, branch) pairs x grasps / 8 bytes; at k = 0 a few MB per graph, against the
/// options' own 8 bytes per reach entry.
#[derive(Clone, Debug)]
struct BranchSets {
    /// Words per set.
    words: usize,
    /// Per node, the index of its first set (and one past the last node's).
    first: Vec<u32>,
    /// Per set, its branch index.
    branch: Vec<u8>,
    /// The sets, `words` words each.
    bits: Vec<u64>,
}

impl BranchSets {
    fn new(nodes: &[StationNode], grasp_count: usize) -> BranchSets {
        let words = grasp_count.div_ceil(64);
        let mut sets = BranchSets {
            words,
            first: Vec::with_capacity(nodes.len() + 1),
            branch: Vec::new(),
            bits: Vec::new(),
        };
        // One pass over a node's options into a scratch set per branch, then the branches
        // present copied out.
        let mut scratch = vec![0u64; 8 * words];
        for node in nodes {
            sets.first.push(sets.branch.len() as u32);
            let mut present = 0u8;
            for o in &node.options {
                let (b, g) = (o.branch.index() as usize, o.grasp.0 as usize);
                present |= 1 << b;
                scratch[b * words + g / 64] |= 1 << (g % 64);
            }
            for b in 0..8 {
                if present >> b & 1 == 1 {
                    let row = &mut scratch[b * words..(b + 1) * words];
                    sets.branch.push(b as u8);
                    sets.bits.extend_from_slice(row);
                    row.fill(0);
                }
            }
        }
        sets.first.push(sets.branch.len() as u32);
        sets
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ids::{NodeId, PlacementId};
    use crate::rng::SplitMix64;

    #[test]
    fn branch_sets_hold_each_option_once_under_its_branch() {
        // Random options over 150 grasps (three words) on up to eight branches: every option's
        // bit is set in its branch's set and in no other, no other bit is set, the branches
        // come ascending, and a node without options has no set.
        let mut rng = SplitMix64(5);
        let grasps = 150;
        let nodes: Vec<StationNode> = (0..40)
            .map(|n| StationNode {
                id: NodeId(n),
                placement: PlacementId(0),
                support: Support::Plane,
                yaw: 0.0,
                station_t_object: Pose::identity(),
                options: (0..grasps as u32)
                    .filter_map(|g| {
                        let branch = Branch::from_index(rng.below(8) as u8).unwrap();
                        (n % 7 != 0 && rng.below(3) == 0).then_some(StationOption {
                            grasp: GraspId(g),
                            branch,
                        })
                    })
                    .collect(),
            })
            .collect();
        let graph = Graph::new(
            SupportSet::PAPER[0],
            GraspSet::All,
            vec![true; grasps],
            nodes.clone(),
            Vec::new(),
        );
        assert_eq!(graph.grasp_words(), 3);
        for (v, node) in nodes.iter().enumerate() {
            let sets: Vec<(u8, Vec<u64>)> = graph
                .branch_sets(v as u32)
                .map(|(b, s)| (b, s.to_vec()))
                .collect();
            assert!(sets.windows(2).all(|w| w[0].0 < w[1].0));
            let mut want: Vec<(u8, Vec<u64>)> = Vec::new();
            for o in &node.options {
                let b = o.branch.index();
                let at = match want.iter().position(|(x, _)| *x == b) {
                    Some(at) => at,
                    None => {
                        want.push((b, vec![0; 3]));
                        want.len() - 1
                    }
                };
                want[at].1[o.grasp.0 as usize / 64] |= 1 << (o.grasp.0 % 64);
            }
            want.sort();
            assert_eq!(sets, want, "node {v}");
            assert_eq!(sets.is_empty(), node.options.is_empty());
        }
    }
}
