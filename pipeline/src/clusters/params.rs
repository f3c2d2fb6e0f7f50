//! The parameters of the clusters stage, declared once (`declare_params!`: name, default, unit,
//! range, doc): the struct, its defaults, the CLI help, the recorded inputs and the setter by
//! name. The clusters binary's own flags (`--position-weight`, `--seed`, `--lloyd`,
//! `--coverage-min`) set the same declared parameters.

use super::kmeans::Algorithm;
use super::ClusterError;

/// The k values clustered by default; 24 is the paper's starting value.
pub const DEFAULT_KS: [usize; 9] = [1, 2, 4, 8, 12, 16, 24, 32, 48];

crate::declare_params! { ClusterParams, CLUSTER_PARAMS, ClusterError::UnknownParam,
    position_weight = 0.3, "1", [0.0, 0.5], false,
        "The paper's s: weight of squared position differences; orientation gets 1 - s, and 1 - s > s, so 0 < s < 0.5.";
    max_iterations = 300.0, "1", [1.0, 1.0e9], true,
        "At most this many k-means assignment steps per k (most runs converge long before).";
    seed = 20170904.0, "1", [0.0, 9.0e15], true,
        "Seed of the k-means++ initialisation; the run for a given k uses seed ^ k mixed.";
    lloyd = 0.0, "1", [0.0, 1.0], true,
        "k-means assignment step: 0 Elkan's (accelerated), 1 plain Lloyd iterations (the reference); same result.";
    coverage_min = 3.0, "1", [0.0, 1.0e6], true,
        "Each plane placement keeps at least min(coverage_min, its usable count) usable grasps in the grasp set of every k, by coverage representatives added after k-means; 0: off.";
    coverage_sectors = 4.0, "1", [0.0, 64.0], true,
        "With coverage on, each plane placement also keeps one usable grasp of every approach sector that has one: the top grasps (approach within 20 deg of straight down) and the others by approach azimuth in this many equal sectors; 0: no sectors.";
}

impl ClusterParams {
    /// The k-means assignment step.
    pub fn algorithm(&self) -> Algorithm {
        if self.lloyd == 1.0 {
            Algorithm::Lloyd
        } else {
            Algorithm::Elkan
        }
    }

    /// These parameters with the given assignment step.
    pub fn with_algorithm(self, algorithm: Algorithm) -> ClusterParams {
        ClusterParams {
            lloyd: f64::from(u8::from(algorithm == Algorithm::Lloyd)),
            ..self
        }
    }

    /// The cap on assignment steps per k.
    pub fn max_iterations(&self) -> usize {
        self.max_iterations as usize
    }

    /// The usable grasps each plane placement keeps per k (capped by its usable count), by
    /// coverage representatives ([`super::cover_placements`]); 0 turns coverage off.
    pub fn coverage_min(&self) -> usize {
        self.coverage_min as usize
    }

    /// The approach azimuth sectors of the coverage ([`super::approach_sectors`]); 0: none.
    pub fn coverage_sectors(&self) -> usize {
        self.coverage_sectors as usize
    }

    /// Checks the ranges, naming the bad value: s strictly inside (0, 0.5), at least one
    /// iteration, then every value against its declaration.
    pub fn validate(&self) -> Result<(), ClusterError> {
        let s = self.position_weight;
        if !(s > 0.0 && s < 0.5) {
            return Err(ClusterError::PositionWeight { value: s });
        }
        if self.max_iterations == 0.0 {
            return Err(ClusterError::MaxIterations);
        }
        if let Some((name, value, reason)) =
            crate::params::first_broken(CLUSTER_PARAMS, &self.describe())
        {
            return Err(ClusterError::BadParam {
                name,
                value,
                reason,
            });
        }
        Ok(())
    }

    /// The seed of the run for `k`: distinct per k, so that the k runs are independent.
    pub fn seed_for(&self, k: usize) -> u64 {
        crate::clusters::rng::SplitMix64::new(
            (self.seed as u64) ^ (k as u64).wrapping_mul(0xD1B5_4A32_D192_ED03),
        )
        .next_u64()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_agree_with_the_declarations() {
        let p = ClusterParams::default();
        let described = p.describe();
        assert_eq!(described.len(), CLUSTER_PARAMS.len());
        for ((name, value), decl) in described.iter().zip(CLUSTER_PARAMS) {
            assert_eq!(*name, decl.name);
            assert_eq!(*value, decl.default, "default of {name}");
        }
        assert_eq!(p.algorithm(), Algorithm::Elkan);
        assert_eq!((p.max_iterations(), p.coverage_min()), (300, 3));
        assert_eq!(
            p.with_algorithm(Algorithm::Lloyd).algorithm(),
            Algorithm::Lloyd
        );
    }

    #[test]
    fn out_of_range_values_are_refused() {
        let ok = ClusterParams::default();
        assert!(ok.validate().is_ok());
        for s in [0.0, 0.5, 0.7, -0.1, f64::NAN] {
            let p = ClusterParams {
                position_weight: s,
                ..ok
            };
            assert!(
                matches!(p.validate(), Err(ClusterError::PositionWeight { .. })),
                "s = {s}"
            );
        }
        let p = ClusterParams {
            max_iterations: 0.0,
            ..ok
        };
        assert!(matches!(p.validate(), Err(ClusterError::MaxIterations)));
        for (name, value) in [("seed", 1.5), ("lloyd", 2.0), ("coverage_min", -1.0)] {
            let mut p = ok;
            p.set(name, value).unwrap();
            assert!(
                matches!(p.validate(), Err(ClusterError::BadParam { name: n, .. }) if n == name),
                "{name} = {value}"
            );
        }
        let mut p = ok;
        assert_eq!(
            p.set("nope", 1.0),
            Err(ClusterError::UnknownParam {
                name: "nope".into()
            })
        );
    }
}
