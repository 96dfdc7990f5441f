//! The manifest of a submission (`manifest.json` in its folder): the
//! pipeline, its plan hash, the shared cache, the units with the expanded
//! ids of their instances, and how they were cut into job arrays. Tasks
//! read it to find their unit and refuse to run when the pipeline has
//! changed since it was written; `frostrock status` reads it back.
//!
//! The job ids that `sbatch` gave are written apart, in `jobs.json`, so the
//! manifest stays as it was when the scripts that name it were made.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::units::plan_hash;
use crate::error::AppError;
use crate::pipeline::Plan;

/// The value of [`Manifest::format`].
pub const FORMAT: &str = "frostrock-slurm-manifest-1";

/// One unit as recorded.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UnitEntry {
    /// Unit number.
    pub unit: usize,
    /// The axis values it covers.
    pub axes: serde_json::Map<String, serde_json::Value>,
    /// Expanded ids of its instances, in plan order.
    pub instances: Vec<String>,
    /// Whether all its entries were in the cache at submission (then no task runs it).
    pub cached_at_submit: bool,
}

/// One `sbatch --array` job: its tasks run units `offset + task id`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ArrayChunk {
    /// Added to `SLURM_ARRAY_TASK_ID` to give the unit.
    pub offset: usize,
    /// Array task ids (each below the cluster's MaxArraySize).
    pub tasks: Vec<usize>,
    /// Its script's file name in the submission folder.
    pub script: String,
}

/// A submission.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// [`FORMAT`].
    pub format: String,
    /// Absolute path of the pipeline file.
    pub pipeline: PathBuf,
    /// The pipeline's name.
    pub pipeline_name: String,
    /// The pipeline file's preset the plan was made with (`--preset`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
    /// [`plan_hash`] of the plan the units were cut from.
    pub plan_hash: String,
    /// Absolute path of the shared cache.
    pub cache: PathBuf,
    /// Absolute folder under which the final job writes `runs/<name>/<run id>/`.
    pub out: PathBuf,
    /// The submission folder (holds this manifest).
    pub dir: PathBuf,
    /// When it was written, ms since the Unix epoch.
    pub created_unix_ms: u64,
    /// MaxArraySize the arrays were cut for.
    pub max_array_size: usize,
    /// Every unit of the plan.
    pub units: Vec<UnitEntry>,
    /// Expanded ids of the fan-in side (run by the final job).
    pub fan_in: Vec<String>,
    /// The array jobs (none when every unit was cached already).
    pub arrays: Vec<ArrayChunk>,
}

/// The job ids a submission got.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Jobs {
    /// (job id, offset) of each array job, in the order of [`Manifest::arrays`].
    pub arrays: Vec<(String, usize)>,
    /// The final job's id.
    pub final_job: Option<String>,
}

impl Manifest {
    /// Read a manifest: `path` is the file or the submission folder.
    pub fn read(path: &Path) -> Result<Manifest, AppError> {
        let file = manifest_file(path);
        let bytes = std::fs::read(&file).map_err(|e| {
            AppError::BadInput(format!("cannot read the manifest {}: {e}", file.display()))
        })?;
        let m: Manifest = serde_json::from_slice(&bytes).map_err(|e| {
            AppError::BadInput(format!(
                "{} is not a frostrock manifest: {e}",
                file.display()
            ))
        })?;
        if m.format != FORMAT {
            return Err(AppError::BadInput(format!(
                "{}: manifest format `{}`, this frostrock reads `{FORMAT}`",
                file.display(),
                m.format
            )));
        }
        Ok(m)
    }

    /// Write it into its folder (atomically).
    pub fn write(&self) -> Result<PathBuf, AppError> {
        let file = self.dir.join("manifest.json");
        let bytes = serde_json::to_vec_pretty(self).map_err(|e| AppError::Failed(e.to_string()))?;
        crate::cache::write_atomic(&file, &bytes)
            .map_err(|e| AppError::Failed(format!("cannot write {}: {e}", file.display())))?;
        Ok(file)
    }

    /// An error unless `plan` is the plan this manifest was made of.
    pub fn check_plan(&self, plan: &Plan) -> Result<(), AppError> {
        let now = plan_hash(plan);
        if now != self.plan_hash {
            return Err(AppError::BadInput(format!(
                "the pipeline {} changed since it was submitted (plan hash {} in {}, {} now): submit it again",
                self.pipeline.display(),
                short(&self.plan_hash),
                self.dir.join("manifest.json").display(),
                short(&now)
            )));
        }
        Ok(())
    }

    /// Plan indices of unit `unit`'s instances (after [`Manifest::check_plan`]).
    pub fn unit_instances(&self, plan: &Plan, unit: usize) -> Result<BTreeSet<usize>, AppError> {
        self.check_plan(plan)?;
        let entry = self.units.iter().find(|u| u.unit == unit).ok_or_else(|| {
            AppError::BadInput(format!(
                "--unit {unit}: the manifest has units 0 to {}",
                self.units.len().saturating_sub(1)
            ))
        })?;
        entry
            .instances
            .iter()
            .map(|id| {
                plan.instances
                    .iter()
                    .position(|i| i.id == *id)
                    .ok_or_else(|| {
                        AppError::BadInput(format!(
                            "the manifest names node {id}, which the plan lacks"
                        ))
                    })
            })
            .collect()
    }

    /// Read `jobs.json` of the submission (empty when nothing was submitted).
    pub fn jobs(&self) -> Jobs {
        std::fs::read(self.dir.join("jobs.json"))
            .ok()
            .and_then(|b| serde_json::from_slice(&b).ok())
            .unwrap_or_default()
    }
}

/// The manifest file of a path naming it or its folder.
pub fn manifest_file(path: &Path) -> PathBuf {
    if path.is_dir() {
        path.join("manifest.json")
    } else {
        path.to_path_buf()
    }
}

fn short(h: &str) -> &str {
    &h[..12.min(h.len())]
}
