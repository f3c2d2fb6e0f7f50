//! The whole study: configurations, trials, build times, graph complexity, and the outputs.

use super::build::{time_object, BuildTimes, ReachTiming};
use super::complexity::{
    read_complexity, read_placement_counts, read_plane_usable, read_reach_counts, Complexity,
};
use super::run::{Config, Runner};
use super::trials::paper_trials;
use super::{plot, report, ExperimentError};
use crate::artifacts::clusters::{read_clusters, CLUSTERS};
use crate::artifacts::grasps::{read_grasps, GRASPS};
use crate::artifacts::reach::{read_reach, REACH};
use crate::artifacts::results::{trials_table, TrialRow, TRIALS};
use crate::artifacts::{object_dir, write_artifact, Provenance};
use crate::assets::Manifest;
use crate::stage::timings::{times_path, StageTimes};
use crate::stage::{check_mesh, load_object};
use regrasp_query::cell::{Cell, TaskGrid};
use regrasp_query::ids::GraspSet;
use regrasp_query::support::{Support, SupportSet};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What to run.
#[derive(Clone, Debug)]
pub struct Options {
    /// The regrasp database.
    pub db: PathBuf,
    /// The cell description.
    pub cell: PathBuf,
    /// Trials per grid square (the paper: 10).
    pub trials: u32,
    /// The objects (`None`: every object of the database).
    pub objects: Option<Vec<String>>,
    /// Worker threads (0: one per core).
    pub threads: usize,
    /// Base seed of the tasks.
    pub seed: u64,
    /// k of the support-set comparison (the paper: 24).
    pub k: u32,
    /// Whether to run the k sweep of {plane, gripper}.
    pub sweep: bool,
    /// Trials per grid square of the sweep at k = all (every grasp; the first ones of each
    /// square, so they are paired with the same tasks at every other k). A query with every grasp
    /// costs a few hundred times one at k = 24 (tens of milliseconds), so the full count would
    /// make the sweep most of the study's time.
    pub all_trials: u32,
    /// Where to find the meshes and artifacts to time the build per support (`None`: skip).
    pub build_inputs: Option<(PathBuf, PathBuf)>,
}

/// Progress reports while the study runs.
pub trait Progress: Sync {
    /// Trials are about to run: this many in all.
    fn start(&self, total: u64);
    /// One trial finished.
    fn tick(&self);
    /// A line of news (a configuration finished, a build measured).
    fn note(&self, line: &str);
}

/// The study's results and what they were made with.
#[derive(Debug)]
pub struct Study {
    /// The options.
    pub options: Options,
    /// The task grid.
    pub grid: TaskGrid,
    /// The objects, in database order.
    pub objects: Vec<String>,
    /// The k values of the sweep, ascending (0 included when present).
    pub ks: Vec<u32>,
    /// One row per trial: configurations in run order, trials in task order.
    pub rows: Vec<TrialRow>,
    /// Worker threads used.
    pub threads: usize,
    /// Wall time of the trials, s.
    pub trials_s: f64,
    /// Build times per object (an error message for an object that could not be measured).
    pub builds: Vec<Result<BuildTimes, String>>,
    /// Wall time of the build measurement, s.
    pub build_s: f64,
    /// The database's graph complexity rows.
    pub complexity: Vec<Complexity>,
    /// Placements per (object, support name).
    pub placements: Vec<(String, String, u64)>,
    /// Reach rows per (object, support name) in the database: (checked, feasible).
    pub reach_counts: Vec<(String, String, u64, u64)>,
    /// Plane placements: (object, placement, usable grasps, usable grasps of the default k set).
    pub plane_usable: Vec<(String, u32, u64, u64)>,
}

/// The {plane, gripper} set of the k sweep.
pub fn gripper_set() -> SupportSet {
    SupportSet::of(&[Support::Plane, Support::Gripper])
}

/// Runs the study (see the module documentation).
pub fn run_study(options: Options, progress: &dyn Progress) -> Result<Study, ExperimentError> {
    if options.trials == 0 {
        return Err(ExperimentError::NoTrials);
    }
    let cell = Cell::from_file(&options.cell).map_err(regrasp_query::planner::QueryError::from)?;
    let t_open = Instant::now();
    let runner = Runner::new(&options.db, &options.cell, options.threads)?;
    progress.note(&format!(
        "planners and checkers opened in {:.1} s",
        t_open.elapsed().as_secs_f64()
    ));
    let known = runner.object_names();
    let objects = match &options.objects {
        None => known.clone(),
        Some(list) => {
            for name in list {
                if !known.contains(name) {
                    return Err(ExperimentError::UnknownObject {
                        name: name.clone(),
                        known: known.join(", "),
                    });
                }
            }
            list.clone()
        }
    };
    let mut work = Vec::new();
    let mut ks_all = Vec::new();
    for name in &objects {
        let (planes, ks) = runner.object_info(name)?;
        if !ks.contains(&options.k) {
            let available = ks
                .iter()
                .map(|k| k.to_string())
                .collect::<Vec<_>>()
                .join(", ");
            return Err(ExperimentError::MissingK {
                object: name.clone(),
                k: options.k,
                available,
            });
        }
        let tasks = paper_trials(&cell.grid, name, &planes, options.trials, options.seed);
        let mut configs: Vec<Config> = SupportSet::PAPER
            .iter()
            .map(|&supports| Config {
                object: name.clone(),
                supports,
                k: options.k,
            })
            .collect();
        if options.sweep {
            configs.extend(ks.iter().filter(|&&k| k != options.k).map(|&k| Config {
                object: name.clone(),
                supports: gripper_set(),
                k,
            }));
            ks_all.extend(ks.iter().copied());
        }
        work.push((configs, tasks));
    }
    ks_all.sort_unstable();
    ks_all.dedup();
    let total: usize = work
        .iter()
        .map(|(cs, t)| {
            cs.iter()
                .map(|c| config_tasks(c, t, options.all_trials).len())
                .sum::<usize>()
        })
        .sum();
    progress.start(total as u64);
    let t0 = Instant::now();
    let mut rows = Vec::with_capacity(total);
    for (configs, tasks) in &work {
        for c in configs {
            let t = Instant::now();
            let got = runner.run(c, &config_tasks(c, tasks, options.all_trials), &|| {
                progress.tick()
            });
            let found = got.iter().filter(|r| r.found).count();
            let lat: Vec<f64> = got.iter().map(|r| r.latency_us).collect();
            let (median, mean) = super::stats::median_mean(&lat);
            let load: f64 = got.iter().map(|r| r.load_us).sum::<f64>() / 1e6;
            progress.note(&format!(
                "{:<8} {:<20} k = {:>2}: {:>5.1} % of {} ({:.1} s; query median {:.3} ms, mean {:.3} ms, max {:.1} ms; graph reads {:.1} s)",
                c.object,
                c.supports.name(),
                c.k,
                100.0 * found as f64 / got.len().max(1) as f64,
                got.len(),
                t.elapsed().as_secs_f64(),
                median / 1e3,
                mean / 1e3,
                super::stats::quantile(&lat, 1.0) / 1e3,
                load
            ));
            rows.extend(got);
        }
    }
    let trials_s = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let builds = match &options.build_inputs {
        Some((manifest, data)) => runner
            .pool()
            .install(|| measure_builds(&cell, manifest, data, &objects, progress)),
        None => Vec::new(),
    };
    let build_s = t1.elapsed().as_secs_f64();
    let sql = |source| ExperimentError::Sql {
        path: options.db.clone(),
        source,
    };
    let t = Instant::now();
    let complexity = read_complexity(&options.db).map_err(sql)?;
    let t_complexity = t.elapsed().as_secs_f64();
    let placements = read_placement_counts(&options.db).map_err(sql)?;
    let reach_counts = read_reach_counts(&options.db).map_err(sql)?;
    let plane_usable = read_plane_usable(&options.db, options.k).map_err(sql)?;
    progress.note(&format!(
        "graph complexity read in {t_complexity:.1} s, counts in {:.1} s",
        t.elapsed().as_secs_f64() - t_complexity
    ));
    Ok(Study {
        grid: cell.grid.clone(),
        objects,
        ks: ks_all,
        rows,
        threads: runner.threads(),
        trials_s,
        builds,
        build_s,
        complexity,
        placements,
        reach_counts,
        plane_usable,
        options,
    })
}

/// The tasks a configuration plans: every task, or at k = all the first `all_trials` of each
/// square (`tasks` are grouped by square, trials in order).
fn config_tasks<'a>(
    c: &Config,
    tasks: &'a [super::trials::Trial],
    all_trials: u32,
) -> std::borrow::Cow<'a, [super::trials::Trial]> {
    if GraspSet::from_k(c.k).is_all() && tasks.iter().any(|t| t.trial >= all_trials) {
        std::borrow::Cow::Owned(
            tasks
                .iter()
                .filter(|t| t.trial < all_trials)
                .copied()
                .collect(),
        )
    } else {
        std::borrow::Cow::Borrowed(tasks)
    }
}

/// Times the build of every support of each object (see `build`), from the manifest's meshes and
/// the grasps and clusters artifacts under `data`. An object that cannot be measured gives its
/// error message and the others go on.
pub fn measure_builds(
    cell: &Cell,
    manifest: &Path,
    data: &Path,
    objects: &[String],
    progress: &dyn Progress,
) -> Vec<Result<BuildTimes, String>> {
    let manifest = match Manifest::from_file(manifest) {
        Ok(m) => m,
        Err(e) => return objects.iter().map(|_| Err(e.to_string())).collect(),
    };
    objects
        .iter()
        .map(|name| {
            let one = || -> anyhow::Result<BuildTimes> {
                let entry = manifest
                    .get(name)
                    .ok_or_else(|| anyhow::anyhow!("not in {}", manifest.path().display()))?;
                let object = load_object(entry)?;
                let dir = object_dir(data, name);
                let (grasps, gp) = read_grasps(&dir.join(GRASPS.file_name()))?;
                check_mesh(&object, &dir.join(GRASPS.file_name()), &gp)?;
                let (clusterings, _) =
                    read_clusters(&dir.join(CLUSTERS.file_name()), grasps.len())?;
                // The reach stage's rows and its measured times when they belong together, else
                // the checks re-run here (slow: the offline build's largest part).
                let reach_path = dir.join(REACH.file_name());
                let stage = read_reach(&reach_path, usize::MAX, grasps.len())
                    .map_err(|e| e.to_string())
                    .and_then(|(rows, prov)| {
                        StageTimes::read(&times_path(&dir, REACH.name), &prov.digest())
                            .map(|t| (rows, t))
                            .map_err(|e| e.to_string())
                    });
                match &stage {
                    Ok((rows, times)) => Ok(time_object(
                        cell,
                        name,
                        &object.solid,
                        &grasps,
                        &clusterings,
                        ReachTiming::Stage { rows, times },
                    )?),
                    Err(why) => {
                        progress.note(&format!("{name:<8} reach re-run to time it: {why}"));
                        Ok(time_object(
                            cell,
                            name,
                            &object.solid,
                            &grasps,
                            &clusterings,
                            ReachTiming::Rerun,
                        )?)
                    }
                }
            };
            let r = one().map_err(|e| format!("{e:#}"));
            match &r {
                Ok(b) => progress.note(&format!(
                    "{name:<8} build: plane {:.2} s, pin {:.2} s, gripper {:.2} s",
                    b.supports[0].total_s(),
                    b.supports[1].total_s(),
                    b.supports[2].total_s()
                )),
                Err(e) => progress.note(&format!("{name:<8} build not measured: {e}")),
            }
            r
        })
        .collect()
}

/// What [`write_outputs`] wrote.
#[derive(Debug)]
pub struct Written {
    /// The files, in writing order.
    pub files: Vec<PathBuf>,
    /// Why the PNG figures are missing, when they are (the SVGs and the rest were written).
    pub png_error: Option<plot::PlotError>,
}

/// Writes `trials.parquet`, the figures and `report.md` under `out`. `font`: the TrueType file
/// of the PNG text (a missing font skips the PNGs, says why in the report and in `png_error`).
pub fn write_outputs(
    study: &Study,
    out: &Path,
    font: &Path,
    command: &str,
) -> Result<Written, ExperimentError> {
    let mut files = Vec::new();
    let o = &study.options;
    let params = BTreeMap::from([
        ("trials".to_string(), o.trials.to_string()),
        ("seed".to_string(), o.seed.to_string()),
        ("k".to_string(), o.k.to_string()),
        ("sweep".to_string(), o.sweep.to_string()),
        ("all_trials".to_string(), o.all_trials.to_string()),
        ("objects".to_string(), study.objects.join(",")),
        ("db".to_string(), o.db.display().to_string()),
        ("cell".to_string(), o.cell.display().to_string()),
    ]);
    let provenance = Provenance {
        schema: TRIALS.name.into(),
        schema_version: TRIALS.version,
        object: study.objects.join(","),
        mesh_sha256: String::new(),
        params,
        upstream: BTreeMap::new(),
    };
    let path = out.join(TRIALS.file_name());
    write_artifact(&path, &TRIALS, &trials_table(&study.rows), &provenance)?;
    files.push(path);
    let png_error = plot::load_font(font).err();
    let figures = report::figures(study);
    for (stem, fig) in &figures {
        files.extend(plot::write_figure(out, stem, fig, png_error.is_none())?);
    }
    let text = report::markdown(study, command, png_error.as_ref().map(|e| e.to_string()));
    let path = out.join("report.md");
    crate::render::write_atomic(&path, text.as_bytes()).map_err(|e| ExperimentError::Io {
        path: path.clone(),
        message: e.to_string(),
    })?;
    files.push(path);
    Ok(Written { files, png_error })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::trials::paper_trials;
    use regrasp_query::ids::PlacementId;

    #[test]
    fn every_grasp_plans_the_first_trials_of_each_square_and_the_others_all() {
        let grid = TaskGrid {
            origin: [0.2, -0.4],
            nx: 3,
            ny: 2,
            square: 0.04,
        };
        let tasks = paper_trials(&grid, "el", &[PlacementId(0), PlacementId(1)], 4, 9);
        let at = |k| Config {
            object: "el".into(),
            supports: gripper_set(),
            k,
        };
        assert_eq!(config_tasks(&at(24), &tasks, 1).len(), 24);
        let all = config_tasks(&at(0), &tasks, 2);
        assert_eq!(all.len(), 12);
        // The same tasks as the first two of each square at any other k.
        let firsts: Vec<_> = tasks.iter().filter(|t| t.trial < 2).copied().collect();
        assert_eq!(all.as_ref(), firsts.as_slice());
        assert_eq!(config_tasks(&at(0), &tasks, 4).len(), 24);
    }
}
