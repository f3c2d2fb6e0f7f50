//! A bounding-box tree over a mesh's triangles, for the held part's box tests: a query visits
//! only the triangles whose bounds overlap the box's, instead of all of them (a 200,000-triangle
//! part against the fixed gripper's boxes, for every grasp).

use super::collide::aabb_overlap;
use regrasp_query::math::Point3;

/// Leaves hold at most this many triangles.
const LEAF: usize = 8;

/// Axis-aligned bounds (min, max).
type Aabb = (Point3, Point3);

/// A binary tree of triangle bounds, split at the median of the longest axis.
#[derive(Clone, Debug)]
pub struct TriangleTree {
    /// Nodes: bounds, and either two children or a range of `order`.
    nodes: Vec<(Aabb, Kind)>,
    /// Triangle indices, grouped by leaf.
    order: Vec<u32>,
    /// Each triangle's bounds, by index.
    boxes: Vec<Aabb>,
}

#[derive(Clone, Copy, Debug)]
enum Kind {
    Inner(u32, u32),
    Leaf(u32, u32),
}

fn union(a: &Aabb, b: &Aabb) -> Aabb {
    (a.0.inf(&b.0), a.1.sup(&b.1))
}

impl TriangleTree {
    /// The tree over `boxes` (one per triangle, by index). Deterministic.
    pub fn new(boxes: &[Aabb]) -> TriangleTree {
        let mut tree = TriangleTree {
            nodes: Vec::new(),
            order: (0..boxes.len() as u32).collect(),
            boxes: boxes.to_vec(),
        };
        if !boxes.is_empty() {
            let n = boxes.len();
            tree.build(boxes, 0, n);
        }
        tree
    }

    fn build(&mut self, boxes: &[Aabb], lo: usize, hi: usize) -> u32 {
        let bounds = self.order[lo..hi]
            .iter()
            .map(|&t| boxes[t as usize])
            .reduce(|a, b| union(&a, &b))
            .expect("a non-empty range");
        let id = self.nodes.len() as u32;
        if hi - lo <= LEAF {
            self.nodes.push((bounds, Kind::Leaf(lo as u32, hi as u32)));
            return id;
        }
        self.nodes.push((bounds, Kind::Leaf(0, 0)));
        let ext = bounds.1 - bounds.0;
        let axis = if ext.x >= ext.y && ext.x >= ext.z {
            0
        } else if ext.y >= ext.z {
            1
        } else {
            2
        };
        let centre = |t: &u32| boxes[*t as usize].0[axis] + boxes[*t as usize].1[axis];
        let mid = (lo + hi) / 2;
        self.order[lo..hi].select_nth_unstable_by(mid - lo, |a, b| {
            centre(a).total_cmp(&centre(b)).then(a.cmp(b))
        });
        let left = self.build(boxes, lo, mid);
        let right = self.build(boxes, mid, hi);
        self.nodes[id as usize].1 = Kind::Inner(left, right);
        id
    }

    /// Whether `hit` holds for some triangle whose bounds overlap `query`; triangles are tried
    /// in the tree's order, and the search stops at the first hit.
    pub fn any(&self, query: &Aabb, mut hit: impl FnMut(usize) -> bool) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let mut stack = vec![0u32];
        while let Some(n) = stack.pop() {
            let (bounds, kind) = &self.nodes[n as usize];
            if !aabb_overlap(bounds, query) {
                continue;
            }
            match *kind {
                Kind::Inner(a, b) => stack.extend([b, a]),
                Kind::Leaf(lo, hi) => {
                    let leaf = &self.order[lo as usize..hi as usize];
                    if leaf
                        .iter()
                        .any(|&t| aabb_overlap(&self.boxes[t as usize], query) && hit(t as usize))
                    {
                        return true;
                    }
                }
            }
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::placements::tests_support::Rng;

    /// The tree finds a hit exactly when a brute-force scan over the overlapping boxes does.
    #[test]
    fn queries_agree_with_brute_force() {
        let mut rng = Rng::new(11);
        let boxes: Vec<Aabb> = (0..2000)
            .map(|_| {
                let c = Point3::new(
                    rng.uniform(0.0, 1.0),
                    rng.uniform(0.0, 1.0),
                    rng.uniform(0.0, 1.0),
                );
                let h = rng.uniform(0.0, 0.02);
                (c.map(|v| v - h), c.map(|v| v + h))
            })
            .collect();
        let tree = TriangleTree::new(&boxes);
        for _ in 0..300 {
            let c = Point3::new(
                rng.uniform(0.0, 1.0),
                rng.uniform(0.0, 1.0),
                rng.uniform(0.0, 1.0),
            );
            let h = rng.uniform(0.0, 0.1);
            let q = (c.map(|v| v - h), c.map(|v| v + h));
            // Hits only on triangles whose index is a multiple of 7, to test the predicate too.
            let brute = (0..boxes.len()).any(|t| aabb_overlap(&boxes[t], &q) && t % 7 == 0);
            let mut seen = Vec::new();
            let found = tree.any(&q, |t| {
                seen.push(t);
                t % 7 == 0
            });
            assert_eq!(found, brute);
            assert!(seen.iter().all(|&t| aabb_overlap(&boxes[t], &q)));
        }
        assert!(!TriangleTree::new(&[]).any(&boxes[0], |_| true));
    }
}
