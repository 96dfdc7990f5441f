//! Where a UCS run spends its time: run `dem.ucs` on a specimen artifact
//! (a `Specimen` or a `FrozenSpecimen` JSON file, e.g. from a pipeline's
//! cache) and print, every few seconds, the loading steps done, the rate in
//! particle-steps per second and the cracks so far, then the solver's phase
//! times.
//!
//! `cargo run --release -p frostrock-dem --example ucs_profile -- <artifact.json> [strain_rate_per_s] [threads] [sort]`
//!
//! With `sort` the specimen is first renumbered in Z-order
//! (`Specimen::spatially_sorted`), as `dem.pack` does since solver version 4.

use frostrock_dem::solver::PhaseTimes;
use frostrock_dem::specimen_json::specimen_from_json;
use frostrock_dem::{ucs, DemObserver, UcsParams};
use std::time::Instant;

/// Prints the loading rate between progress calls at least 10 s apart.
struct Rate {
    particles: usize,
    last: Option<(Instant, u64)>,
    start: Instant,
    cracks: f64,
}

impl DemObserver for Rate {
    fn progress(&mut self, _stage: &str, step: u64, total: Option<u64>, sim_time_s: f64) {
        let now = Instant::now();
        match self.last {
            None => self.last = Some((now, step)),
            Some((t, s)) if (now - t).as_secs_f64() >= 10.0 => {
                let rate = (step - s) as f64 * self.particles as f64 / (now - t).as_secs_f64();
                println!(
                    "{:7.1} s  step {step} of ~{}  t {:.3e} s  {:.2e} particle-steps/s  cracks {}",
                    (now - self.start).as_secs_f64(),
                    total.unwrap_or(0),
                    sim_time_s,
                    rate,
                    self.cracks
                );
                self.last = Some((now, step));
            }
            _ => {}
        }
    }
    fn sample(&mut self, _stage: &str, _t: f64, values: &[(&str, f64)]) {
        self.cracks = values
            .iter()
            .filter(|(k, _)| k.ends_with("_cracks"))
            .map(|(_, v)| v)
            .sum();
    }
    fn phase_times(&mut self, _stage: &str, t: &PhaseTimes) {
        println!(
            "phases (s): neighbours {:.1}, pairs {:.1}, cracks {:.1}, walls {:.1}, thermal {:.1}, integrate {:.1}, total {:.1}",
            t.neighbours_s, t.contacts_s, t.bonds_s, t.walls_s, t.thermal_s, t.integrate_s, t.total_s()
        );
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(path) = args.first() else {
        eprintln!("usage: ucs_profile <artifact.json> [strain_rate_per_s] [threads]");
        std::process::exit(2);
    };
    let rate: f64 = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(5.0);
    if let Some(j) = args.get(2).and_then(|a| a.parse().ok()) {
        rayon::ThreadPoolBuilder::new()
            .num_threads(j)
            .build_global()
            .expect("thread pool");
    }
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| {
        eprintln!("{path}: {e}");
        std::process::exit(2)
    });
    let spec = specimen_from_json(&text).unwrap_or_else(|e| {
        eprintln!("{path}: {e}");
        std::process::exit(2)
    });
    drop(text);
    let spec = if args.get(3).map(String::as_str) == Some("sort") {
        spec.spatially_sorted()
    } else {
        spec
    };
    let mut obs = Rate {
        particles: spec.particles.len(),
        last: None,
        start: Instant::now(),
        cracks: 0.0,
    };
    let t0 = Instant::now();
    let r = ucs(
        &UcsParams {
            strain_rate_per_s: rate,
            ..Default::default()
        },
        &spec,
        &mut obs,
    )
    .unwrap_or_else(|e| {
        eprintln!("ucs: {e}");
        std::process::exit(1)
    });
    let wall = t0.elapsed().as_secs_f64();
    println!(
        "ucs: {wall:.1} s wall, {} loading steps (dt {:.3e} s), {:.2e} particle-steps/s over the loading steps; peak {:.2} MPa at {:.3} %, E window {:?} GPa, cracks {} tensile {} shear",
        r.steps,
        r.time_step_s,
        r.steps as f64 * spec.particles.len() as f64 / wall,
        r.peak_stress_pa * 1e-6,
        r.strain_at_peak * 100.0,
        r.youngs_modulus_window_pa.map(|e| e * 1e-9),
        r.tensile_cracks,
        r.shear_cracks
    );
}
