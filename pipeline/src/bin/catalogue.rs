//! `catalogue`: writes the catalogue database of a sharded catalogue (`<shared>/catalogue.sqlite`)
//! from the cluster driver's report (`pipeline/cluster/`): every part of the manifest with its
//! shard, mesh hash, status, failing stage and error, and stage wall times, plus each built
//! shard's `graph_complexity` rows (schema: `regrasp_query::store::catalogue`).
//!
//! The parts are the report's, in manifest order; one whose shard cannot be read is written as
//! failed (stage `catalogue`), and the others are still listed. Exit codes: 0 written (whatever the parts' status); 1 the manifest,
//! the report or the output could not be read or written; 2 bad arguments.

use anyhow::Context;
use clap::Parser;
use regrasp_pipeline::assets::Manifest;
use regrasp_pipeline::catalogue::{write_catalogue, PartRecord};
use regrasp_pipeline::stage::load_object;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::ExitCode;

/// Write the catalogue database of a sharded catalogue from the cluster driver's report.
#[derive(Parser)]
#[command(version)]
struct Args {
    /// The catalogue's manifest (the parts' meshes; their order).
    #[arg(long)]
    manifest: PathBuf,
    /// The driver's JSON report: {"parts": [{"name", "status", "shard", "failed_stage",
    /// "exit_code", "error", "wall_s": {stage: seconds}, "attempts"}], ...}.
    #[arg(long)]
    report: PathBuf,
    /// The catalogue database to write (atomically); shards resolve against its folder.
    #[arg(long)]
    out: PathBuf,
    /// A `meta` entry to record: --meta key=value (repeatable).
    #[arg(long = "meta", value_parser = regrasp_pipeline::stage::parse_param)]
    meta: Vec<(String, String)>,
}

#[derive(serde::Deserialize)]
struct Report {
    parts: Vec<PartRecord>,
}

fn run(args: &Args) -> anyhow::Result<()> {
    let manifest = Manifest::from_file(&args.manifest)?;
    let text = std::fs::read_to_string(&args.report)
        .with_context(|| format!("{}: cannot read", args.report.display()))?;
    let report: Report = serde_json::from_str(&text)
        .with_context(|| format!("{}: not a driver report", args.report.display()))?;
    let mut by_name: BTreeMap<String, PartRecord> = BTreeMap::new();
    for p in report.parts {
        if manifest.get(&p.name).is_none() {
            anyhow::bail!(
                "{}: part `{}` is not in {}",
                args.report.display(),
                p.name,
                args.manifest.display()
            );
        }
        by_name.insert(p.name.clone(), p);
    }
    // The report's parts, in manifest order (a driver run with --only lists only those).
    let mut parts = Vec::with_capacity(by_name.len());
    for entry in manifest.objects() {
        let Some(mut p) = by_name.remove(&entry.name) else {
            continue;
        };
        if p.mesh_sha256.is_none() {
            // The hash every artifact records; a mesh that does not load has none (its error is
            // the failed grasps stage's).
            p.mesh_sha256 = load_object(entry).ok().map(|o| o.mesh_sha256);
        }
        parts.push(p);
    }
    let mut meta: BTreeMap<String, String> = args.meta.iter().cloned().collect();
    meta.insert("manifest".into(), args.manifest.display().to_string());
    let written = write_catalogue(&args.out, &parts, &meta)?;
    regrasp_pipeline::outln!(
        "catalogue: wrote {}: {} parts, {} ok, {} failed, {} graph_complexity rows",
        args.out.display(),
        written.parts,
        written.ok,
        written.failed.len(),
        written.complexity_rows
    );
    for (name, stage, error) in &written.failed {
        regrasp_pipeline::outln!("catalogue: failed {name} ({stage}): {error}");
    }
    Ok(())
}

fn main() -> ExitCode {
    match run(&Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!(
                "catalogue: error: {}",
                regrasp_pipeline::stage::error_text(&e)
            );
            ExitCode::FAILURE
        }
    }
}
