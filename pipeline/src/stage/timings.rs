//! What the offline build cost, per support, as the stages measured it: a small JSON file beside
//! an artifact (`placements.times.json`, `reach.times.json`), for the experiment's Table I.
//!
//! A measurement, not an artifact: its numbers change from run to run and with the thread count,
//! so it is kept out of the Parquet files (whose bytes depend only on the inputs). It names the
//! provenance digest of the artifact it was measured with; a reader refuses a file whose digest
//! is not the artifact's it reads beside it (the stage ran again without writing it, or a file was
//! copied from elsewhere), so a Table I never mixes one run's times with another run's rows.

use crate::artifacts::ArtifactError;
use regrasp_query::support::Support;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The cost of one support in one stage, s, and what it produced.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SupportTime {
    /// Wall time of the support's main step (placements: finding them; reach: checking them), s.
    pub main_s: f64,
    /// Wall time of its second step (placements: their usable grasps; reach: none), s.
    pub second_s: f64,
    /// Rows produced (placements; reach rows).
    pub rows: u64,
    /// Of them, the kept ones (usable pairs; feasible reach rows).
    pub kept: u64,
}

/// One stage's measurement for one object.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StageTimes {
    /// The stage.
    pub stage: String,
    /// The provenance digest of the artifact written with these times.
    pub artifact_digest: String,
    /// Worker threads.
    pub threads: usize,
    /// Work shared by every support (placements: preparing the part), s.
    pub shared_s: f64,
    /// Per support, in `Support::ALL` order (plane, pin, gripper).
    pub supports: [SupportTime; 3],
}

/// Why a measurement cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum TimesError {
    /// The file is missing or unreadable.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is not a measurement.
    #[error("{path}: not a stage's times: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// The parser's message.
        message: String,
    },
    /// The file was measured with another artifact than the one beside it.
    #[error("{path}: measured with {stage} artifact {recorded}, but the artifact beside it is {current} (rerun `make {stage}`)")]
    Stale {
        /// The file.
        path: PathBuf,
        /// The stage.
        stage: String,
        /// The digest it names.
        recorded: String,
        /// The artifact's digest.
        current: String,
    },
}

/// The times file beside a stage's artifact in an object's folder.
pub fn times_path(dir: &Path, stage: &str) -> PathBuf {
    dir.join(format!("{stage}.times.json"))
}

impl StageTimes {
    /// The reach stage's measurement: the checks' wall time per support (`per_support`,
    /// `Support::ALL` order) with the rows and feasible rows of each, for the reach artifact of
    /// provenance digest `artifact_digest`.
    pub fn of_reach(
        artifact_digest: String,
        placements: &[crate::placements::PlacementRow],
        rows: &[crate::reach::ReachRow],
        per_support: [f64; 3],
    ) -> StageTimes {
        let mut times = StageTimes {
            stage: "reach".into(),
            artifact_digest,
            threads: rayon::current_num_threads(),
            ..StageTimes::default()
        };
        for s in Support::ALL {
            times.supports[s as usize].main_s = per_support[s as usize];
        }
        for r in rows {
            let t = &mut times.supports[placements[r.placement.0 as usize].support as usize];
            t.rows += 1;
            t.kept += r.reason.is_none() as u64;
        }
        times
    }

    /// One support's entry.
    pub fn of(&self, s: Support) -> &SupportTime {
        &self.supports[s as usize]
    }

    /// Writes the file atomically (a temporary file renamed into place).
    pub fn write(&self, path: &Path) -> Result<(), ArtifactError> {
        let text = serde_json::to_string_pretty(self).expect("plain numbers and strings serialise");
        crate::artifacts::write_bytes_atomic(path, text.as_bytes()).map_err(|source| {
            ArtifactError::Io {
                path: path.to_path_buf(),
                source,
            }
        })
    }

    /// Reads the file and checks that it was measured with the artifact whose provenance digest
    /// is `current`.
    pub fn read(path: &Path, current: &str) -> Result<StageTimes, TimesError> {
        let text = std::fs::read_to_string(path).map_err(|source| TimesError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let t: StageTimes = serde_json::from_str(&text).map_err(|e| TimesError::Parse {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        if t.artifact_digest != current {
            return Err(TimesError::Stale {
                path: path.to_path_buf(),
                stage: t.stage.clone(),
                recorded: t.artifact_digest.clone(),
                current: current.to_string(),
            });
        }
        Ok(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times_round_trip_and_refuse_another_artifact() {
        let dir = tempfile::tempdir().unwrap();
        let path = times_path(dir.path(), "reach");
        let mut t = StageTimes {
            stage: "reach".into(),
            artifact_digest: "abc".into(),
            threads: 2,
            shared_s: 0.5,
            ..Default::default()
        };
        t.supports[Support::Gripper as usize] = SupportTime {
            main_s: 8.5,
            second_s: 0.0,
            rows: 100,
            kept: 60,
        };
        t.write(&path).unwrap();
        assert_eq!(StageTimes::read(&path, "abc").unwrap(), t);
        assert_eq!(
            StageTimes::read(&path, "abc")
                .unwrap()
                .of(Support::Gripper)
                .kept,
            60
        );
        let e = StageTimes::read(&path, "def").unwrap_err().to_string();
        assert!(
            e.contains("abc") && e.contains("def") && e.contains("make reach"),
            "{e}"
        );
        std::fs::write(&path, "{not json").unwrap();
        assert!(StageTimes::read(&path, "abc")
            .unwrap_err()
            .to_string()
            .contains("not a stage's times"));
        assert!(matches!(
            StageTimes::read(&dir.path().join("none.json"), "abc"),
            Err(TimesError::Io { .. })
        ));
    }
}
