//! `ablations`: the study's support comparison with one factor changed at a time, and on further
//! cells (`experiment::ablation`), to `<out>/ablations.md`, its figure, and one trials file per
//! variant (`<out>/ablations/<variant>.parquet`, the schema of `trials.parquet`). With
//! `--only baseline` it is the support comparison of any manifest's parts (`make ablations` runs
//! it on the catalogue, `--name catalogue`).
//!
//! Every variant is built from the meshes in memory (no artifact of `data/` is read or changed).
//! Exit codes: 0 done and every found plan passed the independent checker; 1 a found plan failed
//! the checker, or an object could not be built in a variant (reported; the others go on); 2 bad
//! arguments, configuration or manifest.

use anyhow::Context;
use clap::Parser;
use regrasp_pipeline::artifacts::results::{trials_table, TRIALS};
use regrasp_pipeline::artifacts::{write_artifact, Provenance};
use regrasp_query::cell::Cell;
use regrasp_report::cli::StudyFlags;
use regrasp_report::experiment::ablation::{report, run_ablations, variants, AblationOptions};
use regrasp_report::experiment::plot;
use regrasp_report::experiment::trials::DEFAULT_SEED;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::ExitCode;

/// Re-run the support comparison with one factor changed at a time, and on further cells.
#[derive(Parser)]
#[command(version)]
struct Args {
    // The shared study flags (output folder, trials, objects, threads, k).
    #[command(flatten)]
    study: StudyFlags,
    /// The object manifest.
    #[arg(long, default_value = "assets/objects.toml")]
    manifest: PathBuf,
    /// The default cell (the ablations change it one factor at a time).
    #[arg(long, default_value = "assets/cells/default.toml")]
    cell: PathBuf,
    /// Further cells, each run with the study's defaults (comma-separated files).
    #[arg(long, value_delimiter = ',')]
    cells: Vec<PathBuf>,
    /// Only the variants whose label contains one of these words (comma-separated).
    #[arg(long, value_delimiter = ',')]
    only: Option<Vec<String>>,
    /// The TrueType font of the PNG figure's text (a missing font skips the PNG).
    #[arg(long, default_value = plot::DEFAULT_FONT)]
    font: PathBuf,
    /// The stem of the outputs: `<out>/<name>.md`, `<out>/<name>_success.svg`, `<out>/<name>/`.
    #[arg(long, default_value = "ablations")]
    name: String,
    /// The report's title.
    #[arg(
        long,
        default_value = "Ablations and harder cells: what makes a support matter"
    )]
    title: String,
    /// Base seed of the tasks (the main study's by default).
    #[arg(long, default_value_t = DEFAULT_SEED)]
    seed: u64,
}

fn main() -> ExitCode {
    regrasp_pipeline::stage::study_exit_code("ablations", run(&Args::parse()))
}

fn run(args: &Args) -> anyhow::Result<u8> {
    let started = std::time::Instant::now();
    let cell = Cell::from_file(&args.cell)?;
    let mut cells = Vec::new();
    for path in &args.cells {
        let name = path.file_stem().map_or_else(
            || path.display().to_string(),
            |s| s.to_string_lossy().into_owned(),
        );
        cells.push((name, Cell::from_file(path)?));
    }
    let mut list = variants(&cell, args.study.k, &cells);
    if let Some(words) = &args.only {
        list.retain(|v| {
            v.factor == "baseline" || words.iter().any(|w| v.label().contains(w.as_str()))
        });
    }
    let options = AblationOptions {
        manifest: args.manifest.clone(),
        trials: args.study.trials,
        objects: args.study.objects.clone(),
        threads: args.study.threads,
        seed: args.seed,
        scratch: args.study.out.clone(),
    };
    let note = |line: &str| regrasp_pipeline::outln!("ablations: {line}");
    let runs = run_ablations(&options, list, &note).context("the ablations")?;
    let mut code = 0;
    let mut written = Vec::new();
    let dir = args.study.out.join(&args.name);
    for (i, r) in runs.iter().enumerate() {
        for (name, b) in &r.builds {
            if let Err(e) = b {
                eprintln!(
                    "ablations: error: {}: {name} could not be built: {e}",
                    r.variant.label()
                );
                code = 1;
            }
        }
        let failed = r.rows.iter().filter(|x| x.found && !x.checked_ok).count();
        if failed > 0 {
            eprintln!(
                "ablations: error: {}: {failed} found plans failed the independent checker",
                r.variant.label()
            );
            code = 1;
        }
        let params = BTreeMap::from([
            ("variant".to_string(), r.variant.label()),
            ("trials".to_string(), args.study.trials.to_string()),
            ("seed".to_string(), args.seed.to_string()),
            ("k".to_string(), r.variant.k.to_string()),
            ("manifest".to_string(), args.manifest.display().to_string()),
            (
                "cell".to_string(),
                r.variant.cell.path.display().to_string(),
            ),
        ]);
        let objects: Vec<&str> = r.builds.iter().map(|(o, _)| o.as_str()).collect();
        let provenance = Provenance {
            schema: TRIALS.name.into(),
            schema_version: TRIALS.version,
            object: objects.join(","),
            mesh_sha256: String::new(),
            params,
            upstream: BTreeMap::new(),
        };
        let path = dir.join(format!("{i:02}_{}.{}", r.variant.slug(), "parquet"));
        write_artifact(&path, &TRIALS, &trials_table(&r.rows), &provenance)?;
        written.push(path);
    }
    let objects: Vec<String> = runs
        .first()
        .map(|r| r.builds.iter().map(|(o, _)| o.clone()).collect())
        .unwrap_or_default();
    let command = std::env::args()
        .map(|a| if a.contains(' ') { format!("'{a}'") } else { a })
        .collect::<Vec<_>>()
        .join(" ");
    let text = report::markdown(
        &args.title,
        &format!("{}_success", args.name),
        &runs,
        &objects,
        args.study.trials,
        args.seed,
        &command,
    );
    let png = plot::load_font(&args.font);
    if let Err(e) = &png {
        eprintln!("ablations: error: {e} (the SVG figure is written)");
        code = 1;
    }
    let stem = format!("{}_success", args.name);
    written.extend(plot::write_figure(
        &args.study.out,
        &stem,
        &report::figure("Success per variant", &runs),
        png.is_ok(),
    )?);
    let path = args.study.out.join(format!("{}.md", args.name));
    regrasp_report::render::write_atomic(&path, text.as_bytes())
        .with_context(|| path.display().to_string())?;
    written.push(path);
    regrasp_pipeline::stage::clean_stale_temps("ablations", &written)?;
    for f in &written {
        regrasp_pipeline::outln!("ablations: wrote {}", f.display());
    }
    let trials: usize = runs.iter().map(|r| r.rows.len()).sum();
    regrasp_pipeline::outln!(
        "ablations: {} variants, {trials} trials in {:.1} s",
        runs.len(),
        started.elapsed().as_secs_f64()
    );
    Ok(code)
}
