//! Typed ids, so that a grasp id can never be passed where a placement id belongs.

use serde::{Deserialize, Serialize};

macro_rules! id_type {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
        #[serde(transparent)]
        pub struct $name(pub u32);

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                write!(f, "{}", self.0)
            }
        }
    };
}

id_type!(
    /// A grasp of an object (row of `grasps.parquet`), dense from 0 per object.
    GraspId
);
id_type!(
    /// A placement of an object on a support (row of `placements.parquet`), dense from 0 per object.
    PlacementId
);

/// The grasps a graph is built on and a query plans with: every grasp, or the k-means grasp set
/// of k clusters (its representatives and coverage representatives).
///
/// Stored as one integer k wherever a file or a table holds it (the database's `k` columns, the
/// plan and task JSON, the CLI's `--k`), with k = 0 for every grasp: [`GraspSet::from_k`] and
/// [`GraspSet::k`] convert at that edge, so no reader interprets 0 on its own.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum GraspSet {
    /// Every grasp of the object ("before clustering"; stored as k = 0).
    All,
    /// The grasp set of k >= 1 clusters.
    Clustered(u32),
}

impl GraspSet {
    /// The set a stored k names: 0 is every grasp.
    pub const fn from_k(k: u32) -> GraspSet {
        if k == 0 {
            GraspSet::All
        } else {
            GraspSet::Clustered(k)
        }
    }

    /// The stored k: 0 for every grasp.
    pub const fn k(self) -> u32 {
        match self {
            GraspSet::All => 0,
            GraspSet::Clustered(k) => k,
        }
    }

    /// Whether this is every grasp.
    pub const fn is_all(self) -> bool {
        matches!(self, GraspSet::All)
    }
}

impl From<u32> for GraspSet {
    fn from(k: u32) -> GraspSet {
        GraspSet::from_k(k)
    }
}

/// "all" for every grasp, else k.
impl std::fmt::Display for GraspSet {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            GraspSet::All => f.write_str("all"),
            GraspSet::Clustered(k) => write!(f, "{k}"),
        }
    }
}

/// Reads "all" or a k (0 meaning every grasp, as stored).
impl std::str::FromStr for GraspSet {
    type Err = String;

    fn from_str(s: &str) -> Result<GraspSet, String> {
        match s.trim() {
            "all" => Ok(GraspSet::All),
            t => t.parse::<u32>().map(GraspSet::from_k).map_err(|_| {
                format!("`{s}`: the grasp set is `all` (or 0) for every grasp, else a k >= 1")
            }),
        }
    }
}

/// A station node of an object's regrasp graph (the database's `station_nodes.node_id`): one
/// (placement, station sample) of a support, dense from 0 per object.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(transparent)]
pub struct NodeId(pub u32);

impl std::fmt::Display for NodeId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grasp_set_round_trips_through_its_stored_k_and_its_text() {
        for k in [0, 1, 24, 48] {
            assert_eq!(GraspSet::from_k(k).k(), k);
        }
        assert_eq!(GraspSet::from_k(0), GraspSet::All);
        assert_eq!(GraspSet::from_k(24), GraspSet::Clustered(24));
        assert_eq!("all".parse::<GraspSet>(), Ok(GraspSet::All));
        assert_eq!("0".parse::<GraspSet>(), Ok(GraspSet::All));
        assert_eq!("24".parse::<GraspSet>(), Ok(GraspSet::Clustered(24)));
        assert!("-1".parse::<GraspSet>().is_err());
        assert_eq!(GraspSet::All.to_string(), "all");
        assert_eq!(GraspSet::Clustered(8).to_string(), "8");
    }
}
