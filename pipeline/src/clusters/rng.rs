//! The project's seeded generator, used for the k-means++ starts.

pub use regrasp_query::rng::SplitMix64;
