//! The supports of the paper, and sets of them.

use serde::{Deserialize, Serialize};

/// Where the part can rest between two grasps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Support {
    /// The table itself, at the station's regrasp spot.
    Plane,
    /// A vertical pin at the station; the part rests on the table and leans on it.
    Pin,
    /// The gripper fixed at the station; each of its grasps is a placement.
    Gripper,
}

impl Support {
    /// All supports, in a fixed order.
    pub const ALL: [Support; 3] = [Support::Plane, Support::Pin, Support::Gripper];

    /// The lowercase name used in files, SQL and JSON.
    pub fn name(self) -> &'static str {
        match self {
            Support::Plane => "plane",
            Support::Pin => "pin",
            Support::Gripper => "gripper",
        }
    }

    /// The support's bit in a set's mask: plane 1, pin 2, gripper 4 (see [`SupportSet::bits`]).
    pub fn bit(self) -> u8 {
        1 << self as u8
    }

    /// Parses a name; `None` for anything else.
    pub fn from_name(s: &str) -> Option<Support> {
        Support::ALL.into_iter().find(|x| x.name() == s)
    }
}

impl std::fmt::Display for Support {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A set of supports in play for a regrasp graph. The table (plane) is always in play: tasks start
/// and end on it; the set says which supports the station offers for intermediate placements.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SupportSet(u8);

impl SupportSet {
    /// The four sets the paper compares: {plane}, {plane, pin}, {plane, gripper}, all three.
    pub const PAPER: [SupportSet; 4] = [SupportSet(1), SupportSet(3), SupportSet(5), SupportSet(7)];

    /// The set of the given supports.
    pub fn of(supports: &[Support]) -> SupportSet {
        SupportSet(supports.iter().fold(0, |m, s| m | s.bit()))
    }

    /// The set as a bit mask: plane 1, pin 2, gripper 4 (the database's `support_sets.mask`).
    pub fn bits(self) -> u8 {
        self.0
    }

    /// Whether `s` is in the set.
    pub fn contains(self, s: Support) -> bool {
        self.0 & s.bit() != 0
    }

    /// The name: supports joined by '+', in the fixed order ("plane+gripper").
    pub fn name(self) -> String {
        Support::ALL
            .iter()
            .filter(|s| self.contains(**s))
            .map(|s| s.name())
            .collect::<Vec<_>>()
            .join("+")
    }

    /// Parses "plane+pin" or "plane,pin"; `None` when empty or a name is unknown.
    pub fn from_name(s: &str) -> Option<SupportSet> {
        let mut v = Vec::new();
        for part in s.split(['+', ',']) {
            v.push(Support::from_name(part.trim())?);
        }
        if v.is_empty() {
            None
        } else {
            Some(SupportSet::of(&v))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for set in SupportSet::PAPER {
            assert_eq!(SupportSet::from_name(&set.name()), Some(set));
            assert!(set.contains(Support::Plane));
        }
        assert_eq!(SupportSet::PAPER[2].name(), "plane+gripper");
        assert_eq!(
            SupportSet::from_name("plane,pin"),
            Some(SupportSet::PAPER[1])
        );
        assert_eq!(SupportSet::from_name("plane+box"), None);
        assert!(!SupportSet::PAPER[1].contains(Support::Gripper));
    }
}
