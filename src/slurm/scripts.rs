//! The generated `sbatch` scripts: one array job per chunk of units, whose
//! tasks each run `frostrock run PIPELINE --unit K` against the shared
//! cache, and the final job (submitted with `--dependency=afterok:` on the
//! arrays) that runs the whole pipeline, all cache hits but the fan-in
//! nodes, and writes the run's log, report and the index of the task logs.
//!
//! Every path in a script is absolute and shell-quoted; the partition and
//! time limit are checked to hold only the characters Slurm uses for them,
//! so nothing a user passes can break out of an `#SBATCH` line.

use std::path::Path;

use super::manifest::{ArrayChunk, Manifest};
use crate::error::AppError;

/// The `sbatch` settings a user chooses.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SlurmOptions {
    /// `--partition`.
    pub partition: Option<String>,
    /// `--time` of each task and of the final job (Slurm's formats: `M`,
    /// `M:S`, `H:M:S`, `D-H`, `D-H:M`, `D-H:M:S`).
    pub time: Option<String>,
    /// `--cpus-per-task` (and the worker threads of each task).
    pub cpus: Option<usize>,
    /// Most array tasks running at once (`--array=...%K`).
    pub max_parallel: Option<usize>,
}

impl SlurmOptions {
    /// An error naming the option that Slurm would not take.
    pub fn validate(&self) -> Result<(), AppError> {
        if let Some(p) = &self.partition {
            if p.is_empty()
                || !p
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || "_-.,".contains(c))
            {
                return Err(AppError::BadInput(format!("--partition {p:?}: a partition name (or comma list) of letters, digits, `_`, `-`, `.`")));
            }
        }
        if let Some(t) = &self.time {
            if !valid_time(t) {
                return Err(AppError::BadInput(format!(
                    "--time {t:?}: use minutes, M:S, H:M:S, D-H, D-H:M or D-H:M:S"
                )));
            }
        }
        if self.cpus == Some(0) {
            return Err(AppError::BadInput(
                "--cpus 0: a task needs at least 1 CPU".into(),
            ));
        }
        if self.max_parallel == Some(0) {
            return Err(AppError::BadInput(
                "--max-parallel 0: at least 1 task must be allowed to run".into(),
            ));
        }
        Ok(())
    }
}

/// Whether a `--time` value has one of Slurm's formats (sbatch(1), `--time`).
pub fn valid_time(t: &str) -> bool {
    let (days, rest) = match t.split_once('-') {
        Some((d, r)) => (Some(d), r),
        None => (None, t),
    };
    let num = |s: &str| !s.is_empty() && s.len() <= 6 && s.chars().all(|c| c.is_ascii_digit());
    let parts: Vec<&str> = rest.split(':').collect();
    days.is_none_or(num) && parts.iter().all(|p| num(p)) && (1..=3).contains(&parts.len())
}

/// Slurm's array index spec: ranges of consecutive ids, comma-separated,
/// with `%K` when at most K may run at once (e.g. `0-3,7,9-10%2`).
pub fn array_spec(tasks: &[usize], max_parallel: Option<usize>) -> String {
    let mut parts: Vec<String> = Vec::new();
    let mut i = 0;
    while i < tasks.len() {
        let mut j = i;
        while j + 1 < tasks.len() && tasks[j + 1] == tasks[j] + 1 {
            j += 1;
        }
        parts.push(if i == j {
            tasks[i].to_string()
        } else {
            format!("{}-{}", tasks[i], tasks[j])
        });
        i = j + 1;
    }
    let mut s = parts.join(",");
    if let Some(k) = max_parallel {
        s += &format!("%{k}");
    }
    s
}

/// A string single-quoted for bash.
pub fn quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', "'\\''"))
}

fn q(p: &Path) -> String {
    quote(&p.display().to_string())
}

fn common_lines(opts: &SlurmOptions) -> String {
    let mut s = String::new();
    if let Some(p) = &opts.partition {
        s += &format!("#SBATCH --partition={p}\n");
    }
    if let Some(t) = &opts.time {
        s += &format!("#SBATCH --time={t}\n");
    }
    s
}

/// The job name of a submission's jobs.
pub fn job_name(m: &Manifest) -> String {
    format!("frostrock-{}", m.pipeline_name)
}

/// The script of one array job.
pub fn array_script(m: &Manifest, chunk: &ArrayChunk, opts: &SlurmOptions, exe: &Path) -> String {
    let mut s = String::from("#!/bin/bash\n");
    s += &format!(
        "# frostrock units of pipeline `{}` (plan {}), written by `frostrock submit`.\n",
        m.pipeline_name,
        &m.plan_hash[..12.min(m.plan_hash.len())]
    );
    s += "# Each task runs one unit (unit = task id + offset): the nodes of one combination of\n";
    s += "# the swept axes and what they need, against the shared cache. A task killed mid-way\n";
    s += "# leaves no cache entry; submitting the pipeline again reruns only what is missing.\n";
    s += &format!("#SBATCH --job-name={}\n", job_name(m));
    s += &format!(
        "#SBATCH --array={}\n",
        array_spec(&chunk.tasks, opts.max_parallel)
    );
    s += &format!(
        "#SBATCH --output={}\n",
        q(&m.dir.join("slurm").join("unit-%A_%a.out"))
    );
    s += &format!("#SBATCH --cpus-per-task={}\n", opts.cpus.unwrap_or(1));
    s += &common_lines(opts);
    s += "set -euo pipefail\n";
    s += &format!("unit=$(( SLURM_ARRAY_TASK_ID + {} ))\n", chunk.offset);
    s += &format!(
        "exec {} run {} --unit \"$unit\" --manifest {} --cache {} --out {}\"/unit-$unit\" --jobs \"${{SLURM_CPUS_PER_TASK:-1}}\"{}\n",
        q(exe),
        q(&m.pipeline),
        q(&m.dir.join("manifest.json")),
        q(&m.cache),
        q(&m.dir.join("units")),
        preset_arg(m)
    );
    s
}

/// The script of the final job.
pub fn final_script(m: &Manifest, opts: &SlurmOptions, exe: &Path) -> String {
    let mut s = String::from("#!/bin/bash\n");
    s += &format!(
        "# frostrock final job of pipeline `{}` (plan {}), written by `frostrock submit`.\n",
        m.pipeline_name,
        &m.plan_hash[..12.min(m.plan_hash.len())]
    );
    s += "# Runs once every unit task has succeeded (afterok): the whole pipeline, all cache\n";
    s += "# hits except the fan-in nodes; writes the run's log and report, and the index of\n";
    s += "# the task logs (index.json in the submission folder).\n";
    s += &format!("#SBATCH --job-name={}-final\n", job_name(m));
    s += &format!(
        "#SBATCH --output={}\n",
        q(&m.dir.join("slurm").join("final-%j.out"))
    );
    s += &format!("#SBATCH --cpus-per-task={}\n", opts.cpus.unwrap_or(1));
    s += &common_lines(opts);
    s += "set -euo pipefail\n";
    s += &format!(
        "exec {} run {} --manifest {} --cache {} --out {} --jobs \"${{SLURM_CPUS_PER_TASK:-1}}\"{} --json > {}\n",
        q(exe),
        q(&m.pipeline),
        q(&m.dir.join("manifest.json")),
        q(&m.cache),
        q(&m.out),
        preset_arg(m),
        q(&m.dir.join("final.json"))
    );
    s
}

/// ` --preset NAME` when the submission was made with a preset.
fn preset_arg(m: &Manifest) -> String {
    m.preset
        .as_deref()
        .map(|p| format!(" --preset {}", quote(p)))
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn array_specs_compress_runs_and_cap_parallelism() {
        assert_eq!(array_spec(&[0, 1, 2, 3], None), "0-3");
        assert_eq!(array_spec(&[0, 1, 2, 3, 7, 9, 10], Some(2)), "0-3,7,9-10%2");
        assert_eq!(array_spec(&[5], None), "5");
    }

    #[test]
    fn slurm_time_formats() {
        for ok in ["30", "10:00", "1:00:00", "2-0", "2-12:30", "1-00:00:00"] {
            assert!(valid_time(ok), "{ok}");
        }
        for bad in ["", "1h", "1:2:3:4", "-1", "1-", "10:00\n#SBATCH --x", "a:b"] {
            assert!(!valid_time(bad), "{bad:?}");
        }
    }

    #[test]
    fn quoting_survives_quotes_and_spaces() {
        assert_eq!(quote("a b"), "'a b'");
        assert_eq!(quote("it's"), "'it'\\''s'");
    }

    #[test]
    fn options_that_could_break_a_script_are_refused() {
        let bad = SlurmOptions {
            partition: Some("x\n#SBATCH --uid=0".into()),
            ..Default::default()
        };
        assert!(bad.validate().is_err());
        assert!(SlurmOptions {
            cpus: Some(0),
            ..Default::default()
        }
        .validate()
        .is_err());
        assert!(SlurmOptions {
            partition: Some("debug".into()),
            time: Some("0:30:00".into()),
            cpus: Some(2),
            max_parallel: Some(4)
        }
        .validate()
        .is_ok());
    }
}
