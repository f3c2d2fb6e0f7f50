//! The search against exhaustive enumeration on small random graphs.

use super::checker::CheckedPick;
use super::cost::transfer_cost;
use super::ends::{End, Status};
use super::search::{search, Removed, Vertex};
use super::tasks::SplitMix64;
use crate::ids::{GraspId, PlacementId};
use crate::kinematics::Branch;
use crate::math::Pose;
use crate::store::{EdgeData, EdgeGrasp, Graph, Motion, StationNode, StationOption};
use crate::support::{Support, SupportSet};

fn motion(rng: &mut SplitMix64) -> Motion {
    let q = |rng: &mut SplitMix64| std::array::from_fn(|_| rng.unit() * 2.0 - 1.0);
    Motion { branch: Branch::from_index(0).unwrap(), approach: q(rng), grasp: q(rng), lift: q(rng) }
}

/// A random graph of `n` nodes over `grasps` grasps; `drop_edge` leaves one stored edge out.
fn graph(rng: &mut SplitMix64, n: usize, grasps: usize, drop_edge: bool) -> Graph {
    let mut options = Vec::new();
    for _ in 0..n {
        let mut o = Vec::new();
        for g in 0..grasps as u32 {
            if rng.below(3) == 0 {
                o.push(StationOption { grasp: GraspId(g), motion: motion(rng) });
            }
        }
        options.push(o);
    }
    graph_of(options, grasps, drop_edge.then_some((0, 1)))
}

/// The graph of the given options per node, with the stored edge between `drop` left out (as a
/// database missing an edge would).
fn graph_of(options: Vec<Vec<StationOption>>, grasps: usize, drop: Option<(usize, usize)>) -> Graph {
    let n = options.len();
    let nodes: Vec<StationNode> = options
        .into_iter()
        .enumerate()
        .map(|(id, options)| StationNode {
            id: id as u32,
            placement: PlacementId(id as u32),
            support: Support::Plane,
            yaw: 0.0,
            station_t_object: Pose::identity(),
            options,
        })
        .collect();
    let mut edges = Vec::new();
    let mut adjacency = vec![Vec::new(); n];
    for b in 0..n {
        for a in 0..b {
            let mut shared: Vec<EdgeGrasp> = Vec::new();
            for (i, oa) in nodes[a].options.iter().enumerate() {
                if let Some(j) = nodes[b].options.iter().position(|o| o.grasp == oa.grasp) {
                    let cost = transfer_cost(&oa.motion, &nodes[b].options[j].motion);
                    shared.push(EdgeGrasp { grasp: oa.grasp, at_a: i as u32, at_b: j as u32, cost });
                }
            }
            shared.sort_by(|x, y| x.cost.total_cmp(&y.cost));
            if !shared.is_empty() && drop != Some((a, b)) {
                adjacency[a].push((b as u32, edges.len() as u32));
                adjacency[b].push((a as u32, edges.len() as u32));
                edges.push(EdgeData { a: a as u32, b: b as u32, grasps: shared });
            }
        }
    }
    let mut nodes_of_grasp = vec![Vec::new(); grasps];
    for (v, node) in nodes.iter().enumerate() {
        for (i, o) in node.options.iter().enumerate() {
            nodes_of_grasp[o.grasp.0 as usize].push((v as u32, i as u32));
        }
    }
    Graph { supports: SupportSet::PAPER[0], k: 0, in_k: vec![true; grasps], nodes, edges, adjacency, nodes_of_grasp, candidates: Vec::new() }
}

fn end(rng: &mut SplitMix64, grasps: usize) -> End {
    let candidates: Vec<GraspId> = (0..grasps as u32).filter(|_| rng.below(3) == 0).map(GraspId).collect();
    let mut e = End::new(PlacementId(0), Pose::identity(), candidates);
    for s in e.status.iter_mut() {
        *s = match rng.below(3) {
            0 => Status::Unchecked,
            1 => Status::Feasible(CheckedPick { world_t_tcp: Pose::identity(), motion: motion(rng) }),
            _ => Status::Infeasible("no".into()),
        };
    }
    e
}

/// The best (hops, cost) by enumerating every simple path over the stored adjacency.
fn brute(g: &Graph, s: &End, t: &End) -> Option<(usize, f64)> {
    let known = |e: &End, gr: GraspId| e.slot(gr).filter(|&i| e.alive(i)).map(|i| e.motion(i).copied());
    let link = |e: &End, v: usize| -> Option<f64> {
        g.nodes[v].options.iter().filter_map(|o| known(e, o.grasp).map(|m| m.map_or(0.0, |m| transfer_cost(&m, &o.motion)))).min_by(f64::total_cmp)
    };
    let mut best: Option<(usize, f64)> = None;
    let mut consider = |c: (usize, f64)| {
        if best.is_none_or(|b| c.0 < b.0 || (c.0 == b.0 && c.1 < b.1 - 1e-12)) {
            best = Some(c);
        }
    };
    for &gr in &s.candidates {
        if let (Some(a), Some(b)) = (known(s, gr), known(t, gr)) {
            consider((1, a.zip(b).map_or(0.0, |(a, b)| transfer_cost(&a, &b))));
        }
    }
    fn dfs(g: &Graph, path: &mut Vec<usize>, cost: f64, out: &mut dyn FnMut(&[usize], f64)) {
        out(path, cost);
        let u = *path.last().unwrap();
        for &(v, e) in &g.adjacency[u] {
            if !path.contains(&(v as usize)) {
                path.push(v as usize);
                dfs(g, path, cost + g.edges[e as usize].grasps[0].cost, out);
                path.pop();
            }
        }
    }
    for v in 0..g.nodes.len() {
        let Some(c0) = link(s, v) else { continue };
        dfs(g, &mut vec![v], c0, &mut |path, c| {
            if let Some(c1) = link(t, *path.last().unwrap()) {
                consider((path.len() + 1, c + c1));
            }
        });
    }
    best
}

#[test]
fn search_matches_exhaustive_enumeration() {
    let mut rng = SplitMix64(11);
    let mut found = 0;
    for case in 0..400 {
        let (n, grasps) = (2 + rng.below(6) as usize, 3 + rng.below(6) as usize);
        let g = graph(&mut rng, n, grasps, case % 5 == 0);
        let (s, t) = (end(&mut rng, grasps), end(&mut rng, grasps));
        let got = search(&g, &s, &t, &Removed::new());
        let want = brute(&g, &s, &t);
        match (&got, want) {
            (None, None) => {}
            (Some(p), Some((hops, cost))) => {
                found += 1;
                assert_eq!(p.hops.len(), hops, "case {case}");
                assert!((p.cost - cost).abs() < 1e-9, "case {case}: cost {} vs {cost}", p.cost);
                assert_eq!((p.hops[0].from, p.hops.last().unwrap().to), (Vertex::Start, Vertex::Goal));
                for w in p.hops.windows(2) {
                    assert_eq!(w[0].to, w[1].from);
                }
            }
            _ => panic!("case {case}: search {got:?}, enumeration {want:?}"),
        }
    }
    assert!(found > 100, "{found}");
}

#[test]
fn a_missing_stored_edge_falls_back_to_the_whole_graph() {
    // Start -g0- n0 -g1- n1 -g2- goal, with the stored edge n0-n1 missing; the detour
    // n0 -g3- n2 -g4- n1 remains.
    let o = |gs: &[u32]| -> Vec<StationOption> {
        gs.iter().map(|&g| StationOption { grasp: GraspId(g), motion: motion(&mut SplitMix64(g as u64)) }).collect()
    };
    let g = graph_of(vec![o(&[0, 1, 3]), o(&[1, 2, 4]), o(&[3, 4])], 5, Some((0, 1)));
    let s = End::new(PlacementId(0), Pose::identity(), vec![GraspId(0)]);
    let t = End::new(PlacementId(0), Pose::identity(), vec![GraspId(2)]);
    let p = search(&g, &s, &t, &Removed::new()).expect("the detour");
    let stations: Vec<Vertex> = p.hops.iter().map(|h| h.to).collect();
    assert_eq!(stations, vec![Vertex::Station(0), Vertex::Station(2), Vertex::Station(1), Vertex::Goal]);
    // With the edge stored, the direct chain is taken.
    let g = graph_of(vec![o(&[0, 1, 3]), o(&[1, 2, 4]), o(&[3, 4])], 5, None);
    assert_eq!(search(&g, &s, &t, &Removed::new()).unwrap().hops.len(), 3);
    // Removing the option (n1, g2) cuts the goal off.
    let removed: Removed = [(1, GraspId(2))].into_iter().collect();
    assert!(search(&g, &s, &t, &removed).is_none());
}
