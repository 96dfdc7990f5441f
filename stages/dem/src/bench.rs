//! The solver benchmark behind `frostrock bench dem`: a bonded cylinder of
//! about N particles (the brief's radii and bond parameters) or a given
//! `x y z r` packing, loaded by platens, timed over S steps of the full solver,
//! R times from the same start; the report gives the median run, every
//! run's rate, and a digest of the final state that every run must share.

use crate::error::DemError;
use crate::material::MaterialParams;
use crate::particles::{ParticleSet, Phase};
use crate::procedures::pack::{pack, PackParams};
use crate::procedures::ucs::loaded_solver;
use crate::solver::bonds::BondRecord;
use crate::solver::{Kernel, KernelChoice, PhaseTimes};
use crate::specimen::{Cylinder, PackReport, Specimen};
use crate::vec3::Vec3;
use frostrock_params::Validate;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Default particle count (the brief's dense packing of the Φ50×50 cylinder).
pub const DEFAULT_BENCH_PARTICLES: u64 = 8_700;
/// Default timed steps.
pub const DEFAULT_BENCH_STEPS: u64 = 2_000;
/// Default timed runs (the report quotes the median run).
pub const DEFAULT_BENCH_RUNS: u64 = 3;
/// Bonding rule of a given packing: centre distance ≤ this × (R1 + R2).
pub const PACKING_BOND_FACTOR: f64 = 1.01;

/// Parameters of the benchmark.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct BenchParams {
    /// Target particle count (ignored with a packing).
    #[schemars(range(min = 100, max = 10000000))]
    pub particles: u64,
    /// Timed steps.
    #[schemars(range(min = 1, max = 100000000))]
    pub steps: u64,
    /// Axial strain rate of the platens during the timed steps, 1/s.
    #[schemars(range(min = 0.0, max = 100.0))]
    pub strain_rate_per_s: f64,
    /// Timed runs, each from the same start (the specimen built once).
    #[schemars(range(min = 1, max = 1000))]
    pub runs: u64,
    /// Kernel of the solver's hot loops: `auto` (default: the fastest the
    /// CPU has), `scalar`, `avx2` or `avx512`; the same bits whichever runs.
    pub kernel: KernelChoice,
}

impl Default for BenchParams {
    fn default() -> Self {
        BenchParams {
            particles: DEFAULT_BENCH_PARTICLES,
            steps: DEFAULT_BENCH_STEPS,
            strain_rate_per_s: 1.0,
            runs: DEFAULT_BENCH_RUNS,
            kernel: KernelChoice::Auto,
        }
    }
}

impl Validate for BenchParams {}

/// What the benchmark measured. The timing fields are the median run's: the
/// runs ranked by wall time, the middle one (of an even count, the faster
/// of the two middle ones).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct BenchReport {
    /// Particles.
    pub particles: u64,
    /// Bonds (intact at the start).
    pub bonds: u64,
    /// Timed steps of each run.
    pub steps: u64,
    /// Rayon threads.
    pub threads: u64,
    /// Timed runs, each from the same start.
    pub runs: u64,
    /// Wall-clock seconds of the median run's timed steps.
    pub wall_s: f64,
    /// particles × steps / wall seconds of the median run.
    pub particle_steps_per_s: f64,
    /// particles × steps / wall seconds of every run, in run order (the
    /// spread tells how steady the machine was).
    pub run_particle_steps_per_s: Vec<f64>,
    /// Per-phase seconds over the median run's timed steps.
    pub phase_times: PhaseTimes,
    /// Verlet pairs at the end.
    pub verlet_pairs: u64,
    /// Touching contacts at the end.
    pub touching_contacts: u64,
    /// Verlet rebuilds during the timed steps.
    pub rebuilds: u64,
    /// Process CPU seconds (user + system, all threads) over the median run's timed steps,
    /// from /proc/self/stat (None where unavailable). On a shared machine
    /// wall_s > cpu_s/threads tells how much the run was crowded out.
    pub cpu_s: Option<f64>,
    /// Seconds to build the specimen and the first run's solver (not timed in the rate).
    pub setup_s: f64,
    /// Time step, s.
    pub time_step_s: f64,
    /// The kernel that ran: `packet-avx512vl`, `packet-avx2` or `scalar`
    /// (same bits; [`BenchParams::kernel`] chooses).
    pub pair_kernel: String,
    /// BLAKE3 of the state after the timed steps ([`crate::solver::DemState::state_words`]
    /// as little-endian bytes), hex. The same at any thread count, with either
    /// pair kernel, and in every run: a build or machine that gives another
    /// digest for the same command computes other numbers.
    pub state_blake3: String,
    /// Whether every run ended in the state of `state_blake3` (false is a
    /// determinism bug; the command then fails).
    pub runs_bit_identical: bool,
    /// The CPU that ran it (`model name` of /proc/cpuinfo; None where
    /// unavailable): rates are a property of the machine as much as of the
    /// code, so a quoted rate carries its CPU.
    #[serde(default)]
    pub cpu_model: Option<String>,
    /// Whether the median run's integrate pass prefetched after timing it
    /// both ways (`Solver::integrate_prefetch`; None below the prefetch
    /// threshold or when the run ended during the trial).
    #[serde(default)]
    pub integrate_prefetch: Option<bool>,
}

/// Parse a packing of whitespace-separated `x y z r` rows in metres (`#` starts
/// a comment) into rock particles bonded where d ≤ 1.01·(R1 + R2).
pub fn parse_packing(
    name: &str,
    bytes: &[u8],
    material: &MaterialParams,
) -> Result<Specimen, DemError> {
    let text = std::str::from_utf8(bytes).map_err(|e| DemError::Input {
        source_name: name.into(),
        line: 0,
        message: format!("not UTF-8: {e}"),
    })?;
    let mut p = ParticleSet::default();
    for (k, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let v: Result<Vec<f64>, _> = line.split_whitespace().map(str::parse::<f64>).collect();
        let err = |m: String| DemError::Input {
            source_name: name.into(),
            line: k + 1,
            message: m,
        };
        let v = v.map_err(|e| err(format!("expected four numbers `x y z r`: {e}")))?;
        if v.len() != 4 {
            return Err(err(format!(
                "expected four numbers `x y z r`, got {}",
                v.len()
            )));
        }
        if !v.iter().all(|x| x.is_finite()) || v[3] <= 0.0 {
            return Err(err(
                "coordinates must be finite and the radius positive".into()
            ));
        }
        p.push(
            Vec3::new(v[0], v[1], v[2]),
            v[3],
            material.rock.density_kg_m3,
            Phase::Rock,
            293.15,
        );
    }
    if p.len() < 2 {
        return Err(DemError::Input {
            source_name: name.into(),
            line: 0,
            message: "a packing needs at least two particles".into(),
        });
    }
    let bonds: Vec<BondRecord> =
        crate::solver::neighbours::find_pairs(&p.position_m, &p.radius_m, |a, b| {
            PACKING_BOND_FACTOR * (a + b)
        })
        .into_iter()
        .map(|[i, j]| BondRecord::new(i, j))
        .collect();
    let rmax = p
        .position_m
        .iter()
        .zip(&p.radius_m)
        .map(|(x, r)| (x.x * x.x + x.y * x.y).sqrt() + r)
        .fold(0.0, f64::max);
    let zlo = p
        .position_m
        .iter()
        .zip(&p.radius_m)
        .map(|(x, r)| x.z - r)
        .fold(f64::MAX, f64::min);
    let zhi = p
        .position_m
        .iter()
        .zip(&p.radius_m)
        .map(|(x, r)| x.z + r)
        .fold(f64::MIN, f64::max);
    let n = p.len() as u64;
    Ok(Specimen {
        cylinder: Cylinder {
            radius_m: rmax,
            height_m: zhi - zlo,
        },
        report: PackReport::unpacked(n, bonds.len() as u64),
        particles: p,
        bonds,
        material: material.clone(),
        ice_fraction: 0.0,
        temperature_c: 20.0,
        saturation: 0.0,
        notes: vec![format!(
            "packing read from {name}; bonds where d ≤ {PACKING_BOND_FACTOR}·(R1+R2)"
        )],
    }
    .spatially_sorted())
}

/// The specimen as `x y z r` rows in metres, for other DEM codes.
pub fn packing_text(spec: &Specimen) -> String {
    let mut s = String::from("# x_m y_m z_m r_m\n");
    for (x, r) in spec
        .particles
        .position_m
        .iter()
        .zip(&spec.particles.radius_m)
    {
        s.push_str(&format!("{:.9e} {:.9e} {:.9e} {:.9e}\n", x.x, x.y, x.z, r));
    }
    s
}

/// The packing the benchmark uses for `particles`: the default cylinder's
/// aspect ratio, scaled so that the derived count is about `particles`.
pub fn bench_pack_params(particles: u64) -> PackParams {
    let base = PackParams::default();
    let (nr, nw, _) =
        crate::procedures::pack::plan_counts(&base, &mut Vec::new()).unwrap_or((10_000, 0, 1.0));
    let f = (particles as f64 / (nr + nw) as f64).cbrt();
    // NOTE: the timing does not depend on a perfect packing; fewer expansion
    // steps keep the set-up of the 65,000 particle case to minutes.
    let expansion_steps = if particles > 20_000 { 400 } else { 1500 };
    PackParams {
        radius_mm: base.radius_mm * f,
        height_mm: base.height_mm * f,
        expansion_steps,
        // The bench's fixed workload: the brief's bond set as the study read
        // it (every water pair bonded), as the figures in docs were timed.
        material: MaterialParams::brief_saturated(),
        ..base
    }
}

/// One timed run from the specimen's start.
struct Run {
    /// Seconds to build the solver and take the untimed step.
    setup_s: f64,
    wall_s: f64,
    cpu_s: Option<f64>,
    times: PhaseTimes,
    rebuilds: u64,
    verlet_pairs: u64,
    touching_contacts: u64,
    time_step_s: f64,
    integrate_prefetch: Option<bool>,
    kernel: Kernel,
    digest: blake3::Hash,
}

/// Build the loaded solver on `spec`, take one untimed step, then time
/// `steps` steps.
fn timed_run(spec: &Specimen, params: &BenchParams) -> Result<Run, DemError> {
    let t0 = Instant::now();
    let (mut s, _, _) = loaded_solver(
        spec,
        &spec.material,
        crate::solver::DEFAULT_DAMPING,
        1.0,
        1.0,
        params.kernel,
    )?;
    let v = params.strain_rate_per_s * spec.cylinder.height_m;
    s.state.walls[0].velocity_m_per_s = Vec3::new(0.0, 0.0, 0.5 * v);
    s.state.walls[1].velocity_m_per_s = Vec3::new(0.0, 0.0, -0.5 * v);
    s.step()?;
    s.reset_times();
    let builds0 = s.rebuilds();
    let c0 = process_cpu_s();
    let t1 = Instant::now();
    let setup_s = (t1 - t0).as_secs_f64();
    for _ in 0..params.steps {
        s.step()?;
    }
    let wall_s = t1.elapsed().as_secs_f64();
    let cpu_s = match (c0, process_cpu_s()) {
        (Some(a), Some(b)) => Some(b - a),
        _ => None,
    };
    let mut hasher = blake3::Hasher::new();
    for w in s.state.state_words() {
        hasher.update(&w.to_le_bytes());
    }
    Ok(Run {
        setup_s,
        wall_s,
        cpu_s,
        times: s.times(),
        rebuilds: s.rebuilds() - builds0,
        verlet_pairs: s.state.contacts.pairs.len() as u64,
        touching_contacts: s.state.contact_count() as u64,
        time_step_s: s.state.dt_s,
        integrate_prefetch: s.integrate_prefetch(),
        kernel: s.kernel(),
        digest: hasher.finalize(),
    })
}

/// Build the specimen (or read the packing) once and time `steps` steps
/// `runs` times from its start.
pub fn bench(
    params: &BenchParams,
    packing: Option<(&str, &[u8])>,
    seed: u64,
) -> Result<BenchReport, DemError> {
    params.validate()?;
    let t0 = Instant::now();
    let spec = match packing {
        Some((name, bytes)) => parse_packing(name, bytes, &MaterialParams::default())?,
        None => {
            let pp = PackParams {
                kernel: params.kernel,
                ..bench_pack_params(params.particles)
            };
            pack(&pp, seed, &mut ())?
        }
    };
    let built_s = t0.elapsed().as_secs_f64();
    let mut runs = Vec::with_capacity(params.runs as usize);
    for _ in 0..params.runs {
        runs.push(timed_run(&spec, params)?);
    }
    let n = spec.particles.len() as u64;
    let rate = |r: &Run| n as f64 * params.steps as f64 / r.wall_s.max(1e-12);
    let run_particle_steps_per_s: Vec<f64> = runs.iter().map(rate).collect();
    let runs_bit_identical = runs.iter().all(|r| r.digest == runs[0].digest);
    let mut ranked: Vec<&Run> = runs.iter().collect();
    ranked.sort_by(|a, b| a.wall_s.total_cmp(&b.wall_s));
    let m = ranked[(ranked.len() - 1) / 2];
    Ok(BenchReport {
        particles: n,
        bonds: spec.bonds.len() as u64,
        steps: params.steps,
        threads: rayon::current_num_threads() as u64,
        runs: params.runs,
        wall_s: m.wall_s,
        particle_steps_per_s: rate(m),
        run_particle_steps_per_s,
        phase_times: m.times,
        rebuilds: m.rebuilds,
        verlet_pairs: m.verlet_pairs,
        touching_contacts: m.touching_contacts,
        cpu_s: m.cpu_s,
        setup_s: built_s + runs[0].setup_s,
        time_step_s: m.time_step_s,
        pair_kernel: m.kernel.name().to_string(),
        state_blake3: runs[0].digest.to_hex().to_string(),
        runs_bit_identical,
        cpu_model: cpu_model(),
        integrate_prefetch: m.integrate_prefetch,
    })
}

/// The CPU's model name with its family and model numbers (Linux
/// /proc/cpuinfo, first processor), e.g. `AMD EPYC (family 26, model 2)`:
/// a virtual machine's name alone may not tell one generation from another.
fn cpu_model() -> Option<String> {
    let info = std::fs::read_to_string("/proc/cpuinfo").ok()?;
    let field = |key: &str| {
        info.lines()
            .find_map(|l| {
                let (k, v) = l.split_once(':')?;
                (k.trim() == key).then(|| v.trim().to_string())
            })
            .filter(|v| !v.is_empty())
    };
    let name = field("model name")?;
    Some(match (field("cpu family"), field("model")) {
        (Some(family), Some(model)) => format!("{name} (family {family}, model {model})"),
        _ => name,
    })
}

/// User + system CPU seconds of this process (Linux /proc/self/stat, clock ticks of 1/100 s).
fn process_cpu_s() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    // Fields after the command: state(0) ... utime(11) stime(12).
    let ut: f64 = f.get(11)?.parse().ok()?;
    let st: f64 = f.get(12)?.parse().ok()?;
    Some((ut + st) / 100.0)
}
