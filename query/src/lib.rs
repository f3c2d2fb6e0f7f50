//! Online regrasp planning for a robot cell: the cell model, IRB140 kinematics, collision
//! primitives, the regrasp graph reader and the planner.
//!
//! This crate is what cell software embeds; it stays light (no Arrow, Parquet or rayon).
#![deny(missing_docs)]

pub mod cell;
#[cfg(feature = "check")]
pub mod check;
pub mod collide;
pub mod export;
pub mod ffi;
pub mod ids;
pub mod kinematics;
pub mod math;
pub mod motion;
pub mod pick;
pub mod plan;
pub mod planner;
pub mod rng;
pub mod shapes;
pub mod store;
pub mod support;
pub mod task;
