//! `frostrock submit PIPELINE --slurm`: split, write the manifest and
//! scripts into `runs/<name>/submit-<id>/`, and submit the array job(s) and
//! the final job that depends on them (`--dry-run`: write and print them,
//! submit nothing).
//!
//! Units whose entries are all in the cache already are left out of the
//! arrays, so submitting a pipeline again after a task died runs only the
//! units that did not finish.

use std::path::{Path, PathBuf};

use super::manifest::{ArrayChunk, Jobs, Manifest, UnitEntry, FORMAT};
use super::scontrol::{self, parsable_job_id, run_tool, Limits};
use super::scripts::{array_script, final_script, SlurmOptions};
use super::units::{plan_hash, split};
use crate::adapters::Registry;
use crate::cache::{write_atomic, Cache};
use crate::clock;
use crate::error::AppError;
use crate::run::{cache_dir, load_plan_with};

/// Options of `frostrock submit`.
#[derive(Debug, Clone, Default)]
pub struct SubmitOptions {
    /// The `sbatch` settings.
    pub slurm: SlurmOptions,
    /// Write and print, submit nothing.
    pub dry_run: bool,
    /// The shared cache (default `.frostrock/cache` beside the pipeline file).
    pub cache: Option<PathBuf>,
    /// Folder under which `runs/<name>/` is made (default `.`).
    pub out: Option<PathBuf>,
    /// MaxArraySize to cut arrays for, instead of asking `scontrol`.
    pub max_array_size: Option<usize>,
    /// The pipeline file's preset to apply (`--preset`); the tasks apply it too.
    pub preset: Option<String>,
}

/// What a submission did.
#[derive(Debug, Clone)]
pub struct Submitted {
    /// The manifest as written.
    pub manifest: Manifest,
    /// The scripts: (file name, text); arrays first, the final job last.
    pub scripts: Vec<(String, String)>,
    /// The job ids (empty on a dry run).
    pub jobs: Jobs,
    /// Where MaxArraySize came from.
    pub limits: Limits,
}

fn absolute(p: &Path) -> Result<PathBuf, AppError> {
    std::fs::create_dir_all(p)
        .map_err(|e| AppError::Failed(format!("cannot create {}: {e}", p.display())))?;
    p.canonicalize()
        .map_err(|e| AppError::Failed(format!("cannot resolve {}: {e}", p.display())))
}

/// Cut the units to run into array jobs: task ids stay below `max` (Slurm
/// takes ids 0 to MaxArraySize - 1), unit = offset + task id.
pub fn chunks(units: &[usize], max: usize) -> Vec<ArrayChunk> {
    let max = max.max(1);
    let mut out: Vec<ArrayChunk> = Vec::new();
    for &u in units {
        let offset = u / max * max;
        match out.last_mut() {
            Some(c) if c.offset == offset => c.tasks.push(u - offset),
            _ => out.push(ArrayChunk {
                offset,
                tasks: vec![u - offset],
                script: format!("array-{}.sbatch", out.len()),
            }),
        }
    }
    out
}

/// Submit a pipeline.
pub fn submit(
    path: &Path,
    registry: &Registry,
    opts: &SubmitOptions,
) -> Result<Submitted, AppError> {
    opts.slurm.validate()?;
    let plan = load_plan_with(path, registry, &Default::default(), opts.preset.as_deref())?;
    let pipeline = path
        .canonicalize()
        .map_err(|e| AppError::BadInput(format!("cannot resolve {}: {e}", path.display())))?;
    let cache_path = absolute(&cache_dir(path, opts.cache.as_deref()))?;
    let out = absolute(opts.out.as_deref().unwrap_or(Path::new(".")))?;
    let created = clock::now_unix_ms();
    let dir = out
        .join("runs")
        .join(&plan.decl.name)
        .join(format!("submit-{}", clock::run_id(created)));
    for sub in ["slurm", "units"] {
        std::fs::create_dir_all(dir.join(sub)).map_err(|e| {
            AppError::Failed(format!("cannot create {}: {e}", dir.join(sub).display()))
        })?;
    }
    let limits = match opts.max_array_size {
        Some(n) => Limits {
            max_array_size: n.max(1),
            source: "--max-array-size".into(),
        },
        None => scontrol::limits(),
    };
    let split = split(&plan);
    let cached = super::cached_hashes(&plan, &Cache::new(&cache_path));
    let units: Vec<UnitEntry> = split
        .units
        .iter()
        .map(|u| UnitEntry {
            unit: u.index,
            axes: u.axes.iter().cloned().collect(),
            instances: u
                .instances
                .iter()
                .map(|&i| plan.instances[i].id.clone())
                .collect(),
            cached_at_submit: u.instances.iter().all(|&i| cached[i].is_some()),
        })
        .collect();
    let to_run: Vec<usize> = units
        .iter()
        .filter(|u| !u.cached_at_submit)
        .map(|u| u.unit)
        .collect();
    let manifest = Manifest {
        format: FORMAT.into(),
        pipeline,
        pipeline_name: plan.decl.name.clone(),
        preset: plan.decl.preset.clone(),
        plan_hash: plan_hash(&plan),
        cache: cache_path,
        out,
        dir: dir.clone(),
        created_unix_ms: created,
        max_array_size: limits.max_array_size,
        units,
        fan_in: split
            .fan_in
            .iter()
            .map(|&i| plan.instances[i].id.clone())
            .collect(),
        arrays: chunks(&to_run, limits.max_array_size),
    };
    manifest.write()?;
    let exe = std::env::current_exe()
        .map_err(|e| AppError::Failed(format!("cannot find the frostrock binary: {e}")))?;
    let mut scripts: Vec<(String, String)> = manifest
        .arrays
        .iter()
        .map(|c| {
            (
                c.script.clone(),
                array_script(&manifest, c, &opts.slurm, &exe),
            )
        })
        .collect();
    scripts.push((
        "final.sbatch".into(),
        final_script(&manifest, &opts.slurm, &exe),
    ));
    for (name, text) in &scripts {
        write_atomic(&dir.join(name), text.as_bytes()).map_err(|e| {
            AppError::Failed(format!("cannot write {}: {e}", dir.join(name).display()))
        })?;
    }
    let mut jobs = Jobs::default();
    if !opts.dry_run {
        for c in &manifest.arrays {
            let id = sbatch(&[], &dir.join(&c.script))?;
            jobs.arrays.push((id, c.offset));
        }
        let dep: Vec<String> = match jobs.arrays.is_empty() {
            true => vec![],
            false => vec![format!(
                "--dependency=afterok:{}",
                jobs.arrays
                    .iter()
                    .map(|(id, _)| id.as_str())
                    .collect::<Vec<_>>()
                    .join(":")
            )],
        };
        jobs.final_job = Some(sbatch(&dep, &dir.join("final.sbatch"))?);
        let bytes =
            serde_json::to_vec_pretty(&jobs).map_err(|e| AppError::Failed(e.to_string()))?;
        write_atomic(&dir.join("jobs.json"), &bytes)
            .map_err(|e| AppError::Failed(format!("cannot write jobs.json: {e}")))?;
    }
    Ok(Submitted {
        manifest,
        scripts,
        jobs,
        limits,
    })
}

fn sbatch(extra: &[String], script: &Path) -> Result<String, AppError> {
    let mut args: Vec<&str> = vec!["--parsable"];
    args.extend(extra.iter().map(String::as_str));
    let s = script.display().to_string();
    args.push(&s);
    let out = run_tool("sbatch", &args)?;
    parsable_job_id(&out)
        .ok_or_else(|| AppError::Failed(format!("sbatch gave no job id for {s}: {out:?}")))
}

/// The human summary of a submission (with the scripts on a dry run).
pub fn describe(s: &Submitted, dry_run: bool) -> String {
    let m = &s.manifest;
    let running: usize = m.arrays.iter().map(|c| c.tasks.len()).sum();
    let mut t = format!(
        "submission {}\n  pipeline {} (plan {})\n  {} units: {} to run, {} already cached; {} fan-in node(s) in the final job\n  {} array job(s) (MaxArraySize {} from {}); shared cache {}\n",
        m.dir.display(),
        m.pipeline.display(),
        &m.plan_hash[..12],
        m.units.len(),
        running,
        m.units.len() - running,
        m.fan_in.len(),
        m.arrays.len(),
        s.limits.max_array_size,
        s.limits.source,
        m.cache.display()
    );
    if dry_run {
        t += "\ndry run: nothing submitted. To submit by hand:\n";
        let mut deps = Vec::new();
        for (k, c) in m.arrays.iter().enumerate() {
            t += &format!(
                "  A{k}=$(sbatch --parsable {})\n",
                m.dir.join(&c.script).display()
            );
            deps.push(format!("$A{k}"));
        }
        let dep = if deps.is_empty() {
            String::new()
        } else {
            format!("--dependency=afterok:{} ", deps.join(":"))
        };
        t += &format!("  sbatch {dep}{}\n", m.dir.join("final.sbatch").display());
        for (name, text) in &s.scripts {
            t += &format!("\n==> {name} <==\n{text}");
        }
    } else {
        for (id, offset) in &s.jobs.arrays {
            t += &format!("  array job {id} (units {offset} + task id)\n");
        }
        if let Some(f) = &s.jobs.final_job {
            t += &format!("  final job {f}\n");
        }
        t += &format!("  follow it with: frostrock status {}\n", m.dir.display());
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arrays_are_cut_below_max_array_size() {
        let c = chunks(&[0, 1, 2, 3, 4, 5, 9], 4);
        assert_eq!(c.len(), 3);
        assert_eq!((c[0].offset, c[0].tasks.clone()), (0, vec![0, 1, 2, 3]));
        assert_eq!((c[1].offset, c[1].tasks.clone()), (4, vec![0, 1]));
        assert_eq!((c[2].offset, c[2].tasks.clone()), (8, vec![1]));
        assert!(c.iter().all(|c| c.tasks.iter().all(|&t| t < 4)));
        assert_eq!(chunks(&[3, 7], 1001).len(), 1);
        assert!(chunks(&[], 4).is_empty());
    }
}
