//! Shared test support: the fixture database and the independent plan checker.

pub mod brute;
pub mod checker;
pub mod cli;
pub mod fixture;
