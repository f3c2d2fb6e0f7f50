//! IK results: branch tags, the fixed-capacity solution set and the failure reasons.

/// Which way the shoulder (J1) faces the wrist centre.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Shoulder {
    /// The wrist centre lies on the +x side of the turned J1 frame (the arm reaches forward).
    Front,
    /// J1 turned half a revolution further: the arm reaches over its back.
    Back,
}

/// Which way the elbow bends.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Elbow {
    /// `sin(θ3 + ψ3) >= 0`; for a forward reach this is the usual elbow-up posture
    /// (IRB140: q3 between -90° and +90°).
    Up,
    /// `sin(θ3 + ψ3) < 0`.
    Down,
}

/// Which of the two wrist solutions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Wrist {
    /// OPW `θ5 >= 0`.
    NoFlip,
    /// OPW `θ5 < 0` (J4 and J6 half a turn from the `NoFlip` solution).
    Flip,
}

/// One of the eight OPW solution branches.
///
/// Along a short motion (approach, grasp, lift) a caller can demand the same branch at every pose
/// so that the arm does not jump between postures.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Branch {
    /// Shoulder side.
    pub shoulder: Shoulder,
    /// Elbow bend.
    pub elbow: Elbow,
    /// Wrist flip.
    pub wrist: Wrist,
}

impl Branch {
    /// The branch's index 0..8: bit 2 = back shoulder, bit 1 = elbow down, bit 0 = wrist flip.
    pub fn index(self) -> u8 {
        (((self.shoulder == Shoulder::Back) as u8) << 2)
            | (((self.elbow == Elbow::Down) as u8) << 1)
            | ((self.wrist == Wrist::Flip) as u8)
    }

    /// The branch of an index 0..8 (`None` above 7).
    pub fn from_index(i: u8) -> Option<Branch> {
        if i >= 8 {
            return None;
        }
        Some(Branch {
            shoulder: if i & 4 == 0 {
                Shoulder::Front
            } else {
                Shoulder::Back
            },
            elbow: if i & 2 == 0 { Elbow::Up } else { Elbow::Down },
            wrist: if i & 1 == 0 {
                Wrist::NoFlip
            } else {
                Wrist::Flip
            },
        })
    }
}

/// One IK solution: robot joint values within the limits, and its OPW branch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkSolution {
    /// Joint values, rad.
    pub joints: [f64; 6],
    /// The OPW branch it came from (its ±2π copies share the branch).
    pub branch: Branch,
}

/// Why an IK query has no solution.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum IkFailure {
    /// The target pose has a NaN or infinite component.
    #[error("target pose is not finite")]
    NonFinitePose,
    /// No branch reaches the wrist centre the pose needs.
    #[error("out of reach: wrist centre ({}, {}, {}) m", .wrist_centre[0], .wrist_centre[1], .wrist_centre[2])]
    OutOfReach {
        /// The wrist centre the pose needs, base frame, m.
        wrist_centre: [f64; 3],
    },
    /// The arm reaches the pose, but every analytic solution violates a joint limit.
    #[error("all {analytic} analytic solutions violate the joint limits")]
    JointLimits {
        /// How many analytic solutions (branches) were rejected.
        analytic: usize,
    },
}

/// The most solutions an `IkSolutions` holds.
///
/// Eight branches, times the ±2π copies of joints whose range exceeds a turn: for the IRB140
/// (J4 ±200°, J6 ±400°) at most 8 × 2 × 3 = 48, and 72 when J1 sits exactly at ±180°.
pub const MAX_SOLUTIONS: usize = 96;

/// All IK solutions of one pose that lie within the joint limits, in a fixed-capacity buffer
/// (no heap allocation).
///
/// Order: by branch index, then by joint values of the copies (deterministic). If the limits
/// allow more than `MAX_SOLUTIONS` copies, the excess is counted in `dropped` and not stored.
#[derive(Clone, Debug)]
pub struct IkSolutions {
    len: usize,
    dropped: usize,
    analytic: usize,
    failure: Option<IkFailure>,
    items: [IkSolution; MAX_SOLUTIONS],
}

impl Default for IkSolutions {
    fn default() -> Self {
        let blank = IkSolution {
            joints: [0.0; 6],
            branch: Branch::from_index(0).unwrap(),
        };
        IkSolutions {
            len: 0,
            dropped: 0,
            analytic: 0,
            failure: None,
            items: [blank; MAX_SOLUTIONS],
        }
    }
}

impl IkSolutions {
    /// Empties the set before a new query.
    pub(super) fn clear(&mut self) {
        self.len = 0;
        self.dropped = 0;
        self.analytic = 0;
        self.failure = None;
    }

    pub(super) fn push(&mut self, s: IkSolution) {
        if self.len < MAX_SOLUTIONS {
            self.items[self.len] = s;
            self.len += 1;
        } else {
            self.dropped += 1;
        }
    }

    pub(super) fn count_analytic(&mut self) {
        self.analytic += 1;
    }

    pub(super) fn set_failure(&mut self, f: IkFailure) {
        self.failure = Some(f);
    }

    /// Finishes a query: an empty set whose arm reached the wrist centre failed on limits.
    pub(super) fn finish(&mut self, wrist_centre: [f64; 3]) {
        if self.len == 0 && self.failure.is_none() {
            self.failure = Some(if self.analytic == 0 {
                IkFailure::OutOfReach { wrist_centre }
            } else {
                IkFailure::JointLimits {
                    analytic: self.analytic,
                }
            });
        }
    }

    /// The solutions.
    pub fn as_slice(&self) -> &[IkSolution] {
        &self.items[..self.len]
    }

    /// Iterates over the solutions.
    pub fn iter(&self) -> std::slice::Iter<'_, IkSolution> {
        self.as_slice().iter()
    }

    /// The number of solutions.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there is no solution.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Solutions the limits allowed but the buffer could not hold (0 for the IRB140).
    pub fn dropped(&self) -> usize {
        self.dropped
    }

    /// Why the set is empty; `None` when it is not.
    pub fn failure(&self) -> Option<IkFailure> {
        self.failure
    }

    /// The solutions of one branch.
    pub fn in_branch(&self, branch: Branch) -> impl Iterator<Item = &IkSolution> + '_ {
        self.iter().filter(move |s| s.branch == branch)
    }

    /// The solution nearest `reference` (see `closest_to`).
    pub fn closest_to(&self, reference: &[f64; 6]) -> Option<&IkSolution> {
        closest_to(self.iter(), reference)
    }
}

impl<'a> IntoIterator for &'a IkSolutions {
    type Item = &'a IkSolution;
    type IntoIter = std::slice::Iter<'a, IkSolution>;
    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

/// The solution nearest `reference` in joint space (sum of squared joint differences, rad²);
/// the first one on a tie, `None` when there is none.
///
/// Takes any iterator of solutions, so a caller can pass `set.in_branch(b)`.
pub fn closest_to<'a>(
    solutions: impl IntoIterator<Item = &'a IkSolution>,
    reference: &[f64; 6],
) -> Option<&'a IkSolution> {
    let mut best: Option<(&IkSolution, f64)> = None;
    for s in solutions {
        let d: f64 = (0..6).map(|i| (s.joints[i] - reference[i]).powi(2)).sum();
        if best.is_none_or(|(_, bd)| d < bd) {
            best = Some((s, d));
        }
    }
    best.map(|(s, _)| s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn branch_indices_round_trip() {
        for i in 0..8 {
            assert_eq!(Branch::from_index(i).unwrap().index(), i);
        }
        assert!(Branch::from_index(8).is_none());
    }

    #[test]
    fn closest_takes_the_nearest_and_the_first_on_ties() {
        let b = Branch::from_index(3).unwrap();
        let sols = [
            IkSolution {
                joints: [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                branch: b,
            },
            IkSolution {
                joints: [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                branch: b,
            },
            IkSolution {
                joints: [0.0, 0.0, 0.0, 0.0, 0.0, 0.5],
                branch: b,
            },
        ];
        let r = closest_to(&sols, &[0.0; 6]).unwrap();
        assert_eq!(r.joints[5], 0.5);
        let r = closest_to(&sols[..2], &[0.0; 6]).unwrap();
        assert_eq!(r.joints[0], 1.0);
        assert!(closest_to(&[], &[0.0; 6]).is_none());
    }

    #[test]
    fn a_full_buffer_counts_what_it_drops() {
        let mut set = IkSolutions::default();
        let s = IkSolution {
            joints: [0.0; 6],
            branch: Branch::from_index(0).unwrap(),
        };
        for _ in 0..MAX_SOLUTIONS + 3 {
            set.push(s);
        }
        assert_eq!(set.len(), MAX_SOLUTIONS);
        assert_eq!(set.dropped(), 3);
        set.clear();
        assert!(set.is_empty());
        set.finish([1.0, 2.0, 3.0]);
        assert_eq!(
            set.failure(),
            Some(IkFailure::OutOfReach {
                wrist_centre: [1.0, 2.0, 3.0]
            })
        );
    }
}
