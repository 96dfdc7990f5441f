//! `frostrock bench ...`: measurements any user can run on their machine.
//! Each prints medians of repeated runs and the CPU they ran on (`cpu:`,
//! `cpu_model` in the JSON of `--json`).

use std::path::PathBuf;
use std::time::Instant;

use clap::Subcommand;
use serde_json::json;

use crate::adapters::Registry;
use crate::error::AppError;
use crate::log::{CacheStatus, NodeRecord, RunLogWriter, RunMeta, Series};
use crate::run::{self, RunOptions};

/// Benchmarks.
#[derive(Debug, Subcommand)]
pub enum BenchCommand {
    /// Wall time of a no-change rerun of a pipeline (all cache hits), in process.
    Rerun {
        /// The pipeline file.
        pipeline: PathBuf,
        /// Timed reruns after one warm-up run.
        #[arg(long, default_value_t = 15)]
        runs: usize,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// DEM solver speed: a bonded cylinder of N particles (the brief's radii and
    /// bond parameters), or a packing file of `x y z r` rows in metres, timed
    /// over S steps of the full solver, R runs from the same start; prints the
    /// median run's particle_steps_per_s, every run's, and the final state's
    /// digest (the same at any thread count).
    Dem {
        /// Target particle count (ignored with --packing).
        #[arg(long, default_value_t = 8_700)]
        particles: u64,
        /// Timed steps of each run.
        #[arg(long, default_value_t = 2_000)]
        steps: u64,
        /// Timed runs, each from the same start; the median run is reported.
        #[arg(long, default_value_t = frostrock_dem::bench::DEFAULT_BENCH_RUNS)]
        runs: u64,
        /// Worker threads (default: all cores).
        #[arg(short = 'j', long = "jobs", default_value_t = 0)]
        jobs: usize,
        /// Take the particles from a text file of `x y z r` rows (m); pairs with
        /// centre distance <= 1.01 (r1 + r2) are bonded.
        #[arg(long)]
        packing: Option<PathBuf>,
        /// Seed of the packing.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Write the packing used as `x y z r` text to this file (for other DEM codes).
        #[arg(long)]
        write_packing: Option<PathBuf>,
        /// Kernel of the solver's hot loops: auto (the fastest the CPU has),
        /// scalar, avx2 or avx512; every kernel gives the same digest.
        #[arg(long, default_value = "auto")]
        kernel: frostrock_dem::solver::KernelChoice,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Planning speed and memory: `plan` of a generated pipeline of N expanded
    /// nodes (an import, process and energy-balance node per axis value, all
    /// reading one data file, and a fan-in over them), R runs.
    Plan {
        /// Expanded nodes (about: a multiple of 3, plus the fan-in).
        #[arg(long, default_value_t = 100_000)]
        nodes: u64,
        /// Timed runs.
        #[arg(long, default_value_t = 3)]
        runs: usize,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// MCAP log write throughput: nodes with one series of many rows.
    Mcap {
        /// Rows per series.
        #[arg(long, default_value_t = 20_000)]
        rows: usize,
        /// Nodes.
        #[arg(long, default_value_t = 20)]
        nodes: usize,
        /// Repetitions.
        #[arg(long, default_value_t = 5)]
        runs: usize,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
}

/// Median of a sample (sorted copy).
pub fn median(xs: &[f64]) -> f64 {
    let mut v = xs.to_vec();
    v.sort_by(|a, b| a.total_cmp(b));
    match v.len() {
        0 => 0.0,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

/// The CPU a figure was measured on: the first "model name" of Linux's
/// /proc/cpuinfo, or "unknown" where there is none.
pub fn cpu_model_name() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|info| {
            info.lines()
                .filter_map(|l| l.split_once(':'))
                .find(|(k, v)| k.trim() == "model name" && !v.trim().is_empty())
                .map(|(_, v)| v.trim().to_string())
        })
        .unwrap_or_else(|| "unknown".into())
}

fn tmp_dir(tag: &str) -> PathBuf {
    std::env::temp_dir().join(format!("frostrock-bench-{tag}-{}", std::process::id()))
}

/// A pipeline of `cases` import → process → balance chains over one axis,
/// all reading `data.csv`, and a trend collecting them (the lab route).
pub(crate) fn plan_bench_pipeline(cases: u64) -> String {
    let values: Vec<String> = (0..cases)
        .map(|i| format!("{:.9}", 4.0 + i as f64 * 1e-9))
        .collect();
    format!(
        r#"name = "plan-bench"
[matrix]
length_mm = [{}]
[node.signals]
stage = "shpb.import"
file = "data.csv"
time_column = "t"
incident_column = "i"
transmission_column = "r"
strain_per_volt = 0.0005
incident_gauge_to_specimen_mm = 1000.0
transmission_gauge_to_specimen_mm = 700.0
specimen_length_mm = "$length_mm"
specimen_diameter_mm = 10.0
[node.curves]
stage = "shpb.process"
inputs = {{ record = "signals" }}
[node.balance]
stage = "energy.balance"
inputs = {{ test = "curves" }}
[node.trend]
stage = "energy.trend"
inputs = {{ tests = {{ from = "balance", over = ["length_mm"] }} }}
"#,
        values.join(", ")
    )
}

/// Peak resident memory of this process so far, bytes (Linux; 0 elsewhere).
fn peak_rss_bytes() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix("VmHWM:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
        })
        .map_or(0, |kb| kb * 1024)
}

/// Run a benchmark.
pub fn run(cmd: BenchCommand, registry: &Registry) -> Result<(), AppError> {
    match cmd {
        BenchCommand::Plan { nodes, runs, json } => {
            let dir = tmp_dir("plan");
            let io = |e: std::io::Error| AppError::Failed(format!("{}: {e}", dir.display()));
            std::fs::create_dir_all(&dir).map_err(io)?;
            let cases = (nodes / 3).max(1);
            let p = dir.join("plan.toml");
            std::fs::write(&p, plan_bench_pipeline(cases)).map_err(io)?;
            let data: String = std::iter::once("t,i,r\n".to_string())
                .chain(
                    (0..2_000).map(|k| format!("{}e-7,{},{}\n", k, (k as f64 * 0.01).sin(), 0.0)),
                )
                .collect();
            std::fs::write(dir.join("data.csv"), data).map_err(io)?;
            let cache = dir.join("cache");
            let limits = crate::pipeline::Limits::with(Some(nodes.max(1) * 2), None);
            let mut times = Vec::new();
            let mut planned = 0;
            for _ in 0..runs.max(1) {
                let t = Instant::now();
                let (_, list) = run::plan(&p, registry, Some(&cache), &limits, None)?;
                times.push(t.elapsed().as_secs_f64());
                planned = list.len();
            }
            let _ = std::fs::remove_dir_all(&dir);
            let (med, rss, cpu) = (median(&times), peak_rss_bytes(), cpu_model_name());
            if json {
                println!(
                    "{}",
                    json!({"nodes": planned, "median_s": med, "runs_s": times, "peak_rss_bytes": rss, "cpu_model": cpu})
                );
            } else {
                println!(
                    "plan of {planned} expanded nodes: median {med:.3} s over {} runs ({}), peak memory {:.0} MiB\ncpu: {cpu}",
                    times.len(),
                    times.iter().map(|t| format!("{t:.3}")).collect::<Vec<_>>().join(", "),
                    rss as f64 / (1 << 20) as f64
                );
            }
            Ok(())
        }
        BenchCommand::Rerun {
            pipeline,
            runs,
            json,
        } => {
            let out = tmp_dir("rerun");
            let opts = RunOptions {
                out: Some(out.clone()),
                ..Default::default()
            };
            run::run(&pipeline, registry, &opts)?;
            let mut times = Vec::new();
            let mut all_hits = true;
            for _ in 0..runs.max(1) {
                let t = Instant::now();
                let s = run::run(&pipeline, registry, &opts)?;
                times.push(t.elapsed().as_secs_f64());
                all_hits &= s
                    .results
                    .iter()
                    .all(|r| r.status == crate::exec::Status::Hit);
            }
            let _ = std::fs::remove_dir_all(&out);
            let m = median(&times);
            if json {
                println!(
                    "{}",
                    json!({"bench": "rerun", "pipeline": pipeline, "runs": times.len(), "median_s": m, "min_s": times.iter().cloned().fold(f64::INFINITY, f64::min), "max_s": times.iter().cloned().fold(0.0, f64::max), "all_hits": all_hits, "cpu_model": cpu_model_name()})
                );
            } else {
                println!("no-change rerun of {}: median {:.1} ms over {} runs (all cache hits: {all_hits})\n  cpu: {}", pipeline.display(), m * 1e3, times.len(), cpu_model_name());
            }
            Ok(())
        }
        BenchCommand::Dem {
            particles,
            steps,
            runs,
            jobs,
            packing,
            seed,
            write_packing,
            kernel,
            json,
        } => {
            let params = frostrock_dem::BenchParams {
                particles,
                steps,
                runs,
                kernel,
                ..Default::default()
            };
            let bytes = match &packing {
                Some(p) => Some(std::fs::read(p).map_err(|e| {
                    AppError::BadInput(format!("cannot read {}: {e}", p.display()))
                })?),
                None => None,
            };
            let name = packing
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_default();
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(jobs)
                .build()
                .map_err(|e| AppError::Failed(e.to_string()))?;
            let report = pool
                .install(|| {
                    frostrock_dem::bench(
                        &params,
                        bytes.as_deref().map(|b| (name.as_str(), b)),
                        seed,
                    )
                })
                .map_err(|e| match e {
                    frostrock_dem::DemError::Param(p) => AppError::BadInput(format!(
                        "--{}: {}",
                        p.field.replace('_', "-"),
                        p.message
                    )),
                    // A malformed packing file, or particles that cannot
                    // make the cylinder asked for: the user's input.
                    e @ (frostrock_dem::DemError::Input { .. }
                    | frostrock_dem::DemError::Impossible { .. }) => {
                        AppError::BadInput(e.to_string())
                    }
                    other => AppError::Failed(other.to_string()),
                })?;
            if let Some(path) = write_packing {
                // The packing timed: the file given, or the seeded cylinder
                // packed again (deterministic, so the same particles).
                let text = match bytes {
                    Some(b) => b,
                    None => frostrock_dem::packing_text(
                        &frostrock_dem::procedures::pack::pack(
                            &frostrock_dem::bench::bench_pack_params(particles),
                            seed,
                            &mut (),
                        )
                        .map_err(|e| AppError::Failed(e.to_string()))?,
                    )
                    .into_bytes(),
                };
                std::fs::write(&path, text).map_err(|e| {
                    AppError::Failed(format!("cannot write {}: {e}", path.display()))
                })?;
            }
            if json {
                println!("{}", serde_json::to_string(&report).unwrap_or_default());
            } else {
                let p = &report.phase_times;
                let total = p.total_s().max(1e-12);
                let each: Vec<String> = report
                    .run_particle_steps_per_s
                    .iter()
                    .map(|r| format!("{r:.3e}"))
                    .collect();
                println!(
                    "DEM: {} particles, {} bonds, {} steps on {} threads, median of {} runs: {:.3} s wall, particle_steps_per_s = {:.3e}\n  runs: {}\n  phases: neighbours {:.0} %, contacts {:.0} %, bonds {:.0} %, walls {:.0} %, thermal {:.0} %, integrate {:.0} %; pair kernel {}, integrate prefetch {}\n  final state blake3 {}\n  cpu: {}",
                    report.particles, report.bonds, report.steps, report.threads, report.runs, report.wall_s, report.particle_steps_per_s,
                    each.join(" "),
                    100.0 * p.neighbours_s / total, 100.0 * p.contacts_s / total, 100.0 * p.bonds_s / total, 100.0 * p.walls_s / total, 100.0 * p.thermal_s / total, 100.0 * p.integrate_s / total, report.pair_kernel,
                    match report.integrate_prefetch {
                        Some(true) => "on (timed both ways)".to_string(),
                        Some(false) => "off (timed both ways)".to_string(),
                        None => format!(
                            "not used (below {} particles, or the run ended in its trial)",
                            frostrock_dem::solver::PREFETCH_MIN_PARTICLES
                        ),
                    },
                    report.state_blake3,
                    report.cpu_model.clone().unwrap_or_else(cpu_model_name)
                );
            }
            if !report.runs_bit_identical {
                return Err(AppError::Failed(
                    "bench dem: the runs ended in different states from the same start (a determinism bug; please report it with this command)".into(),
                ));
            }
            Ok(())
        }
        BenchCommand::Mcap {
            rows,
            nodes,
            runs,
            json,
        } => {
            let dir = tmp_dir("mcap");
            std::fs::create_dir_all(&dir).map_err(|e| AppError::Failed(e.to_string()))?;
            let path = dir.join("bench.mcap");
            let planned: Vec<String> = (0..nodes).map(|i| format!("node{i}")).collect();
            let series = vec![Series {
                name: "signal".into(),
                columns: vec!["time_s".into(), "strain".into(), "stress_pa".into()],
                rows: (0..rows)
                    .map(|i| {
                        vec![
                            i as f64 * 8e-8,
                            (i as f64 * 1e-3).sin() * 1e-4,
                            (i as f64 * 7e-4).cos() * 5e7,
                        ]
                    })
                    .collect(),
            }];
            let artifact = serde_json::to_vec(
                &json!({"values": (0..rows).map(|i| i as f64 * 0.5).collect::<Vec<_>>()}),
            )
            .unwrap_or_default();
            let mut times = Vec::new();
            let mut bytes = 0u64;
            for _ in 0..runs.max(1) {
                let meta = RunMeta {
                    run_id: "bench".into(),
                    pipeline_name: "bench".into(),
                    pipeline_path: "bench.toml".into(),
                    pipeline_text: String::new(),
                    preset: None,
                    tool_version: env!("CARGO_PKG_VERSION").into(),
                    matrix: json!({}),
                    planned_nodes: planned.clone(),
                    started_unix_ms: 0,
                };
                let t = Instant::now();
                let mut w = RunLogWriter::create(&path, &meta)
                    .map_err(|e| AppError::Failed(e.to_string()))?;
                for id in &planned {
                    let rec = NodeRecord {
                        id: id.clone(),
                        stage: "bench".into(),
                        stage_version: "1".into(),
                        axes: Default::default(),
                        params: json!({}),
                        inputs: vec![],
                        output_hash: Some("0".into()),
                        cache: CacheStatus::Miss,
                        seconds: 0.0,
                        compute_s: None,
                        error: None,
                        files: vec![],
                        phase_times_s: Default::default(),
                    };
                    w.node_finished(&rec, Some(&artifact), None, &series)
                        .map_err(|e| AppError::Failed(e.to_string()))?;
                }
                w.finish().map_err(|e| AppError::Failed(e.to_string()))?;
                times.push(t.elapsed().as_secs_f64());
                bytes = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
            }
            let _ = std::fs::remove_dir_all(&dir);
            let m = median(&times);
            let messages = (nodes * (rows + 2)) as f64;
            let raw_mb = (nodes * (rows * 60 + artifact.len())) as f64 / 1e6;
            if json {
                println!(
                    "{}",
                    json!({"bench": "mcap", "nodes": nodes, "rows": rows, "median_s": m, "messages_per_s": messages / m, "file_bytes": bytes, "approx_json_mb_per_s": raw_mb / m, "cpu_model": cpu_model_name()})
                );
            } else {
                println!("MCAP write: {nodes} nodes x {rows} rows: median {:.1} ms, {:.2e} messages/s, ~{:.0} MB/s of JSON in, file {:.1} MB\n  cpu: {}", m * 1e3, messages / m, raw_mb / m, bytes as f64 / 1e6, cpu_model_name());
            }
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_of_odd_and_even_samples() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), 2.5);
        assert_eq!(median(&[]), 0.0);
    }

    #[test]
    fn the_cpu_model_is_the_first_model_name_or_unknown() {
        let name = cpu_model_name();
        assert!(!name.is_empty());
        match std::fs::read_to_string("/proc/cpuinfo") {
            Ok(info) if info.lines().any(|l| l.starts_with("model name")) => {
                assert_ne!(name, "unknown");
                assert!(info.contains(&name), "{name}");
            }
            _ => assert_eq!(name, "unknown"),
        }
    }
}
