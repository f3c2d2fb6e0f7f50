//! Running the axes: inputs generated into a work folder, the stage binaries run on them as
//! child processes ([`super::measure`]), one CSV row per (input, stage).

use super::csv::{num, to_csv};
use super::measure::{run_measured, Limits};
use super::refine::{division_for, subdivide};
use super::stages::{classify, needs, parse_grasp_count, predicted_cut, tail, Status, STAGES};
use crate::assets::stl::write_stl;
use crate::mesh::{load_mesh, Unit};
use anyhow::{bail, Context};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

/// The columns of `triangles.csv` and `grasps.csv`: one row per input and stage.
pub const STAGE_COLUMNS: [&str; 14] = [
    "axis",    // triangles or grasps
    "x",       // the input's size on the axis: the mesh's triangles or the grasps found
    "target",  // the size asked for
    "setting", // how the input was made: the edge division m, or the grasps' facet_spacing
    "triangles",
    "grasps",
    "reach_rows", // rows of reach.parquet, (placement, grasp) pairs x station samples (0: reach did not run)
    "stage",
    "status",       // ok, cut: <why>, skipped: <why>, failed: <why>
    "wall_s",       // wall time, spawn to exit, s
    "peak_rss_mib", // peak resident set of the stage process (ru_maxrss), MiB
    "user_s",       // CPU time in user mode, s (both threads)
    "sys_s",        // CPU time in the kernel, s
    "log",          // the stage's log files, relative to the work folder
];

/// The columns of `parts.csv`: one row per catalogue size.
pub const PARTS_COLUMNS: [&str; 12] = [
    "parts",
    "status",
    "wall_s",       // the whole run: cluster start, driver, cluster stop
    "peak_rss_mib", // the largest single process of the run (ru_maxrss over the reaped tree)
    "user_s",
    "sys_s",
    "per_part_s",    // wall_s / parts
    "driver_wall_s", // the driver's own wall time (report.json), without the cluster's start and stop
    "parts_ok",      // parts built (report.json)
    "stage_sum_s", // the sum over parts and stages of each stage's wall time (report.json): the work
    "seed",
    "log",
];

/// What the driver's `report.json` says of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriverReport {
    /// Its own wall time, s.
    pub wall_s: f64,
    /// Parts built.
    pub parts_ok: usize,
    /// The sum over parts and stages of each stage's wall time, s.
    pub stage_sum_s: f64,
}

/// Reads the driver's `report.json`.
pub fn parse_report(text: &str) -> Option<DriverReport> {
    let v: serde_json::Value = serde_json::from_str(text).ok()?;
    let wall_s = v.get("wall_s")?.as_f64()?;
    let parts = v.get("parts")?.as_array()?;
    let parts_ok = parts
        .iter()
        .filter(|p| p.get("status").and_then(|s| s.as_str()) == Some("ok"))
        .count();
    let stage_sum_s = parts
        .iter()
        .filter_map(|p| p.get("wall_s").and_then(|w| w.as_object()))
        .flat_map(|w| w.values().filter_map(|t| t.as_f64()))
        .sum();
    Some(DriverReport {
        wall_s,
        parts_ok,
        stage_sum_s,
    })
}

/// The settings of a run.
#[derive(Clone, Debug)]
pub struct Config {
    /// The folder of the stage binaries (target/release).
    pub bin: PathBuf,
    /// The work folder: every input and artifact goes under it.
    pub work: PathBuf,
    /// The cell file.
    pub cell: PathBuf,
    /// The part of the triangle and grasp axes: its mesh file and the file's unit.
    pub mesh: PathBuf,
    /// The mesh file's unit.
    pub unit: Unit,
    /// The part's name in the generated manifests.
    pub object: String,
    /// Worker threads of the stages (`--threads`; 0: one per core).
    pub threads: usize,
    /// The address-space cap of a stage, GiB.
    pub cap_gib: f64,
    /// The time limit of a stage, s.
    pub limit_s: f64,
}

impl Config {
    fn limits(&self) -> Limits {
        Limits {
            address_space: Some((self.cap_gib * (1u64 << 30) as f64) as u64),
            time: Some(Duration::from_secs_f64(self.limit_s)),
        }
    }
}

/// One input of the triangle or grasp axis: a folder with its manifest, the mesh, the grasps
/// stage's extra parameters.
struct Input {
    axis: &'static str,
    target: u64,
    setting: String,
    dir: PathBuf,
    triangles: u64,
    grasp_params: Vec<String>,
}

/// One measured row of a stage.
#[derive(Clone, Debug)]
pub struct StageRow {
    /// The axis.
    pub axis: String,
    /// The input's size on the axis (NaN: unknown, the grasps stage did not finish).
    pub x: f64,
    /// The size asked for.
    pub target: u64,
    /// How the input was made.
    pub setting: String,
    /// Triangles of the mesh.
    pub triangles: u64,
    /// Grasps found (0: not known).
    pub grasps: u64,
    /// Rows the reach stage checked at this input (0: it did not run).
    pub reach_rows: u64,
    /// The stage.
    pub stage: String,
    /// What became of it.
    pub status: Status,
    /// Wall time, s (NaN: not run).
    pub wall_s: f64,
    /// Peak RSS, MiB (NaN: not run).
    pub rss_mib: f64,
    /// User CPU, s.
    pub user_s: f64,
    /// System CPU, s.
    pub sys_s: f64,
    /// Its logs, relative to the work folder.
    pub log: String,
}

impl StageRow {
    fn fields(&self) -> Vec<String> {
        vec![
            self.axis.clone(),
            num(self.x, 0),
            self.target.to_string(),
            self.setting.clone(),
            self.triangles.to_string(),
            self.grasps.to_string(),
            self.reach_rows.to_string(),
            self.stage.clone(),
            self.status.text(),
            num(self.wall_s, 3),
            num(self.rss_mib, 1),
            num(self.user_s, 3),
            num(self.sys_s, 3),
            self.log.clone(),
        ]
    }
}

/// The CSV text of stage rows.
pub fn stage_csv(rows: &[StageRow]) -> String {
    let body: Vec<Vec<String>> = rows.iter().map(StageRow::fields).collect();
    to_csv(&STAGE_COLUMNS, &body)
}

fn manifest_text(object: &str, mesh_file: &str) -> String {
    format!(
        "# Written by `growth` for one input of the growth curves; do not edit.\n[[object]]\nname = \"{object}\"\nmesh = \"{mesh_file}\"\nunit = \"mm\"\n"
    )
}

/// Writes `dir/manifest.toml` naming `dir/<object>.stl`, the given mesh (in metres) in mm.
fn write_input(dir: &Path, object: &str, mesh: &crate::mesh::Mesh) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir.join("data"))
        .with_context(|| format!("{}: cannot create", dir.display()))?;
    let stl = dir.join(format!("{object}.stl"));
    write_stl(&stl, mesh, Unit::Millimetre, object)
        .with_context(|| format!("{}: cannot write the mesh", stl.display()))?;
    std::fs::write(
        dir.join("manifest.toml"),
        manifest_text(object, &format!("{object}.stl")),
    )
    .with_context(|| format!("{}: cannot write the manifest", dir.display()))?;
    Ok(())
}

/// The command line of `stage` on the input in `dir`.
fn stage_command(cfg: &Config, stage: &str, dir: &Path, grasp_params: &[String]) -> Command {
    let mut cmd = Command::new(cfg.bin.join(stage));
    cmd.arg("--manifest")
        .arg(dir.join("manifest.toml"))
        .arg("--data")
        .arg(dir.join("data"))
        .arg("--threads")
        .arg(cfg.threads.to_string());
    if stage != "clusters" {
        cmd.arg("--cell").arg(&cfg.cell);
    }
    if stage == "graph" {
        cmd.arg("--out").arg(dir.join("regrasp.sqlite"));
    }
    if stage == "grasps" {
        for p in grasp_params {
            cmd.arg("--param").arg(p);
        }
    }
    cmd.stdin(Stdio::null());
    cmd
}

/// Runs the five stages on each input in turn; a stage cut at an input (or predicted to exceed
/// the limits) is not run at the larger ones. Failures are printed, naming the stage and the
/// input, and recorded; the rows are returned with whether any failed.
fn run_inputs(cfg: &Config, inputs: &[Input]) -> anyhow::Result<(Vec<StageRow>, bool)> {
    let mut rows = Vec::new();
    let mut failed = false;
    let mut cut: BTreeSet<&str> = BTreeSet::new();
    // Per stage: (x, wall s, peak KiB) of the finished inputs.
    let mut done: BTreeMap<&str, Vec<(f64, f64, f64)>> = BTreeMap::new();
    for input in inputs {
        let logs = input.dir.join("logs");
        std::fs::create_dir_all(&logs)
            .with_context(|| format!("{}: cannot create", logs.display()))?;
        let mut grasps = 0u64;
        let mut ok: BTreeSet<&str> = BTreeSet::new();
        for stage in STAGES {
            let x = match input.axis {
                "triangles" => input.triangles as f64,
                _ if grasps > 0 => grasps as f64,
                _ => f64::NAN,
            };
            let name = format!("{} input {} ({})", input.axis, input.target, input.setting);
            let rel = |ext: &str| {
                format!(
                    "{}/logs/{stage}.{ext}",
                    input.dir.file_name().unwrap_or_default().to_string_lossy()
                )
            };
            let mut row = StageRow {
                axis: input.axis.into(),
                x,
                target: input.target,
                setting: input.setting.clone(),
                triangles: input.triangles,
                grasps,
                reach_rows: 0,
                stage: stage.into(),
                status: Status::Ok,
                wall_s: f64::NAN,
                rss_mib: f64::NAN,
                user_s: f64::NAN,
                sys_s: f64::NAN,
                log: String::new(),
            };
            let missing: Vec<&str> = needs(stage)
                .iter()
                .copied()
                .filter(|d| !ok.contains(d))
                .collect();
            let before = if cut.contains(stage) {
                Some(Status::Skipped("cut at a smaller input".into()))
            } else if !missing.is_empty() {
                Some(Status::Skipped(format!("needs {}", missing.join(" and "))))
            } else if x.is_finite() {
                predicted_cut(
                    done.get(stage).map_or(&[][..], |v| v),
                    x,
                    cfg.cap_gib,
                    cfg.limit_s,
                )
                .map(Status::Cut)
            } else {
                None
            };
            if let Some(status) = before {
                if matches!(status, Status::Cut(_)) {
                    cut.insert(stage);
                }
                eprintln!("growth: {name}: {stage} {}", status.text());
                row.status = status;
                rows.push(row);
                continue;
            }
            let (out_path, err_path) = (
                logs.join(format!("{stage}.out")),
                logs.join(format!("{stage}.err")),
            );
            let out = std::fs::File::create(&out_path)
                .with_context(|| format!("{}: cannot create", out_path.display()))?;
            let err = std::fs::File::create(&err_path)
                .with_context(|| format!("{}: cannot create", err_path.display()))?;
            let mut cmd = stage_command(cfg, stage, &input.dir, &input.grasp_params);
            cmd.stdout(out).stderr(err);
            let m = run_measured(&mut cmd, cfg.limits()).with_context(|| {
                format!(
                    "the {stage} stage on {name}: cannot run {}",
                    cfg.bin.join(stage).display()
                )
            })?;
            let stderr = std::fs::read_to_string(&err_path).unwrap_or_default();
            let status = classify(&m, &stderr, cfg.cap_gib, cfg.limit_s);
            row.wall_s = m.wall_s;
            row.rss_mib = m.max_rss_kib as f64 / 1024.0;
            row.user_s = m.user_s;
            row.sys_s = m.sys_s;
            row.log = format!("{} {}", rel("out"), rel("err"));
            if stage == "grasps" && status.is_ok() {
                let stdout = std::fs::read_to_string(&out_path).unwrap_or_default();
                match parse_grasp_count(&stdout, &cfg.object) {
                    Some(n) => grasps = n,
                    None => bail!(
                        "the grasps stage on {name}: no grasp count for `{}` in {}",
                        cfg.object,
                        out_path.display()
                    ),
                }
                row.grasps = grasps;
                if input.axis == "grasps" {
                    row.x = grasps as f64;
                }
            }
            match &status {
                Status::Ok => {
                    ok.insert(stage);
                    done.entry(stage)
                        .or_default()
                        .push((row.x, m.wall_s, m.max_rss_kib as f64));
                }
                Status::Cut(_) => {
                    cut.insert(stage);
                }
                Status::Failed(_) | Status::Skipped(_) => {
                    failed = true;
                    eprintln!(
                        "growth: error: the {stage} stage failed on {name} ({}); its log {}:\n{}",
                        status.text(),
                        err_path.display(),
                        tail(&stderr, 12)
                    );
                }
            }
            eprintln!(
                "growth: {name}: {stage} {} in {:.2} s, peak {:.0} MiB",
                status.text(),
                m.wall_s,
                row.rss_mib
            );
            row.status = status;
            rows.push(row);
        }
        if ok.contains("reach") {
            let times = input
                .dir
                .join("data")
                .join(&cfg.object)
                .join("reach.times.json");
            let n = std::fs::read_to_string(&times)
                .ok()
                .and_then(|t| reach_rows(&t))
                .with_context(|| format!("{}: no row counts", times.display()))?;
            let first = rows.len() - STAGES.len();
            for r in &mut rows[first..] {
                r.reach_rows = n;
            }
        }
    }
    Ok((rows, failed))
}

/// The rows the reach stage checked: the sum of `supports[].rows` of its `reach.times.json`.
pub fn reach_rows(text: &str) -> Option<u64> {
    let v: serde_json::Value = serde_json::from_str(text).ok()?;
    v.get("supports")?
        .as_array()?
        .iter()
        .map(|s| s.get("rows").and_then(|r| r.as_u64()))
        .sum()
}

/// Axis (a): the part's mesh refined to about each of `targets` triangles (every triangle split
/// into m * m, [`subdivide`]), the stages with their defaults.
pub fn triangles_axis(cfg: &Config, targets: &[u64]) -> anyhow::Result<(Vec<StageRow>, bool)> {
    let base = load_mesh(&cfg.mesh, cfg.unit)
        .with_context(|| format!("{}: the part of the triangle axis", cfg.mesh.display()))?
        .mesh;
    let mut inputs = Vec::new();
    for &t in targets {
        let m = division_for(base.triangles.len(), t as usize);
        let mesh = subdivide(&base, m);
        let dir = cfg.work.join(format!("triangles_{t}"));
        write_input(&dir, &cfg.object, &mesh)?;
        inputs.push(Input {
            axis: "triangles",
            target: t,
            setting: format!("m={m}"),
            dir,
            triangles: mesh.triangles.len() as u64,
            grasp_params: Vec::new(),
        });
    }
    run_inputs(cfg, &inputs)
}

/// The grasps stage's default `facet_spacing`, m (`grasps --help`).
pub const DEFAULT_FACET_SPACING: f64 = 0.006;

/// The facet spacing expected to give `target` grasps when `base` grasps come at the default
/// spacing: the grasps on paired facets grow as the inverse square of the grid's spacing.
pub fn spacing_for(base: u64, target: u64) -> f64 {
    DEFAULT_FACET_SPACING * (base as f64 / target.max(1) as f64).sqrt()
}

/// Axis (b): the part's own mesh, grasps sampled denser (the grasps stage's `facet_spacing`,
/// from a calibration run at the default; `facet_min_points=1` so that the spacing alone sets
/// the density), every later stage with its defaults.
pub fn grasps_axis(cfg: &Config, targets: &[u64]) -> anyhow::Result<(Vec<StageRow>, bool)> {
    let base = load_mesh(&cfg.mesh, cfg.unit)
        .with_context(|| format!("{}: the part of the grasp axis", cfg.mesh.display()))?
        .mesh;
    let calib = cfg.work.join("grasps_calibration");
    write_input(&calib, &cfg.object, &base)?;
    let params = ["facet_min_points=1".to_string()];
    let out = stage_command(cfg, "grasps", &calib, &params)
        .stderr(Stdio::inherit())
        .output()
        .context("the grasps stage's calibration run at the default facet spacing: cannot run")?;
    let text = String::from_utf8_lossy(&out.stdout);
    let base_count = match parse_grasp_count(&text, &cfg.object) {
        Some(n) if out.status.success() && n > 0 => n,
        _ => bail!(
            "the grasps stage's calibration run at the default facet spacing failed ({}): {}",
            out.status,
            tail(&text, 5)
        ),
    };
    eprintln!("growth: grasps axis: {base_count} grasps at the default facet spacing");
    let mut inputs = Vec::new();
    for &t in targets {
        let s = spacing_for(base_count, t);
        let dir = cfg.work.join(format!("grasps_{t}"));
        write_input(&dir, &cfg.object, &base)?;
        inputs.push(Input {
            axis: "grasps",
            target: t,
            setting: format!("facet_spacing={s:.5}"),
            dir,
            triangles: base.triangles.len() as u64,
            grasp_params: vec![format!("facet_spacing={s:.6}"), params[0].clone()],
        });
    }
    run_inputs(cfg, &inputs)
}

/// Settings of the parts axis: the generated catalogue on the local Dask cluster.
#[derive(Clone, Debug)]
pub struct PartsConfig {
    /// The Python of the project's virtual environment (with dask).
    pub python: PathBuf,
    /// The folder of `driver.py` and `local_cluster.py`.
    pub scripts: PathBuf,
    /// The catalogue's seed.
    pub seed: u64,
    /// Workers of the local cluster.
    pub workers: usize,
    /// Further driver options (`--quick` as `make catalogue`).
    pub driver_args: Vec<String>,
}

/// Axis (c): for each N, `assets --generate N --seed S`, then the catalogue built on a local
/// Dask cluster of `workers` single-threaded workers (as `make catalogue`), its wall time from
/// starting the cluster to stopping it.
pub fn parts_axis(
    cfg: &Config,
    pc: &PartsConfig,
    counts: &[u64],
) -> anyhow::Result<(Vec<Vec<String>>, bool)> {
    let mut rows = Vec::new();
    let mut failed = false;
    for &n in counts {
        let dir = cfg.work.join(format!("parts_{n}"));
        std::fs::create_dir_all(&dir)
            .with_context(|| format!("{}: cannot create", dir.display()))?;
        let out = Command::new(cfg.bin.join("assets"))
            .arg("--generate")
            .arg(n.to_string())
            .arg("--seed")
            .arg(pc.seed.to_string())
            .arg("--out")
            .arg(dir.join("parts"))
            .output()
            .with_context(|| format!("assets --generate {n}: cannot run"))?;
        if !out.status.success() {
            bail!(
                "assets --generate {n} --seed {} failed ({}): {}",
                pc.seed,
                out.status,
                String::from_utf8_lossy(&out.stderr)
            );
        }
        let mut cmd = Command::new(&pc.python);
        cmd.arg(pc.scripts.join("local_cluster.py"))
            .arg("run")
            .arg("--dir")
            .arg(dir.join("cluster"))
            .arg("--workers")
            .arg(pc.workers.to_string())
            .arg("--")
            .arg(&pc.python)
            .arg(pc.scripts.join("driver.py"))
            .arg("--manifest")
            .arg(dir.join("parts/manifest.toml"))
            .arg("--shared")
            .arg(&dir)
            .arg("--cell")
            .arg(&cfg.cell)
            .arg("--bin")
            .arg(&cfg.bin)
            .args(&pc.driver_args)
            .arg("--scheduler")
            .arg("{scheduler}")
            .stdin(Stdio::null());
        let log = dir.join("catalogue.log");
        let f = std::fs::File::create(&log)
            .with_context(|| format!("{}: cannot create", log.display()))?;
        cmd.stdout(f.try_clone()?).stderr(f);
        let limits = Limits {
            address_space: None,
            time: Some(Duration::from_secs_f64(cfg.limit_s * n.max(1) as f64)),
        };
        let m = run_measured(&mut cmd, limits).with_context(|| {
            format!(
                "the catalogue of {n} parts: cannot run {}",
                pc.python.display()
            )
        })?;
        let text = std::fs::read_to_string(&log).unwrap_or_default();
        let status = classify(&m, &text, f64::NAN, cfg.limit_s * n as f64);
        if !status.is_ok() {
            failed = true;
            eprintln!(
                "growth: error: the catalogue of {n} parts (seed {}) {}; its log {}:\n{}",
                pc.seed,
                status.text(),
                log.display(),
                tail(&text, 12)
            );
        }
        eprintln!(
            "growth: parts {n}: {} in {:.1} s, largest process {:.0} MiB",
            status.text(),
            m.wall_s,
            m.max_rss_kib as f64 / 1024.0
        );
        let report = std::fs::read_to_string(dir.join("report.json"))
            .ok()
            .and_then(|t| parse_report(&t));
        rows.push(vec![
            n.to_string(),
            status.text(),
            num(m.wall_s, 2),
            num(m.max_rss_kib as f64 / 1024.0, 1),
            num(m.user_s, 2),
            num(m.sys_s, 2),
            num(m.wall_s / n.max(1) as f64, 2),
            report.map_or(String::new(), |r| num(r.wall_s, 2)),
            report.map_or(String::new(), |r| r.parts_ok.to_string()),
            report.map_or(String::new(), |r| num(r.stage_sum_s, 2)),
            pc.seed.to_string(),
            format!("parts_{n}/catalogue.log"),
        ]);
    }
    Ok((rows, failed))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reach_rows_are_summed_over_supports() {
        let text = r#"{"stage": "reach", "supports": [{"rows": 10, "kept": 3}, {"rows": 5}]}"#;
        assert_eq!(reach_rows(text), Some(15));
        assert_eq!(reach_rows(r#"{"supports": [{"kept": 1}]}"#), None);
        assert_eq!(reach_rows("[]"), None);
    }

    #[test]
    fn the_driver_report_is_read() {
        let text = r#"{"wall_s": 12.5, "parts": [
            {"name": "a", "status": "ok", "wall_s": {"grasps": 1.0, "reach": 2.5}},
            {"name": "b", "status": "failed", "wall_s": {"grasps": 0.5}},
            {"name": "c", "status": "ok", "wall_s": {}}]}"#;
        assert_eq!(
            parse_report(text),
            Some(DriverReport {
                wall_s: 12.5,
                parts_ok: 2,
                stage_sum_s: 4.0
            })
        );
        assert_eq!(parse_report("{}"), None);
        assert_eq!(parse_report("not json"), None);
    }

    #[test]
    fn spacing_follows_the_inverse_square() {
        assert!((spacing_for(4000, 4000) - 0.006).abs() < 1e-12);
        assert!((spacing_for(4000, 16000) - 0.003).abs() < 1e-12);
        assert!((spacing_for(4000, 1000) - 0.012).abs() < 1e-12);
    }

    #[test]
    fn the_generated_manifest_parses() {
        let text = manifest_text("el", "el.stl");
        let m = crate::assets::Manifest::parse(Path::new("/tmp/x/manifest.toml"), &text).unwrap();
        assert_eq!(m.objects().len(), 1);
        assert_eq!(m.objects()[0].name, "el");
    }

    #[test]
    fn a_row_has_every_column() {
        let row = StageRow {
            axis: "grasps".into(),
            x: 3926.0,
            target: 3000,
            setting: "facet_spacing=0.00700".into(),
            triangles: 20,
            grasps: 3926,
            reach_rows: 0,
            stage: "reach".into(),
            status: Status::Cut("over the memory cap of 8.0 GiB".into()),
            wall_s: 1.5,
            rss_mib: f64::NAN,
            user_s: 2.0,
            sys_s: 0.1,
            log: "a b".into(),
        };
        let text = stage_csv(&[row]);
        let t = super::super::csv::parse(&text).unwrap();
        assert_eq!(t.header.len(), STAGE_COLUMNS.len());
        assert_eq!(t.rows[0][8], "cut: over the memory cap of 8.0 GiB");
        assert_eq!(t.rows[0][10], "");
        assert_eq!(t.rows[0][1], "3926");
    }
}
