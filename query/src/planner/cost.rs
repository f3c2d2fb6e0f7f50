//! The motion cost that breaks ties between plans with the same number of regrasps: the number
//! of IK branch changes between consecutive arm configurations.
//!
//! Along a plan the arm goes, at each step, approach → grasp → lift on one branch (the pick
//! check and `reach` guarantee that). Between steps it moves freely, and a change of branch
//! there (shoulder, elbow or wrist flipping) is a large reconfiguration. Two kinds of moves are
//! counted: a transfer (a pick's configurations to the following place's, same grasp) and a
//! transit at a station node (a place's configurations to the next pick's, another grasp).
//! An unchecked start or goal grasp has no known branch and counts as no change (optimistic).
//!
//! The count is an integer and decomposes over (node, grasp) choices, so the search minimises
//! it exactly in time linear in the graph's reach entries (a joint-space distance would make
//! it quadratic in the nodes of a layer). The plan also reports its joint travel (`joint_travel`),
//! as information.

use crate::kinematics::Branch;

/// 1 when the two branches differ, 0 when equal or when either is unknown.
pub fn branch_change(a: Option<Branch>, b: Option<Branch>) -> u32 {
    match (a, b) {
        (Some(a), Some(b)) if a != b => 1,
        _ => 0,
    }
}

/// Euclidean distance between two joint vectors, rad.
pub fn joint_distance(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn changes_count_only_known_different_branches() {
        let b = |i| Some(Branch::from_index(i).unwrap());
        assert_eq!(branch_change(b(0), b(0)), 0);
        assert_eq!(branch_change(b(0), b(4)), 1);
        assert_eq!(branch_change(None, b(4)), 0);
        assert_eq!(branch_change(b(1), None), 0);
        assert_eq!(
            joint_distance(&[0.0; 6], &[3.0, 0.0, 4.0, 0.0, 0.0, 0.0]),
            5.0
        );
    }
}
