//! Coverage representatives: after k-means, extra members of the grasp set of k so that no
//! resting pose on the table is stranded.
//!
//! The k representatives (each cluster's member nearest its centre) are chosen without regard to
//! which grasps each plane placement leaves free, so a resting pose can keep none of them even
//! though dozens of its grasps are usable (the paper keeps every face covered, its Fig. 1). This
//! module adds, per k, the fewest-it-can extra grasps ("coverage representatives") such that
//! every plane placement keeps at least `min(m, its usable count)` usable grasps in the set.
//! The clustering itself (assignment, centres, nearest representatives) is not changed.
//!
//! Greedy multi-cover, deterministic: while a placement is short, add the grasp outside the set
//! that is usable at the most short placements; ties by the smaller distance to its cluster's
//! centre (the most typical member of its cluster), then the lower grasp id. Then drop, in
//! reverse order of addition, every extra whose removal keeps every placement covered, so no
//! extra is redundant. Every step is sequential over sorted inputs: the result does not depend
//! on the thread count.

use super::Clustering;
use regrasp_query::math::{Pose, Vector3};

/// The coverage of one k's grasp set over the plane placements.
#[derive(Clone, Debug, PartialEq)]
pub struct Coverage {
    /// The coverage representatives added, ascending grasp ids; none is a nearest representative.
    pub extras: Vec<usize>,
    /// For each placement (in the input's order), its usable grasps in the set before the extras.
    pub before: Vec<usize>,
    /// For each placement, its usable grasps in the set with the extras.
    pub after: Vec<usize>,
}

/// The coverage representatives for `clustering` (see the module doc).
///
/// Arguments: `usable[p]` are the grasps (ids into the clustering's grasps) usable at plane
/// placement p; duplicates are ignored. `min` is the number of usable grasps each placement must
/// keep (capped by its usable count); 0 turns coverage off. Distances are the clustering's
/// `distance_to_centre`.
///
/// Panics when a grasp id is not below the clustering's grasp count (a caller's bug: the stage
/// checks ids when it reads `placement_grasps.parquet`).
///
/// ```
/// use regrasp_pipeline::clusters::{cover_placements, Clustering, KMeansStats};
/// // Four grasps in two clusters, representatives 0 and 2; placement 1 can use only grasps 1, 3.
/// let c = Clustering {
///     k: 2,
///     assignment: vec![0, 0, 1, 1],
///     representative: vec![0, 2],
///     distance_to_centre: vec![0.0, 0.5, 0.0, 0.2],
///     stats: KMeansStats::default(),
/// };
/// let cov = cover_placements(&c, &[vec![0, 2], vec![1, 3]], 1);
/// assert_eq!(cov.extras, vec![3]); // same gain, 3 is nearer its centre
/// assert_eq!((cov.before, cov.after), (vec![2, 0], vec![2, 1]));
/// ```
pub fn cover_placements(clustering: &Clustering, usable: &[Vec<usize>], min: usize) -> Coverage {
    let need: Vec<usize> = usable.iter().map(|_| min).collect();
    cover_lists(clustering, usable, &need)
}

/// The general form of [`cover_placements`]: list i (grasp ids, duplicates ignored) must keep at
/// least `min(need[i], its distinct count)` grasps in the set. The stage's lists are the plane
/// placements (need `coverage_min`) followed by their approach sectors (need 1, see
/// [`approach_sectors`]); `before` and `after` are given for every list.
///
/// Panics when the two slices differ in length or a grasp id is not below the grasp count.
pub fn cover_lists(clustering: &Clustering, lists: &[Vec<usize>], need: &[usize]) -> Coverage {
    assert_eq!(lists.len(), need.len(), "one need per list");
    let n = clustering.assignment.len();
    let lists: Vec<Vec<usize>> = lists
        .iter()
        .map(|u| {
            let mut u = u.clone();
            u.sort_unstable();
            u.dedup();
            assert!(
                u.last().is_none_or(|&g| g < n),
                "grasp id {:?} not below the grasp count {n}",
                u.last()
            );
            u
        })
        .collect();
    let mut in_set = vec![false; n];
    for &r in &clustering.representative {
        in_set[r] = true;
    }
    let count = |in_set: &[bool], u: &[usize]| u.iter().filter(|&&g| in_set[g]).count();
    let before: Vec<usize> = lists.iter().map(|u| count(&in_set, u)).collect();
    let need: Vec<usize> = lists
        .iter()
        .zip(need)
        .map(|(u, &m)| m.min(u.len()))
        .collect();
    // The placements each grasp is usable at.
    let mut at: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (p, u) in lists.iter().enumerate() {
        for &g in u {
            at[g].push(p);
        }
    }
    let mut short: Vec<usize> = need
        .iter()
        .zip(&before)
        .map(|(&w, &h)| w.saturating_sub(h))
        .collect();
    let mut added = Vec::new();
    while short.iter().any(|&s| s > 0) {
        // Candidates: grasps outside the set usable at a short placement. One exists while a
        // placement is short, since it needs at most its usable count.
        let mut best: Option<(usize, usize)> = None; // (gain, grasp)
        for (p, u) in lists.iter().enumerate() {
            if short[p] == 0 {
                continue;
            }
            for &g in u {
                if in_set[g] {
                    continue;
                }
                let gain = at[g].iter().filter(|&&q| short[q] > 0).count();
                let better = match best {
                    None => true,
                    Some((bg, b)) => {
                        let (dg, db) = (
                            clustering.distance_to_centre[g],
                            clustering.distance_to_centre[b],
                        );
                        gain > bg || (gain == bg && (dg < db || (dg == db && g < b)))
                    }
                };
                if better {
                    best = Some((gain, g));
                }
            }
        }
        let (_, g) = best.expect("a short placement has a usable grasp outside the set");
        in_set[g] = true;
        added.push(g);
        for &q in &at[g] {
            short[q] = short[q].saturating_sub(1);
        }
    }
    // Prune: an extra whose removal leaves every placement covered is dropped (latest first).
    let mut have: Vec<usize> = lists.iter().map(|u| count(&in_set, u)).collect();
    for &g in added.iter().rev() {
        if at[g].iter().all(|&q| have[q] > need[q]) {
            in_set[g] = false;
            for &q in &at[g] {
                have[q] -= 1;
            }
        }
    }
    let mut extras: Vec<usize> = added.into_iter().filter(|&g| in_set[g]).collect();
    extras.sort_unstable();
    Coverage {
        extras,
        before,
        after: have,
    }
}

/// Cosine of the largest angle between a grasp's approach axis and straight down for the grasp
/// to count as a top grasp (20°): its own sector, whatever its azimuth. A grasp tilted further
/// from the vertical reaches the part from one side, and that side turns with the task's yaw
/// (measured: with 45° the screw lying on its side kept 72.3 % at k = 24 against 98.6 % with
/// 20°, its tilted grasps all in the top sector).
pub const TOP_COS: f64 = 0.939_692_620_785_908_4;

/// The approach sectors of the plane placements' usable grasps: for each placement (in the input
/// order) `sectors + 1` lists, the top grasps (approach axis within 20° of straight down at the
/// placement, [`TOP_COS`]) then the others by the azimuth of their approach axis on the table, in `sectors`
/// equal sectors from −π. Empty when `sectors` is 0.
///
/// Why: a task puts a resting pose at any yaw and position on the table, and the arm reaches a
/// side grasp only when its approach points roughly away from the arm's base. Grasps usable on
/// the table but all approaching from one side are all out of reach at the yaws that turn that
/// side away from the arm; one grasp per sector keeps a reachable one at every yaw.
///
/// Arguments: `grasps` are `object_T_tcp` by grasp id (z the approach axis), `placements` the
/// plane placements' `station_T_object` (z up), `usable[p]` placement p's usable grasp ids.
///
/// ```
/// use regrasp_pipeline::clusters::approach_sectors;
/// use regrasp_query::math::{Pose, Vector3};
/// let down = Pose::rotation(Vector3::x() * std::f64::consts::PI); // approach -z: a top grasp
/// let north = Pose::rotation(Vector3::x() * -std::f64::consts::FRAC_PI_2); // approach +y
/// let south = Pose::rotation(Vector3::x() * std::f64::consts::FRAC_PI_2); // approach -y
/// let lists = approach_sectors(&[down, north, south], &[Pose::identity()], &[vec![0, 1, 2]], 2);
/// assert_eq!(lists, vec![vec![0], vec![2], vec![1]]); // top; azimuth [-π, 0); [0, π)
/// ```
pub fn approach_sectors(
    grasps: &[Pose],
    placements: &[Pose],
    usable: &[Vec<usize>],
    sectors: usize,
) -> Vec<Vec<usize>> {
    assert_eq!(
        placements.len(),
        usable.len(),
        "one pose per plane placement"
    );
    if sectors == 0 {
        return Vec::new();
    }
    let width = std::f64::consts::TAU / sectors as f64;
    let mut lists = vec![Vec::new(); usable.len() * (sectors + 1)];
    for (p, (pose, u)) in placements.iter().zip(usable).enumerate() {
        for &g in u {
            let a = pose.rotation * (grasps[g].rotation * Vector3::z());
            let slot = if -a.z >= TOP_COS {
                0
            } else {
                let azimuth = a.y.atan2(a.x) + std::f64::consts::PI;
                1 + ((azimuth / width) as usize).min(sectors - 1)
            };
            lists[p * (sectors + 1) + slot].push(g);
        }
    }
    lists
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clusters::KMeansStats;

    struct Lcg(u64);
    impl Lcg {
        fn below(&mut self, n: usize) -> usize {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((self.0 >> 33) % n as u64) as usize
        }
    }

    /// A random clustering of `n` grasps into `k` clusters and random usable lists.
    fn instance(
        rng: &mut Lcg,
        n: usize,
        k: usize,
        placements: usize,
    ) -> (Clustering, Vec<Vec<usize>>) {
        let assignment: Vec<u32> = (0..n)
            .map(|i| if i < k { i as u32 } else { rng.below(k) as u32 })
            .collect();
        let distance_to_centre: Vec<f64> = (0..n).map(|_| rng.below(5) as f64 * 0.1).collect();
        let representative = (0..k)
            .map(|c| {
                (0..n)
                    .filter(|&i| assignment[i] == c as u32)
                    .min_by(|&a, &b| {
                        distance_to_centre[a]
                            .total_cmp(&distance_to_centre[b])
                            .then(a.cmp(&b))
                    })
                    .unwrap()
            })
            .collect();
        let usable = (0..placements)
            .map(|_| {
                let size = rng.below(n + 1);
                (0..size).map(|_| rng.below(n)).collect()
            })
            .collect();
        let c = Clustering {
            k,
            assignment,
            representative,
            distance_to_centre,
            stats: KMeansStats::default(),
        };
        (c, usable)
    }

    fn covered(c: &Clustering, usable: &[Vec<usize>], extras: &[usize], min: usize) -> bool {
        usable.iter().all(|u| {
            let mut u = u.clone();
            u.sort_unstable();
            u.dedup();
            let have = u
                .iter()
                .filter(|g| c.representative.contains(g) || extras.contains(g))
                .count();
            have >= min.min(u.len())
        })
    }

    /// The fewest extras that cover, by trying every subset of the grasps outside the set.
    fn fewest(c: &Clustering, usable: &[Vec<usize>], min: usize) -> usize {
        let outside: Vec<usize> = (0..c.assignment.len())
            .filter(|g| !c.representative.contains(g))
            .collect();
        (0..1u32 << outside.len())
            .filter(|mask| {
                let extras: Vec<usize> = (0..outside.len())
                    .filter(|b| mask >> b & 1 == 1)
                    .map(|b| outside[b])
                    .collect();
                covered(c, usable, &extras, min)
            })
            .map(|mask| mask.count_ones() as usize)
            .min()
            .expect("every grasp covers")
    }

    #[test]
    fn random_instances_are_covered_with_no_redundant_extra_and_near_the_fewest() {
        let mut rng = Lcg(7);
        let mut with_extras = 0;
        for case in 0..400 {
            let n = 3 + rng.below(10);
            let k = 1 + rng.below(n.min(5));
            let placements = 1 + rng.below(6);
            let (c, usable) = instance(&mut rng, n, k, placements);
            let min = rng.below(5);
            let cov = cover_placements(&c, &usable, min);
            assert!(
                covered(&c, &usable, &cov.extras, min),
                "case {case}: not covered: {cov:?} {usable:?}"
            );
            // Extras are new, ascending, and each one is needed.
            assert!(cov.extras.windows(2).all(|w| w[0] < w[1]), "case {case}");
            assert!(
                cov.extras.iter().all(|g| !c.representative.contains(g)),
                "case {case}"
            );
            for drop in 0..cov.extras.len() {
                let fewer: Vec<usize> = cov
                    .extras
                    .iter()
                    .enumerate()
                    .filter(|&(i, _)| i != drop)
                    .map(|(_, &g)| g)
                    .collect();
                assert!(
                    !covered(&c, &usable, &fewer, min),
                    "case {case}: extra {} is redundant",
                    cov.extras[drop]
                );
            }
            // Near the optimum: greedy multi-cover is within the harmonic number of the largest
            // gain (at most 6 placements here: H(6) < 2.45) of the fewest.
            let best = fewest(&c, &usable, min);
            assert!(
                cov.extras.len() as f64 <= 2.45 * best as f64,
                "case {case}: {} extras, {best} suffice",
                cov.extras.len()
            );
            if best == 0 {
                assert!(
                    cov.extras.is_empty(),
                    "case {case}: extras added where none were needed"
                );
            }
            with_extras += !cov.extras.is_empty() as usize;
            // The counts.
            for (p, u) in usable.iter().enumerate() {
                let mut u = u.clone();
                u.sort_unstable();
                u.dedup();
                let b = u.iter().filter(|g| c.representative.contains(g)).count();
                assert_eq!(cov.before[p], b, "case {case}");
                assert_eq!(
                    cov.after[p],
                    b + u.iter().filter(|g| cov.extras.contains(g)).count(),
                    "case {case}"
                );
            }
        }
        assert!(
            with_extras > 100,
            "only {with_extras} of 400 cases needed extras: the test is too easy"
        );
    }

    #[test]
    fn min_zero_or_placements_already_covered_add_nothing() {
        let mut rng = Lcg(11);
        for _ in 0..100 {
            let (c, usable) = instance(&mut rng, 12, 4, 5);
            assert!(cover_placements(&c, &usable, 0).extras.is_empty());
        }
        // Every placement holds two representatives: min 2 adds nothing, min 3 does.
        let c = Clustering {
            k: 3,
            assignment: vec![0, 1, 2, 0, 1, 2],
            representative: vec![0, 1, 2],
            distance_to_centre: vec![0.0; 6],
            stats: KMeansStats::default(),
        };
        let usable = vec![vec![0, 1, 3], vec![1, 2, 4, 5], vec![0, 2]];
        assert!(cover_placements(&c, &usable, 2).extras.is_empty());
        let cov = cover_placements(&c, &usable, 3);
        // Placement 0 needs 3 (has 0, 1: adds 3); placement 1 needs 3 (has 1, 2: adds 4, the
        // lower id of 4 and 5 at equal gain and distance); placement 2 has only 2 usable.
        assert_eq!(cov.extras, vec![3, 4]);
        assert_eq!(cov.after, vec![3, 3, 2]);
    }

    #[test]
    fn the_grasp_usable_at_most_short_placements_wins_then_the_nearest_to_its_centre() {
        let c = Clustering {
            k: 1,
            assignment: vec![0; 5],
            representative: vec![0],
            distance_to_centre: vec![0.0, 0.1, 0.3, 0.2, 0.9],
            stats: KMeansStats::default(),
        };
        // Grasp 4 is usable at both short placements: one extra instead of two.
        let usable = vec![vec![1, 4], vec![2, 4], vec![3]];
        assert_eq!(cover_placements(&c, &usable, 1).extras, vec![3, 4]);
        // Equal gain: the nearer one to its centre (grasp 1 at 0.1 before grasp 2 at 0.3).
        assert_eq!(cover_placements(&c, &[vec![2, 1]], 1).extras, vec![1]);
        // Input order and duplicates do not matter.
        assert_eq!(
            cover_placements(&c, &[vec![4, 2, 4, 1, 1]], 1).extras,
            vec![1]
        );
    }
}
