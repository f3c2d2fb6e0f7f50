//! The upper-layer search: fewest regrasps first, then the least motion cost, over the station
//! graph with the task's start and goal added.
//!
//! The start links to every station node where one of its live candidate grasps is feasible
//! (and to the goal directly through a candidate of both); the goal likewise. Unchecked start and
//! goal grasps are assumed feasible at no motion cost (optimistic): validation checks the ones
//! a found path uses, and a failure removes that option before the next search.

use super::cost::transfer_cost;
use super::ends::End;
use super::layers::{layers, FAR};
use crate::ids::GraspId;
use crate::store::Graph;
use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashSet};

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

/// A found path: hops from the start to the goal, and its optimistic motion cost (rad).
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    /// The transfers, in order.
    pub hops: Vec<Hop>,
    /// Sum of the known transfer costs (unchecked ends count zero).
    pub cost: f64,
}

/// The (node, grasp) options at the station ruled out during this query.
pub type Removed = HashSet<(u32, GraspId)>;

#[derive(Clone, Copy, PartialEq)]
struct Key {
    hops: u32,
    cost: f64,
    vertex: u32,
}

impl Eq for Key {}
impl Ord for Key {
    // Reversed, so that the max-heap pops the fewest hops, then the least cost, then the
    // lowest index (deterministic ties).
    fn cmp(&self, o: &Self) -> Ordering {
        o.hops.cmp(&self.hops).then(o.cost.total_cmp(&self.cost)).then(o.vertex.cmp(&self.vertex))
    }
}
impl PartialOrd for Key {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// The cheapest link from each station node to the goal: (grasp, cost), `None` when none.
fn goal_links(graph: &Graph, goal: &End, removed: &Removed) -> Vec<Option<(GraspId, f64)>> {
    let mut links: Vec<Option<(GraspId, f64)>> = vec![None; graph.nodes.len()];
    for (slot, &g) in goal.candidates.iter().enumerate() {
        if !goal.alive(slot) {
            continue;
        }
        for &(n, opt) in &graph.nodes_of_grasp[g.0 as usize] {
            if removed.contains(&(n, g)) {
                continue;
            }
            let m = &graph.nodes[n as usize].options[opt as usize].motion;
            let c = goal.motion(slot).map_or(0.0, |gm| transfer_cost(m, gm));
            let l = &mut links[n as usize];
            if l.is_none_or(|(_, best)| c < best) {
                *l = Some((g, c));
            }
        }
    }
    links
}

/// The nodes a search may use: those on a path with the fewest regrasps (`r`), by their
/// layers from the start (`ds`) and from the goal (`dg`).
struct Filter {
    ds: Vec<u32>,
    dg: Vec<u32>,
}

impl Filter {
    /// Whether v may be the `hops`-th station node of a fewest-regrasp path.
    fn allows(&self, v: u32, hops: u32, r: u32) -> bool {
        let (a, b) = (self.ds[v as usize], self.dg[v as usize]);
        a == hops && b != FAR && a + b - 1 == r
    }
}

/// Searches the fewest-regrasp, then cheapest, path; `None` when the goal cannot be reached
/// even optimistically.
///
/// Performance: the fewest regrasps come from breadth-first layers over grasps (O(reach
/// entries)); the cost search (Dijkstra on (hops, cost)) then visits only the nodes on such
/// paths. Should the stored edges miss a pair of nodes sharing a grasp, the restricted search
/// fails and a search over the whole graph runs instead. No SQL.
pub fn search(graph: &Graph, start: &End, goal: &End, removed: &Removed) -> Option<Path> {
    let ds = layers(graph, start, removed);
    let dg = layers(graph, goal, removed);
    let direct = start.candidates.iter().enumerate().any(|(s, g)| start.alive(s) && goal.slot(*g).is_some_and(|t| goal.alive(t)));
    let r = if direct {
        0
    } else {
        (0..ds.len()).filter(|&v| ds[v] != FAR && dg[v] != FAR).map(|v| ds[v] + dg[v] - 1).min()?
    };
    let filter = Filter { ds, dg };
    dijkstra(graph, start, goal, removed, Some((&filter, r))).or_else(|| dijkstra(graph, start, goal, removed, None))
}

/// Dijkstra on (hops, cost), over the nodes the filter allows (all without one).
fn dijkstra(graph: &Graph, start: &End, goal: &End, removed: &Removed, filter: Option<(&Filter, u32)>) -> Option<Path> {
    let allowed = |v: u32, hops: u32| filter.is_none_or(|(f, r)| f.allows(v, hops, r));
    let to_goal = |u: u32| filter.is_none_or(|(f, _)| f.dg[u as usize] == 1);
    let n = graph.nodes.len();
    let (s_ix, g_ix) = (n as u32, n as u32 + 1);
    let to_vertex = |i: u32| match i {
        i if i == s_ix => Vertex::Start,
        i if i == g_ix => Vertex::Goal,
        i => Vertex::Station(i),
    };
    let mut best: Vec<(u32, f64)> = vec![(u32::MAX, f64::INFINITY); n + 2];
    let mut prev: Vec<Option<(u32, GraspId)>> = vec![None; n + 2];
    let mut done = vec![false; n + 2];
    let mut heap = BinaryHeap::new();
    let links = goal_links(graph, goal, removed);
    best[s_ix as usize] = (0, 0.0);
    heap.push(Key { hops: 0, cost: 0.0, vertex: s_ix });

    let mut relax = |heap: &mut BinaryHeap<Key>, best: &mut Vec<(u32, f64)>, from: u32, to: u32, hops: u32, cost: f64, g: GraspId| {
        let b = &mut best[to as usize];
        if (hops, cost) < *b {
            *b = (hops, cost);
            prev[to as usize] = Some((from, g));
            heap.push(Key { hops, cost, vertex: to });
        }
    };
    while let Some(Key { hops, cost, vertex }) = heap.pop() {
        if done[vertex as usize] || (hops, cost) > best[vertex as usize] {
            continue;
        }
        done[vertex as usize] = true;
        if vertex == g_ix {
            break;
        }
        if vertex == s_ix {
            for (slot, &g) in start.candidates.iter().enumerate() {
                if !start.alive(slot) {
                    continue;
                }
                let sm = start.motion(slot);
                for &(node, opt) in &graph.nodes_of_grasp[g.0 as usize] {
                    if removed.contains(&(node, g)) {
                        continue;
                    }
                    if !allowed(node, 1) {
                        continue;
                    }
                    let m = &graph.nodes[node as usize].options[opt as usize].motion;
                    let c = sm.map_or(0.0, |sm| transfer_cost(sm, m));
                    relax(&mut heap, &mut best, s_ix, node, 1, c, g);
                }
                if let Some(gs) = goal.slot(g).filter(|&gs| goal.alive(gs)) {
                    let c = match (sm, goal.motion(gs)) {
                        (Some(a), Some(b)) => transfer_cost(a, b),
                        _ => 0.0,
                    };
                    relax(&mut heap, &mut best, s_ix, g_ix, 1, c, g);
                }
            }
            continue;
        }
        let u = vertex as usize;
        if let Some((g, c)) = links[u].filter(|_| to_goal(vertex)) {
            relax(&mut heap, &mut best, vertex, g_ix, hops + 1, cost + c, g);
        }
        if filter.is_some() && to_goal(vertex) {
            continue; // on a fewest-regrasp path, the last station node leads to the goal only
        }
        for &(v, e) in &graph.adjacency[u] {
            if !allowed(v, hops + 1) {
                continue;
            }
            let edge = &graph.edges[e as usize];
            let pick = edge
                .grasps
                .iter()
                .find(|eg| removed.is_empty() || !(removed.contains(&(edge.a, eg.grasp)) || removed.contains(&(edge.b, eg.grasp))));
            if let Some(eg) = pick {
                relax(&mut heap, &mut best, vertex, v, hops + 1, cost + eg.cost, eg.grasp);
            }
        }
    }
    if !done[g_ix as usize] {
        return None;
    }
    let mut hops = Vec::new();
    let mut at = g_ix;
    while let Some((from, g)) = prev[at as usize] {
        hops.push(Hop { from: to_vertex(from), to: to_vertex(at), grasp: g });
        at = from;
    }
    hops.reverse();
    Some(Path { hops, cost: best[g_ix as usize].1 })
}
