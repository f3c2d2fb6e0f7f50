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
