//! Shared test support: the fixture database and the brute-force search (the independent plan
//! checker is the library's, `regrasp_query::check`).

pub mod brute;
pub mod cli;
pub mod fixture;
