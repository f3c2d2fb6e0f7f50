//! The search's programme option by option, as it was before the bit-set one of `programme`:
//! the reference `search_tests` compares that one with (the same paths, tie-breaks included).

use super::cost::branch_change;
use super::ends::End;
use super::layers::FAR;
use super::programme::ready;
use super::search::{is_removed, Hop, Path, Removed, Vertex};
use crate::ids::GraspId;
use crate::kinematics::Branch;
use crate::store::{Graph, StationOption};

const INF: u32 = u32::MAX;
const START: u32 = u32::MAX;

#[derive(Clone, Copy, Debug)]
struct Back {
    from: u32,
    from_branch: u8,
    grasp: GraspId,
}

#[derive(Clone, Copy)]
struct State {
    cost: [u32; 8],
    back: [Option<Back>; 8],
}

impl State {
    const EMPTY: State = State {
        cost: [INF; 8],
        back: [None; 8],
    };

    fn offer(&mut self, branch: Branch, cost: u32, back: Back) {
        let b = branch.index() as usize;
        if cost < self.cost[b] {
            self.cost[b] = cost;
            self.back[b] = Some(back);
        }
    }

    fn ready_all(&self) -> [Option<(u32, u8)>; 8] {
        ready(&self.cost)
    }
}

fn branch_of(e: &End, slot: usize) -> Option<Branch> {
    e.motion(slot).map(|m| m.branch)
}

/// `search::layered` with the option-by-option programme.
pub(super) fn layered_reference(
    graph: &Graph,
    start: &End,
    goal: &End,
    removed: &Removed,
) -> Option<Path> {
    if let Some(path) = super::search::direct(start, goal) {
        return Some(path);
    }
    let (r, ds, dg) = super::search::fewest_layers(graph, start, goal, removed)?;
    let mut p = Programme::new(graph, removed, r, &ds, &dg);
    p.seed_first_layer(start, &ds);
    for h in 1..r as usize {
        p.relax(h);
    }
    let (changes, v, b, g) = p.best_exit(goal)?;
    p.walk_back(changes, v, b, g)
}

/// The dynamic programme over the layers 1..=r of the nodes on a fewest-regrasp path: per node
/// its [`State`] (fewest branch changes per pick branch, and where it came from).
struct Programme<'a> {
    graph: &'a Graph,
    removed: &'a Removed,
    r: u32,
    /// The nodes of each layer.
    layer: Vec<Vec<u32>>,
    /// The state index of each node (`u32::MAX`: on no fewest-regrasp path).
    slot: Vec<u32>,
    states: Vec<State>,
    /// Per grasp id and pick branch, the cheapest (changes, node, branch) of the layer being
    /// relaxed, reset through `touched`.
    best: Vec<[(u32, u32, u8); 8]>,
    /// Per grasp id, its cheapest pick branch in `best` (the lowest on a tie).
    cheapest: Vec<u8>,
    touched: Vec<u32>,
}

impl<'a> Programme<'a> {
    /// The nodes of each layer 1..=r on a fewest-regrasp path (`ds`, `dg`: the layers from the
    /// start and from the goal), with empty states.
    fn new(graph: &'a Graph, removed: &'a Removed, r: u32, ds: &[u32], dg: &[u32]) -> Self {
        let mut layer: Vec<Vec<u32>> = vec![Vec::new(); r as usize + 1];
        let mut slot = vec![u32::MAX; ds.len()];
        let mut states = Vec::new();
        for v in 0..ds.len() {
            if ds[v] != FAR && dg[v] != FAR && ds[v] + dg[v] - 1 == r {
                layer[ds[v] as usize].push(v as u32);
                slot[v] = states.len() as u32;
                states.push(State::EMPTY);
            }
        }
        // Layers 2..=r: for each grasp and pick branch, the cheapest node of the previous layer.
        // A dense table by grasp id (reset through the list of grasps touched) rather than a hash
        // map: at k = 0 a layer holds thousands of nodes with a thousand options each. (Sized
        // only when there are such layers: a one-regrasp search needs neither table.)
        let tables = if r > 1 { graph.nodes_of_grasp.len() } else { 0 };
        Programme {
            graph,
            removed,
            r,
            layer,
            slot,
            states,
            best: vec![[(INF, 0, 0); 8]; tables],
            cheapest: vec![0; tables],
            touched: Vec::new(),
        }
    }

    /// The options of node `v` that were not removed.
    fn options(&self, v: u32) -> impl Iterator<Item = &'a StationOption> + 'a {
        let (graph, removed) = (self.graph, self.removed);
        graph.nodes[v as usize]
            .options
            .iter()
            .filter(move |o| !is_removed(removed, v, o.grasp))
    }

    fn state(&mut self, v: u32) -> &mut State {
        &mut self.states[self.slot[v as usize] as usize]
    }

    /// Layer 1: placed from the start.
    fn seed_first_layer(&mut self, start: &End, ds: &[u32]) {
        let graph = self.graph;
        for (s, &g) in start.candidates.iter().enumerate() {
            if !start.alive(s) {
                continue;
            }
            for &(v, b) in &graph.nodes_of_grasp[g.0 as usize] {
                if self.slot[v as usize] != u32::MAX
                    && ds[v as usize] == 1
                    && !is_removed(self.removed, v, g)
                {
                    let c = branch_change(branch_of(start, s), Some(b));
                    self.state(v).offer(
                        b,
                        c,
                        Back {
                            from: START,
                            from_branch: 0,
                            grasp: g,
                        },
                    );
                }
            }
        }
    }

    /// From layer `h` to layer `h + 1`.
    fn relax(&mut self, h: usize) {
        for g in self.touched.drain(..) {
            self.best[g as usize] = [(INF, 0, 0); 8];
        }
        for i in 0..self.layer[h].len() {
            let u = self.layer[h][i];
            let ready = self.states[self.slot[u as usize] as usize].ready_all();
            for o in self.options(u) {
                let Some((c, from_branch)) = ready[o.branch.index() as usize] else {
                    continue;
                };
                let picks = &mut self.best[o.grasp.0 as usize];
                if picks.iter().all(|e| e.0 == INF) {
                    self.touched.push(o.grasp.0);
                }
                let e = &mut picks[o.branch.index() as usize];
                if c < e.0 {
                    *e = (c, u, from_branch);
                }
            }
        }
        // Per touched grasp, its cheapest pick branch (the lowest on a tie).
        for &g in &self.touched {
            let picks = &self.best[g as usize];
            let mut b = 0;
            for beta in 1..8 {
                if picks[beta].0 < picks[b].0 {
                    b = beta;
                }
            }
            self.cheapest[g as usize] = b as u8;
        }
        for i in 0..self.layer[h + 1].len() {
            let v = self.layer[h + 1][i];
            for o in self.options(v) {
                self.arrive(v, o);
            }
        }
    }

    /// Node `v` of the next layer reached by option `o` from the cheapest pick of its grasp.
    fn arrive(&mut self, v: u32, o: &StationOption) {
        let picks = &self.best[o.grasp.0 as usize];
        // Of the eight pick branches, the one giving the fewest changes on arrival with
        // o.branch: the same branch at its cost, or the cheapest other one at its cost plus
        // one change; on a tie the lower branch index (as offering them in order does).
        let same = o.branch.index() as usize;
        let any = self.cheapest[o.grasp.0 as usize] as usize;
        let beta = if picks[any].0 == INF {
            return;
        } else if any == same
            || picks[same].0 <= picks[any].0
            || (picks[same].0 == picks[any].0 + 1 && same < any)
        {
            same
        } else {
            any
        };
        let (c, u, from_branch) = picks[beta];
        if c != INF {
            let change = (beta != same) as u32;
            self.state(v).offer(
                o.branch,
                c + change,
                Back {
                    from: u,
                    from_branch,
                    grasp: o.grasp,
                },
            );
        }
    }

    /// Out of the last layer to the goal: (changes, node, branch, grasp) of the cheapest exit.
    fn best_exit(&self, goal: &End) -> Option<(u32, u32, u8, GraspId)> {
        let mut end: Option<(u32, u32, u8, GraspId)> = None;
        // The goal's live candidates by grasp id (a dense table: the last layer may hold every
        // node).
        let mut goal_slot = vec![u32::MAX; self.graph.nodes_of_grasp.len()];
        for (t, g) in goal.candidates.iter().enumerate() {
            if goal.alive(t) {
                goal_slot[g.0 as usize] = t as u32;
            }
        }
        for &v in &self.layer[self.r as usize] {
            let ready = self.states[self.slot[v as usize] as usize].ready_all();
            for o in self.options(v) {
                let t = goal_slot[o.grasp.0 as usize];
                if t == u32::MAX {
                    continue;
                }
                let t = t as usize;
                let Some((c, from_branch)) = ready[o.branch.index() as usize] else {
                    continue;
                };
                let c = c + branch_change(Some(o.branch), branch_of(goal, t));
                if end.is_none_or(|(best, ..)| c < best) {
                    end = Some((c, v, from_branch, o.grasp));
                    if c == 0 {
                        // Nothing later is cheaper.
                        return end;
                    }
                }
            }
        }
        end
    }

    /// The path ending at node `v` on branch `b` with the goal's grasp `g`, walked back.
    fn walk_back(&self, changes: u32, mut v: u32, mut b: u8, g: GraspId) -> Option<Path> {
        let mut hops = vec![Hop {
            from: Vertex::Station(v),
            to: Vertex::Goal,
            grasp: g,
        }];
        loop {
            let back = self.states[self.slot[v as usize] as usize].back[b as usize]?;
            let from = if back.from == START {
                Vertex::Start
            } else {
                Vertex::Station(back.from)
            };
            hops.push(Hop {
                from,
                to: Vertex::Station(v),
                grasp: back.grasp,
            });
            if back.from == START {
                break;
            }
            (v, b) = (back.from, back.from_branch);
        }
        hops.reverse();
        Some(Path { hops, changes })
    }
}
