//! Determinism contract: bit-identical state at 1, 2 and 4 threads, also
//! with selective mass scaling (its factors come from a parallel pass).

mod common;
use common::*;
use frostrock_dem::solver::{Solver, SolverConfig};
use frostrock_dem::MaterialParams;
use frostrock_dem::Vec3;

fn run(threads: usize, mass_scaling_gain: f64) -> Vec<u64> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| {
            let (mut p, bonds) = bonded_cube(12, 1e-3);
            let mut rng = Lcg(99);
            for i in 0..p.len() {
                p.position_m[i] +=
                    Vec3::new(rng.next() - 0.5, rng.next() - 0.5, rng.next() - 0.5) * 2e-5;
                p.velocity_m_per_s[i] =
                    Vec3::new(rng.next() - 0.5, rng.next() - 0.5, rng.next() - 0.5) * 0.5;
            }
            let mut m = MaterialParams::default();
            m.rock_rock.bond_tensile_strength_mpa = 5.0; // so that bonds break during the run
            m.rock_rock.bond_cohesion_mpa = 5.0;
            let mut c = SolverConfig::for_particles(&p);
            c.damping = 0.7;
            c.mass_scaling_gain = mass_scaling_gain;
            let mut s = Solver::new(p, bonds, Vec::new(), m, 0.0, c).unwrap();
            assert_eq!(
                s.state.mass_scaling.scaled_particles > 0,
                mass_scaling_gain > 1.0
            );
            for _ in 0..400 {
                s.step().unwrap();
            }
            assert!(
                !s.state.cracks.is_empty() && s.state.bonds.intact() > 0,
                "the run must break some bonds"
            );
            // Every value a step writes, then the derived energy and cracks.
            let mut bits = s.state.state_words();
            bits.push(s.state.energy().total_j().to_bits());
            bits.push(s.state.cracks.len() as u64);
            bits
        })
}

#[test]
fn state_is_bit_identical_at_1_2_and_4_threads() {
    let a = run(1, 1.0);
    assert_eq!(a, run(2, 1.0));
    assert_eq!(a, run(4, 1.0));
}

#[test]
fn with_selective_mass_scaling_too() {
    let a = run(1, 1.3);
    assert_eq!(a, run(2, 1.3));
    assert_eq!(a, run(4, 1.3));
    assert_ne!(a, run(1, 1.0), "the scaling must change the run");
}
