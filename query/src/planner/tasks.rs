//! Seeded random tasks of the paper's kind: a random square of the task grid; start and goal at
//! its centre, each with a random stable plane placement and a random yaw.

use super::request::TablePose;
use crate::cell::TaskGrid;
use crate::ids::PlacementId;
use crate::store::ObjectData;
use crate::support::Support;

/// SplitMix64: a small, fast, seeded generator (the same seed gives the same tasks anywhere).
#[derive(Clone, Debug)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in 0..n (n > 0), by rejection-free multiply-shift (bias below 2^-32 for small n).
    pub fn below(&mut self, n: u32) -> u32 {
        (((self.next_u64() >> 32) * n as u64) >> 32) as u32
    }
}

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
            let (i, j) = (rng.below(grid.nx), rng.below(grid.ny));
            let [x, y] = grid.position(i, j);
            let pose = |rng: &mut SplitMix64| TablePose {
                placement: planes[rng.below(planes.len() as u32) as usize],
                x,
                y,
                yaw: (rng.unit() * 2.0 - 1.0) * std::f64::consts::PI,
            };
            let start = pose(&mut rng);
            let goal = pose(&mut rng);
            Task { square: (i, j), start, goal }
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
            counts[v as usize] += 1;
            let u = r.unit();
            assert!((0.0..1.0).contains(&u));
        }
        for c in counts {
            assert!((9_000..11_000).contains(&c), "{counts:?}");
        }
        assert_eq!(SplitMix64(1).next_u64(), SplitMix64(1).next_u64());
    }
}
