//! The parameters of the clusters stage, declared once (name, default, unit, doc).

use super::kmeans::Algorithm;
use super::ClusterError;

/// The k values clustered by default; 24 is the paper's starting value.
pub const DEFAULT_KS: [usize; 9] = [1, 2, 4, 8, 12, 16, 24, 32, 48];

/// The declaration of one parameter, for CLI help and documentation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ParamSpec {
    /// The name, as recorded in artifacts and used as a CLI flag.
    pub name: &'static str,
    /// The default value, as text.
    pub default: &'static str,
    /// The unit ("1" for a pure number).
    pub unit: &'static str,
    /// One sentence saying what it does.
    pub doc: &'static str,
}

/// The parameters of [`ClusterParams`], in the order of [`ClusterParams::describe`].
pub const CLUSTER_PARAM_SPECS: [ParamSpec; 5] = [
    ParamSpec {
        name: "position_weight",
        default: "0.3",
        unit: "1",
        doc: "The paper's s: weight of squared position differences; orientation gets 1 - s, \
              and 1 - s > s, so 0 < s < 0.5.",
    },
    ParamSpec {
        name: "max_iterations",
        default: "300",
        unit: "1",
        doc: "At most this many k-means assignment steps per k (most runs converge long before).",
    },
    ParamSpec {
        name: "seed",
        default: "20170904",
        unit: "1",
        doc: "Seed of the k-means++ initialisation; the run for a given k uses seed ^ k mixed.",
    },
    ParamSpec {
        name: "algorithm",
        default: "elkan",
        unit: "-",
        doc: "k-means assignment step: elkan (accelerated) or lloyd (reference); same result.",
    },
    ParamSpec {
        name: "coverage_min",
        default: "3",
        unit: "1",
        doc:
            "Each plane placement keeps at least min(coverage_min, its usable count) usable grasps \
              in the grasp set of every k, by coverage representatives added after k-means; 0: off.",
    },
];

/// Parameters of the clusters stage (the object size and the k list are inputs, passed
/// separately to [`super::cluster_grasps`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClusterParams {
    /// s, the weight of position in the metric, in (0, 0.5).
    pub position_weight: f64,
    /// The cap on assignment steps per k, at least 1.
    pub max_iterations: usize,
    /// The base seed of the k-means++ initialisation.
    pub seed: u64,
    /// Elkan or Lloyd (same result; Elkan is faster).
    pub algorithm: Algorithm,
    /// The usable grasps each plane placement keeps per k (capped by its usable count), by
    /// coverage representatives ([`super::cover_placements`]); 0 turns coverage off.
    pub coverage_min: usize,
}

impl Default for ClusterParams {
    fn default() -> Self {
        Self {
            position_weight: 0.3,
            max_iterations: 300,
            seed: 20170904,
            algorithm: Algorithm::Elkan,
            coverage_min: 3,
        }
    }
}

impl ClusterParams {
    /// (name, value) pairs, named as in [`CLUSTER_PARAM_SPECS`], for an artifact's recorded inputs.
    pub fn describe(&self) -> Vec<(&'static str, String)> {
        let values = [
            format!("{}", self.position_weight),
            self.max_iterations.to_string(),
            self.seed.to_string(),
            self.algorithm.name().to_string(),
            self.coverage_min.to_string(),
        ];
        CLUSTER_PARAM_SPECS
            .iter()
            .map(|p| p.name)
            .zip(values)
            .collect()
    }

    /// Checks the ranges, naming the bad value.
    pub fn validate(&self) -> Result<(), ClusterError> {
        let s = self.position_weight;
        if !(s > 0.0 && s < 0.5) {
            return Err(ClusterError::PositionWeight { value: s });
        }
        if self.max_iterations == 0 {
            return Err(ClusterError::MaxIterations);
        }
        Ok(())
    }

    /// The seed of the run for `k`: distinct per k, so that the k runs are independent.
    pub fn seed_for(&self, k: usize) -> u64 {
        crate::clusters::rng::SplitMix64::new(
            self.seed ^ (k as u64).wrapping_mul(0xD1B5_4A32_D192_ED03),
        )
        .next_u64()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_agree_with_the_declarations() {
        let described = ClusterParams::default().describe();
        assert_eq!(described.len(), CLUSTER_PARAM_SPECS.len());
        for ((name, value), spec) in described.iter().zip(&CLUSTER_PARAM_SPECS) {
            assert_eq!(*name, spec.name);
            assert_eq!(value, spec.default, "default of {name}");
        }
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
            max_iterations: 0,
            ..ok
        };
        assert!(matches!(p.validate(), Err(ClusterError::MaxIterations)));
    }
}
