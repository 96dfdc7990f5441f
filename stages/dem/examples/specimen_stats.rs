//! What a specimen gives the solver to do: particle, pair, bond and contact
//! counts after one step, and the spread of the particles' own critical time
//! steps by phase (which particles set the global Δt).
//!
//! `cargo run --release -p frostrock-dem --example specimen_stats -- <Specimen or FrozenSpecimen JSON>`

use frostrock_dem::solver::stability::per_particle_critical_dt;
use frostrock_dem::solver::{Solver, SolverConfig};
use frostrock_dem::specimen_json::specimen_from_json;
use frostrock_dem::Phase;

fn pct(v: &mut [f64], q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

fn main() {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: specimen_stats <artifact.json>");
        std::process::exit(2);
    };
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        eprintln!("{path}: {e}");
        std::process::exit(2)
    });
    let spec = specimen_from_json(&text).unwrap_or_else(|e| {
        eprintln!("{path}: {e}");
        std::process::exit(2)
    });
    let p = spec.particles.clone();
    let cfg = SolverConfig::for_particles(&p);
    let mut s = Solver::new(
        p,
        spec.bonds.clone(),
        Vec::new(),
        spec.material.clone(),
        spec.bond_state(),
        cfg,
    )
    .unwrap_or_else(|e| {
        eprintln!("solver: {e}");
        std::process::exit(1)
    });
    s.step().expect("one step");
    let st = &s.state;
    let n = st.particles.len();
    let pairs = st.contacts.pairs.len();
    let touching = st.contacts.normal_n.iter().filter(|&&f| f != 0.0).count();
    let intact = st.bonds.intact();
    println!(
        "{n} particles ({} water), ice fraction {:.3}: {pairs} candidate pairs ({:.2} a particle), {touching} touching ({:.2}), {intact} intact bonds ({:.2}) of {}",
        s.state.particles.count(Phase::Water),
        s.state.ice_fraction(),
        pairs as f64 / n as f64,
        touching as f64 / n as f64,
        intact as f64 / n as f64,
        s.state.bonds.records.len()
    );
    println!(
        "dt {:.4e} s = {} × critical {:.4e} s",
        s.state.dt_s, s.config.time_step_safety, s.state.critical_dt_s
    );
    let dt = per_particle_critical_dt(&s.state);
    for ph in [Phase::Rock, Phase::Water] {
        let mut v: Vec<f64> = (0..n)
            .filter(|&i| s.state.particles.phase[i] == ph)
            .map(|i| dt[i])
            .collect();
        if v.is_empty() {
            continue;
        }
        println!(
            "{ph:?}: {} particles, own critical dt min {:.4e}, 0.1 % {:.4e}, 1 % {:.4e}, 10 % {:.4e}, median {:.4e} s",
            v.len(),
            pct(&mut v, 0.0),
            pct(&mut v, 0.001),
            pct(&mut v, 0.01),
            pct(&mut v, 0.1),
            pct(&mut v, 0.5)
        );
    }
}
