//! What the benches share: settings from the environment and quantiles of sorted timings.

#![allow(dead_code)]

/// The environment variable `name` parsed, or `default` when it is unset or not a `T`.
pub fn env_or<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// The `f` quantile (0 to 1, nearest rank) of `sorted`; NaN when it is empty.
pub fn quantile(sorted: &[f64], f: f64) -> f64 {
    sorted
        .get(((sorted.len() as f64 - 1.0) * f).round() as usize)
        .copied()
        .unwrap_or(f64::NAN)
}
