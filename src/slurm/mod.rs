//! Scale-out on a Slurm cluster: a pipeline's matrix as one job array over
//! a shared content cache, with the fan-in nodes in a dependent job.
//!
//! `frostrock submit PIPELINE --slurm` splits the expanded plan into
//! independent units ([`units`]), writes a [`manifest`] and the scripts
//! ([`scripts`]) into `runs/<name>/submit-<id>/`, and submits them
//! ([`submit`]): an `sbatch --array` job (cut into several below the
//! cluster's MaxArraySize, [`scontrol`]) whose task K runs
//! `frostrock run PIPELINE --unit K --manifest ...`, then a final job,
//! `afterok` on the arrays, that runs the whole pipeline (all cache hits but
//! the fan-in nodes), writing the run's log and report, and an [`index`] of
//! the task logs. `frostrock status` ([`status`]) tells which units are
//! done, running or failed, from the cache and from `squeue`/`sacct`
//! ([`queue`]).
//!
//! Safety with many writers rests on the cache: entries are published by
//! rename, metadata last; an entry is computed under its lock
//! ([`crate::cache::EntryLock`]), so tasks sharing an upstream node compute
//! it once; a task that dies leaves no entry, and submitting again runs only
//! the units whose entries are missing.

use std::collections::BTreeSet;
use std::path::Path;

use crate::adapters::Registry;
use crate::cache::Cache;
use crate::error::AppError;
use crate::exec;
use crate::pipeline::Plan;
use crate::run::{RunOptions, RunSummary};

pub mod index;
pub mod manifest;
pub mod queue;
pub mod scontrol;
pub mod scripts;
pub mod status;
pub mod submit;
#[cfg(test)]
mod testplan;
#[cfg(test)]
mod tests_submit;
pub mod units;

pub use manifest::Manifest;

/// `frostrock run PIPELINE --unit K [--manifest M]` (a job-array task) and
/// `frostrock run PIPELINE --manifest M` (the final job): the plan's
/// [`selection`] run by [`crate::run::run_plan`]; the final job then writes
/// the [`index`] of the task logs.
pub fn run_task(
    path: &Path,
    registry: &Registry,
    opts: &RunOptions,
    unit: Option<usize>,
    manifest: Option<&Path>,
) -> Result<RunSummary, AppError> {
    let plan = crate::run::load_plan_with(path, registry, &opts.limits, opts.preset.as_deref())?;
    let selection = selection(&plan, unit, manifest)?;
    let mut summary = crate::run::run_plan(path, plan, selection.as_ref(), opts)?;
    if let (Some(m), None) = (manifest, unit) {
        let more = index::write(m, &summary)?;
        summary.warnings.extend(more);
    }
    Ok(summary)
}

/// The instances `frostrock run --unit K [--manifest M]` runs: unit K of
/// the manifest (checked against the plan's hash), or of the plan's own
/// split when no manifest is named; `None` (everything) without `--unit`.
/// A manifest without `--unit` (the final job) is checked all the same.
pub fn selection(
    plan: &Plan,
    unit: Option<usize>,
    manifest: Option<&Path>,
) -> Result<Option<BTreeSet<usize>>, AppError> {
    let m = manifest.map(Manifest::read).transpose()?;
    match (unit, m) {
        (None, None) => Ok(None),
        (None, Some(m)) => m.check_plan(plan).map(|_| None),
        (Some(k), Some(m)) => m.unit_instances(plan, k).map(Some),
        (Some(k), None) => {
            let split = units::split(plan);
            match split.units.get(k) {
                Some(u) => Ok(Some(u.instances.iter().copied().collect())),
                None => Err(AppError::BadInput(format!(
                    "--unit {k}: the pipeline splits into units 0 to {}",
                    split.units.len().saturating_sub(1)
                ))),
            }
        }
    }
}

/// The output hash of every instance whose entry is in the cache (and whose
/// inputs' entries are, so that its key is known), in plan order.
pub fn cached_hashes(plan: &Plan, cache: &Cache) -> Vec<Option<String>> {
    let mut hashes: Vec<Option<String>> = vec![None; plan.instances.len()];
    for (i, inst) in plan.instances.iter().enumerate() {
        let key = exec::key_of(plan, inst, &|j| hashes[j].clone());
        hashes[i] = key.and_then(|k| cache.meta(&k)).map(|m| m.hash);
    }
    hashes
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exec::{execute, execute_only, ExecOptions, Status};

    const SWEEP: &str = "name = \"t\"\n[matrix]\na = [1, 2, 3]\n[node.base]\nstage = \"test.const\"\nvalue = 7\n[node.src]\nstage = \"test.const\"\nvalue = \"$a\"\n[node.twice]\nstage = \"test.scale\"\ninputs = { x = \"src\" }\nfactor = 2\n[node.total]\nstage = \"test.sum\"\ninputs = { xs = { from = \"twice\", over = [\"a\"] } }\n";

    #[test]
    fn a_unit_runs_alone_and_the_whole_run_then_computes_only_the_rest() {
        let plan = testplan::plan_of(SWEEP);
        let dir = std::env::temp_dir().join(format!("frostrock-slurm-unit-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let cache = Cache::new(&dir);
        let opts = ExecOptions {
            use_cache: true,
            ..Default::default()
        };
        let sel = selection(&plan, Some(1), None).unwrap().unwrap();
        let ids = |f: &dyn Fn(&Status) -> bool, r: &[crate::exec::NodeResult]| {
            r.iter()
                .filter(|x| f(&x.status))
                .map(|x| plan.instances[x.index].id.clone())
                .collect::<Vec<_>>()
        };
        let r = execute_only(&plan, &cache, &opts, Some(&sel), &());
        assert_eq!(
            ids(&|s| *s == Status::Miss, &r),
            ["base", "src[a=2]", "twice[a=2]"]
        );
        assert_eq!(
            ids(&|s| *s == Status::NotSelected, &r).len(),
            plan.instances.len() - 3
        );
        assert!(selection(&plan, Some(3), None).is_err(), "3 units: 0 to 2");
        let hashes = cached_hashes(&plan, &cache);
        assert_eq!(hashes.iter().filter(|h| h.is_some()).count(), 3);
        let all = execute(&plan, &cache, &opts, &());
        assert_eq!(
            ids(&|s| *s == Status::Hit, &all),
            ["base", "src[a=2]", "twice[a=2]"]
        );
        let total = all
            .last()
            .unwrap()
            .output
            .as_ref()
            .unwrap()
            .decode::<crate::adapters::testkit::Sum>()
            .unwrap();
        assert_eq!(total.total, 12.0);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
