//! The stage driver: configuration -> checked inputs -> the stage's `run` -> artifacts written
//! with their provenance. Every stage binary goes through it, so the order of the checks, the
//! recorded inputs and the cell digests are the same for all of them:
//!
//! 1. [`Config::new`]: the cell description (when the stage has one; its digests are computed
//!    once, here), the declared parameters with the `--param` overrides, checked (a bad one is a
//!    usage error), the manifest's objects, the worker threads, and the parameters as recorded.
//! 2. [`Config::run_objects`]: per object, the stale temporary files of its outputs removed, its
//!    mesh loaded and validated, then the stage's work, which reads its inputs with
//!    [`ObjectRun::read`] (a missing file names the stage to run, a file made from another mesh
//!    is refused) and the checks of [`Input`] (made with this cell, made from that upstream
//!    artifact), runs the stage and writes with [`ObjectRun::write`].

use super::cli::{upstream, usage, CommonArgs, UsageError};
use super::objects::{check_cell, check_mesh, check_upstream, load_object, stage_of, LoadedObject};
use super::{clean_stale_temps, run_each, RunReport};
use crate::artifacts::{object_dir, write_artifact, ArtifactError, Provenance, Schema, Table};
use crate::assets::ObjectEntry;
use crate::params::{ParamDecl, StageParams};
use regrasp_query::cell::{Cell, CellDigests};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The cell a stage runs with: the description, its file and its digests.
#[derive(Clone, Debug)]
pub struct CellInput {
    /// The description.
    pub cell: Cell,
    /// The cell file given.
    pub path: PathBuf,
    /// The digests of its files, computed once.
    pub digests: CellDigests,
}

impl CellInput {
    /// Reads the cell description and its digests.
    pub fn from_file(path: &Path) -> anyhow::Result<CellInput> {
        let cell = Cell::from_file(path)?;
        let digests = cell.digests()?;
        Ok(CellInput {
            cell,
            path: path.to_path_buf(),
            digests,
        })
    }

    /// The digest recorded under `key` (one of [`CellDigests`]' keys).
    pub fn digest(&self, key: &str) -> &str {
        match key {
            CellDigests::GRIPPER_KEY => &self.digests.gripper,
            CellDigests::ROBOT_KEY => &self.digests.robot,
            CellDigests::CELL_KEY => &self.digests.cell,
            other => panic!("`{other}` is not a cell digest key"),
        }
    }
}

/// The parameters of a stage that has none (the graph stage).
#[derive(Clone, Copy, Debug, Default)]
pub struct NoParams;

impl StageParams for NoParams {
    type Error = UsageError;
    const DECLARATIONS: &'static [ParamDecl] = &[];
    fn set_param(&mut self, name: &str, _: f64) -> Result<(), UsageError> {
        Err(UsageError(format!("unknown parameter `{name}`")))
    }
    fn check(&self) -> Result<(), UsageError> {
        Ok(())
    }
    fn values(&self) -> Vec<(&'static str, f64)> {
        Vec::new()
    }
}

/// A stage's configuration, checked before any computing starts.
#[derive(Clone, Debug)]
pub struct Config<P> {
    /// The stage's name (its binary and make target), for messages.
    pub stage: &'static str,
    /// The parameters, overrides applied and checked.
    pub params: P,
    /// The objects to run.
    pub objects: Vec<ObjectEntry>,
    /// The data folder.
    pub data: PathBuf,
    /// The cell, for a stage that takes one.
    pub cell: Option<CellInput>,
    /// The inputs every artifact of the run records: the parameters and what
    /// [`Config::record`] and [`Config::record_digests`] add.
    pub recorded: BTreeMap<String, String>,
}

impl<P: StageParams> Config<P> {
    /// Reads the cell (when `cell` is given), applies `overrides` to the default parameters and
    /// checks them (an unknown name or a bad value is a usage error), selects the objects and
    /// sets up the worker threads; every error comes before any computing.
    pub fn new(
        stage: &'static str,
        common: &CommonArgs,
        cell: Option<&Path>,
        overrides: &[(String, String)],
    ) -> anyhow::Result<Config<P>> {
        let cell = cell.map(CellInput::from_file).transpose()?;
        let mut params = P::default();
        for (name, value) in parse_overrides(overrides)? {
            params.set_param(name, value).map_err(usage)?;
        }
        params.check().map_err(usage)?;
        let objects = common.objects()?;
        common.init_threads()?;
        let recorded = params
            .values()
            .into_iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        Ok(Config {
            stage,
            params,
            objects,
            data: common.data.clone(),
            cell,
            recorded,
        })
    }

    /// The cell; panics for a stage configured without one (a bug of the binary).
    pub fn cell(&self) -> &CellInput {
        self.cell
            .as_ref()
            .expect("the stage was configured with a cell")
    }

    /// Records `value` under `key` in every artifact of the run.
    pub fn record(&mut self, key: &str, value: impl ToString) {
        self.recorded.insert(key.to_string(), value.to_string());
    }

    /// Records the cell's digests under `keys` ([`CellDigests`]' keys): a later stage refuses
    /// these artifacts with other description files.
    pub fn record_digests(&mut self, keys: &[&str]) {
        for key in keys {
            let digest = self.cell().digest(key).to_string();
            self.record(key, digest);
        }
    }

    /// The object's folder, its mesh loaded and validated.
    pub fn object_run(&self, entry: &ObjectEntry) -> anyhow::Result<ObjectRun<'_, P>> {
        Ok(ObjectRun {
            config: self,
            dir: object_dir(&self.data, &entry.name),
            object: load_object(entry)?,
        })
    }

    /// Runs `work` on every object in manifest order (see the module doc), after removing the
    /// temporary files interrupted writes of its `outputs` (file names in the object's folder)
    /// left; one object's failure is reported and the others go on.
    pub fn run_objects(
        &self,
        outputs: &[String],
        mut work: impl FnMut(&ObjectRun<'_, P>) -> anyhow::Result<String>,
    ) -> RunReport {
        run_each(
            self.stage,
            &self.objects,
            |o| o.name.clone(),
            |entry| -> anyhow::Result<String> {
                let dir = object_dir(&self.data, &entry.name);
                let paths: Vec<PathBuf> = outputs.iter().map(|f| dir.join(f)).collect();
                clean_stale_temps(self.stage, &paths)?;
                work(&self.object_run(entry)?)
            },
        )
    }
}

/// The `--param` overrides as numbers; a value that is not one is a usage error naming it.
pub fn parse_overrides(overrides: &[(String, String)]) -> anyhow::Result<Vec<(&str, f64)>> {
    overrides
        .iter()
        .map(|(name, value)| {
            let v: f64 = value
                .parse()
                .map_err(|_| usage(format!("--param {name}={value}: not a number")))?;
            Ok((name.as_str(), v))
        })
        .collect()
}

/// One object of a stage's run: its folder and its loaded mesh.
#[derive(Clone, Debug)]
pub struct ObjectRun<'a, P> {
    /// The run's configuration.
    pub config: &'a Config<P>,
    /// The object's artifact folder.
    pub dir: PathBuf,
    /// The object with its validated mesh.
    pub object: LoadedObject,
}

/// An upstream artifact as read and checked against the object's mesh.
#[derive(Clone, Debug)]
pub struct Input<T> {
    /// What the reader returned.
    pub rows: T,
    /// Its provenance.
    pub provenance: Provenance,
    /// The file.
    pub path: PathBuf,
}

impl<T> Input<T> {
    /// The provenance digest (what a downstream artifact records as its upstream).
    pub fn digest(&self) -> String {
        self.provenance.digest()
    }

    /// Refuses the artifact when it was not made from `upstream` (whose schema is `name`).
    pub fn made_from<U>(&self, name: &str, upstream: &Input<U>) -> Result<(), ArtifactError> {
        check_upstream(&self.path, &self.provenance, name, &upstream.digest())
    }
}

impl<P> ObjectRun<'_, P> {
    /// The file of `schema` in the object's folder.
    pub fn path(&self, schema: &Schema) -> PathBuf {
        self.dir.join(schema.file_name())
    }

    /// Reads the upstream artifact of `schema` with `read`: a missing file says which stage to
    /// run first; one made from another mesh is refused.
    pub fn read<T>(
        &self,
        schema: &Schema,
        read: impl FnOnce(&Path) -> Result<(T, Provenance), ArtifactError>,
    ) -> anyhow::Result<Input<T>> {
        let path = self.path(schema);
        let (rows, provenance) = upstream(read(&path), stage_of(schema.name))?;
        check_mesh(&self.object, &path, &provenance)?;
        Ok(Input {
            rows,
            provenance,
            path,
        })
    }

    /// Refuses `input` when it was made with other description files than the run's cell, by
    /// the digest recorded under `key`.
    pub fn check_cell<T>(&self, input: &Input<T>, key: &str) -> Result<(), ArtifactError> {
        let cell = self.config.cell.as_ref().expect("a stage with a cell");
        check_cell(
            &input.path,
            &input.provenance,
            key,
            cell.digest(key),
            &cell.path,
        )
    }

    /// The provenance of this object's artifact of `schema`: the run's recorded inputs (or
    /// `params` when given) and the digests of the upstream artifacts it was made from.
    pub fn provenance(
        &self,
        schema: &Schema,
        params: Option<BTreeMap<String, String>>,
        upstream: &[(&str, String)],
    ) -> Provenance {
        Provenance {
            schema: schema.name.into(),
            schema_version: schema.version,
            object: self.object.entry.name.clone(),
            mesh_sha256: self.object.mesh_sha256.clone(),
            params: params.unwrap_or_else(|| self.config.recorded.clone()),
            upstream: upstream
                .iter()
                .map(|(name, digest)| (name.to_string(), digest.clone()))
                .collect(),
        }
    }

    /// Writes the object's artifact of `schema` atomically with `provenance`.
    pub fn write(
        &self,
        schema: &Schema,
        table: &Table,
        provenance: &Provenance,
    ) -> Result<(), ArtifactError> {
        write_artifact(&self.path(schema), schema, table, provenance)
    }
}
