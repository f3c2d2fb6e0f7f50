//! RRT-Connect (Kuffner and LaValle 2000) in joint space, seeded, with shortcutting.
//!
//! Two trees grow from the start and the goal; each iteration samples a configuration within the
//! joint limits, extends one tree one step towards it, then greedily connects the other tree to
//! the new node; the trees swap roles every iteration. Distances are the sweep bound of
//! `bound::SweepBound` (metres any point of the robot may travel), so a step of 0.1 moves no
//! point more than 10 cm. Nearest neighbours by linear scan: the trees stay small (hundreds of
//! nodes) and a scan is deterministic.
//!
//! Written here rather than taken from the `rrt` crate (openrr): its `dual_rrt_connect` tests
//! only the points it adds (`is_free(point)`), not the segments between them, and measures
//! Euclidean joint distance in a k-d tree; a transit must be checked along every segment at the
//! 5 mm sweep resolution, with the sweep bound as the metric. The sampler is our seeded
//! SplitMix64, so plans are the same bytes on every run.

use super::bound::lerp;
use crate::rng::SplitMix64;

/// The parameters of one sampled search.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RrtParams {
    /// Iterations before giving up.
    pub max_iterations: usize,
    /// The longest extension, in the metric's units (m of sweep).
    pub step: f64,
    /// Random shortcut attempts on a found path.
    pub shortcut_tries: usize,
}

/// A tree of configurations with parent links.
struct Tree {
    q: Vec<[f64; 6]>,
    parent: Vec<usize>,
}

impl Tree {
    fn new(root: [f64; 6]) -> Tree {
        Tree {
            q: vec![root],
            parent: vec![usize::MAX],
        }
    }

    fn nearest(&self, x: &[f64; 6], metric: &impl Fn(&[f64; 6], &[f64; 6]) -> f64) -> usize {
        let mut best = (f64::INFINITY, 0);
        for (i, q) in self.q.iter().enumerate() {
            let d = metric(q, x);
            if d < best.0 {
                best = (d, i);
            }
        }
        best.1
    }

    fn path_to_root(&self, mut i: usize) -> Vec<[f64; 6]> {
        let mut out = Vec::new();
        while i != usize::MAX {
            out.push(self.q[i]);
            i = self.parent[i];
        }
        out
    }
}

enum Extend {
    Reached(usize),
    Advanced(usize),
    Trapped,
}

fn extend(
    tree: &mut Tree,
    target: &[f64; 6],
    step: f64,
    metric: &impl Fn(&[f64; 6], &[f64; 6]) -> f64,
    free: &mut impl FnMut(&[f64; 6], &[f64; 6]) -> bool,
) -> Extend {
    let near = tree.nearest(target, metric);
    let from = tree.q[near];
    let d = metric(&from, target);
    let (to, reached) = if d <= step {
        (*target, true)
    } else {
        (lerp(&from, target, step / d), false)
    };
    if !free(&from, &to) {
        return Extend::Trapped;
    }
    tree.q.push(to);
    tree.parent.push(near);
    let i = tree.q.len() - 1;
    if reached {
        Extend::Reached(i)
    } else {
        Extend::Advanced(i)
    }
}

/// A collision-free path from `start` to `goal` (both included), or `None` after
/// `params.max_iterations`. `free(a, b)` says whether the straight segment is free;
/// `[lo, hi]` are the joint limits sampled within.
pub fn rrt_connect(
    start: [f64; 6],
    goal: [f64; 6],
    [lo, hi]: [&[f64; 6]; 2],
    params: &RrtParams,
    rng: &mut SplitMix64,
    metric: &impl Fn(&[f64; 6], &[f64; 6]) -> f64,
    free: &mut impl FnMut(&[f64; 6], &[f64; 6]) -> bool,
) -> Option<Vec<[f64; 6]>> {
    let mut a = Tree::new(start);
    let mut b = Tree::new(goal);
    let mut a_is_start = true;
    for _ in 0..params.max_iterations {
        let sample: [f64; 6] = std::array::from_fn(|i| lo[i] + rng.next_f64() * (hi[i] - lo[i]));
        let new = match extend(&mut a, &sample, params.step, metric, free) {
            Extend::Trapped => None,
            Extend::Reached(i) | Extend::Advanced(i) => Some(i),
        };
        if let Some(i) = new {
            let target = a.q[i];
            loop {
                match extend(&mut b, &target, params.step, metric, free) {
                    Extend::Advanced(_) => continue,
                    Extend::Trapped => break,
                    Extend::Reached(j) => {
                        let mut from_a = a.path_to_root(i);
                        from_a.reverse();
                        let to_b = b.path_to_root(j);
                        // `to_b` starts at the node equal to `target`: skip it.
                        from_a.extend(to_b.into_iter().skip(1));
                        if !a_is_start {
                            from_a.reverse();
                        }
                        return Some(from_a);
                    }
                }
            }
        }
        std::mem::swap(&mut a, &mut b);
        a_is_start = !a_is_start;
    }
    None
}

/// Shortens a path by random shortcuts: two points on it (anywhere along its segments) joined by
/// a straight free segment replace what lies between them. Ends are kept.
pub fn shortcut(
    mut path: Vec<[f64; 6]>,
    tries: usize,
    rng: &mut SplitMix64,
    free: &mut impl FnMut(&[f64; 6], &[f64; 6]) -> bool,
) -> Vec<[f64; 6]> {
    for _ in 0..tries {
        if path.len() < 3 {
            break;
        }
        let n = path.len() - 1;
        let (mut i, mut j) = (rng.below(n), rng.below(n));
        if i == j {
            continue;
        }
        if i > j {
            std::mem::swap(&mut i, &mut j);
        }
        let (s, t) = (rng.next_f64(), rng.next_f64());
        let p = lerp(&path[i], &path[i + 1], s);
        let q = lerp(&path[j], &path[j + 1], t);
        if free(&p, &q) {
            let mut next = path[..=i].to_vec();
            next.push(p);
            next.push(q);
            next.extend_from_slice(&path[j + 1..]);
            next.dedup();
            path = next;
        }
    }
    // Drop interior vertices whose neighbours see each other directly.
    let mut k = 1;
    while k + 1 < path.len() {
        if free(&path[k - 1], &path[k + 1]) {
            path.remove(k);
        } else {
            k += 1;
        }
    }
    path
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 6-D box with a wall at x0 in (-0.1, 0.1) for |x1| < 0.8: the path must go round it, and
    /// every segment of the answer is free (by fine sampling, not the planner's own test).
    #[test]
    fn finds_a_path_round_a_wall_and_shortcuts_keep_it_free() {
        let blocked = |q: &[f64; 6]| q[0].abs() < 0.1 && q[1].abs() < 0.8;
        let seg_free = |a: &[f64; 6], b: &[f64; 6], n: usize| {
            (0..=n).all(|j| !blocked(&lerp(a, b, j as f64 / n as f64)))
        };
        let metric = |a: &[f64; 6], b: &[f64; 6]| {
            a.iter()
                .zip(b)
                .map(|(x, y)| (x - y).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        let free = |a: &[f64; 6], b: &[f64; 6]| seg_free(a, b, 200);
        let (lo, hi) = ([-1.0; 6], [1.0; 6]);
        let params = RrtParams {
            max_iterations: 50000,
            step: 0.1,
            shortcut_tries: 100,
        };
        let start = [-0.5, 0.0, 0.0, 0.0, 0.0, 0.0];
        let goal = [0.5, 0.0, 0.0, 0.0, 0.0, 0.0];
        assert!(!free(&start, &goal));
        let run = |seed| {
            let mut rng = SplitMix64::new(seed);
            let mut free = |a: &[f64; 6], b: &[f64; 6]| seg_free(a, b, 200);
            let p = rrt_connect(
                start,
                goal,
                [&lo, &hi],
                &params,
                &mut rng,
                &metric,
                &mut free,
            )
            .expect("a path");
            shortcut(p, params.shortcut_tries, &mut rng, &mut free)
        };
        let p = run(3);
        assert_eq!(p[0], start);
        assert_eq!(*p.last().unwrap(), goal);
        for w in p.windows(2) {
            assert!(seg_free(&w[0], &w[1], 2000), "{:?} -> {:?}", w[0], w[1]);
        }
        // It goes round: some vertex has |x1| >= 0.8.
        assert!(p.iter().any(|q| q[1].abs() >= 0.8 - 1e-9));
        // Seeded: the same seed gives the same path.
        assert_eq!(p, run(3));
        // An enclosed goal is not reached.
        let mut enclosed = |_: &[f64; 6], b: &[f64; 6]| b[0] < 0.0;
        let mut rng = SplitMix64::new(1);
        let small = RrtParams {
            max_iterations: 200,
            ..params
        };
        assert!(rrt_connect(
            start,
            goal,
            [&lo, &hi],
            &small,
            &mut rng,
            &metric,
            &mut enclosed
        )
        .is_none());
    }
}
