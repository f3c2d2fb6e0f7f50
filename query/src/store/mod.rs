//! The regrasp graph database (`regrasp.sqlite`): its schema, and the read-only reader the
//! planner uses.

pub mod schema;
