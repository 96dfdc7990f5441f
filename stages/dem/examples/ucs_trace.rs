//! Trace the solver through a UCS loading: every `every` steps print the
//! rate (particle-steps per second), the candidate and touching pairs, the
//! intact bonds and the phase times of the interval, to see where a long run
//! spends its time as the specimen loads and fails.
//!
//! `cargo run --release -p frostrock-dem --example ucs_trace -- <Specimen or FrozenSpecimen JSON> [strain_rate_per_s] [steps] [every] [mass_scaling_gain]`

use frostrock_dem::procedures::ucs::loaded_solver;
use frostrock_dem::solver::walls::WallShape;
use frostrock_dem::solver::KernelChoice;
use frostrock_dem::specimen_json::specimen_from_json;
use frostrock_dem::Vec3;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(path) = args.first() else {
        eprintln!("usage: ucs_trace <artifact.json> [rate] [steps] [every] [gain]");
        std::process::exit(2);
    };
    let num = |k: usize, d: f64| args.get(k).and_then(|a| a.parse().ok()).unwrap_or(d);
    let (rate, steps, every, gain) = (
        num(1, 5.0),
        num(2, 20000.0) as u64,
        num(3, 1000.0) as u64,
        num(4, 1.0),
    );
    let text = std::fs::read_to_string(path).expect("read");
    let spec = specimen_from_json(&text).unwrap_or_else(|e| {
        eprintln!("{path}: {e}");
        std::process::exit(2)
    });
    drop(text);
    let spec = spec.spatially_sorted();
    let n = spec.particles.len() as f64;
    let (mut s, zlo, zhi) =
        loaded_solver(&spec, &spec.material, 0.7, 1.0, gain, KernelChoice::Auto).expect("solver");
    let v = rate * (zhi - zlo);
    s.state.walls[0].velocity_m_per_s = Vec3::new(0.0, 0.0, 0.5 * v);
    s.state.walls[1].velocity_m_per_s = Vec3::new(0.0, 0.0, -0.5 * v);
    println!(
        "dt {:.4e} s, mass scaling {:?}",
        s.state.dt_s, s.state.mass_scaling
    );
    let mut t0 = Instant::now();
    let mut ph0 = s.times();
    for k in 1..=steps {
        s.step().expect("step");
        if k % every == 0 {
            let el = t0.elapsed().as_secs_f64();
            let ph = s.times();
            let st = &s.state;
            let touching = st.contacts.normal_n.iter().filter(|&&f| f != 0.0).count();
            let intact = st.bonds.intact();
            let gap = match (s.state.walls[0].shape, s.state.walls[1].shape) {
                (WallShape::Plane { point_m: a, .. }, WallShape::Plane { point_m: b, .. }) => {
                    b.z - a.z
                }
                _ => 0.0,
            };
            println!(
                "step {k:6}  strain {:.4} %  {:.2e} ps/s  pairs {} touching {} intact {}  interval s: neigh {:.2} pairs {:.2} integ {:.2} walls {:.2}",
                100.0 * (1.0 - gap / (zhi - zlo)),
                every as f64 * n / el,
                s.state.contacts.pairs.len(),
                touching,
                intact,
                ph.neighbours_s - ph0.neighbours_s,
                ph.contacts_s - ph0.contacts_s,
                ph.integrate_s - ph0.integrate_s,
                ph.walls_s - ph0.walls_s,
            );
            ph0 = ph;
            t0 = Instant::now();
        }
    }
}
