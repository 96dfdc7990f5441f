//! The one trait through which the runner drives every stage kind, and the
//! typed adapter that turns a stage crate's params, inputs and pure function
//! into it.
//!
//! A stage crate knows nothing of this: [`TypedStage`] is implemented in
//! `src/adapters/*.rs`, one small adapter per kind, and [`Adapter`] lifts it
//! to the object-safe [`Stage`] the registry holds.

use std::marker::PhantomData;
use std::sync::Arc;

use frostrock_params::{ParamError, Validate};
use schemars::JsonSchema;
use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::artifact::Artifact;
use crate::report::Section;
use crate::report_ctx::ReportCtx;
pub use crate::stage_error::{ErrorKind, StageError};

/// One named input of a stage kind.
#[derive(Debug, Clone, Copy)]
pub struct InputSpec {
    /// Input name, as written in `inputs = { name = ... }`.
    pub name: &'static str,
    /// Artifact type names it accepts.
    pub types: &'static [&'static str],
    /// A fan-in: collects one upstream node across matrix axes.
    pub many: bool,
    /// May be left unconnected.
    pub optional: bool,
    /// What it is for.
    pub doc: &'static str,
}

impl InputSpec {
    /// A required input of one artifact of `types`.
    pub const fn one(
        name: &'static str,
        types: &'static [&'static str],
        doc: &'static str,
    ) -> Self {
        InputSpec {
            name,
            types,
            many: false,
            optional: false,
            doc,
        }
    }
    /// A required fan-in (one upstream node collected across matrix axes).
    pub const fn many(
        name: &'static str,
        types: &'static [&'static str],
        doc: &'static str,
    ) -> Self {
        InputSpec {
            many: true,
            ..InputSpec::one(name, types, doc)
        }
    }
    /// The same input, allowed to be left unconnected.
    pub const fn optional(self) -> Self {
        InputSpec {
            optional: true,
            ..self
        }
    }
}

/// A param problem found while checking a node: the dotted path of the
/// offending key and what is wrong with it.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamIssue {
    /// Path of the key below the node table (empty: the node as a whole).
    pub path: Vec<String>,
    /// What is wrong, with the allowed range.
    pub message: String,
}

/// Params after checking: canonical JSON (defaults filled, fixed field
/// order) and the files the node will read.
#[derive(Debug, Clone)]
pub struct Checked {
    /// Canonical params (what is hashed and logged).
    pub canonical: serde_json::Value,
    /// Paths of files the node reads, as written (relative to the pipeline file).
    pub files: Vec<FileParam>,
}

/// A file a node reads, with the key that names it.
#[derive(Debug, Clone)]
pub struct FileParam {
    /// The params key holding the path.
    pub key: &'static str,
    /// The path as written.
    pub path: String,
}

/// A file the runner read for a node.
#[derive(Debug, Clone)]
pub struct LoadedFile {
    /// The path as written in the pipeline.
    pub path: String,
    /// Its bytes.
    pub bytes: Arc<[u8]>,
    /// Their blake3 hash (computed once, however many nodes read the file).
    pub hash: blake3::Hash,
    /// Where the pipeline names it: `file:line:col (key `node.ID.KEY`)`.
    pub named_at: String,
}

/// What a stage sees of the run besides its params and inputs.
pub struct Ctx<'a> {
    /// The pipeline's seed.
    pub seed: u64,
    /// Files named by the params, in `Checked::files` order.
    pub files: &'a [LoadedFile],
    /// Cached sub-computations (e.g. calibration trials).
    pub memo: &'a dyn crate::memo::Memo,
    /// Where the running node shows progress and leaves output files and
    /// scene messages (`&()` shows and keeps nothing).
    pub sink: &'a dyn NodeSink,
}

/// What a running node may show and leave besides its artifact: a progress
/// line and step counter, output files (VTK) under the run directory, and scene messages for
/// the run log. None of it enters the artifact or the cache key, and a cache
/// hit produces none of it (the stage does not run). Every method does
/// nothing by default; `()` is the silent sink.
pub trait NodeSink: Sync {
    /// Whether progress lines are shown (callers skip formatting them when not).
    fn shows_progress(&self) -> bool {
        false
    }
    /// The node's current progress, one line (callers rate-limit it).
    fn progress(&self, _line: &str) {}
    /// The node's step counter: `done` steps of `total` (None when not
    /// known ahead; an upper bound is fine). A counter that goes back
    /// starts a new phase (the next calibration trial). Called with
    /// [`NodeSink::progress`] and rate-limited like it; the bar shows the
    /// steps and their rate, and the run's ETA uses them.
    fn steps(&self, _done: u64, _total: Option<u64>) {}
    /// The folder for this node's output files (`<run dir>/vtk/<node>`), not
    /// yet created; None when the run keeps no files.
    fn output_dir(&self) -> Option<std::path::PathBuf> {
        None
    }
    /// One `foxglove.SceneUpdate` JSON message for the node's scene topic
    /// (`/scene/<node id>` in the run log).
    fn scene(&self, _json: &[u8]) {}
    /// A problem met while writing outputs (the run lists it with its warnings).
    fn warning(&self, _message: &str) {}
    /// Wall-clock seconds a finished solver stage spent in each named phase
    /// (`stage` e.g. `dem.ucs`, `phases` e.g. `[("pairs", 12.5), ...]`). A
    /// node may report a stage several times (calibration trials); the run
    /// log sums them per stage and phase. Timings are not deterministic: they
    /// go to the log's node record only, never into an artifact or a key.
    fn phase_times(&self, _stage: &str, _phases: &[(&str, f64)]) {}
}

impl NodeSink for () {}

pub use crate::log::Series;

/// Build a series from columns of equal length (the shortest sets the row count).
pub fn series(name: &str, cols: &[(&str, &[f64])]) -> Series {
    let n = cols.iter().map(|c| c.1.len()).min().unwrap_or(0);
    Series {
        name: name.to_string(),
        columns: cols.iter().map(|c| c.0.to_string()).collect(),
        rows: (0..n)
            .map(|i| cols.iter().map(|c| c.1[i]).collect())
            .collect(),
    }
}

/// The inputs handed to a node: artifacts by input name.
pub struct Inputs<'a> {
    items: Vec<(&'a str, InputValue<'a>)>,
}

/// One input's artifacts.
pub enum InputValue<'a> {
    /// A plain edge.
    One(&'a Artifact),
    /// A fan-in: (label of the collected instance, artifact), in matrix order.
    Many(Vec<(String, &'a Artifact)>),
}

impl<'a> Inputs<'a> {
    /// Wrap input values.
    pub fn new(items: Vec<(&'a str, InputValue<'a>)>) -> Self {
        Inputs { items }
    }
    fn find(&self, name: &str) -> Option<&InputValue<'a>> {
        self.items.iter().find(|(n, _)| *n == name).map(|(_, v)| v)
    }
    /// A plain input, decoded to its type.
    pub fn one<T: DeserializeOwned + Clone + Send + Sync + 'static>(
        &self,
        name: &str,
    ) -> Result<Arc<T>, StageError> {
        match self.find(name) {
            Some(InputValue::One(a)) => a.decode::<T>(),
            _ => Err(StageError::failed(format!(
                "input `{name}` is not connected"
            ))),
        }
    }
    /// An optional plain input.
    pub fn optional<T: DeserializeOwned + Clone + Send + Sync + 'static>(
        &self,
        name: &str,
    ) -> Result<Option<Arc<T>>, StageError> {
        match self.find(name) {
            Some(InputValue::One(a)) => a.decode::<T>().map(Some),
            _ => Ok(None),
        }
    }
    /// The output hash of a connected plain input.
    pub fn hash_of(&self, name: &str) -> Option<&str> {
        match self.find(name) {
            Some(InputValue::One(a)) => Some(a.hash.as_str()),
            _ => None,
        }
    }
    /// The type name of a connected plain input.
    pub fn type_of(&self, name: &str) -> Option<&'static str> {
        match self.find(name) {
            Some(InputValue::One(a)) => Some(a.type_name),
            _ => None,
        }
    }
    /// A fan-in input, each decoded, with its labels.
    pub fn many<T: DeserializeOwned + Clone + Send + Sync + 'static>(
        &self,
        name: &str,
    ) -> Result<Vec<(String, Arc<T>)>, StageError> {
        match self.find(name) {
            Some(InputValue::Many(v)) => v
                .iter()
                .map(|(l, a)| Ok((l.clone(), a.decode::<T>()?)))
                .collect(),
            _ => Err(StageError::failed(format!(
                "input `{name}` is not a fan-in"
            ))),
        }
    }
}

/// A stage kind as the runner sees it (object safe).
pub trait Stage: Send + Sync {
    /// Kind name, e.g. `shpb.process`.
    fn kind(&self) -> &'static str;
    /// Version: changes whenever results would.
    fn version(&self) -> &'static str;
    /// One line on what it does.
    fn about(&self) -> &'static str;
    /// Its inputs.
    fn inputs(&self) -> &'static [InputSpec];
    /// Type name of its output artifact.
    fn output_type(&self) -> &'static str;
    /// Whether the pipeline seed enters its result.
    fn uses_seed(&self) -> bool;
    /// Nodes to start after: `(kind, input)` pairs, see [`TypedStage::RUNS_AFTER`].
    fn runs_after(&self) -> &'static [(&'static str, &'static str)];
    /// JSON Schema of its params.
    fn params_schema(&self) -> serde_json::Value;
    /// JSON Schema of its output artifact.
    fn output_schema(&self) -> serde_json::Value;
    /// Check raw params: decode, fill defaults, validate.
    fn check(&self, raw: &serde_json::Value) -> Result<Checked, ParamIssue>;
    /// Compute the output from checked params.
    fn run(
        &self,
        params: &serde_json::Value,
        inputs: &Inputs,
        ctx: &Ctx,
    ) -> Result<Artifact, StageError>;
    /// Time series to record, from an output.
    fn series(&self, output: &Artifact) -> Vec<Series>;
    /// Report sections for a set of this kind's outputs (id, artifact).
    fn report(&self, outputs: &[(String, &Artifact)], ctx: &dyn ReportCtx) -> Vec<Section>;
}

/// A stage kind written against its crate's types.
pub trait TypedStage: Send + Sync + 'static {
    /// Kind name.
    const KIND: &'static str;
    /// Version string; bump when results would change.
    const VERSION: &'static str;
    /// One line on what it does.
    const ABOUT: &'static str;
    /// Inputs.
    const INPUTS: &'static [InputSpec];
    /// Whether the seed enters the result.
    const USES_SEED: bool = false;
    /// `(kind, input)`: when a node of stage `kind` reading the same artifact
    /// on `input` is ready at the same time, start this one after it. For a
    /// stage whose inner runs are cached as plain nodes of `kind`
    /// ([`crate::memo`]): started together, both would compute the shared
    /// entry; started after, this one reads it. Scheduling only: keys and
    /// results stay the same.
    const RUNS_AFTER: &'static [(&'static str, &'static str)] = &[];
    /// Params type (serde with defaults and `deny_unknown_fields`), checked
    /// by its [`Validate`] impl (its schema's ranges and its rules).
    type Params: DeserializeOwned + Serialize + JsonSchema + Validate + Send + Sync;
    /// Output artifact type.
    type Output: DeserializeOwned + Serialize + JsonSchema + Clone + Send + Sync + 'static;
    /// Type name of the output artifact (what inputs match against).
    const OUTPUT: &'static str;
    /// Files the params name (key, path).
    fn files(_params: &Self::Params) -> Vec<FileParam> {
        Vec::new()
    }
    /// Compute.
    fn run(params: &Self::Params, inputs: &Inputs, ctx: &Ctx) -> Result<Self::Output, StageError>;
    /// Series to record.
    fn series(_out: &Self::Output) -> Vec<Series> {
        Vec::new()
    }
    /// Report sections for all outputs of this kind in a run, with what the
    /// report may read of the run.
    fn report(_outputs: &[(String, Arc<Self::Output>)], _ctx: &dyn ReportCtx) -> Vec<Section> {
        Vec::new()
    }
}

/// Lifts a [`TypedStage`] to a [`Stage`].
pub struct Adapter<T>(PhantomData<fn() -> T>);

impl<T> Default for Adapter<T> {
    fn default() -> Self {
        Adapter(PhantomData)
    }
}

fn path_of(e: &serde_path_to_error::Error<serde_json::Error>) -> Vec<String> {
    use serde_path_to_error::Segment;
    e.path()
        .iter()
        .filter_map(|s| match s {
            Segment::Seq { index } => Some(index.to_string()),
            Segment::Map { key } => Some(key.clone()),
            Segment::Enum { variant } => Some(variant.clone()),
            Segment::Unknown => None,
        })
        .collect()
}

impl<T: TypedStage> Stage for Adapter<T> {
    fn kind(&self) -> &'static str {
        T::KIND
    }
    fn version(&self) -> &'static str {
        T::VERSION
    }
    fn about(&self) -> &'static str {
        T::ABOUT
    }
    fn inputs(&self) -> &'static [InputSpec] {
        T::INPUTS
    }
    fn output_type(&self) -> &'static str {
        T::OUTPUT
    }
    fn uses_seed(&self) -> bool {
        T::USES_SEED
    }
    fn runs_after(&self) -> &'static [(&'static str, &'static str)] {
        T::RUNS_AFTER
    }
    fn params_schema(&self) -> serde_json::Value {
        serde_json::to_value(schemars::schema_for!(T::Params)).unwrap_or_default()
    }
    fn output_schema(&self) -> serde_json::Value {
        serde_json::to_value(schemars::schema_for!(T::Output)).unwrap_or_default()
    }
    fn check(&self, raw: &serde_json::Value) -> Result<Checked, ParamIssue> {
        let params: T::Params = serde_path_to_error::deserialize(raw).map_err(|e| {
            let mut path = path_of(&e);
            let inner = e.inner().to_string();
            // serde names an unknown field in the message, not in the path.
            if let Some(field) = inner
                .strip_prefix("unknown field `")
                .and_then(|s| s.split('`').next())
            {
                if path.last().map(String::as_str) != Some(field) {
                    path.push(field.to_string());
                }
            }
            ParamIssue {
                path,
                message: clean_serde_message(&inner),
            }
        })?;
        params.validate().map_err(issue)?;
        let files = T::files(&params);
        if let Some(f) = files.iter().find(|f| f.path.trim().is_empty()) {
            return Err(ParamIssue {
                path: vec![f.key.to_string()],
                message: "must name the file to read (relative to the pipeline file)".into(),
            });
        }
        let canonical = serde_json::to_value(&params).map_err(|e| ParamIssue {
            path: vec![],
            message: e.to_string(),
        })?;
        Ok(Checked { canonical, files })
    }
    fn run(
        &self,
        params: &serde_json::Value,
        inputs: &Inputs,
        ctx: &Ctx,
    ) -> Result<Artifact, StageError> {
        let named = |e: StageError| e.in_stage(T::KIND);
        let p: T::Params = serde_json::from_value(params.clone())
            .map_err(|e| named(StageError::failed(format!("params do not decode: {e}"))))?;
        let out = T::run(&p, inputs, ctx).map_err(named)?;
        Artifact::from_value(T::OUTPUT, out).map_err(|e| named(StageError::failed(e)))
    }
    fn series(&self, output: &Artifact) -> Vec<Series> {
        match output.decode::<T::Output>() {
            Ok(o) => T::series(&o),
            Err(_) => Vec::new(),
        }
    }
    fn report(&self, outputs: &[(String, &Artifact)], ctx: &dyn ReportCtx) -> Vec<Section> {
        let typed: Vec<(String, Arc<T::Output>)> = outputs
            .iter()
            .filter_map(|(id, a)| a.decode::<T::Output>().ok().map(|o| (id.clone(), o)))
            .collect();
        T::report(&typed, ctx)
    }
}

/// A [`ParamError`] as a node's param issue: its key (`a.b[2].c`) as the
/// path `a`, `b`, `2`, `c`.
fn issue(e: ParamError) -> ParamIssue {
    let path = e
        .field
        .split(['.', '[', ']'])
        .filter(|s| !s.is_empty())
        .map(str::to_string)
        .collect();
    ParamIssue {
        path,
        message: e.message,
    }
}

fn clean_serde_message(m: &str) -> String {
    // serde_json appends " at line 1 column 2" for its own text; our spans are better.
    match m.find(" at line ") {
        Some(i) => m[..i].to_string(),
        None => m.to_string(),
    }
}
