//! The search's dynamic programme over the layers 1..=r of the nodes on a fewest-regrasp path:
//! per node and arrival branch, the fewest branch changes to arrive there (see `search`).
//!
//! Rules (the tie-breaks make the path unique):
//! - a node of layer 1 is placed from the start: arriving with branch b by grasp g costs a
//!   change when the start's checked pick of g is on another branch (an unchecked one costs
//!   none); the cheapest such g, the lowest on a tie, is where it came from;
//! - a node u is ready to pick on branch β at `R_u[β] = min(cost_u[β], min_b cost_u[b] + 1)`
//!   (arrive on β, or on the cheapest branch, the lowest on a tie, and change once);
//! - over a layer, `B[g][β]` is the least `R_u[β]` of the nodes u with option (g, β), the first
//!   node in index order on a tie; arriving at a node of the next layer with option (g, b)
//!   costs `min(B[g][b], min_β B[g][β] + 1)`, picking on b when that is no dearer, else on the
//!   cheapest β (the lowest on a tie; on b also when both cost the same and b is lower);
//! - a node's arrival with branch b is the cheapest of its options on b, the lowest grasp on a
//!   tie, and the exit to the goal is the cheapest (node, option) of the last layer, in node
//!   order and then grasp order.
//!
//! Method: the costs are small integers, so each relaxation works on grasp bit sets instead of
//! option by option. Per cost level c and branch β, `P_c[β]` is the set of grasps g with
//! `B[g][β] <= c`: the union of the nodes' per-branch grasp sets (`Graph::branch_sets`) whose
//! ready cost on β is at most c. With `U_c` the union over β, a next-layer option (g, b) costs
//! at most c exactly when g is in `P_c[b] | U_{c-1}`, so a node's cost on b is the first level
//! whose set meets its own grasps on b. Only costs are computed going forward; the walk back
//! recovers each step's grasp, pick branch and node (the first in layer order) from the kept
//! level sets by the same rules. A relaxation costs O(layer nodes x branches x grasps / 64) word
//! operations, against O(options of both layers) random accesses option by option, which on
//! the dense k = 0 graphs (a thousand options a node) was most of a two-regrasp query.
//! `search_tests` compares it with the option-by-option programme.

use super::ends::End;
use super::layers::FAR;
use super::search::{Hop, Path, Removed, Vertex};
use crate::ids::GraspId;
use crate::store::Graph;
use std::collections::HashMap;

const INF: u32 = u32::MAX;

/// Whether two grasp sets meet.
fn meets(a: &[u64], b: &[u64]) -> bool {
    a.iter().zip(b).any(|(x, y)| x & y != 0)
}

/// The lowest grasp in both sets.
fn lowest_common(a: &[u64], b: &[u64]) -> Option<u32> {
    a.iter().zip(b).enumerate().find_map(|(w, (x, y))| {
        let m = x & y;
        (m != 0).then(|| w as u32 * 64 + m.trailing_zeros())
    })
}

fn contains(set: &[u64], g: u32) -> bool {
    set[g as usize / 64] >> (g % 64) & 1 == 1
}

/// The ready costs of a node (`R` of the module documentation), with the arrival branch each
/// uses; `None` everywhere when the node was not reached.
pub(super) fn ready(cost: &[u32; 8]) -> [Option<(u32, u8)>; 8] {
    let (mut best, mut arg) = (INF, 0u8);
    for (b, &c) in cost.iter().enumerate() {
        if c < best {
            (best, arg) = (c, b as u8);
        }
    }
    std::array::from_fn(|p| match (cost[p], best) {
        (_, INF) => None,
        (same, _) if same <= best.saturating_add(1) => Some((same, p as u8)),
        _ => Some((best + 1, arg)),
    })
}

/// One relaxation's level sets: for the levels `low..low + levels`, `P_c[β]` and `U_c`
/// (cumulative: every set holds the grasps of the levels below).
struct Levels {
    low: u32,
    levels: usize,
    words: usize,
    /// `levels x 8` sets of `words` words: level-major, then branch.
    picks: Vec<u64>,
    /// `levels` sets: the union over the branches of each level.
    any: Vec<u64>,
}

impl Levels {
    fn picks(&self, level: usize, branch: usize) -> &[u64] {
        let at = (level * 8 + branch) * self.words;
        &self.picks[at..at + self.words]
    }

    fn any(&self, level: usize) -> &[u64] {
        &self.any[level * self.words..(level + 1) * self.words]
    }

    /// `B[g][β]` for every β (`INF`: no node of the layer picks g on β).
    fn pick_costs(&self, g: u32) -> [u32; 8] {
        std::array::from_fn(|b| {
            (0..self.levels)
                .find(|&l| contains(self.picks(l, b), g))
                .map_or(INF, |l| self.low + l as u32)
        })
    }

    /// The lowest grasp of `mine` in `P_c[b] | U_{c-1}` for the level `l` = c - low (up to
    /// `levels`, where P is the last level's): the grasps arriving on `b` at cost <= c.
    fn lowest_arriving(&self, mine: &[u64], b: usize, l: usize) -> Option<u32> {
        let p = self.picks(l.min(self.levels - 1), b);
        let u = (l > 0).then(|| self.any(l - 1));
        (0..self.words).find_map(|w| {
            let x = mine[w] & (p[w] | u.map_or(0, |u| u[w]));
            (x != 0).then(|| w as u32 * 64 + x.trailing_zeros())
        })
    }

    /// The least cost of arriving by a grasp of `mine` (a node's grasps on branch `b`): the
    /// first level c at which `P_c[b] | U_{c-1}` meets it.
    fn arrival(&self, mine: &[u64], b: usize) -> u32 {
        (0..=self.levels)
            .find(|&l| self.lowest_arriving(mine, b, l).is_some())
            .map_or(INF, |l| self.low + l as u32)
    }

    /// The lowest grasp of `mine` arriving on `b` at exactly `cost` (the least there is).
    fn arrival_grasp(&self, mine: &[u64], b: usize, cost: u32) -> u32 {
        self.lowest_arriving(mine, b, (cost - self.low) as usize)
            .expect("a node's arrival cost has a grasp")
    }
}

/// The stations' grasp sets per node and branch (`Graph::branch_sets`) without the removed
/// options.
pub(super) struct NodeSets<'a> {
    graph: &'a Graph,
    /// Nodes with removed options: their branch sets without them.
    masked: HashMap<u32, Vec<(u8, Vec<u64>)>>,
}

impl<'a> NodeSets<'a> {
    /// The sets of the graph's nodes, those of the nodes `keep` accepts without their removed
    /// options (the others are not to be asked for).
    pub(super) fn new(graph: &'a Graph, removed: &Removed, keep: impl Fn(u32) -> bool) -> Self {
        let mut masked: HashMap<u32, Vec<(u8, Vec<u64>)>> = HashMap::new();
        for &(v, g) in removed {
            if (v as usize) < graph.nodes.len() && keep(v) {
                let sets = masked.entry(v).or_insert_with(|| {
                    graph.branch_sets(v).map(|(b, s)| (b, s.to_vec())).collect()
                });
                for (_, s) in sets.iter_mut() {
                    s[g.0 as usize / 64] &= !(1 << (g.0 % 64));
                }
            }
        }
        NodeSets { graph, masked }
    }

    /// Calls `f` with each of node `v`'s branches and its grasps there.
    pub(super) fn each(&self, v: u32, mut f: impl FnMut(usize, &[u64])) {
        match self.masked.get(&v) {
            Some(sets) => sets.iter().for_each(|(b, s)| f(*b as usize, s)),
            None => self
                .graph
                .branch_sets(v)
                .for_each(|(b, s)| f(b as usize, s)),
        }
    }

    /// Node `v`'s grasps on branch `b`, if it has any there.
    pub(super) fn get(&self, v: u32, b: usize) -> Option<&[u64]> {
        match self.masked.get(&v) {
            Some(sets) => sets
                .iter()
                .find(|(x, _)| *x as usize == b)
                .map(|(_, s)| &s[..]),
            None => self
                .graph
                .branch_sets(v)
                .find(|(x, _)| *x as usize == b)
                .map(|(_, s)| s),
        }
    }
}

/// A task end's live candidates as grasp sets: all of them, the unchecked ones, and per branch
/// the checked ones picked on it. Reaching a candidate on a branch costs no change when it is
/// unchecked or checked on that branch (`lowest_free`).
pub(super) struct EndSets {
    words: usize,
    /// `live`, `unchecked`, then the 8 branches' checked sets, `words` words each.
    bits: Vec<u64>,
}

impl EndSets {
    pub(super) fn new(end: &End, words: usize) -> EndSets {
        let mut bits = vec![0u64; 10 * words];
        for (s, g) in end.candidates.iter().enumerate() {
            if !end.alive(s) {
                continue;
            }
            let (w, bit) = (g.0 as usize / 64, 1u64 << (g.0 % 64));
            bits[w] |= bit;
            let set = match end.motion(s) {
                Some(m) => 2 + m.branch.index() as usize,
                None => 1,
            };
            bits[set * words + w] |= bit;
        }
        EndSets { words, bits }
    }

    fn set(&self, i: usize) -> &[u64] {
        &self.bits[i * self.words..(i + 1) * self.words]
    }

    fn live(&self) -> &[u64] {
        self.set(0)
    }

    /// The lowest grasp of `mine` reached on branch `b` with no change.
    fn lowest_free(&self, mine: &[u64], b: usize) -> Option<u32> {
        let (unchecked, on_b) = (self.set(1), self.set(2 + b));
        mine.iter()
            .zip(unchecked.iter().zip(on_b))
            .enumerate()
            .find_map(|(w, (m, (u, c)))| {
                let x = m & (u | c);
                (x != 0).then(|| w as u32 * 64 + x.trailing_zeros())
            })
    }

    /// A node placed from this end (the start): per branch, the fewest changes to arrive with
    /// it (`INF`: no live candidate of the end is a grasp of the node on it).
    pub(super) fn arrival(&self, nodes: &NodeSets, v: u32) -> [u32; 8] {
        let mut cost = [INF; 8];
        nodes.each(v, |b, mine| {
            if self.lowest_free(mine, b).is_some() {
                cost[b] = 0;
            } else if meets(mine, self.live()) {
                cost[b] = 1;
            }
        });
        cost
    }

    /// The candidate a node's arrival on `b` at `cost` (from `arrival`) came from: the lowest
    /// grasp.
    pub(super) fn arrival_grasp(&self, mine: &[u64], b: usize, cost: u32) -> GraspId {
        let g = self
            .lowest_free(mine, b)
            .filter(|_| cost == 0)
            .or_else(|| lowest_common(mine, self.live()))
            .expect("an arrival comes from a live candidate");
        GraspId(g)
    }

    /// The cheapest exit from node `v` to this end (the goal), given the node's ready costs:
    /// (changes, grasp, the arrival branch used), the lowest grasp on a tie.
    pub(super) fn exit(
        &self,
        nodes: &NodeSets,
        v: u32,
        ready: &[Option<(u32, u8)>; 8],
    ) -> Option<(u32, GraspId, u8)> {
        let mut here: Option<(u32, u32, u8)> = None;
        nodes.each(v, |b, mine| {
            let Some((c, from)) = ready[b] else {
                return;
            };
            let exit = self
                .lowest_free(mine, b)
                .map(|g| (c, g))
                .or_else(|| lowest_common(mine, self.live()).map(|g| (c + 1, g)));
            if let Some((c, g)) = exit {
                if here.is_none_or(|(hc, hg, _)| (c, g) < (hc, hg)) {
                    here = Some((c, g, from));
                }
            }
        });
        here.map(|(c, g, from)| (c, GraspId(g), from))
    }
}

/// The programme of one search.
pub(super) struct Programme<'a> {
    r: u32,
    words: usize,
    /// The nodes of each layer, ascending.
    layer: Vec<Vec<u32>>,
    /// The state index of each node (`u32::MAX`: on no fewest-regrasp path).
    slot: Vec<u32>,
    /// Per state, the fewest changes to arrive with each branch.
    cost: Vec<[u32; 8]>,
    nodes: NodeSets<'a>,
    start: EndSets,
    /// Per relaxation from layer h (index h - 1), its level sets.
    steps: Vec<Levels>,
}

impl<'a> Programme<'a> {
    /// The nodes of each layer 1..=r on a fewest-regrasp path (`ds`, `dg`: the layers from the
    /// start and from the goal), with layer 1 placed from the start.
    pub(super) fn new(
        graph: &'a Graph,
        removed: &Removed,
        r: u32,
        ds: &[u32],
        dg: &[u32],
        start: &End,
    ) -> Self {
        let mut layer: Vec<Vec<u32>> = vec![Vec::new(); r as usize + 1];
        let mut slot = vec![u32::MAX; ds.len()];
        let mut states = 0;
        for v in 0..ds.len() {
            if ds[v] != FAR && dg[v] != FAR && ds[v] + dg[v] - 1 == r {
                layer[ds[v] as usize].push(v as u32);
                slot[v] = states;
                states += 1;
            }
        }
        let nodes = NodeSets::new(graph, removed, |v| slot[v as usize] != u32::MAX);
        let words = graph.grasp_words();
        let start = EndSets::new(start, words);
        let mut cost = vec![[INF; 8]; states as usize];
        for &v in &layer[1] {
            cost[slot[v as usize] as usize] = start.arrival(&nodes, v);
        }
        Programme {
            r,
            words,
            layer,
            slot,
            cost,
            nodes,
            start,
            steps: Vec::new(),
        }
    }

    fn cost_of(&self, v: u32) -> &[u32; 8] {
        &self.cost[self.slot[v as usize] as usize]
    }

    /// From layer `h` to layer `h + 1`, for h = 1, 2, ... in order.
    pub(super) fn relax(&mut self, h: usize) {
        debug_assert_eq!(self.steps.len(), h - 1);
        let words = self.words;
        // The ready costs of the layer, and their range.
        let readies: Vec<[Option<(u32, u8)>; 8]> = self.layer[h]
            .iter()
            .map(|&u| ready(self.cost_of(u)))
            .collect();
        let costs = || readies.iter().flatten().flatten().map(|&(c, _)| c);
        let (Some(low), Some(high)) = (costs().min(), costs().max()) else {
            // Nothing reached this layer: nothing arrives at the next.
            self.steps.push(Levels {
                low: 0,
                levels: 0,
                words,
                picks: Vec::new(),
                any: Vec::new(),
            });
            return;
        };
        let levels = (high - low) as usize + 1;
        let mut picks = vec![0u64; levels * 8 * words];
        for (i, &u) in self.layer[h].iter().enumerate() {
            let ready = &readies[i];
            self.nodes.each(u, |b, mine| {
                if let Some((c, _)) = ready[b] {
                    let at = (((c - low) as usize) * 8 + b) * words;
                    for (p, m) in picks[at..at + words].iter_mut().zip(mine) {
                        *p |= m;
                    }
                }
            });
        }
        // Cumulative over the levels, and the union over the branches.
        for l in 1..levels {
            let (below, this) = picks.split_at_mut(l * 8 * words);
            let below = &below[(l - 1) * 8 * words..];
            for (p, q) in this[..8 * words].iter_mut().zip(below) {
                *p |= q;
            }
        }
        let mut any = vec![0u64; levels * words];
        for l in 0..levels {
            for b in 0..8 {
                let at = (l * 8 + b) * words;
                for (a, p) in any[l * words..(l + 1) * words]
                    .iter_mut()
                    .zip(&picks[at..at + words])
                {
                    *a |= p;
                }
            }
        }
        let step = Levels {
            low,
            levels,
            words,
            picks,
            any,
        };
        for i in 0..self.layer[h + 1].len() {
            let v = self.layer[h + 1][i];
            let mut cost = [INF; 8];
            self.nodes
                .each(v, |b, mine| cost[b] = step.arrival(mine, b));
            let s = self.slot[v as usize] as usize;
            self.cost[s] = cost;
        }
        self.steps.push(step);
    }

    /// Out of the last layer to the goal: (changes, node, arrival branch, grasp) of the
    /// cheapest exit.
    pub(super) fn best_exit(&self, goal: &End) -> Option<(u32, u32, u8, GraspId)> {
        let goal = EndSets::new(goal, self.words);
        let mut end: Option<(u32, u32, u8, GraspId)> = None;
        for &v in &self.layer[self.r as usize] {
            let Some((c, g, from)) = goal.exit(&self.nodes, v, &ready(self.cost_of(v))) else {
                continue;
            };
            if end.is_none_or(|(best, ..)| c < best) {
                end = Some((c, v, from, g));
                if c == 0 {
                    // Nothing later is cheaper.
                    return end;
                }
            }
        }
        end
    }

    /// The path ending at node `v` (arrived with branch `b`) with the goal's grasp `g`, walked
    /// back by the rules of the module documentation.
    pub(super) fn walk_back(&self, changes: u32, mut v: u32, mut b: u8, g: GraspId) -> Path {
        let mut hops = vec![Hop {
            from: Vertex::Station(v),
            to: Vertex::Goal,
            grasp: g,
        }];
        for h in (1..self.r as usize).rev() {
            // v is in layer h + 1, arrived on b.
            let cost = self.cost_of(v)[b as usize];
            let step = &self.steps[h - 1];
            let mine = self
                .nodes
                .get(v, b as usize)
                .expect("an arrival branch is one of the node's");
            let grasp = step.arrival_grasp(mine, b as usize, cost);
            let picks = step.pick_costs(grasp);
            let (same, mut any) = (b as usize, 0);
            for beta in 1..8 {
                if picks[beta] < picks[any] {
                    any = beta;
                }
            }
            let beta = if picks[same] <= picks[any] || (picks[same] == picks[any] + 1 && same < any)
            {
                same
            } else {
                any
            };
            // The first node of layer h picking the grasp on beta at that cost.
            let (u, from) = self.layer[h]
                .iter()
                .find_map(|&u| {
                    let r = ready(self.cost_of(u))[beta]?;
                    let picks_it = self.nodes.get(u, beta).is_some_and(|s| contains(s, grasp));
                    (picks_it && r.0 == picks[beta]).then_some((u, r.1))
                })
                .expect("a pick cost comes from a node of the layer");
            hops.push(Hop {
                from: Vertex::Station(u),
                to: Vertex::Station(v),
                grasp: GraspId(grasp),
            });
            (v, b) = (u, from);
        }
        // v is in layer 1, placed from the start on b.
        let mine = self
            .nodes
            .get(v, b as usize)
            .expect("an arrival branch is one of the node's");
        let grasp = self
            .start
            .arrival_grasp(mine, b as usize, self.cost_of(v)[b as usize]);
        hops.push(Hop {
            from: Vertex::Start,
            to: Vertex::Station(v),
            grasp,
        });
        hops.reverse();
        Path { hops, changes }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn level_sets_give_the_least_arrival_and_its_lowest_grasp() {
        // Two levels (costs 2 and 3) over 70 grasps (two words): grasp 5 picked on branch 1
        // at 2; grasp 66 on branch 0 at 2 and on branch 1 at 3; grasp 9 on branch 3 at 3.
        let words = 2;
        let mut picks = vec![0u64; 2 * 8 * words];
        let set = |picks: &mut Vec<u64>, l: usize, b: usize, g: usize| {
            picks[(l * 8 + b) * words + g / 64] |= 1 << (g % 64)
        };
        set(&mut picks, 0, 1, 5);
        set(&mut picks, 0, 0, 66);
        // Cumulative: level 1 holds level 0.
        for (l, b, g) in [(1, 1, 5), (1, 0, 66), (1, 1, 66), (1, 3, 9)] {
            set(&mut picks, l, b, g);
        }
        let mut any = vec![0u64; 2 * words];
        for l in 0..2 {
            for b in 0..8 {
                for w in 0..words {
                    any[l * words + w] |= picks[(l * 8 + b) * words + w];
                }
            }
        }
        let step = Levels {
            low: 2,
            levels: 2,
            words,
            picks,
            any,
        };
        let of = |gs: &[u32]| {
            let mut s = vec![0u64; words];
            gs.iter().for_each(|&g| s[g as usize / 64] |= 1 << (g % 64));
            s
        };
        assert_eq!(step.pick_costs(66)[..4], [2, 3, INF, INF]);
        assert_eq!(step.pick_costs(9)[3], 3);
        // On branch 1: grasp 5 at 2; grasp 66 at min(3, 2 + 1) = 3.
        assert_eq!(step.arrival(&of(&[5, 66]), 1), 2);
        assert_eq!(step.arrival_grasp(&of(&[5, 66]), 1, 2), 5);
        assert_eq!(step.arrival(&of(&[66]), 1), 3);
        // On branch 2, nobody picks on it: the cheapest other branch plus one.
        assert_eq!(step.arrival(&of(&[9, 66]), 2), 3);
        assert_eq!(step.arrival_grasp(&of(&[9, 66]), 2, 3), 66);
        assert_eq!(step.arrival(&of(&[9]), 2), 4);
        assert_eq!(step.arrival(&of(&[9]), 3), 3);
        assert_eq!(step.arrival(&of(&[7]), 3), INF);
    }
}
