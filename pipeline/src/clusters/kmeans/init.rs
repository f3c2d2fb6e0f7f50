//! k-means++ seeding (Arthur and Vassilvitskii 2007) from a seeded SplitMix64.

use super::{distance_sq, Points};
use crate::clusters::rng::SplitMix64;

/// Picks up to `k` initial centres among `points`: the first uniformly, each next one with
/// probability proportional to its squared distance to the nearest centre already picked.
///
/// Behaviour: deterministic for a given `seed` (sums in point order). Stops early, with fewer than
/// `k` centres, when every point coincides with a picked centre (fewer than `k` distinct points).
/// Returns no centre for no points or `k = 0`.
///
/// Performance: `n · k` squared distances.
pub fn kmeans_pp(points: &Points, k: usize, seed: u64) -> Points {
    let n = points.len();
    let mut centres = Points::new(points.dim());
    if n == 0 || k == 0 {
        return centres;
    }
    let mut rng = SplitMix64::new(seed);
    let first = rng.below(n);
    centres.push(points.row(first));
    let mut nearest: Vec<f64> = (0..n)
        .map(|i| distance_sq(points.row(i), points.row(first)))
        .collect();
    while centres.len() < k {
        let total: f64 = nearest.iter().sum();
        if total <= 0.0 {
            break;
        }
        let target = rng.next_f64() * total;
        let mut acc = 0.0;
        // The last point with a positive weight catches a target that rounding left unreached.
        let mut pick = nearest.iter().rposition(|&w| w > 0.0).unwrap_or(0);
        for (i, &w) in nearest.iter().enumerate() {
            acc += w;
            if acc > target && w > 0.0 {
                pick = i;
                break;
            }
        }
        centres.push(points.row(pick));
        let row = points.row(pick);
        for (i, w) in nearest.iter_mut().enumerate() {
            *w = w.min(distance_sq(points.row(i), row));
        }
    }
    centres
}
