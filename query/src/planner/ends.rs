//! The task's start and goal: their candidate grasps and the lazily filled feasibility of each.
//!
//! An end rests in a plane placement (its candidates: the placement's usable grasps in the k set)
//! or, for a free goal, is a pose off the table (its candidates: every grasp of the k set; the
//! pick check there decides).

use super::checker::CheckedPick;
use crate::ids::{GraspId, PlacementId};
use crate::math::Pose;
use crate::store::Motion;

/// What is known about one candidate grasp at a task pose.
#[derive(Clone, Debug, PartialEq)]
pub enum Status {
    /// Not checked yet: the search assumes it feasible, at no motion cost.
    Unchecked,
    /// Checked and feasible.
    Feasible(CheckedPick),
    /// Checked and infeasible, with the checker's reason.
    Infeasible(String),
}

/// The start or the goal of a task.
#[derive(Clone, Debug)]
pub struct End {
    /// The plane placement; `None` for a free goal pose.
    pub placement: Option<PlacementId>,
    /// The part in the world.
    pub world_t_object: Pose,
    /// Usable grasps of the placement in the k set, ascending.
    pub candidates: Vec<GraspId>,
    /// The status of each candidate (same order).
    pub status: Vec<Status>,
    /// Whether the end is settled: the planner answers as if every candidate had been checked
    /// (which it once did at once), checking a candidate only when a found path uses it
    /// (`planner::settle`).
    pub settled: bool,
}

impl End {
    /// An end with every candidate unchecked.
    pub fn new(
        placement: Option<PlacementId>,
        world_t_object: Pose,
        candidates: Vec<GraspId>,
    ) -> End {
        let status = vec![Status::Unchecked; candidates.len()];
        End {
            placement,
            world_t_object,
            candidates,
            status,
            settled: false,
        }
    }

    /// The end in words: "plane placement 3" or "the free goal pose".
    pub fn describe(&self) -> String {
        match self.placement {
            Some(p) => format!("plane placement {p}"),
            None => "the free goal pose".to_string(),
        }
    }

    /// The index of a grasp among the candidates.
    pub fn slot(&self, g: GraspId) -> Option<usize> {
        self.candidates.binary_search(&g).ok()
    }

    /// Whether the candidate may still be used (unchecked or feasible).
    pub fn alive(&self, slot: usize) -> bool {
        !matches!(self.status[slot], Status::Infeasible(_))
    }

    /// The joints of a checked feasible candidate.
    pub fn motion(&self, slot: usize) -> Option<&Motion> {
        match &self.status[slot] {
            Status::Feasible(s) => Some(&s.motion),
            _ => None,
        }
    }

    /// The most frequent infeasibility reason and its count (ties: the first in sorted order).
    pub fn commonest_reason(&self) -> Option<(String, usize)> {
        let mut counts = std::collections::BTreeMap::<&str, usize>::new();
        for s in &self.status {
            if let Status::Infeasible(r) = s {
                *counts.entry(r.as_str()).or_insert(0) += 1;
            }
        }
        let mut best: Option<(&str, usize)> = None;
        for (r, n) in counts {
            if best.is_none_or(|(_, m)| n > m) {
                best = Some((r, n));
            }
        }
        best.map(|(r, n)| (r.to_string(), n))
    }
}
