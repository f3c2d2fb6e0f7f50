//! `assets`: writes the STL mesh of every manifest entry that has a parametric shape. `make assets`
//! runs it once per committed manifest (`assets/objects.toml`, `assets/catalogue.toml`).
//!
//! `assets --generate N --seed S --out DIR` instead draws a catalogue of N parts from the shapes
//! (`regrasp_pipeline::assets::generated`) and writes `DIR/manifest.toml` and the meshes
//! `DIR/meshes/<name>.stl`; the same N and seed write the same bytes.
//!
//! One line per object (triangles, volume, bounding box); a failed object is reported and the
//! others are still written; the exit code is 1 when any failed, 2 for bad arguments.

use anyhow::Context;
use clap::Parser;
use regrasp_pipeline::artifacts::write_bytes_atomic;
use regrasp_pipeline::assets::generated::{generate_parts, manifest_text, MAX_PARTS};
use regrasp_pipeline::assets::{generate, select, Manifest, ObjectEntry};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Write the generated parts of a manifest (the paper's objects, the catalogue) as binary STL,
/// or generate a catalogue of N parts with a seed (--generate).
#[derive(Parser)]
#[command(version)]
struct Args {
    /// The object manifest; mesh paths in it are relative to its folder.
    #[arg(
        long,
        default_value = "assets/objects.toml",
        conflicts_with = "generate"
    )]
    manifest: PathBuf,
    /// Generate only this object.
    #[arg(long, value_name = "NAME")]
    only: Option<String>,
    /// Draw a catalogue of N parts from the parametric shapes (1 to 99999), sized for the 2F-85,
    /// and write it to --out.
    #[arg(long, value_name = "N", requires = "out", value_parser = parse_count)]
    generate: Option<usize>,
    /// The catalogue's seed (with --generate).
    #[arg(long, default_value_t = 1, requires = "generate")]
    seed: u64,
    /// The folder of the generated catalogue: manifest.toml and meshes/ (with --generate).
    #[arg(long, requires = "generate")]
    out: Option<PathBuf>,
}

/// Parses `--generate`: 1 to [`MAX_PARTS`].
fn parse_count(s: &str) -> Result<usize, String> {
    let n: usize = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}`: not a whole number"))?;
    if n == 0 || n > MAX_PARTS {
        return Err(format!("{n} parts: must be 1 to {MAX_PARTS}"));
    }
    Ok(n)
}

/// Writes the manifest of the generated catalogue and returns it as parsed back.
fn write_catalogue(n: usize, seed: u64, out: &Path) -> anyhow::Result<Manifest> {
    let parts = generate_parts(n, seed);
    let header = [
        format!("A generated catalogue: `assets --generate {n} --seed {seed}`; do not edit (rerun it)."),
        "Parts drawn from the parametric shapes for the Robotiq 2F-85 (regrasp_pipeline::assets::generated);".into(),
        "dimensions in mm; meshes written beside it under meshes/, binary STL in millimetres.".into(),
    ];
    let text = manifest_text(&parts, "meshes", &header);
    let path = out.join("manifest.toml");
    // Parsed before it is written: a generated manifest the parser refuses is a bug, caught here.
    let manifest = Manifest::parse(&path, &text)
        .with_context(|| format!("the generated manifest of seed {seed} is refused"))?;
    write_bytes_atomic(&path, text.as_bytes())
        .with_context(|| format!("{}: cannot write", path.display()))?;
    regrasp_pipeline::outln!("assets: wrote {} ({n} parts, seed {seed})", path.display());
    Ok(manifest)
}

fn run(args: &Args) -> anyhow::Result<bool> {
    let manifest = match (args.generate, &args.out) {
        (Some(n), Some(out)) => write_catalogue(n, args.seed, out)?,
        _ => Manifest::from_file(&args.manifest)?,
    };
    let entries: Vec<&ObjectEntry> = select(&manifest, args.only.as_deref())?;
    let mut ok = true;
    for entry in entries {
        match generate(entry).with_context(|| format!("generating `{}`", entry.name)) {
            Ok(g) => {
                let (lo, hi) = g.aabb;
                let size = (hi - lo) * 1e3;
                regrasp_pipeline::outln!(
                    "{:<14} {:>6} triangles {:>6} vertices {:>9.3} cm³  bbox {:.2} x {:.2} x {:.2} mm  -> {}",
                    g.name,
                    g.triangles,
                    g.vertices,
                    g.volume * 1e6,
                    size.x,
                    size.y,
                    size.z,
                    g.path.display()
                );
            }
            Err(e) => {
                eprintln!("error: {e:#}");
                ok = false;
            }
        }
    }
    Ok(ok)
}

fn main() -> ExitCode {
    match run(&Args::parse()) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("error: {}", regrasp_pipeline::stage::error_text(&e));
            ExitCode::FAILURE
        }
    }
}
