//! Ablations and harder cells (issue 15): the support comparison of the study (plane, plane+pin,
//! plane+gripper, all three at k = 24) re-run with one factor changed at a time, and on other cells.
//!
//! Each variant rebuilds every object from its mesh in memory ([`build::build_variant_object`]:
//! the pipeline's own library functions with the variant's parameters and cell, reach for the
//! grasp set of k only), writes a temporary database with the graph stage's writer, and plans the
//! study's seeded tasks with the four support sets; every found plan is re-checked by the
//! experiment's independent checker, as in the main study. With the defaults (the baseline), the
//! trials are the main study's at k = 24, trial for trial.
//!
//! The factors ([`variants`]): contact depth sampling (the pads' centre only); coverage
//! representatives (off); the station's yaw samples of plane placements (1, 4; 8 the default); the
//! pin criterion (equilibrium with friction only); task positions (the squares' corners, as the
//! paper); the fixed gripper's height and its mounting (jaws sideways); and every further cell
//! file given. A cell changed in memory is validated as a cell file is, and its database records
//! its digest (over the values in memory), which the planners check.

pub mod build;
pub mod report;

use super::run::{Config, Runner};
use super::trials::{trials_at, Positions};
use super::ExperimentError;
use crate::artifacts::results::TrialRow;
use crate::assets::Manifest;
use crate::clusters::ClusterParams;
use crate::graph::write_database;
use crate::grasps::GraspParams;
use crate::placements::PlacementParams;
use crate::reach::ReachParams;
use crate::stage::load_object;
use build::{build_variant_object, BuildCounts};
use regrasp_query::cell::Cell;
use regrasp_query::ids::PlacementId;
use regrasp_query::support::SupportSet;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// One configuration of the pipeline and the tasks: the study's defaults with one factor changed.
#[derive(Clone, Debug)]
pub struct Variant {
    /// The factor changed ("baseline" for none).
    pub factor: String,
    /// Its level in this variant, in words.
    pub level: String,
    /// A few characters for the figure's axis.
    pub short: String,
    /// The cell (a file's, possibly changed in memory).
    pub cell: Cell,
    /// The grasps stage's parameters.
    pub grasps: GraspParams,
    /// The placements stage's.
    pub placements: PlacementParams,
    /// The reach stage's.
    pub reach: ReachParams,
    /// The clusters stage's.
    pub clusters: ClusterParams,
    /// The k of the support comparison.
    pub k: u32,
    /// Where the tasks stand in their squares.
    pub positions: Positions,
}

impl Variant {
    /// The study's defaults on `cell` at `k`.
    pub fn baseline(cell: &Cell, k: u32) -> Variant {
        Variant {
            factor: "baseline".into(),
            level: "the study's defaults".into(),
            short: "baseline".into(),
            cell: cell.clone(),
            grasps: GraspParams::default(),
            placements: PlacementParams::default(),
            reach: ReachParams::default(),
            clusters: ClusterParams::default(),
            k,
            positions: Positions::Centres,
        }
    }

    /// `factor: level`.
    pub fn label(&self) -> String {
        format!("{}: {}", self.factor, self.level)
    }

    /// A file-name stem for the variant's trials.
    pub fn slug(&self) -> String {
        let s: String = self
            .label()
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() {
                    c.to_ascii_lowercase()
                } else {
                    '_'
                }
            })
            .collect();
        s.split('_')
            .filter(|p| !p.is_empty())
            .collect::<Vec<_>>()
            .join("_")
    }
}

/// The ablations on the default cell, then one variant per further cell (name, cell): the study's
/// defaults on that cell.
pub fn variants(default_cell: &Cell, k: u32, cells: &[(String, Cell)]) -> Vec<Variant> {
    let base = Variant::baseline(default_cell, k);
    let with = |factor: &str, level: &str, short: &str, change: &dyn Fn(&mut Variant)| {
        let mut v = base.clone();
        v.factor = factor.into();
        v.level = level.into();
        v.short = short.into();
        change(&mut v);
        v
    };
    let height = default_cell.station.fixed_gripper.tcp_height;
    let mut out = vec![
        base.clone(),
        with(
            "contact depth",
            "the pads' centre only (depth_samples = 1)",
            "depth: centre",
            &|v| v.grasps.depth_samples = 1.0,
        ),
        with(
            "coverage representatives",
            "off (coverage_min = 0)",
            "no coverage",
            &|v| v.clusters.coverage_min = 0.0,
        ),
        with(
            "coverage representatives",
            "12 per plane placement (coverage_min = 12)",
            "coverage 12",
            &|v| v.clusters.coverage_min = 12.0,
        ),
        with(
            "station yaw samples",
            "1 per plane placement",
            "1 yaw",
            &|v| v.reach.yaw_samples = 1.0,
        ),
        with(
            "station yaw samples",
            "4 per plane placement",
            "4 yaws",
            &|v| v.reach.yaw_samples = 4.0,
        ),
        with(
            "pin criterion",
            "equilibrium with friction only (pin_strict = 0)",
            "pin: equil.",
            &|v| {
                v.placements.pin_strict = 0.0;
                v.placements.pin_curved_rims = 0.0;
            },
        ),
        with(
            "task positions",
            "the squares' corners (the paper's)",
            "corners",
            &|v| v.positions = Positions::Corners,
        ),
    ];
    for h in [height - 0.1, height + 0.1] {
        out.push(with(
            "fixed gripper height",
            &format!("TCP {h:.2} m above the table ({height:.2} m default)"),
            &format!("grip {h:.2} m"),
            &|v| v.cell.station.fixed_gripper.tcp_height = h,
        ));
    }
    out.push(with(
        "fixed gripper mounting",
        "jaws sideways (tilt = 90 deg about the closing axis)",
        "sideways",
        &|v| v.cell.station.fixed_gripper.tilt = std::f64::consts::FRAC_PI_2,
    ));
    for (name, cell) in cells {
        let mut v = Variant::baseline(cell, k);
        v.factor = "cell".into();
        v.level = name.clone();
        v.short = format!("cell {name}");
        out.push(v);
    }
    out
}

/// What to run.
#[derive(Clone, Debug)]
pub struct AblationOptions {
    /// The object manifest.
    pub manifest: PathBuf,
    /// Trials per grid square.
    pub trials: u32,
    /// The objects (`None`: every object of the manifest).
    pub objects: Option<Vec<String>>,
    /// Worker threads (0: one per core).
    pub threads: usize,
    /// Base seed of the tasks (the main study's, so the baseline's tasks are its tasks).
    pub seed: u64,
    /// A folder for the temporary databases.
    pub scratch: PathBuf,
}

/// One variant's results.
#[derive(Debug)]
pub struct VariantRun {
    /// The variant.
    pub variant: Variant,
    /// Per object (manifest order): what its build left, or why it could not be built.
    pub builds: Vec<(String, Result<BuildCounts, String>)>,
    /// One row per trial: support sets in `SupportSet::PAPER` order per object, trials in task order.
    pub rows: Vec<TrialRow>,
    /// Wall time of the builds, s.
    pub build_s: f64,
    /// Wall time of the trials, s.
    pub trials_s: f64,
}

/// Runs every variant (see the module doc); `note` gets a line per finished step.
pub fn run_ablations(
    options: &AblationOptions,
    variants: Vec<Variant>,
    note: &(dyn Fn(&str) + Sync),
) -> Result<Vec<VariantRun>, ExperimentError> {
    if options.trials == 0 {
        return Err(ExperimentError::NoTrials);
    }
    let manifest = Manifest::from_file(&options.manifest)?;
    let entries: Vec<_> = match &options.objects {
        None => manifest.objects().to_vec(),
        Some(names) => names
            .iter()
            .map(|n| {
                manifest
                    .get(n)
                    .cloned()
                    .ok_or_else(|| ExperimentError::UnknownObject {
                        name: n.clone(),
                        known: manifest
                            .objects()
                            .iter()
                            .map(|o| o.name.clone())
                            .collect::<Vec<_>>()
                            .join(", "),
                    })
            })
            .collect::<Result<_, _>>()?,
    };
    let mut objects = Vec::new();
    for e in &entries {
        objects.push(load_object(e)?);
    }
    std::fs::create_dir_all(&options.scratch).map_err(|e| ExperimentError::Io {
        path: options.scratch.clone(),
        message: e.to_string(),
    })?;
    let scratch = tempfile::Builder::new()
        .prefix(".ablations")
        .tempdir_in(&options.scratch)
        .map_err(|e| ExperimentError::Io {
            path: options.scratch.clone(),
            message: e.to_string(),
        })?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads)
        .build()?;
    // A cell changed in memory must pass every check a cell file does.
    for v in &variants {
        v.cell
            .validate()
            .map_err(regrasp_query::planner::QueryError::from)?;
    }
    let mut out = Vec::new();
    for (i, variant) in variants.into_iter().enumerate() {
        let t = Instant::now();
        let mut builds = Vec::new();
        let mut graphs = Vec::new();
        for o in &objects {
            let name = o.entry.name.clone();
            match pool.install(|| {
                build_variant_object(&variant, &name, &o.mesh_sha256, &o.solid, o.entry.density)
            }) {
                Ok((g, counts)) => {
                    graphs.push(g);
                    builds.push((name, Ok(counts)));
                }
                Err(e) => builds.push((name, Err(e.to_string()))),
            }
        }
        let db = scratch
            .path()
            .join(format!("{i:02}_{}.sqlite", variant.slug()));
        // The variant's cell digest (over its values in memory): the planners refuse another cell.
        let digest = variant
            .cell
            .digests()
            .map_err(regrasp_query::planner::QueryError::from)?
            .cell;
        let meta = BTreeMap::from([(
            regrasp_query::cell::CellDigests::CELL_KEY.to_string(),
            digest,
        )]);
        write_database(&db, &graphs, &meta).map_err(|e| ExperimentError::Io {
            path: db.clone(),
            message: e.to_string(),
        })?;
        let build_s = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let rows = plan_variant(
            &db,
            &variant,
            &graphs.iter().map(|g| g.name.clone()).collect::<Vec<_>>(),
            options,
        )?;
        let trials_s = t.elapsed().as_secs_f64();
        std::fs::remove_file(&db).map_err(|e| ExperimentError::Io {
            path: db.clone(),
            message: e.to_string(),
        })?;
        let found = rows.iter().filter(|r| r.found).count();
        note(&format!(
            "{:<60} built in {build_s:5.1} s, {} trials in {trials_s:5.1} s, {:.1} % found",
            variant.label(),
            rows.len(),
            100.0 * found as f64 / rows.len().max(1) as f64
        ));
        out.push(VariantRun {
            variant,
            builds,
            rows,
            build_s,
            trials_s,
        });
    }
    Ok(out)
}

/// Plans the variant's tasks with the four support sets on its database.
fn plan_variant(
    db: &Path,
    variant: &Variant,
    objects: &[String],
    options: &AblationOptions,
) -> Result<Vec<TrialRow>, ExperimentError> {
    let runner = Runner::with_cell(db, &variant.cell, options.threads)?;
    let mut rows = Vec::new();
    for name in objects {
        let (planes, _): (Vec<PlacementId>, _) = runner.object_info(name)?;
        let tasks = trials_at(
            &variant.cell.grid,
            name,
            &planes,
            options.trials,
            options.seed,
            variant.positions,
        );
        for supports in SupportSet::PAPER {
            let c = Config {
                object: name.clone(),
                supports,
                k: variant.k,
            };
            rows.extend(runner.run(&c, &tasks, &|| {}));
        }
    }
    Ok(rows)
}

#[cfg(test)]
mod tests;
