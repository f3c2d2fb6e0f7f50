//! Seeded random tasks of the paper's kind: a random square of the task grid; start and goal at
//! its centre, each with a random stable plane placement and a random yaw.

use super::request::TablePose;
use crate::cell::TaskGrid;
use crate::ids::PlacementId;
use crate::rng::SplitMix64;
use crate::store::ObjectData;
use crate::support::Support;

/// One random task: start and goal on the same grid square centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Task {
    /// The grid square (i along x, j along y).
    pub square: (u32, u32),
    /// Start pose.
    pub start: TablePose,
    /// Goal pose.
    pub goal: TablePose,
}

/// `n` seeded random tasks for an object; empty when it has no plane placement.
pub fn random_tasks(grid: &TaskGrid, object: &ObjectData, n: usize, seed: u64) -> Vec<Task> {
    let planes: Vec<PlacementId> = (0..object.placements.len() as u32)
        .filter(|&i| object.placements[i as usize].support == Support::Plane)
        .map(PlacementId)
        .collect();
    if planes.is_empty() {
        return Vec::new();
    }
    let mut rng = SplitMix64(seed);
    (0..n)
        .map(|_| {
            let (i, j) = (
                rng.below(grid.nx as usize) as u32,
                rng.below(grid.ny as usize) as u32,
            );
            let [x, y] = grid.position(i, j);
            let pose = |rng: &mut SplitMix64| TablePose {
                placement: planes[rng.below(planes.len())],
                x,
                y,
                yaw: (rng.next_f64() * 2.0 - 1.0) * std::f64::consts::PI,
            };
            let start = pose(&mut rng);
            let goal = pose(&mut rng);
            Task {
                square: (i, j),
                start,
                goal,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generator_is_uniform_enough_and_in_range() {
        let mut r = SplitMix64(7);
        let mut counts = [0u32; 5];
        for _ in 0..50_000 {
            let v = r.below(5);
            counts[v] += 1;
            let u = r.next_f64();
            assert!((0.0..1.0).contains(&u));
        }
        for c in counts {
            assert!((9_000..11_000).contains(&c), "{counts:?}");
        }
        assert_eq!(SplitMix64(1).next_u64(), SplitMix64(1).next_u64());
    }
}
