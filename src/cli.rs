//! Command-line definitions (clap) and their dispatch.

use std::io::IsTerminal;
use std::path::PathBuf;

use clap::{Parser, Subcommand};
use serde_json::json;

use crate::adapters::Registry;
use crate::error::AppError;
use crate::exec::Status;
use crate::run::{self, RunOptions};

/// frostrock: frozen water-bearing rock from pore to Hopkinson bar.
#[derive(Debug, Parser)]
#[command(name = "frostrock", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a pipeline file: cached, logged to runs/<name>/<run id>/run.mcap, with a report.
    Run {
        /// The pipeline file (TOML).
        pipeline: PathBuf,
        /// Print one JSON object describing the run at the end.
        #[arg(long)]
        json: bool,
        /// Cache folder (default: .frostrock/cache beside the pipeline file).
        #[arg(long)]
        cache: Option<PathBuf>,
        /// Folder under which runs/<name>/<run id>/ is written (default: the current folder).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Worker threads (default: all cores).
        #[arg(short = 'j', long = "jobs", default_value_t = 0)]
        jobs: usize,
        /// Recompute this node (declared id, or expanded id); may be repeated.
        #[arg(long)]
        force: Vec<String>,
        /// Neither read nor write the cache.
        #[arg(long)]
        no_cache: bool,
        /// Run only unit K of a cluster submission and what it needs (a job-array task).
        #[arg(long, value_name = "K")]
        unit: Option<usize>,
        /// The submission's manifest.json: the run refuses a pipeline changed since; without --unit it is the final job and indexes the task logs.
        #[arg(long, value_name = "MANIFEST")]
        manifest: Option<PathBuf>,
        /// Keep data files out of the run log (for data that may not be shared; replay then needs the files).
        #[arg(long)]
        no_attach: bool,
        /// Apply the pipeline file's preset NAME (a `[preset.NAME]` table of param overrides).
        #[arg(long, value_name = "NAME")]
        preset: Option<String>,
        /// The matrix and data-file limits.
        #[command(flatten)]
        limits: LimitArgs,
    },
    /// Run a pipeline's matrix on a cluster: one job-array task per unit over a shared cache, then a final job for the fan-in nodes.
    Submit {
        /// The pipeline file.
        pipeline: PathBuf,
        /// Submit to Slurm (sbatch); the only scheduler supported.
        #[arg(long)]
        slurm: bool,
        /// Slurm partition.
        #[arg(long)]
        partition: Option<String>,
        /// Time limit of each task and of the final job (Slurm's format, e.g. 1:00:00).
        #[arg(long)]
        time: Option<String>,
        /// CPUs per task (also its worker threads).
        #[arg(long)]
        cpus: Option<usize>,
        /// Most array tasks running at once.
        #[arg(long, value_name = "K")]
        max_parallel: Option<usize>,
        /// Write the manifest and scripts and print them; submit nothing.
        #[arg(long)]
        dry_run: bool,
        /// Shared cache folder, on a filesystem every node mounts (default: .frostrock/cache beside the pipeline file).
        #[arg(long)]
        cache: Option<PathBuf>,
        /// Folder under which runs/<name>/ is written (default: the current folder).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Cut arrays for this MaxArraySize instead of asking scontrol.
        #[arg(long, value_name = "N")]
        max_array_size: Option<usize>,
        /// Print the submission as JSON.
        #[arg(long)]
        json: bool,
        /// Apply the pipeline file's preset NAME (a `[preset.NAME]` table of param overrides).
        #[arg(long, value_name = "NAME")]
        preset: Option<String>,
    },
    /// Which units of a submission are done, pending, running or failed.
    Status {
        /// The submission folder (runs/<name>/submit-<id>) or its manifest.json.
        run: PathBuf,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Show the expanded DAG and which nodes would hit the cache, running nothing.
    Plan {
        /// The pipeline file.
        pipeline: PathBuf,
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// Cache folder.
        #[arg(long)]
        cache: Option<PathBuf>,
        /// Apply the pipeline file's preset NAME (a `[preset.NAME]` table of param overrides).
        #[arg(long, value_name = "NAME")]
        preset: Option<String>,
        /// The matrix and data-file limits.
        #[command(flatten)]
        limits: LimitArgs,
    },
    /// Show what a run log holds; one node's artifact; one series as CSV.
    Inspect {
        /// The run log (run.mcap).
        log: PathBuf,
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// Print this node's output artifact (with --json).
        #[arg(long)]
        node: Option<String>,
        /// Write this recorded series (topic) as CSV (with --csv).
        #[arg(long)]
        topic: Option<String>,
        /// CSV output for --topic.
        #[arg(long)]
        csv: bool,
    },
    /// Write a run's results as CSV: one file per stage kind (a row per
    /// node, scalar fields flattened) and one per recorded series.
    Export {
        /// The run log (run.mcap).
        log: PathBuf,
        /// Folder to write the CSV files into (created).
        #[arg(long = "csv", value_name = "DIR")]
        csv: PathBuf,
    },
    /// Recompute every node from the log alone and check each output hash.
    Replay {
        /// The run log.
        log: PathBuf,
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// Worker threads.
        #[arg(short = 'j', long = "jobs", default_value_t = 0)]
        jobs: usize,
    },
    /// Write a complete, indexed copy of a log cut short (e.g. by kill -9).
    Recover {
        /// The damaged log.
        log: PathBuf,
        /// Where to write the copy (default: <log>.recovered.mcap).
        #[arg(long, short = 'o')]
        output: Option<PathBuf>,
    },
    /// List every stage kind with its params, units, defaults and ranges.
    Stages {
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Benchmarks a user can run on their own machine.
    #[command(subcommand)]
    Bench(crate::bench::BenchCommand),
}

/// The limits a pipeline is checked against (`run`, `plan`).
#[derive(Debug, clap::Args)]
pub struct LimitArgs {
    /// Most expanded nodes the matrix may make (default 100000).
    #[arg(long, value_name = "N")]
    pub max_combinations: Option<u64>,
    /// Largest data file (and pipeline file) read, MiB (default 256).
    #[arg(long, value_name = "MIB")]
    pub max_file_mib: Option<u64>,
}

impl LimitArgs {
    fn limits(&self) -> crate::pipeline::Limits {
        crate::pipeline::Limits::with(self.max_combinations, self.max_file_mib)
    }
}

fn out(s: &str) {
    use std::io::Write;
    let mut o = std::io::stdout().lock();
    let _ = o.write_all(s.as_bytes());
    if !s.ends_with('\n') {
        let _ = o.write_all(b"\n");
    }
}

/// Run a command; the returned error carries the exit code.
pub fn dispatch(cli: Cli) -> Result<(), AppError> {
    let registry = Registry::standard();
    match cli.command {
        Command::Run {
            pipeline,
            json,
            cache,
            out: out_dir,
            jobs,
            force,
            no_cache,
            unit,
            manifest,
            no_attach,
            preset,
            limits,
        } => {
            let progress = !json && std::io::stderr().is_terminal();
            let opts = RunOptions {
                cache,
                out: out_dir,
                jobs,
                force,
                no_cache,
                progress,
                limits: limits.limits(),
                no_attach,
                preset,
            };
            let s = if unit.is_some() || manifest.is_some() {
                crate::slurm::run_task(&pipeline, &registry, &opts, unit, manifest.as_deref())?
            } else {
                run::run(&pipeline, &registry, &opts)?
            };
            for n in &s.notes {
                eprintln!("note: {n}");
            }
            for w in &s.warnings {
                eprintln!("warning: {w}");
            }
            if json {
                let nodes: Vec<_> = s
                    .results
                    .iter()
                    .map(|r| {
                        let inst = &s.plan.instances[r.index];
                        json!({
                            "id": inst.id, "stage": inst.stage.kind(),
                            "axes": inst.axes.iter().cloned().collect::<serde_json::Map<_, _>>(),
                            "cache": if r.status == Status::Hit { "hit" } else { "miss" },
                            "status": r.status.word(),
                            "seconds": r.seconds,
                            "compute_s": r.compute_s,
                            "output": r.output.as_ref().map(|a| a.hash.clone()),
                            "error": r.error.as_ref().map(|e| e.to_string()),
                        })
                    })
                    .collect();
                out(&serde_json::to_string_pretty(&json!({
                    "run_id": s.run_id, "log": s.log, "report": s.report, "nodes": nodes, "warnings": s.warnings, "notes": s.notes,
                })).unwrap_or_default());
            } else {
                let hits = s.results.iter().filter(|r| r.status == Status::Hit).count();
                let misses = s
                    .results
                    .iter()
                    .filter(|r| r.status == Status::Miss)
                    .count();
                out(&format!(
                    "run {}: {} nodes ({} computed, {} from cache)\n  log:    {}\n  report: {}",
                    s.run_id,
                    s.results.len(),
                    misses,
                    hits,
                    s.log.display(),
                    s.report.display()
                ));
            }
            match run::run_error(&s) {
                Some(e) => Err(e),
                None => Ok(()),
            }
        }
        Command::Submit {
            pipeline,
            slurm,
            partition,
            time,
            cpus,
            max_parallel,
            dry_run,
            cache,
            out: out_dir,
            max_array_size,
            json,
            preset,
        } => {
            if !slurm {
                return Err(AppError::BadInput(
                    "submit needs a scheduler: pass --slurm (the only one supported)".into(),
                ));
            }
            let opts = crate::slurm::submit::SubmitOptions {
                slurm: crate::slurm::scripts::SlurmOptions {
                    partition,
                    time,
                    cpus,
                    max_parallel,
                },
                dry_run,
                cache,
                out: out_dir,
                max_array_size,
                preset,
            };
            let s = crate::slurm::submit::submit(&pipeline, &registry, &opts)?;
            if json {
                out(&serde_json::to_string_pretty(&json!({
                    "dir": s.manifest.dir, "manifest": s.manifest.dir.join("manifest.json"), "units": s.manifest.units.len(),
                    "arrays": s.manifest.arrays, "jobs": s.jobs, "scripts": s.scripts.iter().map(|(n, _)| s.manifest.dir.join(n)).collect::<Vec<_>>(),
                    "max_array_size": s.limits.max_array_size, "dry_run": dry_run,
                })).unwrap_or_default());
            } else {
                out(&crate::slurm::submit::describe(&s, dry_run));
            }
            Ok(())
        }
        Command::Status { run: dir, json } => {
            let r = crate::slurm::status::status(&dir, &registry)?;
            if json {
                out(&serde_json::to_string_pretty(&r).unwrap_or_default());
            } else {
                out(&crate::slurm::status::text(&r));
            }
            Ok(())
        }
        Command::Plan {
            pipeline,
            json,
            cache,
            preset,
            limits,
        } => {
            let (plan, nodes) = run::plan(
                &pipeline,
                &registry,
                cache.as_deref(),
                &limits.limits(),
                preset.as_deref(),
            )?;
            if json {
                let presets = crate::pipeline::preset::json(&plan.decl);
                out(
                    &serde_json::to_string_pretty(&json!({ "presets": presets, "nodes": nodes }))
                        .unwrap_or_default(),
                );
            } else {
                for line in crate::pipeline::preset::describe(&plan.decl) {
                    out(&line);
                }
                for n in &nodes {
                    out(&format!(
                        "{:<7} {:<56} {:<16} <- {}",
                        n.cache,
                        n.id,
                        n.stage,
                        n.inputs.join(", ")
                    ));
                }
            }
            Ok(())
        }
        Command::Inspect {
            log,
            json,
            node,
            topic,
            csv,
        } => {
            if let Some(id) = node {
                out(
                    &serde_json::to_string_pretty(&crate::inspect::node(&log, &id)?)
                        .unwrap_or_default(),
                );
            } else if let Some(t) = topic {
                let _ = csv;
                out(&crate::inspect::topic_csv(&log, &t)?);
            } else if json {
                out(
                    &serde_json::to_string_pretty(&crate::inspect::summary_json(&log)?)
                        .unwrap_or_default(),
                );
            } else {
                out(&crate::inspect::summary_text(&log)?);
            }
            Ok(())
        }
        Command::Export { log, csv } => {
            let done = crate::export::export(&log, &csv)?;
            out(&format!(
                "wrote {} stage files and {} series files to {}",
                done.stage_files.len(),
                done.series_files.len(),
                csv.display()
            ));
            Ok(())
        }
        Command::Replay { log, json, jobs } => {
            let r = crate::replay::replay(&log, &registry, jobs)?;
            if json {
                out(&serde_json::to_string_pretty(&r).unwrap_or_default());
            } else {
                for n in &r.nodes {
                    let word = match (n.recorded, n.matches) {
                        (false, _) => "MISSING ",
                        (true, true) => "ok      ",
                        (true, false) => "DIFFERS ",
                    };
                    out(&format!("{word}{}", n.id));
                }
            }
            let ok = r.verdict()?;
            if !json {
                out(&ok);
            }
            Ok(())
        }
        Command::Recover { log, output } => {
            let output = output.unwrap_or_else(|| log.with_extension("recovered.mcap"));
            let rep = crate::log::recover(&log, &output)
                .map_err(|e| AppError::BadInput(format!("{}: {e}", log.display())))?;
            out(&crate::inspect::recover_text(&log, &output, &rep));
            Ok(())
        }
        Command::Stages { json } => {
            if json {
                out(
                    &serde_json::to_string_pretty(&crate::stages_doc::json(&registry))
                        .unwrap_or_default(),
                );
            } else {
                out(&crate::stages_doc::text(&registry));
            }
            Ok(())
        }
        Command::Bench(b) => crate::bench::run(b, &registry),
    }
}
