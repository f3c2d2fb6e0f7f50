//! Elkan's assignment step (Elkan 2003, "Using the triangle inequality to accelerate k-means").
//!
//! Kept per point x: an upper bound `u(x)` on the distance to its centre and a lower bound
//! `l(x, c)` on the distance to every centre c; per iteration, the centre–centre distances
//! `d(c, c')` and `s(c) = ½ min d(c, c')`. A centre c is ruled out for x when
//! `l(x, c) > u(x)` or `½ d(a(x), c) > u(x)` (then `d(x, c) ≥ d(a(x), c) − d(x, a(x)) > u(x)`),
//! and all of them when `s(a(x)) > u(x)`. After the update, `u += drift(a(x))` and
//! `l(x, c) −= drift(c)` keep the bounds valid.
//!
//! Exactness. Lloyd picks the lowest (distance, index) pair with distances from [`distance`].
//! Elkan computes every distance it does not rule out with the same function, compares pairs the
//! same way, and rules a centre out only when it is *strictly* farther, so the pick is the same.
//! Two precautions make "strictly farther" hold for the computed values and not only for the
//! exact ones: (1) bounds are kept as bounds on exact distances, widened by the factor 1 ± η
//! (η = 1e-10, far above the ≤ (m + 3)·2⁻⁵³ relative error of one computed distance in R^m and of
//! one add/subtract), each time they are set or updated; (2) a prune needs `bound > u·(1 + 4η)`,
//! which leaves room for the error of the two computed distances being compared. Equal distances
//! are therefore never pruned and fall to the same lowest-index rule as in Lloyd.

use super::{distance, Assigner, Assignment, KMeansStats, Moves, Points};

/// The relative margin on bounds (see the module doc).
const ETA: f64 = 1e-10;
/// A bound must beat `u` by this factor to rule a centre out.
const SAFE: f64 = 1.0 + 4.0 * ETA;

/// Bounds kept between iterations.
pub(super) struct Elkan {
    k: usize,
    /// Upper bound on the exact distance of each point to its centre.
    upper: Vec<f64>,
    /// Lower bounds on the exact distance of each point to each centre, `n · k`, row per point.
    lower: Vec<f64>,
    /// Lower bounds on half the exact centre–centre distances, `k · k`.
    half_cc: Vec<f64>,
    /// `s(c)`: the smallest `half_cc` of each centre to the others.
    s: Vec<f64>,
}

impl Elkan {
    pub(super) fn new(n: usize, k: usize) -> Self {
        Self {
            k,
            upper: vec![f64::INFINITY; n],
            lower: vec![0.0; n * k],
            half_cc: vec![0.0; k * k],
            s: vec![f64::INFINITY; k],
        }
    }

    fn centre_distances(&mut self, centres: &Points, stats: &mut KMeansStats) {
        let k = self.k;
        self.s.iter_mut().for_each(|s| *s = f64::INFINITY);
        for a in 0..k {
            for b in a + 1..k {
                let h = distance(centres.row(a), centres.row(b)) * (1.0 - ETA) * 0.5;
                self.half_cc[a * k + b] = h;
                self.half_cc[b * k + a] = h;
                self.s[a] = self.s[a].min(h);
                self.s[b] = self.s[b].min(h);
            }
        }
        stats.other_computed += (k * (k - 1) / 2) as u64;
    }
}

impl Assigner for Elkan {
    fn assign(&mut self, step: Assignment<'_>, stats: &mut KMeansStats) -> usize {
        let Assignment {
            points,
            centres,
            assignment,
            first,
        } = step;
        let k = self.k;
        self.centre_distances(centres, stats);
        let mut changed = 0;
        let mut computed = 0u64;
        for (i, a) in assignment.iter_mut().enumerate() {
            let x = points.row(i);
            let lower = &mut self.lower[i * k..(i + 1) * k];
            let mut u = self.upper[i];
            let mut cur = *a as usize;
            // The computed distance to `cur`, once known this iteration.
            let mut cur_d: Option<f64> = None;
            if first {
                // No previous centre: start from centre 0, which must then be measured.
                let d = distance(x, centres.row(0));
                computed += 1;
                cur = 0;
                cur_d = Some(d);
                u = d * (1.0 + ETA);
                lower[0] = d * (1.0 - ETA);
            } else if self.s[cur] > u * SAFE {
                self.upper[i] = u;
                continue;
            }
            for c in 0..k {
                if c == cur {
                    continue;
                }
                let half = &self.half_cc[cur * k..(cur + 1) * k];
                if lower[c] > u * SAFE || half[c] > u * SAFE {
                    continue;
                }
                let dc_cur = match cur_d {
                    Some(d) => d,
                    None => {
                        let d = distance(x, centres.row(cur));
                        computed += 1;
                        u = d * (1.0 + ETA);
                        lower[cur] = d * (1.0 - ETA);
                        cur_d = Some(d);
                        if lower[c] > u * SAFE || half[c] > u * SAFE {
                            continue;
                        }
                        d
                    }
                };
                let d = distance(x, centres.row(c));
                computed += 1;
                lower[c] = d * (1.0 - ETA);
                if d < dc_cur || (d == dc_cur && c < cur) {
                    cur = c;
                    cur_d = Some(d);
                    u = d * (1.0 + ETA);
                }
            }
            self.upper[i] = u;
            if first || *a as usize != cur {
                changed += 1;
            }
            *a = cur as u32;
        }
        stats.point_centre_computed += computed;
        stats.point_centre_skipped += (points.len() * k) as u64 - computed;
        changed
    }

    fn centres_moved(&mut self, moves: Moves<'_>, stats: &mut KMeansStats) {
        let Moves {
            points,
            old,
            new,
            assignment,
            moved,
        } = moves;
        let k = self.k;
        // Upper bounds on the exact drift of each centre.
        let drift: Vec<f64> = (0..k)
            .map(|c| distance(old.row(c), new.row(c)) * (1.0 + ETA))
            .collect();
        stats.other_computed += k as u64;
        for (i, &a) in assignment.iter().enumerate() {
            self.upper[i] = (self.upper[i] + drift[a as usize]) * (1.0 + ETA);
            for (l, dr) in self.lower[i * k..(i + 1) * k].iter_mut().zip(&drift) {
                *l = ((*l - dr) * (1.0 - ETA)).max(0.0);
            }
        }
        // A re-seeded point's upper bound was about its former centre; measure the new one.
        for &i in moved {
            let d = distance(points.row(i), new.row(assignment[i] as usize));
            self.upper[i] = d * (1.0 + ETA);
            self.lower[i * k + assignment[i] as usize] = d * (1.0 - ETA);
        }
        stats.other_computed += moved.len() as u64;
    }
}
