//! The paper's task protocol (section IV-A): every square of the task grid, `trials` seeded
//! trials per square; start and goal at the square's centre, each with a random plane placement
//! and a random yaw.
//!
//! Each trial has its own seed, mixed from the base seed, the object's name, the square and the
//! trial number, so a task does not depend on how many trials or objects are run, nor on the
//! support set or k it is planned with: the comparison between support sets and k is paired.

use regrasp_query::cell::TaskGrid;
use regrasp_query::ids::PlacementId;
use regrasp_query::planner::TablePose;
use regrasp_query::rng::SplitMix64;

/// The default base seed of the trials.
pub const DEFAULT_SEED: u64 = 0x5EED_2017_0C40;

/// One task of the study.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trial {
    /// The grid square (i along x, j along y).
    pub square: (u32, u32),
    /// Trial number within the square.
    pub trial: u32,
    /// Where the part rests at the start.
    pub start: TablePose,
    /// Where it must rest at the end (same position as the start).
    pub goal: TablePose,
}

/// SplitMix64's finaliser: a well-mixed 64-bit function of `x`.
fn mix(x: u64) -> u64 {
    SplitMix64(x).next_u64()
}

/// FNV-1a of the object's name, so different objects get unrelated tasks.
fn name_hash(name: &str) -> u64 {
    name.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x100_0000_01b3)
    })
}

/// The seed of one trial.
pub fn trial_seed(seed: u64, object: &str, square: (u32, u32), trial: u32) -> u64 {
    let s = mix(seed ^ name_hash(object));
    let s = mix(s ^ ((square.0 as u64) << 32 | square.1 as u64));
    mix(s ^ trial as u64)
}

/// Where in its square a task stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Positions {
    /// At the square's centre (the study's default).
    Centres,
    /// At the square's corner nearest the grid's origin (the paper: "at the corner of each grid
    /// square").
    Corners,
}

impl Positions {
    /// The task position of square (i, j).
    pub fn of(self, grid: &TaskGrid, i: u32, j: u32) -> [f64; 2] {
        match self {
            Positions::Centres => grid.position(i, j),
            Positions::Corners => [
                grid.origin[0] + i as f64 * grid.square,
                grid.origin[1] + j as f64 * grid.square,
            ],
        }
    }
}

/// The tasks of one object: squares in (i, j) order (i outer), `trials` per square, drawn from
/// `planes` (the object's plane placements, which must not be empty: an object without one has no
/// task). Yaws are uniform in [-π, π); placements uniform over `planes`, start and goal drawn
/// independently. At the squares' centres.
pub fn paper_trials(
    grid: &TaskGrid,
    object: &str,
    planes: &[PlacementId],
    trials: u32,
    seed: u64,
) -> Vec<Trial> {
    trials_at(grid, object, planes, trials, seed, Positions::Centres)
}

/// [`paper_trials`] at the given positions: the same placements and yaws whatever the positions
/// (the seed of a trial does not depend on them).
pub fn trials_at(
    grid: &TaskGrid,
    object: &str,
    planes: &[PlacementId],
    trials: u32,
    seed: u64,
    at: Positions,
) -> Vec<Trial> {
    if planes.is_empty() {
        return Vec::new();
    }
    let mut out = Vec::with_capacity((grid.nx * grid.ny * trials) as usize);
    for i in 0..grid.nx {
        for j in 0..grid.ny {
            let [x, y] = at.of(grid, i, j);
            for t in 0..trials {
                let mut rng = SplitMix64(trial_seed(seed, object, (i, j), t));
                let mut pose = || TablePose {
                    placement: planes[rng.below(planes.len())],
                    x,
                    y,
                    yaw: (rng.next_f64() * 2.0 - 1.0) * std::f64::consts::PI,
                };
                let start = pose();
                let goal = pose();
                out.push(Trial {
                    square: (i, j),
                    trial: t,
                    start,
                    goal,
                });
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> TaskGrid {
        TaskGrid {
            origin: [0.2, -0.4],
            nx: 15,
            ny: 20,
            square: 0.04,
        }
    }

    #[test]
    fn one_task_position_per_square_at_its_centre_with_start_and_goal_together() {
        let planes = [PlacementId(0), PlacementId(3), PlacementId(7)];
        let tasks = paper_trials(&grid(), "el", &planes, 10, DEFAULT_SEED);
        assert_eq!(tasks.len(), 15 * 20 * 10);
        let mut per_square = std::collections::BTreeMap::new();
        for t in &tasks {
            let (i, j) = t.square;
            // The centre, recomputed from the grid's corner and square size.
            let (cx, cy) = (
                0.2 + 0.04 * (i as f64 + 0.5),
                -0.4 + 0.04 * (j as f64 + 0.5),
            );
            assert!(
                (t.start.x - cx).abs() < 1e-12 && (t.start.y - cy).abs() < 1e-12,
                "{t:?}"
            );
            assert_eq!((t.start.x, t.start.y), (t.goal.x, t.goal.y));
            assert!(planes.contains(&t.start.placement) && planes.contains(&t.goal.placement));
            for yaw in [t.start.yaw, t.goal.yaw] {
                assert!((-std::f64::consts::PI..std::f64::consts::PI).contains(&yaw));
            }
            per_square
                .entry(t.square)
                .or_insert_with(Vec::new)
                .push(t.trial);
        }
        assert_eq!(per_square.len(), 300);
        assert!(per_square
            .values()
            .all(|v| *v == (0..10).collect::<Vec<_>>()));
        // Every placement is drawn, and yaws cover the circle (not one fixed value).
        for p in planes {
            assert!(
                tasks.iter().filter(|t| t.start.placement == p).count() > 800,
                "{p:?}"
            );
        }
        let mean_abs: f64 =
            tasks.iter().map(|t| t.goal.yaw.abs()).sum::<f64>() / tasks.len() as f64;
        assert!(
            (mean_abs - std::f64::consts::FRAC_PI_2).abs() < 0.05,
            "{mean_abs}"
        );
    }

    #[test]
    fn tasks_are_seeded_reproducible_and_independent_of_the_trial_count() {
        let planes = [PlacementId(1), PlacementId(2)];
        let a = paper_trials(&grid(), "screw", &planes, 10, 7);
        assert_eq!(a, paper_trials(&grid(), "screw", &planes, 10, 7));
        // Fewer trials: the same first trials of every square.
        let b = paper_trials(&grid(), "screw", &planes, 3, 7);
        let firsts: Vec<Trial> = a.iter().filter(|t| t.trial < 3).copied().collect();
        assert_eq!(b, firsts);
        // Another seed or another object: other tasks.
        let c = paper_trials(&grid(), "screw", &planes, 10, 8);
        let d = paper_trials(&grid(), "el", &planes, 10, 7);
        for other in [c, d] {
            let same = a
                .iter()
                .zip(&other)
                .filter(|(x, y)| x.start.yaw == y.start.yaw)
                .count();
            assert!(same < 10, "{same} equal yaws");
        }
        assert!(paper_trials(&grid(), "x", &[], 10, 7).is_empty());
    }

    #[test]
    fn corner_tasks_are_the_centre_tasks_moved_by_half_a_square() {
        let planes = [PlacementId(0), PlacementId(4)];
        let centres = paper_trials(&grid(), "el", &planes, 3, 11);
        let corners = trials_at(&grid(), "el", &planes, 3, 11, Positions::Corners);
        assert_eq!(centres.len(), corners.len());
        for (a, b) in centres.iter().zip(&corners) {
            assert_eq!(
                (
                    a.square,
                    a.trial,
                    a.start.placement,
                    a.goal.placement,
                    a.start.yaw,
                    a.goal.yaw
                ),
                (
                    b.square,
                    b.trial,
                    b.start.placement,
                    b.goal.placement,
                    b.start.yaw,
                    b.goal.yaw
                )
            );
            assert!(
                (a.start.x - b.start.x - 0.02).abs() < 1e-12
                    && (a.start.y - b.start.y - 0.02).abs() < 1e-12,
                "{a:?} {b:?}"
            );
            let (i, j) = b.square;
            assert!(
                (b.goal.x - (0.2 + 0.04 * i as f64)).abs() < 1e-12
                    && (b.goal.y - (-0.4 + 0.04 * j as f64)).abs() < 1e-12
            );
        }
    }
}
