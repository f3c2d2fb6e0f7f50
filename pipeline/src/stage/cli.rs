//! The command-line options every stage binary shares.

use crate::assets::{Manifest, ObjectEntry};
use std::path::PathBuf;

/// Options shared by the stage binaries.
#[derive(Clone, Debug, clap::Args)]
pub struct CommonArgs {
    /// The object manifest; mesh paths in it are relative to its folder.
    #[arg(long, default_value = "assets/objects.toml")]
    pub manifest: PathBuf,
    /// The data folder: artifacts go to <data>/<object>/.
    #[arg(long, default_value = "data")]
    pub data: PathBuf,
    /// Run only this object.
    #[arg(long, value_name = "NAME")]
    pub only: Option<String>,
    /// Worker threads (0: one per core; at most 256). The output does not depend on it.
    #[arg(long, default_value_t = 0, value_parser = parse_threads)]
    pub threads: usize,
}

impl CommonArgs {
    /// Reads the manifest and selects the objects to run: all of them (generated or brought as a
    /// mesh), or the one named by `--only`.
    pub fn objects(&self) -> anyhow::Result<Vec<ObjectEntry>> {
        let manifest = Manifest::from_file(&self.manifest)?;
        match &self.only {
            None => Ok(manifest.objects().to_vec()),
            Some(name) => match manifest.get(name) {
                Some(e) => Ok(vec![e.clone()]),
                None => anyhow::bail!("{}: no object named `{name}`", self.manifest.display()),
            },
        }
    }

    /// Sets up the rayon pool with the requested thread count.
    pub fn init_threads(&self) -> anyhow::Result<()> {
        rayon::ThreadPoolBuilder::new()
            .num_threads(self.threads)
            .build_global()?;
        Ok(())
    }
}

/// The most worker threads a stage accepts: far above any machine this runs on, and low enough
/// that a typo (`--threads 10000`) is a usage error instead of minutes of thread start-up.
pub const MAX_THREADS: usize = 256;

/// Parses `--threads`: 0 (one per core) to [`MAX_THREADS`].
pub fn parse_threads(s: &str) -> Result<usize, String> {
    let n: usize = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}`: not a whole number"))?;
    if n > MAX_THREADS {
        return Err(format!(
            "{n} threads: at most {MAX_THREADS} (0: one per core)"
        ));
    }
    Ok(n)
}

/// A usage error found after argument parsing (a `--param` that is unknown, not a number or out
/// of range; a bad `--ks`): exit code 2, like clap's own.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct UsageError(pub String);

/// Wraps an error as a [`UsageError`].
pub fn usage(e: impl std::fmt::Display) -> anyhow::Error {
    anyhow::Error::new(UsageError(e.to_string()))
}

/// Parses `name=value` parameter overrides.
pub fn parse_param(s: &str) -> Result<(String, String), String> {
    let (k, v) = s
        .split_once('=')
        .ok_or_else(|| format!("`{s}`: expected name=value"))?;
    Ok((k.trim().to_string(), v.trim().to_string()))
}

/// The options of a stage that reads the cell description and takes parameter overrides.
#[derive(Clone, Debug, clap::Args)]
pub struct CellStageArgs {
    #[command(flatten)]
    #[allow(missing_docs)]
    pub common: CommonArgs,
    /// The cell description (robot, gripper, table and station).
    #[arg(long, default_value = "assets/cells/default.toml")]
    pub cell: PathBuf,
    /// Override a parameter: --param name=value (repeatable; see the list below).
    #[arg(long = "param", value_parser = parse_param)]
    pub params: Vec<(String, String)>,
}

impl CellStageArgs {
    /// Parses the command line of a stage binary (exiting with clap's message and code 2 on a
    /// usage error): `about` is its help's first line, `decls` its parameters, listed after the
    /// options.
    pub fn parse(about: &'static str, decls: &[crate::params::ParamDecl]) -> CellStageArgs {
        use clap::{Args, FromArgMatches};
        let command = CellStageArgs::augment_args(clap::Command::new(env!("CARGO_PKG_NAME")))
            .version(env!("CARGO_PKG_VERSION"))
            .about(about)
            .after_help(crate::params::help(decls));
        let matches = command.get_matches();
        CellStageArgs::from_arg_matches(&matches).unwrap_or_else(|e| e.exit())
    }

    /// The stage's configuration from these options (see [`super::Config::new`]).
    pub fn config<P: crate::params::StageParams>(
        &self,
        stage: &'static str,
    ) -> anyhow::Result<super::Config<P>> {
        super::Config::new(stage, &self.common, Some(&self.cell), &self.params)
    }
}

/// The process exit code of a stage binary: its own code on success; after printing the error
/// (its whole chain) with the stage's name, 2 for a usage error ([`UsageError`], like clap's) and
/// 1 when configuration or inputs were refused.
pub fn exit_code(stage: &str, result: anyhow::Result<u8>) -> std::process::ExitCode {
    match result {
        Ok(code) => std::process::ExitCode::from(code),
        Err(e) => {
            eprintln!("{stage}: error: {}", error_text(&e));
            std::process::ExitCode::from(if e.downcast_ref::<UsageError>().is_some() {
                2
            } else {
                1
            })
        }
    }
}

/// The process exit code of a study binary (`experiment`, `ablations`): its own code on success
/// (0, or 1 when a found plan failed the checker); after printing the error (its whole chain) with
/// the binary's name, 2 for anything that stopped it before results (arguments, configuration,
/// database, manifest).
pub fn study_exit_code(name: &str, result: anyhow::Result<u8>) -> std::process::ExitCode {
    match result {
        Ok(code) => std::process::ExitCode::from(code),
        Err(e) => {
            eprintln!("{name}: error: {}", error_text(&e));
            std::process::ExitCode::from(2)
        }
    }
}

/// An error with its chain of causes, `: `-separated, leaving out a cause whose text the message
/// so far already holds (many errors of the project print their source in their own message, as
/// `<file>: cannot read: <cause>`, and also return it as their source).
pub fn error_text(e: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in e.chain() {
        let part = cause.to_string();
        if text.is_empty() {
            text = part;
        } else if !text.contains(&part) {
            text = format!("{text}: {part}");
        }
    }
    text
}

/// An upstream artifact as read: a missing file says which stage to run first (`make <stage>`);
/// any other failure (unreadable, corrupt, stale) keeps its own message, which names the file.
pub fn upstream<T>(
    result: Result<T, crate::artifacts::ArtifactError>,
    stage: &str,
) -> anyhow::Result<T> {
    match result {
        Err(crate::artifacts::ArtifactError::Io { path, source })
            if source.kind() == std::io::ErrorKind::NotFound =>
        {
            anyhow::bail!("{}: missing; run `make {stage}` first", path.display())
        }
        r => Ok(r?),
    }
}

#[cfg(test)]
mod error_text_tests {
    use super::error_text;
    use anyhow::Context;

    #[test]
    fn a_cause_already_in_the_message_is_printed_once_and_others_are_kept() {
        let io = std::io::Error::new(std::io::ErrorKind::NotFound, "no such file");
        let e = crate::assets::ManifestError::Io {
            path: "m.toml".into(),
            source: io,
        };
        let text = error_text(&anyhow::Error::new(e).context("the ablations"));
        assert_eq!(text, "the ablations: m.toml: cannot read: no such file");
        let plain: anyhow::Result<()> = Err(anyhow::anyhow!("inner")).context("outer");
        assert_eq!(error_text(&plain.unwrap_err()), "outer: inner");
    }
}
