//! The regrasp graph database (`regrasp.sqlite`): its schema, and the read-only reader the
//! planner uses; and the catalogue database that indexes one such database per part
//! ([`catalogue`]).

pub mod catalogue;
mod error;
mod graph;
mod load;
pub mod lower;
mod reach;
mod reader;
pub mod schema;
pub mod sql;

pub use catalogue::{resolve, Catalogue};
pub use error::{PartFailure, StoreError};
pub use graph::{Graph, GraspData, Motion, ObjectData, PlacementData, StationNode, StationOption};
pub use reader::{GraphDb, Loaded};
