//! The search against exhaustive enumeration on small random graphs.

use super::checker::CheckedPick;
use super::ends::{End, Status};
use super::search::{layered, search, Removed, Vertex};
use crate::ids::{GraspId, PlacementId};
use crate::kinematics::Branch;
use crate::math::Pose;
use crate::rng::SplitMix64;
use crate::store::{Graph, Motion, StationNode, StationOption};
use crate::support::{Support, SupportSet};

fn motion(rng: &mut SplitMix64) -> Motion {
    let q = |rng: &mut SplitMix64| std::array::from_fn(|_| rng.next_f64() * 2.0 - 1.0);
    let branch = Branch::from_index(rng.below(3) as u8).unwrap();
    Motion {
        branch,
        approach: q(rng),
        grasp: q(rng),
        lift: q(rng),
    }
}

/// A random graph of `n` nodes over `grasps` grasps.
fn graph(rng: &mut SplitMix64, n: usize, grasps: usize) -> Graph {
    let mut options = Vec::new();
    for _ in 0..n {
        let mut o = Vec::new();
        for g in 0..grasps as u32 {
            if rng.below(3) == 0 {
                o.push(StationOption {
                    grasp: GraspId(g),
                    branch: motion(rng).branch,
                });
            }
        }
        options.push(o);
    }
    graph_of(options, grasps)
}

/// The graph of the given options per node.
fn graph_of(options: Vec<Vec<StationOption>>, grasps: usize) -> Graph {
    let nodes: Vec<StationNode> = options
        .into_iter()
        .enumerate()
        .map(|(id, options)| StationNode {
            id: crate::ids::NodeId(id as u32),
            placement: PlacementId(id as u32),
            support: Support::Plane,
            yaw: 0.0,
            station_t_object: Pose::identity(),
            options,
        })
        .collect();
    Graph::new(
        SupportSet::PAPER[0],
        crate::ids::GraspSet::All,
        vec![true; grasps],
        nodes,
        Vec::new(),
    )
}

fn end(rng: &mut SplitMix64, grasps: usize) -> End {
    let candidates: Vec<GraspId> = (0..grasps as u32)
        .filter(|_| rng.below(3) == 0)
        .map(GraspId)
        .collect();
    let mut e = End::new(Some(PlacementId(0)), Pose::identity(), candidates);
    for s in e.status.iter_mut() {
        *s = match rng.below(3) {
            0 => Status::Unchecked,
            1 => Status::Feasible(CheckedPick {
                world_t_tcp: Pose::identity(),
                motion: motion(rng),
            }),
            _ => Status::Infeasible("no".into()),
        };
    }
    e
}

/// The best (hops, branch changes) by enumerating every simple node path and every grasp choice
/// along it, with the cost model of `cost` written out directly.
fn brute(g: &Graph, s: &End, t: &End) -> Option<(usize, u32)> {
    // A live end candidate: Some(known branch or None).
    let at_end = |e: &End, gr: GraspId| {
        e.slot(gr)
            .filter(|&i| e.alive(i))
            .map(|i| e.motion(i).map(|m| m.branch))
    };
    let differ = |a: Option<Branch>, b: Option<Branch>| {
        matches!((a, b), (Some(a), Some(b)) if a != b) as u32
    };
    let mut best: Option<(usize, u32)> = None;
    let mut consider = |c: (usize, u32)| {
        if best.is_none_or(|b| c < b) {
            best = Some(c);
        }
    };
    for &gr in &s.candidates {
        if let (Some(a), Some(b)) = (at_end(s, gr), at_end(t, gr)) {
            consider((1, differ(a, b)));
        }
    }
    // State: the path so far, the branch the part was placed with at its last node, the cost.
    fn dfs(
        g: &Graph,
        t: &End,
        path: &mut Vec<usize>,
        placed: Branch,
        cost: u32,
        out: &mut dyn FnMut(usize, u32),
        at_end: &dyn Fn(&End, GraspId) -> Option<Option<Branch>>,
    ) {
        let u = *path.last().unwrap();
        let differ = |a: Branch, b: Branch| (a != b) as u32;
        for o in &g.nodes[u].options {
            let transit = differ(placed, o.branch);
            if let Some(goal_branch) = at_end(t, o.grasp) {
                let to_goal = goal_branch.map_or(0, |b| differ(o.branch, b));
                out(path.len() + 1, cost + transit + to_goal);
            }
            for v in 0..g.nodes.len() {
                if path.contains(&v) {
                    continue;
                }
                if let Some(ov) = g.nodes[v].options.iter().find(|x| x.grasp == o.grasp) {
                    path.push(v);
                    let c = cost + transit + differ(o.branch, ov.branch);
                    dfs(g, t, path, ov.branch, c, out, at_end);
                    path.pop();
                }
            }
        }
    }
    for v in 0..g.nodes.len() {
        for o in &g.nodes[v].options {
            if let Some(sb) = at_end(s, o.grasp) {
                let c0 = sb.map_or(0, |b| (b != o.branch) as u32);
                dfs(
                    g,
                    t,
                    &mut vec![v],
                    o.branch,
                    c0,
                    &mut |h, c| consider((h, c)),
                    &at_end,
                );
            }
        }
    }
    best
}

/// The branch changes of a found path, recounted from its hops.
fn recount(g: &Graph, s: &End, t: &End, p: &super::search::Path) -> u32 {
    let branch = |v: Vertex, gr: GraspId| -> Option<Branch> {
        match v {
            Vertex::Start => s.slot(gr).and_then(|i| s.motion(i)).map(|m| m.branch),
            Vertex::Goal => t.slot(gr).and_then(|i| t.motion(i)).map(|m| m.branch),
            Vertex::Station(n) => g.nodes[n as usize]
                .options
                .iter()
                .find(|o| o.grasp == gr)
                .map(|o| o.branch),
        }
    };
    let mut seq = Vec::new();
    for h in &p.hops {
        seq.push(branch(h.from, h.grasp));
        seq.push(branch(h.to, h.grasp));
    }
    seq.windows(2)
        .map(|w| super::cost::branch_change(w[0], w[1]))
        .sum()
}

#[test]
fn search_matches_exhaustive_enumeration() {
    let mut rng = SplitMix64(11);
    let mut found = 0;
    for case in 0..400 {
        let (n, grasps) = (2 + rng.below(6), 3 + rng.below(6));
        let g = graph(&mut rng, n, grasps);
        let (s, t) = (end(&mut rng, grasps), end(&mut rng, grasps));
        let got = search(&g, &s, &t, &Removed::new());
        let want = brute(&g, &s, &t);
        match (&got, want) {
            (None, None) => {}
            (Some(p), Some((hops, changes))) => {
                found += 1;
                assert_eq!((p.hops.len(), p.changes), (hops, changes), "case {case}");
                assert_eq!(
                    recount(&g, &s, &t, p),
                    p.changes,
                    "case {case}: the path's own count"
                );
                assert_eq!(
                    (p.hops[0].from, p.hops.last().unwrap().to),
                    (Vertex::Start, Vertex::Goal)
                );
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
fn removed_options_reroute_or_cut_the_path() {
    // Start -g0- n0 -g1- n1 -g2- goal, and a detour n0 -g3- n2 -g4- n1.
    let o = |gs: &[u32]| -> Vec<StationOption> {
        gs.iter()
            .map(|&g| StationOption {
                grasp: GraspId(g),
                branch: motion(&mut SplitMix64(g as u64)).branch,
            })
            .collect()
    };
    let g = graph_of(vec![o(&[0, 1, 3]), o(&[1, 2, 4]), o(&[3, 4])], 5);
    let s = End::new(Some(PlacementId(0)), Pose::identity(), vec![GraspId(0)]);
    let t = End::new(Some(PlacementId(0)), Pose::identity(), vec![GraspId(2)]);
    let p = search(&g, &s, &t, &Removed::new()).unwrap();
    let stations: Vec<Vertex> = p.hops.iter().map(|h| h.to).collect();
    assert_eq!(
        stations,
        vec![Vertex::Station(0), Vertex::Station(1), Vertex::Goal]
    );
    // Without (n1, g1) the part goes round through n2.
    let removed: Removed = [(1, GraspId(1))].into_iter().collect();
    let p = search(&g, &s, &t, &removed).unwrap();
    let stations: Vec<Vertex> = p.hops.iter().map(|h| h.to).collect();
    assert_eq!(
        stations,
        vec![
            Vertex::Station(0),
            Vertex::Station(2),
            Vertex::Station(1),
            Vertex::Goal
        ]
    );
    assert_eq!(
        p.hops.iter().map(|h| h.grasp.0).collect::<Vec<_>>(),
        vec![0, 3, 4, 2]
    );
    // Without (n1, g2) the goal is cut off.
    let removed: Removed = [(1, GraspId(2))].into_iter().collect();
    assert!(search(&g, &s, &t, &removed).is_none());
}

/// A dense random graph (most grasps at most nodes, as at k = 0) with `n` nodes, some over 64 so
/// that the node sets span several words.
fn dense_graph(rng: &mut SplitMix64, n: usize, grasps: usize) -> Graph {
    let mut options = vec![Vec::new(); n];
    for node in options.iter_mut() {
        for g in 0..grasps as u32 {
            if rng.below(4) != 0 {
                let branch = Branch::from_index(rng.below(2) as u8).unwrap();
                node.push(StationOption {
                    grasp: GraspId(g),
                    branch,
                });
            }
        }
    }
    graph_of(options, grasps)
}

#[test]
fn shortcuts_return_the_paths_of_the_general_method() {
    // Direct moves, one regrasp and longer paths, with unchecked, feasible and infeasible end
    // candidates and removed options: `search` (with its shortcuts) and `layered` (the general
    // method alone) must return the same path, tie-break included.
    let mut rng = SplitMix64(20);
    let mut by_hops = [0usize; 4];
    for case in 0..3000 {
        let dense = case % 2 == 0;
        let (n, grasps) = if dense {
            (1 + rng.below(150), 2 + rng.below(12))
        } else {
            (2 + rng.below(8), 3 + rng.below(6))
        };
        let g = if dense {
            dense_graph(&mut rng, n, grasps)
        } else {
            graph(&mut rng, n, grasps)
        };
        let (s, mut t) = (end(&mut rng, grasps), end(&mut rng, grasps));
        if case % 3 == 0 {
            // No shared grasp: no direct move.
            let kept: Vec<usize> = (0..t.candidates.len())
                .filter(|&i| s.slot(t.candidates[i]).is_none())
                .collect();
            t.candidates = kept.iter().map(|&i| t.candidates[i]).collect();
            t.status = kept.iter().map(|&i| t.status[i].clone()).collect();
        }
        let mut removed = Removed::new();
        for _ in 0..rng.below(4) * n {
            let v = rng.below(n) as u32;
            if let Some(o) = g.nodes[v as usize].options.first() {
                removed.insert((v, o.grasp));
            }
        }
        let got = search(&g, &s, &t, &removed);
        assert_eq!(got, layered(&g, &s, &t, &removed), "case {case}");
        if let Some(p) = got {
            by_hops[(p.hops.len() - 1).min(3)] += 1;
        }
    }
    assert!(by_hops[..3].iter().all(|&c| c > 30), "{by_hops:?}");
}

#[test]
fn layers_by_words_are_the_layers_grasp_by_grasp() {
    // The node-bit layers (used when no option is removed) against the grasp-by-grasp ones, on
    // sparse and dense graphs (over 64 nodes: several words), with and without a target and a
    // depth limit: the same distances and the same touched layer.
    use super::layers::{by_grasps, by_words};
    let mut rng = SplitMix64(21);
    let (mut touched, mut deep) = (0, 0);
    for case in 0..2000 {
        let dense = case % 2 == 0;
        let (n, grasps) = if dense {
            (1 + rng.below(200), 2 + rng.below(12))
        } else {
            (2 + rng.below(90), 3 + rng.below(20))
        };
        let g = if dense {
            dense_graph(&mut rng, n, grasps)
        } else {
            // Sparse: a grasp at about one node in ten, so that paths take several layers.
            let mut options = vec![Vec::new(); n];
            for node in options.iter_mut() {
                for gr in 0..grasps as u32 {
                    if rng.below(10) == 0 {
                        node.push(StationOption {
                            grasp: GraspId(gr),
                            branch: Branch::from_index(0).unwrap(),
                        });
                    }
                }
            }
            graph_of(options, grasps)
        };
        let (s, t) = (end(&mut rng, grasps), end(&mut rng, grasps));
        let aim: Vec<bool> = (0..grasps)
            .map(|gr| {
                t.slot(GraspId(gr as u32))
                    .is_some_and(|i| t.alive(i) && s.slot(GraspId(gr as u32)).is_none())
            })
            .collect();
        let limit = [u32::MAX, 1, 2, 3][rng.below(4)];
        let target = (case % 3 != 0).then_some(&aim[..]);
        let (a, b) = (
            by_words(&g, &s, limit, target),
            by_grasps(&g, &s, &Removed::new(), limit, target),
        );
        assert_eq!(a.dist, b.dist, "case {case}");
        assert_eq!(a.touched, b.touched, "case {case}");
        touched += a.touched.is_some_and(|r| r > 1) as usize;
        deep += a.dist.iter().any(|&d| d >= 3 && d != super::layers::FAR) as usize;
    }
    // Paths of several layers, to the target and past it.
    assert!(touched > 30 && deep > 100, "{touched} {deep}");
}

#[test]
fn bit_set_programme_returns_the_paths_of_the_option_by_option_one() {
    // The general method (`layered`, its programme on grasp bit sets) and `search` (its
    // one-regrasp shortcut on the same sets) against the programme option by option
    // (`programme_reference`): the same path, tie-breaks included, on sparse
    // graphs (paths of several regrasps), dense ones (over 64 grasps: several words a set;
    // over 64 nodes), unchecked, feasible and infeasible end candidates on up to eight
    // branches, and removed options.
    use super::programme_reference::layered_reference;
    let mut rng = SplitMix64(22);
    let mut by_hops = [0usize; 6];
    for case in 0..3000 {
        let kind = case % 3;
        let (n, grasps) = match kind {
            0 => (2 + rng.below(40), 3 + rng.below(30)),
            1 => (2 + rng.below(100), 60 + rng.below(90)),
            _ => (2 + rng.below(12), 3 + rng.below(8)),
        };
        let density = [2, 12, 3][kind];
        let branches = 1 + rng.below(8) as u8;
        let mut options = vec![Vec::new(); n];
        for (i, node) in options.iter_mut().enumerate() {
            for gr in 0..grasps as u32 {
                // Kind 0 is a corridor: grasp g near node g n / grasps, so that paths from the
                // low grasps to the high ones take several regrasps.
                let near = (gr as f64 * n as f64 / grasps as f64 - i as f64).abs() <= 2.0;
                if (kind != 0 || near) && rng.below(density) == 0 {
                    node.push(StationOption {
                        grasp: GraspId(gr),
                        branch: Branch::from_index(rng.below(branches as usize) as u8).unwrap(),
                    });
                }
            }
        }
        let g = graph_of(options, grasps);
        let mut ends = [end(&mut rng, grasps), end(&mut rng, grasps)];
        for e in ends.iter_mut() {
            for s in e.status.iter_mut() {
                if let Status::Feasible(p) = s {
                    p.motion.branch =
                        Branch::from_index(rng.below(branches as usize) as u8).unwrap();
                }
            }
        }
        if kind == 0 {
            // The start at the corridor's low grasps, the goal at its high ones.
            for (i, e) in ends.iter_mut().enumerate() {
                let keep: Vec<usize> = (0..e.candidates.len())
                    .filter(|&c| {
                        let at = e.candidates[c].0 as usize * 4 / grasps;
                        at == [0, 3][i]
                    })
                    .collect();
                e.candidates = keep.iter().map(|&c| e.candidates[c]).collect();
                e.status = keep.iter().map(|&c| e.status[c].clone()).collect();
            }
        }
        let [s, t] = ends;
        let mut removed = Removed::new();
        if case % 2 == 1 {
            for _ in 0..rng.below(3) * n {
                let v = rng.below(n) as u32;
                let o = &g.nodes[v as usize].options;
                if !o.is_empty() {
                    removed.insert((v, o[rng.below(o.len())].grasp));
                }
            }
        }
        let got = layered(&g, &s, &t, &removed);
        let want = layered_reference(&g, &s, &t, &removed);
        assert_eq!(got, want, "case {case}");
        // The shortcuts (one regrasp on the same sets) against the reference too.
        assert_eq!(search(&g, &s, &t, &removed), want, "case {case}");
        if let Some(p) = got {
            by_hops[(p.hops.len() - 1).min(5)] += 1;
        }
    }
    // Paths of two, three and more regrasps, where the programme relaxes.
    assert!(by_hops[2..].iter().all(|&c| c > 10), "{by_hops:?}");
}
