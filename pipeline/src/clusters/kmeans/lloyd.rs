//! Lloyd's assignment step: every point against every centre.

use super::{distance, Assigner, Assignment, KMeansStats, Moves};

/// The reference assignment; keeps no state between iterations.
pub(super) struct Lloyd;

impl Assigner for Lloyd {
    fn assign(&mut self, step: Assignment<'_>, stats: &mut KMeansStats) -> usize {
        let mut changed = 0;
        for (i, a) in step.assignment.iter_mut().enumerate() {
            let x = step.points.row(i);
            let (mut best, mut best_d) = (0usize, distance(x, step.centres.row(0)));
            for c in 1..step.centres.len() {
                // Strictly smaller: on equal distances the lowest index stays.
                let d = distance(x, step.centres.row(c));
                if d < best_d {
                    best = c;
                    best_d = d;
                }
            }
            if step.first || *a as usize != best {
                changed += 1;
            }
            *a = best as u32;
        }
        stats.point_centre_computed += (step.points.len() * step.centres.len()) as u64;
        changed
    }

    fn centres_moved(&mut self, _moves: Moves<'_>, _stats: &mut KMeansStats) {}
}
