//! How far any point of the moving robot can travel on a straight joint-space segment, and so how
//! finely a segment must be sampled for no point to move more than the resolution between two
//! checked configurations.
//!
//! A point `p` distal to joint `i` moves, for a joint velocity `q̇`, at `|Σ q̇_i ω_i × (p - o_i)|
//! <= Σ |q̇_i| dist(p, axis_i)`. So over a segment `Δq` every point travels at most
//! `Σ |Δq_i| R_i`, where `R_i` bounds the distance from axis `i` of every point that joint `i`
//! moves, in every configuration. From the OPW chain (shoulder offset `|a1| + |b|`, upper arm
//! `c2`, forearm `hypot(a2, c3)`, wrist to flange `c4`), the tool reach `L` (the farthest corner
//! of the gripper's boxes fully open, or of a carried part's box, from the flange) and the
//! thickest link `r` (radius plus extension):
//!
//! | joint | `R_i` |
//! |---|---|
//! | 1 | `|a1| + |b| + c2 + hypot(a2, c3) + c4 + L + r` |
//! | 2 | `c2 + hypot(a2, c3) + c4 + L + r` |
//! | 3 | `hypot(a2, c3) + c4 + L + r` |
//! | 4, 5 | `c4 + L + r` |
//! | 6 | `L + r` |
//!
//! For the IRB140 with the 2F-85 and no part, `R` is about (1.02, 0.95, 0.59, 0.26, 0.26, 0.20) m:
//! a 5 mm resolution samples J1 every 0.28° and J6 every 1.4°.

use crate::cell::Cell;
use crate::math::Pose;
use crate::shapes::Obb;

/// The per-joint radii `R_i` of the module documentation, m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SweepBound {
    /// `R_i`, m.
    pub radius: [f64; 6],
}

impl SweepBound {
    /// The bound of a cell's robot and gripper, carrying `held` (the part's box in the TCP
    /// frame) or nothing.
    pub fn new(cell: &Cell, held: Option<&Obb>) -> SweepBound {
        let p = &cell.robot.opw;
        let g = &cell.gripper;
        let flange_t_tcp = g.flange_t_tcp();
        let mut reach: f64 = 0.0;
        let mut corners = |b: &Obb, frame: &Pose| {
            for c in b.corners() {
                reach = reach.max((frame * c).coords.norm());
            }
        };
        for b in g.boxes(g.stroke_max) {
            corners(&b, &flange_t_tcp);
        }
        if let Some(h) = held {
            corners(h, &flange_t_tcp);
        }
        let r = cell
            .robot
            .links
            .iter()
            .map(|l| l.radius + l.extend.max(0.0))
            .fold(0.0, f64::max);
        let forearm = p.a2.hypot(p.c3);
        let wrist = p.c4.abs() + reach + r;
        SweepBound {
            radius: [
                p.a1.abs() + p.b.abs() + p.c2.abs() + forearm + wrist,
                p.c2.abs() + forearm + wrist,
                forearm + wrist,
                wrist,
                wrist,
                reach + r,
            ],
        }
    }

    /// The most any point moves on the straight segment from `a` to `b`, m (an upper bound).
    pub fn sweep(&self, a: &[f64; 6], b: &[f64; 6]) -> f64 {
        (0..6).map(|i| (b[i] - a[i]).abs() * self.radius[i]).sum()
    }

    /// The number of equal steps of `a`–`b` after which no point has moved more than
    /// `resolution` (m) between two samples; at least 1.
    pub fn steps(&self, a: &[f64; 6], b: &[f64; 6], resolution: f64) -> usize {
        ((self.sweep(a, b) / resolution).ceil() as usize).max(1)
    }
}

/// The point of `a`–`b` at `s` in [0, 1].
pub fn lerp(a: &[f64; 6], b: &[f64; 6], s: f64) -> [f64; 6] {
    std::array::from_fn(|i| a[i] + (b[i] - a[i]) * s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::Arm;
    use crate::math::Point3;
    use crate::pick::test_support::cell;
    use crate::rng::SplitMix64;

    /// The bound holds: on random segments, no chain point or gripper corner moves farther
    /// between two samples than the bound says (measured by FK at 64 sub-steps per step).
    #[test]
    fn no_point_moves_farther_than_the_bound() {
        let cell = cell();
        let arm = Arm::from_model(&cell.robot).unwrap();
        let b = SweepBound::new(&cell, None);
        let g = &cell.gripper;
        let corners: Vec<Point3> = g
            .boxes(g.stroke_max)
            .iter()
            .flat_map(|x| x.corners())
            .collect();
        let points = |q: &[f64; 6]| -> Vec<Point3> {
            let tcp = arm.fk(q) * g.flange_t_tcp();
            let c = arm.chain_points(q);
            let mut v = vec![c.shoulder, c.elbow, c.wrist, c.flange];
            v.extend(corners.iter().map(|p| tcp * p));
            v
        };
        let lim = arm.limits().clone();
        let mut rng = SplitMix64::new(5);
        let mut worst: f64 = 0.0;
        for _ in 0..200 {
            let a: [f64; 6] =
                std::array::from_fn(|i| lim.min[i] + rng.next_f64() * (lim.max[i] - lim.min[i]));
            let d: [f64; 6] = std::array::from_fn(|_| (rng.next_f64() - 0.5) * 0.4);
            let e: [f64; 6] = std::array::from_fn(|i| a[i] + d[i]);
            let bound = b.sweep(&a, &e);
            // The path length of every point, by fine sampling, is at most the bound.
            let n = 256;
            let mut prev = points(&a);
            let mut length = vec![0.0; prev.len()];
            for j in 1..=n {
                let now = points(&lerp(&a, &e, j as f64 / n as f64));
                for (k, (p, q)) in prev.iter().zip(&now).enumerate() {
                    length[k] += (q - p).norm();
                }
                prev = now;
            }
            for l in length {
                assert!(l <= bound * (1.0 + 1e-9), "moved {l} > bound {bound}");
                worst = worst.max(l / bound);
            }
        }
        // The bound is not vacuous: some point uses a good share of it.
        assert!(worst > 0.3, "worst ratio {worst}");
        assert_eq!(b.steps(&[0.0; 6], &[0.0; 6], 0.005), 1);
        let s = b.steps(&[0.0; 6], &[0.1, 0.0, 0.0, 0.0, 0.0, 0.0], 0.005);
        assert_eq!(s, (0.1 * b.radius[0] / 0.005).ceil() as usize);
    }
}
