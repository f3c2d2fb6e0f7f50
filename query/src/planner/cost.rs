//! The motion cost that breaks ties between plans with the same number of regrasps.
//!
//! The cost of a plan is the sum, over its transfers (a pick and the following place with the
//! same grasp), of the joint-space distance between the lift configuration at the pick and the
//! lift configuration at the place: the arm carries the part from one to the other. It is the
//! Euclidean norm of the joint differences, in radians (the joints are treated alike; the
//! approach and retreat motions, short and fixed in length, are left out).

use crate::store::Motion;

/// Euclidean distance between two joint vectors, rad.
pub fn joint_distance(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
}

/// The cost of carrying the part from a pick (its motion `from`) to a place (`to`), rad.
pub fn transfer_cost(from: &Motion, to: &Motion) -> f64 {
    joint_distance(&from.lift, &to.lift)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::Branch;

    #[test]
    fn transfer_cost_is_the_lift_to_lift_distance() {
        let m = |lift: [f64; 6]| Motion {
            branch: Branch::from_index(0).unwrap(),
            approach: [9.0; 6],
            grasp: [-9.0; 6],
            lift,
        };
        let a = m([0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let b = m([3.0, 0.0, 4.0, 0.0, 0.0, 0.0]);
        assert_eq!(transfer_cost(&a, &b), 5.0);
        assert_eq!(transfer_cost(&b, &a), 5.0);
        assert_eq!(transfer_cost(&a, &a), 0.0);
    }
}
