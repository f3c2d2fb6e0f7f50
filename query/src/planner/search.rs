//! The upper-layer search: fewest regrasps first, then the fewest IK branch changes (`cost`),
//! over the station graph with the task's start and goal added.
//!
//! The start reaches every station node where one of its live candidate grasps is feasible
//! (and the goal directly through a candidate of both); the goal likewise. Unchecked start and
//! goal grasps are assumed feasible, with no branch change (optimistic): validation checks the
//! ones a found path uses, and a failure removes that option before the next search.
//!
//! Method: breadth-first layers from the start, until one touches the goal, give the fewest
//! regrasps r; layers from the goal, r deep, then give the nodes on such paths, layer by
//! layer; a dynamic programme over (node, arrival branch) then minimises the branch changes
//! exactly, on grasp bit sets (`programme`).
//!
//! Two shortcuts return the same path as that method, faster (`search_tests` compares them): a
//! direct move is a merge of the two candidate lists, and one regrasp (nearly every task on the
//! dense k = 0 graphs) visits the nodes joining a live start grasp to a live goal grasp in index
//! order, found 64 at a time from `Graph::node_bits`, computing each node's arrival and exit
//! on the programme's grasp sets only when visited and stopping at the first exit with no
//! branch change (no later one can beat it).

use super::cost::branch_change;
use super::ends::End;
use super::layers::layers;
use super::programme::{ready, EndSets, NodeSets, Programme};
use crate::ids::GraspId;
use crate::kinematics::Branch;
use crate::store::Graph;
use std::collections::HashSet;

/// A vertex of the search: the task's start, a station node (local index), or the goal.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Vertex {
    /// The start pose.
    Start,
    /// A station node, by its index in `Graph::nodes`.
    Station(u32),
    /// The goal pose.
    Goal,
}

/// One transfer of the path: the part carried from one vertex to the next with one grasp.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hop {
    /// Where the part is picked.
    pub from: Vertex,
    /// Where it is placed.
    pub to: Vertex,
    /// The grasp that carries it.
    pub grasp: GraspId,
}

/// A found path: hops from the start to the goal, and its (optimistic) branch changes.
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    /// The transfers, in order.
    pub hops: Vec<Hop>,
    /// Branch changes, unchecked ends counting none.
    pub changes: u32,
}

/// The (node, grasp) options at the station ruled out during this query.
pub type Removed = HashSet<(u32, GraspId)>;

/// Whether an option is ruled out (without hashing in the usual case of none).
#[inline]
pub fn is_removed(removed: &Removed, node: u32, g: GraspId) -> bool {
    !removed.is_empty() && removed.contains(&(node, g))
}

const INF: u32 = u32::MAX;

/// Searches the fewest-regrasp path with the fewest branch changes; `None` when the goal cannot
/// be reached even optimistically. Ties go to the lowest grasp id, then the lowest node index.
///
/// Performance: O(reach entries of the graph) for the layers and the programme; no SQL.
pub fn search(graph: &Graph, start: &End, goal: &End, removed: &Removed) -> Option<Path> {
    direct(start, goal)
        .or_else(|| one_regrasp(graph, start, goal, removed))
        .or_else(|| layered(graph, start, goal, removed))
}

/// The general method of the module documentation (without the shortcuts, which give the same
/// path): layers from both ends, then the programme over the nodes on fewest-regrasp paths.
pub(super) fn layered(graph: &Graph, start: &End, goal: &End, removed: &Removed) -> Option<Path> {
    if let Some(path) = direct(start, goal) {
        return Some(path);
    }
    let (r, ds, dg) = fewest_layers(graph, start, goal, removed)?;
    let mut p = Programme::new(graph, removed, r, &ds, &dg, start);
    for h in 1..r as usize {
        p.relax(h);
    }
    let (changes, v, b, g) = p.best_exit(goal)?;
    Some(p.walk_back(changes, v, b, g))
}

/// The fewest regrasps r when there is no direct move (the first start layer touching a live
/// goal grasp), with the layers from the start and, r deep, from the goal; `None` when the
/// goal cannot be reached.
pub(super) fn fewest_layers(
    graph: &Graph,
    start: &End,
    goal: &End,
    removed: &Removed,
) -> Option<(u32, Vec<u32>, Vec<u32>)> {
    let mut goal_grasps = vec![false; graph.nodes_of_grasp.len()];
    for (t, g) in goal.candidates.iter().enumerate() {
        goal_grasps[g.0 as usize] = goal.alive(t);
    }
    let from_start = layers(graph, start, removed, u32::MAX, Some(&goal_grasps));
    let r = from_start.touched?;
    let dg = layers(graph, goal, removed, r, None).dist;
    Some((r, from_start.dist, dg))
}

/// The grasp ids of an end's live candidates, ascending.
fn live_grasps(end: &End) -> Vec<usize> {
    (0..end.candidates.len())
        .filter(|&s| end.alive(s))
        .map(|s| end.candidates[s].0 as usize)
        .collect()
}

/// The best path with exactly one regrasp, as `layered` finds it when the fewest regrasps are
/// one; `None` when no node joins a live start grasp to a live goal grasp (then r != 1).
///
/// The nodes are visited in index order, as `layered`'s last layer is; at each, the arrival
/// from the start and the exit to the goal follow the programme's rules (`programme`: the
/// lowest grasp on a tie), a later node winning only when strictly cheaper. An exit with no
/// change ends the search: nothing after it can be cheaper.
///
/// Performance: O(live candidates) per 64 nodes to find the joining nodes, and O(branches x
/// grasps / 64) word operations per joining node visited; on the optimistic searches usually
/// a few nodes.
fn one_regrasp(graph: &Graph, start: &End, goal: &End, removed: &Removed) -> Option<Path> {
    let (s_live, t_live) = (live_grasps(start), live_grasps(goal));
    let union = |word: &[u64], live: &[usize]| live.iter().fold(0u64, |m, &g| m | word[g]);
    // Built at the first joining node (there is none when the fewest regrasps are two or more).
    let mut sets: Option<(NodeSets, EndSets, EndSets)> = None;
    let mut best: Option<(u32, u32, GraspId, GraspId)> = None;
    for w in 0..graph.nodes.len().div_ceil(64) {
        let word = graph.node_word(w);
        let from_start = union(word, &s_live);
        // Joining a start grasp and a goal grasp, up to removed options (checked per node).
        let mut both = if from_start == 0 {
            0
        } else {
            from_start & union(word, &t_live)
        };
        while both != 0 {
            let v = (w * 64) as u32 + both.trailing_zeros();
            both &= both - 1;
            let bound = best.map_or(INF, |(b, ..)| b);
            let (nodes, s_sets, t_sets) = sets.get_or_insert_with(|| {
                let words = graph.grasp_words();
                (
                    NodeSets::new(graph, removed, |_| true),
                    EndSets::new(start, words),
                    EndSets::new(goal, words),
                )
            });
            let arrival = s_sets.arrival(nodes, v);
            // Every exit costs at least the cheapest arrival: when that cannot beat the bound,
            // the goal side is not looked at.
            if arrival.iter().min().is_none_or(|&c| c >= bound) {
                continue;
            }
            let Some((c, g, from)) = t_sets.exit(nodes, v, &ready(&arrival)) else {
                continue;
            };
            if c >= bound {
                continue;
            }
            let from = from as usize;
            let mine = nodes.get(v, from).expect("an arrival branch is the node's");
            best = Some((c, v, s_sets.arrival_grasp(mine, from, arrival[from]), g));
            if c == 0 {
                break;
            }
        }
        if best.is_some_and(|(c, ..)| c == 0) {
            break;
        }
    }
    let (changes, v, into, out) = best?;
    let hop = |from, to, grasp| Hop { from, to, grasp };
    Some(Path {
        hops: vec![
            hop(Vertex::Start, Vertex::Station(v), into),
            hop(Vertex::Station(v), Vertex::Goal, out),
        ],
        changes,
    })
}

/// The branch changes of a path with what is known now (unchecked ends counting none, as in the
/// search); `None` when it uses a start or goal candidate that is infeasible.
pub fn changes(graph: &Graph, start: &End, goal: &End, path: &Path) -> Option<u32> {
    let branch = |v: Vertex, g: GraspId| -> Option<Option<Branch>> {
        let at_end = |e: &End| e.slot(g).filter(|&s| e.alive(s)).map(|s| branch_of(e, s));
        match v {
            Vertex::Start => at_end(start),
            Vertex::Goal => at_end(goal),
            Vertex::Station(n) => {
                let options = &graph.nodes[n as usize].options;
                let i = options.binary_search_by_key(&g, |o| o.grasp).ok()?;
                Some(Some(options[i].branch))
            }
        }
    };
    let mut seq = Vec::with_capacity(2 * path.hops.len());
    for h in &path.hops {
        seq.push(branch(h.from, h.grasp)?);
        seq.push(branch(h.to, h.grasp)?);
    }
    Some(seq.windows(2).map(|w| branch_change(w[0], w[1])).sum())
}

/// The pick branch of an end's candidate in `slot`.
fn branch_of(e: &End, slot: usize) -> Option<Branch> {
    e.motion(slot).map(|m| m.branch)
}

/// A single pick and place: the shared live grasp with the fewest branch changes (the lowest
/// grasp id on a tie), by merging the two ascending candidate lists.
pub(super) fn direct(start: &End, goal: &End) -> Option<Path> {
    let mut direct: Option<(u32, GraspId)> = None;
    let mut t = 0;
    for (s, &g) in start.candidates.iter().enumerate() {
        while t < goal.candidates.len() && goal.candidates[t] < g {
            t += 1;
        }
        if t == goal.candidates.len() {
            break;
        }
        if goal.candidates[t] == g && start.alive(s) && goal.alive(t) {
            let c = branch_change(branch_of(start, s), branch_of(goal, t));
            if direct.is_none_or(|(best, _)| c < best) {
                direct = Some((c, g));
                if c == 0 {
                    break;
                }
            }
        }
    }
    let (changes, grasp) = direct?;
    Some(Path {
        hops: vec![Hop {
            from: Vertex::Start,
            to: Vertex::Goal,
            grasp,
        }],
        changes,
    })
}
