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
    /// Worker threads (0: one per core). The output does not depend on it.
    #[arg(long, default_value_t = 0)]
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
        rayon::ThreadPoolBuilder::new().num_threads(self.threads).build_global()?;
        Ok(())
    }
}

/// Parses `name=value` parameter overrides.
pub fn parse_param(s: &str) -> Result<(String, String), String> {
    let (k, v) = s.split_once('=').ok_or_else(|| format!("`{s}`: expected name=value"))?;
    Ok((k.trim().to_string(), v.trim().to_string()))
}
