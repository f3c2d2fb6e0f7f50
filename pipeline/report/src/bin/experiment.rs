//! `experiment`: the paper's study on `regrasp.sqlite` — success per object and support set,
//! success against k, build and search times, graph complexity — to `<out>/trials.parquet`,
//! `<out>/report.md` and the figures (SVG and PNG).
//!
//! Exit codes: 0 done and every found plan passed the independent checker; 1 a found plan failed
//! the checker, or the PNG font is missing (everything else, the SVGs included, is written); 2 bad
//! arguments, configuration or database.

use anyhow::Context;
use clap::Parser;
use indicatif::{ProgressBar, ProgressStyle};
use regrasp_query::support::SupportSet;
use regrasp_report::cli::StudyFlags;
use regrasp_report::experiment::report::{k_label, pct};
use regrasp_report::experiment::stats::{median_mean, tally};
use regrasp_report::experiment::trials::DEFAULT_SEED;
use regrasp_report::experiment::{plot, run_study, write_outputs, Options, Progress, Study};
use std::path::PathBuf;
use std::process::ExitCode;

/// Run the paper's support comparison and k sweep on the regrasp database and write the report.
#[derive(Parser)]
#[command(version)]
struct Args {
    // The shared study flags (output folder, trials, objects, threads, k).
    #[command(flatten)]
    study: StudyFlags,
    /// The cell description the database was built for.
    #[arg(long, default_value = "assets/cells/default.toml")]
    cell: PathBuf,
    /// The regrasp database (`make graph` writes it).
    #[arg(long, default_value = "data/regrasp.sqlite")]
    db: PathBuf,
    /// Base seed of the tasks.
    #[arg(long, default_value_t = DEFAULT_SEED)]
    seed: u64,
    /// Trials per grid square at k = all in the sweep (the first of each square; a query with
    /// every grasp takes tens of milliseconds, one at k = 24 a tenth of one; 1 to --trials).
    #[arg(long, default_value_t = 1)]
    all_trials: u32,
    /// Skip the k sweep of plane+gripper.
    #[arg(long)]
    no_sweep: bool,
    /// Skip re-running placements, reach and graph per support to time the build (Table I).
    #[arg(long)]
    skip_build_times: bool,
    /// The object manifest (for the build times).
    #[arg(long, default_value = "assets/objects.toml")]
    manifest: PathBuf,
    /// The data folder with each object's grasps and clusters (for the build times).
    #[arg(long, default_value = "data")]
    data: PathBuf,
    /// The TrueType font of the PNG figures' text.
    #[arg(long, default_value = plot::DEFAULT_FONT)]
    font: PathBuf,
}

/// The progress bar and the per-configuration lines above it.
struct Bar(ProgressBar);

impl Progress for Bar {
    fn start(&self, total: u64) {
        self.0.set_length(total);
        self.0.reset_elapsed();
    }
    fn tick(&self) {
        self.0.inc(1);
    }
    fn note(&self, line: &str) {
        // A hidden bar (output not a terminal) prints nothing, not even its lines.
        if self.0.is_hidden() {
            regrasp_pipeline::outln!("experiment: {line}");
        } else {
            self.0.println(format!("experiment: {line}"));
        }
    }
}

fn main() -> ExitCode {
    regrasp_pipeline::stage::study_exit_code("experiment", run(&Args::parse()))
}

fn run(args: &Args) -> anyhow::Result<u8> {
    let started = std::time::Instant::now();
    let options = Options {
        db: args.db.clone(),
        cell: args.cell.clone(),
        trials: args.study.trials,
        objects: args.study.objects.clone(),
        threads: args.study.threads,
        seed: args.seed,
        k: args.study.k,
        sweep: !args.no_sweep,
        all_trials: args.all_trials.clamp(1, args.study.trials.max(1)),
        build_inputs: (!args.skip_build_times).then(|| (args.manifest.clone(), args.data.clone())),
    };
    let bar = ProgressBar::new(0);
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} trials ({per_sec}, eta {eta})",
        )
        .context("progress bar template")?,
    );
    let study = run_study(options, &Bar(bar.clone())).context("the study")?;
    bar.finish_and_clear();
    let command = std::env::args()
        .map(|a| if a.contains(' ') { format!("'{a}'") } else { a })
        .collect::<Vec<_>>()
        .join(" ");
    let written = write_outputs(&study, &args.study.out, &args.font, &command)?;
    // Temporary files an interrupted earlier run left beside these outputs.
    regrasp_pipeline::stage::clean_stale_temps("experiment", &written.files)?;
    summary(&study);
    for f in &written.files {
        regrasp_pipeline::outln!("experiment: wrote {}", f.display());
    }
    let failed = study
        .rows
        .iter()
        .filter(|r| r.found && !r.checked_ok)
        .count();
    let found = study.rows.iter().filter(|r| r.found).count();
    regrasp_pipeline::outln!(
        "experiment: {} trials in {:.1} s ({:.1} s trials, {:.1} s build times) on {} threads; {found} plans checked, {failed} failed",
        study.rows.len(),
        started.elapsed().as_secs_f64(),
        study.trials_s,
        study.build_s,
        study.threads
    );
    let mut code = 0;
    if failed > 0 {
        eprintln!("experiment: error: {failed} found plans failed the independent checker (see report.md, Plan checks)");
        code = 1;
    }
    if let Some(e) = &written.png_error {
        eprintln!("experiment: error: {e}");
        code = 1;
    }
    Ok(code)
}

/// The terminal summary: success per object and support set, the k sweep's means, latencies.
fn summary(study: &Study) {
    let t = tally(&study.rows);
    let k = study.options.k;
    let rate = |o: &str, s: SupportSet, k: u32| {
        t.get(&(o.to_string(), s.name(), k))
            .map_or("–".to_string(), |x| pct(x.success()))
    };
    regrasp_pipeline::outln!(
        "\nsuccess rate at k = {k} ({} trials per square):",
        study.options.trials
    );
    regrasp_pipeline::out!("{:<10}", "object");
    for s in SupportSet::PAPER {
        regrasp_pipeline::out!(" {:>20}", s.name());
    }
    regrasp_pipeline::outln!();
    for o in &study.objects {
        regrasp_pipeline::out!("{o:<10}");
        for s in SupportSet::PAPER {
            regrasp_pipeline::out!(" {:>20}", rate(o, s, k));
        }
        regrasp_pipeline::outln!();
    }
    let grip = SupportSet::PAPER[2];
    if !study.ks.is_empty() {
        regrasp_pipeline::outln!("\nplane+gripper success against k (mean over objects):");
        // Ascending, with every grasp (the most) last.
        for kk in regrasp_report::experiment::report::sweep_order(study) {
            let v: Vec<f64> = study
                .objects
                .iter()
                .filter_map(|o| t.get(&(o.clone(), grip.name(), kk)))
                .map(|x| x.success())
                .collect();
            regrasp_pipeline::outln!(
                "  k = {:>3}: {}",
                k_label(kk),
                pct(v.iter().sum::<f64>() / v.len().max(1) as f64)
            );
        }
    }
    regrasp_pipeline::outln!("\nsearch time per query at k = {k} (warm cache):");
    for s in SupportSet::PAPER {
        let lat: Vec<f64> = study
            .rows
            .iter()
            .filter(|r| r.supports == s.name() && r.k == k)
            .map(|r| r.latency_us)
            .collect();
        let (m, a) = median_mean(&lat);
        regrasp_pipeline::outln!(
            "  {:<20} median {:>8.3} ms, mean {:>8.3} ms",
            s.name(),
            m / 1e3,
            a / 1e3
        );
    }
    regrasp_pipeline::outln!();
}
